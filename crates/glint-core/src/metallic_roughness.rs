//! glTF 2.0's metallic-roughness material as a scattering model: the one
//! place where a glTF material, its factors times its texels at a hit,
//! becomes a model (Falcor's `setupMaterialInstance`). By default it is
//! glTF's own BRDF ([`GltfPbr`]: the factors are its parameters, one for
//! one). `--gltf-brdf phong` maps it onto the chapter's Cook–Torrance
//! instead: `Kd = base·(1−m)`, `Ks = lerp(F0, base, m)` with `F0 =
//! f0(ior)·specular·specularColor` (0.04 at glTF's defaults)
//! and `alpha = 2/r⁴ − 2` (Walter et al. 2007's Beckmann-to-Phong map with
//! `αb = r²`). [`MaterialTextures::model`] says which. Mirrored in
//! `shaders/metallic_roughness.wgsl`.

use glam::{Vec3, Vec4};

use crate::brdf::gltf_pbr::f0_of_ior;
use crate::brdf::{GltfPbr, MODEL_COOK_TORRANCE, Material, Model};
use crate::texture::{
    HitUvs, MaterialTextures, Slot, Textures, sample_material_slot, textured_emission,
};

/// The material `model` (a [`MaterialTextures::model`] tag) makes of
/// glTF's inputs `g`, its factors or its factors times its texels at a hit
/// (`metallic_roughness_material` in WGSL): glTF's BRDF takes them as they
/// are, the chapter's model through the mapping of the module's doc.
fn metallic_roughness_material(g: GltfPbr, model: u32, emission: Vec3) -> Material {
    if model == MODEL_COOK_TORRANCE {
        // The chapter's model has no transmission (the loader warns).
        let f0 = f0_of_ior(g.ior) * g.specular * g.specular_color;
        let kd = g.base_color * (1.0 - g.metallic);
        let ks = f0 + (g.base_color - f0) * g.metallic;
        return Material::cook_torrance(kd, ks, alpha_from_roughness(g.roughness))
            .with_emission(emission);
    }
    Material {
        model: Model::GltfPbr(g),
        emission,
    }
}

