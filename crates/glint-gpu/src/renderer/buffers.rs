//! The GPU's copies of a scene and the accumulation: every storage buffer
//! the path tracer binds, uploaded as glint-core stores the scene.

use std::borrow::Cow;

use bytemuck::Pod;
use glint_core::bvh::instances::pack;
use glint_core::geometry::Geometry;
use glint_core::scene::Scene;
use rayon::prelude::*;
use wgpu::util::DeviceExt;

use super::{PARAMS_USAGE, PREVIEW_STRIDE};
use crate::bindings::{Binding, TEXEL_BINDINGS, TRIANGLE_BINDINGS};
use crate::device::{GpuContext, GpuError};
use crate::layout::{
    Coverage, GpuMaterial, GpuParams, Instance, Light, MaterialTextures, PunctualLight, Sphere,
    TextureInfo, TriangleColors,
};

/// The scene's arrays on the GPU, one buffer per binding.
pub(super) struct SceneBuffers {
    pub materials: wgpu::Buffer,
    /// The triangles' words, in order over up to [`TRIANGLE_BINDINGS`]
    /// bindings ([`triangle_words_per_binding`] each; the unused ones hold
    /// one dummy).
    pub triangles: [wgpu::Buffer; TRIANGLE_BINDINGS],
    pub wide_nodes: wgpu::Buffer,
    pub wide_leaves: wgpu::Buffer,
    pub spheres: wgpu::Buffer,
    pub lights: wgpu::Buffer,
    pub punctual_lights: wgpu::Buffer,
    pub environment_map: wgpu::Buffer,
    /// The texels, in order over up to [`TEXEL_BINDINGS`] bindings
    /// ([`texel_words_per_binding`] each), as the triangles.
    pub texels: [wgpu::Buffer; TEXEL_BINDINGS],
    pub texture_infos: wgpu::Buffer,
    pub material_textures: wgpu::Buffer,
    pub triangle_uvs: wgpu::Buffer,
    pub coverage: wgpu::Buffer,
    pub triangle_colors: wgpu::Buffer,
    pub instances: wgpu::Buffer,
    /// glint-core's `brdf::albedo_tables()`: GGX's albedo, for the energy
    /// compensation, and the sheen's, for its albedo scaling.
    pub albedo_tables: wgpu::Buffer,
    /// glint-core's `texture::texel_decode()`.
    pub texel_decode: wgpu::Buffer,
}

impl SceneBuffers {
    /// The bytes the scene's arrays take on the GPU.
    pub fn bytes(&self) -> u64 {
        [
            &self.materials,
            &self.triangles[0],
            &self.triangles[1],
            &self.triangles[2],
            &self.triangles[3],
            &self.wide_nodes,
            &self.wide_leaves,
            &self.spheres,
            &self.lights,
            &self.punctual_lights,
            &self.environment_map,
            &self.texels[0],
            &self.texels[1],
            &self.texels[2],
            &self.texels[3],
            &self.texture_infos,
            &self.material_textures,
            &self.triangle_uvs,
            &self.coverage,
            &self.triangle_colors,
            &self.instances,
            &self.albedo_tables,
            &self.texel_decode,
        ]
        .iter()
        .map(|b| b.size())
        .sum()
    }

    /// Uploads `scene`; an array over the adapter's binding limit is a
    /// [`GpuError::BufferTooLarge`] naming it.
    pub fn upload(ctx: &GpuContext, scene: &Scene) -> Result<Self, GpuError> {
        let copy_dst = wgpu::BufferUsages::COPY_DST;
        // The arrays an edit rewrites are also read back by tests.
        let edited = copy_dst | wgpu::BufferUsages::COPY_SRC;
        let materials: Vec<GpuMaterial> = scene.materials().iter().map(GpuMaterial::from).collect();
        let packed = pack(scene.bvh(), scene.instances());
        let env_words = scene
            .environment_map()
            .as_ref()
            .map_or_else(Vec::new, |m| m.gpu_words());
        Ok(Self {
            materials: storage(ctx, "materials", &materials, edited)?,
            triangles: split_triangles(ctx, scene.triangles())?,
            wide_nodes: storage(ctx, "wide_nodes", &packed.nodes, copy_dst)?,
            wide_leaves: storage::<[u32; 2]>(ctx, "wide_leaves", &packed.leaves, copy_dst)?,
            instances: storage::<Instance>(ctx, "instances", &packed.instances, copy_dst)?,
            albedo_tables: storage::<f32>(
                ctx,
                "albedo_tables",
                &glint_core::brdf::albedo_tables(),
                copy_dst,
            )?,
            texel_decode: storage::<f32>(
                ctx,
                "texel_decode",
                glint_core::texture::texel_decode(),
                copy_dst,
            )?,
            spheres: storage::<Sphere>(ctx, "spheres", scene.spheres(), copy_dst)?,
            lights: storage::<Light>(ctx, "lights", &scene.lights().lights, edited)?,
            punctual_lights: storage::<PunctualLight>(
                ctx,
                "punctual_lights",
                scene.punctual_lights(),
                copy_dst,
            )?,
            environment_map: storage::<f32>(ctx, "environment_map", &env_words, copy_dst)?,
            texels: split_texels(ctx, &scene.textures().words)?,
            texture_infos: storage::<TextureInfo>(
                ctx,
                "texture_infos",
                &scene.textures().infos,
                copy_dst,
            )?,
            material_textures: storage::<MaterialTextures>(
                ctx,
                "material_textures",
                scene.material_textures(),
                edited,
            )?,
            triangle_uvs: storage::<u32>(
                ctx,
                "triangle_uvs",
                &scene.triangle_uvs().words,
                copy_dst,
            )?,
            coverage: storage::<Coverage>(ctx, "coverage", scene.coverage(), copy_dst)?,
            triangle_colors: storage::<TriangleColors>(
                ctx,
                "triangle_colors",
                scene.triangle_colors(),
                copy_dst,
            )?,
        })
    }
}

