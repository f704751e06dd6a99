// The triangles as glint-core's Geometry::gpu_word lays them out: 16-byte
// words (`triangle_word(w)`, defined by the kernel that includes this file
// over its bindings; pathtrace_bindings.wgsl says why words, and how they
// spread over several bindings), the faces first, FACE_WORDS each, then
// the vertices they share, three words a pair of vertices.

// The y and z of the normal of the vertex whose position is word `w`:
// half `w mod 3` of its pair's third word.
fn vertex_normal_yz(w: u32) -> vec2<f32> {
    let r = w % 3u;
    let yz = triangle_word(w - r + 2u);
    return bitcast<vec2<f32>>(select(yz.xy, yz.zw, r == 1u));
}

// Geometry::flat_normal: normalize(normalize_or_zero((p1 − p0) × (p2 − p0))),
// in glam's order of operations (common.wgsl's cross3, dot3, normalize3).
fn flat_normal(p0: vec3<f32>, p1: vec3<f32>, p2: vec3<f32>) -> vec3<f32> {
    let c = cross3(p1 - p0, p2 - p0);
    let rcp = 1.0 / sqrt(dot3(c, c));
    var n = vec3<f32>(0.0);
    if (rcp < f32_inf() && rcp > 0.0) {
        n = c * rcp;
    }
    return normalize3(n);
}

// Geometry::triangle: face `i` as the Triangle it stands for.
fn triangle(i: u32) -> Triangle {
    let f0 = triangle_word(FACE_WORDS * i);
    let f1 = triangle_word(FACE_WORDS * i + 1u);
    let a = triangle_word(f0.x);
    let b = triangle_word(f0.y);
    let c = triangle_word(f0.z);
    let p0 = bitcast<vec3<f32>>(a.xyz);
    let p1 = bitcast<vec3<f32>>(b.xyz);
    let p2 = bitcast<vec3<f32>>(c.xyz);
    var n0: vec3<f32>;
    var n1: vec3<f32>;
    var n2: vec3<f32>;
    if ((f1.w & FACE_FLAT) != 0u) {
        n0 = flat_normal(p0, p1, p2);
        n1 = n0;
        n2 = n0;
    } else {
        n0 = vec3<f32>(bitcast<f32>(a.w), vertex_normal_yz(f0.x));
        n1 = vec3<f32>(bitcast<f32>(b.w), vertex_normal_yz(f0.y));
        n2 = vec3<f32>(bitcast<f32>(c.w), vertex_normal_yz(f0.z));
    }
    return Triangle(
        p0, f0.w,
        p1, f1.x,
        p2, select(0u, 1u, (f1.w & FACE_DOUBLE_SIDED) != 0u),
        n0, f1.y,
        n1, select(0u, 1u, (f1.w & FACE_CULLS_CAMERA) != 0u),
        n2, f1.z);
}
