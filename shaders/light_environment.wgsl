// Mirror of glint-core::light::environment: a constant environment, a
// direction uniform over the sphere, pdf 1 / (4π). Its radiance is
// params.environment_radiance (glint-core's light::EnvironmentLight).

override HAS_ENVIRONMENT_LIGHTS: bool = (LIGHT_KINDS & (1u << LIGHT_ENVIRONMENT)) != 0u;

fn sample_environment_light(e: vec3<f32>, pmf: f32, u: vec2<f32>) -> LightSample {
    return LightSample(sample_uniform_sphere(u.x, u.y), f32_inf(), e, pmf / (4.0 * PI), true, false);
}

// environment::radiance.
fn radiance_environment_light(e: vec3<f32>, dir: vec3<f32>) -> vec3<f32> {
    return e;
}

fn pdf_environment_light(pmf: f32) -> f32 {
    return pmf / (4.0 * PI);
}

// LightSet::environment_radiance: (radiance, 1) along `dir`, or (0, 0)
// for a scene without an environment.
fn environment_radiance(dir: vec3<f32>) -> vec4<f32> {
    if (params.environment_light != NO_LIGHT) {
        let l = lights[params.environment_light];
        let e = params.environment_radiance;
        if (HAS_ENVIRONMENT_MAP_LIGHTS && l.kind == LIGHT_ENVIRONMENT_MAP) {
            return vec4<f32>(e * environment_map_lookup(dir), 1.0);
        }
        if (HAS_ENVIRONMENT_LIGHTS && l.kind == LIGHT_ENVIRONMENT) {
            return vec4<f32>(radiance_environment_light(e, dir), 1.0);
        }
    }
    return vec4<f32>(0.0);
}
