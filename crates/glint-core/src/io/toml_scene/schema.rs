//! The scene file's schema: one serde struct per table, and the readers
//! and writers of the tables serde cannot derive (a material's model
//! parameters, a textured material's glTF factors).

use std::collections::BTreeMap;

use glam::{EulerRot, Mat4, Quat, Vec3, Vec4};
use serde::{Deserialize, Serialize};

use super::errors::{model_names, quoted, toml_message};
use crate::brdf::{Material, ModelKind, ParamKind, ParamValue};
use crate::builder::Source;
use crate::error::SceneError;
use crate::light::studio::STUDIO_ENVIRONMENT_NAME;
use crate::light::{Environment, PunctualLight};
use crate::texture::MaterialTextures;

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
    /// An orthographic camera's half view height (glTF's `ymag`); a
    /// perspective camera without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ortho_half_height: Option<f32>,
}

/// An `[environment]` table: a constant `radiance` (linear RGB, default
/// white) or an equirectangular `file` (`.hdr` or `.exr`, relative to the
/// scene file; `"studio"` for glint's studio environment,
/// [`crate::light::studio`]) turned by `rotate_deg` about +Y and tinted by
/// `radiance`, times `strength` (default 1). The map's convention is in [`crate::light::environment_map`].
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
        if file == STUDIO_ENVIRONMENT_NAME {
            let map = crate::light::studio::studio_map(rotate_deg);
            return Ok((
                Environment {
                    radiance: e,
                    map: Some(map),
                },
                None,
            ));
        }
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
    /// KHR_materials_specular's specularFactor, in [0, 1].
    pub specular: Option<f32>,
    /// KHR_materials_specular's specularColorFactor, each channel ≥ 0.
    pub specular_color: Option<Vec3>,
    /// KHR_materials_ior's ior: 0 or at least 1.
    pub ior: Option<f32>,
    /// normalTexture's scale.
    pub normal_scale: Option<f32>,
    /// KHR_materials_clearcoat's clearcoatFactor and
    /// clearcoatRoughnessFactor, each in [0, 1].
    pub clearcoat: Option<f32>,
    pub clearcoat_roughness: Option<f32>,
    /// clearcoatNormalTexture's scale.
    pub clearcoat_normal_scale: Option<f32>,
    /// KHR_materials_sheen's sheenColorFactor (each in [0, 1]) and
    /// sheenRoughnessFactor (in [0, 1]).
    pub sheen_color: Option<Vec3>,
    pub sheen_roughness: Option<f32>,
    /// KHR_materials_transmission's transmissionFactor, in [0, 1].
    pub transmission: Option<f32>,
    /// KHR_materials_volume's thicknessFactor (≥ 0; 0: thin-walled),
    /// attenuationColor (each in [0, 1]) and attenuationDistance (> 0).
    pub thickness: Option<f32>,
    pub attenuation_color: Option<Vec3>,
    pub attenuation_distance: Option<f32>,
    /// `false`: the factors alone, the textures off.
    pub textures: Option<bool>,
    /// The material's `emission` (emissiveFactor × strength), when its
    /// table gives one.
    pub emission: Option<Vec3>,
}

impl FactorsDesc {
    const KEYS: [&str; 17] = [
        "base_color",
        "metallic",
        "roughness",
        "specular",
        "specular_color",
        "ior",
        "normal_scale",
        "clearcoat",
        "clearcoat_roughness",
        "clearcoat_normal_scale",
        "sheen_color",
        "sheen_roughness",
        "transmission",
        "thickness",
        "attenuation_color",
        "attenuation_distance",
        "textures",
    ];

    /// Every factor of `mt`, whether its textures are on, and `emission`.
    pub fn from_textures(mt: &MaterialTextures, textures: bool, emission: Vec3) -> Self {
        let [r, g, b, metallic] = mt.base_metallic;
        let [sr, sg, sb, roughness] = mt.specular_color_roughness;
        Self {
            base_color: Some(Vec3::new(r, g, b)),
            metallic: Some(metallic),
            roughness: Some(roughness),
            specular: Some(mt.specular_factor),
            specular_color: Some(Vec3::new(sr, sg, sb)),
            ior: Some(mt.ior),
            normal_scale: Some(mt.normal_scale),
            clearcoat: Some(mt.clearcoat),
            clearcoat_roughness: Some(mt.clearcoat_roughness),
            clearcoat_normal_scale: Some(mt.clearcoat_normal_scale),
            sheen_color: Some(Vec4::from(mt.sheen_color_roughness).truncate()),
            sheen_roughness: Some(mt.sheen_color_roughness[3]),
            transmission: Some(mt.transmission),
            thickness: Some(mt.thickness),
            attenuation_color: Some(Vec4::from(mt.attenuation).truncate()),
            attenuation_distance: Some(mt.attenuation[3]),
            textures: Some(textures),
            emission: Some(emission),
        }
    }

