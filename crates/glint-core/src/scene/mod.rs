//! The scene a renderer sees: a camera, materials, spheres, triangles (with
//! a BVH only when there are triangles) and the emitters, all in flat
//! arrays of `#[repr(C)]` structs that the GPU uploads as they are (the
//! triangles and the BVH's nodes in a compact form of their own:
//! [`crate::geometry::Geometry::gpu_word`], `WideBvh::gpu_nodes`).

use std::collections::BTreeMap;

use glam::{Mat4, Vec3};

use crate::brdf::Material;
use crate::builder::TriangleCapacity;
use crate::bvh::Bvh;
use crate::bvh::instances::{InstancedMesh, Instances};
use crate::camera::Camera;
use crate::coverage::Coverage;
use crate::error::SceneError;
pub use crate::geometry::{
    Geometry, NO_LIGHT, NO_UV, Sphere, Triangle, TriangleColors, TriangleUvs, UvStore,
};
use crate::light::{
    Emitters, Environment, EnvironmentLight, EnvironmentMap, EnvironmentShare, LightSet,
    PunctualLight, Surfaces,
};
use crate::texture::{MaterialTextures, Slot, Textures, mean_emissive_texels};

mod access;
mod change;
mod query;
mod validate;

pub use change::{LightsChange, SceneChange};
pub use query::MAX_PASSED_HITS;
use validate::{
    check_environment_radiance, check_materials, check_punctual_lights, check_spheres,
    kept_triangles,
};

/// glint's studio, which lights a scene that has no light of its own
/// (`Builder::add_studio_lights` places it): what [`Scene::remove_studio`]
/// takes away again when a `base` tweak brings light of its own.
#[derive(Clone, Debug, PartialEq)]
pub struct Studio {
    /// The materials of its key and fill sphere lights.
    pub materials: [u32; 2],
    /// Whether its environment is the scene's (the scene had none).
    pub environment: bool,
}

impl Studio {
    /// The warning a studio-lit scene carries.
    pub const WARNING: &'static str = "no light in the scene: lit by glint's studio, a key and a fill sphere light placed from its bounds under a dim grey environment (give a material an `emission` or the scene an [environment], in the file or a `base` tweak, to light it yourself)";
}

/// The bit of [`Scene::model_kinds_mask`] (past the model kinds' bits) set
/// where a glTF material has transmission (`GLTF_TRANSMISSION_FEATURE` in
/// `shaders/common.wgsl`).
pub const GLTF_TRANSMISSION_FEATURE: u32 = 1 << 16;

/// A scene ready to render. Built by [`Scene::new`], which validates it;
/// read through its accessors (`access.rs`) and changed through the
/// methods that keep its derived state (the light set, the texel means) in
/// step and return a [`SceneChange`].
#[derive(Clone, Debug)]
pub struct Scene {
    camera: Camera,
    /// Materials with their names (for the inspector and for saving).
    materials: Vec<Material>,
    material_names: Vec<String>,
    spheres: Vec<Sphere>,
    /// The scene's own triangles in world space, in BVH order (the first
    /// `own_triangles`), then each instanced mesh's in its own frame
    /// ([`Instances`]).
    triangles: Geometry,
    own_triangles: usize,
    /// `None` for a scene without triangles of its own: no BVH is built.
    bvh: Option<Bvh>,
    /// The instanced meshes and the tree over their instances.
    instances: Option<Instances>,
    lights: LightSet,
    /// The environment, if the scene has one: its light record.
    environment: Option<EnvironmentLight>,
    /// The environment's image, when it has one (the environment's
    /// radiance then tints it: the strength).
    environment_map: Option<EnvironmentMap>,
    /// Point, spot and directional lights (glTF's `KHR_lights_punctual`,
    /// a scene file's `[[lights]]`).
    punctual_lights: Vec<PunctualLight>,
    /// What the loader ignored or dropped, once per feature, by name.
    warnings: Vec<String>,
    /// Set when glint's studio lights the scene (it had no light of its
    /// own).
    studio: Option<Studio>,
    /// Textures ([`crate::texture`]); all three are empty for an untextured
    /// scene: then `material_textures` is empty, else one per material.
    textures: Textures,
    material_textures: Vec<MaterialTextures>,
    /// Each textured triangle's block, at its [`Triangle::uvs`].
    triangle_uvs: UvStore,
    /// Per triangle, the mean of its emissive texture's RGB over it
    /// ([`mean_emissive_texels`]; 1 without one), which times its
    /// material's emission weighs it as a light. Kept so that an emission
    /// edit does not sample the textures again; empty when untextured.
    emissive_texel_means: Vec<Vec3>,
    /// Per material, how much of its surface is there (glTF's
    /// `alphaMode`, [`crate::coverage`]); empty when every material is
    /// opaque.
    coverage: Vec<Coverage>,
    /// Indexed by [`Triangle::colors`]: vertex colours (glTF's `COLOR_0`).
    triangle_colors: Vec<TriangleColors>,
    /// Textured materials shown by their factors alone (the inspector's
    /// toggle, a tweak's `textures = false`): each one's slots, set aside
    /// for [`Scene::set_factors_alone`] to give back.
    textures_off: BTreeMap<usize, MaterialTextures>,
    /// How light sampling shares its samples between the environment and
    /// the other emitters.
    environment_share: EnvironmentShare,
    /// The share [`Scene::measure_environment_share`] found.
    measured_share: Option<f64>,
}

