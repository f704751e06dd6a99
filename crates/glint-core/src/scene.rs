//! The scene a renderer sees: a camera, materials, spheres, triangles (with
//! a BVH only when there are triangles) and the emitters, all in flat
//! arrays of `#[repr(C)]` structs that the GPU uploads as they are.

use std::collections::BTreeMap;

use glam::Vec3;

use crate::brdf::Material;
use crate::bvh::Bvh;
use crate::camera::Camera;
use crate::error::SceneError;
pub use crate::geometry::{NO_LIGHT, NO_UV, Sphere, Triangle, TriangleUvs};
use crate::light::{
    Emitters, Environment, EnvironmentMap, EnvironmentSource, LightSet, PunctualLight, Surfaces,
};
use crate::metallic_roughness::textured_material;
use crate::ray::{Hit, HitKind, Ray, SurfacePoint, intersect_sphere};
use crate::texture::{
    MaterialTextures, NO_TEXTURE, SlotUvs, Textures, interpolate_uv, mean_emissive_texels,
    normal_mapped,
};
use glam::Vec4;

/// A scene ready to render. Built by [`Scene::new`], which validates it.
/// The name of the material that holds the environment's radiance.
pub const ENVIRONMENT_MATERIAL: &str = "glint-environment";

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

#[derive(Clone, Debug)]
pub struct Scene {
    pub camera: Camera,
    /// Materials with their names (for the inspector and for saving).
    pub materials: Vec<Material>,
    pub material_names: Vec<String>,
    pub spheres: Vec<Sphere>,
    /// Triangles in BVH order.
    pub triangles: Vec<Triangle>,
    /// `None` for a scene without triangles: no BVH is built.
    pub bvh: Option<Bvh>,
    pub lights: LightSet,
    /// The environment, if the scene has one: the material (used by no
    /// surface) whose emission is its radiance, and the bounding radius.
    pub environment: Option<EnvironmentSource>,
    /// The environment's image, when it has one (its material then tints
    /// it: the strength).
    pub environment_map: Option<EnvironmentMap>,
    /// Point, spot and directional lights (glTF's `KHR_lights_punctual`,
    /// a scene file's `[[lights]]`).
    pub punctual_lights: Vec<PunctualLight>,
    /// What the loader ignored or dropped, once per feature, by name.
    pub warnings: Vec<String>,
    /// Set when glint's studio lights the scene (it had no light of its
    /// own).
    pub studio: Option<Studio>,
    /// Textures ([`crate::texture`]); all three are empty for an untextured
    /// scene: then `material_textures` is empty, else one per material.
    pub textures: Textures,
    pub material_textures: Vec<MaterialTextures>,
    /// Indexed by [`Triangle::uvs`].
    pub triangle_uvs: Vec<TriangleUvs>,
    /// Per triangle, the mean of its emissive texture's RGB over it
    /// ([`mean_emissive_texels`]; 1 without one), which times its
    /// material's emission weighs it as a light. Kept so that an emission
    /// edit does not sample the textures again; empty when untextured.
    pub emissive_texel_means: Vec<Vec3>,
    /// Textured materials shown by their factors alone (the inspector's
    /// toggle, a tweak's `textures = false`): each one's slots, set aside
    /// for [`Scene::set_factors_alone`] to give back.
    pub textures_off: BTreeMap<usize, MaterialTextures>,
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

