//! glint's own scene format (TOML), human-editable and round-tripping
//! (load → save gives the same file model), and the loader that turns it,
//! a glTF file or a built-in name into a [`Scene`].
//!
//! ```toml
//! [camera]
//! position = [0.0, 0.2, 3.4]
//! look_at = [0.0, -0.1, 0.0]
//! yfov_deg = 40.0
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
//! f0 = [0.04, 0.04, 0.04]   # 0.04 × KHR_materials_specular
//! normal_scale = 1.0
//! textures = true           # false: the factors alone, textures off
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use glam::{EulerRot, Mat4, Quat, Vec3};
use serde::{Deserialize, Serialize};

use crate::brdf::{Material, ModelKind, ParamKind, ParamValue};
use crate::builder::Builder;
pub use crate::builder::{LoadOptions, Source};
use crate::camera::Camera;
use crate::error::SceneError;
use crate::light::{Environment, PunctualLight};
use crate::scene::ENVIRONMENT_MATERIAL;
use crate::scene::{Scene, Sphere};
use crate::texture::MaterialTextures;
use crate::transform::MeshTransform;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Another scene — a built-in name, or a file relative to this one —
    /// whose geometry and camera this file reuses; `materials` then replace
    /// that scene's materials of the same name, and `camera` its camera.
    /// This is what the inspector saves: the tweak, not a copy of the meshes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<String>,
    pub camera: Option<CameraDesc>,
    /// Radiance from every direction a ray leaves the scene by.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub environment: Option<EnvironmentDesc>,
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialDesc>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub spheres: Vec<SphereDesc>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub quads: Vec<QuadDesc>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub boxes: Vec<BoxDesc>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub meshes: Vec<MeshDesc>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lights: Vec<LightDesc>,
}

fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn one() -> f32 {
    1.0
}
fn ones() -> [f32; 3] {
    [1.0; 3]
}
fn is_zero3(v: &[f32; 3]) -> bool {
    *v == [0.0; 3]
}
fn is_one3(v: &[f32; 3]) -> bool {
    *v == [1.0; 3]
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraDesc {
    pub position: [f32; 3],
    pub look_at: [f32; 3],
    #[serde(default = "default_up")]
    pub up: [f32; 3],
    /// Vertical field of view in degrees.
    pub yfov_deg: f32,
    /// Width / height of the default image.
    #[serde(default = "one")]
    pub aspect: f32,
}

/// An `[environment]` table: a constant `radiance` (linear RGB, default
/// white) or an equirectangular `file` (`.hdr` or `.exr`, relative to the
/// scene file) turned by `rotate_deg` about +Y and tinted by `radiance`,
/// times `strength` (default 1). The map's convention is in [`crate::light::environment_map`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentDesc {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radiance: Option<[f32; 3]>,
    #[serde(default = "one")]
    pub strength: f32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotate_deg: Option<f32>,
}

impl EnvironmentDesc {
    /// The environment this table gives, its map read from `source`; a
    /// warning when the map had to be downsampled.
    pub fn environment(
        &self,
        source: &Source,
        path: &str,
    ) -> Result<(Environment, Option<String>), SceneError> {
        let bad = |why: String| SceneError::Invalid(format!("{path}: [environment] {why}"));
        if self.file.is_none() && self.rotate_deg.is_some() {
            return Err(bad(
                "`rotate_deg` turns a map: give `file = \"…\"` too".into()
            ));
        }
        let rotate_deg = self.rotate_deg.unwrap_or(0.0);
        if !rotate_deg.is_finite() {
            return Err(bad(format!("rotate_deg = {rotate_deg} must be finite")));
        }
        let e = Vec3::from(self.radiance.unwrap_or([1.0; 3])) * self.strength;
        if !e.is_finite() || e.min_element() < 0.0 {
            return Err(bad(format!(
                "radiance × strength = {e} must be finite and non-negative"
            )));
        }
        let Some(file) = &self.file else {
            return Ok((Environment::constant(e), None));
        };
        crate::light::environment_map::format_of(file).map_err(bad)?;
        let (bytes, full) = source.read(file)?;
        // Absolute, so that a tweak saved elsewhere still finds it.
        let name = full.map_or_else(
            || file.clone(),
            |p| {
                let p = std::fs::canonicalize(&p).unwrap_or(p);
                p.to_string_lossy().into_owned()
            },
        );
        let (map, warning) =
            crate::light::environment_map::decode(&bytes, &name, rotate_deg).map_err(bad)?;
        Ok((
            Environment {
                radiance: e,
                map: Some(map),
            },
            warning,
        ))
    }

    /// The table that gives `env` back (what a saved tweak writes).
    pub fn from_environment(env: &Environment) -> Self {
        match &env.map {
            None => Self {
                radiance: Some(env.radiance.into()),
                strength: 1.0,
                file: None,
                rotate_deg: None,
            },
            Some(map) => Self {
                radiance: (env.radiance != Vec3::ONE).then(|| env.radiance.into()),
                strength: 1.0,
                file: Some(map.source.clone()),
                rotate_deg: Some(map.rotate_deg),
            },
        }
    }
}

