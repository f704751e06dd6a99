// The triangles as their 16-byte words (`triangle_word(w)`, defined by the
// kernel that includes this file over its bindings; pathtrace_bindings.wgsl
// says why words, and how they spread over several bindings).

// Triangle `i`.
fn triangle(i: u32) -> Triangle {
    let w = TRIANGLE_WORDS * i;
    let w0 = triangle_word(w);
    let w1 = triangle_word(w + 1u);
    let w2 = triangle_word(w + 2u);
    let w3 = triangle_word(w + 3u);
    let w4 = triangle_word(w + 4u);
    let w5 = triangle_word(w + 5u);
    return Triangle(
        bitcast<vec3<f32>>(w0.xyz), w0.w,
        bitcast<vec3<f32>>(w1.xyz), w1.w,
        bitcast<vec3<f32>>(w2.xyz), w2.w,
        bitcast<vec3<f32>>(w3.xyz), w3.w,
        bitcast<vec3<f32>>(w4.xyz), w4.w,
        bitcast<vec3<f32>>(w5.xyz), w5.w);
}