    /// [`Scene::new`] of all the parts: with an environment
    /// (`materials[env.material]`'s emission is its radiance, or the tint of
    /// `environment_map`) and punctual lights.
    pub fn build(parts: SceneParts) -> Result<Self, SceneError> {
        let SceneParts {
            camera,
            materials,
            spheres,
            triangles,
            environment,
            environment_map,
            punctual_lights,
            mut warnings,
        } = parts;
        check_punctual_lights(&punctual_lights)?;
        if let Some(env) = environment
            && (env.material as usize >= materials.len() || !(env.radius > 0.0))
        {
            return Err(SceneError::Invalid(format!(
                "the environment refers to material #{} of {} with scene radius {}",
                env.material,
                materials.len(),
                env.radius
            )));
        }
        check_materials(&materials, &mut warnings)?;
        check_spheres(&spheres, materials.len() as u32)?;
        let kept = kept_triangles(triangles, materials.len() as u32, &mut warnings)?;
        let (names, materials): (Vec<String>, Vec<Material>) = materials.into_iter().unzip();
        let (bvh, triangles) = if kept.is_empty() {
            (None, kept)
        } else {
            let (bvh, order) = Bvh::build(&kept);
            let ordered = order.iter().map(|&i| kept[i as usize]).collect();
            (Some(bvh), ordered)
        };
        let mut scene = Scene {
            camera,
            materials,
            material_names: names,
            spheres,
            triangles,
            bvh,
            lights: LightSet::default(),
            environment,
            environment_map: environment.and(environment_map),
            punctual_lights,
            warnings,
            studio: None,
            textures: Textures::default(),
            material_textures: Vec::new(),
            triangle_uvs: Vec::new(),
            emissive_texel_means: Vec::new(),
            textures_off: BTreeMap::new(),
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
            environment_map: self.environment_map.as_ref(),
            textures: &self.textures,
            material_textures: &self.material_textures,
            triangle_uvs: &self.triangle_uvs,
        }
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
        if old.emissive != mt.emissive {
            self.update_emissive_texel_means();
        }
        // The texel means do not touch the light set, so the change
        // set_material reports is against the light set before this edit.
        let result = self.set_material(index, m);
        if result.is_err() {
            self.material_textures[index] = old;
            if old.emissive != mt.emissive {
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
    /// setting its slots aside in [`Scene::textures_off`], or gives them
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
            let back = MaterialTextures {
                base_metallic: mt.base_metallic,
                f0_roughness: mt.f0_roughness,
                normal_scale: mt.normal_scale,
                ..*slots
            };
            let change = self.set_material_textures(index, back, back.factor_material(emission))?;
            self.textures_off.remove(&index);
            Ok(change)
        } else {
            Ok(SceneChange::NONE)
        }
    }

    /// Gives the scene its textures ([`crate::texture`]: the texels, one
    /// [`MaterialTextures`] per material, and the UVs its triangles'
    /// [`Triangle::uvs`] index) and rebuilds the light set, since an
    /// emissive texture weighs its triangles as lights (and one whose
    /// texels are all black makes them none, which a warning names when
    /// no light is left).
    pub fn set_textures(
        &mut self,
        textures: Textures,
        material_textures: Vec<MaterialTextures>,
        triangle_uvs: Vec<TriangleUvs>,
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

    /// Gives the scene an environment, or replaces its own (`--env`, a
    /// `base` tweak's `[environment]`).
    pub fn set_environment(&mut self, env: Environment) -> Result<(), SceneError> {
        let radiance = env.radiance;
        if !radiance.is_finite() || radiance.min_element() < 0.0 {
            return Err(SceneError::Invalid(format!(
                "environment radiance {radiance} must be finite and non-negative"
            )));
        }
        self.environment_map = env.map;
        let m = Material::emitter(radiance);
        match self.environment {
            Some(env) => self.materials[env.material as usize] = m,
            None => {
                let radius = self.bounding_radius();
                self.materials.push(m);
                self.material_names.push(ENVIRONMENT_MATERIAL.into());
                self.environment = Some(EnvironmentSource {
                    material: (self.materials.len() - 1) as u32,
                    radius,
                });
            }
        }
        self.lights = self.build_lights();
        if self.lights.is_empty() {
            return Err(SceneError::NoLight);
        }
        Ok(())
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
        crate::geometry::bounding_sphere(&self.triangles, &self.spheres).map_or(1.0, |(_, r)| r)
    }

    /// Fills [`Scene::emissive_texel_means`] from the textures.
    fn update_emissive_texel_means(&mut self) {
        self.emissive_texel_means = self
            .triangles
            .iter()
            .map(|t| match self.material_textures.get(t.material as usize) {
                Some(mt) if t.uvs != NO_UV => mean_emissive_texels(
                    &self.textures,
                    mt,
                    &self.triangle_uvs[t.uvs as usize].emissive,
                ),
                _ => Vec3::ONE,
            })
            .collect();
    }

    /// The mean radiance triangle `i` emits: its material's emission times
    /// its emissive texels' mean.
    fn mean_triangle_emission(&self, i: usize) -> Vec3 {
        let e = self.materials[self.triangles[i].material as usize].emission;
        e * self
            .emissive_texel_means
            .get(i)
            .copied()
            .unwrap_or(Vec3::ONE)
    }

    fn build_lights(&mut self) -> LightSet {
        let radius = match self.environment {
            Some(env) => env.radius,
            None => self.bounding_radius(),
        };
        let emission: Vec<Vec3> = (0..self.triangles.len())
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
        LightSet::build(&mut self.triangles, &mut self.spheres, &emitters)
    }
}

/// What an edit of a scene changed (its edit methods return it), for the
/// views that mirror the scene to apply: glint-gpu's
/// `GpuRenderer::apply`, which the inspector calls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SceneChange {
    /// The material (and its texture factors and slots) rewritten.
    pub material: Option<usize>,
    pub lights: LightsChange,
}

impl SceneChange {
    /// Nothing changed.
    pub const NONE: Self = Self {
        material: None,
        lights: LightsChange::Unchanged,
    };
}

/// How an edit changed the light set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightsChange {
    Unchanged,
    /// The same emitters (kinds and indices, so the triangles' and
    /// spheres' light indices stand) with other selection probabilities
    /// (an emission that moves the power-proportional choice).
    Weights,
    /// Emitters appeared or went: the triangles' light indices, and a
    /// pipeline specialised on the kinds present, are stale.
    Emitters,
}

