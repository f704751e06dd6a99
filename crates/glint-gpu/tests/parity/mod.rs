//! The parity kernels' query and result structs, shared by
//! `gpu_parity.rs`, which uploads and reads them, and `layout.rs`, which
//! checks each against naga's reflection of its kernel's WGSL twin.

use bytemuck::{Pod, Zeroable};

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ParityIn {
    pub n: [f32; 3],
    pub alpha: f32,
    pub l: [f32; 3],
    pub mis_p: f32,
    pub v: [f32; 3],
    pub mis_q: f32,
    pub kd: [f32; 3],
    pub _pad0: f32,
    pub ks: [f32; 3],
    pub _pad1: f32,
    pub u: [f32; 3],
    pub _pad2: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Default, Pod, Zeroable, Debug)]
pub struct ParityOut {
    pub d: f32,
    pub g: f32,
    pub pdf: f32,
    pub sample_pdf: f32,
    pub f: [f32; 3],
    pub sample_valid: f32,
    pub eval: [f32; 3],
    pub w_equal: f32,
    pub sample_l: [f32; 3],
    pub w_balance: f32,
    pub sample_weight: [f32; 3],
    pub w_power: f32,
    pub eval_pdf_f: [f32; 3],
    pub eval_pdf_pdf: f32,
    pub sample_flags: u32,
    pub sample_eta: f32,
    pub lobes: u32,
    pub _pad3: u32,
}

/// A texture query of `shaders/texture_parity.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct TextureQuery {
    pub uv0: [f32; 2],
    pub uv1: [f32; 2],
    pub uv2: [f32; 2],
    pub texture: u32,
    pub slots: u32,
    /// Its UV block's first word.
    pub uvs: u32,
    pub _pad: [u32; 3],
    pub s: [f32; 4],
    pub tangent: [f32; 4],
    pub ng: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct TextureResult {
    pub sample: [f32; 4],
    /// The textured material's payload (`Model::gpu_payload`) and tag.
    pub payload: [f32; glint_core::brdf::MATERIAL_PAYLOAD_WORDS],
    pub emission: [f32; 3],
    pub model: u32,
    pub normal: [f32; 3],
    pub _pad: f32,
    /// The clear coat's normal texture's normal.
    pub coat_normal: [f32; 3],
    pub _pad1: f32,
}

/// A material and directions of `shaders/model_parity.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ModelParityIn {
    pub n: [f32; 3],
    pub model: u32,
    pub l: [f32; 3],
    pub _pad0: f32,
    pub v: [f32; 3],
    pub _pad1: f32,
    pub u: [f32; 3],
    pub _pad2: f32,
    pub payload: [f32; glint_core::brdf::MATERIAL_PAYLOAD_WORDS],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ModelParityOut {
    pub eval: [f32; 3],
    pub pdf: f32,
    pub eval_pdf_f: [f32; 3],
    pub eval_pdf_pdf: f32,
    pub sample_l: [f32; 3],
    pub sample_pdf: f32,
    pub sample_weight: [f32; 3],
    pub sample_valid: f32,
    pub diffuse: [f32; 3],
    pub sample_flags: u32,
    pub specular: [f32; 3],
    pub sample_eta: f32,
    pub d: f32,
    pub vis: f32,
    pub g1: f32,
    pub lobes: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct MapQuery {
    pub u: [f32; 2],
    pub _pad: [f32; 2],
    pub dir: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct MapResult {
    pub wi: [f32; 3],
    pub pdf: f32,
    pub radiance: [f32; 3],
    pub valid: f32,
    pub lookup: [f32; 3],
    pub pdf_dir: f32,
    pub row: u32,
    pub texel: u32,
    pub _pad: [u32; 2],
}

/// `BvhQuery` and `BvhResult` in `bvh_parity.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Default, Pod, Zeroable)]
pub struct BvhQuery {
    pub origin: [f32; 3],
    pub t_max: f32,
    pub dir: [f32; 3],
    pub _pad: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Default, Pod, Zeroable, Debug)]
pub struct BvhResult {
    pub t: f32,
    pub index: u32,
    pub b1: f32,
    pub b2: f32,
    pub kind: u32,
    pub occluded: u32,
    pub instance: u32,
    pub _pad: u32,
}