/// A `[materials.NAME]` table: `model` (default `cook-torrance`), the
/// model's parameters under the names its parameter list declares
/// ([`crate::brdf::Param`]), `emission` and `double_sided`. Missing
/// parameters take their declared defaults. In a `base` tweak, a
/// `factors` table sets a glTF material's factors instead of the model's
/// parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialDesc {
    pub material: Material,
    /// Emit from both faces of triangles (default: front face only).
    pub double_sided: bool,
    pub factors: Option<FactorsDesc>,
}

/// `[materials.NAME.factors]`: a glTF material's factors as the
/// inspector edits them, which multiply its texels and give its Kd, Ks
/// and alpha where a triangle has no UVs ([`MaterialTextures`]; docs/gltf.md,
/// "Textures"). A factor left out keeps the base's, and so does the
/// emission when `[materials.NAME]` has no `emission`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FactorsDesc {
    /// baseColorFactor (rgb), each in [0, 1].
    pub base_color: Option<Vec3>,
    /// metallicFactor, in [0, 1].
    pub metallic: Option<f32>,
    /// roughnessFactor, in [0, 1].
    pub roughness: Option<f32>,
    /// F0 = 0.04 · KHR_materials_specular's factors, each ≥ 0.
    pub f0: Option<Vec3>,
    /// normalTexture's scale.
    pub normal_scale: Option<f32>,
    /// `false`: the factors alone, the textures off.
    pub textures: Option<bool>,
    /// The material's `emission` (emissiveFactor × strength), when its
    /// table gives one.
    pub emission: Option<Vec3>,
}

impl FactorsDesc {
    const KEYS: [&str; 6] = [
        "base_color",
        "metallic",
        "roughness",
        "f0",
        "normal_scale",
        "textures",
    ];

    /// Every factor of `mt`, whether its textures are on, and `emission`.
    pub fn from_textures(mt: &MaterialTextures, textures: bool, emission: Vec3) -> Self {
        let [r, g, b, metallic] = mt.base_metallic;
        let [f0r, f0g, f0b, roughness] = mt.f0_roughness;
        Self {
            base_color: Some(Vec3::new(r, g, b)),
            metallic: Some(metallic),
            roughness: Some(roughness),
            f0: Some(Vec3::new(f0r, f0g, f0b)),
            normal_scale: Some(mt.normal_scale),
            textures: Some(textures),
            emission: Some(emission),
        }
    }

    /// `base` (the base scene's factors and slots) with these factors;
    /// `textures` is the scene's to apply ([`Scene::set_factors_alone`]).
    pub fn apply(&self, base: &MaterialTextures) -> MaterialTextures {
        let mut mt = *base;
        if let Some(c) = self.base_color {
            mt.base_metallic[..3].copy_from_slice(&c.to_array());
        }
        if let Some(m) = self.metallic {
            mt.base_metallic[3] = m;
        }
        if let Some(f0) = self.f0 {
            mt.f0_roughness[..3].copy_from_slice(&f0.to_array());
        }
        if let Some(r) = self.roughness {
            mt.f0_roughness[3] = r;
        }
        if let Some(n) = self.normal_scale {
            mt.normal_scale = n;
        }
        mt
    }

    /// Reads a `factors` table; the error names the key and what it takes.
    fn from_value(v: &toml::Value) -> Result<Self, String> {
        let t = v
            .as_table()
            .ok_or_else(|| "`factors` must be a table of glTF factors".to_string())?;
        let unit = |key: &str, v: &toml::Value| match number(v) {
            Some(x) if (0.0..=1.0).contains(&x) => Ok(x),
            _ => Err(format!("`factors.{key}` must be a number in [0, 1]")),
        };
        let unit_colour = |key: &str, v: &toml::Value| {
            let c = colour(&format!("factors.{key}"), v)?;
            if c.cmpge(Vec3::ZERO).all() && c.cmple(Vec3::ONE).all() {
                Ok(c)
            } else {
                Err(format!("`factors.{key}` must have each channel in [0, 1]"))
            }
        };
        // KHR_materials_specular's colour factor has no upper bound, so
        // neither has F0.
        let f0 = |v: &toml::Value| {
            let c = colour("factors.f0", v)?;
            if c.cmpge(Vec3::ZERO).all() && c.is_finite() {
                Ok(c)
            } else {
                Err("`factors.f0` must have each channel finite and ≥ 0".to_string())
            }
        };
        let mut f = FactorsDesc::default();
        for (key, value) in t {
            match key.as_str() {
                "base_color" => f.base_color = Some(unit_colour(key, value)?),
                "metallic" => f.metallic = Some(unit(key, value)?),
                "roughness" => f.roughness = Some(unit(key, value)?),
                "f0" => f.f0 = Some(f0(value)?),
                "normal_scale" => {
                    f.normal_scale = Some(
                        number(value)
                            .filter(|x| x.is_finite())
                            .ok_or_else(|| "`factors.normal_scale` must be a number".to_string())?,
                    )
                }
                "textures" => {
                    f.textures =
                        Some(value.as_bool().ok_or_else(|| {
                            "`factors.textures` must be true or false".to_string()
                        })?)
                }
                _ => {
                    return Err(format!(
                        "unknown field `factors.{key}`, expected one of {}",
                        quoted(&Self::KEYS)
                    ));
                }
            }
        }
        Ok(f)
    }

