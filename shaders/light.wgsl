// Mirror of glint-core::light: an emitter chosen by power (binary search of
// the CDF), a point uniform by area on a triangle, a direction uniform in the
// cone a sphere subtends; pdfs in solid angle, converted in one place.

fn pdf_area_to_solid_angle(pdf_area: f32, dist2: f32, cos_light: f32) -> f32 {
    let c = abs(cos_light);
    if (c <= 0.0) {
        return 0.0;
    }
    return pdf_area * dist2 / c;
}

fn choose_light(u: f32) -> u32 {
    let n = arrayLength(&lights);
    var lo = 0u;
    var hi = n;
    while (lo < hi) {
        let mid = (lo + hi) / 2u;
        if (lights[mid].cdf <= u) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    return min(lo, n - 1u);
}

struct LightSample {
    wi: vec3<f32>,
    dist: f32,
    radiance: vec3<f32>,
    pdf: f32,
    valid: bool,
}

// (1 − cos θmax, axis, distance to the centre); w < 0 from inside.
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

fn no_light_sample() -> LightSample {
    return LightSample(vec3<f32>(0.0), 0.0, vec3<f32>(0.0), 0.0, false);
}

fn sample_light(p: vec3<f32>, u: vec3<f32>) -> LightSample {
    let light = lights[choose_light(u.x)];
    if (light.kind == LIGHT_TRIANGLE) {
        if (!HAS_TRIANGLE_LIGHTS) {
            return no_light_sample();
        }
        let t = triangles[light.index];
        let bc = sample_uniform_triangle(u.y, u.z);
        let y = t.p0 * bc.x + t.p1 * bc.y + t.p2 * (1.0 - bc.x - bc.y);
        let d = y - p;
        let dist2 = length_sq3(d);
        let dist = sqrt(dist2);
        if (!(dist > 0.0)) {
            return no_light_sample();
        }
        let wi = d / dist;
        let an = cross3(t.p1 - t.p0, t.p2 - t.p0);
        let area = 0.5 * length3(an);
        let ng = an / (2.0 * area);
        let cos_l = -dot3(wi, ng);
        let front = cos_l > 0.0 || t.double_sided != 0u;
        let e = materials[t.material].emission;
        let pdf = light.pmf * pdf_area_to_solid_angle(1.0 / area, dist2, cos_l);
        if (!(pdf > 0.0 && pdf < f32_inf())) {
            return no_light_sample();
        }
        var radiance = vec3<f32>(0.0);
        if (front) {
            radiance = e;
        }
        return LightSample(wi, dist, radiance, pdf, true);
    }
    if (!HAS_SPHERE_LIGHTS) {
        return no_light_sample();
    }
    let s = spheres[light.index];
    let cone = sphere_cone(p, s.center, s.radius);
    if (!cone.valid) {
        return no_light_sample();
    }
    let frame = frame_from_normal(cone.axis);
    let wi = frame_to_world(frame, sample_uniform_cone(u.y, u.z, cone.one_minus_cos));
    var dist = intersect_sphere(Ray(p, wi), s, 0.0, f32_inf());
    if (dist < 0.0) {
        dist = cone.dist - s.radius;
    }
    let e = materials[s.material].emission;
    let pdf = light.pmf / (TWO_PI * cone.one_minus_cos);
    return LightSample(wi, dist, e, pdf, true);
}

fn pdf_light(light_index: u32, p: vec3<f32>, y: vec3<f32>, ng: vec3<f32>) -> f32 {
    let l = lights[light_index];
    if (l.kind == LIGHT_TRIANGLE) {
        let t = triangles[l.index];
        let d = y - p;
        let dist2 = length_sq3(d);
        let cos_l = -dot3(d / sqrt(dist2), ng);
        let area = 0.5 * length3(cross3(t.p1 - t.p0, t.p2 - t.p0));
        return l.pmf * pdf_area_to_solid_angle(1.0 / area, dist2, cos_l);
    }
    let s = spheres[l.index];
    let cone = sphere_cone(p, s.center, s.radius);
    if (!cone.valid) {
        return 0.0;
    }
    return l.pmf / (TWO_PI * cone.one_minus_cos);
}