/// The per-pixel sums (`accum`, `accum_sq`, their Kahan compensation
/// `accum_c`), the preview's blocks, the denoiser's features (two vec4
/// sums a pixel, albedo then normal, where they are kept; else one unused
/// element), and the per-dispatch parameters.
pub(super) struct PassBuffers {
    pub params: wgpu::Buffer,
    pub accum: wgpu::Buffer,
    pub accum_sq: wgpu::Buffer,
    pub accum_c: wgpu::Buffer,
    pub preview: wgpu::Buffer,
    pub features: wgpu::Buffer,
}

impl PassBuffers {
    pub fn new(ctx: &GpuContext, params: &GpuParams, features: bool) -> Result<Self, GpuError> {
        let (width, height) = (params.width, params.height);
        let n_pix = u64::from(width) * u64::from(height);
        check_size(ctx, "accum", n_pix * 16)?;
        let usage = wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST;
        let buffer = |label: &'static str, size: u64| {
            ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        let preview_px =
            u64::from(width.div_ceil(PREVIEW_STRIDE)) * u64::from(height.div_ceil(PREVIEW_STRIDE));
        Ok(Self {
            params: ctx
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("params"),
                    contents: bytemuck::bytes_of(params),
                    usage: PARAMS_USAGE,
                }),
            accum: buffer("accum", n_pix * 16),
            accum_sq: buffer("accum_sq", n_pix * 16),
            accum_c: buffer("accum_c", n_pix * 16),
            preview: buffer("preview", preview_px * 16),
            features: if features {
                check_size(ctx, "features", n_pix * 32)?;
                buffer("features", n_pix * 32)
            } else {
                buffer("features (not kept)", 32)
            },
        })
    }
}

