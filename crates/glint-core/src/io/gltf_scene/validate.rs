//! The spec's rules glint checks before it reads a file: required
//! extensions, the asset version, material ranges, cameras and accessor
//! types, each refused with what was wrong and where.

use super::material::{COAT, LayerFactors, SHEEN, layer_factors};
use super::{SUPPORTED_EXTENSIONS, gerr};
use crate::error::SceneError;

/// A file that requires an extension glint cannot honour is refused with
/// the extension named and what to do (a *used* one is only reported).
pub(super) fn check_required_extensions(g: &gltf::Gltf, path: &str) -> Result<(), SceneError> {
    for ext in g.document.extensions_required() {
        if SUPPORTED_EXTENSIONS.contains(&ext) {
            continue;
        }
        let what = match ext {
            "KHR_texture_basisu" | "EXT_texture_webp" => "glint reads PNG and JPEG textures only",
            "KHR_draco_mesh_compression" | "EXT_meshopt_compression" => {
                "glint does not decompress meshes"
            }
            _ => "glint does not implement it",
        };
        return Err(gerr(
            path,
            format!(
                "the file requires extension {ext}, and {what}: re-export the asset without it (e.g. with gltf-transform or Blender)"
            ),
        ));
    }
    Ok(())
}

/// glTF 2.0's `asset.version` and `minVersion` are "major.minor"; this
/// loader reads 2.0 (and later 2.x files written for 2.0, as the spec asks).
pub(super) fn check_asset_version(g: &gltf::Gltf, path: &str) -> Result<(), SceneError> {
    let asset = &g.document.as_json().asset;
    let parse = |v: &str| -> Option<(u32, u32)> {
        let (a, b) = v.split_once('.')?;
        Some((a.parse().ok()?, b.parse().ok()?))
    };
    let version = parse(&asset.version).ok_or_else(|| {
        gerr(
            path,
            format!("asset.version '{}' is not \"major.minor\"", asset.version),
        )
    })?;
    if version.0 != 2 {
        return Err(gerr(
            path,
            format!(
                "asset.version {} is not glTF 2: this loader reads glTF 2.0",
                asset.version
            ),
        ));
    }
    if let Some(min) = &asset.min_version {
        match parse(min) {
            Some(m) if m <= (2, 0) => {}
            _ => {
                return Err(gerr(
                    path,
                    format!("asset.minVersion {min} is newer than the glTF 2.0 this loader reads"),
                ));
            }
        }
    }
    Ok(())
}

/// A factor's field, its values, the schema's rule for each and the rule
/// in words.
type RangeCheck<'a> = (&'a str, Vec<f32>, fn(f32) -> bool, &'a str);

/// How an error names a node or mesh: "mesh 2 ('Body')", or "mesh 2"
/// when it has no name.
pub(super) fn label(kind: &str, index: usize, name: Option<&str>) -> String {
    match name {
        Some(name) => format!("{kind} {index} ('{name}')"),
        None => format!("{kind} {index}"),
    }
}

