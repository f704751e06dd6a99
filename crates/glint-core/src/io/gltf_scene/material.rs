//! glTF materials as glint materials and their texture slots (the
//! factors' mapping is [`crate::metallic_roughness`]).

use glam::Vec3;

use super::textures::TextureLoader;
use crate::brdf::{Material, ModelKind};
use crate::builder::Builder;
use crate::coverage::{ALPHA_BLEND, ALPHA_MASK, Coverage};
use crate::texture::{MaterialTextures, SLOTS, Slot, TextureRef, UV_ROWS, uv_rows};

/// The clear coat's and the sheen's extensions.
pub(super) const COAT: &str = "KHR_materials_clearcoat";
pub(super) const SHEEN: &str = "KHR_materials_sheen";

/// A layer's texture: its extension and field, and the slot it fills with
/// whether its texels are sRGB.
type LayerTexture = (&'static str, &'static str, Slot, bool);

/// The layers' textures.
const LAYER_TEXTURES: [LayerTexture; 5] = [
    (COAT, "clearcoatTexture", Slot::Clearcoat, false),
    (
        COAT,
        "clearcoatRoughnessTexture",
        Slot::ClearcoatRoughness,
        false,
    ),
    (COAT, "clearcoatNormalTexture", Slot::ClearcoatNormal, false),
    (SHEEN, "sheenColorTexture", Slot::SheenColor, true),
    (SHEEN, "sheenRoughnessTexture", Slot::SheenRoughness, false),
];

/// KHR_materials_clearcoat's and KHR_materials_sheen's factors, with the
/// extensions' defaults where a field is absent (no coat, no sheen). The
/// gltf crate reads neither extension: they come from the material's
/// extension JSON.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct LayerFactors<'a> {
    pub clearcoat: f32,
    pub clearcoat_roughness: f32,
    pub sheen_color: Vec3,
    pub sheen_roughness: f32,
    /// The clearcoatNormalTexture's scale (1 without one).
    pub clearcoat_normal_scale: f32,
    /// The `textureInfo` of each of [`LAYER_TEXTURES`] the material names.
    pub textures: [Option<&'a gltf::json::Value>; 5],
}

/// The clear coat's and the sheen's factors of `m`, or what is wrong with
/// them (a field of the wrong JSON type; their ranges are
/// [`super::validate::check_material_ranges`]'s).
pub(super) fn layer_factors<'a>(m: &'a gltf::Material) -> Result<LayerFactors<'a>, String> {
    let number = |ext: &str, v: &gltf::json::Value, key: &str, default: f32| match v.get(key) {
        None => Ok(default),
        Some(x) => x
            .as_f64()
            .map(|x| x as f32)
            .ok_or_else(|| format!("{ext}.{key} is {x}, not a number")),
    };
    let mut out = LayerFactors {
        clearcoat: 0.0,
        clearcoat_roughness: 0.0,
        sheen_color: Vec3::ZERO,
        sheen_roughness: 0.0,
        clearcoat_normal_scale: 1.0,
        textures: LAYER_TEXTURES
            .map(|(ext, key, ..)| m.extension_value(ext).and_then(|e| e.get(key))),
    };
    if let Some(c) = m.extension_value(COAT) {
        out.clearcoat = number(COAT, c, "clearcoatFactor", 0.0)?;
        out.clearcoat_roughness = number(COAT, c, "clearcoatRoughnessFactor", 0.0)?;
        if let Some(t) = c.get("clearcoatNormalTexture") {
            out.clearcoat_normal_scale = number(COAT, t, "scale", 1.0)?;
        }
    }
    if let Some(s) = m.extension_value(SHEEN) {
        out.sheen_roughness = number(SHEEN, s, "sheenRoughnessFactor", 0.0)?;
        if let Some(c) = s.get("sheenColorFactor") {
            let rgb: Option<Vec<f32>> = c
                .as_array()
                .filter(|a| a.len() == 3)
                .and_then(|a| a.iter().map(|x| x.as_f64().map(|x| x as f32)).collect());
            out.sheen_color = Vec3::from_slice(&rgb.ok_or_else(|| {
                format!("{SHEEN}.sheenColorFactor is {c}, not an array of 3 numbers")
            })?);
        }
    }
    Ok(out)
}