    /// `base` (the base scene's factors and slots) with these factors;
    /// `textures` is the scene's to apply ([`crate::scene::Scene::set_factors_alone`]).
    pub fn apply(&self, base: &MaterialTextures) -> MaterialTextures {
        let mut mt = *base;
        if let Some(c) = self.base_color {
            mt.base_metallic[..3].copy_from_slice(&c.to_array());
        }
        if let Some(m) = self.metallic {
            mt.base_metallic[3] = m;
        }
        if let Some(s) = self.specular {
            mt.specular_factor = s;
        }
        if let Some(c) = self.specular_color {
            mt.specular_color_roughness[..3].copy_from_slice(&c.to_array());
        }
        if let Some(ior) = self.ior {
            mt.ior = ior;
        }
        if let Some(r) = self.roughness {
            mt.specular_color_roughness[3] = r;
        }
        if let Some(n) = self.normal_scale {
            mt.normal_scale = n;
        }
        if let Some(c) = self.clearcoat {
            mt.clearcoat = c;
        }
        if let Some(r) = self.clearcoat_roughness {
            mt.clearcoat_roughness = r;
        }
        if let Some(n) = self.clearcoat_normal_scale {
            mt.clearcoat_normal_scale = n;
        }
        if let Some(c) = self.sheen_color {
            mt.sheen_color_roughness[..3].copy_from_slice(&c.to_array());
        }
        if let Some(r) = self.sheen_roughness {
            mt.sheen_color_roughness[3] = r;
        }
        if let Some(t) = self.transmission {
            mt.transmission = t;
        }
        if let Some(t) = self.thickness {
            mt.thickness = t;
        }
        if let Some(c) = self.attenuation_color {
            mt.attenuation[..3].copy_from_slice(&c.to_array());
        }
        if let Some(d) = self.attenuation_distance {
            mt.attenuation[3] = d;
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
        // KHR_materials_specular's colour factor has no upper bound.
        let specular_colour = |v: &toml::Value| {
            let c = colour("factors.specular_color", v)?;
            if c.cmpge(Vec3::ZERO).all() && c.is_finite() {
                Ok(c)
            } else {
                Err("`factors.specular_color` must have each channel finite and ≥ 0".to_string())
            }
        };
        let ior = |v: &toml::Value| match number(v) {
            Some(x) if x == 0.0 || (x >= 1.0 && x.is_finite()) => Ok(x),
            _ => Err(
                "`factors.ior` must be 0 or a number of at least 1 (KHR_materials_ior)".to_string(),
            ),
        };
        let finite = |key: &str, v: &toml::Value| {
            number(v)
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("`factors.{key}` must be a number"))
        };
        let mut f = FactorsDesc::default();
        for (key, value) in t {
            match key.as_str() {
                "base_color" => f.base_color = Some(unit_colour(key, value)?),
                "metallic" => f.metallic = Some(unit(key, value)?),
                "roughness" => f.roughness = Some(unit(key, value)?),
                "specular" => f.specular = Some(unit(key, value)?),
                "specular_color" => f.specular_color = Some(specular_colour(value)?),
                "ior" => f.ior = Some(ior(value)?),
                "clearcoat" => f.clearcoat = Some(unit(key, value)?),
                "clearcoat_roughness" => f.clearcoat_roughness = Some(unit(key, value)?),
                "sheen_color" => f.sheen_color = Some(unit_colour(key, value)?),
                "sheen_roughness" => f.sheen_roughness = Some(unit(key, value)?),
                "transmission" => f.transmission = Some(unit(key, value)?),
                "thickness" => {
                    f.thickness = Some(
                        number(value)
                            .filter(|x| x.is_finite() && *x >= 0.0)
                            .ok_or("`factors.thickness` must be a number ≥ 0 (0: thin-walled)")?,
                    )
                }
                "attenuation_color" => f.attenuation_color = Some(unit_colour(key, value)?),
                "attenuation_distance" => {
                    f.attenuation_distance = Some(
                        number(value)
                            .filter(|x| x.is_finite() && *x > 0.0)
                            .ok_or("`factors.attenuation_distance` must be a number > 0")?,
                    )
                }
                "normal_scale" => f.normal_scale = Some(finite(key, value)?),
                "clearcoat_normal_scale" => f.clearcoat_normal_scale = Some(finite(key, value)?),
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
        if let Some(s) = self.specular {
            t.insert("specular".into(), scalar(s));
        }
        if let Some(c) = self.specular_color {
            t.insert("specular_color".into(), colour_value(c));
        }
        if let Some(ior) = self.ior {
            t.insert("ior".into(), scalar(ior));
        }
        if let Some(n) = self.normal_scale {
            t.insert("normal_scale".into(), scalar(n));
        }
        if let Some(c) = self.clearcoat {
            t.insert("clearcoat".into(), scalar(c));
        }
        if let Some(r) = self.clearcoat_roughness {
            t.insert("clearcoat_roughness".into(), scalar(r));
        }
        if let Some(n) = self.clearcoat_normal_scale {
            t.insert("clearcoat_normal_scale".into(), scalar(n));
        }
        if let Some(c) = self.sheen_color {
            t.insert("sheen_color".into(), colour_value(c));
        }
        if let Some(r) = self.sheen_roughness {
            t.insert("sheen_roughness".into(), scalar(r));
        }
        if let Some(x) = self.transmission {
            t.insert("transmission".into(), scalar(x));
        }
        if let Some(x) = self.thickness {
            t.insert("thickness".into(), scalar(x));
        }
        if let Some(c) = self.attenuation_color {
            t.insert("attenuation_color".into(), colour_value(c));
        }
        if let Some(x) = self.attenuation_distance {
            t.insert("attenuation_distance".into(), scalar(x));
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
