//! An emissive triangle: a point drawn uniformly by area, its pdf converted
//! to solid angle at the shading point. Emission leaves the front face only
//! unless the triangle is double-sided. Mirrored in `shaders/light_triangle.wgsl`.

use glam::Vec3;

use super::{LightSample, Surfaces, pdf_area_to_solid_angle};
use crate::geometry::{NO_UV, Triangle};
use crate::sampling::sample_uniform_triangle;
use crate::texture::{NO_TEXTURE, Slot, interpolate_uv, textured_emission};

/// Emitted power up to the constant π: luminance × area, twice for a
/// double-sided triangle. What the power-proportional selection weighs.
pub fn power(t: &Triangle, luminance: f32) -> f32 {
    luminance * t.area() * if t.double_sided != 0 { 2.0 } else { 1.0 }
}

/// The radiance triangle `t` emits at barycentrics `(b0, b1, b2)`: its
/// material's emission, times its emissive texture there when it has one
/// ([`textured_emission`]).
pub fn triangle_emission(s: &Surfaces, t: &Triangle, b0: f32, b1: f32, b2: f32) -> Vec3 {
    let e = s.materials[t.material as usize].emission;
    match s.material_textures.get(t.material as usize) {
        Some(mt) if t.uvs != NO_UV && mt.slot(Slot::Emissive) != NO_TEXTURE => {
            let row = s.triangle_uvs.row(t.uvs, mt.row(Slot::Emissive));
            let uv = interpolate_uv(&row, b0, b1, b2);
            textured_emission(s.textures, mt, uv, e)
        }
        _ => e,
    }
}

/// A point `y = a·b0 + b·b1 + c·b2` (`b2 = 1 − b0 − b1`) uniform on the
/// triangle, seen from `p`, with the radiance it emits there
/// ([`triangle_emission`]: a texture varies it, the density
/// stays uniform by area); `pmf` is the probability with which it was
/// selected.
pub fn sample(s: &Surfaces, t: &Triangle, pmf: f32, p: Vec3, u: [f32; 2]) -> Option<LightSample> {
    let [a, b, c] = t.vertices();
    let (b0, b1) = sample_uniform_triangle(u[0], u[1]);
    let b2 = 1.0 - b0 - b1;
    let y = a * b0 + b * b1 + c * b2;
    let d = y - p;
    let dist2 = d.length_squared();
    let dist = dist2.sqrt();
    if !(dist > 0.0) {
        return None;
    }
    let wi = d / dist;
    let an = t.area_normal();
    let area = 0.5 * an.length();
    let ng = an / (2.0 * area);
    let cos_l = -wi.dot(ng);
    let front = cos_l > 0.0 || t.double_sided != 0;
    let pdf = pmf * pdf_area_to_solid_angle(1.0 / area, dist2, cos_l);
    if !(pdf > 0.0 && pdf.is_finite()) {
        return None;
    }
    Some(LightSample {
        wi,
        dist,
        radiance: if front {
            triangle_emission(s, t, b0, b1, b2)
        } else {
            Vec3::ZERO
        },
        pdf,
        delta: false,
    })
}

/// The solid-angle pdf of [`sample`] for the direction from `p` that hit
/// the triangle at `y` with geometric normal `ng`.
pub fn pdf(t: &Triangle, pmf: f32, p: Vec3, y: Vec3, ng: Vec3) -> f32 {
    let d = y - p;
    let dist2 = d.length_squared();
    let cos_l = -(d / dist2.sqrt()).dot(ng);
    pmf * pdf_area_to_solid_angle(1.0 / t.area(), dist2, cos_l)
}
