//! glint's studio environment: the light a glTF asset is shown under when
//! the user names no other, as the glTF viewers light every asset (the
//! Khronos Sample Viewer, model-viewer and three.js with their neutral
//! studio maps, Blender's material preview). It is procedural, in the way
//! of three.js's `RoomEnvironment`: a neutral grey gradient, linear in
//! the height of the direction (bright above, darker below, so a surface facing up reads brighter than one facing
//! down) and soft boxes, rectangular area lights with soft edges, that
//! give metals and glossy surfaces highlights to reflect:
//!
//! - a **key** box up and to the left of the framing camera (which looks
//!   down −Z from +Z), where glint's studio rig puts its key light;
//! - a **fill** box, dimmer, low on the right;
//! - a broad **top** panel overhead;
//! - a **rim** strip behind and above the asset (42° up, above the
//!   framing camera's view), for its silhouette on metals.
//!
//! The map is grey (equal RGB), so an asset's colours are its own. Its
//! strength is set so that a white Lambertian surface facing the camera
//! shows about its albedo at exposure 0 (`a_white_wall_facing_the_camera_shows_about_its_albedo`
//! measures it by quadrature). It is an [`EnvironmentMap`] like any other
//! (sampled by luminance, mirrored on the GPU); `[environment] file =
//! "studio"` or `--env studio` names it.

use glam::Vec3;
use std::f32::consts::PI;

use super::{Environment, EnvironmentMap};

/// The name that picks the studio environment where a map file is named
/// (`[environment] file`, `--env`), and the map's [`EnvironmentMap::source`].
pub const STUDIO_ENVIRONMENT_NAME: &str = "studio";

/// The map's size: 512 × 256 texels, 0.7° each, fine enough for the soft
/// boxes' edges (several texels wide) to read as soft in a mirror.
const WIDTH: u32 = 512;
const HEIGHT: u32 = 256;

/// The gradient: radiance straight up, at the horizon and straight down.
const ZENITH: f32 = 0.55;
const HORIZON: f32 = 0.4;
const NADIR: f32 = 0.12;

/// A rectangular soft box seen from the origin: its centre direction, its
/// half-widths as tangents of the half-angles (along the box's right and
/// up), its radiance, and the width of its soft edge (in the same tangent
/// units).
struct SoftBox {
    towards: Vec3,
    half_tan: [f32; 2],
    radiance: f32,
    edge: f32,
}

/// The four boxes, placed about the framing camera's view (−Z from +Z).
fn boxes() -> [SoftBox; 4] {
    [
        SoftBox {
            towards: Vec3::new(-1.0, 1.2, 1.3),
            half_tan: [0.28, 0.2],
            radiance: 9.0,
            edge: 0.06,
        },
        SoftBox {
            towards: Vec3::new(1.3, 0.35, 1.0),
            half_tan: [0.2, 0.3],
            radiance: 3.0,
            edge: 0.06,
        },
        SoftBox {
            towards: Vec3::Y,
            half_tan: [0.45, 0.45],
            radiance: 2.5,
            edge: 0.15,
        },
        SoftBox {
            towards: Vec3::new(0.0, 0.9, -1.0),
            half_tan: [0.6, 0.08],
            radiance: 4.0,
            edge: 0.03,
        },
    ]
}

impl SoftBox {
    /// How much of the box is seen along unit `d`: 1 inside, 0 outside, a
    /// smoothstep across the edge.
    fn coverage(&self, d: Vec3) -> f32 {
        let c = self.towards.normalize();
        let cos = d.dot(c);
        if cos <= 0.0 {
            return 0.0;
        }
        let helper = if c.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
        let right = helper.cross(c).normalize();
        let up = c.cross(right);
        let inside = |t: f32, half: f32| {
            let x = ((half - t.abs()) / self.edge).clamp(-0.5, 0.5) + 0.5;
            x * x * (3.0 - 2.0 * x)
        };
        inside(d.dot(right) / cos, self.half_tan[0]) * inside(d.dot(up) / cos, self.half_tan[1])
    }
}

/// The studio's radiance along unit direction `d`: the gradient plus the
/// soft boxes.
pub fn studio_radiance(d: Vec3) -> f32 {
    let y = d.y.clamp(-1.0, 1.0);
    let sky = if y >= 0.0 {
        HORIZON + (ZENITH - HORIZON) * y
    } else {
        HORIZON + (NADIR - HORIZON) * (-y)
    };
    sky + boxes()
        .iter()
        .map(|b| b.radiance * b.coverage(d))
        .sum::<f32>()
}

