//! Read access to a [`Scene`]'s state. The state itself is private: the
//! light set, the BVH order and the texel means depend on the materials,
//! triangles and textures, so every change goes through a method that keeps
//! them in step and says what changed (a [`super::SceneChange`]).

use crate::brdf::Material;
use crate::bvh::Bvh;
use crate::bvh::instances::Instances;
use crate::camera::Camera;
use crate::coverage::Coverage;
use crate::light::{EnvironmentLight, EnvironmentMap, LightSet, PunctualLight};
use crate::texture::{MaterialTextures, Textures};

use super::{Geometry, Scene, Sphere, Studio, TriangleColors, UvStore};

impl Scene {
    pub fn camera(&self) -> Camera {
        self.camera
    }

    /// The camera is the one part nothing else depends on.
    pub fn set_camera(&mut self, camera: Camera) {
        self.camera = camera;
    }

    /// By index; [`Scene::material_names`] names them.
    pub fn materials(&self) -> &[Material] {
        &self.materials
    }

    pub fn material_names(&self) -> &[String] {
        &self.material_names
    }

    pub fn spheres(&self) -> &[Sphere] {
        &self.spheres
    }

    /// In BVH order, as faces over shared vertices
    /// ([`Geometry::triangle`] gives one as a [`super::Triangle`]).
    pub fn triangles(&self) -> &Geometry {
        &self.triangles
    }

    /// The bytes the CPU holds of its triangles: the faces, the vertices
    /// and the trees over them (the scene's own and the instanced
    /// meshes', with the top tree), not the per-triangle texture
    /// coordinates and colours of textured meshes.
    pub fn triangle_bytes(&self) -> usize {
        self.triangles.bytes()
            + self.bvh.as_ref().map_or(0, |b| b.wide.bytes())
            + self.instances.as_ref().map_or(0, |i| {
                i.top.bytes() + i.meshes.iter().map(|m| m.bvh.wide.bytes()).sum::<usize>()
            })
    }

    /// The tree over the scene's own triangles; `None` without any.
    pub fn bvh(&self) -> Option<&Bvh> {
        self.bvh.as_ref()
    }

    /// How many of [`Scene::triangles`] are the scene's own, in world
    /// space; the rest are instanced meshes' ([`Scene::instances`]).
    pub fn own_triangles(&self) -> usize {
        self.own_triangles
    }

    /// The instanced meshes and their instances, if the scene has any.
    pub fn instances(&self) -> Option<&Instances> {
        self.instances.as_ref()
    }

    /// The triangles drawn: the scene's own, and each instance's mesh once
    /// per instance.
    pub fn drawn_triangles(&self) -> u64 {
        self.own_triangles as u64
            + self
                .instances
                .as_ref()
                .map_or(0, Instances::drawn_triangles)
    }

    /// The centre and radius of the sphere around the bounds of everything
    /// drawn (instances where they stand); `None` for an empty scene.
    pub fn bounding_sphere(&self) -> Option<(glam::Vec3, f32)> {
        let own = &self.triangles.faces[..self.own_triangles];
        let corners: Vec<glam::Vec3> = self
            .instances
            .iter()
            .flat_map(|i| &i.boxes)
            .flat_map(|b| [b.min.into(), b.max.into()])
            .collect();
        crate::geometry::bounding_sphere_of(own, &self.triangles, &self.spheres, &corners)
    }

    /// The emitters light sampling chooses from.
    pub fn lights(&self) -> &LightSet {
        &self.lights
    }

    /// The environment's light record, if the scene has one.
    pub fn environment(&self) -> Option<&EnvironmentLight> {
        self.environment.as_ref()
    }

    /// The environment's image, when it has one.
    pub fn environment_map(&self) -> Option<&EnvironmentMap> {
        self.environment_map.as_ref()
    }

    /// Point, spot and directional lights.
    pub fn punctual_lights(&self) -> &[PunctualLight] {
        &self.punctual_lights
    }

    /// What the loader ignored or dropped, once per feature, by name.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Adds a warning a caller's own choice brings (a loader option).
    pub fn warn(&mut self, warning: String) {
        self.warnings.push(warning);
    }

    /// Set when glint's studio lights the scene.
    pub fn studio(&self) -> Option<&Studio> {
        self.studio.as_ref()
    }

    pub(crate) fn set_studio(&mut self, studio: Option<Studio>) {
        self.studio = studio;
    }

    /// The texels of every texture ([`crate::texture`]).
    pub fn textures(&self) -> &Textures {
        &self.textures
    }

    /// One per material when the scene is textured, else empty.
    pub fn material_textures(&self) -> &[MaterialTextures] {
        &self.material_textures
    }

    /// Each textured triangle's block, at its [`Triangle::uvs`].
    pub fn triangle_uvs(&self) -> &UvStore {
        &self.triangle_uvs
    }

    /// Per material (glTF's `alphaMode`); empty when every one is opaque.
    pub fn coverage(&self) -> &[Coverage] {
        &self.coverage
    }

    /// Indexed by [`Triangle::colors`].
    pub fn triangle_colors(&self) -> &[TriangleColors] {
        &self.triangle_colors
    }

    /// Whether textured material `index` is shown by its factors alone
    /// ([`Scene::set_factors_alone`]).
    pub fn shows_factors_alone(&self, index: usize) -> bool {
        self.textures_off.contains_key(&index)
    }

    /// The materials shown by their factors alone, each with the texture
    /// slots set aside for [`Scene::set_factors_alone`] to give back.
    pub fn factors_alone(&self) -> impl Iterator<Item = (usize, &MaterialTextures)> + '_ {
        self.textures_off.iter().map(|(&i, mt)| (i, mt))
    }

    #[cfg(test)]
    pub(crate) fn lights_mut(&mut self) -> &mut LightSet {
        &mut self.lights
    }
}
