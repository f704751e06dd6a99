// Mirror of glint-core::light::sphere: a direction uniform in the cone an
// emissive sphere subtends, pdf 1 / (2π (1 − cos θmax)) in solid angle.

override HAS_SPHERE_LIGHTS: bool = (LIGHT_KINDS & (1u << LIGHT_SPHERE)) != 0u;

// (1 − cos θmax, axis, distance to the centre); not valid from inside.
struct Cone {
    one_minus_cos: f32,
    axis: vec3<f32>,
    dist: f32,
    valid: bool,
}

fn sphere_cone(p: vec3<f32>, c: vec3<f32>, r: f32) -> Cone {
    let d = c - p;
    let d2 = length_sq3(d);
    if (d2 <= r * r) {
        return Cone(0.0, vec3<f32>(0.0), 0.0, false);
    }
    let dist = sqrt(d2);
    let sin2 = r * r / d2;
    let cos_t = sqrt(max(1.0 - sin2, 0.0));
    return Cone(sin2 / (1.0 + cos_t), d / dist, dist, true);
}

fn sample_sphere_light(s: Sphere, e: vec3<f32>, pmf: f32, p: vec3<f32>, u: vec2<f32>) -> LightSample {
    let cone = sphere_cone(p, s.center, s.radius);
    if (!cone.valid) {
        return no_light_sample();
    }
    let frame = frame_from_normal(cone.axis);
    let wi = frame_to_world(frame, sample_uniform_cone(u.x, u.y, cone.one_minus_cos));
    var dist = intersect_sphere(Ray(p, wi), s, 0.0, f32_inf());
    if (dist < 0.0) {
        dist = cone.dist - s.radius;
    }
    let pdf = pmf / (TWO_PI * cone.one_minus_cos);
    return LightSample(wi, dist, e, pdf, true, false);
}

fn pdf_sphere_light(s: Sphere, pmf: f32, p: vec3<f32>) -> f32 {
    let cone = sphere_cone(p, s.center, s.radius);
    if (!cone.valid) {
        return 0.0;
    }
    return pmf / (TWO_PI * cone.one_minus_cos);
}
