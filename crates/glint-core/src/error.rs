//! Errors of scene loading and rendering: each says what was wrong and how
//! to fix it.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// A file a scene refers to (a mesh, a buffer) cannot be read.
    #[error(
        "cannot read {path}: {error} (check the path; relative paths resolve against the scene file)"
    )]
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
    /// The scene file itself cannot be read.
    #[error(
        "cannot read the scene file {path}: {error} (check the path, or give a built-in scene: mirrors, mirrors-meshes, two-spheres, cornell)"
    )]
    Open {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("{path}: {message}")]
    Toml { path: String, message: String },
    #[error("{path}: cannot load glTF: {message}")]
    Gltf { path: String, message: String },
    #[error("{path}: cannot load OBJ: {message}")]
    Obj { path: String, message: String },
    #[error("{path}: {message}")]
    Unsupported { path: String, message: String },
    #[error("material '{name}': {field} must be finite and non-negative")]
    InvalidMaterial { name: String, field: &'static str },
    #[error(
        "scene has no light: give some material a non-zero `emission` (or a glTF emissiveFactor)"
    )]
    NoLight,
    #[error(
        "scene has no camera, and no geometry to frame one on: add spheres, quads, boxes or meshes (and a [camera] table, or a perspective camera node in the glTF)"
    )]
    NoCamera,
    #[error("{0}")]
    Invalid(String),
    #[error(
        "unknown scene '{0}': give a built-in name (mirrors, mirrors-meshes, two-spheres, cornell) or a .toml/.gltf/.glb file"
    )]
    UnknownScene(String),
}
