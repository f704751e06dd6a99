//! The tweak the inspector saves: a scene file with `base` and what the
//! user changed.

use std::path::Path;

use glam::Vec3;

use super::schema::{CameraDesc, EnvironmentDesc, FactorsDesc, MaterialDesc, SceneFile};
use crate::error::SceneError;
use crate::light::Environment;
use crate::scene::Scene;

/// The TOML the inspector saves: `base` plus the camera, the environment
/// and every material of `scene` as they are now: a textured material by
/// its glTF factors (with `textures = false` when it is shown by its
/// factors alone, [`Scene::factors_alone`]), the others by their model's
/// parameters. `base` is what [`crate::io::load_scene`] accepts (a built-in name or
/// a path; a relative path resolves against the saved file's directory).
pub fn tweaks_toml(base: &str, scene: &Scene) -> String {
    let c = &scene.camera();
    let camera = CameraDesc {
        position: c.position.into(),
        look_at: (c.position + c.forward).into(),
        up: c.up.into(),
        yfov_deg: c.yfov.to_degrees(),
        aspect: c.aspect,
        ortho_half_height: (c.ortho_half_height > 0.0).then_some(c.ortho_half_height),
    };
    // The studio is the base's (it comes back when the base loads); an
    // environment the user changed is the tweak's, and replaces it.
    let environment = scene
        .environment()
        .map(|env| Environment {
            radiance: env.radiance,
            map: scene.environment_map().cloned(),
        })
        .filter(|env| {
            !(scene.studio().is_some_and(|s| s.environment)
                && env.map.is_none()
                && env.radiance == Vec3::splat(crate::builder::STUDIO_ENVIRONMENT))
        })
        .map(|env| EnvironmentDesc::from_environment(&env));
    let file = SceneFile {
        base: Some(base.to_string()),
        camera: Some(camera),
        environment,
        materials: scene
            .material_names()
            .iter()
            .zip(scene.materials())
            .enumerate()
            .filter(|(_, (n, _))| !crate::builder::STUDIO_LIGHTS.contains(&n.as_str()))
            .map(|(i, (n, m))| {
                let mut desc = MaterialDesc::from_material(m, false);
                let off = scene.shows_factors_alone(i);
                desc.factors = scene
                    .factor_textures(i)
                    .map(|mt| FactorsDesc::from_textures(mt, !off, m.emission));
                (n.clone(), desc)
            })
            .collect(),
        spheres: Vec::new(),
        quads: Vec::new(),
        boxes: Vec::new(),
        meshes: Vec::new(),
        lights: Vec::new(),
    };
    file.to_toml()
}

/// Writes a scene file through a temporary file and a rename, so a failed
/// write never replaces a good file with a truncated one.
pub fn save_scene_text(path: &Path, text: &str) -> Result<(), SceneError> {
    crate::atomic_write::write_atomic(path, |tmp| {
        std::fs::write(tmp, text).map_err(|e| e.to_string())
    })
    .map_err(|e| SceneError::Invalid(e.to_string()))
}
