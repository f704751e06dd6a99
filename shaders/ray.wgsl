// Mirror of glint-core::ray: rays, hits, spheres and Möller–Trumbore
// triangles, the scene's nearest hit and shadow test (triangles through the
// BVH of bvh.wgsl), and the surface point at a hit.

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

fn scene_intersect(ray: Ray, t_min: f32, t_max: f32) -> Hit {
    var best = Hit(0.0, 0u, 0u, 0.0, 0.0);
    var t_best = t_max;
    if (HAS_SPHERES) {
        for (var i = 0u; i < arrayLength(&spheres); i = i + 1u) {
            let t = intersect_sphere(ray, spheres[i], t_min, t_best);
            if (t >= 0.0) {
                t_best = t;
                best = Hit(t, 1u, i, 0.0, 0.0);
            }
        }
    }
    if (HAS_TRIANGLES) {
        best = bvh_intersect(ray, t_min, t_best, best);
    }
    return best;
}

fn scene_occluded(ray: Ray, t_min: f32, t_max: f32) -> bool {
    if (HAS_SPHERES) {
        for (var i = 0u; i < arrayLength(&spheres); i = i + 1u) {
            if (intersect_sphere(ray, spheres[i], t_min, t_max) >= 0.0) {
                return true;
            }
        }
    }
    if (HAS_TRIANGLES) {
        return bvh_occluded(ray, t_min, t_max);
    }
    return false;
}

struct SurfacePoint {
    p: vec3<f32>,
    ng: vec3<f32>,
    ns: vec3<f32>,
    material: u32,
    light: u32,
    double_sided: bool,
}

fn surface(ray: Ray, hit: Hit) -> SurfacePoint {
    let p = ray.origin + ray.dir * hit.t;
    if (hit.kind == 1u) {
        let s = spheres[hit.index];
        let n = normalize3(p - s.center);
        return SurfacePoint(p, n, n, s.material, s.light, false);
    }
    let t = triangles[hit.index];
    let ng = normalize3(cross3(t.p1 - t.p0, t.p2 - t.p0));
    let b0 = 1.0 - hit.b1 - hit.b2;
    let s = t.n0 * b0 + t.n1 * hit.b1 + t.n2 * hit.b2;
    let rcp = 1.0 / sqrt(dot3(s, s));
    var ns = ng;
    if (rcp < f32_inf() && rcp > 0.0) {
        ns = s * rcp;
    }
    if (dot3(ns, ng) < 0.0) {
        ns = -ns;
    }
    return SurfacePoint(p, ng, ns, t.material, t.light, t.double_sided != 0u);
}