impl Scene {
    /// Validates the parts, drops degenerate triangles (with a warning),
    /// builds the BVH when there are triangles and the light set.
    pub fn new(
        camera: Camera,
        materials: Vec<(String, Material)>,
        spheres: Vec<Sphere>,
        triangles: Vec<Triangle>,
        warnings: Vec<String>,
    ) -> Result<Self, SceneError> {
        Self::build(SceneParts {
            materials,
            spheres,
            triangles,
            warnings,
            ..SceneParts::new(camera)
        })
    }

    /// [`Scene::new`] of all the parts: with an environment (its radiance,
    /// or the tint of `environment_map`) and punctual lights.
    pub fn build(parts: SceneParts) -> Result<Self, SceneError> {
        let SceneParts {
            camera,
            materials,
            spheres,
            triangles,
            environment,
            environment_map,
            punctual_lights,
            coverage,
            triangle_colors,
            meshes,
            geometry,
            instances,
            mut warnings,
            triangle_capacity,
        } = parts;
        check_punctual_lights(&punctual_lights)?;
        if let Some(env) = environment {
            check_environment_radiance(env.radiance)?;
            if !(env.radius > 0.0 && env.radius.is_finite()) {
                return Err(SceneError::Invalid(format!(
                    "the environment assumes a scene radius of {}: it must be positive and finite",
                    env.radius
                )));
            }
        }
        check_materials(&materials, &mut warnings)?;
        check_spheres(&spheres, materials.len() as u32)?;
        let mut geometry = geometry;
        if !triangles.is_empty() {
            geometry.append(&Geometry::from_triangles(&triangles));
        }
        drop(triangles);
        let kept = kept_triangles(geometry, materials.len() as u32, &mut warnings)?;
        let meshes = meshes
            .into_iter()
            .map(|tris| kept_triangles(tris, materials.len() as u32, &mut warnings))
            .collect::<Result<Vec<_>, _>>()?;
        if let Some(cap) = &triangle_capacity {
            // What `instanced` appends: the meshes with a face left.
            let stored = || meshes.iter().filter(|m| !m.is_empty());
            let faces = kept.len() + stored().map(Geometry::len).sum::<usize>();
            let vertices = kept.vertices.len() + stored().map(|m| m.vertices.len()).sum::<usize>();
            check_capacity(faces as u64, vertices as u64, cap)?;
        }
        let (names, materials): (Vec<String>, Vec<Material>) = materials.into_iter().unzip();
        let (bvh, mut triangles) = if kept.is_empty() {
            (None, kept)
        } else {
            let mut kept = kept;
            let bvh = Bvh::build_in_order(&mut kept);
            (Some(bvh), kept)
        };
        let own_triangles = triangles.len();
        let instances = instanced(meshes, &instances, &mut triangles)?;
        let mut scene = Scene {
            camera,
            materials,
            material_names: names,
            spheres,
            triangles,
            own_triangles,
            bvh,
            instances,
            lights: LightSet::default(),
            environment,
            environment_map: environment.and(environment_map),
            punctual_lights,
            warnings,
            studio: None,
            textures: Textures::default(),
            material_textures: Vec::new(),
            triangle_uvs: UvStore::default(),
            emissive_texel_means: Vec::new(),
            coverage: if coverage.iter().all(Coverage::is_opaque) {
                Vec::new()
            } else {
                coverage
            },
            triangle_colors,
            textures_off: BTreeMap::new(),
            environment_share: EnvironmentShare::default(),
            measured_share: None,
        };
        scene.lights = scene.build_lights();
        if scene.lights.is_empty() {
            return Err(SceneError::NoLight);
        }
        Ok(scene)
    }

