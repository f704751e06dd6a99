// Mirror of glint-core::light: an emitter selected by power (binary search
// of the CDF), then sampled by its kind's file (light_triangle.wgsl,
// light_sphere.wgsl, light_environment.wgsl, light_environment_map.wgsl,
// light_punctual.wgsl). The kinds are a closed set dispatched by `switch`; a
// kind the pipeline was not specialised for, or an unknown one, contributes
// nothing. pdfs are in solid angle, converted from area in one place.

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
    // A delta distribution (a punctual light): no MIS weight, and
    // `radiance` is its weight, the illuminance normal to `wi`.
    delta: bool,
}

fn no_light_sample() -> LightSample {
    return LightSample(vec3<f32>(0.0), 0.0, vec3<f32>(0.0), 0.0, false, false);
}

// The kind dispatch of LightSet::{sample, pdf} (WGSL resolves module-scope
// names in any order, so the kinds' files may follow this one).

fn sample_light(p: vec3<f32>, u: vec3<f32>) -> LightSample {
    let light = lights[choose_light(u.x)];
    switch light.kind {
        case LIGHT_TRIANGLE: {
            if (HAS_TRIANGLE_LIGHTS) {
                return sample_triangle_light(triangle(light.index), light.pmf, p, u.yz);
            }
        }
        case LIGHT_SPHERE: {
            if (HAS_SPHERE_LIGHTS) {
                let s = spheres[light.index];
                return sample_sphere_light(s, materials[s.material].emission, light.pmf, p, u.yz);
            }
        }
        case LIGHT_ENVIRONMENT: {
            if (HAS_ENVIRONMENT_LIGHTS) {
                return sample_environment_light(params.environment_radiance, light.pmf, u.yz);
            }
        }
        case LIGHT_POINT: {
            if (HAS_POINT_LIGHTS) {
                return sample_point_punctual_light(punctual_lights[light.index], light.pmf, p);
            }
        }
        case LIGHT_SPOT: {
            if (HAS_SPOT_LIGHTS) {
                return sample_point_punctual_light(punctual_lights[light.index], light.pmf, p);
            }
        }
        case LIGHT_DIRECTIONAL: {
            if (HAS_DIRECTIONAL_LIGHTS) {
                return sample_directional_punctual_light(punctual_lights[light.index], light.pmf);
            }
        }
        case LIGHT_ENVIRONMENT_MAP: {
            if (HAS_ENVIRONMENT_MAP_LIGHTS) {
                return sample_environment_map_light(params.environment_radiance, light.pmf, u.yz);
            }
        }
        default: {}
    }
    return no_light_sample();
}

fn pdf_light(light_index: u32, p: vec3<f32>, y: vec3<f32>, ng: vec3<f32>) -> f32 {
    let l = lights[light_index];
    switch l.kind {
        case LIGHT_TRIANGLE: {
            if (HAS_TRIANGLE_LIGHTS) {
                return pdf_triangle_light(triangle(l.index), l.pmf, p, y, ng);
            }
        }
        case LIGHT_SPHERE: {
            if (HAS_SPHERE_LIGHTS) {
                return pdf_sphere_light(spheres[l.index], l.pmf, p);
            }
        }
        case LIGHT_ENVIRONMENT: {
            if (HAS_ENVIRONMENT_LIGHTS) {
                return pdf_environment_light(l.pmf);
            }
        }
        case LIGHT_POINT, LIGHT_SPOT, LIGHT_DIRECTIONAL: {
            return pdf_punctual_light();
        }
        case LIGHT_ENVIRONMENT_MAP: {
            if (HAS_ENVIRONMENT_MAP_LIGHTS) {
                return pdf_environment_map_light(l.pmf, y);
            }
        }
        default: {}
    }
    return 0.0;
}
