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
    /// Half the height of an orthographic camera's view (glTF's `ymag`),
    /// in scene units; 0 for a perspective camera.
    pub ortho_half_height: f32,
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
            ortho_half_height: 0.0,
        })
    }

    /// This camera as an orthographic one whose view is `2·half_height`
    /// high (and `aspect` times that wide); its `yfov` stays for framing
    /// and orbiting.
    pub fn orthographic(self, half_height: f32) -> Self {
        Self {
            ortho_half_height: half_height,
            ..self
        }
    }

    /// The primary ray through image position (u, v) in [0, 1]², u to the
    /// right and v down (row 0 is the top), for an image of `aspect` = W/H:
    /// direction `normalize((2u−1)·tan(yfov/2)·aspect·right + (1−2v)·tan(yfov/2)·up + forward)`;
    /// for an orthographic camera of half height h, from
    /// `position + (2u−1)·h·aspect·right + (1−2v)·h·up` along `forward`
    /// (glTF 2.0 §3.10.3's orthographic projection).
    pub fn ray(&self, u: f32, v: f32, aspect: f32) -> Ray {
        let h = self.ortho_half_height;
        if h > 0.0 {
            let origin = self.position
                + self.right * ((2.0 * u - 1.0) * h * aspect)
                + self.up * ((1.0 - 2.0 * v) * h);
            return Ray {
                origin,
                dir: self.forward,
            };
        }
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

/// The inspector's camera controls: the camera on a sphere about a
/// `target`, at `distance`, turned by `yaw` about +Y (0: on the target's
/// +Z side, looking along −Z, as the framing camera) and raised by `pitch`
/// (radians, kept within ±89° so that +Y stays up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    pub target: Vec3,
    pub distance: f32,
    pub yaw: f32,
    pub pitch: f32,
    pub yfov: f32,
    pub aspect: f32,
    /// An orthographic camera's half height per unit of `distance` (0 for
    /// a perspective one), so that zooming scales its view.
    pub ortho_per_distance: f32,
}

const PITCH_LIMIT: f32 = 89.0 * std::f32::consts::PI / 180.0;

impl Orbit {
    /// The orbit through `camera`'s position about the point of its view
    /// axis nearest `center` (the scene's centre), so that the first move
    /// starts from the view the user sees.
    pub fn around(camera: &Camera, center: Vec3) -> Self {
        let f = camera.forward;
        let along = (center - camera.position).dot(f);
        let distance = if along > 1e-6 {
            along
        } else {
            (center - camera.position).length().max(1e-3)
        };
        Self {
            target: camera.position + f * distance,
            distance,
            yaw: (-f.x).atan2(-f.z),
            pitch: (-f.y)
                .clamp(-1.0, 1.0)
                .asin()
                .clamp(-PITCH_LIMIT, PITCH_LIMIT),
            yfov: camera.yfov,
            aspect: camera.aspect,
            ortho_per_distance: camera.ortho_half_height / distance,
        }
    }

    /// The camera this orbit places: at `target + distance · (cos p sin y,
    /// sin p, cos p cos y)`, looking at the target with +Y up.
    pub fn camera(&self) -> Option<Camera> {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let offset = Vec3::new(cp * sy, sp, cp * cy) * self.distance;
        Camera::look_at(
            self.target + offset,
            self.target,
            Vec3::Y,
            self.yfov,
            self.aspect,
        )
        .map(|c| c.orthographic(self.ortho_per_distance * self.distance))
    }

    /// Turns the camera about the target (radians).
    pub fn rotate(&mut self, d_yaw: f32, d_pitch: f32) {
        self.yaw = (self.yaw + d_yaw).rem_euclid(std::f32::consts::TAU);
        self.pitch = (self.pitch + d_pitch).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    }

    /// Moves target and camera in the view plane by `(dx, dy)` view heights
    /// at the target's distance (right and up on screen).
    pub fn pan(&mut self, dx: f32, dy: f32) {
        if let Some(c) = self.camera() {
            let height = 2.0 * self.distance * (0.5 * self.yfov).tan();
            self.target += (c.right * dx + c.up * dy) * height;
        }
    }

    /// Moves towards the target by `factor` (< 1 closer, > 1 away).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(1e-4, 1e7);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-4
    }

    /// An orthographic camera's rays all travel along its view and start
    /// on the view rectangle: ±h·aspect across, ±h up (glTF's xmag and
    /// ymag), the corners of the image at its corners; its orbit keeps it
    /// orthographic and zooming scales the rectangle with the distance.
    #[test]
    fn orthographic_rays_are_parallel_from_the_view_rectangle() {
        let cam = Camera::look_at(
            Vec3::new(1.0, 2.0, 5.0),
            Vec3::new(1.0, 2.0, 0.0),
            Vec3::Y,
            0.8,
            2.0,
        )
        .unwrap()
        .orthographic(0.5);
        for (u, v, want) in [
            (0.0, 0.0, Vec3::new(-1.0, 0.5, 0.0)),
            (1.0, 1.0, Vec3::new(1.0, -0.5, 0.0)),
            (0.5, 0.5, Vec3::ZERO),
        ] {
            let r = cam.ray(u, v, 2.0);
            assert_eq!(r.dir, cam.forward);
            assert!(close(r.origin - cam.position, want), "{:?}", r.origin);
        }
        let mut o = Orbit::around(&cam, Vec3::new(1.0, 2.0, 0.0));
        assert_eq!(o.camera().unwrap().ortho_half_height, 0.5);
        o.zoom(2.0);
        assert!((o.camera().unwrap().ortho_half_height - 1.0).abs() < 1e-6);
    }

    /// An orbit made from a camera gives that camera back; turning by a
    /// quarter about +Y moves it from +Z to +X of the target, still
    /// looking at it; pitch stops short of the pole; pan moves the target
    /// by view heights along the screen axes; zoom scales the distance.
    #[test]
    fn orbit_round_trips_turns_pans_and_zooms() {
        let cam = Camera::look_at(
            Vec3::new(0.0, 1.0, 4.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::Y,
            0.8,
            1.5,
        )
        .unwrap();
        let mut o = Orbit::around(&cam, Vec3::new(0.3, 1.0, 0.0));
        assert!(close(o.target, Vec3::new(0.0, 1.0, 0.0)), "{:?}", o.target);
        let back = o.camera().unwrap();
        assert!(close(back.position, cam.position) && close(back.forward, cam.forward));
        o.rotate(std::f32::consts::FRAC_PI_2, 0.0);
        let c = o.camera().unwrap();
        assert!(
            close(c.position, Vec3::new(4.0, 1.0, 0.0)),
            "{:?}",
            c.position
        );
        assert!(close(c.forward, Vec3::NEG_X));
        o.rotate(0.0, 10.0);
        let top = o.camera().unwrap();
        assert!(top.forward.y < -0.99 && top.up.is_finite());
        let mut p = Orbit::around(&cam, Vec3::new(0.0, 1.0, 0.0));
        p.pan(0.5, 0.0);
        let height = 2.0 * 4.0 * (0.4f32).tan();
        assert!(
            close(p.target, Vec3::new(0.5 * height, 1.0, 0.0)),
            "{:?}",
            p.target
        );
        p.zoom(0.5);
        assert!((p.distance - 2.0).abs() < 1e-5);
    }
}
