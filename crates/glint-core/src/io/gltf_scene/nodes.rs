//! The node hierarchy of the chosen scene: world transforms (world =
//! parent · T·R·S), perspective cameras, meshes (once per instance of
//! `EXT_mesh_gpu_instancing`) and punctual lights.

use std::collections::HashMap;

use glam::{Mat4, Vec3};

use super::instancing::{draws as draws_of, instance_transforms};
use super::lights::punctual_light;
use super::material::map_material;
use super::mesh::Primitive;
use super::textures::TextureLoader;
use super::validate::{check_material_ranges, check_node_rotation, check_perspective, label};
use super::{SUPPORTED_EXTENSIONS, gerr, report_ignored};
use crate::brdf::{GltfPbr, Material, Model};
use crate::builder::{AUTO_CAMERA, Builder, GltfBrdf, Instancing, Source};
use crate::camera::Camera;
use crate::error::SceneError;
use crate::texture::{SLOTS, TextureRef};
use crate::transform::MeshTransform;

/// How a document is appended: under a transform (a scene file's mesh
/// transform), with one material for every primitive instead of the
/// file's (a scene file's `material`), and which of its scenes (the
/// file's default otherwise).
pub(super) struct Append {
    pub xf: Mat4,
    pub override_mat: Option<u32>,
    pub scene: Option<usize>,
    /// Which meshes drawn more than once are stored once and instanced.
    pub instancing: Instancing,
    /// The BRDF glTF's materials map onto.
    pub brdf: GltfBrdf,
}

/// A document being appended to a builder.
struct DocumentImport<'a> {
    doc: &'a gltf::Document,
    buffers: &'a [gltf::buffer::Data],
    path: &'a str,
    override_mat: Option<u32>,
    /// The BRDF glTF's materials map onto.
    brdf: GltfBrdf,
    /// Per glTF material: its builder id and its slots' UV sets and
    /// transforms (empty under an override).
    materials: Vec<(u32, Option<[TextureRef; SLOTS]>)>,
    /// The spec's default material, added when a primitive has none.
    default_mat: Option<u32>,
    /// The perspective cameras met, by name.
    cameras: Vec<(String, Camera)>,
    /// Per glTF mesh: whether it is instanced ([`Instancing::instances`]
    /// of its triangles and how many times the nodes draw it).
    instance: Vec<bool>,
    /// Per glTF mesh and the sign of the determinant (mirrored or not):
    /// its instanced mesh in the builder, or `None` where it is flattened
    /// (a mesh that emits: instanced meshes are never lights).
    instanced: HashMap<(usize, bool), Option<u32>>,
    /// Per glTF mesh: how many nodes are left to draw it. A mesh several
    /// nodes draw as copies has its primitives read once, kept in `read`
    /// until the last of them (its accessors decoded and its MikkTSpace
    /// tangents built once, not once a node); an instanced mesh is read
    /// once anyway, and kept by no one.
    nodes_left: Vec<u32>,
    read: HashMap<(usize, usize), std::rc::Rc<Primitive>>,
}