/// The glTF 2.0 schema's ranges for a material's factors (and its
/// extensions'): each is refused with the field and the rule, as a
/// validator would, rather than rendered as a guess. Gives the clear
/// coat's and sheen's factors it read and checked.
pub(super) fn check_material_ranges<'a>(
    m: &'a gltf::Material,
    name: &str,
    path: &str,
) -> Result<LayerFactors<'a>, SceneError> {
    let unit = |v: f32| (0.0..=1.0).contains(&v);
    let pbr = m.pbr_metallic_roughness();
    let mut checks: Vec<RangeCheck> = vec![
        (
            "pbrMetallicRoughness.baseColorFactor",
            pbr.base_color_factor().to_vec(),
            unit,
            "each component in [0, 1]",
        ),
        (
            "pbrMetallicRoughness.metallicFactor",
            vec![pbr.metallic_factor()],
            unit,
            "in [0, 1]",
        ),
        (
            "pbrMetallicRoughness.roughnessFactor",
            vec![pbr.roughness_factor()],
            unit,
            "in [0, 1]",
        ),
        (
            "emissiveFactor",
            m.emissive_factor().to_vec(),
            unit,
            "each component in [0, 1]",
        ),
    ];
    if let Some(c) = m.alpha_cutoff() {
        checks.push(("alphaCutoff", vec![c], |v| v >= 0.0, "≥ 0"));
    }
    if let Some(s) = m.emissive_strength() {
        checks.push((
            "KHR_materials_emissive_strength.emissiveStrength",
            vec![s],
            |v| v >= 0.0,
            "≥ 0",
        ));
    }
    if let Some(s) = m.specular() {
        checks.push((
            "KHR_materials_specular.specularFactor",
            vec![s.specular_factor()],
            unit,
            "in [0, 1]",
        ));
        checks.push((
            "KHR_materials_specular.specularColorFactor",
            s.specular_color_factor().to_vec(),
            |v| v >= 0.0,
            "each component ≥ 0",
        ));
    }
    if let Some(ior) = m.ior() {
        checks.push((
            "KHR_materials_ior.ior",
            vec![ior],
            |v| v == 0.0 || v >= 1.0,
            "0 or at least 1",
        ));
    }
    if let Some(t) = m.transmission() {
        checks.push((
            "KHR_materials_transmission.transmissionFactor",
            vec![t.transmission_factor()],
            unit,
            "in [0, 1]",
        ));
    }
    if let Some(v) = m.volume() {
        checks.push((
            "KHR_materials_volume.thicknessFactor",
            vec![v.thickness_factor()],
            |v| v >= 0.0,
            "≥ 0",
        ));
        // Absent, it is +∞ (no absorption), which the checks' finiteness
        // test would refuse.
        if v.attenuation_distance() != f32::INFINITY {
            checks.push((
                "KHR_materials_volume.attenuationDistance",
                vec![v.attenuation_distance()],
                |v| v > 0.0,
                "> 0 (absent for no absorption)",
            ));
        }
        checks.push((
            "KHR_materials_volume.attenuationColor",
            v.attenuation_color().to_vec(),
            unit,
            "each component in [0, 1]",
        ));
    }
    if let Some(sg) = m.pbr_specular_glossiness() {
        checks.push((
            "KHR_materials_pbrSpecularGlossiness.diffuseFactor",
            sg.diffuse_factor().to_vec(),
            unit,
            "each component in [0, 1]",
        ));
        checks.push((
            "KHR_materials_pbrSpecularGlossiness.specularFactor",
            sg.specular_factor().to_vec(),
            unit,
            "each component in [0, 1]",
        ));
        checks.push((
            "KHR_materials_pbrSpecularGlossiness.glossinessFactor",
            vec![sg.glossiness_factor()],
            unit,
            "in [0, 1]",
        ));
    }
    let layers = layer_factors(m).map_err(|e| gerr(path, format!("material '{name}': {e}")))?;
    if m.extension_value(COAT).is_some() {
        checks.push((
            "KHR_materials_clearcoat.clearcoatFactor",
            vec![layers.clearcoat],
            unit,
            "in [0, 1]",
        ));
        checks.push((
            "KHR_materials_clearcoat.clearcoatRoughnessFactor",
            vec![layers.clearcoat_roughness],
            unit,
            "in [0, 1]",
        ));
    }
    if m.extension_value(SHEEN).is_some() {
        checks.push((
            "KHR_materials_sheen.sheenColorFactor",
            layers.sheen_color.to_array().to_vec(),
            unit,
            "each component in [0, 1]",
        ));
        checks.push((
            "KHR_materials_sheen.sheenRoughnessFactor",
            vec![layers.sheen_roughness],
            unit,
            "in [0, 1]",
        ));
    }
    for (field, values, ok, rule) in checks {
        if let Some(v) = values.iter().find(|v| !(v.is_finite() && ok(**v))) {
            return Err(gerr(
                path,
                format!("material '{name}': {field} has {v}, out of the schema's range: {rule}"),
            ));
        }
    }
    Ok(layers)
}

/// glTF 2.0's ranges for a perspective camera: yfov in (0, π),
/// aspectRatio > 0, znear > 0, zfar > znear.
pub(super) fn check_perspective(
    p: &gltf::camera::Perspective,
    name: &str,
    path: &str,
) -> Result<(), SceneError> {
    let bad = |field: &str, v: f32, rule: &str| {
        Err(gerr(
            path,
            format!("camera '{name}': {field} = {v} is out of range: {rule}"),
        ))
    };
    if !(p.yfov() > 0.0 && p.yfov() < std::f32::consts::PI) {
        return bad("yfov", p.yfov(), "it must be in (0, π) radians");
    }
    if let Some(a) = p.aspect_ratio().filter(|a| !(*a > 0.0 && a.is_finite())) {
        return bad("aspectRatio", a, "it must be > 0");
    }
    if !(p.znear() > 0.0 && p.znear().is_finite()) {
        return bad("znear", p.znear(), "it must be > 0");
    }
    if let Some(f) = p.zfar().filter(|f| !(*f > p.znear())) {
        return bad("zfar", f, "it must be greater than znear");
    }
    Ok(())
}

