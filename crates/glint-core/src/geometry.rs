//! The primitives a scene is made of, as flat `#[repr(C)]` structs that the
//! GPU uploads as they are: triangles and spheres. A leaf module: rays,
//! the BVH, lights and the scene build on it.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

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