impl LightsChange {
    /// The change from light set `before` to `after`.
    pub fn between(before: &LightSet, after: &LightSet) -> Self {
        if before.lights == after.lights {
            return Self::Unchanged;
        }
        let same_emitters = before.lights.len() == after.lights.len()
            && before
                .lights
                .iter()
                .zip(&after.lights)
                .all(|(a, b)| (a.kind, a.index) == (b.kind, b.index));
        if same_emitters {
            Self::Weights
        } else {
            Self::Emitters
        }
    }
}

/// What a scene is made of, before [`Scene::build`] validates it.
pub struct SceneParts {
    pub camera: Camera,
    pub materials: Vec<(String, Material)>,
    pub spheres: Vec<Sphere>,
    pub triangles: Vec<Triangle>,
    pub environment: Option<EnvironmentSource>,
    pub environment_map: Option<EnvironmentMap>,
    pub punctual_lights: Vec<PunctualLight>,
    pub warnings: Vec<String>,
}

impl SceneParts {
    /// A camera and nothing else.
    pub fn new(camera: Camera) -> Self {
        Self {
            camera,
            materials: Vec::new(),
            spheres: Vec::new(),
            triangles: Vec::new(),
            environment: None,
            environment_map: None,
            punctual_lights: Vec::new(),
            warnings: Vec::new(),
        }
    }
}

/// Refuses the first material with an unusable value, by name; notes the
/// values a model clamps.
fn check_materials(
    materials: &[(String, Material)],
    warnings: &mut Vec<String>,
) -> Result<(), SceneError> {
    for (name, m) in materials {
        if let Some(field) = m.invalid_field() {
            return Err(SceneError::InvalidMaterial {
                name: name.clone(),
                field,
            });
        }
        for note in m.clamp_notes() {
            warnings.push(format!("material '{name}': {note}"));
        }
    }
    Ok(())
}

/// Refuses a sphere with a non-finite centre, a radius not > 0, or a
/// material beyond the `n_mat` there are.
fn check_spheres(spheres: &[Sphere], n_mat: u32) -> Result<(), SceneError> {
    for s in spheres {
        let c = Vec3::from(s.center);
        if !c.is_finite() || !s.radius.is_finite() || s.radius <= 0.0 {
            return Err(SceneError::Invalid(format!(
                "sphere at {:?} with radius {}: the centre must be finite and the radius > 0",
                s.center, s.radius
            )));
        }
        if s.material >= n_mat {
            return Err(SceneError::Invalid(format!(
                "sphere refers to material #{} of {n_mat}",
                s.material
            )));
        }
    }
    Ok(())
}

/// The triangles with their vertex normals made unit (the face normal
/// where one is unusable), dropping the degenerate ones with a warning;
/// a non-finite vertex or a material beyond the `n_mat` there are is
/// refused.
fn kept_triangles(
    triangles: Vec<Triangle>,
    n_mat: u32,
    warnings: &mut Vec<String>,
) -> Result<Vec<Triangle>, SceneError> {
    let mut kept = Vec::with_capacity(triangles.len());
    let mut degenerate = 0usize;
    for t in triangles {
        let finite = t.vertices().iter().all(|p| p.is_finite());
        if !finite {
            return Err(SceneError::Invalid(format!(
                "a triangle has a non-finite vertex ({:?}, {:?}, {:?})",
                t.p0, t.p1, t.p2
            )));
        }
        if t.material >= n_mat {
            return Err(SceneError::Invalid(format!(
                "triangle refers to material #{} of {n_mat}",
                t.material
            )));
        }
        let an = t.area_normal();
        let scale = t
            .vertices()
            .iter()
            .map(|p| p.abs().max_element())
            .fold(1e-30f32, f32::max);
        if !(an.length() > 1e-12 * scale * scale) {
            degenerate += 1;
            continue;
        }
        let mut t = t;
        for n in [&mut t.n0, &mut t.n1, &mut t.n2] {
            let v = Vec3::from(*n);
            *n = if v.is_finite() && v.length_squared() > 0.0 {
                v.normalize()
            } else {
                an.normalize()
            }
            .into();
        }
        kept.push(t);
    }
    if degenerate > 0 {
        warnings.push(format!(
            "dropped {degenerate} zero-area or degenerate triangle(s)"
        ));
    }
    Ok(kept)
}

/// Refuses the first punctual light that is not valid, by its index.
fn check_punctual_lights(lights: &[PunctualLight]) -> Result<(), SceneError> {
    for (i, l) in lights.iter().enumerate() {
        if let Some(why) = l.invalid() {
            return Err(SceneError::Invalid(format!("punctual light #{i}: {why}")));
        }
    }
    Ok(())
}

