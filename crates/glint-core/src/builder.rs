//! What every scene loader (the TOML format, OBJ, glTF, the built-ins)
//! shares: where files come from, the load options, and the builder that
//! collects materials and primitives into a validated [`Scene`].

use std::path::PathBuf;

use glam::Vec3;
use rayon::prelude::*;

use crate::brdf::Material;
use crate::camera::Camera;
use crate::coverage::Coverage;
use crate::error::SceneError;
use crate::geometry::{
    FACE_CULLS_CAMERA, FACE_DOUBLE_SIDED, FACE_FLAT, Face, Geometry, NO_COLOR, NO_LIGHT, NO_UV,
    Sphere, Triangle, TriangleColors, TriangleUvs, UvStore, Vertex,
};
use crate::light::{Environment, EnvironmentLight, PunctualLight};
use crate::scene::{Scene, SceneParts, Studio};
use crate::texture::{MaterialTextures, TextureImage};

/// Where a scene's files come from: a directory on disk or the binary.
#[derive(Clone, Debug)]
pub enum Source {
    Dir(PathBuf),
    Builtin,
}

impl Source {
    pub(crate) fn read(&self, rel: &str) -> Result<(Vec<u8>, Option<PathBuf>), SceneError> {
        match self {
            Source::Dir(dir) => {
                let p = dir.join(rel);
                let bytes = std::fs::read(&p).map_err(|error| SceneError::Io {
                    path: p.clone(),
                    error,
                })?;
                Ok((bytes, Some(p)))
            }
            Source::Builtin => crate::builtin::file(rel)
                .map(|b| (b.to_vec(), None))
                .ok_or_else(|| {
                    SceneError::Invalid(format!("built-in scene refers to a missing file '{rel}'"))
                }),
        }
    }
}

/// Options of [`crate::io::load_scene`].
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// The glTF camera (node or camera name) to use; the first by default;
    /// [`AUTO_CAMERA`] frames the scene's bounds instead.
    pub camera: Option<String>,
    /// The environment: the scene's own by default (`--env`).
    pub environment: EnvironmentChoice,
    /// The glTF scene to load (`--scene N`); the file's default by default.
    pub scene: Option<usize>,
    /// Which glTF meshes drawn more than once are stored once and
    /// instanced (`--instancing`).
    pub instancing: Instancing,
    /// The BRDF glTF materials render with (`--gltf-brdf`).
    pub gltf_brdf: GltfBrdf,
    /// The most geometry the renderer can hold (the GPU's bindings): a
    /// glTF scene that stores more is refused once its triangles are made,
    /// before its BVH is built ([`SceneParts::triangle_capacity`]).
    pub triangle_capacity: Option<TriangleCapacity>,
}

/// How much geometry a renderer holds, and what holds it (for the error
/// that refuses a larger scene).
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleCapacity {
    /// The 16-byte words of the GPU's form of the triangles
    /// ([`crate::geometry::Geometry::gpu_words`]) it holds.
    pub words: u64,
    /// What holds them, as the error names it: "the GPU adapter 'X' (four
    /// storage bindings of 128 MiB)".
    pub holder: String,
}

/// The BRDF a glTF asset's metallic-roughness materials render with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GltfBrdf {
    /// glTF 2.0's own: GGX, the height-correlated Smith visibility and
    /// the metallic mix of its Appendix B ([`crate::brdf::GltfPbr`]).
    #[default]
    Ggx,
    /// The chapter's Cook–Torrance with the Phong NDF, through Walter's
    /// Beckmann-to-Phong map ([`crate::metallic_roughness`]), for comparison.
    Phong,
}

impl GltfBrdf {
    pub const ALL: [GltfBrdf; 2] = [GltfBrdf::Ggx, GltfBrdf::Phong];

    /// The name `--gltf-brdf` takes.
    pub fn name(self) -> &'static str {
        match self {
            GltfBrdf::Ggx => "ggx",
            GltfBrdf::Phong => "phong",
        }
    }

    /// The model its materials are.
    pub fn model(self) -> crate::brdf::ModelKind {
        match self {
            GltfBrdf::Ggx => crate::brdf::ModelKind::GltfPbr,
            GltfBrdf::Phong => crate::brdf::ModelKind::CookTorrance,
        }
    }
}

