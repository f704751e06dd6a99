//! The checks [`Scene::build`](super::Scene::build) and its edits make
//! before they take a part.

use glam::Vec3;
use rayon::prelude::*;

use crate::brdf::Material;
use crate::error::SceneError;
use crate::geometry::{Sphere, Triangle};
use crate::light::PunctualLight;

/// Refuses an environment radiance that is not finite and non-negative.
pub(super) fn check_environment_radiance(radiance: Vec3) -> Result<(), SceneError> {
    if !radiance.is_finite() || radiance.min_element() < 0.0 {
        return Err(SceneError::Invalid(format!(
            "environment radiance {radiance} must be finite and non-negative"
        )));
    }
    Ok(())
}

/// Refuses the first material with an unusable value, by name; notes the
/// values a model clamps.
pub(super) fn check_materials(
    materials: &[(String, Material)],
    warnings: &mut Vec<String>,
) -> Result<(), SceneError> {
    for (name, m) in materials {
        if let Some(field) = m.invalid_field() {
            return Err(SceneError::InvalidMaterial {
                name: name.clone(),
                field,
            });
        }
        for note in m.clamp_notes() {
            warnings.push(format!("material '{name}': {note}"));
        }
    }
    Ok(())
}

/// Refuses a sphere with a non-finite centre, a radius not > 0, or a
/// material beyond the `n_mat` there are.
pub(super) fn check_spheres(spheres: &[Sphere], n_mat: u32) -> Result<(), SceneError> {
    for s in spheres {
        let c = Vec3::from(s.center);
        if !c.is_finite() || !s.radius.is_finite() || s.radius <= 0.0 {
            return Err(SceneError::Invalid(format!(
                "sphere at {:?} with radius {}: the centre must be finite and the radius > 0",
                s.center, s.radius
            )));
        }
        if s.material >= n_mat {
            return Err(SceneError::Invalid(format!(
                "sphere refers to material #{} of {n_mat}",
                s.material
            )));
        }
    }
    Ok(())
}

/// The triangles with their vertex normals made unit (the face normal
/// where one is unusable), dropping the degenerate ones with a warning;
/// a non-finite vertex or a material beyond the `n_mat` there are is
/// refused.
pub(super) fn kept_triangles(
    mut triangles: Vec<Triangle>,
    n_mat: u32,
    warnings: &mut Vec<String>,
) -> Result<Vec<Triangle>, SceneError> {
    // In place and on all threads: a second copy of a large mesh's
    // triangles would double the load's peak memory. The first refused
    // triangle (in order) is the one named.
    let refused = triangles
        .par_iter_mut()
        .filter_map(|t| {
            if !t.vertices().iter().all(|p| p.is_finite()) {
                return Some(format!(
                    "a triangle has a non-finite vertex ({:?}, {:?}, {:?})",
                    t.p0, t.p1, t.p2
                ));
            }
            if t.material >= n_mat {
                return Some(format!(
                    "triangle refers to material #{} of {n_mat}",
                    t.material
                ));
            }
            let an = t.area_normal();
            for n in [&mut t.n0, &mut t.n1, &mut t.n2] {
                let v = Vec3::from(*n);
                *n = if v.is_finite() && v.length_squared() > 0.0 {
                    v.normalize()
                } else {
                    an.normalize()
                }
                .into();
            }
            None
        })
        .find_first(|_| true);
    if let Some(why) = refused {
        return Err(SceneError::Invalid(why));
    }
    let before = triangles.len();
    triangles.retain(|t| {
        let scale = t
            .vertices()
            .iter()
            .map(|p| p.abs().max_element())
            .fold(1e-30f32, f32::max);
        t.area_normal().length() > 1e-12 * scale * scale
    });
    let degenerate = before - triangles.len();
    if degenerate > 0 {
        warnings.push(format!(
            "dropped {degenerate} zero-area or degenerate triangle(s)"
        ));
    }
    Ok(triangles)
}

/// Refuses the first punctual light that is not valid, by its index.
pub(super) fn check_punctual_lights(lights: &[PunctualLight]) -> Result<(), SceneError> {
    for (i, l) in lights.iter().enumerate() {
        if let Some(why) = l.invalid() {
            return Err(SceneError::Invalid(format!("punctual light #{i}: {why}")));
        }
    }
    Ok(())
}
