//! The test sky of the environment-map tests on both backends: a coloured
//! sky over a darker ground with a black patch, and a bright disc (the sun),
//! so that rows, columns and colours all differ and importance sampling has
//! a peak to find.

/// The sun: its centre `(u, v)` in the map, its radius in `uv` and its
/// radiance.
pub struct Sun {
    pub uv: (f32, f32),
    pub radius: f32,
    pub radiance: [f32; 3],
}

/// The sky's radiance at map coordinates `(u, v)`.
pub fn sky_texel(u: f32, v: f32, sun: &Sun) -> [f32; 3] {
    if (u - sun.uv.0).powi(2) + (v - sun.uv.1).powi(2) < sun.radius.powi(2) {
        sun.radiance
    } else if v < 0.5 {
        [0.3 + 0.4 * u, 0.5, 1.0 - 0.3 * v]
    } else if (u - 0.2).abs() < 0.1 {
        [0.0, 0.0, 0.0]
    } else {
        [0.3, 0.2, 0.1]
    }
}
