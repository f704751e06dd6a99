// Mirror of glint-core::texture: glTF textures (wrap, nearest or bilinear,
// texCoord, KHR_texture_transform); what their texels mean for a material
// is metallic_roughness.wgsl. It reads the texel words through
// `texel_word(k)`, which the kernel that includes it defines over its
// bindings (the path tracer's spread over several:
// pathtrace_bindings.wgsl), and the globals `texel_decode`,
// `texture_infos` and `triangle_uvs` (scene.wgsl's shading_material calls
// it only when the pipeline has HAS_TEXTURES).

// wrap_texel: repeat, clamp to edge, or mirrored repeat into 0..n.
fn wrap_texel(i: i32, n: u32, mode: u32) -> u32 {
    let ni = i32(n);
    var w: i32;
    if (mode == WRAP_CLAMP) {
        w = clamp(i, 0, ni - 1);
    } else if (mode == WRAP_MIRROR) {
        let period = 2 * ni;
        let k = rem_euclid_i32(i, period);
        if (k < ni) {
            w = k;
        } else {
            w = period - 1 - k;
        }
    } else {
        w = rem_euclid_i32(i, ni);
    }
    return u32(w);
}

fn rem_euclid_i32(a: i32, n: i32) -> i32 {
    let r = a % n;
    return select(r, r + n, r < 0);
}

// Textures::texel: an f32 texel's word, or an 8-bit texel's bytes each
// through its table (one word read either way, and no branch: this is
// inlined at every fetch, and lavapipe's compile time grows with it).
fn texel(t: TextureInfo, k: u32) -> vec4<f32> {
    let format = (t.sampler >> 5u) & 3u;
    let wide = format == TEXELS_RGBA32F;
    let word = texel_word(t.offset + select(k / 4u, k, wide));
    let bytes = word[k % 4u];
    let colour = select(LINEAR_DECODE, SRGB_DECODE, format == TEXELS_RGBA8_SRGB);
    let decoded = vec4<f32>(
        texel_decode[colour + (bytes & 255u)],
        texel_decode[colour + ((bytes >> 8u) & 255u)],
        texel_decode[colour + ((bytes >> 16u) & 255u)],
        texel_decode[LINEAR_DECODE + (bytes >> 24u)],
    );
    return select(decoded, bitcast<vec4<f32>>(word), wide);
}

fn fetch_texel(t: TextureInfo, i: i32, j: i32) -> vec4<f32> {
    let x = wrap_texel(i, t.width, t.sampler & 3u);
    let y = wrap_texel(j, t.height, (t.sampler >> 2u) & 3u);
    return texel(t, y * t.width + x);
}

// One fetch in a loop over the texels read (one, or four corners): the
// kernel inlines every call of this, and a fetch written out five times
// made lavapipe's compile of a textured scene up to twice as long.
fn sample_texture(t: TextureInfo, uv: vec2<f32>) -> vec4<f32> {
    let x = uv.x * f32(t.width);
    let y = uv.y * f32(t.height);
    let linear = ((t.sampler >> 4u) & 1u) != 0u;
    let xs = select(x, x - 0.5, linear);
    let ys = select(y, y - 0.5, linear);
    let x0 = floor(xs);
    let y0 = floor(ys);
    let i = i32(x0);
    let j = i32(y0);
    var corner: array<vec4<f32>, 4>;
    let n = select(1u, 4u, linear);
    for (var c = 0u; c < n; c++) {
        corner[c] = fetch_texel(t, i + i32(c & 1u), j + i32(c >> 1u));
    }
    if (!linear) {
        return corner[0];
    }
    let fx = xs - x0;
    let fy = ys - y0;
    let top = corner[0] * (1.0 - fx) + corner[1] * fx;
    let bottom = corner[2] * (1.0 - fx) + corner[3] * fx;
    return top * (1.0 - fy) + bottom * fy;
}

fn sample_slot(index: u32, uv: vec2<f32>) -> vec4<f32> {
    if (index == NO_TEXTURE) {
        return vec4<f32>(1.0);
    }
    return sample_texture(texture_infos[index], uv);
}

fn is_textured(m: MaterialTextures) -> bool {
    for (var k = 0u; k < SLOTS; k++) {
        if (m.slots[k] != NO_TEXTURE) {
            return true;
        }
    }
    return false;
}

// MaterialTextures::row: the UV row a slot reads.
fn material_row(m: MaterialTextures, slot: u32) -> u32 {
    let word = slot / SLOTS_PER_ROW_WORD;
    let shift = ROW_BITS * (slot % SLOTS_PER_ROW_WORD);
    return (m.slot_rows[word] >> shift) & ((1u << ROW_BITS) - 1u);
}