/// The direction of texel `(i, j)`'s centre in a `w × h` map
/// ([`super::environment_map`]'s convention, unturned).
fn texel_direction(i: u32, j: u32, w: u32, h: u32) -> Vec3 {
    let theta = PI * (j as f32 + 0.5) / h as f32;
    let phi = 2.0 * PI * ((i as f32 + 0.5) / w as f32 - 0.5);
    Vec3::new(
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    )
}

/// The studio environment, untinted and unturned: what a glTF file gets
/// by default and `--env studio` asks for.
pub fn studio_environment() -> Environment {
    Environment {
        radiance: Vec3::ONE,
        map: Some(studio_map(0.0)),
    }
}

/// The studio environment as a map, turned by `rotate_deg` about +Y
/// (texel centres in the map's convention, [`super::environment_map`]).
pub fn studio_map(rotate_deg: f32) -> EnvironmentMap {
    let texels = (0..HEIGHT)
        .flat_map(|j| {
            (0..WIDTH).map(move |i| [studio_radiance(texel_direction(i, j, WIDTH, HEIGHT)); 3])
        })
        .collect();
    EnvironmentMap::new(
        WIDTH,
        HEIGHT,
        texels,
        rotate_deg,
        STUDIO_ENVIRONMENT_NAME.into(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Irradiance on a surface of normal `n` from the map (midpoint
    /// quadrature over its texels, each of solid angle `sin θ Δθ Δφ`).
    fn irradiance(map: &EnvironmentMap, n: Vec3) -> f64 {
        let (w, h) = (map.width, map.height);
        let mut e = 0.0f64;
        for j in 0..h {
            let theta = PI * (j as f32 + 0.5) / h as f32;
            for i in 0..w {
                let cos = texel_direction(i, j, w, h).dot(n).max(0.0);
                let omega = theta.sin() * (PI / h as f32) * (2.0 * PI / w as f32);
                e += f64::from(map.texels[(j * w + i) as usize][0] * cos * omega);
            }
        }
        e
    }

    /// The strength the module promises: a white Lambertian wall facing
    /// the framing camera (+Z) shows radiance E/π between 0.7 and 1.3 (its
    /// albedo, give or take a third of a stop), so an asset reads at
    /// exposure 0 as in a viewer; one facing up is brighter than one
    /// facing down (the gradient and the top panel), and the key side
    /// (−X) brighter than the fill side (+X). Measured: +Z 0.93, +Y 1.54,
    /// −Y 0.21, −X 0.75, +X 0.62.
    #[test]
    fn a_white_wall_facing_the_camera_shows_about_its_albedo() {
        let map = studio_map(0.0);
        let shown = |n: Vec3| irradiance(&map, n) / std::f64::consts::PI;
        let (front, up, down) = (shown(Vec3::Z), shown(Vec3::Y), shown(Vec3::NEG_Y));
        let (key_side, fill_side) = (shown(Vec3::NEG_X), shown(Vec3::X));
        eprintln!("+Z {front:.2}, +Y {up:.2}, −Y {down:.2}, −X {key_side:.2}, +X {fill_side:.2}");
        assert!((0.7..1.3).contains(&front), "facing the camera: {front}");
        assert!(up > front && front > down, "{up} {front} {down}");
        assert!(key_side > fill_side, "{key_side} {fill_side}");
    }

    /// The soft boxes are where the module says (a mirror sees the key up
    /// and to the left of the camera), bright against the gradient, and
    /// their edges are soft: between inside and outside the radiance takes
    /// intermediate values.
    #[test]
    fn the_soft_boxes_stand_where_they_are_placed() {
        let key = Vec3::new(-1.0, 1.2, 1.3).normalize();
        assert!(studio_radiance(key) > 9.0, "{}", studio_radiance(key));
        assert!(studio_radiance(Vec3::new(1.0, 0.0, -0.3).normalize()) < 0.5);
        let samples: Vec<f32> = (0..200)
            .map(|k| {
                let a = -0.5 + k as f32 / 200.0;
                let right = Vec3::Y.cross(key).normalize();
                studio_radiance((key + a * right).normalize())
            })
            .collect();
        assert!(
            samples.iter().any(|&l| l > 2.0 && l < 7.0),
            "no soft edge: {samples:?}"
        );
        let map = studio_map(0.0);
        assert!(
            map.texels
                .iter()
                .all(|t| t[0].is_finite() && t[0] > 0.0 && t[0] == t[1] && t[1] == t[2])
        );
    }
}
