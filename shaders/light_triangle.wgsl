// Mirror of glint-core::light::triangle: a point uniform by area on an
// emissive triangle, its pdf converted to solid angle; front face only
// unless double-sided.

override HAS_TRIANGLE_LIGHTS: bool = (LIGHT_KINDS & (1u << LIGHT_TRIANGLE)) != 0u;

// light::triangle::triangle_emission: the material's emission, times its emissive
// texture at barycentrics (b0, b1, b2) when it has one.
fn triangle_emission(t: Triangle, b0: f32, b1: f32, b2: f32) -> vec3<f32> {
    let e = materials[t.material].emission;
    if (!HAS_TEXTURES || t.uvs == NO_UV) {
        return e;
    }
    let mt = material_textures[t.material];
    if (mt.slots[SLOT_EMISSIVE] == NO_TEXTURE) {
        return e;
    }
    let uv = interpolate_uv(triangle_uv_row(t.uvs, material_row(mt, SLOT_EMISSIVE)), b0, b1, b2);
    return textured_emission(mt, uv, e);
}

fn sample_triangle_light(t: Triangle, pmf: f32, p: vec3<f32>, u: vec2<f32>) -> LightSample {
    let bc = sample_uniform_triangle(u.x, u.y);
    let b2 = 1.0 - bc.x - bc.y;
    let y = t.p0 * bc.x + t.p1 * bc.y + t.p2 * b2;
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
    let pdf = pmf * pdf_area_to_solid_angle(1.0 / area, dist2, cos_l);
    if (!(pdf > 0.0 && pdf < f32_inf())) {
        return no_light_sample();
    }
    var radiance = vec3<f32>(0.0);
    if (front) {
        radiance = triangle_emission(t, bc.x, bc.y, b2);
    }
    return LightSample(wi, dist, radiance, pdf, true, false);
}

fn pdf_triangle_light(t: Triangle, pmf: f32, p: vec3<f32>, y: vec3<f32>, ng: vec3<f32>) -> f32 {
    let d = y - p;
    let dist2 = length_sq3(d);
    let cos_l = -dot3(d / sqrt(dist2), ng);
    let area = 0.5 * length3(cross3(t.p1 - t.p0, t.p2 - t.p0));
    return pmf * pdf_area_to_solid_angle(1.0 / area, dist2, cos_l);
}
