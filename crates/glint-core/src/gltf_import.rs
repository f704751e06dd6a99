//! glTF 2.0 import (`gltf` crate), following the spec: node hierarchy
//! transforms (world = parent · T·R·S), normals by the inverse transpose,
//! windings flipped under a negative determinant, triangle primitives only,
//! perspective cameras, and metallic-roughness materials mapped onto the
//! chapter's model:
//!
//! - `Kd = baseColor · (1 − metallic)`
//! - `Ks = lerp(F0, baseColor, metallic)`, `F0 = 0.04 · specularFactor · specularColorFactor`
//!   (`KHR_materials_specular`; 0.04 without it)
//! - Beckmann `αb = roughness²`, Phong `alpha = 2/αb² − 2` (Walter et al.
//!   2007, §5.2), clamped to [0, `ALPHA_MAX`]
//! - emission = `emissiveFactor × KHR_materials_emissive_strength.emissiveStrength`
//!   (× `emissiveTexture`, which also weighs each triangle as a light)
//!
//! The textures multiply their factors per texel ([`crate::texture`]).
//! Every feature it ignores (occlusion textures, the specular-glossiness
//! texture, transmission, unknown extensions, alpha blending) is reported
//! once, by name, in the scene's warnings.

use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::brdf::Material;
use crate::builder::AUTO_CAMERA;
use crate::builder::{Builder, LoadOptions, Source};
use crate::camera::Camera;
use crate::error::SceneError;
use crate::geometry::TriangleUvs;
use crate::gltf_textures::TextureLoader;
use crate::light::PunctualLight;
use crate::scene::Scene;
use crate::texture::{MaterialTextures, NO_TEXTURE, TextureRef};
use crate::transform::MeshTransform;

/// Extensions whose meaning is implemented.
const SUPPORTED_EXTENSIONS: [&str; 5] = [
    "KHR_materials_specular",
    "KHR_materials_emissive_strength",
    "KHR_lights_punctual",
    "KHR_texture_transform",
    "KHR_materials_pbrSpecularGlossiness",
];

pub use crate::metallic_roughness::alpha_from_roughness;

fn gerr(path: &str, e: impl std::fmt::Display) -> SceneError {
    SceneError::Gltf {
        path: path.to_string(),
        message: e.to_string(),
    }
}

/// Runs a glTF import with its panics turned into errors: gltf-json 1.4.1
/// indexes out of bounds while validating a POSITION accessor index that
/// does not exist (found by `fuzz/`, kept in `tests/bad-inputs/fuzz/`), and
/// the crate's readers assume validated files. The default panic hook is
/// silenced meanwhile so that no panic text reaches the user; loading runs
/// before any render thread exists.
fn guarded<T>(path: &str, f: impl FnOnce() -> Result<T, SceneError>) -> Result<T, SceneError> {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    std::panic::set_hook(hook);
    result.unwrap_or_else(|_| {
        Err(gerr(
            path,
            "the glTF is invalid (an index refers to a missing accessor, buffer view or node); the Khronos glTF validator names it",
        ))
    })
}