    fn to_table(self) -> toml::Table {
        let mut t = toml::Table::new();
        let scalar = |x: f32| toml::Value::Float(shortest_f64(x));
        if let Some(c) = self.base_color {
            t.insert("base_color".into(), colour_value(c));
        }
        if let Some(m) = self.metallic {
            t.insert("metallic".into(), scalar(m));
        }
        if let Some(r) = self.roughness {
            t.insert("roughness".into(), scalar(r));
        }
        if let Some(f0) = self.f0 {
            t.insert("f0".into(), colour_value(f0));
        }
        if let Some(n) = self.normal_scale {
            t.insert("normal_scale".into(), scalar(n));
        }
        if let Some(on) = self.textures {
            t.insert("textures".into(), on.into());
        }
        t
    }
}

impl MaterialDesc {
    pub fn material(&self) -> Material {
        self.material
    }

    pub fn from_material(m: &Material, double_sided: bool) -> Self {
        Self {
            material: *m,
            double_sided,
            factors: None,
        }
    }

    /// Reads a material table; the error names the key and what it takes.
    pub fn from_table(t: &toml::Table) -> Result<Self, String> {
        let kind = match t.get("model") {
            None => ModelKind::CookTorrance,
            Some(toml::Value::String(name)) => ModelKind::from_name(name).ok_or_else(|| {
                format!(
                    "unknown model `{name}`, expected one of {}",
                    quoted(&model_names())
                )
            })?,
            Some(_) => {
                return Err(format!(
                    "`model` must be a string, one of {}",
                    quoted(&model_names())
                ));
            }
        };
        let mut model = kind.default_model();
        let mut emission = Vec3::ZERO;
        let mut double_sided = false;
        let mut factors: Option<FactorsDesc> = None;
        let mut model_keys = Vec::new();
        for (key, value) in t {
            match key.as_str() {
                "model" => model_keys.push(key),
                "emission" => emission = colour(key, value)?,
                "factors" => factors = Some(FactorsDesc::from_value(value)?),
                "double_sided" => {
                    double_sided = value
                        .as_bool()
                        .ok_or_else(|| "`double_sided` must be true or false".to_string())?
                }
                _ => {
                    let Some(p) = kind.params().iter().find(|p| p.name == key) else {
                        let mut known = vec!["model"];
                        known.extend(kind.params().iter().map(|p| p.name));
                        known.extend(["emission", "double_sided", "factors"]);
                        return Err(format!(
                            "unknown field `{key}` for model `{}`, expected one of {}",
                            kind.name(),
                            quoted(&known)
                        ));
                    };
                    let v = match p.kind {
                        ParamKind::Colour { .. } => ParamValue::Colour(colour(key, value)?),
                        ParamKind::Scalar { .. } => ParamValue::Scalar(
                            number(value)
                                .ok_or_else(|| format!("`{key}` must be a number ({})", p.doc))?,
                        ),
                    };
                    model.set(key, v);
                    model_keys.push(key);
                }
            }
        }
        if let (Some(key), Some(_)) = (model_keys.first(), factors) {
            return Err(format!(
                "`{key}` next to `factors`: a glTF material's Kd, Ks and alpha come from its factors; give one or the other"
            ));
        }
        if let Some(f) = &mut factors {
            f.emission = t.contains_key("emission").then_some(emission);
        }
        Ok(Self {
            material: Material { model, emission },
            double_sided,
            factors,
        })
    }

    /// The table [`Self::from_table`] reads back: `model` unless it is the
    /// default and every parameter (or the `factors`), and
    /// `emission`/`double_sided` when set.
    pub fn to_table(&self) -> toml::Table {
        let mut t = toml::Table::new();
        let model = &self.material.model;
        if let Some(f) = self.factors {
            t.insert("factors".into(), f.to_table().into());
        } else {
            if model.kind() != ModelKind::CookTorrance {
                t.insert("model".into(), model.kind().name().into());
            }
            for (p, v) in model.params().iter().zip(model.values()) {
                let value = match v {
                    ParamValue::Colour(c) => colour_value(c),
                    ParamValue::Scalar(x) => toml::Value::Float(shortest_f64(x)),
                };
                t.insert(p.name.into(), value);
            }
        }
        let emission = match self.factors {
            Some(f) => f.emission,
            None => Some(self.material.emission).filter(|&e| e != Vec3::ZERO),
        };
        if let Some(e) = emission {
            t.insert("emission".into(), colour_value(e));
        }
        if self.double_sided {
            t.insert("double_sided".into(), true.into());
        }
        t
    }
}

fn model_names() -> Vec<&'static str> {
    ModelKind::ALL.iter().map(|k| k.name()).collect()
}

fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn number(v: &toml::Value) -> Option<f32> {
    match v {
        toml::Value::Float(x) => Some(*x as f32),
        toml::Value::Integer(i) => Some(*i as f32),
        _ => None,
    }
}

fn colour(key: &str, v: &toml::Value) -> Result<Vec3, String> {
    let bad = || format!("`{key}` must be a colour: an array of 3 numbers [r, g, b], linear RGB");
    let a = v.as_array().ok_or_else(bad)?;
    match a.iter().map(number).collect::<Option<Vec<f32>>>() {
        Some(c) if c.len() == 3 => Ok(Vec3::new(c[0], c[1], c[2])),
        _ => Err(bad()),
    }
}

