//! glint's own scene format (TOML), human-editable and round-tripping
//! (load → save gives the same file model): its schema ([`schema`]), its
//! error messages, the scene it builds, and the tweak the inspector saves.
//!
//! ```toml
//! [camera]
//! position = [0.0, 0.2, 3.4]
//! look_at = [0.0, -0.1, 0.0]
//! yfov_deg = 40.0
//! # ortho_half_height = 1.5   # an orthographic camera: parallel rays
//!
//! [environment]      # optional: radiance from every direction rays leave by
//! radiance = [0.2, 0.25, 0.3]
//! strength = 1.0
//!
//! [materials.white]
//! kd = [0.7, 0.7, 0.7]
//!
//! [materials.light]
//! emission = [12.0, 12.0, 12.0]
//!
//! [[quads]]          # parallelogram corner, corner+u, corner+u+v, corner+v; front = u × v
//! corner = [-0.3, 0.99, -0.3]
//! u = [0.6, 0.0, 0.0]
//! v = [0.0, 0.0, 0.6]
//! material = "light"
//!
//! [[spheres]]
//! center = [0.0, 0.0, 0.0]
//! radius = 0.3
//! material = "white"
//!
//! [[lights]]          # point, spot or directional (glTF's KHR_lights_punctual)
//! type = "spot"
//! position = [0.0, 0.9, 0.0]
//! direction = [0.0, -1.0, 0.0]  # where the light travels (spot, directional)
//! intensity = 2.0     # candela (point, spot) or lux (directional)
//! color = [1.0, 0.9, 0.8]
//! inner_cone_deg = 20.0
//! outer_cone_deg = 35.0
//!
//! [[meshes]]          # .obj, .gltf or .glb; relative to this file
//! file = "../meshes/bunny.obj"
//! material = "white"  # overrides the file's materials (required for OBJ)
//! translate = [0.0, -0.3, 0.0]
//! rotate_deg = [0.0, 30.0, 0.0]
//! scale = [0.04, 0.04, 0.04]
//! ```
//!
//! Or a tweak of another scene (what the inspector saves): `base` names a
//! built-in scene or a file, and `[materials.NAME]` tables replace its
//! materials of the same name (`[camera]` replaces its camera).
//!
//! ```toml
//! base = "mirrors"
//! [materials.metal]
//! ks = [0.95, 0.9, 0.8]
//! alpha = 320.0
//! ```
//!
//! A textured glTF material is tweaked by its glTF factors instead, which
//! multiply its texels ([`FactorsDesc`]; any left out keep the base's):
//!
//! ```toml
//! base = "helmet.gltf"
//! [materials.Helmet]
//! emission = [0.0, 0.0, 0.0]
//! [materials.Helmet.factors]
//! base_color = [0.9, 0.6, 0.5]
//! metallic = 1.0
//! roughness = 0.4
//! specular = 1.0           # KHR_materials_specular
//! specular_color = [1.0, 1.0, 1.0]
//! ior = 1.5                 # KHR_materials_ior
//! normal_scale = 1.0
//! clearcoat = 0.0           # KHR_materials_clearcoat
//! clearcoat_roughness = 0.0
//! clearcoat_normal_scale = 1.0
//! sheen_color = [0.0, 0.0, 0.0]   # KHR_materials_sheen
//! sheen_roughness = 0.0
//! textures = true           # false: the factors alone, textures off
//! ```

mod build;
mod errors;
pub mod schema;
mod tweak;

pub(crate) use build::build_scene;
pub use build::scene_from_toml;
pub use schema::*;
pub use tweak::{save_scene_text, tweaks_toml};
