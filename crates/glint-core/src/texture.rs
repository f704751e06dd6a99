//! Textures as glTF defines them for the metallic-roughness model: RGBA
//! texels (8-bit images as their bytes, decoded through one table per
//! transfer function at each fetch; 16-bit and float ones as linear
//! `f32`), the
//! sampler's wrap modes and filter, a `texCoord` set and
//! `KHR_texture_transform`. What the texels mean for a material (the
//! factors times the texels, mapped onto a model) is
//! [`crate::metallic_roughness`]. Mirrored in `shaders/texture.wgsl`.
//!
//! Image convention (glTF): UV (0, 0) is the image's top-left corner, `u`
//! to the right and `v` down; texel (i, j) covers
//! `[i/w, (i+1)/w) × [j/h, (j+1)/h)`, row 0 at the top. Nearest picks the
//! texel holding the UV; linear interpolates the four texel centres around
//! it (texel centres at `(i + ½)/w`). No mipmaps: a minification filter is
//! read as its magnification's nearest or linear.

use bytemuck::{Pod, Zeroable};
use glam::{Vec2, Vec3, Vec4};

/// No texture in this slot.
pub const NO_TEXTURE: u32 = u32::MAX;

/// The sampler's wrap modes (glTF `wrapS`/`wrapT`).
pub const WRAP_REPEAT: u32 = 0;
pub const WRAP_CLAMP: u32 = 1;
pub const WRAP_MIRROR: u32 = 2;

/// How a texture's texels are stored in [`Textures::words`]
/// ([`TextureInfo::format`]): one 16-byte word a texel, its four linear
/// `f32` (16-bit and float images, and the texels made in code).
pub const TEXELS_RGBA32F: u32 = 0;
/// Four texels a word, a byte a channel (lowest byte red), each byte `b`
/// read as the linear table's `b/255` (8-bit images of non-colour data:
/// normals, metallic-roughness, occlusion).
pub const TEXELS_RGBA8: u32 = 1;
/// As [`TEXELS_RGBA8`], with red, green and blue through the sRGB table
/// ([`srgb_to_linear`]`(b/255)`) and alpha linear, as glTF's colour
/// textures are coded. A quarter of the `f32` texel's bytes; a table
/// lookup gives the GPU the CPU's decoded value bit for bit, which its own
/// `pow` and division would not.
pub const TEXELS_RGBA8_SRGB: u32 = 2;

/// Where each decoding table starts in [`texel_decode`] (the GPU's
/// `texel_decode` binding): byte `b` of an sRGB colour channel is entry
/// `SRGB_DECODE + b`, any other byte `LINEAR_DECODE + b`.
pub const SRGB_DECODE: u32 = 0;
pub const LINEAR_DECODE: u32 = 256;

/// One texture in the texel array (`TextureInfo` in `shaders/common.wgsl`):
/// its first 16-byte word, size, and sampler (`wrap_s`, `wrap_t`,
/// `linear`) with its texels' format.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct TextureInfo {
    pub offset: u32,
    pub width: u32,
    pub height: u32,
    /// `wrap_s | wrap_t << 2 | linear << 4 | format << 5` (a `TEXELS_*`).
    pub sampler: u32,
}

impl TextureInfo {
    pub fn wrap_s(&self) -> u32 {
        self.sampler & 3
    }
    pub fn wrap_t(&self) -> u32 {
        (self.sampler >> 2) & 3
    }
    pub fn linear(&self) -> bool {
        (self.sampler >> 4) & 1 != 0
    }
    /// The `TEXELS_*` its texels are stored in.
    pub fn format(&self) -> u32 {
        (self.sampler >> 5) & 3
    }
    pub fn sampler_bits(wrap_s: u32, wrap_t: u32, linear: bool) -> u32 {
        wrap_s | wrap_t << 2 | u32::from(linear) << 4
    }
}

/// A texture reference of a material slot as the loader reads it: which
/// texture, which UV set, and the `KHR_texture_transform` matrix (rows
/// `m0`, `m1` of `uv' = M · (u, v, 1)`; the identity without the
/// extension). The loader applies it to the vertices' UVs
/// ([`TriangleUvs`](crate::geometry::TriangleUvs), one row per distinct mapping); the renderers
/// see only the texture index and the row its slot reads.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct TextureRef {
    pub index: u32,
    pub tex_coord: u32,
    pub _pad: [u32; 2],
    pub m0: [f32; 4],
    pub m1: [f32; 4],
}

impl Default for TextureRef {
    fn default() -> Self {
        Self::none()
    }
}

impl TextureRef {
    pub fn none() -> Self {
        Self {
            index: NO_TEXTURE,
            tex_coord: 0,
            _pad: [0; 2],
            m0: [1.0, 0.0, 0.0, 0.0],
            m1: [0.0, 1.0, 0.0, 0.0],
        }
    }

    /// `KHR_texture_transform`: `uv' = T(offset) · R(rotation) · S(scale) ·
    /// uv`, with the extension's rotation matrix
    /// `[[cos r, sin r], [−sin r, cos r]]` (counter-clockwise in UV space,
    /// whose v points down).
    pub fn transformed(
        index: u32,
        tex_coord: u32,
        offset: Vec2,
        rotation: f32,
        scale: Vec2,
    ) -> Self {
        let (s, c) = rotation.sin_cos();
        Self {
            index,
            tex_coord,
            _pad: [0; 2],
            m0: [c * scale.x, s * scale.y, offset.x, 0.0],
            m1: [-s * scale.x, c * scale.y, offset.y, 0.0],
        }
    }

    /// The transformed UV of this slot. Applied to each vertex's UV when
    /// the mesh loads ([`TriangleUvs`](crate::geometry::TriangleUvs) holds each UV row, a mapping its slots share):
    /// the transform is affine, so it commutes with the barycentric
    /// interpolation at a hit, and the GPU then does no transform (whose
    /// `a·u + b·v + c` the software adapter's compiler rounds its own way).
    pub fn uv(&self, uv: Vec2) -> Vec2 {
        Vec2::new(
            self.m0[0] * uv.x + self.m0[1] * uv.y + self.m0[2],
            self.m1[0] * uv.x + self.m1[1] * uv.y + self.m1[2],
        )
    }
}