/// A glTF material as glint holds it.
pub(super) struct Mapped {
    /// Its model and parameters (as [`crate::metallic_roughness`] maps them).
    pub material: Material,
    pub double_sided: bool,
    /// Its texture slots ([`crate::texture::Slot`]) when it has them.
    pub textures: Option<(MaterialTextures, [TextureRef; SLOTS])>,
    /// Its `alphaMode`, `alphaCutoff` and base-colour alpha.
    pub coverage: Coverage,
}

/// A glTF material as `model` (as [`crate::metallic_roughness`] maps it),
/// with its clear coat and sheen `layers` (as
/// [`super::validate::check_material_ranges`] read them), its texture slots ([`crate::texture::Slot`]) when it has them, whether it is
/// double-sided and its coverage.
/// `KHR_materials_pbrSpecularGlossiness` is mapped as KHR_materials_specular
/// converts it: metallic 0, base = diffuse, roughness 1 − glossiness, the
/// specular colour as F0 itself (ior 0), so its diffuse texture fills the
/// base-colour slot (its specular-glossiness texture is not read); under
/// the chapter's model that is its own parameterisation (diffuse → Kd,
/// specular → Ks).
#[allow(clippy::too_many_arguments)]
pub(super) fn map_material(
    doc: &gltf::Document,
    m: &gltf::Material,
    layers: &LayerFactors,
    name: &str,
    path: &str,
    model: ModelKind,
    loader: &mut TextureLoader,
    b: &mut Builder,
) -> Mapped {
    let pbr = m.pbr_metallic_roughness();
    if m.unlit() {
        return unlit_material(m, name, model, loader, b);
    }
    if m.occlusion_texture().is_some() {
        b.warn_once(format!(
            "{path}: material '{name}': occlusionTexture is ignored: the path tracer computes occlusion"
        ));
    }
    let transmission = m.transmission();
    let volume = m.volume();
    if model == ModelKind::CookTorrance && transmission.is_some() {
        b.warn_once(format!(
            "{path}: material '{name}': its transmission is ignored under --gltf-brdf phong (the chapter's model is opaque)"
        ));
    }
    if volume
        .as_ref()
        .is_some_and(|v| v.thickness_texture().is_some())
    {
        b.warn_once(format!(
            "{path}: material '{name}': KHR_materials_volume's thicknessTexture is not read: the path tracer measures the real distance through the mesh"
        ));
    }
    let mut emission = Vec3::from(m.emissive_factor()) * m.emissive_strength().unwrap_or(1.0);
    let (mut slots, mut refs, alpha) = match m.pbr_specular_glossiness() {
        Some(sg) => {
            if transmission.is_some() {
                b.warn_once(format!(
                    "{path}: material '{name}': its transmission is ignored: it is a KHR_materials_pbrSpecularGlossiness material, which glint maps without one"
                ));
            }
            if sg.specular_glossiness_texture().is_some() {
                b.warn_once(format!(
                    "{path}: material '{name}': the specularGlossinessTexture is not read yet; its factors are used"
                ));
            }
            let diffuse = Vec3::from_slice(&sg.diffuse_factor()[..3]);
            let specular = Vec3::from(sg.specular_factor());
            let slots = MaterialTextures::factors(diffuse, 0.0, 1.0 - sg.glossiness_factor())
                .with_specular(1.0, specular, 0.0);
            let mut refs = [TextureRef::none(); SLOTS];
            if let Some(t) = sg.diffuse_texture() {
                let what = format!("material '{name}' diffuseTexture");
                refs[Slot::BaseColor as usize] =
                    loader.slot(&t, true, &what, b).unwrap_or_default();
            }
            (slots, refs, sg.diffuse_factor()[3])
        }
        None => {
            if model == ModelKind::CookTorrance
                && (layers.clearcoat > 0.0 || layers.sheen_color != Vec3::ZERO)
            {
                b.warn_once(format!(
                    "{path}: material '{name}': its clear coat and sheen are ignored under --gltf-brdf phong (the chapter's model has neither)"
                ));
            }
            let base = Vec3::from_slice(&pbr.base_color_factor()[..3]);
            let (spec_factor, spec_color) = match m.specular() {
                Some(s) => (s.specular_factor(), Vec3::from(s.specular_color_factor())),
                None => (1.0, Vec3::ONE),
            };
            let ior = m.ior().unwrap_or(1.5);
            let mut slots =
                MaterialTextures::factors(base, pbr.metallic_factor(), pbr.roughness_factor())
                    .with_specular(spec_factor, spec_color, ior)
                    .with_layers(
                        layers.clearcoat,
                        layers.clearcoat_roughness,
                        layers.sheen_color,
                        layers.sheen_roughness,
                    );
            let mut refs = [TextureRef::none(); SLOTS];
            if let Some(t) = pbr.base_color_texture() {
                let what = format!("material '{name}' baseColorTexture");
                refs[Slot::BaseColor as usize] =
                    loader.slot(&t, true, &what, b).unwrap_or_default();
            }
            if let Some(t) = pbr.metallic_roughness_texture() {
                let what = format!("material '{name}' metallicRoughnessTexture");
                refs[Slot::MetallicRoughness as usize] =
                    loader.slot(&t, false, &what, b).unwrap_or_default();
            }
            if let Some(s) = m.specular() {
                if let Some(t) = s.specular_texture() {
                    let what = format!("material '{name}' specularTexture");
                    refs[Slot::Specular as usize] =
                        loader.slot(&t, false, &what, b).unwrap_or_default();
                }
                if let Some(t) = s.specular_color_texture() {
                    let what = format!("material '{name}' specularColorTexture");
                    refs[Slot::SpecularColor as usize] =
                        loader.slot(&t, true, &what, b).unwrap_or_default();
                }
            }
            for (info, (_, key, slot, srgb)) in layers.textures.iter().zip(LAYER_TEXTURES) {
                let Some(info) = info else { continue };
                let what = format!("material '{name}' {key}");
                refs[slot as usize] = loader
                    .json_slot(doc, info, srgb, &what, b)
                    .unwrap_or_default();
            }
            slots.clearcoat_normal_scale = layers.clearcoat_normal_scale;
            if let Some(t) = &transmission {
                // KHR_materials_volume: an infinite attenuation distance
                // (its default) absorbs nothing, written as white.
                let (thickness, colour, distance) = match &volume {
                    // Held to the model's range (validation refused ≤ 0),
                    // where the absorption is the same to f32.
                    Some(v) if v.attenuation_distance().is_finite() => (
                        v.thickness_factor(),
                        Vec3::from(v.attenuation_color()),
                        v.attenuation_distance().clamp(
                            crate::brdf::dielectric::ATTENUATION_DISTANCE_MIN,
                            crate::brdf::dielectric::ATTENUATION_DISTANCE_MAX,
                        ),
                    ),
                    Some(v) => (v.thickness_factor(), Vec3::ONE, 1.0),
                    None => (0.0, Vec3::ONE, 1.0),
                };
                slots =
                    slots.with_transmission(t.transmission_factor(), thickness, colour, distance);
                if let Some(tex) = t.transmission_texture() {
                    let what = format!("material '{name}' transmissionTexture");
                    refs[Slot::Transmission as usize] =
                        loader.slot(&tex, false, &what, b).unwrap_or_default();
                }
            }
            (slots, refs, pbr.base_color_factor()[3])
        }
    };
    if let Some(t) = m.emissive_texture()
        && emission != Vec3::ZERO
    {
        let what = format!("material '{name}' emissiveTexture");
        match loader.slot(&t, true, &what, b) {
            Some(r) => refs[Slot::Emissive as usize] = r,
            // The texture says where the surface emits; its factor alone
            // would make the whole mesh a lamp (the factor is often 1 and
            // the texels mostly 0).
            None => {
                b.warn_once(format!("{path}: material '{name}': without its emissiveTexture the material does not emit: its emissiveFactor alone would light the whole mesh"));
                emission = Vec3::ZERO;
            }
        }
    }
    if let Some(n) = m.normal_texture() {
        let what = format!("material '{name}' normalTexture");
        refs[Slot::Normal as usize] = loader.normal_slot(&n, &what, b).unwrap_or_default();
        slots.normal_scale = n.scale();
    }
    slots.slots = refs.map(|r| r.index);
    let rows = uv_rows(&refs);
    if rows.overflow {
        b.warn_once(format!(
            "{path}: material '{name}': its textures use more than {UV_ROWS} distinct UV mappings (texCoord and KHR_texture_transform); those past {UV_ROWS} are read through the first's"
        ));
    }
    slots.slot_rows = rows.packed;
    let slots = slots.with_model(model);
    Mapped {
        material: slots.factor_material(emission),
        double_sided: m.double_sided(),
        textures: slots.is_textured().then_some((slots, refs)),
        coverage: coverage(m, alpha, refs[Slot::BaseColor as usize].index),
    }
}

