// Mirror of glint-core::integrator: one pass adds one sample per pixel to
// the accumulation buffers (sums and sums of squares, f32). Everything that
// depends on the material comes from the hit's Bsdf lobe flags.
// Its bindings and override constants are in pathtrace_bindings.wgsl.

fn offset_point(p: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let a = abs(p);
    return p + n * (RAY_EPS * max(max(a.x, max(a.y, a.z)), 1.0));
}

// integrator::leave: offset to the side the direction goes to.
fn leave(p: vec3<f32>, ng: vec3<f32>, dir: vec3<f32>) -> vec3<f32> {
    return offset_point(p, select(-ng, ng, dot3(dir, ng) > 0.0));
}

// integrator::light_reference: offset to the one side the lobes scatter
// to, or the point itself when they scatter to both.
fn light_reference(p: vec3<f32>, ng: vec3<f32>, flags: u32) -> vec3<f32> {
    let r = bsdf_flags_is_reflective(flags);
    let t = bsdf_flags_is_transmissive(flags);
    if (r && t) {
        return p;
    }
    if (t) {
        return offset_point(p, -ng);
    }
    return offset_point(p, ng);
}

// Camera::ray.
fn camera_ray(u: f32, v: f32, aspect: f32) -> Ray {
    let h = params.ortho_half_height;
    if (h > 0.0) {
        let origin = params.cam_position + params.cam_right * ((2.0 * u - 1.0) * h * aspect) + params.cam_up * ((1.0 - 2.0 * v) * h);
        return Ray(origin, params.cam_forward);
    }
    let t = params.tan_half_fov;
    let d = params.cam_right * ((2.0 * u - 1.0) * t * aspect) + params.cam_up * ((1.0 - 2.0 * v) * t) + params.cam_forward;
    return Ray(params.cam_position, normalize3(d));
}

fn clamp_sample(c: vec3<f32>, clamp_max: f32) -> vec3<f32> {
    let m = max(c.x, max(c.y, c.z));
    if (clamp_max > 0.0 && m > clamp_max) {
        return c * (clamp_max / m);
    }
    return c;
}

// integrator::Vertex: the hit point, its normals on the viewer's side, the
// direction to the viewer, the point light sampling measures from and the
// side the viewer is on.
struct Vertex {
    p: vec3<f32>,
    ng: vec3<f32>,
    ns: vec3<f32>,
    wo: vec3<f32>,
    reference: vec3<f32>,
    front: bool,
}

// integrator::medium_beyond: the medium a ray leaving the point enters.
fn medium_beyond(medium: vec3<f32>, towards_viewer: bool, front: bool, bsdf: Bsdf) -> vec3<f32> {
    if (towards_viewer) {
        return medium;
    }
    if (front) {
        return bsdf_absorption(bsdf);
    }
    return vec3<f32>(0.0);
}

// integrator::medium_after: a transmission that bends crosses the volume.
fn medium_after(medium: vec3<f32>, bs: BsdfSample, front: bool, bsdf: Bsdf) -> vec3<f32> {
    let crosses = bsdf_flags_is_transmissive(bs.flags) && bs.eta != 1.0;
    return medium_beyond(medium, !crosses, front, bsdf);
}

// integrator::PrevVertex; the camera ray's has mis = false (Rust's None).
struct PrevVertex {
    reference: vec3<f32>,
    pdf: f32,
    mis: bool,
}

fn hit_emitter_weight(prev: PrevVertex, light: u32, p: vec3<f32>, n: vec3<f32>) -> f32 {
    if (prev.mis && light != NO_LIGHT) {
        let p_light = pdf_light(light, prev.reference, p, n);
        return mis_weight(MIS_MODE, prev.pdf, p_light);
    }
    return 1.0;
}

// integrator::direct_light: (contribution, 1), or 0 where it adds nothing.
fn direct_light(bsdf: Bsdf, v: Vertex, throughput: vec3<f32>, u: vec3<f32>, sample_lights_here: bool, medium: vec3<f32>) -> vec4<f32> {
    let lobes = bsdf.flags;
    let ls = sample_light(v.reference, u);
    if (!ls.valid) {
        return vec4<f32>(0.0);
    }
    if (!((sample_lights_here || ls.delta) && any(ls.radiance != vec3<f32>(0.0)) && bsdf_flags_scatters_to(lobes, dot3(ls.wi, v.ng)))) {
        return vec4<f32>(0.0);
    }
    let fp = bsdf_eval_pdf(bsdf, v.ns, ls.wi, v.wo);
    let f = fp.xyz;
    if (all(f == vec3<f32>(0.0))) {
        return vec4<f32>(0.0);
    }
    if (scene_occluded(Ray(leave(v.p, v.ng, ls.wi), ls.wi), 0.0, ls.dist * (1.0 - 1.0e-4))) {
        return vec4<f32>(0.0);
    }
    var w = 1.0;
    if (!ls.delta) {
        w = mis_weight(MIS_MODE, ls.pdf, fp.w);
    }
    let sigma = medium_beyond(medium, dot3(ls.wi, v.ng) > 0.0, v.front, bsdf);
    var absorbed = vec3<f32>(1.0);
    if (any(sigma != vec3<f32>(0.0))) {
        absorbed = beer_lambert(sigma, ls.dist);
    }
    return vec4<f32>(throughput * f * ls.radiance * (w / ls.pdf) * absorbed, 1.0);
}

