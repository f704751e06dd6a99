// Tonemapping of the accumulation buffer into the Rgba8Unorm texture the
// inspector shows, on the GPU (no readback): mean = sum / samples, scaled by
// 2^exposure, tone mapped (display_tonemap.wgsl) and encoded with the sRGB
// transfer function (IEC 61966-2-1), as glint-core::image_io::to_srgb8_with
// does for PNGs, its power through math.wgsl's exp_glint/log_glint.

struct DisplayParams {
    width: u32,
    height: u32,
    passes: u32,
    scale: f32,
    row_cursor: u32,
    preview_stride: u32,
    preview_rows: u32,
    // TONEMAP_* (glint-core's Tonemap).
    tonemap: u32,
}

// Storage, not uniform, for the reason given in pathtrace_bindings.wgsl:
// the tonemap is dispatched every frame. (It is small enough that lavapipe
// 22.3 does not inline it today, measured; a larger one would leak.)
@group(0) @binding(0) var<storage, read> display: DisplayParams;
@group(0) @binding(1) var<storage, read> display_accum: array<vec4<f32>>;
@group(0) @binding(2) var display_out: texture_storage_2d<rgba8unorm, write>;
@group(0) @binding(3) var<storage, read> display_preview: array<vec4<f32>>;

fn linear_to_srgb(x: f32) -> f32 {
    if (x <= 0.0031308) {
        return 12.92 * max(x, 0.0);
    }
    return 1.055 * exp_glint(log_glint(min(x, 1.0)) / 2.4) - 0.055;
}

@compute @workgroup_size(8, 8, 1)
fn tonemap(@builtin(global_invocation_id) gid: vec3<u32>) {
    if (gid.x >= display.width || gid.y >= display.height) {
        return;
    }
    let in_pass = gid.y < display.row_cursor;
    var c: vec3<f32>;
    if (display.passes == 0u && !in_pass) {
        // Not reached by the first pass: the preview's block where it has
        // been traced, else the previous image stays.
        let stride = max(display.preview_stride, 1u);
        let by = gid.y / stride;
        if (stride == 1u || by >= display.preview_rows) {
            return;
        }
        let cols = (display.width + stride - 1u) / stride;
        c = display_preview[by * cols + gid.x / stride].xyz * display.scale;
    } else {
        let samples = display.passes + select(0u, 1u, in_pass);
        let s = display_accum[gid.y * display.width + gid.x].xyz;
        c = s / f32(samples) * display.scale;
    }
    let t = tonemap_apply(display.tonemap, c);
    let rgb = vec3<f32>(linear_to_srgb(t.x), linear_to_srgb(t.y), linear_to_srgb(t.z));
    textureStore(display_out, vec2<i32>(gid.xy), vec4<f32>(rgb, 1.0));
}
