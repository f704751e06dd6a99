//! Scenes and meshes embedded in the binary, so that built-in scenes render
//! from any directory. The same files are under `assets/`.

/// The built-in scenes: (name, file name, contents).
pub const SCENES: [(&str, &str, &str); 4] = [
    (
        "mirrors",
        "mirrors.toml",
        include_str!("../../../assets/scenes/mirrors.toml"),
    ),
    (
        "mirrors-meshes",
        "mirrors-meshes.toml",
        include_str!("../../../assets/scenes/mirrors-meshes.toml"),
    ),
    (
        "two-spheres",
        "two-spheres.toml",
        include_str!("../../../assets/scenes/two-spheres.toml"),
    ),
    (
        "cornell",
        "cornell.gltf",
        include_str!("../../../assets/scenes/cornell.gltf"),
    ),
];

const FILES: [(&str, &[u8]); 2] = [
    (
        "meshes/bunny.obj",
        include_bytes!("../../../assets/meshes/bunny.obj"),
    ),
    (
        "meshes/teapot.obj",
        include_bytes!("../../../assets/meshes/teapot.obj"),
    ),
];

/// A built-in scene's file name and text.
pub fn scene(name: &str) -> Option<(&'static str, &'static str)> {
    SCENES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, f, t)| (*f, *t))
}

/// A file a built-in scene refers to, by its path relative to `assets/scenes/`.
pub fn file(rel: &str) -> Option<&'static [u8]> {
    let key = rel.trim_start_matches("../");
    FILES.iter().find(|(k, _)| *k == key).map(|(_, b)| *b)
}

pub fn names() -> Vec<&'static str> {
    SCENES.iter().map(|(n, _, _)| *n).collect()
}