/// A material's texture slots, the indices of [`MaterialTextures::slots`]
/// (`SLOT_*` in `shaders/common.wgsl`). Adding a texture of a material is
/// a slot here, its place in the loader (`io/gltf_scene/material.rs`) and
/// its use in [`crate::metallic_roughness::textured_material`] and its WGSL
/// twin; UV storage, emptying and the parity follow.
#[repr(usize)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// sRGB RGB scales the base colour, its alpha the coverage.
    BaseColor = 0,
    /// Roughness in G, metalness in B (glTF).
    MetallicRoughness = 1,
    /// sRGB; scales the material's emission (emissiveFactor × strength).
    Emissive = 2,
    /// Tangent-space normals (linear), with `normal_scale` on X and Y.
    Normal = 3,
    /// KHR_materials_specular's specularTexture: its alpha scales the
    /// specular factor.
    Specular = 4,
    /// KHR_materials_specular's specularColorTexture: sRGB RGB scales the
    /// specular colour.
    SpecularColor = 5,
    /// KHR_materials_clearcoat's clearcoatTexture: R scales the coat.
    Clearcoat = 6,
    /// KHR_materials_clearcoat's clearcoatRoughnessTexture: G scales the
    /// coat's roughness.
    ClearcoatRoughness = 7,
    /// KHR_materials_sheen's sheenColorTexture: sRGB RGB scales the sheen
    /// colour.
    SheenColor = 8,
    /// KHR_materials_sheen's sheenRoughnessTexture: alpha scales the
    /// sheen's roughness.
    SheenRoughness = 9,
    /// KHR_materials_clearcoat's clearcoatNormalTexture: the coat's own
    /// tangent-space normals, with `clearcoat_normal_scale` (without it
    /// the coat takes the interpolated vertex normal, not `Normal`'s).
    ClearcoatNormal = 10,
    /// KHR_materials_transmission's transmissionTexture: R scales the
    /// transmission.
    Transmission = 11,
}

/// The number of [`Slot`]s.
pub const SLOTS: usize = 12;

/// The most distinct UV mappings (a `texCoord` set under one
/// `KHR_texture_transform`) a material's slots may use: the rows of a
/// [`TriangleUvs`](crate::geometry::TriangleUvs).
pub const UV_ROWS: usize = 6;

/// Bits of [`MaterialTextures::slot_rows`] per slot (`ROW_BITS` in
/// `shaders/common.wgsl`).
pub const ROW_BITS: usize = 3;

/// Slots whose rows one word of [`MaterialTextures::slot_rows`] holds
/// (`SLOTS_PER_ROW_WORD` in `shaders/common.wgsl`).
pub const SLOTS_PER_ROW_WORD: usize = 32 / ROW_BITS;

/// The words of [`MaterialTextures::slot_rows`] (`ROW_WORDS` in
/// `shaders/common.wgsl`).
pub const ROW_WORDS: usize = SLOTS.div_ceil(SLOTS_PER_ROW_WORD);

// Every row fits its bits.
const _: () = assert!(UV_ROWS <= 1 << ROW_BITS);

/// Where `slot`'s row sits in [`MaterialTextures::slot_rows`]: its word and
/// the shift within it (`material_row` in `shaders/texture.wgsl`).
fn row_place(slot: usize) -> (usize, usize) {
    (
        slot / SLOTS_PER_ROW_WORD,
        ROW_BITS * (slot % SLOTS_PER_ROW_WORD),
    )
}

impl Slot {
    /// Its name in messages and the inspector.
    pub fn label(self) -> &'static str {
        match self {
            Slot::BaseColor => "base colour",
            Slot::MetallicRoughness => "metallic-roughness",
            Slot::Emissive => "emissive",
            Slot::Normal => "normal",
            Slot::Specular => "specular",
            Slot::SpecularColor => "specular colour",
            Slot::Clearcoat => "clear coat",
            Slot::ClearcoatRoughness => "coat roughness",
            Slot::SheenColor => "sheen colour",
            Slot::SheenRoughness => "sheen roughness",
            Slot::ClearcoatNormal => "coat normal",
            Slot::Transmission => "transmission",
        }
    }

    pub const ALL: [Slot; SLOTS] = [
        Slot::BaseColor,
        Slot::MetallicRoughness,
        Slot::Emissive,
        Slot::Normal,
        Slot::Specular,
        Slot::SpecularColor,
        Slot::Clearcoat,
        Slot::ClearcoatRoughness,
        Slot::SheenColor,
        Slot::SheenRoughness,
        Slot::ClearcoatNormal,
        Slot::Transmission,
    ];
}

/// A material's UV rows ([`uv_rows`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvRows {
    /// Each row's mapping (the set and transform of its first slot).
    pub rows: [TextureRef; UV_ROWS],
    /// How many rows are used (the triangles store these).
    pub count: usize,
    /// Each slot's row, as [`MaterialTextures::slot_rows`] holds it.
    pub packed: [u32; ROW_WORDS],
    /// More distinct mappings than [`UV_ROWS`]: the slots past them read
    /// row 0.
    pub overflow: bool,
}

/// The UV rows of a material whose slots reference `refs` (in [`Slot`]
/// order): the distinct mappings (set and transform) of the slots with a
/// texture, in slot order, and each slot's row (an empty slot reads row
/// 0).
pub fn uv_rows(refs: &[TextureRef; SLOTS]) -> UvRows {
    let mut out = UvRows {
        rows: [TextureRef::none(); UV_ROWS],
        count: 0,
        packed: [0; ROW_WORDS],
        overflow: false,
    };
    let mut used = 0;
    let mut rows = [0; SLOTS];
    let same =
        |a: &TextureRef, b: &TextureRef| a.tex_coord == b.tex_coord && a.m0 == b.m0 && a.m1 == b.m1;
    for (k, r) in refs.iter().enumerate() {
        if r.index == NO_TEXTURE {
            continue;
        }
        let row = match out.rows[..used].iter().position(|x| same(x, r)) {
            Some(i) => i,
            None if used < UV_ROWS => {
                out.rows[used] = *r;
                used += 1;
                used - 1
            }
            None => {
                out.overflow = true;
                0
            }
        };
        rows[k] = row;
    }
    out.packed = pack_rows(&rows);
    out.count = used;
    out
}

/// Each slot's UV row packed as [`MaterialTextures::slot_rows`] holds them.
pub fn pack_rows(rows: &[usize; SLOTS]) -> [u32; ROW_WORDS] {
    let mut packed = [0; ROW_WORDS];
    for (k, &row) in rows.iter().enumerate() {
        let (word, shift) = row_place(k);
        packed[word] |= (row as u32) << shift;
    }
    packed
}