/// Appends the chosen scene of `doc` to `b`; returns its perspective
/// cameras by name, in the order the traversal meets them.
pub(super) fn append_document(
    doc: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    source: &Source,
    path: &str,
    append: &Append,
    b: &mut Builder,
) -> Result<Vec<(String, Camera)>, SceneError> {
    for ext in doc.extensions_used() {
        if !SUPPORTED_EXTENSIONS.contains(&ext) {
            b.warn_once(format!(
                "{path}: extension {ext} is not supported and is ignored"
            ));
        }
    }
    let base = match source {
        Source::Dir(d) => Some(d.as_path()),
        Source::Builtin => None,
    };
    let mut loader = TextureLoader::new(buffers, base, path);
    let (instance, (faces, vertices)) = instanced_meshes(doc, append.instancing);
    let mut nodes_left = vec![0u32; doc.meshes().len()];
    for mesh in doc.nodes().filter_map(|n| n.mesh()) {
        nodes_left[mesh.index()] += 1;
    }
    // Once for every copy, not node by node as the traversal meets them.
    b.reserve_geometry(faces, vertices);
    let mut import = DocumentImport {
        doc,
        buffers,
        path,
        override_mat: append.override_mat,
        brdf: append.brdf,
        materials: Vec::new(),
        default_mat: None,
        cameras: Vec::new(),
        instance,
        instanced: HashMap::new(),
        nodes_left,
        read: HashMap::new(),
    };
    if append.override_mat.is_none() {
        for (i, m) in doc.materials().enumerate() {
            let name = m
                .name()
                .map(str::to_string)
                .unwrap_or_else(|| format!("material{i}"));
            let layers = check_material_ranges(&m, &name, path)?;
            let mapped = map_material(
                doc,
                &m,
                &layers,
                &name,
                path,
                append.brdf.model(),
                &mut loader,
                b,
            );
            let (ds, textures) = (mapped.double_sided, mapped.textures);
            let id = b.add_material(name, mapped.material, ds);
            b.coverage[id as usize] = mapped.coverage;
            // glTF 2.0 §3.9.6: "back-face culling is enabled" where
            // doubleSided is false; glint culls for camera rays only
            // (docs/gltf.md, "Single-sided materials").
            b.camera_culls_back[id as usize] = !ds;
            b.material_textures[id as usize] = textures.map(|(t, _)| t);
            import.materials.push((id, textures.map(|(_, r)| r)));
        }
    }
    let scene = chosen_scene(doc, append.scene, path)?;
    report_ignored(doc, scene.index(), path, b);
    let mut stack: Vec<(gltf::Node, Mat4)> = scene.nodes().map(|n| (n, append.xf)).collect();
    stack.reverse();
    // The spec requires the node hierarchy to be disjoint trees: a node met
    // twice is a cycle (or has two parents), which would never terminate.
    let mut visited = vec![false; doc.nodes().len()];
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut visited[node.index()], true) {
            return Err(gerr(
                path,
                format!(
                    "{} is reached twice: the node hierarchy has a cycle or a node with two parents",
                    label("node", node.index(), node.name())
                ),
            ));
        }
        let world = import.node(&node, &parent, b)?;
        let children: Vec<_> = node.children().map(|c| (c, world)).collect();
        stack.extend(children.into_iter().rev());
    }
    Ok(import.cameras)
}

/// The triangles `mesh` declares (its primitives' indices, or vertices,
/// over 3) and the vertices they are stored over.
fn declared(mesh: &gltf::Mesh) -> (u64, u64) {
    mesh.primitives()
        .map(|p| {
            let positions = p.get(&gltf::Semantic::Positions).map_or(0, |a| a.count());
            let faces = p.indices().map_or(positions, |i| i.count()) / 3;
            (faces as u64, positions as u64)
        })
        .fold((0, 0), |(f, v), (pf, pv)| (f + pf, v + pv))
}

/// Per mesh of `doc`: whether `instancing` stores it once, from its
/// triangles (its primitives' indices, or vertices, over 3) and how many
/// times the document's nodes draw it (instances included); and how many
/// triangles and vertices the copies of the others hold (the nodes of
/// every scene: room to reserve, not a count to check).
fn instanced_meshes(doc: &gltf::Document, instancing: Instancing) -> (Vec<bool>, (usize, usize)) {
    let mut draws = vec![0u64; doc.meshes().len()];
    for node in doc.nodes() {
        if let Some(mesh) = node.mesh() {
            draws[mesh.index()] += draws_of(&node, doc) as u64;
        }
    }
    let (mut faces, mut vertices) = (0u64, 0u64);
    let instance = doc
        .meshes()
        .map(|m| {
            let (triangles, corners) = declared(&m);
            let draws = draws[m.index()];
            let instanced = instancing.instances(triangles, draws);
            if !instanced {
                faces = faces.saturating_add(triangles.saturating_mul(draws));
                vertices = vertices.saturating_add(corners.saturating_mul(draws));
            }
            instanced
        })
        .collect();
    let room = |n: u64| usize::try_from(n).unwrap_or(usize::MAX);
    (instance, (room(faces), room(vertices)))
}

/// The scene `index` of the file, or its default scene (the first without
/// one).
fn chosen_scene<'a>(
    doc: &'a gltf::Document,
    index: Option<usize>,
    path: &str,
) -> Result<gltf::Scene<'a>, SceneError> {
    match index {
        Some(i) => doc.scenes().nth(i).ok_or_else(|| {
            gerr(
                path,
                format!(
                    "--scene {i}: the file has {} scene(s), numbered from 0",
                    doc.scenes().len()
                ),
            )
        }),
        None => doc
            .default_scene()
            .or_else(|| doc.scenes().next())
            .ok_or_else(|| gerr(path, "the file has no scene")),
    }
}