/// A file that requires an extension glint cannot honour is refused with
/// the extension named and what to do (a *used* one is only reported).
fn check_required_extensions(g: &gltf::Gltf, path: &str) -> Result<(), SceneError> {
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
fn check_asset_version(g: &gltf::Gltf, path: &str) -> Result<(), SceneError> {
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
fn label(kind: &str, index: usize, name: Option<&str>) -> String {
    match name {
        Some(name) => format!("{kind} {index} ('{name}')"),
        None => format!("{kind} {index}"),
    }
}

/// The glTF 2.0 schema's ranges for a material's factors (and its
/// extensions'): each is refused with the field and the rule, as a
/// validator would, rather than rendered as a guess.
fn check_material_ranges(m: &gltf::Material, name: &str, path: &str) -> Result<(), SceneError> {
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
    for (field, values, ok, rule) in checks {
        if let Some(v) = values.iter().find(|v| !(v.is_finite() && ok(**v))) {
            return Err(gerr(
                path,
                format!("material '{name}': {field} has {v}, out of the schema's range: {rule}"),
            ));
        }
    }
    Ok(())
}

/// glTF 2.0's ranges for a perspective camera: yfov in (0, π),
/// aspectRatio > 0, znear > 0, zfar > znear.
fn check_perspective(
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
fn check_accessors(doc: &gltf::Document, path: &str) -> Result<(), SceneError> {
    use gltf::accessor::{DataType, Dimensions};
    // The spec's names of an accessor's type and componentType.
    let kind = |a: &gltf::Accessor| {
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
    };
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
    // An element range in a view: `count` elements of `elem` bytes,
    // `stride` apart, from `offset`.
    let fits = |what: String,
                view: &gltf::buffer::View,
                offset: usize,
                count: usize,
                elem: usize,
                component: usize| {
        let stride = view.stride().unwrap_or(elem);
        if stride < elem {
            return fail(format!(
                "{what}: its bufferView {} has byteStride {stride}, less than the {elem}-byte element",
                view.index()
            ));
        }
        if !offset.is_multiple_of(component) || !(view.offset() + offset).is_multiple_of(component)
        {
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
    };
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
                    kind(&a)
                ));
            }
        }
        let component = a.data_type().size();
        if let Some(view) = a.view() {
            fits(
                what.clone(),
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
            fits(
                format!("{what} sparse.indices"),
                &i.view(),
                i.offset(),
                sp.count(),
                isize,
                isize,
            )?;
            fits(
                format!("{what} sparse.values"),
                &v.view(),
                v.offset(),
                sp.count(),
                a.size(),
                component,
            )?;
        }
    }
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
                        kind(&a)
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
                        kind(&a)
                    ));
                }
            }
        }
    }
    Ok(())
}

fn open(
    bytes: &[u8],
    path: &str,
    source: &Source,
) -> Result<(gltf::Document, Vec<gltf::buffer::Data>), SceneError> {
    if path.to_ascii_lowercase().ends_with(".glb") && !bytes.starts_with(b"glTF") {
        let head: String = String::from_utf8_lossy(&bytes[..bytes.len().min(40)])
            .chars()
            .map(|c| if c.is_control() { ' ' } else { c })
            .collect();
        return Err(gerr(
            path,
            format!(
                "not binary glTF: a .glb starts with the magic 'glTF', this file starts with \"{}\" (a saved web page or a text .gltf? rename a JSON file to .gltf)",
                head.trim()
            ),
        ));
    }
    let g = match gltf::Gltf::from_slice(bytes) {
        Ok(g) => g,
        Err(e) => {
            // The validator refuses a required extension the crate lacks
            // as "Unsupported extension": name it and what to do instead
            // (parsing again without validation only on this error path).
            if let Ok(raw) = gltf::Gltf::from_slice_without_validation(bytes) {
                check_required_extensions(&raw, path)?;
            }
            return Err(gerr(path, e));
        }
    };
    // Required extensions the crate reads but glint does not honour.
    check_required_extensions(&g, path)?;
    check_asset_version(&g, path)?;
    let base = match source {
        Source::Dir(d) => Some(d.as_path()),
        Source::Builtin => None,
    };
    for b in g.document.buffers() {
        if let gltf::buffer::Source::Uri(uri) = b.source()
            && !uri.starts_with("data:")
        {
            let found = base.map(|d| d.join(uri).exists()).unwrap_or(false);
            if !found {
                let dir = base.map_or("(built-in)".to_string(), |d| d.display().to_string());
                return Err(gerr(
                    path,
                    format!(
                        "buffer {} refers to '{uri}', which is not in {dir}",
                        b.index()
                    ),
                ));
            }
        }
    }
    let buffers = gltf::import_buffers(&g.document, base, g.blob.clone()).map_err(|e| {
        gerr(
            path,
            format!("{e} (external buffers resolve against the .gltf file's folder)"),
        )
    })?;
    check_accessors(&g.document, path)?;
    Ok((g.document, buffers))
}

/// Loads a whole glTF scene (camera included).
pub fn load_gltf(
    bytes: &[u8],
    path: &str,
    source: &Source,
    opts: &LoadOptions,
) -> Result<Scene, SceneError> {
    guarded(path, || load_gltf_unguarded(bytes, path, source, opts))
}