/// A material's glTF metallic-roughness inputs, kept so that textures can
/// scale them per texel (`MaterialTextures` in `shaders/common.wgsl`, one
/// per material, uploaded only for a textured scene): the factors, the
/// slots' texture indices and the UV row each slot reads (the rows' sets
/// and transforms are resolved into each triangle's
/// [`TriangleUvs`](crate::geometry::TriangleUvs) when the mesh loads).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MaterialTextures {
    /// baseColorFactor (rgb) and metallicFactor.
    pub base_metallic: [f32; 4],
    /// KHR_materials_specular's specularColorFactor (rgb) and roughnessFactor.
    pub specular_color_roughness: [f32; 4],
    /// KHR_materials_sheen's sheenColorFactor (rgb) and
    /// sheenRoughnessFactor (black and 0 without it: no sheen).
    pub sheen_color_roughness: [f32; 4],
    /// KHR_materials_volume's attenuationColor (rgb) and
    /// attenuationDistance (white and 1 without it: no absorption; an
    /// infinite distance is written as white).
    pub attenuation: [f32; 4],
    /// Each [`Slot`]'s texture, or [`NO_TEXTURE`].
    pub slots: [u32; SLOTS],
    /// Each slot's UV row, 3 bits per slot from slot 0 up, ten slots a
    /// word ([`Self::row`]).
    pub slot_rows: [u32; ROW_WORDS],
    /// normalTexture's scale.
    pub normal_scale: f32,
    /// KHR_materials_specular's specularFactor.
    pub specular_factor: f32,
    /// KHR_materials_ior's ior (1.5 without it; 0 makes the specular
    /// colour F0 itself, as a specular-glossiness material is mapped).
    pub ior: f32,
    /// The model the factors map onto: [`crate::brdf::MODEL_GLTF_PBR`]
    /// (glTF's own BRDF), or [`crate::brdf::MODEL_COOK_TORRANCE`] (the
    /// chapter's model, `--gltf-brdf phong`).
    pub model: u32,
    /// KHR_materials_clearcoat's clearcoatFactor and
    /// clearcoatRoughnessFactor (0 and 0 without it: no coat).
    pub clearcoat: f32,
    pub clearcoat_roughness: f32,
    /// clearcoatNormalTexture's scale.
    pub clearcoat_normal_scale: f32,
    /// KHR_materials_transmission's transmissionFactor (0 without it).
    pub transmission: f32,
    /// KHR_materials_volume's thicknessFactor (0 without it: thin-walled).
    pub thickness: f32,
    pub _pad: u32,
}

impl Default for MaterialTextures {
    fn default() -> Self {
        Self::factors(Vec3::ONE, 0.0, 1.0)
    }
}

impl MaterialTextures {
    /// The factors alone (no textures), with glTF's specular defaults
    /// (factor 1, white, ior 1.5) on glTF's own BRDF: what the untextured
    /// import maps.
    pub fn factors(base: Vec3, metallic: f32, roughness: f32) -> Self {
        Self {
            base_metallic: base.extend(metallic).into(),
            specular_color_roughness: Vec3::ONE.extend(roughness).into(),
            sheen_color_roughness: [0.0; 4],
            attenuation: [1.0; 4],
            slots: [NO_TEXTURE; SLOTS],
            slot_rows: [0; ROW_WORDS],
            normal_scale: 1.0,
            specular_factor: 1.0,
            ior: 1.5,
            model: crate::brdf::MODEL_GLTF_PBR,
            clearcoat: 0.0,
            clearcoat_roughness: 0.0,
            clearcoat_normal_scale: 1.0,
            transmission: 0.0,
            thickness: 0.0,
            _pad: 0,
        }
    }

    /// The same with KHR_materials_transmission's factor and
    /// KHR_materials_volume's thickness and attenuation.
    pub fn with_transmission(
        self,
        transmission: f32,
        thickness: f32,
        attenuation_color: Vec3,
        attenuation_distance: f32,
    ) -> Self {
        Self {
            transmission,
            thickness,
            attenuation: attenuation_color.extend(attenuation_distance).into(),
            ..self
        }
    }

    /// The texture of `slot`, or [`NO_TEXTURE`].
    pub fn slot(&self, slot: Slot) -> u32 {
        self.slots[slot as usize]
    }

    /// The UV row `slot` reads.
    pub fn row(&self, slot: Slot) -> usize {
        let (word, shift) = row_place(slot as usize);
        ((self.slot_rows[word] >> shift) & ((1 << ROW_BITS) - 1)) as usize
    }

    /// The scale of a normal texture's X and Y in `slot` (`Normal` or
    /// `ClearcoatNormal`; 1 for any other).
    pub fn normal_scale_of(&self, slot: Slot) -> f32 {
        match slot {
            Slot::Normal => self.normal_scale,
            Slot::ClearcoatNormal => self.clearcoat_normal_scale,
            _ => 1.0,
        }
    }

    /// The same with KHR_materials_specular's factor and colour and
    /// KHR_materials_ior's ior.
    pub fn with_specular(self, factor: f32, colour: Vec3, ior: f32) -> Self {
        let r = self.specular_color_roughness[3];
        Self {
            specular_color_roughness: colour.extend(r).into(),
            specular_factor: factor,
            ior,
            ..self
        }
    }

    /// The same with KHR_materials_clearcoat's factor and roughness and
    /// KHR_materials_sheen's colour and roughness.
    pub fn with_layers(
        self,
        clearcoat: f32,
        clearcoat_roughness: f32,
        sheen_color: Vec3,
        sheen_roughness: f32,
    ) -> Self {
        Self {
            clearcoat,
            clearcoat_roughness,
            sheen_color_roughness: sheen_color.extend(sheen_roughness).into(),
            ..self
        }
    }

    /// The same mapped onto `model`.
    pub fn with_model(self, model: crate::brdf::ModelKind) -> Self {
        Self {
            model: model as u32,
            ..self
        }
    }

    /// These factors with the texture slots (and their rows) of `slots`.
    pub fn with_slots_of(&self, slots: &MaterialTextures) -> Self {
        Self {
            slots: slots.slots,
            slot_rows: slots.slot_rows,
            ..*self
        }
    }

    /// The same factors with every slot emptied.
    pub fn factors_alone(&self) -> Self {
        Self {
            slots: [NO_TEXTURE; SLOTS],
            ..*self
        }
    }

