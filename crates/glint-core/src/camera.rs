//! A pinhole camera with glTF's conventions: it looks down its local −Z with
//! +Y up and +X right; `yfov` spans the image's rows.

use glam::{Mat4, Vec3};
use serde::{Deserialize, Serialize};

use crate::ray::Ray;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    pub position: Vec3,
    /// Unit vectors of the camera frame in world space.
    pub forward: Vec3,
    pub up: Vec3,
    pub right: Vec3,
    /// Vertical field of view, radians.
    pub yfov: f32,
    /// Width / height the camera was made for (the default image shape).
    pub aspect: f32,
}

impl Camera {
    /// A camera at `position` looking at `target`, with `up` orthogonalised.
    pub fn look_at(position: Vec3, target: Vec3, up: Vec3, yfov: f32, aspect: f32) -> Option<Self> {
        Self::from_axes(position, target - position, up, yfov, aspect)
    }

    /// The camera of a glTF node with world matrix `m`: local −Z forward,
    /// +Y up, +X right.
    pub fn from_world_matrix(m: &Mat4, yfov: f32, aspect: f32) -> Option<Self> {
        let position = m.transform_point3(Vec3::ZERO);
        Self::from_axes(
            position,
            m.transform_vector3(-Vec3::Z),
            m.transform_vector3(Vec3::Y),
            yfov,
            aspect,
        )
    }

    /// An orthonormal right-handed frame from a view direction and an up
    /// hint (`None` when they are degenerate or parallel).
    fn from_axes(
        position: Vec3,
        forward: Vec3,
        up_hint: Vec3,
        yfov: f32,
        aspect: f32,
    ) -> Option<Self> {
        let forward = forward.try_normalize()?;
        let right = forward.cross(up_hint).try_normalize()?;
        let up = right.cross(forward);
        Some(Self {
            position,
            forward,
            up,
            right,
            yfov,
            aspect,
        })
    }

    /// The primary ray through image position (u, v) in [0, 1]², u to the
    /// right and v down (row 0 is the top), for an image of `aspect` = W/H:
    /// direction `normalize((2u−1)·tan(yfov/2)·aspect·right + (1−2v)·tan(yfov/2)·up + forward)`.
    pub fn ray(&self, u: f32, v: f32, aspect: f32) -> Ray {
        let t = (0.5 * self.yfov).tan();
        let d = self.right * ((2.0 * u - 1.0) * t * aspect)
            + self.up * ((1.0 - 2.0 * v) * t)
            + self.forward;
        Ray {
            origin: self.position,
            dir: d.normalize(),
        }
    }
}
