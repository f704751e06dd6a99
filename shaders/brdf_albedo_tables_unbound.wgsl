// The test kernels that do not bind the albedo tables (all but the path
// tracer and model_parity.wgsl) compose this stand-in for them, so that
// brdf_ggx.wgsl's albedo_lookup compiles there; they never evaluate a
// sheen or turn the energy compensation (GGX_COMPENSATION) on.
var<private> albedo_tables: array<f32, 1>;
