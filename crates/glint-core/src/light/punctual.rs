//! Punctual lights (glTF's `KHR_lights_punctual`): a point, a spot (a
//! point whose intensity falls off between two cones) and a directional
//! light. Each is a delta distribution: the one direction towards it is
//! sampled with probability 1 (times the selection pmf), next-event
//! estimation gives it MIS weight 1, and BRDF rays never hit it.
//!
//! Units, as the extension defines them and glint's radiance (1 = 1 cd/m²)
//! needs no conversion: a point or spot light's `intensity` is in candela
//! (cd = lm/sr), so a surface at distance `d` facing it receives the
//! illuminance `E = I / d²` lux; a directional light's is that illuminance
//! in lux (lm/m²) directly. Mirrored in `shaders/light_punctual.wgsl`.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use super::{LightKind, LightSample};

/// One punctual light as stored and uploaded (`PunctualLight` in
/// `shaders/common.wgsl`). `kind` is [`LightKind::Point`],
/// [`LightKind::Spot`] or [`LightKind::Directional`].
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct PunctualLight {
    /// World position (point, spot).
    pub position: [f32; 3],
    pub kind: u32,
    /// Unit direction the light travels in (spot, directional): the node's
    /// −Z axis in glTF.
    pub direction: [f32; 3],
    /// cos of the outer cone angle (spot).
    pub cos_outer: f32,
    /// Linear RGB colour × intensity: candela (point, spot) or lux
    /// (directional).
    pub intensity: [f32; 3],
    /// cos of the inner cone angle (spot).
    pub cos_inner: f32,
}

impl PunctualLight {
    /// Its kind, when it is one of the three punctual kinds.
    pub fn kind(&self) -> Option<LightKind> {
        LightKind::from_u32(self.kind).filter(|k| {
            matches!(
                k,
                LightKind::Point | LightKind::Spot | LightKind::Directional
            )
        })
    }

    pub fn point(position: Vec3, intensity: Vec3) -> Self {
        Self {
            position: position.into(),
            kind: LightKind::Point as u32,
            intensity: intensity.into(),
            cos_outer: -1.0,
            cos_inner: -1.0,
            ..Default::default()
        }
    }

    /// A spot at `position` shining along `direction`, full intensity
    /// inside `inner` and none outside `outer` (half-angles in radians,
    /// `0 ≤ inner < outer ≤ π/2`, as the extension requires).
    pub fn spot(position: Vec3, direction: Vec3, intensity: Vec3, inner: f32, outer: f32) -> Self {
        Self {
            position: position.into(),
            kind: LightKind::Spot as u32,
            direction: direction.normalize_or_zero().into(),
            intensity: intensity.into(),
            cos_outer: outer.cos(),
            cos_inner: inner.cos(),
        }
    }

    /// Light arriving from infinitely far along `direction`, with
    /// illuminance `illuminance` (lux) on a surface facing it.
    pub fn directional(direction: Vec3, illuminance: Vec3) -> Self {
        Self {
            kind: LightKind::Directional as u32,
            direction: direction.normalize_or_zero().into(),
            intensity: illuminance.into(),
            cos_outer: -1.0,
            cos_inner: -1.0,
            ..Default::default()
        }
    }

    /// What is wrong with it, if anything: non-finite or negative numbers,
    /// a zero direction, or spot cones out of order.
    pub fn invalid(&self) -> Option<String> {
        let i = Vec3::from(self.intensity);
        if !i.is_finite() || i.min_element() < 0.0 {
            return Some(format!("intensity {i} must be finite and non-negative"));
        }
        if !Vec3::from(self.position).is_finite() {
            return Some(format!("position {:?} must be finite", self.position));
        }
        let kind = self.kind();
        let needs_direction = matches!(kind, Some(LightKind::Spot | LightKind::Directional));
        let d = Vec3::from(self.direction);
        if needs_direction && !(d.is_finite() && (d.length() - 1.0).abs() < 1e-3) {
            return Some(format!("direction {d} must be a finite, non-zero vector"));
        }
        if kind == Some(LightKind::Spot)
            && !(0.0 <= self.cos_outer && self.cos_outer < self.cos_inner && self.cos_inner <= 1.0)
        {
            return Some(format!(
                "spot cones (cos inner {}, cos outer {}) need 0 ≤ inner < outer ≤ 90°",
                self.cos_inner, self.cos_outer
            ));
        }
        match kind {
            Some(_) => None,
            None => Some(format!("kind {} is not a punctual kind", self.kind)),
        }
    }
}

/// The extension's smooth spot falloff: `t²` with
/// `t = clamp((cos θ − cos θ_outer) / max(10⁻³, cos θ_inner − cos θ_outer), 0, 1)`
/// (`KHR_lights_punctual`, "Inner and Outer Cone Angles").
pub fn spot_falloff(l: &PunctualLight, cos_theta: f32) -> f32 {
    let scale = 1.0 / (l.cos_inner - l.cos_outer).max(1e-3);
    let t = ((cos_theta - l.cos_outer) * scale).clamp(0.0, 1.0);
    t * t
}

/// Emitted power up to the constant π, as the other kinds (Φ/π):
/// - point: `Φ = 4π·I`;
/// - spot: `Φ = 2π·I·((1 − cos θ_i) + (cos θ_i − cos θ_o)/3)`, the falloff
///   `t²` integrated over the cone, `t` being linear in cos θ;
/// - directional: `Φ = E·π r²`, the illuminance through the disc the scene
///   of bounding radius `r` presents to it (pbrt-v4's
///   `DistantLight::Phi`).
pub fn power(l: &PunctualLight, luminance: f32, radius: f32) -> f32 {
    match l.kind() {
        Some(LightKind::Point) => 4.0 * luminance,
        Some(LightKind::Spot) => {
            let ci = l.cos_inner;
            let co = l.cos_outer;
            2.0 * luminance * ((1.0 - ci) + (ci - co) / 3.0)
        }
        Some(LightKind::Directional) => luminance * radius * radius,
        _ => 0.0,
    }
}

/// The direction from `p` to a point or spot light, with `radiance` its
/// delta weight `I·falloff / d²` (the illuminance at `p` normal to `wi`)
/// and `pdf` the selection `pmf`.
pub fn sample_point(l: &PunctualLight, pmf: f32, p: Vec3) -> Option<LightSample> {
    let d = Vec3::from(l.position) - p;
    let dist2 = d.length_squared();
    let dist = dist2.sqrt();
    if !(dist > 0.0) {
        return None;
    }
    let wi = d / dist;
    let falloff = if l.kind == LightKind::Spot as u32 {
        spot_falloff(l, -wi.dot(Vec3::from(l.direction)))
    } else {
        1.0
    };
    Some(LightSample {
        wi,
        dist,
        radiance: Vec3::from(l.intensity) * (falloff / dist2),
        pdf: pmf,
        delta: true,
    })
}

/// The direction towards a directional light (against its travel), with
/// `radiance` its illuminance and `pdf` the selection `pmf`.
pub fn sample_directional(l: &PunctualLight, pmf: f32) -> Option<LightSample> {
    Some(LightSample {
        wi: -Vec3::from(l.direction),
        dist: f32::INFINITY,
        radiance: Vec3::from(l.intensity),
        pdf: pmf,
        delta: true,
    })
}

/// A delta is never reached by a BRDF sample: its solid-angle density is
/// 0 for every direction the BRDF draws.
pub fn pdf() -> f32 {
    0.0
}