    pub fn is_textured(&self) -> bool {
        self.slots.iter().any(|&t| t != NO_TEXTURE)
    }
}

/// A texture's texels as decoded, before packing: linear `f32`, or 8-bit
/// channels (sRGB-coded colour or linear), row-major from the top.
#[derive(Clone, Debug, PartialEq)]
pub enum Texels {
    Rgba32F(Vec<[f32; 4]>),
    Rgba8 { bytes: Vec<[u8; 4]>, srgb: bool },
}

impl Texels {
    pub fn len(&self) -> usize {
        match self {
            Texels::Rgba32F(t) => t.len(),
            Texels::Rgba8 { bytes, .. } => bytes.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The `TEXELS_*` they are stored in.
    pub fn format(&self) -> u32 {
        match self {
            Texels::Rgba32F(_) => TEXELS_RGBA32F,
            Texels::Rgba8 { srgb: false, .. } => TEXELS_RGBA8,
            Texels::Rgba8 { srgb: true, .. } => TEXELS_RGBA8_SRGB,
        }
    }

    /// The 16-byte words they take in [`Textures::words`].
    pub fn words(&self) -> usize {
        match self {
            Texels::Rgba32F(t) => t.len(),
            Texels::Rgba8 { bytes, .. } => bytes.len().div_ceil(4),
        }
    }

    /// Texel `k`, decoded as a fetch decodes it.
    pub fn linear(&self, k: usize) -> [f32; 4] {
        match self {
            Texels::Rgba32F(t) => t[k],
            Texels::Rgba8 { bytes, srgb } => decode_rgba8(bytes[k], *srgb),
        }
    }
}

/// The two decoding tables ([`TEXELS_RGBA8`], [`TEXELS_RGBA8_SRGB`]) in
/// one array, as the GPU's `texel_decode` binding holds them: byte `b` as
/// [`srgb_to_linear`]`(b/255)` from [`SRGB_DECODE`] and as `b/255` from
/// [`LINEAR_DECODE`], the values 8-bit images had when they were decoded
/// to `f32` at load.
pub fn texel_decode() -> &'static [f32; 512] {
    static DECODE: std::sync::LazyLock<[f32; 512]> = std::sync::LazyLock::new(|| {
        const { assert!(SRGB_DECODE == 0 && LINEAR_DECODE == 256) };
        std::array::from_fn(|k| {
            let c = f32::from((k % 256) as u8) / 255.0;
            if k < 256 { srgb_to_linear(c) } else { c }
        })
    });
    &DECODE
}

/// An 8-bit texel's bytes `b` (red first) decoded: red, green and blue
/// through the sRGB table where `srgb`, else the linear one; alpha linear.
fn decode_rgba8(b: [u8; 4], srgb: bool) -> [f32; 4] {
    let (colour, alpha) = (decode_table(srgb), decode_table(false));
    [
        colour[b[0] as usize],
        colour[b[1] as usize],
        colour[b[2] as usize],
        alpha[b[3] as usize],
    ]
}

/// The decoding table of a channel: sRGB's or the linear one.
fn decode_table(srgb: bool) -> &'static [f32] {
    let start = if srgb { SRGB_DECODE } else { LINEAR_DECODE } as usize;
    &texel_decode()[start..start + 256]
}

/// The byte whose decoded value (by the sRGB or linear table) is nearest
/// `x`: how a texture halved in linear light is coded again.
fn nearest_byte(x: f32, srgb: bool) -> u8 {
    let table = decode_table(srgb);
    let above = table.partition_point(|&v| v < x).min(255);
    if above > 0 && x - table[above - 1] <= table[above] - x {
        (above - 1) as u8
    } else {
        above as u8
    }
}

/// The scene's textures: every texture's texels in one array of 16-byte
/// words (the GPU's texel bindings hold them as they are), each texture
/// from a word of its own, and each texture's place, format and sampler
/// in it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Textures {
    pub infos: Vec<TextureInfo>,
    pub words: Vec<[u32; 4]>,
}

impl Textures {
    /// Appends a `width × height` texture of linear texels (row-major from
    /// the top) and returns its index.
    pub fn push(&mut self, width: u32, height: u32, texels: &[[f32; 4]], sampler: u32) -> u32 {
        self.push_texels(width, height, &Texels::Rgba32F(texels.to_vec()), sampler)
    }

    /// Appends a `width × height` texture stored as `texels` are; `sampler`
    /// is [`TextureInfo::sampler_bits`] (their format is added).
    pub fn push_texels(&mut self, width: u32, height: u32, texels: &Texels, sampler: u32) -> u32 {
        assert_eq!(texels.len(), (width * height) as usize, "texel count");
        self.infos.push(TextureInfo {
            offset: self.words.len() as u32,
            width,
            height,
            sampler: (sampler & 31) | texels.format() << 5,
        });
        match texels {
            Texels::Rgba32F(t) => self.words.extend(t.iter().map(|c| c.map(f32::to_bits))),
            Texels::Rgba8 { bytes, .. } => {
                self.words.extend(bytes.chunks(4).map(|c| {
                    std::array::from_fn(|l| c.get(l).map_or(0, |&b| u32::from_le_bytes(b)))
                }))
            }
        }
        (self.infos.len() - 1) as u32
    }

    pub fn is_empty(&self) -> bool {
        self.infos.is_empty()
    }

    /// The bytes the texel array takes.
    pub fn bytes(&self) -> usize {
        self.words.len() * 16
    }

    /// Texel `k` (row-major) of texture `t`, decoded: an `f32` texel's
    /// word, or an 8-bit texel's bytes each through its table (one word
    /// read either way: the GPU's code for it is inlined at every fetch).
    pub fn texel(&self, t: &TextureInfo, k: u32) -> Vec4 {
        let wide = t.format() == TEXELS_RGBA32F;
        let word = self.words[(t.offset + if wide { k } else { k / 4 }) as usize];
        if wide {
            return Vec4::from(word.map(f32::from_bits));
        }
        let bytes = word[(k % 4) as usize].to_le_bytes();
        Vec4::from(decode_rgba8(bytes, t.format() == TEXELS_RGBA8_SRGB))
    }
}

