// Mirror of glint-core::rng: the PCG hash of Jarzynski & Olano 2020 and the
// per-sample stream key pcg(pcg(pcg(seed) ^ pixel) ^ pass).

fn pcg_hash(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn u32_to_unit_f32(x: u32) -> f32 {
    return f32(x >> 8u) * (1.0 / 16777216.0);
}

fn stream_key(seed: u32, pixel: u32, pass_index: u32) -> u32 {
    return pcg_hash(pcg_hash(pcg_hash(seed) ^ pixel) ^ pass_index);
}

fn stream_at(key: u32, dim: u32) -> u32 {
    return pcg_hash(key ^ pcg_hash(dim));
}

fn stream_f32(key: u32, dim: u32) -> f32 {
    return u32_to_unit_f32(stream_at(key, dim));
}