// What a denoiser is told of a path besides its radiance (glint-core's
// integrator::Features): at the first vertex with a non-specular lobe, the
// shading normal on the viewer's side and the BSDF sample's weight times
// the delta chain's throughput; the environment's radiance through the
// chain (normal 0) for a path that leaves first; zeros for one that ends
// on delta vertices.
struct Features {
    albedo: vec3<f32>,
    normal: vec3<f32>,
}

struct TracedPath {
    radiance: vec3<f32>,
    features: Features,
}

fn trace(ray_in: Ray, key: u32) -> vec3<f32> {
    return trace_with_features(ray_in, key).radiance;
}

fn trace_with_features(ray_in: Ray, key: u32) -> TracedPath {
    var features = Features(vec3<f32>(0.0), vec3<f32>(0.0));
    var has_features = false;
    var ray = ray_in;
    var radiance = vec3<f32>(0.0);
    var throughput = vec3<f32>(1.0);
    // The product of η² over the interfaces crossed (pbrt-v4's etaScale).
    var eta_scale = 1.0;
    // The absorption sigma of the volume the path is in (0 outside all).
    var medium = vec3<f32>(0.0);
    var prev = PrevVertex(vec3<f32>(0.0), 0.0, false);
    let light_sampling = MIS_MODE != MIS_NONE;
    // A delta light is reached by light sampling only, so with MIS off
    // (BRDF sampling) its samples are still taken, with weight 1.
    let delta_sampling = light_sampling || HAS_DELTA_LIGHTS;
    // Emission seen directly is kept out of the firefly clamp.
    var direct = vec3<f32>(0.0);
    for (var depth = 1u; depth <= MAX_DEPTH; depth = depth + 1u) {
        var hit: Hit;
        if (depth == 1u) {
            hit = scene_intersect_camera_ray(ray);
        } else {
            hit = scene_intersect(ray, 0.0, f32_inf());
        }
        if (any(medium != vec3<f32>(0.0))) {
            throughput = throughput * beer_lambert(medium, select(f32_inf(), hit.t, hit.kind != 0u));
        }
        if (hit.kind == 0u) {
            let env = environment_radiance(ray.dir);
            if (env.w != 0.0) {
                if (!has_features) {
                    features = Features(throughput * env.xyz, vec3<f32>(0.0));
                    has_features = true;
                }
                let w = hit_emitter_weight(prev, params.environment_light, ray.dir, vec3<f32>(0.0));
                if (depth == 1u) {
                    direct = env.xyz;
                } else {
                    radiance = radiance + throughput * env.xyz * w;
                }
            }
            break;
        }
        let sp = surface(ray, hit);
        let wo = -ray.dir;
        let front = dot3(wo, sp.ng) > 0.0;
        let mat = shading_material(hit, sp.material);
        // The normals on the viewer's side, the clear coat's with them.
        var ng = sp.ng;
        var ns = sp.ns;
        var nc = sp.nc;
        if (!front) {
            ng = -sp.ng;
            ns = -sp.ns;
            nc = -sp.nc;
        }
        let bsdf = bsdf_at_hit(bsdf_new(mat), nc, front);

        if (any(mat.emission != vec3<f32>(0.0)) && (front || sp.double_sided)) {
            let w = hit_emitter_weight(prev, sp.light, sp.p, sp.ng);
            if (depth == 1u) {
                direct = mat.emission;
            } else {
                radiance = radiance + throughput * mat.emission * w;
            }
        }
        let lobes = bsdf.flags;
        // Where the features are taken: a vertex the path ends at counts
        // 0 (no sample), with its normal.
        let features_here = !has_features && bsdf_flags_is_non_specular(lobes);
        if (features_here) {
            features = Features(vec3<f32>(0.0), ns);
            has_features = true;
        }
        if (depth == MAX_DEPTH) {
            break;
        }
        let base = DIMS_CAMERA + (depth - 1u) * DIMS_PER_BOUNCE;
        let v = Vertex(sp.p, ng, ns, wo, light_reference(sp.p, ng, lobes), front);
        let sample_lights_here = light_sampling && bsdf_flags_is_non_specular(lobes);
        if (delta_sampling) {
            let u = vec3<f32>(stream_f32(key, base), stream_f32(key, base + 1u), stream_f32(key, base + 2u));
            let c = direct_light(bsdf, v, throughput, u, sample_lights_here, medium);
            if (c.w != 0.0) {
                radiance = radiance + c.xyz;
            }
        }

        let u = vec3<f32>(stream_f32(key, base + 3u), stream_f32(key, base + 4u), stream_f32(key, base + 5u));
        let bs = bsdf_sample(bsdf, ns, wo, u);
        if (!bs.valid) {
            break;
        }
        if (!bsdf_flags_scatters_to(bs.flags, dot3(bs.l, ng))) {
            break;
        }
        if (features_here) {
            features.albedo = throughput * bs.weight;
        }
        throughput = throughput * bs.weight;
        if (bsdf_flags_is_transmissive(bs.flags)) {
            eta_scale = eta_scale * (bs.eta * bs.eta);
        }
        medium = medium_after(medium, bs, front, bsdf);
        if (depth >= RR_DEPTH) {
            let rr = throughput * eta_scale;
            let q = min(max(rr.x, max(rr.y, rr.z)), 0.95);
            if (!(stream_f32(key, base + 6u) < q)) {
                break;
            }
            throughput = throughput / q;
        }
        prev = PrevVertex(v.reference, bs.pdf, sample_lights_here && !bsdf_flags_is_specular(bs.flags));
        ray = Ray(leave(sp.p, ng, bs.l), bs.l);
    }
    return TracedPath(direct + clamp_sample(radiance, CLAMP), features);
}