/// glTF's wrap of texel index `i` into `0..n`: repeat, clamp to edge, or
/// mirrored repeat.
pub fn wrap_texel(i: i32, n: u32, mode: u32) -> u32 {
    let n = n as i32;
    let w = match mode {
        WRAP_CLAMP => i.clamp(0, n - 1),
        WRAP_MIRROR => {
            let period = 2 * n;
            let k = i.rem_euclid(period);
            if k < n { k } else { period - 1 - k }
        }
        _ => i.rem_euclid(n),
    };
    w as u32
}

/// Texel `(i, j)` of texture `t`, wrapped by its sampler.
pub fn fetch_texel(tex: &Textures, t: &TextureInfo, i: i32, j: i32) -> Vec4 {
    let x = wrap_texel(i, t.width, t.wrap_s());
    let y = wrap_texel(j, t.height, t.wrap_t());
    tex.texel(t, y * t.width + x)
}

/// Texture `t` at `uv`: nearest, or bilinear between the four texel
/// centres around it, `(1−fy)·((1−fx)·a + fx·b) + fy·((1−fx)·c + fx·d)`.
/// The texels are read by one fetch in a loop over them (one, or the four
/// corners `a, b, c, d` in that order), as the GPU does (texture.wgsl says
/// why).
pub fn sample_texture(tex: &Textures, t: &TextureInfo, uv: Vec2) -> Vec4 {
    let x = uv.x * t.width as f32;
    let y = uv.y * t.height as f32;
    let linear = t.linear();
    let (xs, ys) = if linear { (x - 0.5, y - 0.5) } else { (x, y) };
    let (x0, y0) = (xs.floor(), ys.floor());
    let (i, j) = (x0 as i32, y0 as i32);
    let mut corner = [Vec4::ZERO; 4];
    let n = if linear { 4 } else { 1 };
    for (c, texel) in corner.iter_mut().enumerate().take(n) {
        *texel = fetch_texel(tex, t, i + (c & 1) as i32, j + (c >> 1) as i32);
    }
    if !linear {
        return corner[0];
    }
    let (fx, fy) = (xs - x0, ys - y0);
    let top = corner[0] * (1.0 - fx) + corner[1] * fx;
    let bottom = corner[2] * (1.0 - fx) + corner[3] * fx;
    top * (1.0 - fy) + bottom * fy
}

/// Texture `index` at `uv`, or 1 for an empty slot ([`NO_TEXTURE`]).
pub fn sample_slot(tex: &Textures, index: u32, uv: Vec2) -> Vec4 {
    if index == NO_TEXTURE {
        return Vec4::ONE;
    }
    sample_texture(tex, &tex.infos[index as usize], uv)
}

/// A slot's UV at barycentrics `(b0, b1, b2)` of its triangle's vertex UVs
/// `s`: `s₀·b0 + s₁·b1 + s₂·b2`.
pub fn interpolate_uv(s: &[[f32; 2]; 3], b0: f32, b1: f32, b2: f32) -> Vec2 {
    Vec2::from(s[0]) * b0 + Vec2::from(s[1]) * b1 + Vec2::from(s[2]) * b2
}

/// glTF's emission at `uv_e`: the material's `emission` (emissiveFactor ×
/// emissiveStrength) times the emissive texels' RGB.
pub fn textured_emission(tex: &Textures, m: &MaterialTextures, uv_e: Vec2, emission: Vec3) -> Vec3 {
    emission * sample_slot(tex, m.slot(Slot::Emissive), uv_e).truncate()
}

/// The mean RGB of the emissive slot over a triangle whose slot has vertex
/// UVs `uv_e` (1 without an emissive texture), by the midpoint rule on
/// `n²` equal sub-triangles (the centroids of a barycentric grid), `n` the
/// longest UV edge in texels (so each sub-triangle spans about one texel)
/// up to [`EMISSION_QUADRATURE_MAX`]. Times the material's emission it is
/// the mean of [`textured_emission`], by which light selection weighs the
/// triangle (its power is mean × area); a triangle whose texels are all
/// black gets 0 and is no light.
pub fn mean_emissive_texels(tex: &Textures, m: &MaterialTextures, uv_e: &[[f32; 2]; 3]) -> Vec3 {
    let emissive = m.slot(Slot::Emissive);
    if emissive == NO_TEXTURE {
        return Vec3::ONE;
    }
    let t = &tex.infos[emissive as usize];
    let size = Vec2::new(t.width as f32, t.height as f32);
    let edge = |a: usize, b: usize| ((Vec2::from(uv_e[a]) - Vec2::from(uv_e[b])) * size).length();
    let longest = edge(0, 1).max(edge(1, 2)).max(edge(2, 0));
    let n = (longest.ceil() as u32).clamp(1, EMISSION_QUADRATURE_MAX);
    let nf = n as f32;
    let mut sum = Vec3::ZERO;
    for i in 0..n {
        for j in 0..n - i {
            // The upward sub-triangle at (i, j), and the downward one beside it.
            let mut at = |bi: f32, bj: f32| {
                let (b1, b2) = (bi / nf, bj / nf);
                let uv = interpolate_uv(uv_e, 1.0 - b1 - b2, b1, b2);
                sum += sample_slot(tex, emissive, uv).truncate();
            };
            at(i as f32 + 1.0 / 3.0, j as f32 + 1.0 / 3.0);
            if i + j + 1 < n {
                at(i as f32 + 2.0 / 3.0, j as f32 + 2.0 / 3.0);
            }
        }
    }
    sum / (nf * nf)
}

/// The most sub-triangles per edge [`mean_emissive_texels`] uses (4096 points):
/// the selection weight of a triangle spanning more texels is estimated,
/// which leaves the render unbiased (sampling within a triangle is by area).
pub const EMISSION_QUADRATURE_MAX: u32 = 64;

/// A textured triangle's UV rows (its block `at` in `store`, read in
/// place) at a hit's barycentrics `(b0, b1, b2)`: where each slot's texel
/// is read ([`Self::of`]).
#[derive(Clone, Copy, Debug)]
pub struct HitUvs<'a> {
    pub store: &'a crate::geometry::UvStore,
    pub at: u32,
    pub b: [f32; 3],
}

impl HitUvs<'_> {
    /// `slot`'s UV: its row interpolated ([`interpolate_uv`]).
    pub fn of(&self, m: &MaterialTextures, slot: Slot) -> Vec2 {
        let [b0, b1, b2] = self.b;
        interpolate_uv(&self.store.row(self.at, m.row(slot)), b0, b1, b2)
    }
}

