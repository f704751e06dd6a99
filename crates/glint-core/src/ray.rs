//! Rays and their intersection with spheres and triangles (the scene's
//! nearest hit and shadow test are in `scene.rs`).

use glam::Vec3;

use crate::geometry::{Sphere, Triangle};

#[derive(Clone, Copy, Debug)]
pub struct Ray {
    pub origin: Vec3,
    pub dir: Vec3,
}

/// What a ray hit: the primitive, its distance and barycentrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HitKind {
    Sphere(u32),
    Triangle(u32),
}

/// Marks a hit on a triangle of the scene's own (world-space) geometry in
/// [`Hit::instance`].
pub const NO_INSTANCE: u32 = u32::MAX;

#[derive(Clone, Copy, Debug)]
pub struct Hit {
    pub t: f32,
    pub kind: HitKind,
    /// Barycentrics (b1, b2) of a triangle hit.
    pub b1: f32,
    pub b2: f32,
    /// The instance whose mesh the triangle belongs to
    /// ([`crate::instance::Instance`]), or [`NO_INSTANCE`].
    pub instance: u32,
}

/// The shading frame at a hit.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    pub p: Vec3,
    /// Geometric normal, unit, as stored (front side of the primitive).
    pub ng: Vec3,
    /// Shading normal, unit, on the same side as `ng`.
    pub ns: Vec3,
    /// The clear coat's shading normal, unit, on the same side as `ng`
    /// (KHR_materials_clearcoat's), or `ZERO` where it is `ns`.
    pub nc: Vec3,
    pub material: u32,
    pub light: u32,
    pub double_sided: bool,
}

/// Ray–sphere intersection, the nearest t in (t_min, t_max), with the
/// numerically robust quadratic of pbrt-v4 §6.2.2 (b² − 4ac computed from
/// the distance to the chord's midpoint).
pub fn intersect_sphere(ray: &Ray, s: &Sphere, t_min: f32, t_max: f32) -> Option<f32> {
    let c = Vec3::from(s.center);
    let oc = ray.origin - c;
    let b = oc.dot(ray.dir);
    let perp = oc - b * ray.dir;
    let disc = s.radius * s.radius - perp.length_squared();
    if disc < 0.0 {
        return None;
    }
    let sign = if b >= 0.0 { 1.0 } else { -1.0 };
    let q = -b - sign * disc.sqrt();
    let cc = oc.length_squared() - s.radius * s.radius;
    let (mut t0, mut t1) = (q, if q != 0.0 { cc / q } else { q });
    if t0 > t1 {
        std::mem::swap(&mut t0, &mut t1);
    }
    if t0 > t_min && t0 < t_max {
        Some(t0)
    } else if t1 > t_min && t1 < t_max {
        Some(t1)
    } else {
        None
    }
}

/// Möller–Trumbore ray–triangle intersection: (t, b1, b2).
pub fn intersect_triangle(
    ray: &Ray,
    tri: &Triangle,
    t_min: f32,
    t_max: f32,
) -> Option<(f32, f32, f32)> {
    let [p0, p1, p2] = tri.vertices();
    let e1 = p1 - p0;
    let e2 = p2 - p0;
    let pv = ray.dir.cross(e2);
    let det = e1.dot(pv);
    if det.abs() < 1e-20 {
        return None;
    }
    let inv = 1.0 / det;
    let tv = ray.origin - p0;
    let b1 = tv.dot(pv) * inv;
    if !(0.0..=1.0).contains(&b1) {
        return None;
    }
    let qv = tv.cross(e1);
    let b2 = ray.dir.dot(qv) * inv;
    if b2 < 0.0 || b1 + b2 > 1.0 {
        return None;
    }
    let t = e2.dot(qv) * inv;
    if t > t_min && t < t_max {
        Some((t, b1, b2))
    } else {
        None
    }
}
