//! A model's parameters, declared once per model (name, kind, range, scale,
//! default, doc). The list drives the TOML keys of `[materials.NAME]`,
//! `glint brdf`'s flags and the inspector's widgets, and validation.

use glam::Vec3;

/// How a slider maps a scalar: linear, or logarithmic for values that span
/// decades (a Phong exponent of 1 … 1e8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    Linear,
    Log,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamKind {
    /// A linear-RGB colour, each channel finite and ≥ 0.
    Colour { default: [f32; 3] },
    /// A scalar, finite and ≥ `min`; above `max` the model clamps it to
    /// `max` (loaders warn).
    Scalar {
        default: f32,
        min: f32,
        max: f32,
        scale: Scale,
    },
}

impl ParamKind {
    /// The f32 words it takes in the GPU material's payload.
    pub fn words(&self) -> usize {
        match self {
            ParamKind::Colour { .. } => 3,
            ParamKind::Scalar { .. } => 1,
        }
    }

    pub fn default(&self) -> ParamValue {
        match *self {
            ParamKind::Colour { default } => ParamValue::Colour(default.into()),
            ParamKind::Scalar { default, .. } => ParamValue::Scalar(default),
        }
    }
}

/// One parameter of a model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Param {
    /// TOML key and `glint brdf` flag (`--NAME`).
    pub name: &'static str,
    /// The inspector's label.
    pub label: &'static str,
    pub kind: ParamKind,
    /// One line for `--help` and the inspector's tooltip.
    pub doc: &'static str,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamValue {
    Colour(Vec3),
    Scalar(f32),
}

/// A model's parameter, to edit in place.
#[derive(Debug)]
pub enum ParamMut<'a> {
    Colour(&'a mut Vec3),
    Scalar(&'a mut f32),
}

impl ParamMut<'_> {
    /// Sets the value when its kind matches; returns whether it did.
    pub fn set(self, v: ParamValue) -> bool {
        match (self, v) {
            (ParamMut::Colour(c), ParamValue::Colour(x)) => *c = x,
            (ParamMut::Scalar(s), ParamValue::Scalar(x)) => *s = x,
            _ => return false,
        }
        true
    }
}

/// The defaults of a parameter list, in its order.
pub fn defaults(params: &[Param]) -> Vec<ParamValue> {
    params.iter().map(|p| p.kind.default()).collect()
}

impl Param {
    /// Whether `v` is unusable for this parameter (NaN/Inf, negative, below
    /// `min`, or the wrong kind).
    pub fn is_invalid(&self, v: ParamValue) -> bool {
        match (self.kind, v) {
            (ParamKind::Colour { .. }, ParamValue::Colour(c)) => {
                !c.is_finite() || c.min_element() < 0.0
            }
            (ParamKind::Scalar { min, .. }, ParamValue::Scalar(x)) => !x.is_finite() || x < min,
            _ => true,
        }
    }

    /// The note a loader prints for a scalar above its `max`, which the
    /// model clamps.
    pub fn above_max_note(&self, v: ParamValue) -> Option<String> {
        match (self.kind, v) {
            (ParamKind::Scalar { max, .. }, ParamValue::Scalar(x)) if x > max => Some(format!(
                "{} {x} is above the maximum {max:e} and is treated as {max:e}",
                self.name
            )),
            _ => None,
        }
    }
}
