//! The document: the scene being tweaked, where it came from, the material
//! selected, and where it and the image are saved (and recovered after a
//! lost device). No egui and no GPU here.

use std::path::{Path, PathBuf};

use glint_core::brdf::Material;
use glint_core::file::{LoadOptions, load_scene, save_scene_text, tweaks_toml};
use glint_core::scene::Scene;

pub struct Document {
    pub scene: Scene,
    /// What the scene was loaded from: a built-in name or a path.
    pub name: String,
    /// The material the panel edits.
    pub selected: usize,
    pub image_path: String,
    pub scene_path: String,
}

impl Document {
    /// A document over `scene`, with its `metal` material (or the first)
    /// selected.
    pub fn new(scene: Scene, name: String) -> Self {
        let selected = scene.material_index("metal").unwrap_or(0);
        Self {
            scene,
            name,
            selected,
            image_path: "glint.exr".into(),
            scene_path: "glint-tweak.toml".into(),
        }
    }

    /// Loads the scene at `spec` (a path or a built-in name).
    pub fn load(spec: &str) -> Result<Scene, String> {
        load_scene(spec, &LoadOptions::default()).map_err(|e| e.to_string())
    }

    /// Replaces the scene (a file was opened); the first material is selected.
    pub fn replace(&mut self, scene: Scene, name: String) {
        self.scene = scene;
        self.name = name;
        self.selected = 0;
    }

    /// Whether the selected material is the environment's radiance.
    pub fn selected_is_environment(&self) -> bool {
        self.scene
            .environment
            .is_some_and(|e| e.material as usize == self.selected)
    }

    pub fn material(&self) -> Material {
        self.scene.materials[self.selected]
    }

    /// Sets the selected material; a refused edit (invalid, or one that
    /// leaves the scene without light) keeps the old one and says why.
    pub fn set_material(&mut self, m: Material) -> Result<(), String> {
        self.scene
            .set_material(self.selected, m)
            .map_err(|e| e.to_string())
    }

    /// What a saved tweak names as its base: a built-in name as it is, a
    /// file by its absolute path (the saved file may live elsewhere).
    pub fn base_spec(&self) -> String {
        if glint_core::builtin::scene(&self.name).is_some() {
            return self.name.clone();
        }
        std::fs::canonicalize(&self.name)
            .map(|p| p.to_string_lossy().into_owned())
            .unwrap_or_else(|_| self.name.clone())
    }

    /// Saves the tweak (`base` + every material) to `path`, atomically.
    pub fn save_tweaks(&self, path: &Path) -> Result<(), String> {
        save_scene_text(path, &tweaks_toml(&self.base_spec(), &self.scene))
            .map_err(|e| e.to_string())
    }

    /// Where the tweak is saved when the device is lost: next to the scene
    /// path the user chose.
    pub fn recovery_path(&self) -> PathBuf {
        Path::new(&self.scene_path).with_file_name("glint-recovered.toml")
    }
}