fn load_gltf_unguarded(
    bytes: &[u8],
    path: &str,
    source: &Source,
    opts: &LoadOptions,
) -> Result<Scene, SceneError> {
    let (doc, buffers) = open(bytes, path, source)?;
    let mut b = Builder::default();
    let camera = append_document(
        &doc,
        &buffers,
        source,
        path,
        &Mat4::IDENTITY,
        None,
        &mut b,
        opts.camera.as_deref(),
        true,
        opts.scene,
    )?;
    b.environment = opts.environment.clone();
    b.finish(camera)
}

/// Appends a glTF file's triangles (transformed by `xf`) to a TOML scene,
/// with its own materials or `override_mat`; its cameras are ignored.
pub(crate) fn append_gltf(
    bytes: &[u8],
    path: &str,
    source: &Source,
    xf: &Mat4,
    override_mat: Option<u32>,
    b: &mut Builder,
) -> Result<(), SceneError> {
    guarded(path, || {
        let (doc, buffers) = open(bytes, path, source)?;
        append_document(
            &doc,
            &buffers,
            source,
            path,
            xf,
            override_mat,
            b,
            None,
            false,
            None,
        )?;
        Ok(())
    })
}

/// Names what the importer does not render, once per kind: skins and
/// animations (the rest pose is rendered), morph targets (the base shape),
/// and scenes other than the one loaded.
fn report_ignored(doc: &gltf::Document, scene: usize, path: &str, b: &mut Builder) {
    let count = |n: usize, what: &str, instead: &str| {
        (n > 0).then(|| format!("{path}: {n} {what} ignored: {instead}"))
    };
    let morphs = doc
        .meshes()
        .flat_map(|m| m.primitives())
        .filter(|p| p.morph_targets().next().is_some())
        .count();
    let scenes = doc.scenes().len();
    let notes = [
        count(doc.skins().len(), "skin(s)", "the meshes are rendered in their bind pose"),
        count(doc.animations().len(), "animation(s)", "the nodes are rendered at rest"),
        count(morphs, "primitive(s) with morph targets", "the base shapes are rendered"),
        (scenes > 1).then(|| {
            format!("{path}: the file has {scenes} scenes; scene {scene} is rendered and the others are ignored (--scene N picks another)")
        }),
    ];
    for n in notes.into_iter().flatten() {
        b.warn_once(n);
    }
}