/// glTF's `alphaMode` of `m`, whose base colour has alpha `alpha` and
/// texture `texture` (or [`crate::texture::NO_TEXTURE`]).
fn coverage(m: &gltf::Material, alpha: f32, texture: u32) -> Coverage {
    use gltf::material::AlphaMode;
    let mode = match m.alpha_mode() {
        AlphaMode::Opaque => return Coverage::OPAQUE,
        AlphaMode::Mask => ALPHA_MASK,
        AlphaMode::Blend => ALPHA_BLEND,
    };
    Coverage {
        mode,
        cutoff: m.alpha_cutoff().unwrap_or(0.5),
        alpha,
        texture,
    }
}

/// `KHR_materials_unlit`: the surface shows its base colour (factor ×
/// texture) as seen directly, and does not scatter. glint makes it an
/// emitter of that radiance with a black BSDF: the camera and mirrors see
/// exactly the base colour, and it lights its neighbours as a surface of
/// that radiance would (as Blender's importer makes it an emission
/// shader). Its base-colour texture becomes its emissive texture, so its
/// triangles are weighed as lights by their texels. The extension's
/// fallback fields (metallic, roughness) play no part.
fn unlit_material(
    m: &gltf::Material,
    name: &str,
    model: ModelKind,
    loader: &mut TextureLoader,
    b: &mut Builder,
) -> Mapped {
    let pbr = m.pbr_metallic_roughness();
    let base = Vec3::from_slice(&pbr.base_color_factor()[..3]);
    let mut slots = MaterialTextures::factors(Vec3::ZERO, 0.0, 1.0)
        .with_specular(0.0, Vec3::ONE, 1.5)
        .with_model(model);
    let mut refs = [TextureRef::none(); SLOTS];
    if let Some(t) = pbr.base_color_texture() {
        let what = format!("material '{name}' baseColorTexture (unlit)");
        refs[Slot::Emissive as usize] = loader.slot(&t, true, &what, b).unwrap_or_default();
    }
    slots.slots = refs.map(|r| r.index);
    Mapped {
        material: slots.factor_material(base),
        double_sided: m.double_sided(),
        textures: slots.is_textured().then_some((slots, refs)),
        coverage: coverage(
            m,
            pbr.base_color_factor()[3],
            refs[Slot::Emissive as usize].index,
        ),
    }
}