fn colour_value(c: Vec3) -> toml::Value {
    toml::Value::Array(
        c.to_array()
            .map(|x| toml::Value::Float(shortest_f64(x)))
            .to_vec(),
    )
}

/// The f64 of `x`'s shortest decimal form, so a saved `0.7` reads `0.7`
/// (not `0.699999988079071`) and loads back as the same f32.
fn shortest_f64(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(f64::from(x))
}

impl<'de> Deserialize<'de> for MaterialDesc {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let t = toml::Table::deserialize(d)?;
        Self::from_table(&t).map_err(serde::de::Error::custom)
    }
}

impl Serialize for MaterialDesc {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_table().serialize(s)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereDesc {
    pub center: [f32; 3],
    pub radius: f32,
    pub material: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuadDesc {
    pub corner: [f32; 3],
    pub u: [f32; 3],
    pub v: [f32; 3],
    pub material: String,
}

/// An axis-aligned box with outward-facing sides.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxDesc {
    pub min: [f32; 3],
    pub max: [f32; 3],
    pub material: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshDesc {
    pub file: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    #[serde(default, skip_serializing_if = "is_zero3")]
    pub translate: [f32; 3],
    /// Euler angles in degrees, applied X, then Y, then Z.
    #[serde(default, skip_serializing_if = "is_zero3")]
    pub rotate_deg: [f32; 3],
    #[serde(default = "ones", skip_serializing_if = "is_one3")]
    pub scale: [f32; 3],
}

/// A `[[lights]]` entry: a punctual light in `KHR_lights_punctual`'s terms
/// and units ([`crate::light::punctual`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightDesc {
    #[serde(rename = "type")]
    pub kind: PunctualKind,
    #[serde(default, skip_serializing_if = "is_zero3")]
    pub position: [f32; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f32; 3]>,
    /// Candela (point, spot) or lux (directional).
    pub intensity: f32,
    #[serde(default = "ones", skip_serializing_if = "is_one3")]
    pub color: [f32; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_cone_deg: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_cone_deg: Option<f32>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PunctualKind {
    Point,
    Spot,
    Directional,
}

impl LightDesc {
    /// The light, or what is missing or out of range (the extension's
    /// defaults: inner cone 0°, outer cone 45°).
    pub fn light(&self, path: &str, i: usize) -> Result<PunctualLight, SceneError> {
        let bad = |why: String| SceneError::Invalid(format!("{path}: [[lights]] #{i}: {why}"));
        let colour = Vec3::from(self.color) * self.intensity;
        let direction = || {
            self.direction.map(Vec3::from).ok_or_else(|| {
                bad(format!(
                    "a {:?} light needs `direction = [x, y, z]`, where it shines",
                    self.kind
                )
                .to_lowercase())
            })
        };
        let cones = (self.inner_cone_deg, self.outer_cone_deg);
        if self.kind != PunctualKind::Spot && cones != (None, None) {
            return Err(bad(
                "inner_cone_deg and outer_cone_deg belong to a spot light".into(),
            ));
        }
        let light = match self.kind {
            PunctualKind::Point => PunctualLight::point(self.position.into(), colour),
            PunctualKind::Spot => {
                let inner = self.inner_cone_deg.unwrap_or(0.0);
                let outer = self.outer_cone_deg.unwrap_or(45.0);
                if !(0.0 <= inner && inner < outer && outer <= 90.0) {
                    return Err(bad(format!(
                        "cones inner {inner}°, outer {outer}°: need 0 ≤ inner_cone_deg < outer_cone_deg ≤ 90"
                    )));
                }
                PunctualLight::spot(
                    self.position.into(),
                    direction()?,
                    colour,
                    inner.to_radians(),
                    outer.to_radians(),
                )
            }
            PunctualKind::Directional => PunctualLight::directional(direction()?, colour),
        };
        match light.invalid() {
            Some(why) => Err(bad(why)),
            None => Ok(light),
        }
    }
}

impl MeshDesc {
    /// M = T · R · S.
    pub fn matrix(&self) -> Mat4 {
        let r = self.rotate_deg.map(f32::to_radians);
        Mat4::from_scale_rotation_translation(
            self.scale.into(),
            Quat::from_euler(EulerRot::ZYX, r[2], r[1], r[0]),
            self.translate.into(),
        )
    }
}

/// One line for a TOML error: where, and either the syntax error
/// ("malformed TOML") or what the scene format does not have (an unknown
/// table or key, a missing or mistyped field), with what it does have.
fn toml_message(text: &str, e: &toml::de::Error) -> String {
    let at = e.span().map(|s| {
        let before = &text[..s.start.min(text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
        format!("line {line}, column {column}: ")
    });
    let at = at.unwrap_or_default();
    let msg = e.message().trim().replace('\n', " ");
    if let Some(rest) = msg.strip_prefix("unknown field ") {
        let (name, expected) = rest.split_once(", expected").unwrap_or((rest, ""));
        let expected = expected.trim_start_matches(" one of").trim();
        return format!(
            "{at}unknown table or key {name} in a glint scene file (valid here: {})",
            expected.replace('`', "")
        );
    }
    let schema = [
        "missing field",
        "invalid type",
        "unknown variant",
        "invalid value",
        "invalid length",
    ];
    if schema.iter().any(|p| msg.starts_with(p)) {
        format!("{at}{msg}")
    } else {
        format!("{at}malformed TOML: {msg}")
    }
}

impl SceneFile {
    pub fn parse(text: &str, path: &str) -> Result<Self, SceneError> {
        toml::from_str(text).map_err(|e| SceneError::Toml {
            path: path.to_string(),
            message: toml_message(text, &e),
        })
    }

    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a SceneFile always serialises")
    }
}

/// How deep `base` scenes may nest (a cycle of files ends here).
pub const MAX_BASE_DEPTH: u32 = 8;

/// Loads a built-in scene by name, or a `.toml`, `.gltf` or `.glb` file.
pub fn load_scene(spec: &str, opts: &LoadOptions) -> Result<Scene, SceneError> {
    load_scene_nested(spec, opts, 0)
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
            let framed = crate::geometry::bounding_sphere(&scene.triangles, &scene.spheres)
                .and_then(|(c, r)| crate::builder::framing_camera(c, r));
            scene.camera = framed.ok_or_else(|| {
                SceneError::Invalid(format!("{spec}: --camera auto: nothing to frame"))
            })?;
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
            crate::gltf_import::load_gltf(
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
                opts.environment.clone(),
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
            let scene = build_scene(
                &file,
                &Source::Dir(dir),
                spec,
                depth,
                opts.environment.clone(),
            )?;
            with_camera_option(scene, opts, spec)
        }
        Some("gltf") | Some("glb") => {
            let bytes = std::fs::read(path).map_err(|error| SceneError::Open {
                path: path.into(),
                error,
            })?;
            crate::gltf_import::load_gltf(&bytes, spec, &Source::Dir(dir), opts)
        }
        Some("obj") => load_obj_scene(path, opts),
        _ if !path.exists() => Err(SceneError::UnknownScene(spec.to_string())),
        _ => Err(SceneError::Unsupported {
            path: spec.to_string(),
            message: "unknown scene format: use .toml, .gltf, .glb or .obj".into(),
        }),
    }
}

/// Builds a scene from TOML text whose relative paths resolve in `source`
/// (the import path the fuzzer drives with arbitrary bytes).
pub fn scene_from_toml(text: &str, name: &str, source: &Source) -> Result<Scene, SceneError> {
    let file = SceneFile::parse(text, name)?;
    build_scene(&file, source, name, 0, None)
}

/// The TOML the inspector saves: `base` plus the camera, the environment
/// and every material of `scene` as they are now: a textured material by
/// its glTF factors (with `textures = false` when it is shown by its
/// factors alone, [`Scene::textures_off`]), the others by their model's
/// parameters. `base` is what [`load_scene`] accepts (a built-in name or
/// a path; a relative path resolves against the saved file's directory).
pub fn tweaks_toml(base: &str, scene: &Scene) -> String {
    let c = &scene.camera;
    let camera = CameraDesc {
        position: c.position.into(),
        look_at: (c.position + c.forward).into(),
        up: c.up.into(),
        yfov_deg: c.yfov.to_degrees(),
        aspect: c.aspect,
    };
    // The studio is the base's (it comes back when the base loads); an
    // environment the user changed is the tweak's, and replaces it.
    let environment = scene
        .environment
        .map(|env| Environment {
            radiance: scene.materials[env.material as usize].emission,
            map: scene.environment_map.clone(),
        })
        .filter(|env| {
            !(scene.studio.as_ref().is_some_and(|s| s.environment)
                && env.map.is_none()
                && env.radiance == Vec3::splat(crate::builder::STUDIO_ENVIRONMENT))
        })
        .map(|env| EnvironmentDesc::from_environment(&env));
    let file = SceneFile {
        base: Some(base.to_string()),
        camera: Some(camera),
        environment,
        materials: scene
            .material_names
            .iter()
            .zip(&scene.materials)
            .enumerate()
            .filter(|(_, (n, _))| {
                n.as_str() != ENVIRONMENT_MATERIAL
                    && !crate::builder::STUDIO_LIGHTS.contains(&n.as_str())
            })
            .map(|(i, (n, m))| {
                let mut desc = MaterialDesc::from_material(m, false);
                let off = scene.textures_off.contains_key(&i);
                desc.factors = scene
                    .factor_textures(i)
                    .map(|mt| FactorsDesc::from_textures(mt, !off, m.emission));
                (n.clone(), desc)
            })
            .collect(),
        spheres: Vec::new(),
        quads: Vec::new(),
        boxes: Vec::new(),
        meshes: Vec::new(),
        lights: Vec::new(),
    };
    file.to_toml()
}

/// Writes a scene file through a temporary file and a rename, so a failed
/// write never replaces a good file with a truncated one.
pub fn save_scene_text(path: &Path, text: &str) -> Result<(), SceneError> {
    crate::atomic_write::write_atomic(path, |tmp| {
        std::fs::write(tmp, text).map_err(|e| e.to_string())
    })
    .map_err(|e| SceneError::Invalid(e.to_string()))
}

/// A scene with a `base`: the base scene loaded as it is, with this file's
/// materials replacing the base's materials of the same name and its camera
/// replacing the base's camera.
fn build_on_base(
    file: &SceneFile,
    base: &str,
    source: &Source,
    path: &str,
    depth: u32,
    env: Option<Environment>,
) -> Result<Scene, SceneError> {
    if !(file.spheres.is_empty()
        && file.quads.is_empty()
        && file.boxes.is_empty()
        && file.meshes.is_empty())
    {
        return Err(SceneError::Invalid(format!(
            "{path}: a scene with `base` takes its geometry from the base: remove its spheres, quads, boxes and meshes, or remove `base`"
        )));
    }
    if depth >= MAX_BASE_DEPTH {
        return Err(SceneError::Invalid(format!(
            "{path}: `base` scenes nest deeper than {MAX_BASE_DEPTH} (is there a cycle?)"
        )));
    }
    let spec = match source {
        _ if crate::builtin::scene(base).is_some() => base.to_string(),
        Source::Dir(dir) => dir.join(base).to_string_lossy().into_owned(),
        Source::Builtin => {
            return Err(SceneError::Invalid(format!(
                "{path}: base '{base}' is not a built-in scene"
            )));
        }
    };
    let mut scene = load_scene_nested(&spec, &LoadOptions::default(), depth + 1)?;
    // Light the tweak brings replaces the studio the base was lit by.
    let brings_light = env.is_some()
        || !file.lights.is_empty()
        || file
            .materials
            .values()
            .any(|m| m.material().emission.max_element() > 0.0);
    let has_env = env.is_some();
    if let Some(e) = env {
        scene.set_environment(e)?;
    }
    let lights = (file.lights.iter().enumerate())
        .map(|(i, l)| l.light(path, i))
        .collect::<Result<Vec<_>, _>>()?;
    scene.add_punctual_lights(lights)?;
    for (name, desc) in &file.materials {
        let index = scene.material_index(name).ok_or_else(|| {
            SceneError::Invalid(format!(
                "{path}: material '{name}' is not in the base scene '{base}' (it has: {})",
                scene.material_names.join(", ")
            ))
        })?;
        if desc.double_sided {
            return Err(SceneError::Invalid(format!(
                "{path}: material '{name}': double_sided belongs to the base scene's geometry and cannot be changed by an override"
            )));
        }
        match (&desc.factors, scene.factor_textures(index)) {
            (None, _) => scene.set_material(index, desc.material())?,
            (Some(f), Some(mt)) => {
                let mt = f.apply(mt);
                let m = mt.factor_material(f.emission.unwrap_or(scene.materials[index].emission));
                scene.set_material_textures(index, mt, m)?;
                if let Some(on) = f.textures {
                    scene.set_factors_alone(index, !on)?;
                }
            }
            (Some(_), None) => {
                return Err(SceneError::Invalid(format!(
                    "{path}: material '{name}': `factors` sets a textured glTF material's factors, and in base '{base}' it has no textures: set its kd, ks and alpha instead"
                )));
            }
        }
    }
    if brings_light {
        scene.remove_studio(has_env)?;
    }
    if file.camera.is_some() {
        scene.camera = camera_from(file.camera.as_ref(), path)?.unwrap_or(scene.camera);
    }
    Ok(scene)
}

/// `env` replaces the file's `[environment]` (`--env`).
fn build_scene(
    file: &SceneFile,
    source: &Source,
    path: &str,
    depth: u32,
    env: Option<Environment>,
) -> Result<Scene, SceneError> {
    let mut warning = None;
    let env = match (env, &file.environment) {
        (Some(e), _) => Some(e),
        (None, Some(desc)) => {
            let (e, w) = desc.environment(source, path)?;
            warning = w;
            Some(e)
        }
        (None, None) => None,
    };
    if let Some(base) = &file.base {
        let mut scene = build_on_base(file, base, source, path, depth, env)?;
        scene.warnings.extend(warning);
        return Ok(scene);
    }
    let mut b = Builder {
        environment: env,
        ..Builder::default()
    };
    b.warnings.extend(warning);
    for (i, l) in file.lights.iter().enumerate() {
        b.punctual_lights.push(l.light(path, i)?);
    }
    let mut ids = BTreeMap::new();
    for (name, m) in &file.materials {
        if m.factors.is_some() {
            return Err(SceneError::Invalid(format!(
                "{path}: material '{name}': `factors` tweaks a glTF material of a `base` scene; a material of this file takes kd, ks and alpha"
            )));
        }
        ids.insert(
            name.clone(),
            b.add_material(name.clone(), m.material(), m.double_sided),
        );
    }
    let lookup = |name: &str, what: &str| -> Result<u32, SceneError> {
        ids.get(name).copied().ok_or_else(|| {
            let known: Vec<&str> = file.materials.keys().map(String::as_str).collect();
            SceneError::Invalid(format!(
                "{path}: {what} uses material '{name}', which is not defined (known: {})",
                known.join(", ")
            ))
        })
    };
    for s in &file.spheres {
        let material = lookup(&s.material, "a sphere")?;
        b.spheres.push(Sphere {
            center: s.center,
            radius: s.radius,
            material,
            ..Default::default()
        });
    }
    for q in &file.quads {
        let m = lookup(&q.material, "a quad")?;
        let (c, u, v) = (Vec3::from(q.corner), Vec3::from(q.u), Vec3::from(q.v));
        b.push_triangle([c, c + u, c + u + v], None, m);
        b.push_triangle([c, c + u + v, c + v], None, m);
    }
    for bx in &file.boxes {
        let m = lookup(&bx.material, "a box")?;
        let (lo, hi) = (Vec3::from(bx.min), Vec3::from(bx.max));
        let d = hi - lo;
        let faces = [
            (lo, Vec3::new(0.0, 0.0, d.z), Vec3::new(0.0, d.y, 0.0)),
            (
                Vec3::new(hi.x, lo.y, lo.z),
                Vec3::new(0.0, d.y, 0.0),
                Vec3::new(0.0, 0.0, d.z),
            ),
            (lo, Vec3::new(d.x, 0.0, 0.0), Vec3::new(0.0, 0.0, d.z)),
            (
                Vec3::new(lo.x, hi.y, lo.z),
                Vec3::new(0.0, 0.0, d.z),
                Vec3::new(d.x, 0.0, 0.0),
            ),
            (lo, Vec3::new(0.0, d.y, 0.0), Vec3::new(d.x, 0.0, 0.0)),
            (
                Vec3::new(lo.x, lo.y, hi.z),
                Vec3::new(d.x, 0.0, 0.0),
                Vec3::new(0.0, d.y, 0.0),
            ),
        ];
        for (c, u, v) in faces {
            b.push_triangle([c, c + u, c + u + v], None, m);
            b.push_triangle([c, c + u + v, c + v], None, m);
        }
    }
    for mesh in &file.meshes {
        let override_mat = mesh
            .material
            .as_deref()
            .map(|n| lookup(n, "a mesh"))
            .transpose()?;
        let xf = mesh.matrix();
        let lower = mesh.file.to_ascii_lowercase();
        let (bytes, full) = source.read(&mesh.file)?;
        if lower.ends_with(".obj") {
            let m = override_mat.ok_or_else(|| {
                SceneError::Invalid(format!(
                    "{path}: OBJ mesh '{}' needs `material = \"...\"` (its .mtl is not read)",
                    mesh.file
                ))
            })?;
            load_obj(&bytes, &mesh.file, &xf, m, &mut b)?;
        } else if lower.ends_with(".gltf") || lower.ends_with(".glb") {
            let dir = match (&full, source) {
                (Some(p), _) => Source::Dir(p.parent().map(Path::to_path_buf).unwrap_or_default()),
                (None, s) => s.clone(),
            };
            crate::gltf_import::append_gltf(&bytes, &mesh.file, &dir, &xf, override_mat, &mut b)?;
        } else {
            return Err(SceneError::Unsupported {
                path: mesh.file.clone(),
                message: "unknown mesh format: use .obj, .gltf or .glb".into(),
            });
        }
    }
    let camera = camera_from(file.camera.as_ref(), path)?;
    b.finish(camera)
}

fn camera_from(desc: Option<&CameraDesc>, path: &str) -> Result<Option<Camera>, SceneError> {
    let Some(c) = desc else { return Ok(None) };
    Camera::look_at(
        c.position.into(),
        c.look_at.into(),
        c.up.into(),
        c.yfov_deg.to_radians(),
        c.aspect,
    )
    .filter(|_| c.yfov_deg > 0.0 && c.yfov_deg < 180.0 && c.aspect > 0.0)
    .map(Some)
    .ok_or_else(|| {
        SceneError::Invalid(format!(
            "{path}: camera needs position ≠ look_at, up not parallel to the view, 0 < yfov_deg < 180 and aspect > 0"
        ))
    })
}

/// An OBJ's models (tobj, triangulated), its materials when `mtl_dir` is
/// given (its `mtllib`s read from there; an unreadable one is a warning),
/// and the names of the `mtllib`s it refers to.
type ObjContents = (Vec<tobj::Model>, Vec<tobj::Material>, Vec<String>);

/// An OBJ file's [`ObjContents`].
fn parse_obj(
    bytes: &[u8],
    name: &str,
    mtl_dir: Option<&Path>,
    b: &mut Builder,
) -> Result<ObjContents, SceneError> {
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    // tobj takes a `Fn` loader: its notes go through cells.
    let libs = std::cell::RefCell::new(Vec::new());
    let warnings = std::cell::RefCell::new(Vec::new());
    let (models, materials) = tobj::load_obj_buf(&mut std::io::Cursor::new(bytes), &opts, |p| {
        libs.borrow_mut().push(p.to_string_lossy().into_owned());
        match mtl_dir {
            Some(dir) => tobj::load_mtl(dir.join(p)).or_else(|e| {
                warnings.borrow_mut().push(format!(
                    "{name}: its material library {} cannot be read ({e}): its faces get a grey default material",
                    p.display()
                ));
                Ok((Vec::new(), Default::default()))
            }),
            None => Ok((Vec::new(), Default::default())),
        }
    })
    .map_err(|e| SceneError::Obj {
        path: name.to_string(),
        message: e.to_string(),
    })?;
    for w in warnings.into_inner() {
        b.warn_once(w);
    }
    Ok((models, materials.unwrap_or_default(), libs.into_inner()))
}

/// Triangles of an OBJ's `models`, transformed by `xf`, each model with
/// the material `material_of` gives its `material_id`; normals are used
/// when the file has them.
fn push_obj_models(
    models: &[tobj::Model],
    bytes: &[u8],
    name: &str,
    xf: &Mat4,
    b: &mut Builder,
    mut material_of: impl FnMut(Option<usize>, &mut Builder) -> u32,
) -> Result<(), SceneError> {
    let faces: usize = models.iter().map(|m| m.mesh.indices.len() / 3).sum();
    if faces == 0 {
        // tobj keeps no model without faces: count the `v` lines.
        let verts = String::from_utf8_lossy(bytes)
            .lines()
            .filter(|l| l.trim_start().starts_with("v "))
            .count();
        return Err(SceneError::Obj {
            path: name.to_string(),
            message: format!(
                "it has {verts} vertices and no faces (a point cloud, or lines only?): glint renders triangles, give it `f` lines"
            ),
        });
    }
    let xf = MeshTransform::new(*xf);
    for model in models {
        let m = &model.mesh;
        let material = material_of(m.material_id, b);
        let nverts = m.positions.len() / 3;
        let pos = |i: u32| -> Result<Vec3, SceneError> {
            let i = i as usize;
            if i >= nverts {
                return Err(SceneError::Obj {
                    path: name.to_string(),
                    message: format!("face index {} is beyond the {nverts} vertices", i + 1),
                });
            }
            let p = Vec3::new(
                m.positions[3 * i],
                m.positions[3 * i + 1],
                m.positions[3 * i + 2],
            );
            if !p.is_finite() {
                return Err(SceneError::Obj {
                    path: name.to_string(),
                    message: format!("vertex {} is not finite", i + 1),
                });
            }
            Ok(xf.point(p))
        };
        let has_n = m.normals.len() == m.positions.len();
        for f in m.indices.chunks_exact(3) {
            let p = [pos(f[0])?, pos(f[1])?, pos(f[2])?];
            let n = has_n.then(|| {
                [f[0], f[1], f[2]].map(|i| {
                    let i = i as usize;
                    xf.normal(Vec3::new(
                        m.normals[3 * i],
                        m.normals[3 * i + 1],
                        m.normals[3 * i + 2],
                    ))
                })
            });
            let (p, n) = xf.wind(p, n);
            b.push_triangle(p, n, material);
        }
    }
    Ok(())
}

/// An OBJ in a `[[meshes]]` entry: every face gets `material`; the OBJ's
/// own material library is named as ignored.
fn load_obj(
    bytes: &[u8],
    name: &str,
    xf: &Mat4,
    material: u32,
    b: &mut Builder,
) -> Result<(), SceneError> {
    let (models, _, libs) = parse_obj(bytes, name, None, b)?;
    for lib in libs {
        b.warn_once(format!(
            "{name}: its material library {lib} is ignored: the [[meshes]] entry's `material` replaces it"
        ));
    }
    push_obj_models(&models, bytes, name, xf, b, |_, _| material)
}

/// The chapter's parameters of an MTL material: diffuse `Kd` → Kd,
/// specular `Ks` → Ks, shininess `Ns` → the Phong exponent alpha
/// (defaults: Kd 0.8, Ks 0, Ns 1).
fn mtl_material(m: &tobj::Material) -> Material {
    let kd = Vec3::from(m.diffuse.unwrap_or([0.8; 3]));
    let ks = Vec3::from(m.specular.unwrap_or([0.0; 3]));
    Material::cook_torrance(kd, ks, m.shininess.unwrap_or(1.0))
}

/// An `.obj` given on its own: its `.mtl` materials mapped as
/// [`mtl_material`] says, framed and lit like any scene without a camera
/// or light.
fn load_obj_scene(path: &Path, opts: &LoadOptions) -> Result<Scene, SceneError> {
    let bytes = std::fs::read(path).map_err(|error| SceneError::Open {
        path: path.into(),
        error,
    })?;
    let name = path.to_string_lossy().into_owned();
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut b = Builder {
        environment: opts.environment.clone(),
        ..Builder::default()
    };
    let (models, materials, _) = parse_obj(&bytes, &name, Some(&dir), &mut b)?;
    let ids: Vec<u32> = materials
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let label = if m.name.is_empty() {
                format!("mtl{i}")
            } else {
                m.name.clone()
            };
            b.add_material(label, mtl_material(m), false)
        })
        .collect();
    let mut default = None;
    push_obj_models(
        &models,
        &bytes,
        &name,
        &Mat4::IDENTITY,
        &mut b,
        |id, b| match id.and_then(|i| ids.get(i)) {
            Some(&m) => m,
            None => *default.get_or_insert_with(|| {
                b.add_material(
                    "obj-default".into(),
                    Material::cook_torrance(Vec3::splat(0.8), Vec3::ZERO, 1.0),
                    false,
                )
            }),
        },
    )?;
    let scene = b.finish(None)?;
    with_camera_option(scene, opts, &name)
}