/// The glTF 2.0 spec's rules for buffer views and accessors that the gltf
/// crate's validation leaves to its readers (which index out of bounds on
/// a file that breaks them): every view inside its buffer, every accessor
/// (and sparse substitution) inside its view and aligned to its component
/// size, `count` ≥ 1, `min`/`max` with one value per component; and the
/// types the spec allows for the attributes glint reads (§3.7.2.1) and for
/// indices. Each is refused with the field and the rule.
pub(super) fn check_accessors(doc: &gltf::Document, path: &str) -> Result<(), SceneError> {
    check_views(doc, path)?;
    check_accessor_ranges(doc, path)?;
    check_attribute_types(doc, path)
}

/// The spec's names of an accessor's type and componentType.
fn accessor_kind(a: &gltf::Accessor) -> String {
    use gltf::accessor::{DataType, Dimensions};
    let dims = match a.dimensions() {
        Dimensions::Scalar => "SCALAR",
        Dimensions::Vec2 => "VEC2",
        Dimensions::Vec3 => "VEC3",
        Dimensions::Vec4 => "VEC4",
        Dimensions::Mat2 => "MAT2",
        Dimensions::Mat3 => "MAT3",
        Dimensions::Mat4 => "MAT4",
    };
    let component = match a.data_type() {
        DataType::I8 => "BYTE",
        DataType::U8 => "UNSIGNED_BYTE",
        DataType::I16 => "SHORT",
        DataType::U16 => "UNSIGNED_SHORT",
        DataType::U32 => "UNSIGNED_INT",
        DataType::F32 => "FLOAT",
    };
    let normalized = if a.normalized() { " normalized" } else { "" };
    format!("{dims} of{normalized} {component}")
}

/// Every buffer view non-empty, inside its buffer, with a stride that is a
/// multiple of 4.
fn check_views(doc: &gltf::Document, path: &str) -> Result<(), SceneError> {
    let fail = |m: String| Err(gerr(path, m));
    for v in doc.views() {
        let (buffer, end) = (v.buffer(), v.offset() as u64 + v.length() as u64);
        if v.length() == 0 {
            return fail(format!(
                "bufferView {}: byteLength is 0; the schema requires ≥ 1",
                v.index()
            ));
        }
        if end > buffer.length() as u64 {
            return fail(format!(
                "bufferView {}: byteOffset {} + byteLength {} = {end} overruns buffer {} ({} bytes): the view must lie inside its buffer",
                v.index(),
                v.offset(),
                v.length(),
                buffer.index(),
                buffer.length()
            ));
        }
        if let Some(stride) = v.stride().filter(|s| !s.is_multiple_of(4)) {
            return fail(format!(
                "bufferView {}: byteStride {stride} is not a multiple of 4, as the spec requires",
                v.index()
            ));
        }
    }
    Ok(())
}

/// An element range in a view: `count` elements of `elem` bytes, `stride`
/// apart, from `offset`, each aligned to its `component` size.
fn check_fits(
    path: &str,
    what: &str,
    view: &gltf::buffer::View,
    offset: usize,
    count: usize,
    elem: usize,
    component: usize,
) -> Result<(), SceneError> {
    let fail = |m: String| Err(gerr(path, m));
    let stride = view.stride().unwrap_or(elem);
    if stride < elem {
        return fail(format!(
            "{what}: its bufferView {} has byteStride {stride}, less than the {elem}-byte element",
            view.index()
        ));
    }
    if !offset.is_multiple_of(component) || !(view.offset() + offset).is_multiple_of(component) {
        return fail(format!(
            "{what}: byte offset {offset} (+ bufferView {}'s {}) is not a multiple of its {component}-byte component, as the spec requires",
            view.index(),
            view.offset()
        ));
    }
    let need = offset as u64 + (count as u64 - 1) * stride as u64 + elem as u64;
    if need > view.length() as u64 {
        return fail(format!(
            "{what}: {count} element(s) of {elem} bytes, {stride} apart from byteOffset {offset}, need {need} bytes, but bufferView {} has {}: the file is truncated or its count is wrong",
            view.index(),
            view.length()
        ));
    }
    Ok(())
}

