//! The emitters and how the integrator samples them: an emitter is chosen
//! with probability proportional to its power (area × luminance of its
//! emission), a point on a triangle uniformly by area, a direction towards a
//! sphere uniformly in the cone it subtends. Every pdf is returned in solid
//! angle at the shading point; the area-to-solid-angle conversion happens
//! once, in [`pdf_area_to_solid_angle`].

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use crate::sampling::{Frame, sample_uniform_cone, sample_uniform_triangle};
use crate::scene::{NO_LIGHT, Scene};

pub const LIGHT_TRIANGLE: u32 = 0;
pub const LIGHT_SPHERE: u32 = 1;

/// One emitter: a triangle or sphere index, its selection probability and
/// the cumulative probability up to and including it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Light {
    pub kind: u32,
    pub index: u32,
    pub pmf: f32,
    pub cdf: f32,
}

#[derive(Clone, Debug, Default)]
pub struct LightSet {
    pub lights: Vec<Light>,
}

/// Luminance weights of linear sRGB (ITU-R BT.709).
pub fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// `p_ω = p_A · d² / |cos θ_light|`: the one place where an area density
/// becomes a solid-angle density. 0 when the light is seen edge-on.
pub fn pdf_area_to_solid_angle(pdf_area: f32, dist2: f32, cos_light: f32) -> f32 {
    let c = cos_light.abs();
    if c <= 0.0 { 0.0 } else { pdf_area * dist2 / c }
}

/// A point drawn on an emitter, as seen from the shading point.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// Unit direction from the shading point to the light point.
    pub wi: Vec3,
    pub dist: f32,
    /// Radiance arriving along −wi (0 from an emitter's back).
    pub radiance: Vec3,
    /// Solid-angle pdf, including the choice of this emitter.
    pub pdf: f32,
}

impl LightSet {
    /// Collects every emissive triangle and sphere, writing each one's light
    /// index back into it.
    pub fn build(scene: &mut Scene) -> Self {
        let mut lights = Vec::new();
        let mut power = Vec::new();
        for (i, t) in scene.triangles.iter_mut().enumerate() {
            let e = scene.materials[t.material as usize].emission;
            t.light = NO_LIGHT;
            let p = luminance(e) * t.area() * if t.double_sided != 0 { 2.0 } else { 1.0 };
            if p > 0.0 {
                t.light = lights.len() as u32;
                lights.push(Light {
                    kind: LIGHT_TRIANGLE,
                    index: i as u32,
                    ..Default::default()
                });
                power.push(p);
            }
        }
        for (i, s) in scene.spheres.iter_mut().enumerate() {
            let e = scene.materials[s.material as usize].emission;
            s.light = NO_LIGHT;
            let p = luminance(e) * 4.0 * std::f32::consts::PI * s.radius * s.radius;
            if p > 0.0 {
                s.light = lights.len() as u32;
                lights.push(Light {
                    kind: LIGHT_SPHERE,
                    index: i as u32,
                    ..Default::default()
                });
                power.push(p);
            }
        }
        let total: f64 = power.iter().map(|&p| f64::from(p)).sum();
        let mut acc = 0.0f64;
        for (l, &p) in lights.iter_mut().zip(&power) {
            l.pmf = (f64::from(p) / total) as f32;
            acc += f64::from(p) / total;
            l.cdf = acc as f32;
        }
        if let Some(last) = lights.last_mut() {
            last.cdf = 1.0;
        }
        Self { lights }
    }

    pub fn is_empty(&self) -> bool {
        self.lights.is_empty()
    }

    /// The emitter for uniform `u` (binary search of the CDF).
    pub fn choose(&self, u: f32) -> Option<&Light> {
        let i = self.lights.partition_point(|l| l.cdf <= u);
        self.lights.get(i.min(self.lights.len().saturating_sub(1)))
    }

    /// Samples a direction towards an emitter from `p`.
    pub fn sample(&self, scene: &Scene, p: Vec3, u: [f32; 3]) -> Option<LightSample> {
        let light = self.choose(u[0])?;
        match light.kind {
            LIGHT_TRIANGLE => {
                let t = &scene.triangles[light.index as usize];
                let [a, b, c] = t.vertices();
                let (b0, b1) = sample_uniform_triangle(u[1], u[2]);
                let y = a * b0 + b * b1 + c * (1.0 - b0 - b1);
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
                let e = scene.materials[t.material as usize].emission;
                let pdf = light.pmf * pdf_area_to_solid_angle(1.0 / area, dist2, cos_l);
                if !(pdf > 0.0 && pdf.is_finite()) {
                    return None;
                }
                Some(LightSample {
                    wi,
                    dist,
                    radiance: if front { e } else { Vec3::ZERO },
                    pdf,
                })
            }
            _ => {
                let s = &scene.spheres[light.index as usize];
                let c = Vec3::from(s.center);
                let (one_minus_cos, axis, d_c) = sphere_cone(p, c, s.radius)?;
                let frame = Frame::from_normal(axis);
                let wi = frame.to_world(sample_uniform_cone(u[1], u[2], one_minus_cos));
                let ray = crate::ray::Ray { origin: p, dir: wi };
                let dist = crate::ray::intersect_sphere(&ray, s, 0.0, f32::INFINITY)
                    .unwrap_or(d_c - s.radius);
                let e = scene.materials[s.material as usize].emission;
                let pdf = light.pmf / (2.0 * std::f32::consts::PI * one_minus_cos);
                Some(LightSample {
                    wi,
                    dist,
                    radiance: e,
                    pdf,
                })
            }
        }
    }

    /// Solid-angle pdf with which [`LightSet::sample`] would have produced
    /// the direction from `p` that hit emitter `light` at `y` (normal `ng`).
    pub fn pdf(&self, scene: &Scene, light: u32, p: Vec3, y: Vec3, ng: Vec3) -> f32 {
        let Some(l) = self.lights.get(light as usize) else {
            return 0.0;
        };
        match l.kind {
            LIGHT_TRIANGLE => {
                let t = &scene.triangles[l.index as usize];
                let d = y - p;
                let dist2 = d.length_squared();
                let cos_l = -(d / dist2.sqrt()).dot(ng);
                l.pmf * pdf_area_to_solid_angle(1.0 / t.area(), dist2, cos_l)
            }
            _ => {
                let s = &scene.spheres[l.index as usize];
                match sphere_cone(p, Vec3::from(s.center), s.radius) {
                    Some((one_minus_cos, _, _)) => {
                        l.pmf / (2.0 * std::f32::consts::PI * one_minus_cos)
                    }
                    None => 0.0,
                }
            }
        }
    }
}

/// The cone of directions a sphere subtends from `p`: (1 − cos θmax, axis,
/// distance to the centre), or `None` from inside it. `1 − cos θmax` is
/// computed as `sin²θmax / (1 + cos θmax)` to stay exact for far spheres.
fn sphere_cone(p: Vec3, c: Vec3, r: f32) -> Option<(f32, Vec3, f32)> {
    let d = c - p;
    let d2 = d.length_squared();
    if d2 <= r * r {
        return None;
    }
    let dist = d2.sqrt();
    let sin2 = r * r / d2;
    let cos = (1.0 - sin2).max(0.0).sqrt();
    Some((sin2 / (1.0 + cos), d / dist, dist))
}