impl MaterialTextures {
    /// The material the factors alone give (where a triangle has no UVs,
    /// and what the inspector shows with the textures off).
    pub fn factor_material(&self, emission: Vec3) -> Material {
        let [sr, sg, sb, roughness] = self.specular_color_roughness;
        let g = GltfPbr {
            base_color: Vec4::from(self.base_metallic).truncate(),
            metallic: self.base_metallic[3],
            roughness,
            ior: self.ior,
            specular: self.specular_factor,
            specular_color: Vec3::new(sr, sg, sb),
            clearcoat: self.clearcoat,
            clearcoat_roughness: self.clearcoat_roughness,
            sheen_color: Vec4::from(self.sheen_color_roughness).truncate(),
            sheen_roughness: self.sheen_color_roughness[3],
            transmission: self.transmission,
            thickness: self.thickness,
            attenuation_color: Vec4::from(self.attenuation).truncate(),
            attenuation_distance: self.attenuation[3],
            energy_compensation: false,
            coat_normal: Vec3::ZERO,
            entering: true,
        };
        metallic_roughness_material(g, self.model, emission)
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

/// The material at a textured hit whose slots are read at `uv`: each
/// factor times its texel (the base colour's RGB, the metallic-roughness
/// texel's B and G, the specular texture's alpha, the specular colour
/// texture's RGB, the clear coat's R and its roughness's G, the sheen
/// colour's RGB, the sheen roughness's alpha and the transmission's R, as their extensions
/// define them), as the model [`MaterialTextures::model`] names;
/// `emission` is the material's own.
pub fn textured_material(
    tex: &Textures,
    m: &MaterialTextures,
    uv: &HitUvs,
    emission: Vec3,
) -> Material {
    let texel = |slot| sample_material_slot(tex, m, slot, uv);
    let base = Vec4::from(m.base_metallic).truncate() * texel(Slot::BaseColor).truncate();
    let mr = texel(Slot::MetallicRoughness);
    let metallic = (m.base_metallic[3] * mr.z).clamp(0.0, 1.0);
    let roughness = (m.specular_color_roughness[3] * mr.y).clamp(0.0, 1.0);
    let specular_color =
        Vec4::from(m.specular_color_roughness).truncate() * texel(Slot::SpecularColor).truncate();
    let specular = m.specular_factor * texel(Slot::Specular).w;
    let clearcoat = m.clearcoat * texel(Slot::Clearcoat).x;
    let clearcoat_roughness = m.clearcoat_roughness * texel(Slot::ClearcoatRoughness).y;
    let sheen_color =
        Vec4::from(m.sheen_color_roughness).truncate() * texel(Slot::SheenColor).truncate();
    let sheen_roughness = m.sheen_color_roughness[3] * texel(Slot::SheenRoughness).w;
    let transmission = m.transmission * texel(Slot::Transmission).x;
    let g = GltfPbr {
        base_color: base,
        metallic,
        roughness,
        ior: m.ior,
        specular,
        specular_color,
        clearcoat,
        clearcoat_roughness,
        sheen_color,
        sheen_roughness,
        transmission,
        thickness: m.thickness,
        attenuation_color: Vec4::from(m.attenuation).truncate(),
        attenuation_distance: m.attenuation[3],
        energy_compensation: false,
        coat_normal: Vec3::ZERO,
        entering: true,
    };
    let uv_e = uv.of(m, Slot::Emissive);
    metallic_roughness_material(g, m.model, textured_emission(tex, m, uv_e, emission))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::ModelKind;
    use crate::geometry::{TriangleUvs, UvStore};
    use crate::texture::{TextureInfo, WRAP_CLAMP};

    /// A hit on a triangle whose UV rows are all 0 (the 1 × 1 textures
    /// read the same texel anywhere).
    fn at_a_hit(store: &UvStore) -> HitUvs<'_> {
        HitUvs {
            store,
            at: 0,
            b: [0.2, 0.3, 0.5],
        }
    }

    fn zero_uvs() -> UvStore {
        UvStore::of_every_row(&[TriangleUvs::default()]).0
    }

    /// One 1 × 1 texture per texel, and their indices.
    fn one_texel_textures<const N: usize>(texels: [[f32; 4]; N]) -> (Textures, [u32; N]) {
        let mut tex = Textures::default();
        let sampler = TextureInfo::sampler_bits(WRAP_CLAMP, WRAP_CLAMP, false);
        let slots = texels.map(|t| tex.push(1, 1, &[t], sampler));
        (tex, slots)
    }

    /// `KHR_materials_specular`'s textures scale F0 per texel: the specular
    /// texture by its alpha, the colour texture by its RGB, both on top of
    /// the factors (under the chapter's model `F0 = 0.04·s·c` at metallic
    /// 0, Ks = F0, Kd = base).
    #[test]
    fn specular_textures_scale_f0_per_texel() {
        let (tex, [spec, colour]) =
            one_texel_textures([[0.9, 0.9, 0.9, 0.5], [1.0, 0.5, 0.25, 1.0]]);
        let f0 = Vec3::new(0.04, 0.03, 0.02);
        let mut m = MaterialTextures::factors(Vec3::new(0.7, 0.6, 0.5), 0.0, 0.5)
            .with_specular(1.0, Vec3::new(1.0, 0.75, 0.5), 1.5)
            .with_model(ModelKind::CookTorrance);
        m.slots[Slot::Specular as usize] = spec;
        m.slots[Slot::SpecularColor as usize] = colour;
        let mat = textured_material(&tex, &m, &at_a_hit(&zero_uvs()), Vec3::ZERO);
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
        let (tex, [base, mr]) = one_texel_textures([[0.5, 1.0, 0.25, 1.0], [0.9, 0.6, 0.5, 1.0]]);
        let mut m = MaterialTextures::factors(Vec3::new(0.8, 0.6, 0.4), 0.8, 0.5)
            .with_model(ModelKind::CookTorrance);
        m.slots[Slot::BaseColor as usize] = base;
        m.slots[Slot::MetallicRoughness as usize] = mr;
        let mat = textured_material(&tex, &m, &at_a_hit(&zero_uvs()), Vec3::ZERO);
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

    /// Under glTF's own BRDF the factors times the texels are the model's
    /// parameters one for one: base colour = factor × texel RGB, metalness
    /// × B, roughness × G, specular × the specular texel's alpha, specular
    /// colour × the colour texel's RGB, the clear coat × R and its
    /// roughness × G, the sheen colour × RGB and its roughness × alpha,
    /// and the ior as given. A channel swapped or a factor not multiplied
    /// fails; bound 1e-7, f32 rounding of one product.
    #[test]
    fn gltf_brdf_takes_the_factors_times_the_texels() {
        let (tex, [base, mr, spec, colour, coat]) = one_texel_textures([
            [0.5, 1.0, 0.25, 1.0],
            [0.9, 0.6, 0.5, 1.0],
            [0.9, 0.9, 0.9, 0.5],
            [1.0, 0.5, 0.25, 1.0],
            [0.5, 0.25, 0.125, 0.75],
        ]);
        let mut m = MaterialTextures::factors(Vec3::new(0.8, 0.6, 0.4), 0.8, 0.5)
            .with_specular(0.6, Vec3::new(2.0, 1.0, 0.5), 1.7)
            .with_layers(0.9, 0.6, Vec3::new(1.0, 0.5, 0.25), 0.8);
        for (slot, t) in [
            (Slot::BaseColor, base),
            (Slot::MetallicRoughness, mr),
            (Slot::Specular, spec),
            (Slot::SpecularColor, colour),
            (Slot::Clearcoat, coat),
            (Slot::ClearcoatRoughness, coat),
            (Slot::SheenColor, coat),
            (Slot::SheenRoughness, coat),
        ] {
            m.slots[slot as usize] = t;
        }
        let mat = textured_material(&tex, &m, &at_a_hit(&zero_uvs()), Vec3::ZERO);
        let g = mat.model.as_gltf_pbr().expect("glTF's BRDF by default");
        let close = |a: Vec3, b: Vec3| (a - b).abs().max_element() < 1e-7;
        assert!(close(g.base_color, Vec3::new(0.4, 0.6, 0.1)), "{g:?}");
        assert!(
            (g.metallic - 0.4).abs() < 1e-7 && (g.roughness - 0.3).abs() < 1e-7,
            "{g:?}"
        );
        assert!((g.specular - 0.3).abs() < 1e-7, "{g:?}");
        assert!(close(g.specular_color, Vec3::new(2.0, 0.5, 0.125)), "{g:?}");
        assert_eq!(g.ior, 1.7);
        assert!(
            (g.clearcoat - 0.45).abs() < 1e-7 && (g.clearcoat_roughness - 0.15).abs() < 1e-7,
            "{g:?}"
        );
        assert!(
            close(g.sheen_color, Vec3::new(0.5, 0.125, 0.03125)),
            "{g:?}"
        );
        assert!((g.sheen_roughness - 0.6).abs() < 1e-7, "{g:?}");
        let alone = m.factor_material(Vec3::ZERO);
        let g = alone.model.as_gltf_pbr().unwrap();
        assert_eq!(
            (g.metallic, g.roughness, g.specular, g.ior),
            (0.8, 0.5, 0.6, 1.7)
        );
    }
}
