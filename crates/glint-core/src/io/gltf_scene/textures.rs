//! glTF textures for the metallic-roughness model: each texture a material
//! slot uses is decoded once (the gltf crate's image import: PNG, JPEG,
//! data URIs, buffer views), kept as its bytes where it has 8-bit
//! channels and as linear `f32` otherwise (colour textures decoded from
//! sRGB, at load or at each fetch), with its sampler ([`crate::texture`]).

use std::collections::HashMap;
use std::path::Path;

use glam::Vec2;

use crate::builder::Builder;
use crate::texture::{
    Texels, TextureImage, TextureInfo, TextureRef, WRAP_CLAMP, WRAP_MIRROR, WRAP_REPEAT,
    srgb_to_linear,
};

/// Decodes the textures of one glTF file, each once per colour space.
pub(super) struct TextureLoader<'a> {
    pub buffers: &'a [gltf::buffer::Data],
    pub base: Option<&'a Path>,
    pub path: &'a str,
    /// (glTF texture index, sRGB) → index in `Builder::textures`.
    cache: HashMap<(usize, bool), u32>,
}

/// `KHR_texture_transform`'s fields.
struct Transform {
    offset: Vec2,
    rotation: f32,
    scale: Vec2,
    tex_coord: Option<u32>,
}

/// `KHR_texture_transform` from its JSON (for the texture references the
/// gltf crate leaves in their extensions): each field its default where
/// absent.
fn transform_of_json(t: &gltf::json::Value) -> Transform {
    let pair = |k: &str, d: f32| -> Vec2 {
        let v = t.get(k).and_then(|v| v.as_array());
        let at = |i: usize| {
            v.and_then(|v| v.get(i))
                .and_then(|x| x.as_f64())
                .map_or(d, |x| x as f32)
        };
        Vec2::new(at(0), at(1))
    };
    Transform {
        offset: pair("offset", 0.0),
        rotation: t.get("rotation").and_then(|r| r.as_f64()).unwrap_or(0.0) as f32,
        scale: pair("scale", 1.0),
        tex_coord: t.get("texCoord").and_then(|c| c.as_u64()).map(|c| c as u32),
    }
}

fn wrap(mode: gltf::texture::WrappingMode) -> u32 {
    match mode {
        gltf::texture::WrappingMode::ClampToEdge => WRAP_CLAMP,
        gltf::texture::WrappingMode::MirroredRepeat => WRAP_MIRROR,
        gltf::texture::WrappingMode::Repeat => WRAP_REPEAT,
    }
}

impl<'a> TextureLoader<'a> {
    pub fn new(buffers: &'a [gltf::buffer::Data], base: Option<&'a Path>, path: &'a str) -> Self {
        Self {
            buffers,
            base,
            path,
            cache: HashMap::new(),
        }
    }

    /// The slot for a material's texture reference, with its `texCoord`
    /// and `KHR_texture_transform`; `None` (with a warning) when the image
    /// cannot be decoded, so the material keeps its factor there.
    pub fn slot(
        &mut self,
        info: &gltf::texture::Info,
        srgb: bool,
        what: &str,
        b: &mut Builder,
    ) -> Option<TextureRef> {
        let transform = info.texture_transform().map(|t| Transform {
            offset: Vec2::from(t.offset()),
            rotation: t.rotation(),
            scale: Vec2::from(t.scale()),
            tex_coord: t.tex_coord(),
        });
        self.slot_of(info.texture(), info.tex_coord(), transform, srgb, what, b)
    }

    /// [`Self::slot`] for a `normalTexture` (linear), whose
    /// `KHR_texture_transform` the gltf crate leaves in its extensions.
    pub fn normal_slot(
        &mut self,
        n: &gltf::material::NormalTexture,
        what: &str,
        b: &mut Builder,
    ) -> Option<TextureRef> {
        let transform = n
            .extension_value("KHR_texture_transform")
            .map(transform_of_json);
        self.slot_of(n.texture(), n.tex_coord(), transform, false, what, b)
    }

    /// [`Self::slot`] for a `textureInfo` the gltf crate does not read (an
    /// extension's, as JSON: `index`, `texCoord` and its
    /// `KHR_texture_transform`); `None` with a warning when it names no
    /// texture of `doc` or the image cannot be decoded.
    pub fn json_slot(
        &mut self,
        doc: &gltf::Document,
        info: &gltf::json::Value,
        srgb: bool,
        what: &str,
        b: &mut Builder,
    ) -> Option<TextureRef> {
        let index = info.get("index").and_then(|i| i.as_u64());
        let Some(texture) = index.and_then(|i| doc.textures().nth(i as usize)) else {
            b.warn_once(format!(
                "{}: {what}: {info} names no texture of the file; its factor alone is used",
                self.path
            ));
            return None;
        };
        let tex_coord = info.get("texCoord").and_then(|c| c.as_u64()).unwrap_or(0) as u32;
        let transform = info
            .get("extensions")
            .and_then(|e| e.get("KHR_texture_transform"))
            .map(transform_of_json);
        self.slot_of(texture, tex_coord, transform, srgb, what, b)
    }

