//! Instances: placements of a mesh stored once ([`crate::bvh::instances`]),
//! and the transforms that take rays into a mesh's frame and its surface
//! back to the world.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

use crate::geometry::Triangle;
use crate::ray::Ray;

/// One placement of an instanced mesh (a glTF mesh that several nodes
/// draw, or `EXT_mesh_gpu_instancing`): its transforms as the rows of 3×4
/// matrices, `p_world = W·[p; 1]` and `p_object = O·[p; 1]` with `O = W⁻¹`.
/// A ray is met in object space, `o' = O·[o; 1]`, `d' = O·[d; 0]` (not
/// renormalised, so that the hit's `t` is the world ray's), and the
/// surface is brought back to world space ([`Instance::world_triangle`]).
/// The mesh's triangles are stored once, already wound for the sign of
/// `det W`, so that the front face is the one glTF's winding rule names.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Instance {
    pub world_from_object: [[f32; 4]; 3],
    pub object_from_world: [[f32; 4]; 3],
    /// Its mesh's index in [`crate::bvh::instances::Instances::meshes`].
    pub mesh: u32,
    /// Its mesh's root in the GPU's node array (the packed layout of
    /// [`crate::bvh::instances::pack`]).
    pub root: u32,
    pub _pad: [u32; 2],
}

/// `M·[p; w]` for the rows `m` of a 3×4 matrix: each row's dot product with
/// `p`, plus `w` times its last column (the WGSL's `affine_apply`, the
/// same operations).
pub fn affine_apply(m: &[[f32; 4]; 3], p: Vec3, w: f32) -> Vec3 {
    let row = |r: &[f32; 4]| Vec3::new(r[0], r[1], r[2]).dot(p) + r[3] * w;
    Vec3::new(row(&m[0]), row(&m[1]), row(&m[2]))
}

impl Instance {
    /// An instance of mesh `mesh` under `world_from_object`; `None` when
    /// the transform is singular (a zero scale draws nothing) or not
    /// finite.
    pub fn new(world_from_object: Mat4, mesh: u32) -> Option<Self> {
        let inverse = world_from_object.inverse();
        if world_from_object.determinant() == 0.0 || !inverse.is_finite() {
            return None;
        }
        let rows = |m: Mat4| [0, 1, 2].map(|r| m.row(r).to_array());
        Some(Self {
            world_from_object: rows(world_from_object),
            object_from_world: rows(inverse),
            mesh,
            root: 0,
            _pad: [0; 2],
        })
    }

    /// The ray in the mesh's frame, with the same parameter `t`.
    pub fn ray_to_object(&self, ray: &Ray) -> Ray {
        Ray {
            origin: affine_apply(&self.object_from_world, ray.origin, 1.0),
            dir: affine_apply(&self.object_from_world, ray.dir, 0.0),
        }
    }

    /// A direction in the surface (a tangent) in world space: `W·[v; 0]`.
    pub fn world_vector(&self, v: Vec3) -> Vec3 {
        affine_apply(&self.world_from_object, v, 0.0)
    }

    /// A normal in world space: by the inverse transpose, `Oᵀ·n`
    /// (normalised; zero stays zero).
    pub fn world_normal(&self, n: Vec3) -> Vec3 {
        let o = &self.object_from_world;
        let col = |c: usize| Vec3::new(o[0][c], o[1][c], o[2][c]).dot(n);
        Vec3::new(col(0), col(1), col(2)).normalize_or_zero()
    }

    /// Its mesh's triangle `t` in world space: the points by `W`, the
    /// normals by `Oᵀ`, the rest as stored.
    pub fn world_triangle(&self, t: &Triangle) -> Triangle {
        let p = |v: [f32; 3]| affine_apply(&self.world_from_object, v.into(), 1.0).into();
        let n = |v: [f32; 3]| self.world_normal(v.into()).into();
        Triangle {
            p0: p(t.p0),
            p1: p(t.p1),
            p2: p(t.p2),
            n0: n(t.n0),
            n1: n(t.n1),
            n2: n(t.n2),
            ..*t
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ray::intersect_triangle;
    use glam::{Quat, vec3};

    /// A ray taken into an instance's frame meets the mesh's triangle at
    /// the world ray's t and barycentrics (to rounding), and the triangle
    /// brought back to the world is the one the transform places, with
    /// normals by the inverse transpose (checked against glam's own
    /// `inverse().transpose()` of the linear part, under a non-uniform
    /// scale where the transpose of the matrix itself would differ).
    #[test]
    fn the_object_frame_meets_what_the_world_frame_meets() {
        let xf = Mat4::from_scale_rotation_translation(
            vec3(2.0, 0.5, 1.5),
            Quat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1),
            vec3(1.0, -2.0, 0.5),
        );
        let inst = Instance::new(xf, 0).unwrap();
        let n = vec3(0.2, 0.9, -0.3).normalize();
        let t = Triangle::new(
            [
                vec3(-1.0, 0.0, -1.0),
                vec3(1.0, 0.1, -1.0),
                vec3(0.0, -0.2, 1.0),
            ],
            Some([n; 3]),
            0,
            false,
        );
        let w = inst.world_triangle(&t);
        for (a, b) in w.vertices().iter().zip(t.vertices()) {
            assert!((*a - xf.transform_point3(b)).length() < 1e-5);
        }
        let expected = (glam::Mat3::from_mat4(xf).inverse().transpose() * n).normalize();
        assert!((Vec3::from(w.n0) - expected).length() < 1e-5, "{:?}", w.n0);
        let target = (w.vertices()[0] + w.vertices()[1] + w.vertices()[2]) / 3.0;
        let origin = vec3(3.0, 4.0, 5.0);
        let ray = Ray {
            origin,
            dir: (target - origin).normalize(),
        };
        let world = intersect_triangle(&ray, &w, 0.0, f32::INFINITY).unwrap();
        let object = intersect_triangle(&inst.ray_to_object(&ray), &t, 0.0, f32::INFINITY).unwrap();
        assert!(
            (world.0 - object.0).abs() < 1e-5 * world.0,
            "{world:?} {object:?}"
        );
        assert!((world.1 - object.1).abs() < 1e-5 && (world.2 - object.2).abs() < 1e-5);
        assert!(Instance::new(Mat4::from_scale(vec3(1.0, 0.0, 1.0)), 0).is_none());
    }
}
