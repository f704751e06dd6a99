//! The document: the scene being tweaked, where it came from, the material
//! selected, and where it and the image are saved (and recovered after a
//! lost device). No egui and no GPU here.

use std::path::{Path, PathBuf};

use glint_core::brdf::Material;
use glint_core::glam::Vec3;
use glint_core::io::{LoadOptions, load_scene, save_scene_text, tweaks_toml};
use glint_core::ray::{Hit, HitKind, Ray};
use glint_core::scene::{NO_UV, Scene, SceneChange};
use glint_core::texture::{MaterialTextures, NO_TEXTURE, Slot, interpolate_uv, sample_slot};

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

    /// Loads the scene at `spec` (a path or a built-in name), its glTF
    /// materials on `gltf_brdf`.
    pub fn load(spec: &str, gltf_brdf: glint_core::io::GltfBrdf) -> Result<Scene, String> {
        let opts = LoadOptions {
            gltf_brdf,
            ..LoadOptions::default()
        };
        load_scene(spec, &opts).map_err(|e| e.to_string())
    }

    /// Replaces the scene (a file was opened); the first material is selected.
    pub fn replace(&mut self, scene: Scene, name: String) {
        self.scene = scene;
        self.name = name;
        self.selected = 0;
    }

    /// The selected material's glTF factors and texture slots, when it is
    /// textured (or shown by its factors alone).
    pub fn textures(&self) -> Option<MaterialTextures> {
        self.scene.factor_textures(self.selected).copied()
    }

    /// Whether the selected material is shown by its factors alone.
    pub fn factors_alone(&self) -> bool {
        self.scene.shows_factors_alone(self.selected)
    }

    /// Sets the selected textured material's factors (they multiply its
    /// texels) and its emission (emissiveFactor × strength).
    pub fn set_factors(
        &mut self,
        mt: MaterialTextures,
        emission: Vec3,
    ) -> Result<SceneChange, String> {
        self.scene
            .set_material_textures(self.selected, mt, mt.factor_material(emission))
            .map_err(|e| e.to_string())
    }

    /// Shows the selected textured material by its factors alone, or
    /// gives it its textures back (with the factors as they are now).
    pub fn set_factors_only(&mut self, on: bool) -> Result<SceneChange, String> {
        self.scene
            .set_factors_alone(self.selected, on)
            .map_err(|e| e.to_string())
    }

    /// What a click on the image hit: the material, and on a textured
    /// triangle the UV, the parameters its texels give there and each
    /// texture's texel.
    pub fn pick(&self, ray: &Ray, hit: &Hit) -> String {
        let scene = &self.scene;
        let sp = scene.surface(ray, hit);
        let name = &scene.material_names()[sp.material as usize];
        let m = scene.shading_material(hit, sp.material);
        let mut s = format!("picked '{name}'");
        if let Some(ct) = m.model.as_cook_torrance() {
            s.push_str(&format!(
                ": Kd {:.3} Ks {:.3} alpha {:.4}",
                ct.kd, ct.ks, ct.alpha
            ));
        }
        if let Some(g) = m.model.as_gltf_pbr() {
            s.push_str(&format!(
                ": base {:.3} metallic {:.3} roughness {:.3} specular {:.3} × {:.3} ior {:.3}",
                g.base_color, g.metallic, g.roughness, g.specular, g.specular_color, g.ior
            ));
            if g.clearcoat > 0.0 {
                s.push_str(&format!(
                    " clear coat {:.3} (roughness {:.3})",
                    g.clearcoat, g.clearcoat_roughness
                ));
            }
            if g.sheen_color != Vec3::ZERO {
                s.push_str(&format!(
                    " sheen {:.3} (roughness {:.3})",
                    g.sheen_color, g.sheen_roughness
                ));
            }
        }
        if m.emission != Vec3::ZERO {
            s.push_str(&format!(" emission {:.3}", m.emission));
        }
        let HitKind::Triangle(i) = hit.kind else {
            return s;
        };
        let t = &scene.triangles().faces[i as usize];
        let Some(mt) = scene.material_textures().get(t.material as usize) else {
            return s;
        };
        if t.uvs == NO_UV {
            return s;
        }
        let uv = scene.triangle_uvs().triangle(t.uvs);
        let b0 = 1.0 - hit.b1 - hit.b2;
        for slot in Slot::ALL {
            let index = mt.slot(slot);
            if index == NO_TEXTURE {
                continue;
            }
            let at = interpolate_uv(&uv.rows[mt.row(slot)], b0, hit.b1, hit.b2);
            let texel = sample_slot(scene.textures(), index, at);
            s.push_str(&format!(
                "\n  {} texel {texel:.3} at uv {at:.3}",
                slot.label()
            ));
        }
        s
    }

    pub fn material(&self) -> Material {
        self.scene.materials()[self.selected]
    }

    /// Sets the selected material; a refused edit (invalid, or one that
    /// leaves the scene without light) keeps the old one and says why.
    pub fn set_material(&mut self, m: Material) -> Result<SceneChange, String> {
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

    /// Saves the tweak (`base` + every material, a textured one by its
    /// factors and whether its textures are off) to `path`, atomically.
    /// Never over the scene it names as its base: that would replace the
    /// asset with the tweak, or make a tweak its own base.
    pub fn save_tweaks(&self, path: &Path) -> Result<(), String> {
        let base = self.base_spec();
        if std::fs::canonicalize(path).is_ok_and(|p| p == Path::new(&base)) {
            return Err(format!(
                "{} is the scene this tweak is based on: saving over it would replace it; save the tweak under another name",
                path.display()
            ));
        }
        save_scene_text(path, &tweaks_toml(&base, &self.scene)).map_err(|e| e.to_string())
    }

    /// Where the tweak is saved when the device is lost: next to the scene
    /// path the user chose.
    pub fn recovery_path(&self) -> PathBuf {
        Path::new(&self.scene_path).with_file_name("glint-recovered.toml")
    }
}
