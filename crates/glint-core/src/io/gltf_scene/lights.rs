//! `KHR_lights_punctual` lights at their nodes.

use glam::{Mat4, Vec3};

use super::gerr;
use crate::error::SceneError;
use crate::light::PunctualLight;

/// A `KHR_lights_punctual` light at its node: the position is the node's
/// origin, the direction its −Z axis; colour × intensity is candela (point,
/// spot) or lux (directional), glint's units as they are
/// ([`crate::light::punctual`]). The extension's ranges are checked here:
/// intensity ≥ 0, `0 ≤ innerConeAngle < outerConeAngle ≤ π/2`.
pub(super) fn punctual_light(
    light: &gltf::khr_lights_punctual::Light,
    world: &Mat4,
    path: &str,
) -> Result<PunctualLight, SceneError> {
    use gltf::khr_lights_punctual::Kind;
    let name = light
        .name()
        .map_or_else(|| format!("#{}", light.index()), |n| format!("'{n}'"));
    let bad = |why: String| gerr(path, format!("KHR_lights_punctual light {name}: {why}"));
    let intensity = light.intensity();
    let colour = Vec3::from(light.color());
    if !(intensity >= 0.0 && intensity.is_finite()) {
        return Err(bad(format!("intensity {intensity} must be ≥ 0")));
    }
    if !(colour.is_finite() && colour.min_element() >= 0.0) {
        return Err(bad(format!("color {colour} must be non-negative")));
    }
    if let Some(r) = light.range().filter(|r| !(*r > 0.0)) {
        return Err(bad(format!("range {r} must be > 0")));
    }
    let position = world.transform_point3(Vec3::ZERO);
    let direction = world.transform_vector3(Vec3::NEG_Z).normalize_or_zero();
    let e = colour * intensity;
    let l = match light.kind() {
        Kind::Point => PunctualLight::point(position, e),
        Kind::Directional => PunctualLight::directional(direction, e),
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => {
            let half_pi = std::f32::consts::FRAC_PI_2;
            if !(0.0 <= inner_cone_angle
                && inner_cone_angle < outer_cone_angle
                && outer_cone_angle <= half_pi)
            {
                return Err(bad(format!(
                    "spot innerConeAngle {inner_cone_angle} and outerConeAngle {outer_cone_angle} need 0 ≤ inner < outer ≤ π/2"
                )));
            }
            PunctualLight::spot(position, direction, e, inner_cone_angle, outer_cone_angle)
        }
    };
    match l.invalid() {
        Some(why) => Err(bad(format!("at node transform: {why}"))),
        None => Ok(l),
    }
}