    fn slot_of(
        &mut self,
        texture: gltf::Texture,
        tex_coord: u32,
        transform: Option<Transform>,
        srgb: bool,
        what: &str,
        b: &mut Builder,
    ) -> Option<TextureRef> {
        let index = match self.cache.get(&(texture.index(), srgb)) {
            Some(&i) => i,
            None => {
                let image = self.decode(&texture, srgb, what, b)?;
                b.texture_images.push(image);
                let i = (b.texture_images.len() - 1) as u32;
                self.cache.insert((texture.index(), srgb), i);
                i
            }
        };
        let mut tex_coord = tex_coord;
        let (mut offset, mut rotation, mut scale) = (Vec2::ZERO, 0.0, Vec2::ONE);
        if let Some(t) = transform {
            offset = t.offset;
            rotation = t.rotation;
            scale = t.scale;
            tex_coord = t.tex_coord.unwrap_or(tex_coord);
        }
        if tex_coord > 1 {
            b.warn_once(format!(
                "{}: {what} uses TEXCOORD_{tex_coord}; glint reads sets 0 and 1, so it uses TEXCOORD_0",
                self.path
            ));
            tex_coord = 0;
        }
        Some(TextureRef::transformed(
            index, tex_coord, offset, rotation, scale,
        ))
    }

    fn decode(
        &self,
        texture: &gltf::Texture,
        srgb: bool,
        what: &str,
        b: &mut Builder,
    ) -> Option<TextureImage> {
        let image = texture.source();
        let name = image
            .name()
            .map(str::to_string)
            .or_else(|| match image.source() {
                gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => {
                    Some(uri.to_string())
                }
                _ => None,
            })
            .unwrap_or_else(|| format!("#{}", image.index()));
        let data = match gltf::image::Data::from_source(image.source(), self.base, self.buffers) {
            Ok(d) => d,
            Err(e) => {
                b.warn_once(format!(
                    "{}: {what}: image '{name}' cannot be decoded ({e}); its factor is used alone",
                    self.path
                ));
                return None;
            }
        };
        let texels = to_texels(&data, srgb);
        let Some(texels) = texels else {
            b.warn_once(format!(
                "{}: {what}: image '{name}' has pixel format {:?}, which glint does not read; its factor is used alone",
                self.path, data.format
            ));
            return None;
        };
        let sampler = texture.sampler();
        let linear = !matches!(
            sampler.mag_filter(),
            Some(gltf::texture::MagFilter::Nearest)
        );
        Some(TextureImage {
            name,
            width: data.width,
            height: data.height,
            texels,
            sampler: TextureInfo::sampler_bits(
                wrap(sampler.wrap_s()),
                wrap(sampler.wrap_t()),
                linear,
            ),
        })
    }
}

/// The texels of decoded pixels: 8-bit images as their bytes (grey
/// replicated to RGB, a missing alpha 255), whose colour channels a fetch
/// decodes through sRGB where `srgb`; 16-bit and float images as linear
/// `f32` (16-bit channels normalised, the colour channels of an sRGB
/// texture through [`srgb_to_linear`]).
fn to_texels(d: &gltf::image::Data, srgb: bool) -> Option<Texels> {
    use gltf::image::Format;
    let n = (d.width * d.height) as usize;
    let (channels, bytes) = match d.format {
        Format::R8 => (1, 1),
        Format::R8G8 => (2, 1),
        Format::R8G8B8 => (3, 1),
        Format::R8G8B8A8 => (4, 1),
        Format::R16 => (1, 2),
        Format::R16G16 => (2, 2),
        Format::R16G16B16 => (3, 2),
        Format::R16G16B16A16 => (4, 2),
        Format::R32G32B32FLOAT => (3, 4),
        Format::R32G32B32A32FLOAT => (4, 4),
    };
    if d.pixels.len() < n * channels * bytes {
        return None;
    }
    if bytes == 1 {
        let rgba = |p: &[u8]| match *p {
            [g] => [g, g, g, 255],
            [g, a] => [g, g, g, a],
            [r, g, b] => [r, g, b, 255],
            [r, g, b, a, ..] => [r, g, b, a],
            [] => unreachable!("a pixel has a channel"),
        };
        return Some(Texels::Rgba8 {
            bytes: d.pixels[..n * channels]
                .chunks_exact(channels)
                .map(rgba)
                .collect(),
            srgb,
        });
    }
    let value = |k: usize| -> f32 {
        let at = k * bytes;
        match bytes {
            2 => f32::from(u16::from_le_bytes([d.pixels[at], d.pixels[at + 1]])) / 65535.0,
            _ => f32::from_le_bytes(d.pixels[at..at + 4].try_into().unwrap()),
        }
    };
    let colour = |c: f32| if srgb { srgb_to_linear(c) } else { c };
    Some(Texels::Rgba32F(
        (0..n)
            .map(|p| {
                let c = |i: usize| value(p * channels + i);
                match channels {
                    1 => {
                        let g = colour(c(0));
                        [g, g, g, 1.0]
                    }
                    2 => {
                        let g = colour(c(0));
                        [g, g, g, c(1)]
                    }
                    3 => [colour(c(0)), colour(c(1)), colour(c(2)), 1.0],
                    _ => [colour(c(0)), colour(c(1)), colour(c(2)), c(3)],
                }
            })
            .collect(),
    ))
}
