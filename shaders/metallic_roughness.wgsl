// Mirror of glint-core::metallic_roughness: glTF 2.0's metallic-roughness
// material (its factors times its texels at a hit) as the chapter's
// Cook-Torrance model. See metallic_roughness.rs for the formulas.

fn alpha_from_roughness(r: f32) -> f32 {
    let ab = clamp(r, 0.0, 1.0) * clamp(r, 0.0, 1.0);
    let ab2 = ab * ab;
    if (ab2 <= 2.0 / (ALPHA_MAX + 2.0)) {
        return ALPHA_MAX;
    }
    return clamp(2.0 / ab2 - 2.0, 0.0, ALPHA_MAX);
}

// textured_material: the factors times the texels, as Kd, Ks, alpha.
fn textured_material(m: MaterialTextures, uv: SlotUvs, emission: vec3<f32>) -> Material {
    let base = m.base_metallic.xyz * sample_slot(m.base_color, uv.base_color).xyz;
    let mr = sample_slot(m.metallic_roughness, uv.metallic_roughness);
    let metallic = clamp(m.base_metallic.w * mr.z, 0.0, 1.0);
    let roughness = clamp(m.f0_roughness.w * mr.y, 0.0, 1.0);
    let f0 = m.f0_roughness.xyz * sample_slot(m.specular_color, uv.specular_color).xyz
        * sample_slot(m.specular, uv.specular).w;
    let kd = base * (1.0 - metallic);
    let ks = f0 + (base - f0) * metallic;
    return cook_torrance_material(kd, ks, alpha_from_roughness(roughness), textured_emission(m, uv.emissive, emission));
}