/// Every accessor (and sparse substitution) with `count` ≥ 1, `min`/`max`
/// of one value per component, and inside its view.
fn check_accessor_ranges(doc: &gltf::Document, path: &str) -> Result<(), SceneError> {
    let fail = |m: String| Err(gerr(path, m));
    for a in doc.accessors() {
        let what = format!("accessor {}", a.index());
        if a.count() == 0 {
            return fail(format!("{what}: count is 0; the schema requires ≥ 1"));
        }
        let components = a.dimensions().multiplicity();
        for (field, value) in [("min", a.min()), ("max", a.max())] {
            let n = value.as_ref().map(|v| v.as_array().map_or(0, |x| x.len()));
            if n.is_some_and(|n| n != components) {
                return fail(format!(
                    "{what}: {field} has {} value(s), but its type ({}) has {components} component(s)",
                    n.unwrap_or(0),
                    accessor_kind(&a)
                ));
            }
        }
        let component = a.data_type().size();
        if let Some(view) = a.view() {
            check_fits(
                path,
                &what,
                &view,
                a.offset(),
                a.count(),
                a.size(),
                component,
            )?;
        }
        if let Some(sp) = a.sparse() {
            if sp.count() == 0 {
                return fail(format!(
                    "{what}: sparse.count is 0; the schema requires ≥ 1"
                ));
            }
            if sp.count() > a.count() {
                return fail(format!(
                    "{what}: sparse.count {} exceeds its count {}",
                    sp.count(),
                    a.count()
                ));
            }
            let (i, v) = (sp.indices(), sp.values());
            let isize = i.index_type().size();
            check_fits(
                path,
                &format!("{what} sparse.indices"),
                &i.view(),
                i.offset(),
                sp.count(),
                isize,
                isize,
            )?;
            check_fits(
                path,
                &format!("{what} sparse.values"),
                &v.view(),
                v.offset(),
                sp.count(),
                a.size(),
                component,
            )?;
        }
    }
    Ok(())
}

/// The types the spec allows for the attributes glint reads (§3.7.2.1)
/// and for indices.
fn check_attribute_types(doc: &gltf::Document, path: &str) -> Result<(), SceneError> {
    use gltf::accessor::{DataType, Dimensions};
    let fail = |m: String| Err(gerr(path, m));
    for mesh in doc.meshes() {
        let name = mesh
            .name()
            .map_or_else(|| format!("#{}", mesh.index()), |n| format!("'{n}'"));
        for prim in mesh.primitives() {
            let at = format!("mesh {name} primitive {}", prim.index());
            for (semantic, a) in prim.attributes() {
                let dims = a.dimensions();
                let float = a.data_type() == DataType::F32;
                let ok = match &semantic {
                    gltf::Semantic::Positions | gltf::Semantic::Normals => {
                        dims == Dimensions::Vec3 && float
                    }
                    gltf::Semantic::Tangents => dims == Dimensions::Vec4 && float,
                    gltf::Semantic::TexCoords(_) => {
                        dims == Dimensions::Vec2
                            && (float
                                || (a.normalized()
                                    && matches!(a.data_type(), DataType::U8 | DataType::U16)))
                    }
                    _ => true,
                };
                if !ok {
                    return fail(format!(
                        "{at}: attribute {} accessor {} is {}, which the spec does not allow for it (POSITION and NORMAL: VEC3 of FLOAT; TANGENT: VEC4 of FLOAT; TEXCOORD_n: VEC2 of FLOAT, or of normalized UNSIGNED_BYTE or UNSIGNED_SHORT)",
                        semantic.to_string(),
                        a.index(),
                        accessor_kind(&a)
                    ));
                }
            }
            if let Some(a) = prim.indices() {
                let unsigned =
                    matches!(a.data_type(), DataType::U8 | DataType::U16 | DataType::U32);
                if a.dimensions() != Dimensions::Scalar || !unsigned {
                    return fail(format!(
                        "{at}: indices accessor {} is {}; the spec requires SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
                        a.index(),
                        accessor_kind(&a)
                    ));
                }
            }
        }
    }
    Ok(())
}

/// The schema's `rotation` is a unit quaternion: a longer one would scale
/// the node as it turns it (1e-3 allows exporters' rounding).
pub(super) fn check_node_rotation(node: &gltf::Node, path: &str) -> Result<(), SceneError> {
    if let gltf::scene::Transform::Decomposed { rotation, .. } = node.transform() {
        let len = rotation.iter().map(|c| c * c).sum::<f32>().sqrt();
        if !((len - 1.0).abs() <= 1e-3) {
            return Err(gerr(
                path,
                format!(
                    "{}: rotation {rotation:?} has length {len}: the schema requires a unit quaternion",
                    label("node", node.index(), node.name())
                ),
            ));
        }
    }
    Ok(())
}
