//! Wavefront OBJ meshes (tobj), alone (with their `.mtl` materials) or
//! inside a scene file (with the file's material).

use std::path::Path;

use glam::{Mat4, Vec3};
use rayon::prelude::*;

use super::with_camera_option;
use crate::brdf::Material;
use crate::builder::Builder;
use crate::builder::{EnvironmentChoice, LoadOptions};
use crate::error::SceneError;
use crate::geometry::Vertex;
use crate::scene::Scene;
use crate::transform::MeshTransform;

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
        let position = |i: usize| {
            Vec3::new(
                m.positions[3 * i],
                m.positions[3 * i + 1],
                m.positions[3 * i + 2],
            )
        };
        // Every corner names a vertex there is, at a finite position; the
        // first (in face order) that does not is named.
        for &i in &m.indices {
            let i = i as usize;
            if i >= nverts {
                return Err(SceneError::Obj {
                    path: name.to_string(),
                    message: format!("face index {} is beyond the {nverts} vertices", i + 1),
                });
            }
            if !position(i).is_finite() {
                return Err(SceneError::Obj {
                    path: name.to_string(),
                    message: format!("vertex {} is not finite", i + 1),
                });
            }
        }
        // The faces share the model's vertices (tobj's single index: one
        // per distinct position and normal), as a glTF mesh's do, flat
        // (their normal made when read) where the file has no normals.
        let has_n = m.normals.len() == m.positions.len();
        let base = b.push_vertices((0..nverts).into_par_iter().map(|i| Vertex {
            p: xf.point(position(i)).into(),
            n: if has_n {
                let n = Vec3::new(m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]);
                xf.normal(n).into()
            } else {
                [0.0; 3]
            },
        }));
        let face = |f: &[u32]| {
            let [v0, v1, v2] = [f[0], f[1], f[2]].map(|v| base + v);
            // A mirroring transform's winding made counter-clockwise again
            // (MeshTransform::wind).
            if xf.flip { [v0, v2, v1] } else { [v0, v1, v2] }
        };
        b.push_faces(m.indices.par_chunks_exact(3).map(face), material, !has_n);
    }
    Ok(())
}

/// An OBJ in a `[[meshes]]` entry: every face gets `material`; the OBJ's
/// own material library is named as ignored.
pub(in crate::io) fn load_obj(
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
pub(in crate::io) fn load_obj_scene(path: &Path, opts: &LoadOptions) -> Result<Scene, SceneError> {
    let bytes = std::fs::read(path).map_err(|error| SceneError::Open {
        path: path.into(),
        error,
    })?;
    let name = path.to_string_lossy().into_owned();
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut b = Builder {
        environment: match &opts.environment {
            EnvironmentChoice::Replace(e) => Some(e.clone()),
            EnvironmentChoice::Own | EnvironmentChoice::None => None,
        },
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
