//! An object-to-world transform as the mesh loaders (OBJ and glTF) apply
//! it: points by the matrix, normals by its inverse transpose (normalised),
//! and the winding reversed when the determinant is negative — a mirroring
//! transform turns counter-clockwise faces clockwise, which would turn
//! front faces, and so one-sided emission, inside out.

use glam::{Mat3, Mat4, Vec3};

#[derive(Clone, Copy, Debug)]
pub struct MeshTransform {
    points: Mat4,
    normals: Mat3,
    pub flip: bool,
}

impl MeshTransform {
    pub fn new(xf: Mat4) -> Self {
        Self {
            points: xf,
            normals: Mat3::from_mat4(xf).inverse().transpose(),
            flip: xf.determinant() < 0.0,
        }
    }

    /// No transform, but the winding of a mirroring one (`flip`): how an
    /// instanced mesh is stored, in its own frame, wound for the sign of
    /// its instances' determinant ([`crate::instance::Instance`]).
    pub fn object_space(flip: bool) -> Self {
        Self {
            points: Mat4::IDENTITY,
            normals: Mat3::IDENTITY,
            flip,
        }
    }

    pub fn point(&self, p: Vec3) -> Vec3 {
        self.points.transform_point3(p)
    }

    /// A direction in the surface (a tangent): the linear part alone.
    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.points.transform_vector3(v)
    }

    pub fn normal(&self, n: Vec3) -> Vec3 {
        (self.normals * n).normalize_or_zero()
    }

    /// A face already in world space (its points through [`Self::point`],
    /// its normals through [`Self::normal`]) with the winding made
    /// counter-clockwise again under a mirroring transform.
    pub fn wind(
        &self,
        mut p: [Vec3; 3],
        mut n: Option<[Vec3; 3]>,
    ) -> ([Vec3; 3], Option<[Vec3; 3]>) {
        if self.flip {
            p.swap(1, 2);
            if let Some(n) = n.as_mut() {
                n.swap(1, 2);
            }
        }
        (p, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    /// The front face (the side `(p1 − p0) × (p2 − p0)` faces) of a
    /// transformed triangle is the side its transformed normal faces, for
    /// rotations, scales and mirrors alike: one-sided emission keeps
    /// shining the way the asset meant.
    #[test]
    fn front_faces_stay_front_under_mirrors() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let n = Vec3::Z;
        let rot = Quat::from_rotation_y(0.7);
        for (xf, mirrored) in [
            (Mat4::from_rotation_translation(rot, Vec3::ONE), false),
            (Mat4::from_scale(Vec3::new(2.0, 3.0, 0.5)), false),
            (Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)), true),
            (
                Mat4::from_scale_rotation_translation(Vec3::new(1.0, -2.0, -3.0), rot, Vec3::Y),
                false,
            ),
            (
                Mat4::from_scale_rotation_translation(Vec3::new(-1.0, -2.0, -3.0), rot, Vec3::Y),
                true,
            ),
        ] {
            let t = MeshTransform::new(xf);
            let (q, normals) = t.wind(p.map(|v| t.point(v)), Some([n; 3].map(|v| t.normal(v))));
            let front = (q[1] - q[0]).cross(q[2] - q[0]).normalize();
            let shading = normals.unwrap()[0];
            assert!(
                front.dot(shading) > 0.999,
                "{xf:?} (mirrored: {mirrored}): front face {front} against normal {shading}"
            );
            assert!((shading.length() - 1.0).abs() < 1e-6);
        }
    }
}