/// Which meshes drawn more than once are stored once, under a two-level
/// BVH ([`crate::bvh::instances`]), rather than flattened into a copy per
/// draw.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Instancing {
    /// Where flattening would copy at least [`INSTANCING_MIN_COPIES`]
    /// triangles: a mesh whose copies cost memory is stored once, and a
    /// small one drawn a few times is flattened, since a ray pays for each
    /// instance it enters (docs/performance.md, "Instancing").
    #[default]
    Auto,
    /// Every mesh drawn more than once.
    Always,
    /// None: every draw is flattened into world-space triangles.
    Never,
}

/// The triangle copies (`triangles × (draws − 1)`) from which
/// [`Instancing::Auto`] stores a mesh once: 65,536 copies are about 25 MB
/// on the CPU (~380 bytes a triangle with its BVH share).
pub const INSTANCING_MIN_COPIES: u64 = 1 << 16;

impl Instancing {
    /// Whether a mesh of `triangles` drawn `draws` times is instanced.
    pub fn instances(self, triangles: u64, draws: u64) -> bool {
        draws > 1
            && match self {
                Instancing::Auto => triangles * (draws - 1) >= INSTANCING_MIN_COPIES,
                Instancing::Always => true,
                Instancing::Never => false,
            }
    }
}

impl LoadOptions {
    /// The scene's own lights and emitters alone, no environment (`--env
    /// none`).
    pub fn own_light() -> Self {
        Self {
            environment: EnvironmentChoice::None,
            ..Self::default()
        }
    }
}

/// Which environment lights a loaded scene (`--env`).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum EnvironmentChoice {
    /// The scene's own: a scene file's `[environment]`; for a glTF file,
    /// glint's studio environment ([`crate::light::studio`]), since glTF
    /// assets are made for viewers that always light them with one, and
    /// the asset's own lights and emitters add to it. Built-in scenes and
    /// OBJ files have none unless they name one.
    #[default]
    Own,
    /// None at all: the scene's own lights and emitters alone (`--env
    /// none`), or glint's studio rig when it has no light.
    None,
    /// This one instead of the scene's own (`--env FILE|R,G,B|studio`).
    Replace(Environment),
}

/// Geometry and materials collected while building a scene.
#[derive(Default)]
pub(crate) struct Builder {
    pub materials: Vec<(String, Material)>,
    pub double_sided: Vec<bool>,
    /// Per material: whether camera rays pass through its back faces
    /// ([`Triangle::culls_camera_ray`]; glTF's single-sided materials).
    pub camera_culls_back: Vec<bool>,
    /// Per material: its coverage (glTF's `alphaMode`).
    pub coverage: Vec<Coverage>,
    /// The triangles, as faces over shared vertices.
    pub geometry: Geometry,
    pub spheres: Vec<Sphere>,
    /// The environment, when the scene has one.
    pub environment: Option<Environment>,
    pub punctual_lights: Vec<PunctualLight>,
    pub warnings: Vec<String>,
    /// Decoded textures, packed into `Scene::textures` by `finish`.
    pub texture_images: Vec<TextureImage>,
    /// Per material: its glTF inputs and texture slots, if it has any.
    pub material_textures: Vec<Option<MaterialTextures>>,
    pub triangle_uvs: UvStore,
    pub triangle_colors: Vec<TriangleColors>,
    /// Instanced meshes, in their own frames ([`SceneParts::meshes`]).
    pub meshes: Vec<Geometry>,
    /// Their instances: a mesh and its world transform.
    pub instances: Vec<(u32, glam::Mat4)>,
    /// [`SceneParts::triangle_capacity`].
    pub triangle_capacity: Option<TriangleCapacity>,
}

impl Builder {
    pub fn add_material(&mut self, name: String, m: Material, double_sided: bool) -> u32 {
        self.materials.push((name, m));
        self.double_sided.push(double_sided);
        self.camera_culls_back.push(false);
        self.coverage.push(Coverage::OPAQUE);
        self.material_textures.push(None);
        (self.materials.len() - 1) as u32
    }

    pub fn warn_once(&mut self, w: String) {
        if !self.warnings.contains(&w) {
            self.warnings.push(w);
        }
    }