    /// What light sampling reads: the surfaces and their materials.
    pub fn surfaces(&self) -> Surfaces<'_> {
        Surfaces {
            triangles: &self.triangles,
            spheres: &self.spheres,
            materials: &self.materials,
            punctual: &self.punctual_lights,
            environment: self.environment.map_or(Vec3::ZERO, |e| e.radiance),
            environment_map: self.environment_map.as_ref(),
            textures: &self.textures,
            material_textures: &self.material_textures,
            triangle_uvs: &self.triangle_uvs,
        }
    }

    /// The scattering models its materials use, one bit per
    /// [`crate::brdf::ModelKind`] tag, and [`GLTF_TRANSMISSION_FEATURE`]
    /// where a glTF material's transmission factor is above 0 (the GPU's `MODEL_KINDS`, on which
    /// its pipeline is specialised: no transmission code without a
    /// dielectric or a transmissive glTF material). A textured material
    /// shades with the model its
    /// [`crate::texture::MaterialTextures::model`] names
    /// (`textured_material`), which counts too: a scene built with the
    /// chapter's materials and textures mapped to glTF's BRDF rendered
    /// black on the GPU, its glTF code left out.
    pub fn model_kinds_mask(&self) -> u32 {
        let bit = |kind: u32, transmits: bool| {
            1 << kind
                | if transmits {
                    GLTF_TRANSMISSION_FEATURE
                } else {
                    0
                }
        };
        let own = self.materials.iter().fold(0, |mask, m| {
            // The factor, not τ: a texture may lower the metalness the
            // factor gives (glTF's default metallicFactor is 1), never
            // raise the transmission.
            let transmits = m.model.as_gltf_pbr().is_some_and(|g| g.transmission > 0.0);
            mask | bit(m.model.kind() as u32, transmits)
        });
        self.material_textures
            .iter()
            .filter(|mt| mt.is_textured())
            .fold(own, |mask, mt| {
                let transmits = mt.model == crate::brdf::MODEL_GLTF_PBR && mt.transmission > 0.0;
                mask | bit(mt.model, transmits)
            })
    }

    pub fn material_index(&self, name: &str) -> Option<usize> {
        self.material_names.iter().position(|n| n == name)
    }

    /// Replaces a material (as the inspector does) and rebuilds the light
    /// set, since the emission may have changed. A change that leaves the
    /// scene without light is refused and the old material kept.
    pub fn set_material(&mut self, index: usize, m: Material) -> Result<SceneChange, SceneError> {
        if let Some(field) = m.invalid_field() {
            return Err(SceneError::InvalidMaterial {
                name: self.material_names[index].clone(),
                field,
            });
        }
        let models = self.model_kinds_mask();
        let old = std::mem::replace(&mut self.materials[index], m);
        let lights = self.build_lights();
        if lights.is_empty() {
            self.materials[index] = old;
            self.lights = self.build_lights();
            return Err(SceneError::NoLight);
        }
        let change = SceneChange {
            material: Some(index),
            lights: LightsChange::between(&self.lights, &lights),
            models: self.model_kinds_mask() != models,
            ..SceneChange::NONE
        };
        self.lights = lights;
        Ok(change)
    }

    /// Replaces a textured material's factors and slots (the inspector's
    /// factor sliders and its textures-off toggle) with `m`, the material
    /// its factors give where a triangle has no UVs, and rebuilds the
    /// light set (an emissive factor or texture weighs its triangles). An
    /// invalid material, or a change that leaves no light, is refused and
    /// the old one kept.
    pub fn set_material_textures(
        &mut self,
        index: usize,
        mt: MaterialTextures,
        m: Material,
    ) -> Result<SceneChange, SceneError> {
        let old = std::mem::replace(&mut self.material_textures[index], mt);
        if old.slot(Slot::Emissive) != mt.slot(Slot::Emissive) {
            self.update_emissive_texel_means();
        }
        // The texel means do not touch the light set, so the change
        // set_material reports is against the light set before this edit.
        let result = self.set_material(index, m);
        if result.is_err() {
            self.material_textures[index] = old;
            if old.slot(Slot::Emissive) != mt.slot(Slot::Emissive) {
                self.update_emissive_texel_means();
            }
            self.lights = self.build_lights();
        }
        result
    }

    /// Material `index`'s glTF factors and slots, when it is edited by them:
    /// textured, or shown by its factors alone. An untextured material's
    /// [`MaterialTextures`] holds defaults, not its factors, so it has none.
    pub fn factor_textures(&self, index: usize) -> Option<&MaterialTextures> {
        self.material_textures
            .get(index)
            .filter(|mt| mt.is_textured() || self.textures_off.contains_key(&index))
    }

    /// Shows textured material `index` by its factors alone (`alone`),
    /// setting its slots aside ([`Scene::factors_alone`] lists them), or gives them
    /// back with its factors as they are now; the light set follows, as
    /// in [`Scene::set_material_textures`]. A material without slots to
    /// set aside or give back is left as it is.
    pub fn set_factors_alone(
        &mut self,
        index: usize,
        alone: bool,
    ) -> Result<SceneChange, SceneError> {
        let Some(&mt) = self.material_textures.get(index) else {
            return Ok(SceneChange::NONE);
        };
        let emission = self.materials[index].emission;
        if alone && mt.is_textured() {
            let off = mt.factors_alone();
            let change = self.set_material_textures(index, off, off.factor_material(emission))?;
            self.textures_off.insert(index, mt);
            Ok(change)
        } else if let Some(slots) = self.textures_off.get(&index).filter(|_| !alone) {
            let back = mt.with_slots_of(slots);
            let change = self.set_material_textures(index, back, back.factor_material(emission))?;
            self.textures_off.remove(&index);
            Ok(change)
        } else {
            Ok(SceneChange::NONE)
        }
    }

    /// Gives the scene its textures ([`crate::texture`]: the texels, one
    /// [`MaterialTextures`] per material, and the UVs whose blocks its
    /// triangles' [`Triangle::uvs`] name) and rebuilds the light set, since an
    /// emissive texture weighs its triangles as lights (and one whose
    /// texels are all black makes them none, which a warning names when
    /// no light is left).
    pub fn set_textures(
        &mut self,
        textures: Textures,
        material_textures: Vec<MaterialTextures>,
        triangle_uvs: UvStore,
    ) {
        self.textures = textures;
        self.material_textures = material_textures;
        self.triangle_uvs = triangle_uvs;
        self.update_emissive_texel_means();
        self.lights = self.build_lights();
        if self.lights.is_empty() {
            self.warnings.push(
                "the emissive textures are black wherever their materials emit, so nothing lights the scene: add an environment (--env) or lights".into(),
            );
        }
    }

    /// Turns the environment map about +Y by `rotate_deg` degrees; the
    /// map's new (cos, sin), or `None` when there is no map to turn. The
    /// map's sampler works in its own frame, so the light set stays.
    pub fn set_environment_rotation(&mut self, rotate_deg: f32) -> Option<[f32; 2]> {
        let map = self.environment_map.as_mut()?;
        map.set_rotation(rotate_deg);
        Some(map.rotation)
    }

    /// Gives the scene an environment, or replaces its own (`--env`, a
    /// `base` tweak's `[environment]`).
    pub fn set_environment(&mut self, env: Environment) -> Result<(), SceneError> {
        check_environment_radiance(env.radiance)?;
        self.environment_map = env.map;
        let radius = match self.environment {
            Some(e) => e.radius,
            None => self.bounding_radius(),
        };
        self.environment = Some(EnvironmentLight {
            radiance: env.radiance,
            radius,
        });
        self.lights = self.build_lights();
        if self.lights.is_empty() {
            return Err(SceneError::NoLight);
        }
        Ok(())
    }

    /// Sets the radiance of the scene's environment (a map's tint), as the
    /// inspector does, and rebuilds the light set, since the environment's
    /// power moves the light choice. A scene without an environment, an
    /// invalid radiance or one that leaves the scene without light is
    /// refused and the old radiance kept.
    pub fn set_environment_radiance(&mut self, radiance: Vec3) -> Result<SceneChange, SceneError> {
        check_environment_radiance(radiance)?;
        let Some(env) = self.environment.as_mut() else {
            return Err(SceneError::Invalid(
                "the scene has no environment to set the radiance of: give it one with --env or an [environment] table".into(),
            ));
        };
        let old = std::mem::replace(&mut env.radiance, radiance);
        let lights = self.build_lights();
        if lights.is_empty() {
            if let Some(env) = self.environment.as_mut() {
                env.radiance = old;
            }
            return Err(SceneError::NoLight);
        }
        let change = SceneChange {
            environment: true,
            lights: LightsChange::between(&self.lights, &lights),
            ..SceneChange::NONE
        };
        self.lights = lights;
        Ok(change)
    }

    /// Makes this copy of `source` follow an edit `source` reported as
    /// `change` (a renderer that holds its own copy of the document's
    /// scene, as the inspector's CPU backend does): the edited material,
    /// its factors and slots, the environment's radiance and the light
    /// set's probabilities are copied, nothing else. False, copying
    /// nothing, when emitters appeared or went: the triangles' and spheres'
    /// light indices moved, so the copy is to be made again.
    pub fn follow(&mut self, source: &Scene, change: &SceneChange) -> bool {
        if change.lights == LightsChange::Emitters {
            return false;
        }
        if let Some(i) = change.material {
            self.materials[i] = source.materials[i];
            if let (Some(mine), Some(theirs)) = (
                self.material_textures.get_mut(i),
                source.material_textures.get(i),
            ) {
                if mine.slot(Slot::Emissive) != theirs.slot(Slot::Emissive) {
                    self.emissive_texel_means
                        .clone_from(&source.emissive_texel_means);
                }
                *mine = *theirs;
            }
            self.textures_off.clone_from(&source.textures_off);
        }
        if change.environment {
            self.environment = source.environment;
        }
        if change.lights == LightsChange::Weights {
            self.lights.clone_from(&source.lights);
        }
        true
    }

    /// Takes the studio away (a `base` tweak brought light of its own): its
    /// two spheres, its warning, and its environment unless `keep_environment`
    /// (the tweak's replaced it). The scene must then still have light.
    pub fn remove_studio(&mut self, keep_environment: bool) -> Result<(), SceneError> {
        let Some(studio) = self.studio.take() else {
            return Ok(());
        };
        self.spheres
            .retain(|s| !studio.materials.contains(&s.material));
        if studio.environment && !keep_environment {
            self.environment = None;
            self.environment_map = None;
        }
        self.warnings.retain(|w| w != Studio::WARNING);
        self.lights = self.build_lights();
        if self.lights.is_empty() {
            return Err(SceneError::NoLight);
        }
        Ok(())
    }

    /// Chooses the environment for light samples as `share` says (the
    /// light set's probabilities, which both backends read, are rebuilt).
    pub fn set_environment_share(&mut self, share: EnvironmentShare) {
        self.environment_share = share;
        match share {
            EnvironmentShare::Auto => self.measure_environment_share(),
            _ => self.lights = self.build_lights(),
        }
    }

    pub fn environment_share(&self) -> EnvironmentShare {
        self.environment_share
    }

    /// Adds punctual lights (a `base` tweak's `[[lights]]`).
    pub fn add_punctual_lights(&mut self, lights: Vec<PunctualLight>) -> Result<(), SceneError> {
        if lights.is_empty() {
            return Ok(());
        }
        check_punctual_lights(&lights)?;
        self.punctual_lights.extend(lights);
        self.lights = self.build_lights();
        Ok(())
    }

    /// The radius of the sphere around the scene's bounds (1 without any):
    /// what an environment's and a directional light's power assume.
    fn bounding_radius(&self) -> f32 {
        self.bounding_sphere().map_or(1.0, |(_, r)| r)
    }

    /// Fills [`Scene::emissive_texel_means`] from the textures.
    fn update_emissive_texel_means(&mut self) {
        self.emissive_texel_means = self
            .triangles
            .faces
            .iter()
            .map(|t| match self.material_textures.get(t.material as usize) {
                Some(mt) if t.uvs != NO_UV => mean_emissive_texels(
                    &self.textures,
                    mt,
                    &self.triangle_uvs.row(t.uvs, mt.row(Slot::Emissive)),
                ),
                _ => Vec3::ONE,
            })
            .collect();
    }

    /// The mean radiance triangle `i` emits: its material's emission times
    /// its emissive texels' mean; none where no ray ever meets it
    /// ([`Coverage::is_invisible`]), so the light choice skips it.
    fn mean_triangle_emission(&self, i: usize) -> Vec3 {
        let m = self.triangles.faces[i].material as usize;
        if self.coverage.get(m).is_some_and(Coverage::is_invisible) {
            return Vec3::ZERO;
        }
        let e = self.materials[m].emission;
        e * self
            .emissive_texel_means
            .get(i)
            .copied()
            .unwrap_or(Vec3::ONE)
    }

    fn build_lights(&mut self) -> LightSet {
        let by_power = self.lights_by_power();
        self.with_share(by_power)
    }

    /// The lights chosen by power, `by_power`, with the environment's share
    /// [`Scene::environment_share`] asks for.
    fn with_share(&self, by_power: LightSet) -> LightSet {
        let share = match self.environment_share {
            // Until the pilot has measured it (once the scene is loaded,
            // [`Scene::measure_environment_share`]): by power.
            EnvironmentShare::Auto => match self.measured_share {
                Some(share) => share,
                None => return by_power,
            },
            EnvironmentShare::Half => 0.5,
            EnvironmentShare::Power => return by_power,
            EnvironmentShare::Fixed(p) => f64::from(p),
        };
        by_power.with_environment_share(share)
    }

    /// Measures [`EnvironmentShare::Auto`]'s share and rebuilds the
    /// lights with it: of the power share and the pilot's candidates
    /// ([`crate::integrator::PILOT_SHARES`]), the one whose pilot image has
    /// the least relative second moment
    /// ([`crate::integrator::pilot_relative_moment`]).
    /// The loader calls it once the scene is complete (textures, studio,
    /// environment, camera); edits keep the share it found.
    pub fn measure_environment_share(&mut self) {
        if self.environment.is_none() || self.lights.lights.len() < 2 {
            return;
        }
        let by_power = self.lights_by_power();
        let Some(env) = by_power.lights.get(by_power.environment as usize) else {
            return;
        };
        let shares: Vec<f64> = std::iter::once(f64::from(env.pmf))
            .chain(crate::integrator::PILOT_SHARES.map(f64::from))
            .collect();
        // The pilot traces the scene under each candidate table in turn;
        // the last line sets the one it keeps.
        let runs: Vec<_> = shares
            .iter()
            .map(|&share| {
                self.lights = by_power.with_environment_share(share);
                crate::integrator::pilot_pixel_moments(self)
            })
            .collect();
        let scores = crate::integrator::pilot_relative_moment(&runs);
        let best = (0..shares.len())
            .filter(|&k| scores[k].is_finite())
            .min_by(|&a, &b| scores[a].total_cmp(&scores[b]))
            .map_or(shares[0], |k| shares[k]);
        self.measured_share = Some(best);
        self.lights = self.with_share(by_power);
    }

    fn lights_by_power(&mut self) -> LightSet {
        let radius = match self.environment {
            Some(env) => env.radius,
            None => self.bounding_radius(),
        };
        // Instanced meshes are never lights (the loaders instance no
        // emissive mesh; docs/gltf.md, "Instancing").
        let emission: Vec<Vec3> = (0..self.own_triangles)
            .map(|i| self.mean_triangle_emission(i))
            .collect();
        let emitters = Emitters {
            triangle_emission: &emission,
            materials: &self.materials,
            environment: self.environment,
            environment_map: self.environment_map.as_ref(),
            punctual_lights: &self.punctual_lights,
            radius,
        };
        LightSet::build(
            &mut self.triangles,
            self.own_triangles,
            &mut self.spheres,
            &emitters,
        )
    }
}