/// Every binding of the path tracer with its buffer, by name.
pub(super) fn bindings<'a>(
    scene: &'a SceneBuffers,
    pass: &'a PassBuffers,
) -> [(Binding, &'a wgpu::Buffer); 29] {
    [
        (Binding::Params, &pass.params),
        (Binding::Materials, &scene.materials),
        (Binding::TriangleWords, &scene.triangles[0]),
        (Binding::TriangleWords1, &scene.triangles[1]),
        (Binding::TriangleWords2, &scene.triangles[2]),
        (Binding::TriangleWords3, &scene.triangles[3]),
        (Binding::WideNodes, &scene.wide_nodes),
        (Binding::Spheres, &scene.spheres),
        (Binding::Lights, &scene.lights),
        (Binding::Accum, &pass.accum),
        (Binding::AccumSq, &pass.accum_sq),
        (Binding::AccumC, &pass.accum_c),
        (Binding::Preview, &pass.preview),
        (Binding::PunctualLights, &scene.punctual_lights),
        (Binding::EnvironmentMap, &scene.environment_map),
        (Binding::Texels, &scene.texels[0]),
        (Binding::Texels1, &scene.texels[1]),
        (Binding::Texels2, &scene.texels[2]),
        (Binding::Texels3, &scene.texels[3]),
        (Binding::TexelDecode, &scene.texel_decode),
        (Binding::TextureInfos, &scene.texture_infos),
        (Binding::MaterialTextures, &scene.material_textures),
        (Binding::TriangleUvs, &scene.triangle_uvs),
        (Binding::WideLeaves, &scene.wide_leaves),
        (Binding::Coverage, &scene.coverage),
        (Binding::TriangleColors, &scene.triangle_colors),
        (Binding::Instances, &scene.instances),
        (Binding::AlbedoTables, &scene.albedo_tables),
        (Binding::Features, &pass.features),
    ]
}

/// How many 16-byte words one of the triangles' bindings holds: as many as
/// the adapter's binding limit allows (or the context's cap).
pub(crate) fn triangle_words_per_binding(ctx: &GpuContext) -> u64 {
    (ctx.triangle_binding_limit() / 16).max(1)
}

/// How many texels one of the texels' bindings holds, as
/// [`triangle_words_per_binding`].
pub(crate) fn texel_words_per_binding(ctx: &GpuContext) -> u64 {
    (ctx.texel_binding_limit() / 16).max(1)
}

/// The triangles' words (glint-core's `Geometry::gpu_word`: faces, then
/// the vertices they share) over [`TRIANGLE_BINDINGS`] bindings
/// ([`split_words`]).
fn split_triangles(
    ctx: &GpuContext,
    triangles: &Geometry,
) -> Result<[wgpu::Buffer; TRIANGLE_BINDINGS], GpuError> {
    split_words(
        ctx,
        ["triangles", "triangles_1", "triangles_2", "triangles_3"],
        "triangles (over 4 bindings)",
        triangle_words_per_binding(ctx),
        triangles.gpu_words(),
        |words| {
            Cow::Owned(
                words
                    .into_par_iter()
                    .map(|w| triangles.gpu_word(w))
                    .collect(),
            )
        },
    )
}

/// The texture array's words over [`TEXEL_BINDINGS`] bindings ([`split_words`]): a texture may straddle
/// two.
fn split_texels(
    ctx: &GpuContext,
    texels: &[[u32; 4]],
) -> Result<[wgpu::Buffer; TEXEL_BINDINGS], GpuError> {
    split_words(
        ctx,
        ["texels", "texels_1", "texels_2", "texels_3"],
        "texels (over 4 bindings)",
        texel_words_per_binding(ctx),
        texels.len() as u64,
        |k| Cow::Borrowed(&texels[k.start as usize..k.end as usize]),
    )
}

/// `n` 16-byte words over four bindings in order, `per` each (the
/// kernel's `triangle_word` and `texel` find a word's binding by the same
/// division; a binding left empty holds one dummy), `words(range)` the
/// words of a range (made, or borrowed where they are stored so); more
/// than they hold together, or than a u32 indexes, is a
/// [`GpuError::BufferTooLarge`] that counts them all.
fn split_words<'a, T: Pod + Default>(
    ctx: &GpuContext,
    names: [&'static str; 4],
    what: &'static str,
    per: u64,
    n: u64,
    words: impl Fn(std::ops::Range<u64>) -> Cow<'a, [T]>,
) -> Result<[wgpu::Buffer; 4], GpuError> {
    const { assert!(size_of::<T>() == 16, "a word is 16 bytes") };
    if n > per * 4 || n > u64::from(u32::MAX) {
        return Err(GpuError::BufferTooLarge {
            buffer: what,
            size: n * 16,
            limit: per * 16,
            adapter: ctx.adapter_name.clone(),
        });
    }
    let mut out = Vec::with_capacity(4);
    for (k, name) in names.into_iter().enumerate() {
        let range = (k as u64 * per).min(n)..((k as u64 + 1) * per).min(n);
        out.push(storage::<T>(
            ctx,
            name,
            &words(range),
            wgpu::BufferUsages::COPY_DST,
        )?);
    }
    Ok(out
        .try_into()
        .unwrap_or_else(|_| unreachable!("four bindings")))
}

/// A storage buffer holding `data` (one default element when it is
/// empty: WGSL has no zero-length binding), within the adapter's limits.
fn storage<T: Pod + Default>(
    ctx: &GpuContext,
    name: &'static str,
    data: &[T],
    usage: wgpu::BufferUsages,
) -> Result<wgpu::Buffer, GpuError> {
    let dummy = [T::default()];
    let data: &[T] = if data.is_empty() { &dummy } else { data };
    let bytes: &[u8] = bytemuck::cast_slice(data);
    check_size(ctx, name, bytes.len() as u64)?;
    Ok(ctx
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(name),
            contents: bytes,
            usage: wgpu::BufferUsages::STORAGE | usage,
        }))
}

/// The adapter's binding limit, as an error that names the buffer.
fn check_size(ctx: &GpuContext, name: &'static str, size: u64) -> Result<(), GpuError> {
    let limit = ctx.binding_limit();
    if size > limit {
        return Err(GpuError::BufferTooLarge {
            buffer: name,
            size,
            limit,
            adapter: ctx.adapter_name.clone(),
        });
    }
    Ok(())
}