    /// Room for `faces` more triangles over `vertices` more vertices (a
    /// loader that knows its counts pushes a large mesh without copying
    /// the arrays as they grow). A larger array is a new one (at least
    /// twice the old), advised onto huge pages ([`crate::huge_pages`])
    /// before the old one is moved in. Room that cannot be had is not
    /// reserved: the counts may be estimates from a file's, and the pushes
    /// meet the real limit.
    pub fn reserve_geometry(&mut self, faces: usize, vertices: usize) {
        reserve_huge(&mut self.geometry.faces, faces);
        reserve_huge(&mut self.geometry.vertices, vertices);
    }

    pub fn push_triangle(&mut self, p: [Vec3; 3], n: Option<[Vec3; 3]>, material: u32) {
        let t = self.triangle(p, n, material);
        self.geometry.push(&t);
    }

    /// Appends vertices made on several threads, in their order; returns
    /// the first one's index, which faces over them count from.
    pub fn push_vertices(&mut self, vertices: impl IndexedParallelIterator<Item = Vertex>) -> u32 {
        let base = self.geometry.vertices.len() as u32;
        self.geometry.vertices.par_extend(vertices);
        base
    }

    /// Appends faces of `material` over the vertices their indices name
    /// (made on several threads, in their order), with its faces' rules;
    /// `flat` ones ([`FACE_FLAT`]) where the mesh has no normals.
    pub fn push_faces(
        &mut self,
        faces: impl IndexedParallelIterator<Item = [u32; 3]>,
        material: u32,
        flat: bool,
    ) {
        let face = self.face_of(material, flat);
        self.geometry
            .faces
            .par_extend(faces.map(|v| Face { v, ..face }));
    }

    /// A face of `material` over vertices `v`, with texture coordinates:
    /// the first `rows` of `uvs` and, with `tangents`, its tangents
    /// ([`UvStore::push`]).
    pub fn push_face_with_uvs(
        &mut self,
        v: [u32; 3],
        uvs: &TriangleUvs,
        (rows, tangents): (usize, bool),
        material: u32,
        flat: bool,
    ) {
        let face = Face {
            v,
            uvs: self.triangle_uvs.push(uvs, rows, tangents),
            ..self.face_of(material, flat)
        };
        self.geometry.faces.push(face);
    }

    /// Gives the last triangle pushed its vertex colours.
    pub fn color_last_triangle(&mut self, colors: TriangleColors) {
        if let Some(f) = self.geometry.faces.last_mut() {
            f.colors = self.triangle_colors.len() as u32;
            self.triangle_colors.push(colors);
        }
    }

    /// A triangle of `material`, with its faces' rules.
    fn triangle(&self, p: [Vec3; 3], n: Option<[Vec3; 3]>, material: u32) -> Triangle {
        let m = material as usize;
        let mut t = Triangle::new(p, n, material, self.double_sided[m]);
        t.camera_culls_back = u32::from(self.camera_culls_back[m]);
        t
    }

    /// A face of `material` (over vertex 0), with its faces' rules (the
    /// ones [`Builder::triangle`] gives a triangle), flat or not.
    fn face_of(&self, material: u32, flat: bool) -> Face {
        let m = material as usize;
        let flag = |on: bool, bit: u32| if on { bit } else { 0 };
        Face {
            v: [0; 3],
            material,
            light: NO_LIGHT,
            uvs: NO_UV,
            colors: NO_COLOR,
            flags: flag(self.double_sided[m], FACE_DOUBLE_SIDED)
                | flag(self.camera_culls_back[m], FACE_CULLS_CAMERA)
                | flag(flat, FACE_FLAT),
        }
    }

