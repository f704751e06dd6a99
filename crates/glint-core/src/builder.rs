//! What every scene loader (the TOML format, OBJ, glTF, the built-ins)
//! shares: where files come from, the load options, and the builder that
//! collects materials and primitives into a validated [`Scene`].

use std::path::PathBuf;

use glam::Vec3;

use crate::brdf::Material;
use crate::camera::Camera;
use crate::error::SceneError;
use crate::geometry::{Sphere, Triangle};
use crate::scene::Scene;

/// Where a scene's files come from: a directory on disk or the binary.
#[derive(Clone, Debug)]
pub enum Source {
    Dir(PathBuf),
    Builtin,
}

impl Source {
    pub(crate) fn read(&self, rel: &str) -> Result<(Vec<u8>, Option<PathBuf>), SceneError> {
        match self {
            Source::Dir(dir) => {
                let p = dir.join(rel);
                let bytes = std::fs::read(&p).map_err(|source| SceneError::Io {
                    path: p.clone(),
                    source,
                })?;
                Ok((bytes, Some(p)))
            }
            Source::Builtin => crate::builtin::file(rel)
                .map(|b| (b.to_vec(), None))
                .ok_or_else(|| {
                    SceneError::Invalid(format!("built-in scene refers to a missing file '{rel}'"))
                }),
        }
    }
}

/// Options of [`crate::file::load_scene`].
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// The glTF camera (node or camera name) to use; the first by default.
    pub camera: Option<String>,
}

/// Geometry and materials collected while building a scene.
#[derive(Default)]
pub(crate) struct Builder {
    pub materials: Vec<(String, Material)>,
    pub double_sided: Vec<bool>,
    pub triangles: Vec<Triangle>,
    pub spheres: Vec<Sphere>,
    pub warnings: Vec<String>,
}

impl Builder {
    pub fn add_material(&mut self, name: String, m: Material, double_sided: bool) -> u32 {
        self.materials.push((name, m));
        self.double_sided.push(double_sided);
        (self.materials.len() - 1) as u32
    }

    pub fn warn_once(&mut self, w: String) {
        if !self.warnings.contains(&w) {
            self.warnings.push(w);
        }
    }

    pub fn push_triangle(&mut self, p: [Vec3; 3], n: Option<[Vec3; 3]>, material: u32) {
        let ds = self.double_sided[material as usize];
        self.triangles.push(Triangle::new(p, n, material, ds));
    }

    pub fn finish(self, camera: Option<Camera>) -> Result<Scene, SceneError> {
        let camera = camera.ok_or(SceneError::NoCamera)?;
        Scene::new(
            camera,
            self.materials,
            self.spheres,
            self.triangles,
            self.warnings,
        )
    }
}