#[allow(clippy::too_many_arguments)]
fn append_document(
    doc: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    source: &Source,
    path: &str,
    xf: &Mat4,
    override_mat: Option<u32>,
    b: &mut Builder,
    camera_name: Option<&str>,
    want_camera: bool,
    scene_index: Option<usize>,
) -> Result<Option<Camera>, SceneError> {
    for ext in doc.extensions_used() {
        if !SUPPORTED_EXTENSIONS.contains(&ext) {
            b.warn_once(format!(
                "{path}: extension {ext} is not supported and is ignored"
            ));
        }
    }
    let mut mat_ids = Vec::new();
    let base = match source {
        Source::Dir(d) => Some(d.as_path()),
        Source::Builtin => None,
    };
    let mut loader = TextureLoader::new(buffers, base, path);
    // Per glTF material: its slots' UV set and transform.
    let mut slot_refs: Vec<Option<[TextureRef; SLOTS]>> = Vec::new();
    if override_mat.is_none() {
        for (i, m) in doc.materials().enumerate() {
            let name = m
                .name()
                .map(str::to_string)
                .unwrap_or_else(|| format!("material{i}"));
            check_material_ranges(&m, &name, path)?;
            let (mat, ds, textures) = map_material(&m, &name, path, &mut loader, b);
            let id = b.add_material(name, mat, ds);
            b.material_textures[id as usize] = textures.map(|(t, _)| t);
            slot_refs.push(textures.map(|(_, r)| r));
            mat_ids.push(id);
        }
    }
    let mut default_mat = None;
    let scene = match scene_index {
        Some(i) => doc.scenes().nth(i).ok_or_else(|| {
            gerr(
                path,
                format!(
                    "--scene {i}: the file has {} scene(s), numbered from 0",
                    doc.scenes().len()
                ),
            )
        })?,
        None => doc
            .default_scene()
            .or_else(|| doc.scenes().next())
            .ok_or_else(|| gerr(path, "the file has no scene"))?,
    };
    report_ignored(doc, scene.index(), path, b);
    let mut cameras: Vec<(String, Camera)> = Vec::new();
    let mut stack: Vec<(gltf::Node, Mat4)> = scene.nodes().map(|n| (n, *xf)).collect();
    stack.reverse();
    // The spec requires the node hierarchy to be disjoint trees: a node met
    // twice is a cycle (or has two parents), which would never terminate.
    let mut visited = vec![false; doc.nodes().len()];
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut visited[node.index()], true) {
            return Err(gerr(
                path,
                format!(
                    "{} is reached twice: the node hierarchy has a cycle or a node with two parents",
                    label("node", node.index(), node.name())
                ),
            ));
        }
        // The schema's `rotation` is a unit quaternion: a longer one would
        // scale the node as it turns it (1e-3 allows exporters' rounding).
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
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if !world.is_finite() {
            return Err(gerr(
                path,
                format!(
                    "node '{}' has a non-finite transform",
                    node.name().unwrap_or("?")
                ),
            ));
        }
        if let Some(cam) = node.camera() {
            match cam.projection() {
                gltf::camera::Projection::Perspective(p) => {
                    let label = cam
                        .name()
                        .or(node.name())
                        .map_or_else(|| format!("#{}", cam.index()), String::from);
                    check_perspective(&p, &label, path)?;
                    let aspect = p.aspect_ratio().unwrap_or(1.0);
                    if let Some(c) = Camera::from_world_matrix(&world, p.yfov(), aspect) {
                        cameras.push((label, c));
                    }
                }
                gltf::camera::Projection::Orthographic(_) => {
                    b.warn_once(format!(
                        "{path}: orthographic camera '{}' is not supported and is ignored",
                        cam.name().unwrap_or("?")
                    ));
                }
            }
        }
        if let Some(mesh) = node.mesh() {
            let xf = MeshTransform::new(world);
            let mesh_label = label("mesh", mesh.index(), mesh.name());
            for (pi, prim) in mesh.primitives().enumerate() {
                if prim.mode() != gltf::mesh::Mode::Triangles {
                    return Err(SceneError::Unsupported {
                        path: path.to_string(),
                        message: format!(
                            "{mesh_label} primitive {pi} has mode {:?}: only triangles are supported",
                            prim.mode()
                        ),
                    });
                }
                let material = match override_mat {
                    Some(m) => m,
                    None => match prim.material().index() {
                        Some(i) => mat_ids[i],
                        None => *default_mat.get_or_insert_with(|| {
                            b.add_material(
                                "gltf-default".into(),
                                Material::cook_torrance(Vec3::ONE, Vec3::splat(0.04), 0.0),
                                false,
                            )
                        }),
                    },
                };
                let reader = prim.reader(|buf| buffers.get(buf.index()).map(|d| &d.0[..]));
                let positions: Vec<Vec3> = reader
                    .read_positions()
                    .ok_or_else(|| {
                        gerr(path, format!("{mesh_label} primitive {pi} has no POSITION"))
                    })?
                    .map(Vec3::from)
                    .collect();
                if let Some(bad) = positions.iter().position(|p| !p.is_finite()) {
                    return Err(gerr(
                        path,
                        format!("{mesh_label} primitive {pi}: position {bad} is not finite"),
                    ));
                }
                let normals: Option<Vec<Vec3>> =
                    reader.read_normals().map(|n| n.map(Vec3::from).collect());
                // Texture coordinates, both sets, for a textured material
                // (a missing TEXCOORD_1 repeats TEXCOORD_0).
                let refs = match (override_mat, prim.material().index()) {
                    (None, Some(i)) => slot_refs[i],
                    _ => None,
                };
                let uvs: Option<[Vec<[f32; 2]>; 2]> = if refs.is_some() {
                    let read = |set: u32| -> Option<Vec<[f32; 2]>> {
                        reader
                            .read_tex_coords(set)
                            .map(|t| t.into_f32().collect::<Vec<_>>())
                            .filter(|t| t.len() == positions.len())
                    };
                    match read(0) {
                        Some(s0) => {
                            let s1 = read(1).unwrap_or_else(|| s0.clone());
                            Some([s0, s1])
                        }
                        None => {
                            b.warn_once(format!(
                                "{path}: {mesh_label} primitive {pi} has a textured material but no TEXCOORD_0: its factors are used alone"
                            ));
                            None
                        }
                    }
                } else {
                    None
                };
                let indices: Vec<u32> = match reader.read_indices() {
                    Some(ix) => ix.into_u32().collect(),
                    None => (0..positions.len() as u32).collect(),
                };
                if let Some(&bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
                    return Err(gerr(
                        path,
                        format!(
                            "{mesh_label} primitive {pi}: index {bad} is beyond its {} vertices",
                            positions.len()
                        ),
                    ));
                }
                if !indices.len().is_multiple_of(3) {
                    return Err(gerr(
                        path,
                        format!(
                            "{mesh_label} primitive {pi}: index count {} is not a multiple of 3",
                            indices.len()
                        ),
                    ));
                }
                // A normal texture's tangents, per face corner: the
                // primitive's TANGENT, else MikkTSpace's (glTF 2.0 §3.7.2.1).
                let tangents: Option<Vec<Vec4>> = match (&uvs, refs) {
                    (Some(sets), Some(refs)) if refs[3].index != NO_TEXTURE => {
                        match (reader.read_tangents(), &normals) {
                            (Some(t), _) => {
                                let t: Vec<Vec4> = t.map(Vec4::from).collect();
                                (t.len() == positions.len())
                                    .then(|| indices.iter().map(|&i| t[i as usize]).collect())
                            }
                            (None, Some(n)) => Some(mikktspace_tangents(
                                &positions,
                                n,
                                &sets[(refs[3].tex_coord & 1) as usize],
                                &indices,
                            )),
                            (None, None) => {
                                b.warn_once(format!(
                                    "{path}: {mesh_label} primitive {pi} has a normalTexture but no NORMAL: the texture is ignored there (give the mesh normals)"
                                ));
                                None
                            }
                        }
                    }
                    _ => None,
                };
                for (fi, f) in indices.chunks_exact(3).enumerate() {
                    let p = [0, 1, 2].map(|k| xf.point(positions[f[k] as usize]));
                    let n = normals
                        .as_ref()
                        .map(|ns| [0, 1, 2].map(|k| xf.normal(ns[f[k] as usize])));
                    let wound = xf.wind(p, n);
                    match (&uvs, refs) {
                        (Some(sets), Some(refs)) => {
                            // Each slot's set, transformed at the vertices.
                            let slot = |r: &TextureRef| {
                                let s = &sets[(r.tex_coord & 1) as usize];
                                [0, 1, 2].map(|k| r.uv(Vec2::from(s[f[k] as usize])).to_array())
                            };
                            // A tangent turns with the mesh; a mirror flips
                            // the bitangent's handedness.
                            let handedness = if xf.flip { -1.0 } else { 1.0 };
                            let tangent = [0, 1, 2].map(|k| match &tangents {
                                Some(t) => {
                                    let t = t[fi * 3 + k];
                                    xf.vector(t.truncate())
                                        .normalize_or_zero()
                                        .extend(t.w * handedness)
                                        .to_array()
                                }
                                None => [0.0; 4],
                            });
                            let mut tuv = TriangleUvs {
                                base_color: slot(&refs[0]),
                                metallic_roughness: slot(&refs[1]),
                                emissive: slot(&refs[2]),
                                normal: slot(&refs[3]),
                                specular: slot(&refs[4]),
                                specular_color: slot(&refs[5]),
                                tangent,
                            };
                            // The winding flip of a mirroring transform swaps
                            // vertices 1 and 2; their UVs follow.
                            if xf.flip {
                                tuv.base_color.swap(1, 2);
                                tuv.metallic_roughness.swap(1, 2);
                                tuv.emissive.swap(1, 2);
                                tuv.normal.swap(1, 2);
                                tuv.specular.swap(1, 2);
                                tuv.specular_color.swap(1, 2);
                                tuv.tangent.swap(1, 2);
                            }
                            b.push_triangle_with_uvs(wound.0, wound.1, tuv, material);
                        }
                        _ => b.push_triangle(wound.0, wound.1, material),
                    }
                }
            }
        }
        if let Some(light) = node.light() {
            let l = punctual_light(&light, &world, path)?;
            if light.range().is_some() {
                b.warn_once(format!(
                    "{path}: a punctual light's `range` is ignored: glint's lights fall off as 1/d² to any distance"
                ));
            }
            b.punctual_lights.push(l);
        }
        let children: Vec<_> = node.children().map(|c| (c, world)).collect();
        stack.extend(children.into_iter().rev());
    }
    if !want_camera {
        return Ok(None);
    }
    match camera_name {
        // Framed from the bounds by `Builder::finish`.
        Some(AUTO_CAMERA) => Ok(None),
        Some(name) => {
            let names: Vec<String> = cameras.iter().map(|(n, _)| format!("'{n}'")).collect();
            cameras
                .into_iter()
                .find(|(n, _)| n == name)
                .map(|(_, c)| Some(c))
                .ok_or_else(|| {
                    let have = if names.is_empty() {
                        "it has none".to_string()
                    } else {
                        format!("it has {}", names.join(", "))
                    };
                    SceneError::Invalid(format!(
                        "{path}: no perspective camera named '{name}' ({have}; `--camera {AUTO_CAMERA}` frames the scene)"
                    ))
                })
        }
        None => Ok(cameras.into_iter().next().map(|(_, c)| c)),
    }
}