/// Ray queries: the nearest hit (spheres by brute force, triangles through
/// the BVH), shadow tests and the surface point at a hit.
impl Scene {
    /// The nearest hit along `ray` in (t_min, t_max).
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        let mut t_best = t_max;
        for (i, s) in self.spheres.iter().enumerate() {
            if let Some(t) = intersect_sphere(ray, s, t_min, t_best) {
                t_best = t;
                best = Some(Hit {
                    t,
                    kind: HitKind::Sphere(i as u32),
                    b1: 0.0,
                    b2: 0.0,
                });
            }
        }
        if let Some(bvh) = &self.bvh
            && let Some(h) = bvh.intersect(ray, t_min, t_best)
        {
            best = Some(h);
        }
        best
    }

    /// Whether anything blocks the segment from `ray.origin` to distance `t_max`.
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        if self
            .spheres
            .iter()
            .any(|s| intersect_sphere(ray, s, t_min, t_max).is_some())
        {
            return true;
        }
        match &self.bvh {
            Some(bvh) => bvh.occluded(ray, t_min, t_max),
            None => false,
        }
    }

    /// The material at `hit` on a surface of material `material`: the
    /// stored one, or for a textured material on a triangle with texture
    /// coordinates, its factors times its texels at the hit's UVs
    /// ([`interpolate_uv`]).
    pub fn shading_material(&self, hit: &Hit, material: u32) -> Material {
        let m = self.materials[material as usize];
        let Some(mt) = self.material_textures.get(material as usize) else {
            return m;
        };
        let HitKind::Triangle(i) = hit.kind else {
            return m;
        };
        let t = &self.triangles[i as usize];
        if t.uvs == NO_UV || !mt.is_textured() {
            return m;
        }
        let uv = &self.triangle_uvs[t.uvs as usize];
        let b0 = 1.0 - hit.b1 - hit.b2;
        let at = |s: &[[f32; 2]; 3]| interpolate_uv(s, b0, hit.b1, hit.b2);
        let slots = SlotUvs {
            base_color: at(&uv.base_color),
            metallic_roughness: at(&uv.metallic_roughness),
            emissive: at(&uv.emissive),
            specular: at(&uv.specular),
            specular_color: at(&uv.specular_color),
        };
        textured_material(&self.textures, mt, &slots, m.emission)
    }

    /// The interpolated vertex normal `s` at `hit` on triangle `t`, bent by
    /// its material's normal texture when it has one ([`normal_mapped`]:
    /// the tangent interpolated like the normal, its handedness vertex
    /// 0's).
    fn mapped_normal(&self, t: &Triangle, hit: &Hit, s: Vec3, ng: Vec3) -> Vec3 {
        let Some(mt) = self.material_textures.get(t.material as usize) else {
            return s;
        };
        if t.uvs == NO_UV || mt.normal == NO_TEXTURE {
            return s;
        }
        let uv = &self.triangle_uvs[t.uvs as usize];
        let b0 = 1.0 - hit.b1 - hit.b2;
        let [t0, t1, t2] = uv.tangent.map(Vec4::from);
        let tangent =
            (t0.truncate() * b0 + t1.truncate() * hit.b1 + t2.truncate() * hit.b2).extend(t0.w);
        let uv_n = interpolate_uv(&uv.normal, b0, hit.b1, hit.b2);
        normal_mapped(&self.textures, mt, uv_n, s, tangent, ng)
    }

    pub fn surface(&self, ray: &Ray, hit: &Hit) -> SurfacePoint {
        let p = ray.origin + ray.dir * hit.t;
        match hit.kind {
            HitKind::Sphere(i) => {
                let s = &self.spheres[i as usize];
                let n = (p - Vec3::from(s.center)).normalize();
                SurfacePoint {
                    p,
                    ng: n,
                    ns: n,
                    material: s.material,
                    light: s.light,
                    double_sided: false,
                }
            }
            HitKind::Triangle(i) => {
                let t = &self.triangles[i as usize];
                let ng = t.area_normal().normalize();
                let b0 = 1.0 - hit.b1 - hit.b2;
                let s =
                    (Vec3::from(t.n0) * b0 + Vec3::from(t.n1) * hit.b1 + Vec3::from(t.n2) * hit.b2)
                        .try_normalize()
                        .unwrap_or(ng);
                let s = self.mapped_normal(t, hit, s, ng);
                let ns = if s.dot(ng) < 0.0 { -s } else { s };
                SurfacePoint {
                    p,
                    ng,
                    ns,
                    material: t.material,
                    light: t.light,
                    double_sided: t.double_sided != 0,
                }
            }
        }
    }
}