/// What a scene is made of, before [`Scene::build`] validates it.
pub struct SceneParts {
    pub camera: Camera,
    pub materials: Vec<(String, Material)>,
    pub spheres: Vec<Sphere>,
    /// Triangles given one by one (each stored over three vertices of
    /// its own), after `geometry`'s.
    pub triangles: Vec<Triangle>,
    /// Triangles as faces over shared vertices.
    pub geometry: Geometry,
    pub environment: Option<EnvironmentLight>,
    pub environment_map: Option<EnvironmentMap>,
    pub punctual_lights: Vec<PunctualLight>,
    /// Per material (or empty: all opaque).
    pub coverage: Vec<Coverage>,
    pub triangle_colors: Vec<TriangleColors>,
    /// Instanced meshes, each's triangles in its own frame (wound for the
    /// sign of its instances' determinant).
    pub meshes: Vec<Geometry>,
    /// Instances: a mesh of `meshes` and its world transform.
    pub instances: Vec<(u32, Mat4)>,
    pub warnings: Vec<String>,
    /// The most triangles the renderer holds: more, once the degenerate
    /// ones are dropped, is refused before any BVH is built (the time of
    /// most of a large scene's load).
    pub triangle_capacity: Option<TriangleCapacity>,
}

impl SceneParts {
    /// A camera and nothing else.
    pub fn new(camera: Camera) -> Self {
        Self {
            camera,
            materials: Vec::new(),
            spheres: Vec::new(),
            triangles: Vec::new(),
            geometry: Geometry::default(),
            meshes: Vec::new(),
            instances: Vec::new(),
            environment: None,
            environment_map: None,
            punctual_lights: Vec::new(),
            coverage: Vec::new(),
            triangle_colors: Vec::new(),
            warnings: Vec::new(),
            triangle_capacity: None,
        }
    }
}

