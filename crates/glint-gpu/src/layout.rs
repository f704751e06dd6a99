//! Structs shared with WGSL: `#[repr(C)]` + bytemuck on the Rust side is
//! the one source of truth; `tests/layout.rs` reflects the WGSL with naga
//! and asserts every size, alignment and field offset. The scene's own
//! arrays (spheres, lights, punctual lights) are uploaded as glint-core
//! stores them; the triangles and the BVH's nodes in the compact forms
//! glint-core makes for the GPU (`Geometry::gpu_word`,
//! `WideBvh::gpu_nodes`).

use bytemuck::{Pod, Zeroable};
use glint_core::brdf::{MATERIAL_PAYLOAD_WORDS, Material};
use glint_core::camera::Camera;

pub use glint_core::bvh::wide::GpuWideNode;
pub use glint_core::coverage::Coverage;
pub use glint_core::geometry::TriangleColors;
pub use glint_core::instance::Instance;
pub use glint_core::light::{EnvironmentLight, EnvironmentMap, Light, LightSet, PunctualLight};
pub use glint_core::scene::{Sphere, Triangle, TriangleUvs};
pub use glint_core::texture::{MaterialTextures, TextureInfo};

/// `Material` in WGSL (`common.wgsl`): a header of the emission and the
/// model's tag, then the model's parameters as `Model::gpu_payload` packs
/// them (read back by the model's WGSL file). A model with more parameters
/// needs no new fields here, only room in the payload.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuMaterial {
    pub emission: [f32; 3],
    pub model: u32,
    pub payload: [f32; MATERIAL_PAYLOAD_WORDS],
}

impl From<&Material> for GpuMaterial {
    fn from(m: &Material) -> Self {
        Self {
            emission: m.emission.into(),
            model: m.model.kind() as u32,
            payload: m.model.gpu_payload(),
        }
    }
}

/// `Params` in WGSL: the camera and the pass being rendered.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuParams {
    pub cam_position: [f32; 3],
    pub width: u32,
    pub cam_forward: [f32; 3],
    pub height: u32,
    pub cam_up: [f32; 3],
    pub pass_index: u32,
    pub cam_right: [f32; 3],
    pub seed: u32,
    pub tan_half_fov: f32,
    pub aspect: f32,
    pub row_offset: u32,
    pub light_count: u32,
    /// 1 for a pass; `PREVIEW_STRIDE` for the preview's blocks.
    pub preview_stride: u32,
    /// The environment's index in the light array, or `NO_LIGHT`.
    pub environment_light: u32,
    /// The environment map's size and `∫∫ func du dv` (0 without one) and
    /// its rotation's (cos, sin).
    pub env_width: u32,
    pub env_height: u32,
    pub env_integral: f32,
    /// An orthographic camera's half view height; 0 for a perspective one.
    pub ortho_half_height: f32,
    pub env_rotation: [f32; 2],
    /// The environment's radiance (a map's tint; 0 without one): the
    /// scene's `EnvironmentLight`.
    pub environment_radiance: [f32; 3],
    pub _pad2: u32,
}

impl GpuParams {
    /// The same camera numbers the CPU uses: `tan(yfov/2)` and W/H in f32.
    /// `lights` is the scene's light set (its length and environment),
    /// `environment` the environment's radiance and image, if it has them.
    pub fn new(
        camera: &Camera,
        width: u32,
        height: u32,
        seed: u32,
        lights: &LightSet,
        environment: (Option<&EnvironmentLight>, Option<&EnvironmentMap>),
    ) -> Self {
        let (light, map) = environment;
        Self {
            environment_radiance: light.map_or([0.0; 3], |e| e.radiance.into()),
            env_width: map.map_or(0, |m| m.width),
            env_height: map.map_or(0, |m| m.height),
            env_integral: map.map_or(0.0, |m| m.integral),
            env_rotation: map.map_or([1.0, 0.0], |m| m.rotation),
            cam_position: camera.position.into(),
            cam_forward: camera.forward.into(),
            cam_up: camera.up.into(),
            cam_right: camera.right.into(),
            tan_half_fov: (0.5 * camera.yfov).tan(),
            ortho_half_height: camera.ortho_half_height,
            aspect: width as f32 / height as f32,
            width,
            height,
            seed,
            light_count: lights.lights.len() as u32,
            preview_stride: 1,
            environment_light: lights.environment,
            ..Default::default()
        }
    }
}

/// `DisplayParams` in `display.wgsl`: the tonemap of the accumulation.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct DisplayParams {
    pub width: u32,
    pub height: u32,
    /// Completed passes.
    pub passes: u32,
    /// 2^exposure.
    pub scale: f32,
    /// Rows `0..row_cursor` already hold one sample of the pass in progress.
    pub row_cursor: u32,
    /// Block size of the preview (1: no preview).
    pub preview_stride: u32,
    /// Rows of preview blocks done.
    pub preview_rows: u32,
    /// The tone mapper (`glint_core::tonemap::Tonemap` as its tag).
    pub tonemap: u32,
}