/// `slot`'s texel at the hit, or 1 for an empty slot (its UV is then not
/// interpolated).
pub fn sample_material_slot(tex: &Textures, m: &MaterialTextures, slot: Slot, uv: &HitUvs) -> Vec4 {
    let index = m.slot(slot);
    if index == NO_TEXTURE {
        return Vec4::ONE;
    }
    sample_slot(tex, index, uv.of(m, slot))
}

/// The shading normal the normal texture of `slot` (`Normal`, or the
/// coat's `ClearcoatNormal`) gives at `uv_n` (glTF 2.0 §3.9.3):
/// the texel `c` read as `n_t = ((2c.x − 1)·scale, (2c.y − 1)·scale,
/// 2c.z − 1)` ([`MaterialTextures::normal_scale_of`]) in the frame of the interpolated vertex normal `s`, the
/// vertex tangent `tangent.xyz` made orthogonal to it (Gram–Schmidt) and
/// the bitangent `cross(s, t)·tangent.w`; `normalize(t·x + b·y + s·z)`.
/// Where the result would leave the side of the geometric normal `ng` that
/// `s` is on (a map bent past the surface), or the frame degenerates, `s`
/// is kept: the shading normal never points into the surface.
pub fn normal_mapped(
    tex: &Textures,
    m: &MaterialTextures,
    slot: Slot,
    uv_n: Vec2,
    s: Vec3,
    tangent: Vec4,
    ng: Vec3,
) -> Vec3 {
    let c = sample_slot(tex, m.slot(slot), uv_n);
    let scale = m.normal_scale_of(slot);
    let x = (c.x * 2.0 - 1.0) * scale;
    let y = (c.y * 2.0 - 1.0) * scale;
    let z = c.z * 2.0 - 1.0;
    let t = tangent.truncate();
    let t = t - s * s.dot(t);
    let tl = t.dot(t).sqrt();
    if !(tl > 0.0) {
        return s;
    }
    let t = t / tl;
    let b = s.cross(t) * tangent.w;
    let n = t * x + b * y + s * z;
    let nl = n.dot(n).sqrt();
    if !(nl > 0.0) {
        return s;
    }
    let n = n / nl;
    if n.dot(ng) * s.dot(ng) > 0.0 { n } else { s }
}

/// sRGB's transfer function (IEC 61966-2-1), for colour textures at load.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Slots that share a set and transform share a row, in slot order;
    /// more distinct mappings than [`UV_ROWS`] are flagged, with the ones
    /// past them on row 0. Rows compared by index instead of
    /// mapping, or a row counter that wraps, fail.
    #[test]
    fn uv_rows_are_the_distinct_mappings_in_slot_order() {
        let at = |index, tex_coord, dx: f32| {
            TextureRef::transformed(index, tex_coord, Vec2::new(dx, 0.0), 0.0, Vec2::ONE)
        };
        let mut refs = [TextureRef::none(); SLOTS];
        refs[Slot::BaseColor as usize] = at(0, 0, 0.0);
        refs[Slot::Normal as usize] = at(3, 0, 0.0);
        refs[Slot::Emissive as usize] = at(1, 1, 0.0);
        refs[Slot::SheenColor as usize] = at(2, 0, 0.5);
        // The eleventh slot's row is in the second word.
        refs[Slot::ClearcoatNormal as usize] = at(4, 1, 0.0);
        let UvRows {
            rows,
            count,
            packed,
            overflow,
        } = uv_rows(&refs);
        assert!(!overflow, "three mappings");
        assert_eq!(count, 3, "the rows a triangle stores");
        let read = |packed| {
            move |s: Slot| {
                MaterialTextures {
                    slot_rows: packed,
                    ..MaterialTextures::default()
                }
                .row(s)
            }
        };
        let row = read(packed);
        assert_eq!(
            [
                Slot::BaseColor,
                Slot::Emissive,
                Slot::Normal,
                Slot::SheenColor,
                Slot::ClearcoatNormal
            ]
            .map(row),
            [0, 1, 0, 2, 1]
        );
        assert_eq!(packed[1], 1, "slot 10 is the second word's first");
        assert_eq!((rows[1].tex_coord, rows[2].m0[2]), (1, 0.5));
        for (k, r) in refs.iter_mut().enumerate() {
            *r = at(k as u32, 0, k as f32);
        }
        let rows = uv_rows(&refs);
        assert!(rows.overflow, "eleven mappings");
        assert_eq!(rows.count, UV_ROWS);
        let row = read(rows.packed);
        assert_eq!(row(Slot::SpecularColor), 5);
        assert_eq!(row(Slot::Clearcoat), 0, "past the rows: row 0");
    }

    fn checker() -> (Textures, u32) {
        let mut t = Textures::default();
        let texels: Vec<[f32; 4]> = (0..6)
            .map(|k| [k as f32, 10.0 * k as f32, 0.5, 1.0])
            .collect();
        let i = t.push(
            3,
            2,
            &texels,
            TextureInfo::sampler_bits(WRAP_REPEAT, WRAP_CLAMP, false),
        );
        (t, i)
    }

    /// The three wrap modes on indices around and beyond [0, n).
    #[test]
    fn wrap_modes_follow_gltf() {
        let idx: Vec<i32> = (-4..8).collect();
        let got = |m| idx.iter().map(|&i| wrap_texel(i, 3, m)).collect::<Vec<_>>();
        assert_eq!(got(WRAP_REPEAT), [2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1]);
        assert_eq!(got(WRAP_CLAMP), [0, 0, 0, 0, 0, 1, 2, 2, 2, 2, 2, 2]);
        assert_eq!(got(WRAP_MIRROR), [2, 2, 1, 0, 0, 1, 2, 2, 1, 0, 0, 1]);
    }

    /// Nearest picks the texel holding the UV (row 0 at the top); bilinear
    /// gives a texel's value at its centre and the mean of four halfway
    /// between centres; wrap applies per axis.
    #[test]
    fn nearest_and_bilinear_sampling() {
        let (mut t, i) = checker();
        let info = t.infos[i as usize];
        let at = |t: &Textures, info: &TextureInfo, u: f32, v: f32| {
            sample_texture(t, info, Vec2::new(u, v))
        };
        assert_eq!(at(&t, &info, 0.1, 0.1).x, 0.0);
        assert_eq!(at(&t, &info, 0.9, 0.9).x, 5.0);
        assert_eq!(at(&t, &info, 1.1, 0.9).x, 3.0, "repeat in u");
        assert_eq!(at(&t, &info, 0.1, 1.7).x, 3.0, "clamp in v");
        t.infos[i as usize].sampler = TextureInfo::sampler_bits(WRAP_REPEAT, WRAP_CLAMP, true);
        let lin = t.infos[i as usize];
        assert_eq!(at(&t, &lin, 0.5, 0.25).x, 1.0, "a texel centre");
        // Halfway between texels 0, 1 (row 0) and 3, 4 (row 1).
        assert!((at(&t, &lin, 1.0 / 3.0, 0.5).x - 2.0).abs() < 1e-6);
        // Across the repeat seam: texel 2 and texel 0 of row 0.
        assert!((at(&t, &lin, 0.0, 0.25).x - 1.0).abs() < 1e-6);
    }

    /// The extension's example: offset (0.5, 0), rotation π/2, scale
    /// (2, 2) maps (1, 0) to its rotated, scaled, offset image, and the
    /// identity leaves UVs alone.
    #[test]
    fn texture_transform_as_the_extension_defines() {
        let r = TextureRef::transformed(
            0,
            0,
            Vec2::new(0.5, 0.0),
            std::f32::consts::FRAC_PI_2,
            Vec2::splat(2.0),
        );
        // S: (2, 0); R (cos 90° = 0, sin 90° = 1): (0·2 + 1·0, −1·2 + 0) = (0, −2); T: (0.5, −2).
        let p = r.uv(Vec2::new(1.0, 0.0));
        assert!((p - Vec2::new(0.5, -2.0)).length() < 1e-6, "{p}");
        let q = r.uv(Vec2::new(0.0, 1.0));
        assert!((q - Vec2::new(2.5, 0.0)).length() < 1e-6, "{q}");
        assert_eq!(
            TextureRef::none().uv(Vec2::new(0.3, 0.7)),
            Vec2::new(0.3, 0.7)
        );
    }
}

