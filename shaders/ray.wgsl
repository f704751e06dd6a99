// Mirror of glint-core::ray: rays, hits, and their intersection with
// spheres and Möller–Trumbore triangles.

struct Ray {
    origin: vec3<f32>,
    dir: vec3<f32>,
}

struct Hit {
    t: f32,
    // 0: none, 1: sphere, 2: triangle
    kind: u32,
    index: u32,
    b1: f32,
    b2: f32,
    // Its instance (glint-core's Instance), or NO_INSTANCE.
    instance: u32,
}

const NO_INSTANCE: u32 = 0xffffffffu;

fn no_hit() -> Hit {
    return Hit(0.0, 0u, 0u, 0.0, 0.0, NO_INSTANCE);
}

// t of the nearest intersection in (t_min, t_max), or -1.
fn intersect_sphere(ray: Ray, s: Sphere, t_min: f32, t_max: f32) -> f32 {
    let oc = ray.origin - s.center;
    let b = dot3(oc, ray.dir);
    let perp = oc - b * ray.dir;
    let disc = s.radius * s.radius - length_sq3(perp);
    if (disc < 0.0) {
        return -1.0;
    }
    var sign = -1.0;
    if (b >= 0.0) {
        sign = 1.0;
    }
    let q = -b - sign * sqrt(disc);
    let cc = length_sq3(oc) - s.radius * s.radius;
    var t0 = q;
    var t1 = q;
    if (q != 0.0) {
        t1 = cc / q;
    }
    if (t0 > t1) {
        let tmp = t0;
        t0 = t1;
        t1 = tmp;
    }
    if (t0 > t_min && t0 < t_max) {
        return t0;
    }
    if (t1 > t_min && t1 < t_max) {
        return t1;
    }
    return -1.0;
}

// (t, b1, b2) or t = -1.
fn intersect_triangle(ray: Ray, tri: Triangle, t_min: f32, t_max: f32) -> vec3<f32> {
    let e1 = tri.p1 - tri.p0;
    let e2 = tri.p2 - tri.p0;
    let pv = cross3(ray.dir, e2);
    let det = dot3(e1, pv);
    let miss = vec3<f32>(-1.0, 0.0, 0.0);
    if (abs(det) < 1.0e-20) {
        return miss;
    }
    let inv = 1.0 / det;
    let tv = ray.origin - tri.p0;
    let b1 = dot3(tv, pv) * inv;
    if (!(b1 >= 0.0 && b1 <= 1.0)) {
        return miss;
    }
    let qv = cross3(tv, e1);
    let b2 = dot3(ray.dir, qv) * inv;
    if (b2 < 0.0 || b1 + b2 > 1.0) {
        return miss;
    }
    let t = dot3(e2, qv) * inv;
    if (t > t_min && t < t_max) {
        return vec3<f32>(t, b1, b2);
    }
    return miss;
}