/// A `KHR_lights_punctual` light at its node: the position is the node's
/// origin, the direction its −Z axis; colour × intensity is candela (point,
/// spot) or lux (directional), glint's units as they are
/// ([`crate::light::punctual`]). The extension's ranges are checked here:
/// intensity ≥ 0, `0 ≤ innerConeAngle < outerConeAngle ≤ π/2`.
fn punctual_light(
    light: &gltf::khr_lights_punctual::Light,
    world: &Mat4,
    path: &str,
) -> Result<PunctualLight, SceneError> {
    use gltf::khr_lights_punctual::Kind;
    let name = light
        .name()
        .map_or_else(|| format!("#{}", light.index()), |n| format!("'{n}'"));
    let bad = |why: String| gerr(path, format!("KHR_lights_punctual light {name}: {why}"));
    let intensity = light.intensity();
    let colour = Vec3::from(light.color());
    if !(intensity >= 0.0 && intensity.is_finite()) {
        return Err(bad(format!("intensity {intensity} must be ≥ 0")));
    }
    if !(colour.is_finite() && colour.min_element() >= 0.0) {
        return Err(bad(format!("color {colour} must be non-negative")));
    }
    if let Some(r) = light.range().filter(|r| !(*r > 0.0)) {
        return Err(bad(format!("range {r} must be > 0")));
    }
    let position = world.transform_point3(Vec3::ZERO);
    let direction = world.transform_vector3(Vec3::NEG_Z).normalize_or_zero();
    let e = colour * intensity;
    let l = match light.kind() {
        Kind::Point => PunctualLight::point(position, e),
        Kind::Directional => PunctualLight::directional(direction, e),
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => {
            let half_pi = std::f32::consts::FRAC_PI_2;
            if !(0.0 <= inner_cone_angle
                && inner_cone_angle < outer_cone_angle
                && outer_cone_angle <= half_pi)
            {
                return Err(bad(format!(
                    "spot innerConeAngle {inner_cone_angle} and outerConeAngle {outer_cone_angle} need 0 ≤ inner < outer ≤ π/2"
                )));
            }
            PunctualLight::spot(position, direction, e, inner_cone_angle, outer_cone_angle)
        }
    };
    match l.invalid() {
        Some(why) => Err(bad(format!("at node transform: {why}"))),
        None => Ok(l),
    }
}