/// A decoded texture before packing: its name (for warnings), size,
/// texels (row-major from the top) and sampler bits.
#[derive(Clone, Debug)]
pub struct TextureImage {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub texels: Texels,
    pub sampler: u32,
}

impl TextureImage {
    /// Half the size, each texel the mean of a 2 × 2 block in linear light
    /// (a box filter, which keeps the mean; an odd last row or column is
    /// dropped); 8-bit texels are coded again to the nearest byte.
    fn halved(&self) -> Self {
        let linear: Vec<[f32; 4]> = (0..self.texels.len())
            .map(|k| self.texels.linear(k))
            .collect();
        let (width, height, mean) = halve_box(self.width, self.height, &linear);
        let texels = match self.texels {
            Texels::Rgba32F(_) => Texels::Rgba32F(mean),
            Texels::Rgba8 { srgb, .. } => Texels::Rgba8 {
                bytes: mean
                    .iter()
                    .map(|c| std::array::from_fn(|l| nearest_byte(c[l], srgb && l < 3)))
                    .collect(),
                srgb,
            },
        };
        Self {
            name: self.name.clone(),
            width,
            height,
            texels,
            sampler: self.sampler,
        }
    }
}

/// A `width × height` image (row-major) at half the size (each side at
/// least 1), each texel `(a + b + c + d) · ¼` of a 2 × 2 block per channel:
/// a box filter, which keeps the mean. An odd last row or column is
/// dropped; a side of 1 repeats its edge. Shared by textures and
/// environment maps that must fit a GPU binding.
pub fn halve_box<const N: usize>(
    width: u32,
    height: u32,
    texels: &[[f32; N]],
) -> (u32, u32, Vec<[f32; N]>) {
    let (w, h) = ((width / 2).max(1), (height / 2).max(1));
    let at = |x: u32, y: u32| texels[(y.min(height - 1) * width + x.min(width - 1)) as usize];
    let mut out = Vec::with_capacity((w * h) as usize);
    for j in 0..h {
        for i in 0..w {
            let (a, b) = (at(2 * i, 2 * j), at(2 * i + 1, 2 * j));
            let (c, d) = (at(2 * i, 2 * j + 1), at(2 * i + 1, 2 * j + 1));
            out.push(std::array::from_fn(|k| (a[k] + b[k] + c[k] + d[k]) * 0.25));
        }
    }
    (w, h, out)
}

/// The most bytes the texel array may take: the GPU spreads it over four
/// storage bindings (glint-gpu's `TEXEL_BINDINGS`) of wgpu's default (and
/// lavapipe's) limit of 128 MiB, 512 MiB in all: 128 M 8-bit texels,
/// eight 4096² textures (or 32 M `f32` ones).
pub const MAX_TEXEL_BYTES: usize = 4 * (128 << 20);

/// Packs `images` into one texel array of at most `max_bytes`, halving the
/// largest texture until they fit; a warning names each one downsampled.
pub fn pack(mut images: Vec<TextureImage>, max_bytes: usize) -> (Textures, Vec<String>) {
    let original: Vec<(u32, u32)> = images.iter().map(|t| (t.width, t.height)).collect();
    let bytes =
        |images: &[TextureImage]| images.iter().map(|t| t.texels.words() * 16).sum::<usize>();
    while bytes(&images) > max_bytes {
        let Some(largest) = (0..images.len())
            .filter(|&i| images[i].texels.len() > 1)
            .max_by_key(|&i| images[i].texels.words())
        else {
            break;
        };
        images[largest] = images[largest].halved();
    }
    let mut warnings = Vec::new();
    let mut textures = Textures::default();
    for (t, (w0, h0)) in images.iter().zip(original) {
        if (t.width, t.height) != (w0, h0) {
            warnings.push(format!(
                "texture {}: the scene's textures exceed the {} MiB the GPU's texel bindings hold; downsampled from {w0}×{h0} to {}×{}",
                t.name,
                max_bytes >> 20,
                t.width,
                t.height
            ));
        }
        textures.push_texels(t.width, t.height, &t.texels, t.sampler);
    }
    (textures, warnings)
}

#[cfg(test)]
mod normal_map_tests {
    use super::*;