    /// The validated scene. Without a camera the scene's bounds are framed
    /// ([`framing_camera`]); without an emitter it is lit by the studio rig
    /// ([`Builder::add_studio_lights`]); each says so in a warning.
    pub fn finish(mut self, camera: Option<Camera>) -> Result<Scene, SceneError> {
        let bounds = self.bounding_sphere();
        let camera = match (camera, bounds) {
            (Some(c), _) => c,
            (None, Some((c, r))) => {
                self.warnings.push(format!(
                    "no camera in the scene: framing its bounds from +Z with a {AUTO_YFOV_DEG}° field of view (add a [camera] table, or pick a glTF camera with --camera NAME)"
                ));
                framing_camera(c, r).ok_or_else(|| {
                    SceneError::Invalid(format!(
                        "cannot frame the scene: its bounds (centre {c}, radius {r:e}) are too large; add a [camera] table"
                    ))
                })?
            }
            (None, None) => return Err(SceneError::NoCamera),
        };
        if self.geometry.is_empty() && self.instances.is_empty() && self.spheres.is_empty() {
            return Err(SceneError::Invalid(
                "the scene has no geometry (no triangles or spheres): nothing to render".into(),
            ));
        }
        let mut studio = None;
        if let Some((c, r)) = bounds.filter(|_| !self.has_emitter()) {
            let environment = self.environment.is_none();
            let materials = self.add_studio_lights(c, r);
            self.warnings.push(Studio::WARNING.into());
            studio = Some(Studio {
                materials,
                environment,
            });
        }
        let (environment, map) = match (self.environment.take(), bounds) {
            (Some(env), Some((_, r))) => {
                let light = EnvironmentLight {
                    radiance: env.radiance,
                    radius: r,
                };
                (Some(light), env.map)
            }
            _ => (None, None),
        };
        let (textures, texture_warnings) = crate::texture::pack(
            std::mem::take(&mut self.texture_images),
            crate::texture::MAX_TEXEL_BYTES,
        );
        self.warnings.extend(texture_warnings);
        let material_textures: Vec<MaterialTextures> = if textures.is_empty() {
            Vec::new()
        } else {
            self.material_textures
                .iter()
                .map(|m| m.unwrap_or_default())
                .collect()
        };
        let triangle_uvs = std::mem::take(&mut self.triangle_uvs);
        let mut scene = Scene::build(SceneParts {
            materials: self.materials,
            spheres: self.spheres,
            geometry: self.geometry,
            environment,
            environment_map: map,
            punctual_lights: self.punctual_lights,
            coverage: self.coverage,
            triangle_colors: std::mem::take(&mut self.triangle_colors),
            meshes: self.meshes,
            instances: self.instances,
            warnings: self.warnings,
            triangle_capacity: self.triangle_capacity,
            ..SceneParts::new(camera)
        })?;
        scene.set_studio(studio);
        if !textures.is_empty() {
            scene.set_textures(textures, material_textures, triangle_uvs);
        }
        Ok(scene)
    }

    /// Whether some primitive's material, the environment or a punctual light emits.
    pub(crate) fn has_emitter(&self) -> bool {
        let emits = |m: u32| self.materials[m as usize].1.emission.max_element() > 0.0;
        self.environment
            .as_ref()
            .is_some_and(|e| e.radiance.max_element() > 0.0)
            || self
                .punctual_lights
                .iter()
                .any(|l| Vec3::from(l.intensity).max_element() > 0.0)
            || self.geometry.faces.iter().any(|f| emits(f.material))
            || self
                .meshes
                .iter()
                .flat_map(|m| &m.faces)
                .any(|f| emits(f.material))
            || self.spheres.iter().any(|s| emits(s.material))
    }

    /// The bounds of everything drawn: instanced meshes' vertices where
    /// their instances place them.
    fn bounding_sphere(&self) -> Option<(Vec3, f32)> {
        // The box of the placed vertices, without holding them: each
        // mesh's vertices once, through each of its instances.
        let points: Vec<Vec<Vec3>> = self
            .meshes
            .iter()
            .map(|m| m.referenced_positions(0..m.len()))
            .collect();
        let (lo, hi) = self
            .instances
            .iter()
            .flat_map(|(m, xf)| points[*m as usize].iter().map(|&p| xf.transform_point3(p)))
            .filter(|p| p.is_finite())
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p), hi.max(p))
            });
        let corners: &[Vec3] = if self.instances.is_empty() {
            &[]
        } else {
            &[lo, hi]
        };
        let g = &self.geometry;
        crate::geometry::bounding_sphere_of(&g.faces, g, &self.spheres, corners)
    }

    /// glint's studio for a scene without light: a key sphere light up and
    /// to the left of the framing camera, and a fill from the right at a
    /// third of its radiance, both of radius `r` at `4r` from the centre
    /// (outside the bounds and the 45° view), under a dim grey environment
    /// ([`STUDIO_ENVIRONMENT`]) unless the scene has one. A sphere of radiance `L`,
    /// radius `R` at distance `D` gives `E = π·L·(R/D)²` (Lambertian
    /// source), so the key's L = 16 gives the centre `E = π`: a white
    /// diffuse surface facing it shows radiance ≈ its albedo.
    /// Returns the two lights' materials.
    pub fn add_studio_lights(&mut self, c: Vec3, r: f32) -> [u32; 2] {
        let mut materials = [0; 2];
        for (k, (name, dir, radiance)) in [
            (
                STUDIO_LIGHTS[0],
                Vec3::new(-1.0, 1.2, 1.3),
                STUDIO_KEY_RADIANCE,
            ),
            (
                STUDIO_LIGHTS[1],
                Vec3::new(1.2, 0.3, 1.0),
                STUDIO_KEY_RADIANCE / 3.0,
            ),
        ]
        .into_iter()
        .enumerate()
        {
            let m = Material::emitter(Vec3::splat(radiance));
            let material = self.add_material(name.into(), m, false);
            materials[k] = material;
            self.spheres.push(Sphere {
                center: (c + 4.0 * r * dir.normalize()).into(),
                radius: r,
                material,
                ..Default::default()
            });
        }
        self.environment
            .get_or_insert(Environment::constant(Vec3::splat(STUDIO_ENVIRONMENT)));
        materials
    }
}

