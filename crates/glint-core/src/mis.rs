//! Multiple importance sampling: how the integrator weighs a light sample
//! against a BRDF sample that could have produced the same direction
//! (Veach 1997, ch. 9), and the chapter's equal weights it replaces.
//! Mirrored in `shaders/mis.wgsl`.

use serde::{Deserialize, Serialize};

/// How an estimator combines light sampling and BRDF sampling.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MisMode {
    /// BRDF sampling only: no shadow rays to emitters.
    None,
    /// The chapter's first attempt: 0.5 on each strategy (fireflies).
    Equal,
    /// Veach 1997's balance heuristic (the chapter's fix).
    Balance,
    /// Veach 1997's power heuristic, β = 2: lower variance than balance on
    /// glossy-under-area-light cases.
    #[default]
    Power,
}

impl MisMode {
    pub const ALL: [MisMode; 4] = [
        MisMode::None,
        MisMode::Equal,
        MisMode::Balance,
        MisMode::Power,
    ];

    pub fn name(self) -> &'static str {
        match self {
            MisMode::None => "none",
            MisMode::Equal => "equal",
            MisMode::Balance => "balance",
            MisMode::Power => "power",
        }
    }

    /// Index shared with the GPU (`MIS_MODE` override constant).
    pub fn index(self) -> u32 {
        self as u32
    }
}

impl std::str::FromStr for MisMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "none" => Ok(MisMode::None),
            "equal" => Ok(MisMode::Equal),
            "balance" => Ok(MisMode::Balance),
            "power" => Ok(MisMode::Power),
            _ => Err(format!(
                "unknown MIS mode '{s}': expected none, equal, balance or power"
            )),
        }
    }
}

/// Equal weights, 0.5 where the other strategy could also have produced the
/// sample (`p_other > 0`), else 1 so that the weights still sum to one.
pub fn mis_equal(p_other: f32) -> f32 {
    if p_other > 0.0 { 0.5 } else { 1.0 }
}

/// Balance heuristic (Veach 1997, eq. 9.10): `p / (p + q)`.
pub fn mis_balance(p: f32, q: f32) -> f32 {
    if p <= 0.0 {
        return 0.0;
    }
    if q <= 0.0 {
        return 1.0;
    }
    if p >= q {
        1.0 / (1.0 + q / p)
    } else {
        let r = p / q;
        r / (1.0 + r)
    }
}

/// Power heuristic with β = 2 (Veach 1997, eq. 9.13): `p² / (p² + q²)`,
/// in ratio form so that pdfs up to f32::MAX do not overflow when squared.
pub fn mis_power(p: f32, q: f32) -> f32 {
    if p <= 0.0 {
        return 0.0;
    }
    if q <= 0.0 {
        return 1.0;
    }
    if p >= q {
        let r = q / p;
        1.0 / (1.0 + r * r)
    } else {
        let r = p / q;
        let r2 = r * r;
        r2 / (1.0 + r2)
    }
}

/// Weight of a sample drawn by the strategy with pdf `p` when the other
/// strategy has pdf `q` for the same direction. With `MisMode::None` the
/// BRDF strategy alone is used, so a caller asks only for its weight (1).
pub fn mis_weight(mode: MisMode, p: f32, q: f32) -> f32 {
    match mode {
        MisMode::None => 1.0,
        MisMode::Equal => {
            if p > 0.0 {
                mis_equal(q)
            } else {
                0.0
            }
        }
        MisMode::Balance => mis_balance(p, q),
        MisMode::Power => mis_power(p, q),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand-computed weights (Veach 1997, eqs. 9.10 and 9.13), not the
    /// WGSL twin's: balance p/(p+q) of (1, 3) is 1/4 and of (3, 1) 3/4;
    /// power p²/(p²+q²) of (1, 3) is 1/10, of (2, 1) 4/5, of (1, 2) 1/5.
    /// A power heuristic with β = 3 gives 1/28 at (1, 3), balance mistaken
    /// for power 1/4; swapped arguments give 3/4 and 9/10. Pdfs near
    /// f32::MAX (their squares overflow) and near the smallest normal
    /// (their squares underflow) give the same weights. Bound 1 ULP of
    /// the weight: the ratio form rounds twice.
    #[test]
    fn heuristics_have_their_closed_form_values() {
        let close = |got: f32, want: f64| {
            let ulp = (want as f32).abs() * f32::EPSILON;
            assert!(
                (f64::from(got) - want).abs() <= f64::from(ulp),
                "{got} ≠ {want}"
            );
        };
        for scale in [1.0f32, 1e-37, 1e37] {
            close(mis_balance(scale, 3.0 * scale), 0.25);
            close(mis_balance(3.0 * scale, scale), 0.75);
            close(mis_balance(2.0 * scale, 2.0 * scale), 0.5);
            close(mis_power(scale, 3.0 * scale), 0.1);
            close(mis_power(2.0 * scale, scale), 0.8);
            close(mis_power(scale, 2.0 * scale), 0.2);
            close(mis_power(5.0 * scale, 5.0 * scale), 0.5);
            // The two strategies' weights sum to one.
            close(
                mis_power(scale, 3.0 * scale) + mis_power(3.0 * scale, scale),
                1.0,
            );
        }
        // One strategy alone: the other cannot produce the direction.
        assert_eq!(mis_balance(2.0, 0.0), 1.0);
        assert_eq!(mis_power(2.0, 0.0), 1.0);
        assert_eq!(mis_balance(0.0, 2.0), 0.0);
        assert_eq!(mis_power(0.0, 2.0), 0.0);
        assert_eq!(mis_equal(0.3), 0.5);
        assert_eq!(mis_equal(0.0), 1.0);
        // mis_weight picks its heuristic and argument order.
        close(mis_weight(MisMode::Balance, 1.0, 3.0), 0.25);
        close(mis_weight(MisMode::Power, 1.0, 3.0), 0.1);
        assert_eq!(mis_weight(MisMode::Equal, 1.0, 3.0), 0.5);
        assert_eq!(mis_weight(MisMode::Equal, 0.0, 3.0), 0.0);
        assert_eq!(mis_weight(MisMode::None, 1.0, 3.0), 1.0);
    }
}