    /// A texel that would bend the normal below the surface (n_t = (1, 0,
    /// −1)) or has no direction (mid-grey) keeps the vertex normal; a
    /// texel of (½, ½, 1) (straight out) keeps it too, and one of (1, ½,
    /// ½) lays it along the tangent, just above the surface when
    /// the geometric normal is tilted towards the tangent.
    #[test]
    fn a_normal_map_never_bends_the_normal_into_the_surface() {
        let mut tex = Textures::default();
        for c in [
            [1.0, 0.5, 0.0, 1.0],
            [0.5, 0.5, 0.5, 1.0],
            [0.5, 0.5, 1.0, 1.0],
            [1.0, 0.5, 0.5, 1.0],
        ] {
            tex.push(
                1,
                1,
                &[c],
                TextureInfo::sampler_bits(WRAP_CLAMP, WRAP_CLAMP, false),
            );
        }
        let s = Vec3::Y;
        let tangent = Vec4::new(1.0, 0.2, 0.0, 1.0);
        let at = |k: u32, ng: Vec3| {
            let mut m = MaterialTextures::default();
            m.slots[Slot::Normal as usize] = k;
            normal_mapped(&tex, &m, Slot::Normal, Vec2::splat(0.5), s, tangent, ng)
        };
        assert_eq!(at(0, Vec3::Y), s, "bent below the surface");
        assert_eq!(at(1, Vec3::Y), s, "no direction");
        assert!((at(2, Vec3::Y) - s).length() < 1e-6, "straight out");
        let ng = Vec3::new(0.1, 1.0, 0.0).normalize();
        assert!(
            (at(3, ng) - Vec3::X).length() < 1e-6,
            "along the tangent: {}",
            at(3, ng)
        );
        assert_eq!(at(3, Vec3::Y), s, "exactly in the plane is not above it");
    }
}

#[cfg(test)]
mod pack_tests {
    use super::*;

    fn image(name: &str, w: u32, h: u32) -> TextureImage {
        TextureImage {
            name: name.into(),
            width: w,
            height: h,
            texels: Texels::Rgba32F((0..w * h).map(|k| [k as f32, 1.0, 0.5, 1.0]).collect()),
            sampler: 0,
        }
    }

    fn texels_of(t: &Textures, i: usize) -> Vec<Vec4> {
        let info = t.infos[i];
        (0..info.width * info.height)
            .map(|k| t.texel(&info, k))
            .collect()
    }

    /// Textures that fit are packed as they are, one after another; one
    /// byte less halves the largest alone (8×8 to
    /// 4×4, its mean kept by the box filter), names it in a warning and
    /// leaves the other. A limit compared with `≥`, or halving the first
    /// texture instead of the largest, fails.
    #[test]
    fn the_largest_texture_is_halved_until_they_fit() {
        let images = vec![image("small", 4, 4), image("big", 8, 8)];
        // 16 + 64 texels of 16 bytes.
        let (fits, warnings) = pack(images.clone(), 1280);
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(fits.bytes(), 1280);
        assert_eq!((fits.infos[1].offset, fits.infos[1].width), (16, 8));
        let (packed, warnings) = pack(images, 1279);
        assert_eq!(packed.words.len(), 32);
        let sizes: Vec<_> = packed
            .infos
            .iter()
            .map(|t| (t.offset, t.width, t.height))
            .collect();
        assert_eq!(sizes, [(0, 4, 4), (16, 4, 4)]);
        let mean = |t: &[Vec4]| t.iter().map(|c| c.x).sum::<f32>() / t.len() as f32;
        let mut big = Textures::default();
        big.push_texels(8, 8, &image("big", 8, 8).texels, 0);
        assert_eq!(mean(&texels_of(&packed, 1)), mean(&texels_of(&big, 0)));
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(
            warnings[0].contains("texture big") && warnings[0].contains("8×8 to 4×4"),
            "{warnings:?}"
        );
    }

    /// 8-bit texels take a quarter of an `f32` texel's bytes (a 5×3
    /// texture, 15 texels, four words, the last one texel short), and
    /// decode as 8-bit images did when they were stored as `f32`: colour
    /// bytes through sRGB, alpha and non-colour bytes as `b/255`. Halved,
    /// they are coded again within half a byte's step of the linear mean
    /// (sRGB's step is widest at 255, about 0.0089). A table read from the
    /// wrong entry, alpha through sRGB, or the bytes' lanes swapped, fails.
    #[test]
    fn eight_bit_texels_decode_as_their_images_did() {
        let bytes: Vec<[u8; 4]> = (0..15u8)
            .map(|k| [17 * k, 255 - 13 * k, 3 * k + 1, 200 - 7 * k])
            .collect();
        let mut t = Textures::default();
        let srgb = t.push_texels(
            5,
            3,
            &Texels::Rgba8 {
                bytes: bytes.clone(),
                srgb: true,
            },
            0,
        );
        let lin = t.push_texels(
            5,
            3,
            &Texels::Rgba8 {
                bytes: bytes.clone(),
                srgb: false,
            },
            0,
        );
        assert_eq!(t.words.len(), 4 + 4);
        assert_eq!(t.infos[srgb as usize].format(), TEXELS_RGBA8_SRGB);
        let f = |b: u8| f32::from(b) / 255.0;
        for (k, b) in bytes.iter().enumerate() {
            let want_srgb = Vec4::new(
                srgb_to_linear(f(b[0])),
                srgb_to_linear(f(b[1])),
                srgb_to_linear(f(b[2])),
                f(b[3]),
            );
            assert_eq!(
                t.texel(&t.infos[srgb as usize], k as u32),
                want_srgb,
                "texel {k}"
            );
            let want_lin = Vec4::new(f(b[0]), f(b[1]), f(b[2]), f(b[3]));
            assert_eq!(
                t.texel(&t.infos[lin as usize], k as u32),
                want_lin,
                "texel {k}"
            );
        }
        let image = TextureImage {
            name: "colour".into(),
            width: 4,
            height: 2,
            texels: Texels::Rgba8 {
                bytes: bytes[..8].to_vec(),
                srgb: true,
            },
            sampler: 0,
        };
        let half = image.halved();
        let Texels::Rgba8 { srgb: true, .. } = half.texels else {
            panic!("halved 8-bit sRGB texels stay so: {:?}", half.texels)
        };
        for k in 0..2 {
            let block = [0, 1, 4, 5].map(|o| image.texels.linear(2 * k + o));
            for l in 0..4 {
                let want = block.iter().map(|c| c[l]).sum::<f32>() * 0.25;
                let got = half.texels.linear(k)[l];
                assert!(
                    (got - want).abs() <= 0.0045,
                    "texel {k} channel {l}: {got} against {want}"
                );
            }
        }
    }
}
