// Mirror of glint-core::brdf::flags: predicates on a set of lobe flags
// (the BSDF_* bits of common.wgsl). `BsdfFlags::is_x(self)` is
// `bsdf_flags_is_x(f)` here.

fn bsdf_flags_is_reflective(f: u32) -> bool {
    return (f & BSDF_REFLECTION) != 0u;
}

fn bsdf_flags_is_transmissive(f: u32) -> bool {
    return (f & BSDF_TRANSMISSION) != 0u;
}

fn bsdf_flags_is_specular(f: u32) -> bool {
    return (f & BSDF_SPECULAR) != 0u;
}

fn bsdf_flags_is_non_specular(f: u32) -> bool {
    return (f & (BSDF_DIFFUSE | BSDF_GLOSSY)) != 0u;
}

fn bsdf_flags_as_specular(f: u32) -> u32 {
    return (f & ~(BSDF_DIFFUSE | BSDF_GLOSSY)) | BSDF_SPECULAR;
}

fn bsdf_flags_reflection(diffuse: bool, glossy: bool, near_mirror: bool) -> u32 {
    if (!diffuse && near_mirror) {
        return select(0u, BSDF_SPECULAR | BSDF_REFLECTION, glossy);
    }
    var flags = 0u;
    if (diffuse) {
        flags = flags | (BSDF_DIFFUSE | BSDF_REFLECTION);
    }
    if (glossy) {
        flags = flags | (BSDF_GLOSSY | BSDF_REFLECTION);
    }
    return flags;
}

fn bsdf_flags_scatters_to(f: u32, cos_ng: f32) -> bool {
    return (cos_ng > 0.0 && bsdf_flags_is_reflective(f)) || (cos_ng < 0.0 && bsdf_flags_is_transmissive(f));
}