/// The texture slots a glTF material can fill, in [`TriangleUvs`] order:
/// base colour, metallic-roughness, emissive, normal, specular, specular
/// colour.
const SLOTS: usize = 6;

/// A glTF material as the chapter's parameters (the module's doc says
/// how), its texture slots ([`SLOTS`]) when it has them, and whether it is
/// double-sided.
/// `KHR_materials_pbrSpecularGlossiness` is the chapter's own
/// parameterisation: diffuse → Kd, specular → Ks, glossiness g → alpha as
/// roughness 1 − g; which is the metallic-roughness mapping at metallic 0
/// with base = diffuse and F0 = specular, so its diffuse texture fills the
/// base-colour slot (its specular-glossiness texture is not read).
fn map_material(
    m: &gltf::Material,
    name: &str,
    path: &str,
    loader: &mut TextureLoader,
    b: &mut Builder,
) -> (
    Material,
    bool,
    Option<(MaterialTextures, [TextureRef; SLOTS])>,
) {
    let pbr = m.pbr_metallic_roughness();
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
    if m.alpha_mode() != gltf::material::AlphaMode::Opaque {
        b.warn_once(format!(
            "{path}: material '{name}': alphaMode {:?} is ignored (treated as opaque)",
            m.alpha_mode()
        ));
    }
    let mut emission = Vec3::from(m.emissive_factor()) * m.emissive_strength().unwrap_or(1.0);
    let (mut slots, mut refs) = match m.pbr_specular_glossiness() {
        Some(sg) => {
            if sg.specular_glossiness_texture().is_some() {
                b.warn_once(format!(
                    "{path}: material '{name}': the specularGlossinessTexture is not read yet; its factors are used"
                ));
            }
            let diffuse = Vec3::from_slice(&sg.diffuse_factor()[..3]);
            let specular = Vec3::from(sg.specular_factor());
            let slots =
                MaterialTextures::factors(diffuse, 0.0, specular, 1.0 - sg.glossiness_factor());
            let mut refs = [TextureRef::none(); SLOTS];
            if let Some(t) = sg.diffuse_texture() {
                let what = format!("material '{name}' diffuseTexture");
                refs[0] = loader.slot(&t, true, &what, b).unwrap_or_default();
            }
            (slots, refs)
        }
        None => {
            let base = Vec3::from_slice(&pbr.base_color_factor()[..3]);
            let (spec_factor, spec_color) = match m.specular() {
                Some(s) => (s.specular_factor(), Vec3::from(s.specular_color_factor())),
                None => (1.0, Vec3::ONE),
            };
            let f0 = 0.04 * spec_factor * spec_color;
            let slots =
                MaterialTextures::factors(base, pbr.metallic_factor(), f0, pbr.roughness_factor());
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
            (slots, refs)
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
    (
        slots.factor_material(emission),
        m.double_sided(),
        slots.is_textured().then_some((slots, refs)),
    )
}

/// MikkTSpace tangents (`bevy_mikktspace`, byte-identical to Mikkelsen's
/// reference) of a primitive's triangles from its positions, normals and
/// the normal texture's UV set, per face corner; a corner the algorithm
/// leaves without one gets none (zero), where the normal texture is
/// then not applied.
fn mikktspace_tangents(
    positions: &[Vec3],
    normals: &[Vec3],
    uvs: &[[f32; 2]],
    indices: &[u32],
) -> Vec<Vec4> {
    struct Mesh<'a> {
        positions: &'a [Vec3],
        normals: &'a [Vec3],
        uvs: &'a [[f32; 2]],
        indices: &'a [u32],
        tangents: Vec<Vec4>,
    }
    impl bevy_mikktspace::Geometry for Mesh<'_> {
        fn num_faces(&self) -> usize {
            self.indices.len() / 3
        }
        fn num_vertices_of_face(&self, _face: usize) -> usize {
            3
        }
        fn position(&self, face: usize, vert: usize) -> [f32; 3] {
            self.positions[self.indices[face * 3 + vert] as usize].to_array()
        }
        fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
            self.normals[self.indices[face * 3 + vert] as usize].to_array()
        }
        fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
            // MikkTSpace's bitangent follows +v; glTF's v points down the
            // image while a normal texture's green points up it (glTF 2.0
            // §3.9.3), so v is flipped: a right-handed mapping gets w = +1
            // and B = cross(N, T) points up the image, as the Khronos sample
            // viewer's derivative tangents do.
            let [u, v] = self.uvs[self.indices[face * 3 + vert] as usize];
            [u, 1.0 - v]
        }
        fn set_tangent(
            &mut self,
            t: Option<bevy_mikktspace::TangentSpace>,
            face: usize,
            vert: usize,
        ) {
            self.tangents[face * 3 + vert] =
                t.map_or(Vec4::ZERO, |t| Vec4::from(t.tangent_encoded()));
        }
    }
    let mut mesh = Mesh {
        positions,
        normals,
        uvs,
        indices,
        tangents: vec![Vec4::ZERO; indices.len()],
    };
    // The crate's error type has no variants: generation cannot fail.
    let _ = bevy_mikktspace::generate_tangents(&mut mesh);
    mesh.tangents
}