// MaterialTextures::normal_scale_of: a normal texture's X and Y scale.
fn material_normal_scale_of(m: MaterialTextures, slot: u32) -> f32 {
    if (slot == SLOT_NORMAL) {
        return m.normal_scale;
    }
    if (slot == SLOT_CLEARCOAT_NORMAL) {
        return m.clearcoat_normal_scale;
    }
    return 1.0;
}

// UvStore::row: row `row` of the UV block at `at` at the three vertices
// (a row past the block's reads its first).
fn triangle_uv_row(at: u32, row: u32) -> array<vec2<f32>, 3> {
    let rows = triangle_uvs[at] & (UV_HAS_TANGENTS - 1u);
    let r = select(row, 0u, row >= rows);
    let w = at + 1u + UV_ROW_WORDS * r;
    var s: array<vec2<f32>, 3>;
    for (var k = 0u; k < 3u; k++) {
        s[k] = bitcast<vec2<f32>>(vec2<u32>(triangle_uvs[w + 2u * k], triangle_uvs[w + 2u * k + 1u]));
    }
    return s;
}

// UvStore::tangents: the block's vertex tangents (zero where it has none).
fn triangle_uv_tangents(at: u32) -> array<vec4<f32>, 3> {
    let block_layout = triangle_uvs[at];
    if ((block_layout & UV_HAS_TANGENTS) == 0u) {
        return array<vec4<f32>, 3>(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    }
    let w = at + 1u + UV_ROW_WORDS * (block_layout & (UV_HAS_TANGENTS - 1u));
    var t: array<vec4<f32>, 3>;
    for (var k = 0u; k < 3u; k++) {
        let v = w + 4u * k;
        t[k] = bitcast<vec4<f32>>(vec4<u32>(
            triangle_uvs[v], triangle_uvs[v + 1u], triangle_uvs[v + 2u], triangle_uvs[v + 3u]));
    }
    return t;
}

// texture::HitUvs: a textured triangle's UV rows (its block in
// triangle_uvs, read in place) at a hit's barycentrics.
struct HitUvs {
    uvs: u32,
    b: vec3<f32>,
}

fn interpolate_uv(s: array<vec2<f32>, 3>, b0: f32, b1: f32, b2: f32) -> vec2<f32> {
    return s[0] * b0 + s[1] * b1 + s[2] * b2;
}

// HitUvs::of: a slot's UV, its row interpolated.
fn hit_uvs_of(uv: HitUvs, m: MaterialTextures, slot: u32) -> vec2<f32> {
    return interpolate_uv(triangle_uv_row(uv.uvs, material_row(m, slot)), uv.b.x, uv.b.y, uv.b.z);
}

// sample_material_slot: a slot's texel at the hit, 1 for an empty slot.
fn sample_material_slot(m: MaterialTextures, slot: u32, uv: HitUvs) -> vec4<f32> {
    let index = m.slots[slot];
    if (index == NO_TEXTURE) {
        return vec4<f32>(1.0);
    }
    return sample_slot(index, hit_uvs_of(uv, m, slot));
}

// textured_emission: emissiveFactor × strength times the emissive texels.
fn textured_emission(m: MaterialTextures, uv_e: vec2<f32>, emission: vec3<f32>) -> vec3<f32> {
    return emission * sample_slot(m.slots[SLOT_EMISSIVE], uv_e).xyz;
}

// normal_mapped: the texel of `slot` (SLOT_NORMAL or SLOT_CLEARCOAT_NORMAL)
// as a tangent-space normal in the frame of the vertex normal s, its
// Gram-Schmidt tangent and bitangent cross(s, t)·w; s itself where that
// would leave s's side of ng or the frame degenerates.
fn normal_mapped(m: MaterialTextures, slot: u32, uv_n: vec2<f32>, s: vec3<f32>, tangent: vec4<f32>, ng: vec3<f32>) -> vec3<f32> {
    let c = sample_slot(m.slots[slot], uv_n);
    let scale = material_normal_scale_of(m, slot);
    let x = (c.x * 2.0 - 1.0) * scale;
    let y = (c.y * 2.0 - 1.0) * scale;
    let z = c.z * 2.0 - 1.0;
    let t0 = tangent.xyz;
    let t1 = t0 - s * dot3(s, t0);
    let tl = sqrt(dot3(t1, t1));
    if (!(tl > 0.0)) {
        return s;
    }
    let t = t1 / tl;
    let b = cross3(s, t) * tangent.w;
    let n0 = t * x + b * y + s * z;
    let nl = sqrt(dot3(n0, n0));
    if (!(nl > 0.0)) {
        return s;
    }
    let n = n0 / nl;
    if (dot3(n, ng) * dot3(s, ng) > 0.0) {
        return n;
    }
    return s;
}
