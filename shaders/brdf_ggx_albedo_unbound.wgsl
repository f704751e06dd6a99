// The test kernels that do not bind the GGX albedo table (all but the path
// tracer and model_parity.wgsl) compose this stand-in for it, so that
// brdf_ggx.wgsl's ggx_albedo compiles there; they never turn the energy
// compensation (GGX_COMPENSATION) on.
var<private> ggx_albedo_table: array<f32, 1>;
