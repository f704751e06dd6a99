//! glTF 2.0 import (`gltf` crate), following the spec: node hierarchy
//! transforms (world = parent · T·R·S), normals by the inverse transpose,
//! windings flipped under a negative determinant, triangle primitives only,
//! perspective cameras, and metallic-roughness materials on glTF's own BRDF
//! (the `gltf-pbr` model: [`crate::brdf::gltf_pbr`]) with their
//! `KHR_materials_specular`, `KHR_materials_ior`, `KHR_materials_clearcoat`,
//! `KHR_materials_sheen`, `KHR_materials_transmission` and
//! `KHR_materials_volume` factors, or under `--gltf-brdf phong` mapped
//! onto the chapter's model (which has no coat, sheen or transmission):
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
//! texture, the volume's thickness texture, unknown extensions, alpha blending) is reported
//! once, by name, in the scene's warnings.

mod instancing;
mod lights;
mod material;
mod mesh;
mod nodes;
mod textures;
mod validate;

use glam::Mat4;

use crate::builder::{Builder, EnvironmentChoice, GltfBrdf, Instancing, LoadOptions, Source};
use crate::error::SceneError;
use crate::light::studio::studio_environment;
use crate::scene::Scene;
use nodes::{Append, append_document, choose_camera};
use validate::{check_accessors, check_asset_version, check_required_extensions};

/// Extensions whose meaning is implemented.
const SUPPORTED_EXTENSIONS: [&str; 12] = [
    "EXT_mesh_gpu_instancing",
    "KHR_materials_specular",
    "KHR_materials_ior",
    "KHR_materials_transmission",
    "KHR_materials_volume",
    "KHR_materials_clearcoat",
    "KHR_materials_sheen",
    "KHR_materials_unlit",
    "KHR_materials_emissive_strength",
    "KHR_lights_punctual",
    "KHR_texture_transform",
    "KHR_materials_pbrSpecularGlossiness",
];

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
    let mut b = Builder {
        triangle_capacity: opts.triangle_capacity.clone(),
        ..Builder::default()
    };
    let append = Append {
        xf: Mat4::IDENTITY,
        override_mat: None,
        scene: opts.scene,
        instancing: opts.instancing,
        brdf: opts.gltf_brdf,
    };
    let cameras = append_document(&doc, &buffers, source, path, &append, &mut b)?;
    let camera = choose_camera(cameras, opts.camera.as_deref(), path)?;
    b.environment = match (&opts.environment, source) {
        (EnvironmentChoice::Replace(e), _) => Some(e.clone()),
        (EnvironmentChoice::Own, Source::Dir(_)) => {
            let own = if b.has_emitter() {
                "its own lights and emitters add to it"
            } else {
                "it has no light of its own"
            };
            b.warnings.push(format!(
                "glTF asset without an environment: lit by glint's studio environment (a neutral grey gradient and four soft boxes), as glTF viewers light assets; {own} (--env none for the asset's own light alone, --env FILE|R,G,B for another)"
            ));
            Some(studio_environment())
        }
        (EnvironmentChoice::Own | EnvironmentChoice::None, _) => None,
    };
    b.finish(camera)
}

/// Appends a glTF file's triangles (transformed by `xf`) to a TOML scene,
/// with its own materials or `override_mat`; its cameras are ignored.
pub(in crate::io) fn append_gltf(
    bytes: &[u8],
    path: &str,
    source: &Source,
    xf: &Mat4,
    override_mat: Option<u32>,
    b: &mut Builder,
) -> Result<(), SceneError> {
    guarded(path, || {
        let (doc, buffers) = open(bytes, path, source)?;
        let append = Append {
            xf: *xf,
            override_mat,
            scene: None,
            instancing: Instancing::Auto,
            // A scene file keeps the chapter's model, its glTF meshes too.
            brdf: GltfBrdf::Phong,
        };
        append_document(&doc, &buffers, source, path, &append, b)?;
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