impl DocumentImport<'_> {
    /// Appends what `node` holds under its `parent`'s world transform and
    /// returns its own.
    fn node(
        &mut self,
        node: &gltf::Node,
        parent: &Mat4,
        b: &mut Builder,
    ) -> Result<Mat4, SceneError> {
        let path = self.path;
        check_node_rotation(node, path)?;
        let world = *parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if !world.is_finite() {
            return Err(gerr(
                path,
                format!(
                    "node '{}' has a non-finite transform",
                    node.name().unwrap_or("?")
                ),
            ));
        }
        if let Some(cam) = node.camera() {
            self.camera(&cam, node, &world)?;
        }
        if let Some(mesh) = node.mesh() {
            let placements = match instance_transforms(node, self.doc, self.buffers, path)? {
                Some(instances) => instances.iter().map(|i| world * *i).collect(),
                None => vec![world],
            };
            self.mesh(&mesh, &placements, b)?;
        }
        if let Some(light) = node.light() {
            let l = punctual_light(&light, &world, path)?;
            if light.range().is_some() {
                b.warn_once(format!(
                    "{path}: a punctual light's `range` is ignored: glint's lights fall off as 1/d² to any distance"
                ));
            }
            b.punctual_lights.push(l);
        }
        Ok(world)
    }

    /// Draws `mesh` at each of `placements`: as instances of the mesh
    /// stored once where it is instanced (drawn more than once, and it
    /// does not emit), else as copies, its primitives read once.
    fn mesh(
        &mut self,
        mesh: &gltf::Mesh,
        placements: &[Mat4],
        b: &mut Builder,
    ) -> Result<(), SceneError> {
        let mut copies = Vec::new();
        let left = &mut self.nodes_left[mesh.index()];
        *left = left.saturating_sub(1);
        for world in placements {
            let flip = world.determinant() < 0.0;
            let instanced = match self.instance[mesh.index()] {
                true => self.instanced_mesh(mesh, flip, b)?,
                false => None,
            };
            match instanced {
                Some(id) => b.instances.push((id, *world)),
                None => copies.push(MeshTransform::new(*world)),
            }
        }
        if copies.is_empty() {
            return Ok(());
        }
        self.primitives(mesh, &copies, b)
    }

    /// The builder's instanced mesh of `mesh` wound for `flip`, stored on
    /// first use; `None` when the mesh emits (it is flattened instead).
    fn instanced_mesh(
        &mut self,
        mesh: &gltf::Mesh,
        flip: bool,
        b: &mut Builder,
    ) -> Result<Option<u32>, SceneError> {
        if let Some(&id) = self.instanced.get(&(mesh.index(), flip)) {
            return Ok(id);
        }
        let emits = mesh.primitives().any(|prim| {
            let m = self.primitive_material(&prim, b).0;
            b.materials[m as usize].1.emission.max_element() > 0.0
        });
        let id = if emits {
            None
        } else {
            let own = std::mem::take(&mut b.geometry);
            let stored = self.primitives(mesh, &[MeshTransform::object_space(flip)], b);
            let geometry = std::mem::replace(&mut b.geometry, own);
            stored?;
            b.meshes.push(geometry);
            Some(b.meshes.len() as u32 - 1)
        };
        self.instanced.insert((mesh.index(), flip), id);
        Ok(id)
    }

    /// Appends `mesh`'s primitives under each of `xfs`, each primitive
    /// read once (once for all the nodes that draw the mesh).
    fn primitives(
        &mut self,
        mesh: &gltf::Mesh,
        xfs: &[MeshTransform],
        b: &mut Builder,
    ) -> Result<(), SceneError> {
        let path = self.path;
        let mesh_label = label("mesh", mesh.index(), mesh.name());
        for (pi, prim) in mesh.primitives().enumerate() {
            let at = format!("{mesh_label} primitive {pi}");
            if prim.mode() != gltf::mesh::Mode::Triangles {
                return Err(SceneError::Unsupported {
                    path: path.to_string(),
                    message: format!(
                        "{at} has mode {:?}: only triangles are supported",
                        prim.mode()
                    ),
                });
            }
            let (material, refs) = self.primitive_material(&prim, b);
            let key = (mesh.index(), pi);
            let p = match self.read.get(&key) {
                Some(p) => p.clone(),
                None => {
                    let p = std::rc::Rc::new(Primitive::read(
                        &prim,
                        self.buffers,
                        refs.as_ref(),
                        &at,
                        path,
                        b,
                    )?);
                    let copied = !self.instance[mesh.index()];
                    if copied && self.nodes_left[mesh.index()] > 0 {
                        self.read.insert(key, p.clone());
                    }
                    p
                }
            };
            b.reserve_geometry(p.triangle_count() * xfs.len(), p.vertex_count() * xfs.len());
            for xf in xfs {
                p.push_triangles(xf, refs.as_ref(), material, b);
            }
            if self.nodes_left[mesh.index()] == 0 {
                self.read.remove(&key);
            }
        }
        Ok(())
    }

    /// A node's camera, kept by name (the camera's, else the node's, else
    /// its index): perspective or orthographic.
    fn camera(
        &mut self,
        cam: &gltf::Camera,
        node: &gltf::Node,
        world: &Mat4,
    ) -> Result<(), SceneError> {
        let label = cam
            .name()
            .or(node.name())
            .map_or_else(|| format!("#{}", cam.index()), String::from);
        match cam.projection() {
            gltf::camera::Projection::Perspective(p) => {
                check_perspective(&p, &label, self.path)?;
                let aspect = p.aspect_ratio().unwrap_or(1.0);
                if let Some(c) = Camera::from_world_matrix(world, p.yfov(), aspect) {
                    self.cameras.push((label, c));
                }
            }
            gltf::camera::Projection::Orthographic(o) => {
                let (xmag, ymag) = (o.xmag(), o.ymag());
                if !(xmag.is_finite() && ymag.is_finite() && xmag != 0.0 && ymag != 0.0) {
                    return Err(SceneError::Invalid(format!(
                        "{}: orthographic camera '{label}': xmag {xmag} and ymag {ymag} must be finite and non-zero",
                        self.path
                    )));
                }
                let yfov = crate::builder::AUTO_YFOV_DEG.to_radians();
                let aspect = (xmag / ymag).abs();
                if let Some(c) = Camera::from_world_matrix(world, yfov, aspect) {
                    self.cameras.push((label, c.orthographic(ymag.abs())));
                }
            }
        }
        Ok(())
    }

    /// A primitive's material (the override, its own, or the spec's
    /// default: white, metallic 0, roughness 1, F0 0.04) and, for a
    /// textured one of the file, its slots.
    fn primitive_material(
        &mut self,
        prim: &gltf::Primitive,
        b: &mut Builder,
    ) -> (u32, Option<[TextureRef; SLOTS]>) {
        if let Some(m) = self.override_mat {
            return (m, None);
        }
        match prim.material().index() {
            Some(i) => self.materials[i],
            None => {
                // glTF 2.0 §3.9.1: "a material with no properties
                // specified", a white rough metal under glTF's BRDF (as
                // three.js makes it); the chapter's mapping has always
                // made it a white rough dielectric.
                let brdf = self.brdf;
                let id = *self.default_mat.get_or_insert_with(|| {
                    let m = match brdf {
                        GltfBrdf::Ggx => Material {
                            model: Model::GltfPbr(GltfPbr::default()),
                            emission: Vec3::ZERO,
                        },
                        GltfBrdf::Phong => {
                            Material::cook_torrance(Vec3::ONE, Vec3::splat(0.04), 0.0)
                        }
                    };
                    b.add_material("gltf-default".into(), m, false)
                });
                (id, None)
            }
        }
    }
}

/// The camera `name` asks for among the file's `cameras`: `auto` (framed
/// from the bounds by `Builder::finish`), a camera by name, or the first.
pub(super) fn choose_camera(
    cameras: Vec<(String, Camera)>,
    name: Option<&str>,
    path: &str,
) -> Result<Option<Camera>, SceneError> {
    match name {
        Some(AUTO_CAMERA) => Ok(None),
        Some(name) => {
            let names: Vec<String> = cameras.iter().map(|(n, _)| format!("'{n}'")).collect();
            cameras
                .into_iter()
                .find(|(n, _)| n == name)
                .map(|(_, c)| Some(c))
                .ok_or_else(|| {
                    let have = if names.is_empty() {
                        "it has none".to_string()
                    } else {
                        format!("it has {}", names.join(", "))
                    };
                    SceneError::Invalid(format!(
                        "{path}: no camera named '{name}' ({have}; `--camera {AUTO_CAMERA}` frames the scene)"
                    ))
                })
        }
        None => Ok(cameras.into_iter().next().map(|(_, c)| c)),
    }
}
