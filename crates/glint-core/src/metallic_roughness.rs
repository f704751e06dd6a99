//! glTF 2.0's metallic-roughness material mapped onto the chapter's
//! Cook–Torrance model: the one place where a glTF material, its factors
//! times its texels at a hit, becomes a scattering model (Falcor's
//! `setupMaterialInstance`). `Kd = base·(1−m)`, `Ks = lerp(F0, base, m)`
//! with `F0 = 0.04·specular·specularColor` (`KHR_materials_specular`), and
//! `alpha = 2/r⁴ − 2` (Walter et al. 2007's Beckmann-to-Phong map with
//! `αb = r²`). Mirrored in `shaders/metallic_roughness.wgsl`.

use glam::{Vec3, Vec4};

use crate::brdf::Material;
use crate::texture::{MaterialTextures, SlotUvs, Textures, sample_slot, textured_emission};

impl MaterialTextures {
    /// The material the factors alone give (where a triangle has no UVs,
    /// and what the inspector shows with the textures off): `Kd =
    /// base·(1−m)`, `Ks = lerp(F0, base, m)`, `alpha` from the roughness.
    pub fn factor_material(&self, emission: Vec3) -> Material {
        let base = Vec4::from(self.base_metallic).truncate();
        let metallic = self.base_metallic[3];
        let f0 = Vec4::from(self.f0_roughness).truncate();
        let kd = base * (1.0 - metallic);
        let ks = f0.lerp(base, metallic);
        let alpha = alpha_from_roughness(self.f0_roughness[3]);
        Material::cook_torrance(kd, ks, alpha).with_emission(emission)
    }
}

/// Phong exponent for a glTF roughness: `2/αb² − 2` with `αb = r²`
/// (Walter et al. 2007's Beckmann-to-Phong map), clamped to
/// [0, [`crate::brdf::ALPHA_MAX`]].
pub fn alpha_from_roughness(r: f32) -> f32 {
    let ab = r.clamp(0.0, 1.0) * r.clamp(0.0, 1.0);
    let ab2 = ab * ab;
    if ab2 <= 2.0 / (crate::brdf::ALPHA_MAX + 2.0) {
        crate::brdf::ALPHA_MAX
    } else {
        (2.0 / ab2 - 2.0).clamp(0.0, crate::brdf::ALPHA_MAX)
    }
}

/// The Cook–Torrance material at a textured hit whose slots are at `uv`:
/// the factors times the texels, mapped as the untextured import maps the
/// factors (`F0 = 0.04·specular·specularColor`, each factor times its
/// texture: the specular texture's alpha, the colour texture's RGB);
/// `emission` is the material's own.
pub fn textured_material(
    tex: &Textures,
    m: &MaterialTextures,
    uv: &SlotUvs,
    emission: Vec3,
) -> Material {
    let base = Vec4::from(m.base_metallic).truncate()
        * sample_slot(tex, m.base_color, uv.base_color).truncate();
    let mr = sample_slot(tex, m.metallic_roughness, uv.metallic_roughness);
    let metallic = (m.base_metallic[3] * mr.z).clamp(0.0, 1.0);
    let roughness = (m.f0_roughness[3] * mr.y).clamp(0.0, 1.0);
    let f0 = Vec4::from(m.f0_roughness).truncate()
        * sample_slot(tex, m.specular_color, uv.specular_color).truncate()
        * sample_slot(tex, m.specular, uv.specular).w;
    let kd = base * (1.0 - metallic);
    let ks = f0 + (base - f0) * metallic;
    Material::cook_torrance(kd, ks, alpha_from_roughness(roughness))
        .with_emission(textured_emission(tex, m, uv.emissive, emission))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::{TextureInfo, WRAP_CLAMP};

    /// `KHR_materials_specular`'s textures scale F0 per texel: the specular
    /// texture by its alpha, the colour texture by its RGB, both on top of
    /// the factors (`F0 = 0.04·s·c` at metallic 0, Ks = F0, Kd = base).
    #[test]
    fn specular_textures_scale_f0_per_texel() {
        let mut tex = Textures::default();
        let sampler = TextureInfo::sampler_bits(WRAP_CLAMP, WRAP_CLAMP, false);
        let spec = tex.push(1, 1, &[[0.9, 0.9, 0.9, 0.5]], sampler);
        let colour = tex.push(1, 1, &[[1.0, 0.5, 0.25, 1.0]], sampler);
        let f0 = Vec3::new(0.04, 0.03, 0.02);
        let mut m = MaterialTextures::factors(Vec3::new(0.7, 0.6, 0.5), 0.0, f0, 0.5);
        m.specular = spec;
        m.specular_color = colour;
        let mat = textured_material(&tex, &m, &SlotUvs::default(), Vec3::ZERO);
        let ct = mat.model.as_cook_torrance().unwrap();
        let want = f0 * Vec3::new(1.0, 0.5, 0.25) * 0.5;
        assert!(
            (ct.ks - want).abs().max_element() < 1e-8,
            "Ks {} ≠ {want}",
            ct.ks
        );
        assert_eq!(ct.kd, Vec3::new(0.7, 0.6, 0.5));
    }

    /// The metallic-roughness mapping by hand (glTF 2.0 §3.9.2, B.3.5):
    /// base colour = factor × texel (0.8, 0.6, 0.4)·(0.5, 1, 0.25) = (0.4,
    /// 0.6, 0.1); metalness = 0.8 × the texel's B 0.5 = 0.4 and roughness
    /// = 0.5 × its G 0.6 = 0.3 (R, 0.9, is unused); Kd = base·(1 − 0.4) =
    /// (0.24, 0.36, 0.06), Ks = F0 + (base − F0)·0.4 with F0 = 0.04 = (0.184,
    /// 0.264, 0.064), alpha = 2/0.3⁴ − 2 = 244.913 6. Channels swapped
    /// (metalness from G), a texel not multiplied by its factor, or Kd
    /// without the (1 − metallic) all fail; both backends share this
    /// mapping, which the parity test cannot see. Bound 1e-6: f32 rounding.
    #[test]
    fn metallic_roughness_texels_map_as_gltf_defines() {
        let mut tex = Textures::default();
        let sampler = TextureInfo::sampler_bits(WRAP_CLAMP, WRAP_CLAMP, false);
        let base = tex.push(1, 1, &[[0.5, 1.0, 0.25, 1.0]], sampler);
        let mr = tex.push(1, 1, &[[0.9, 0.6, 0.5, 1.0]], sampler);
        let mut m =
            MaterialTextures::factors(Vec3::new(0.8, 0.6, 0.4), 0.8, Vec3::splat(0.04), 0.5);
        m.base_color = base;
        m.metallic_roughness = mr;
        let mat = textured_material(&tex, &m, &SlotUvs::default(), Vec3::ZERO);
        let ct = mat.model.as_cook_torrance().unwrap();
        let close = |a: Vec3, b: Vec3| (a - b).abs().max_element() < 1e-6;
        assert!(close(ct.kd, Vec3::new(0.24, 0.36, 0.06)), "Kd {}", ct.kd);
        assert!(close(ct.ks, Vec3::new(0.184, 0.264, 0.064)), "Ks {}", ct.ks);
        let want = 2.0 / 0.3f64.powi(4) - 2.0;
        assert!(
            (f64::from(ct.alpha) - want).abs() < 1e-5 * want,
            "alpha {} ≠ {want}",
            ct.alpha
        );
    }
}
