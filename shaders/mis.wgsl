// Mirror of glint-core::mis: the MIS weights of a light sample against a
// BRDF sample (Veach 1997): equal, balance and power (β = 2) heuristics.

fn mis_equal(p_other: f32) -> f32 {
    if (p_other > 0.0) {
        return 0.5;
    }
    return 1.0;
}

fn mis_balance(p: f32, q: f32) -> f32 {
    if (p <= 0.0) {
        return 0.0;
    }
    if (q <= 0.0) {
        return 1.0;
    }
    if (p >= q) {
        return 1.0 / (1.0 + q / p);
    }
    let r = p / q;
    return r / (1.0 + r);
}

fn mis_power(p: f32, q: f32) -> f32 {
    if (p <= 0.0) {
        return 0.0;
    }
    if (q <= 0.0) {
        return 1.0;
    }
    if (p >= q) {
        let r = q / p;
        return 1.0 / (1.0 + r * r);
    }
    let r = p / q;
    let r2 = r * r;
    return r2 / (1.0 + r2);
}

fn mis_weight(mode: u32, p: f32, q: f32) -> f32 {
    switch mode {
        case MIS_EQUAL: {
            if (p > 0.0) {
                return mis_equal(q);
            }
            return 0.0;
        }
        case MIS_BALANCE: {
            return mis_balance(p, q);
        }
        case MIS_POWER: {
            return mis_power(p, q);
        }
        default: {
            return 1.0;
        }
    }
}
