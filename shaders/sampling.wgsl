// Mirror of glint-core::sampling: Duff et al. 2017's frame and the warps.

struct Frame {
    t: vec3<f32>,
    b: vec3<f32>,
    n: vec3<f32>,
}

fn frame_from_normal(n: vec3<f32>) -> Frame {
    var sign = -1.0;
    if (n.z >= 0.0) {
        sign = 1.0;
    }
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    let t = vec3<f32>(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    let bb = vec3<f32>(b, sign + n.y * n.y * a, -n.y);
    return Frame(t, bb, n);
}

fn frame_to_world(f: Frame, v: vec3<f32>) -> vec3<f32> {
    return f.t * v.x + f.b * v.y + f.n * v.z;
}

fn frame_to_local(f: Frame, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot3(v, f.t), dot3(v, f.b), dot3(v, f.n));
}

fn sample_cosine_hemisphere(u1: f32, u2: f32) -> vec3<f32> {
    let cos_t = sqrt(1.0 - u1);
    let sin_t = sqrt(u1);
    let phi = TWO_PI * u2;
    let sc = sin_cos_glint(phi);
    return vec3<f32>(sin_t * sc.y, sin_t * sc.x, cos_t);
}

fn sample_uniform_cone(u1: f32, u2: f32, one_minus_cos_max: f32) -> vec3<f32> {
    let one_minus_cos = u1 * one_minus_cos_max;
    let cos_t = 1.0 - one_minus_cos;
    let sin_t = sqrt(max(one_minus_cos * (2.0 - one_minus_cos), 0.0));
    let phi = TWO_PI * u2;
    let sc = sin_cos_glint(phi);
    return vec3<f32>(sin_t * sc.y, sin_t * sc.x, cos_t);
}

fn sample_uniform_sphere(u1: f32, u2: f32) -> vec3<f32> {
    let z = 1.0 - 2.0 * u1;
    let r = sqrt(max(1.0 - z * z, 0.0));
    let phi = TWO_PI * u2;
    let sc = sin_cos_glint(phi);
    return vec3<f32>(r * sc.y, r * sc.x, z);
}

fn sample_uniform_triangle(u1: f32, u2: f32) -> vec2<f32> {
    let su = sqrt(u1);
    return vec2<f32>(1.0 - su, u2 * su);
}