/// The materials of the studio's key and fill lights.
pub const STUDIO_LIGHTS: [&str; 2] = ["glint-studio-key", "glint-studio-fill"];

/// The `--camera` name that asks for the framing camera.
pub const AUTO_CAMERA: &str = "auto";

/// The vertical field of view of a framed scene (the Khronos glTF sample
/// viewer's default).
pub const AUTO_YFOV_DEG: f32 = 45.0;

/// The studio's environment radiance: a dim grey that lifts the shadows to
/// a tenth of the key-lit albedo and gives metals something to reflect.
pub const STUDIO_ENVIRONMENT: f32 = 0.1;

/// The radiance of the studio's key light ([`Builder::add_studio_lights`]).
pub const STUDIO_KEY_RADIANCE: f32 = 16.0;

/// A camera looking along −Z at `center`, from the distance at which the
/// sphere of `radius` just fits the vertical field of view
/// ([`AUTO_YFOV_DEG`]): `d = r / sin(fov/2)`; aspect 4:3. `None` when
/// that distance overflows f32.
pub fn framing_camera(center: Vec3, radius: f32) -> Option<Camera> {
    let yfov = AUTO_YFOV_DEG.to_radians();
    let position = center + Vec3::new(0.0, 0.0, radius / (0.5 * yfov).sin());
    if !position.is_finite() {
        return None;
    }
    Camera::look_at(position, center, Vec3::Y, yfov, 4.0 / 3.0)
}

/// [`Builder::reserve_geometry`] of one array.
fn reserve_huge<T>(v: &mut Vec<T>, n: usize) {
    let len = v.len();
    if v.capacity() - len >= n {
        return;
    }
    let room = len.saturating_add(n).max(v.capacity().saturating_mul(2));
    if let Some(mut grown) = crate::huge_pages::try_with_capacity(room) {
        grown.append(v);
        *v = grown;
    }
}

#[cfg(test)]
mod tests {
    use super::{Builder, INSTANCING_MIN_COPIES, Instancing};
    use glam::Vec3;

    /// Room reserved from a file's counts, which a file can inflate, is
    /// skipped where it cannot be had (64 TiB of triangles here), and
    /// the builder goes on; room that can be had keeps what was pushed,
    /// in order, and grows at least twofold.
    #[test]
    fn reserving_triangles_never_aborts_and_keeps_them() {
        let mut b = Builder::default();
        let m = b.add_material("m".into(), crate::brdf::Material::default(), false);
        let tri = |k: f32| [Vec3::ZERO, Vec3::X, Vec3::new(0.0, k, 1.0)];
        b.push_triangle(tri(1.0), None, m);
        let huge = (1usize << 46) / size_of::<crate::geometry::Face>();
        b.reserve_geometry(huge, huge);
        assert_eq!(b.geometry.len(), 1);
        b.reserve_geometry(10, 30);
        let cap = b.geometry.faces.capacity();
        assert!(cap >= 11 && b.geometry.vertices.capacity() >= 33);
        b.reserve_geometry(cap, 0);
        assert!(b.geometry.faces.capacity() >= 2 * cap);
        b.push_triangle(tri(2.0), None, m);
        let ys: Vec<f32> = b.geometry.triangles().map(|t| t.p2[1]).collect();
        assert_eq!(ys, [1.0, 2.0]);
    }

