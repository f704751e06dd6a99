// Mirror of glint-core::light::punctual: point, spot and directional
// lights, deltas sampled with probability pmf and never hit by BRDF rays.

override HAS_POINT_LIGHTS: bool = (LIGHT_KINDS & (1u << LIGHT_POINT)) != 0u;
override HAS_SPOT_LIGHTS: bool = (LIGHT_KINDS & (1u << LIGHT_SPOT)) != 0u;
override HAS_DIRECTIONAL_LIGHTS: bool = (LIGHT_KINDS & (1u << LIGHT_DIRECTIONAL)) != 0u;
override HAS_DELTA_LIGHTS: bool = HAS_POINT_LIGHTS || HAS_SPOT_LIGHTS || HAS_DIRECTIONAL_LIGHTS;

// punctual::spot_falloff: t² with t = clamp((cos θ − cos θo) / max(1e-3, cos θi − cos θo), 0, 1).
fn spot_falloff_punctual_light(l: PunctualLight, cos_theta: f32) -> f32 {
    let scale = 1.0 / max(l.cos_inner - l.cos_outer, 1.0e-3);
    let t = clamp((cos_theta - l.cos_outer) * scale, 0.0, 1.0);
    return t * t;
}

fn sample_point_punctual_light(l: PunctualLight, pmf: f32, p: vec3<f32>) -> LightSample {
    let d = l.position - p;
    let dist2 = length_sq3(d);
    let dist = sqrt(dist2);
    if (!(dist > 0.0)) {
        return no_light_sample();
    }
    let wi = d / dist;
    var falloff = 1.0;
    if (l.kind == LIGHT_SPOT) {
        falloff = spot_falloff_punctual_light(l, -dot3(wi, l.direction));
    }
    return LightSample(wi, dist, l.intensity * (falloff / dist2), pmf, true, true);
}

fn sample_directional_punctual_light(l: PunctualLight, pmf: f32) -> LightSample {
    return LightSample(-l.direction, f32_inf(), l.intensity, pmf, true, true);
}

fn pdf_punctual_light() -> f32 {
    return 0.0;
}
