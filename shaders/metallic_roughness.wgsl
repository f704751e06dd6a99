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
fn textured_material(m: MaterialTextures, uv: HitUvs, emission: vec3<f32>) -> Material {
    let base = m.base_metallic.xyz * sample_material_slot(m, SLOT_BASE_COLOR, uv).xyz;
    let mr = sample_material_slot(m, SLOT_METALLIC_ROUGHNESS, uv);
    let metallic = clamp(m.base_metallic.w * mr.z, 0.0, 1.0);
    let roughness = clamp(m.specular_color_roughness.w * mr.y, 0.0, 1.0);
    let specular_color = m.specular_color_roughness.xyz * sample_material_slot(m, SLOT_SPECULAR_COLOR, uv).xyz;
    let specular = m.specular_factor * sample_material_slot(m, SLOT_SPECULAR, uv).w;
    let clearcoat = m.clearcoat * sample_material_slot(m, SLOT_CLEARCOAT, uv).x;
    let clearcoat_roughness = m.clearcoat_roughness * sample_material_slot(m, SLOT_CLEARCOAT_ROUGHNESS, uv).y;
    let sheen_color = m.sheen_color_roughness.xyz * sample_material_slot(m, SLOT_SHEEN_COLOR, uv).xyz;
    let sheen_roughness = m.sheen_color_roughness.w * sample_material_slot(m, SLOT_SHEEN_ROUGHNESS, uv).w;
    let transmission = m.transmission * sample_material_slot(m, SLOT_TRANSMISSION, uv).x;
    let g = GltfPbr(base, metallic, roughness, m.ior, specular, specular_color, clearcoat, clearcoat_roughness, sheen_color, sheen_roughness, transmission, m.thickness, m.attenuation.xyz, m.attenuation.w, 0u, vec3<f32>(0.0), true);
    let uv_e = hit_uvs_of(uv, m, SLOT_EMISSIVE);
    return metallic_roughness_material(g, m.model, textured_emission(m, uv_e, emission));
}