    /// `Auto` instances a mesh where flattening would copy at least
    /// 65,536 triangles (SimpleInstancing's 12-triangle cube drawn 125 times
    /// is flattened, docs/performance.md's grid of 500 spheres of 19,320
    /// is not); no mode instances a mesh drawn once.
    #[test]
    fn auto_instancing_stores_once_what_copies_would_cost() {
        assert_eq!(INSTANCING_MIN_COPIES, 65_536);
        let auto = Instancing::Auto;
        assert!(!auto.instances(12, 125));
        assert!(auto.instances(19_320, 500));
        assert!(auto.instances(65_536, 2) && !auto.instances(65_535, 2));
        assert!(Instancing::Always.instances(1, 2) && !Instancing::Always.instances(1 << 20, 1));
        assert!(!Instancing::Never.instances(1 << 20, 100));
    }

    use super::*;

    /// A unit cube's corners, off the origin: the bounding box is the cube.
    fn cube_corners() -> Vec<Vec3> {
        (0..8)
            .map(|k| {
                Vec3::new(3.0, -1.0, 2.0)
                    + Vec3::new((k & 1) as f32, ((k >> 1) & 1) as f32, ((k >> 2) & 1) as f32)
            })
            .collect()
    }

    /// Every point of the bounds is inside the framed view: its angle off
    /// the camera's axis is within half the field of view, with margin to
    /// spare only for the corners (they lie on the bounding sphere). With
    /// `d = r / tan(fov/2)` instead of `r / sin(fov/2)` the nearest corners
    /// fall outside.
    #[test]
    fn framing_fits_the_bounds_in_the_view() {
        let mut b = Builder::default();
        let m = b.add_material("m".into(), Material::default(), false);
        let c = cube_corners();
        for w in c.windows(3) {
            b.push_triangle([w[0], w[1], w[2]], None, m);
        }
        let (centre, r) = b.bounding_sphere().expect("bounds");
        assert!((centre - Vec3::new(3.5, -0.5, 2.5)).length() < 1e-6);
        assert!((r - 0.5 * 3f32.sqrt()).abs() < 1e-6);
        let cam = framing_camera(centre, r).expect("camera");
        assert!((cam.forward - -Vec3::Z).length() < 1e-6, "looks along -Z");
        let half = 0.5 * cam.yfov;
        for p in c {
            let off_axis = (p - cam.position).normalize().dot(cam.forward).acos();
            assert!(
                off_axis <= half + 1e-5,
                "{p} is {off_axis} off axis, fov/2 = {half}"
            );
        }
    }

    /// A scene with no emitter gets the key and the fill: two sphere lights
    /// of unequal power outside the bounds, said in a warning; a scene
    /// with an emitter gets none.
    #[test]
    fn studio_lights_only_an_unlit_scene() {
        let build = |emission: f32| {
            let mut b = Builder::default();
            let m = Material::cook_torrance(Vec3::splat(0.5), Vec3::ZERO, 1.0)
                .with_emission(Vec3::splat(emission));
            let m = b.add_material("m".into(), m, false);
            let c = cube_corners();
            for w in c.windows(3) {
                b.push_triangle([w[0], w[1], w[2]], None, m);
            }
            b.finish(None).expect("scene")
        };
        let lit = build(1.0);
        assert!(lit.material_index("glint-studio-key").is_none());
        assert!(!lit.warnings().iter().any(|w| w.contains("studio")));
        let unlit = build(0.0);
        assert!(
            unlit
                .warnings()
                .iter()
                .any(|w| w.contains("lit by glint's studio")),
            "{:?}",
            unlit.warnings()
        );
        let lights = &unlit.lights().lights;
        assert_eq!(lights.len(), 3, "key, fill, environment");
        // Powers up to π: the key 16·4πr², the fill a third of it, the
        // environment 0.1·4πr² (r the bounding radius for all three).
        let total = 16.0 + 16.0 / 3.0 + STUDIO_ENVIRONMENT;
        let want = [16.0, 16.0 / 3.0, STUDIO_ENVIRONMENT].map(|p| p / total);
        for (l, w) in lights.iter().zip(want) {
            assert!((l.pmf - w).abs() < 1e-5, "{lights:?}");
        }
        assert_eq!(unlit.lights().environment, 2);
        for s in unlit.spheres() {
            let d = (Vec3::from(s.center) - Vec3::new(3.5, -0.5, 2.5)).length();
            assert!(
                d - s.radius > 0.5 * 3f32.sqrt(),
                "a studio light overlaps the bounds"
            );
        }
    }
}
