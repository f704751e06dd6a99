//! The scene a renderer sees: a camera, materials, spheres, triangles (with
//! a BVH only when there are triangles) and the emitters, all in flat
//! arrays of `#[repr(C)]` structs that the GPU uploads as they are.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use crate::brdf::Material;
use crate::bvh::Bvh;
use crate::camera::Camera;
use crate::error::SceneError;
use crate::light::LightSet;

/// Marks "no light" in [`Triangle::light`] and [`Sphere::light`].
pub const NO_LIGHT: u32 = u32::MAX;

/// A triangle in world space with its vertex normals (the geometric normal
/// where the input had none). Emission, if its material has any, leaves the
/// front face only (counter-clockwise winding, the side `(p1−p0)×(p2−p0)`
/// faces) unless `double_sided` is 1.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Triangle {
    pub p0: [f32; 3],
    pub material: u32,
    pub p1: [f32; 3],
    pub light: u32,
    pub p2: [f32; 3],
    pub double_sided: u32,
    pub n0: [f32; 3],
    pub _pad0: u32,
    pub n1: [f32; 3],
    pub _pad1: u32,
    pub n2: [f32; 3],
    pub _pad2: u32,
}

impl Triangle {
    pub fn new(p: [Vec3; 3], n: Option<[Vec3; 3]>, material: u32, double_sided: bool) -> Self {
        let ng = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        let n = n.unwrap_or([ng; 3]);
        Self {
            p0: p[0].into(),
            p1: p[1].into(),
            p2: p[2].into(),
            n0: n[0].into(),
            n1: n[1].into(),
            n2: n[2].into(),
            material,
            light: NO_LIGHT,
            double_sided: u32::from(double_sided),
            ..Default::default()
        }
    }

    pub fn vertices(&self) -> [Vec3; 3] {
        [self.p0.into(), self.p1.into(), self.p2.into()]
    }

    /// `(p1 − p0) × (p2 − p0)`: twice the area, pointing out of the front.
    pub fn area_normal(&self) -> Vec3 {
        let [a, b, c] = self.vertices();
        (b - a).cross(c - a)
    }

    pub fn area(&self) -> f32 {
        0.5 * self.area_normal().length()
    }
}

/// An analytic sphere; emission leaves its outside.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Sphere {
    pub center: [f32; 3],
    pub radius: f32,
    pub material: u32,
    pub light: u32,
    pub _pad: [u32; 2],
}

/// A scene ready to render. Built by [`Scene::new`], which validates it.
#[derive(Clone, Debug)]
pub struct Scene {
    pub camera: Camera,
    /// Materials with their names (for the inspector and for saving).
    pub materials: Vec<Material>,
    pub material_names: Vec<String>,
    pub spheres: Vec<Sphere>,
    /// Triangles in BVH order.
    pub triangles: Vec<Triangle>,
    /// `None` for a scene without triangles: no BVH is built.
    pub bvh: Option<Bvh>,
    pub lights: LightSet,
    /// What the loader ignored or dropped, once per feature, by name.
    pub warnings: Vec<String>,
}

impl Scene {
    /// Validates the parts, drops degenerate triangles (with a warning),
    /// builds the BVH when there are triangles and the light set.
    pub fn new(
        camera: Camera,
        materials: Vec<(String, Material)>,
        spheres: Vec<Sphere>,
        triangles: Vec<Triangle>,
        mut warnings: Vec<String>,
    ) -> Result<Self, SceneError> {
        for (name, m) in &materials {
            if let Some(field) = m.invalid_field() {
                return Err(SceneError::InvalidMaterial {
                    name: name.clone(),
                    field,
                });
            }
            if m.alpha > crate::brdf::ALPHA_MAX {
                warnings.push(format!(
                    "material '{name}': alpha {} is above the maximum {:e} and is treated as {:e} (a mirror at any resolution)",
                    m.alpha,
                    crate::brdf::ALPHA_MAX,
                    crate::brdf::ALPHA_MAX
                ));
            }
        }
        let n_mat = materials.len() as u32;
        for s in &spheres {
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
        let mut kept = Vec::with_capacity(triangles.len());
        let mut degenerate = 0usize;
        for t in triangles {
            let finite = t.vertices().iter().all(|p| p.is_finite());
            if !finite {
                return Err(SceneError::Invalid(format!(
                    "a triangle has a non-finite vertex ({:?}, {:?}, {:?})",
                    t.p0, t.p1, t.p2
                )));
            }
            if t.material >= n_mat {
                return Err(SceneError::Invalid(format!(
                    "triangle refers to material #{} of {n_mat}",
                    t.material
                )));
            }
            let an = t.area_normal();
            let scale = t
                .vertices()
                .iter()
                .map(|p| p.abs().max_element())
                .fold(1e-30f32, f32::max);
            if !(an.length() > 1e-12 * scale * scale) {
                degenerate += 1;
                continue;
            }
            let mut t = t;
            for n in [&mut t.n0, &mut t.n1, &mut t.n2] {
                let v = Vec3::from(*n);
                *n = if v.is_finite() && v.length_squared() > 0.0 {
                    v.normalize()
                } else {
                    an.normalize()
                }
                .into();
            }
            kept.push(t);
        }
        if degenerate > 0 {
            warnings.push(format!(
                "dropped {degenerate} zero-area or degenerate triangle(s)"
            ));
        }
        let (names, materials): (Vec<String>, Vec<Material>) = materials.into_iter().unzip();
        let (bvh, triangles) = if kept.is_empty() {
            (None, kept)
        } else {
            let (bvh, order) = Bvh::build(&kept);
            let ordered = order.iter().map(|&i| kept[i as usize]).collect();
            (Some(bvh), ordered)
        };
        let mut scene = Scene {
            camera,
            materials,
            material_names: names,
            spheres,
            triangles,
            bvh,
            lights: LightSet::default(),
            warnings,
        };
        scene.lights = LightSet::build(&mut scene);
        if scene.lights.is_empty() {
            return Err(SceneError::NoLight);
        }
        Ok(scene)
    }

    pub fn material_index(&self, name: &str) -> Option<usize> {
        self.material_names.iter().position(|n| n == name)
    }

    /// Replaces a material (as the inspector does) and rebuilds the light
    /// set, since the emission may have changed. A change that leaves the
    /// scene without light is refused and the old material kept.
    pub fn set_material(&mut self, index: usize, m: Material) -> Result<(), SceneError> {
        if let Some(field) = m.invalid_field() {
            return Err(SceneError::InvalidMaterial {
                name: self.material_names[index].clone(),
                field,
            });
        }
        let old = std::mem::replace(&mut self.materials[index], m);
        let lights = LightSet::build(self);
        if lights.is_empty() {
            self.materials[index] = old;
            self.lights = LightSet::build(self);
            return Err(SceneError::NoLight);
        }
        self.lights = lights;
        Ok(())
    }
}