/// Refuses `faces` triangles over `vertices` vertices where `cap` holds
/// less than their GPU form: what they take, what holds less, and what to
/// do.
fn check_capacity(faces: u64, vertices: u64, cap: &TriangleCapacity) -> Result<(), SceneError> {
    let words = Geometry::gpu_words_of(faces, vertices);
    if words <= cap.words {
        return Ok(());
    }
    let mb = |words: u64| words.saturating_mul(16) as f64 / 1e6;
    Err(SceneError::Invalid(format!(
        "the scene stores {faces} triangles over {vertices} vertices ({:.1} MB as the GPU holds them), more than {} holds ({:.1} MB); render it with `--backend cpu`",
        mb(words),
        cap.holder,
        mb(cap.words),
    )))
}

/// The instanced meshes (validated as the scene's own triangles are)
/// appended to `triangles`, each in its own tree's order, and the top tree over
/// their instances; an instance of a mesh with no triangle left, or with
/// a singular transform (a zero scale), draws nothing and is dropped.
fn instanced(
    meshes: Vec<Geometry>,
    instances: &[(u32, Mat4)],
    triangles: &mut Geometry,
) -> Result<Option<Instances>, SceneError> {
    let mut index_of = vec![None; meshes.len()];
    let mut kept_meshes = Vec::new();
    for (m, mut kept) in meshes.into_iter().enumerate() {
        if kept.is_empty() {
            continue;
        }
        let bvh = Bvh::build_in_order(&mut kept);
        let first = triangles.len() as u32;
        triangles.append(&kept);
        index_of[m] = Some(kept_meshes.len() as u32);
        kept_meshes.push(InstancedMesh {
            first,
            count: kept.len() as u32,
            bvh,
        });
    }
    let mut placed = Vec::with_capacity(instances.len());
    for &(m, xf) in instances {
        let mesh = index_of.get(m as usize).copied().ok_or_else(|| {
            SceneError::Invalid(format!(
                "an instance draws mesh {m}, and there are {} instanced meshes",
                index_of.len()
            ))
        })?;
        if let Some(i) = mesh.and_then(|mesh| crate::instance::Instance::new(xf, mesh)) {
            placed.push(i);
        }
    }
    Ok(Instances::build(kept_meshes, placed, triangles))
}
