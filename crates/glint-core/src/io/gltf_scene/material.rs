//! glTF materials as glint materials and their texture slots (the
//! factors' mapping is [`crate::metallic_roughness`]).

use glam::Vec3;

use super::textures::TextureLoader;
use crate::brdf::{Material, ModelKind};
use crate::builder::Builder;
use crate::coverage::{ALPHA_BLEND, ALPHA_MASK, Coverage};
use crate::texture::{MaterialTextures, TextureRef};

/// The texture slots a glTF material can fill, in [`crate::geometry::TriangleUvs`] order:
/// base colour, metallic-roughness, emissive, normal, specular, specular
/// colour.
pub(super) const SLOTS: usize = 6;

/// A glTF material as glint holds it.
pub(super) struct Mapped {
    /// Its model and parameters (as [`crate::metallic_roughness`] maps them).
    pub material: Material,
    pub double_sided: bool,
    /// Its texture slots ([`SLOTS`]) when it has them.
    pub textures: Option<(MaterialTextures, [TextureRef; SLOTS])>,
    /// Its `alphaMode`, `alphaCutoff` and base-colour alpha.
    pub coverage: Coverage,
}

/// A glTF material as `model` (as [`crate::metallic_roughness`] maps it),
/// its texture slots ([`SLOTS`]) when it has them, whether it is
/// double-sided and its coverage.
/// `KHR_materials_pbrSpecularGlossiness` is mapped as KHR_materials_specular
/// converts it: metallic 0, base = diffuse, roughness 1 − glossiness, the
/// specular colour as F0 itself (ior 0), so its diffuse texture fills the
/// base-colour slot (its specular-glossiness texture is not read); under
/// the chapter's model that is its own parameterisation (diffuse → Kd,
/// specular → Ks).
pub(super) fn map_material(
    m: &gltf::Material,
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
    if m.transmission().is_some() {
        b.warn_once(format!(
            "{path}: material '{name}': KHR_materials_transmission is ignored (glint has no BTDF)"
        ));
    }
    let mut emission = Vec3::from(m.emissive_factor()) * m.emissive_strength().unwrap_or(1.0);
    let (mut slots, mut refs, alpha) = match m.pbr_specular_glossiness() {
        Some(sg) => {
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
                refs[0] = loader.slot(&t, true, &what, b).unwrap_or_default();
            }
            (slots, refs, sg.diffuse_factor()[3])
        }
        None => {
            let base = Vec3::from_slice(&pbr.base_color_factor()[..3]);
            let (spec_factor, spec_color) = match m.specular() {
                Some(s) => (s.specular_factor(), Vec3::from(s.specular_color_factor())),
                None => (1.0, Vec3::ONE),
            };
            let ior = m.ior().unwrap_or(1.5);
            let slots =
                MaterialTextures::factors(base, pbr.metallic_factor(), pbr.roughness_factor())
                    .with_specular(spec_factor, spec_color, ior);
            let mut refs = [TextureRef::none(); SLOTS];
            if let Some(t) = pbr.base_color_texture() {
                let what = format!("material '{name}' baseColorTexture");
                refs[0] = loader.slot(&t, true, &what, b).unwrap_or_default();
            }
            if let Some(t) = pbr.metallic_roughness_texture() {
                let what = format!("material '{name}' metallicRoughnessTexture");
                refs[1] = loader.slot(&t, false, &what, b).unwrap_or_default();
            }
            if let Some(s) = m.specular() {
                if let Some(t) = s.specular_texture() {
                    let what = format!("material '{name}' specularTexture");
                    refs[4] = loader.slot(&t, false, &what, b).unwrap_or_default();
                }
                if let Some(t) = s.specular_color_texture() {
                    let what = format!("material '{name}' specularColorTexture");
                    refs[5] = loader.slot(&t, true, &what, b).unwrap_or_default();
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
            Some(r) => refs[2] = r,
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
        refs[3] = loader.normal_slot(&n, &what, b).unwrap_or_default();
        slots.normal_scale = n.scale();
    }
    slots.base_color = refs[0].index;
    slots.metallic_roughness = refs[1].index;
    slots.emissive = refs[2].index;
    slots.normal = refs[3].index;
    slots.specular = refs[4].index;
    slots.specular_color = refs[5].index;
    let slots = slots.with_model(model);
    Mapped {
        material: slots.factor_material(emission),
        double_sided: m.double_sided(),
        textures: slots.is_textured().then_some((slots, refs)),
        coverage: coverage(m, alpha, refs[0].index),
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
        refs[2] = loader.slot(&t, true, &what, b).unwrap_or_default();
    }
    slots.emissive = refs[2].index;
    Mapped {
        material: slots.factor_material(base),
        double_sided: m.double_sided(),
        textures: slots.is_textured().then_some((slots, refs)),
        coverage: coverage(m, pbr.base_color_factor()[3], refs[2].index),
    }
}