// 16 × 4 pixels: a dispatch is a multiple of 4 rows, short enough (about
// 12 ms for 360 pixels on lavapipe) for the inspector to keep frames short
// while a slider moves. glint-gpu's PATHTRACE_GROUP is the same (a test
// reads this attribute back through naga).
@compute @workgroup_size(16, 4, 1)
fn pathtrace_pass(@builtin(global_invocation_id) gid: vec3<u32>) {
    // A pass has one invocation per pixel (stride 1). The preview has one
    // per stride × stride block, tracing the block's centre pixel with a
    // pass index no pass uses, and writes `preview` instead of the sums.
    let stride = max(params.preview_stride, 1u);
    let cols = (params.width + stride - 1u) / stride;
    let rows = (params.height + stride - 1u) / stride;
    let gx = gid.x;
    let gy = gid.y + params.row_offset;
    if (gx >= cols || gy >= rows) {
        return;
    }
    let x = min(gx * stride + stride / 2u, params.width - 1u);
    let y = min(gy * stride + stride / 2u, params.height - 1u);
    let pixel = y * params.width + x;
    let pass_index = select(params.pass_index, PREVIEW_PASS, stride > 1u);
    let key = stream_key(params.seed, pixel, pass_index);
    let u = (f32(x) + stream_f32(key, 0u)) / f32(params.width);
    let v = (f32(y) + stream_f32(key, 1u)) / f32(params.height);
    let traced = trace_with_features(camera_ray(u, v, params.aspect), key);
    var c = traced.radiance;
    // A non-finite sample is dropped (counted as 0), as on the CPU; w counts them.
    var dropped = 0.0;
    if (!is_finite3(c)) {
        c = vec3<f32>(0.0);
        dropped = 1.0;
    }
    if (stride > 1u) {
        preview[gy * cols + gx] = vec4<f32>(c, 1.0);
        return;
    }
    let k = kahan_add(accum[pixel], accum_c[pixel], vec4<f32>(c, dropped), params.width >> 31u);
    accum[pixel] = k.sum;
    accum_c[pixel] = k.c;
    accum_sq[pixel] = accum_sq[pixel] + vec4<f32>(c * c, 0.0);
    if (FEATURES) {
        // Non-finite features are dropped as 0, as on the CPU.
        let f = traced.features;
        let albedo = select(vec3<f32>(0.0), f.albedo, is_finite3(f.albedo));
        let normal = select(vec3<f32>(0.0), f.normal, is_finite3(f.normal));
        features[2u * pixel] = features[2u * pixel] + vec4<f32>(albedo, 0.0);
        features[2u * pixel + 1u] = features[2u * pixel + 1u] + vec4<f32>(normal, 0.0);
    }
}

// The preview's samples come from a stream no pass reaches.
const PREVIEW_PASS: u32 = 0xffffffffu;
