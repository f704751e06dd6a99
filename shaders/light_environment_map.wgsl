// Mirror of glint-core::light::environment_map: an equirectangular map
// (column u: azimuth 2π(u − ½) from −Z towards +X; row v: polar angle πv
// from +Y), sampled ∝ luminance × sin θ by a piecewise-constant 2D
// distribution. Its words in `environment_map`, from offset 0:
// texels (3·w·h, row-major from the top), func (w·h), the marginal CDF
// (h + 1), the conditional CDFs (h·(w + 1)); the sizes, integral and
// rotation are in `params`.

override HAS_ENVIRONMENT_MAP_LIGHTS: bool = (LIGHT_KINDS & (1u << LIGHT_ENVIRONMENT_MAP)) != 0u;

fn environment_map_func_offset() -> u32 {
    return 3u * params.env_width * params.env_height;
}

fn environment_map_marginal_offset() -> u32 {
    return 4u * params.env_width * params.env_height;
}

fn environment_map_conditional_offset(j: u32) -> u32 {
    return environment_map_marginal_offset() + params.env_height + 1u + j * (params.env_width + 1u);
}

fn environment_map_texel(k: u32) -> vec3<f32> {
    return vec3<f32>(environment_map[3u * k], environment_map[3u * k + 1u], environment_map[3u * k + 2u]);
}

// EnvironmentMap::direction.
fn environment_map_direction(u: f32, v: f32) -> vec3<f32> {
    let phi = 2.0 * PI * (u - 0.5);
    let theta = PI * v;
    let sc_phi = sin_cos_glint(phi);
    let sc_theta = sin_cos_glint(theta);
    let sin_theta = sc_theta.x;
    let local = vec3<f32>(sin_theta * sc_phi.x, sc_theta.y, -(sin_theta * sc_phi.y));
    let c = params.env_rotation.x;
    let s = params.env_rotation.y;
    return vec3<f32>(c * local.x + s * local.z, local.y, c * local.z - s * local.x);
}

// EnvironmentMap::coordinates.
fn environment_map_coordinates(dir: vec3<f32>) -> vec2<f32> {
    let c = params.env_rotation.x;
    let s = params.env_rotation.y;
    let x = c * dir.x - s * dir.z;
    let z = s * dir.x + c * dir.z;
    let u = 0.5 + atan2_glint(x, -z) / (2.0 * PI);
    let v = acos_glint(clamp(dir.y, -1.0, 1.0)) / PI;
    return vec2<f32>(u, v);
}

// EnvironmentMap::texel_index.
fn environment_map_texel_index(u: f32, v: f32) -> u32 {
    let i = min(u32(u * f32(params.env_width)), params.env_width - 1u);
    let j = min(u32(v * f32(params.env_height)), params.env_height - 1u);
    return j * params.env_width + i;
}

// EnvironmentMap::lookup.
fn environment_map_lookup(dir: vec3<f32>) -> vec3<f32> {
    let uv = environment_map_coordinates(dir);
    return environment_map_texel(environment_map_texel_index(uv.x, uv.y));
}

// environment_map::find_interval over the `n` words from `offset`.
fn find_interval_environment_map(offset: u32, n: u32, u: f32) -> u32 {
    var lo = 0u;
    var hi = n - 1u;
    while (lo + 1u < hi) {
        let mid = (lo + hi) / 2u;
        if (environment_map[offset + mid] <= u) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

// environment_map::offset_in.
fn offset_in_environment_map(offset: u32, i: u32, u: f32) -> f32 {
    let c0 = environment_map[offset + i];
    let d = environment_map[offset + i + 1u] - c0;
    if (d > 0.0) {
        return clamp((u - c0) / d, 0.0, 1.0 - 5.96046448e-8);
    }
    return 0.0;
}

// EnvironmentMap::pdf_uv_to_solid_angle.
fn environment_map_pdf_uv_to_solid_angle(func: f32, v: f32) -> f32 {
    let sin_theta = sin_glint(PI * v);
    if (!(sin_theta > 0.0) || !(params.env_integral > 0.0)) {
        return 0.0;
    }
    return (func / params.env_integral) / (2.0 * PI * PI * sin_theta);
}

fn sample_environment_map_light(e: vec3<f32>, pmf: f32, u: vec2<f32>) -> LightSample {
    let w = params.env_width;
    let h = params.env_height;
    let m = environment_map_marginal_offset();
    let j = find_interval_environment_map(m, h + 1u, u.y);
    let v = (f32(j) + offset_in_environment_map(m, j, u.y)) / f32(h);
    let row = environment_map_conditional_offset(j);
    let i = find_interval_environment_map(row, w + 1u, u.x);
    let uu = (f32(i) + offset_in_environment_map(row, i, u.x)) / f32(w);
    let k = j * w + i;
    let pdf = environment_map_pdf_uv_to_solid_angle(environment_map[environment_map_func_offset() + k], v);
    if (!(pdf > 0.0)) {
        return no_light_sample();
    }
    return LightSample(environment_map_direction(uu, v), f32_inf(), e * environment_map_texel(k), pmf * pdf, true, false);
}

fn pdf_environment_map_light(pmf: f32, dir: vec3<f32>) -> f32 {
    let uv = environment_map_coordinates(dir);
    let k = environment_map_texel_index(uv.x, uv.y);
    return pmf * environment_map_pdf_uv_to_solid_angle(environment_map[environment_map_func_offset() + k], uv.y);
}
