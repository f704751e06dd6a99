// Mirror of glint-core::coverage: glTF's alphaMode, decided per hit for
// every ray. MASK meets where alpha >= the cutoff, BLEND with probability
// alpha (stochastic transparency), from a hash of the hit alone.

override HAS_COVERAGE: bool = false;

// coverage::hit_uniform (pcg_hash is rng.wgsl's).
fn hit_uniform(triangle: u32, t: f32, dir: vec3<f32>) -> f32 {
    var h = pcg_hash(triangle ^ 0x9e3779b9u);
    h = pcg_hash(h ^ bitcast<u32>(t));
    h = pcg_hash(h ^ bitcast<u32>(dir.x));
    h = pcg_hash(h ^ bitcast<u32>(dir.y));
    h = pcg_hash(h ^ bitcast<u32>(dir.z));
    return u32_to_unit_f32(h);
}

// Coverage::alpha_at.
fn coverage_alpha_at(c: Coverage, uvs: array<vec2<f32>, 3>, b0: f32, b1: f32, b2: f32) -> f32 {
    if (!HAS_TEXTURES || c.texture == NO_TEXTURE) {
        return c.alpha;
    }
    let uv = interpolate_uv(uvs, b0, b1, b2);
    return c.alpha * sample_slot(c.texture, uv).w;
}

// Coverage::meets.
fn coverage_meets(c: Coverage, alpha: f32, u: f32) -> bool {
    if (c.mode == ALPHA_MASK) {
        return alpha >= c.cutoff;
    }
    if (c.mode == ALPHA_BLEND) {
        return u < alpha;
    }
    return true;
}

// Scene::passes_through: whether `ray` passes the surface at `hit`.
fn passes_through(ray: Ray, hit: Hit) -> bool {
    if (!HAS_COVERAGE || hit.kind != 2u) {
        return false;
    }
    let tri = triangle(hit.index);
    let c = coverage[tri.material];
    if (c.mode == ALPHA_OPAQUE) {
        return false;
    }
    var alpha = c.alpha;
    let b0 = 1.0 - hit.b1 - hit.b2;
    if (tri.uvs != NO_UV && c.texture != NO_TEXTURE) {
        let row = material_row(material_textures[tri.material], SLOT_BASE_COLOR);
        alpha = coverage_alpha_at(c, triangle_uv_row(tri.uvs, row), b0, hit.b1, hit.b2);
    }
    if (HAS_VERTEX_COLORS && tri.colors != NO_COLOR) {
        alpha = alpha * triangle_color_at(tri.colors, b0, hit.b1, hit.b2).w;
    }
    var u = 0.0;
    if (c.mode == ALPHA_BLEND) {
        u = hit_uniform(hit.index, hit.t, ray.dir);
    }
    return !coverage_meets(c, alpha, u);
}
