// Mirror of glint-core::metallic_roughness: glTF 2.0's metallic-roughness
// material (its factors times its texels at a hit) as glTF's own BRDF
// (brdf_gltf_pbr.wgsl), or as the chapter's Cook-Torrance model where
// MaterialTextures.model says so. See metallic_roughness.rs for the formulas.

fn alpha_from_roughness(r: f32) -> f32 {
    let ab = clamp(r, 0.0, 1.0) * clamp(r, 0.0, 1.0);
    let ab2 = ab * ab;
    if (ab2 <= 2.0 / (ALPHA_MAX + 2.0)) {
        return ALPHA_MAX;
    }
    return clamp(2.0 / ab2 - 2.0, 0.0, ALPHA_MAX);
}

// metallic_roughness.rs's metallic_roughness_material: `g` holds glTF's inputs
// (its factors, or its factors times its texels).
fn metallic_roughness_material(g: GltfPbr, model: u32, emission: vec3<f32>) -> Material {
    if (model == MODEL_COOK_TORRANCE) {
        let f0 = f0_of_ior(g.ior) * g.specular * g.specular_color;
        let kd = g.base_color * (1.0 - g.metallic);
        let ks = f0 + (g.base_color - f0) * g.metallic;
        return cook_torrance_material(kd, ks, alpha_from_roughness(g.roughness), emission);
    }
    return gltf_pbr_material(g, emission);
}

// textured_material: the factors times the texels, as MaterialTextures.model says.
fn textured_material(m: MaterialTextures, uv: SlotUvs, emission: vec3<f32>) -> Material {
    let base = m.base_metallic.xyz * sample_slot(m.base_color, uv.base_color).xyz;
    let mr = sample_slot(m.metallic_roughness, uv.metallic_roughness);
    let metallic = clamp(m.base_metallic.w * mr.z, 0.0, 1.0);
    let roughness = clamp(m.specular_color_roughness.w * mr.y, 0.0, 1.0);
    let specular_color = m.specular_color_roughness.xyz * sample_slot(m.specular_color, uv.specular_color).xyz;
    let specular = m.specular_factor * sample_slot(m.specular, uv.specular).w;
    let g = GltfPbr(base, metallic, roughness, m.ior, specular, specular_color, m.clearcoat, m.clearcoat_roughness, m.sheen_color_roughness.xyz, m.sheen_color_roughness.w, 0u);
    return metallic_roughness_material(g, m.model, textured_emission(m, uv.emissive, emission));
}
