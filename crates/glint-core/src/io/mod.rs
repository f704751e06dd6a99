//! Loading and saving scenes: glint's own TOML format ([`toml_scene`]),
//! glTF 2.0 ([`gltf_scene`]) and OBJ (`obj`), and [`load_scene`], which
//! turns a built-in name or a file into a [`Scene`] by its extension.

pub mod gltf_scene;
mod obj;
pub mod toml_scene;

use std::path::Path;

pub use crate::builder::{
    EnvironmentChoice, GltfBrdf, Instancing, LoadOptions, Source, TriangleCapacity,
};
use crate::error::SceneError;
use crate::scene::Scene;
pub use gltf_scene::load_gltf;
use obj::load_obj_scene;
use toml_scene::build_scene;
pub use toml_scene::{
    CameraDesc, EnvironmentDesc, FactorsDesc, MaterialDesc, SceneFile, save_scene_text,
    scene_from_toml, tweaks_toml,
};

/// How deep `base` scenes may nest (a cycle of files ends here).
pub const MAX_BASE_DEPTH: u32 = 8;

/// Loads a built-in scene by name, or a `.toml`, `.gltf` or `.glb` file.
pub fn load_scene(spec: &str, opts: &LoadOptions) -> Result<Scene, SceneError> {
    let mut scene = load_scene_nested(spec, opts, 0)?;
    // Once the scene is complete: the pilot renders it.
    if scene.environment_share() == crate::light::EnvironmentShare::Auto {
        scene.measure_environment_share();
    }
    Ok(scene)
}

/// `--camera` on a scene of glint's own format: `auto` frames its bounds;
/// a name is an error, since only glTF files have named cameras.
fn with_camera_option(
    mut scene: Scene,
    opts: &LoadOptions,
    spec: &str,
) -> Result<Scene, SceneError> {
    match opts.camera.as_deref() {
        None => Ok(scene),
        Some(crate::builder::AUTO_CAMERA) => {
            let framed = scene
                .bounding_sphere()
                .and_then(|(c, r)| crate::builder::framing_camera(c, r));
            scene.set_camera(framed.ok_or_else(|| {
                SceneError::Invalid(format!("{spec}: --camera auto: nothing to frame"))
            })?);
            Ok(scene)
        }
        Some(name) => Err(SceneError::Invalid(format!(
            "{spec}: --camera {name}: only glTF files have named cameras; this scene's camera is its [camera] table (`--camera auto` frames the scene instead)"
        ))),
    }
}

fn load_scene_nested(spec: &str, opts: &LoadOptions, depth: u32) -> Result<Scene, SceneError> {
    if let Some((name, text)) = crate::builtin::scene(spec) {
        return if name.ends_with(".gltf") {
            crate::io::gltf_scene::load_gltf(
                text.as_bytes(),
                &format!("built-in {spec}"),
                &Source::Builtin,
                opts,
            )
        } else {
            let file = SceneFile::parse(text, &format!("built-in {spec}"))?;
            let scene = build_scene(
                &file,
                &Source::Builtin,
                &format!("built-in {spec}"),
                depth,
                &opts.environment,
            )?;
            with_camera_option(scene, opts, spec)
        };
    }
    let path = Path::new(spec);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    match ext.as_deref() {
        Some("toml") => {
            let text = std::fs::read_to_string(path).map_err(|error| SceneError::Open {
                path: path.into(),
                error,
            })?;
            let file = SceneFile::parse(&text, spec)?;
            let scene = build_scene(&file, &Source::Dir(dir), spec, depth, &opts.environment)?;
            with_camera_option(scene, opts, spec)
        }
        Some("gltf") | Some("glb") => {
            let bytes = std::fs::read(path).map_err(|error| SceneError::Open {
                path: path.into(),
                error,
            })?;
            crate::io::gltf_scene::load_gltf(&bytes, spec, &Source::Dir(dir), opts)
        }
        Some("obj") => load_obj_scene(path, opts),
        _ if !path.exists() => Err(SceneError::UnknownScene(spec.to_string())),
        _ => Err(SceneError::Unsupported {
            path: spec.to_string(),
            message: "unknown scene format: use .toml, .gltf, .glb or .obj".into(),
        }),
    }
}
