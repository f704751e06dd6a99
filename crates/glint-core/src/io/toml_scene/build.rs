//! A scene file as a [`Scene`]: its own geometry, materials and lights, or
//! its `base` scene with the file's overrides.

use std::collections::BTreeMap;
use std::path::Path;

use glam::Vec3;

use super::schema::{BoxDesc, CameraDesc, MeshDesc, SceneFile};
use crate::builder::Builder;
use crate::builder::{EnvironmentChoice, LoadOptions, Source};
use crate::camera::Camera;
use crate::error::SceneError;
use crate::io::gltf_scene::append_gltf;
use crate::io::obj::load_obj;
use crate::io::{MAX_BASE_DEPTH, load_scene_nested};
use crate::light::Environment;
use crate::scene::{Scene, Sphere};

/// Builds a scene from TOML text whose relative paths resolve in `source`
/// (the import path the fuzzer drives with arbitrary bytes).
pub fn scene_from_toml(text: &str, name: &str, source: &Source) -> Result<Scene, SceneError> {
    let file = SceneFile::parse(text, name)?;
    build_scene(&file, source, name, 0, &EnvironmentChoice::Own)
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
    choice: &EnvironmentChoice,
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
    // `--env none` takes the base's environment away too.
    let base_opts = LoadOptions {
        environment: match choice {
            EnvironmentChoice::None => EnvironmentChoice::None,
            _ => EnvironmentChoice::Own,
        },
        ..LoadOptions::default()
    };
    let mut scene = load_scene_nested(&spec, &base_opts, depth + 1)?;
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
                scene.material_names().join(", ")
            ))
        })?;
        if desc.double_sided {
            return Err(SceneError::Invalid(format!(
                "{path}: material '{name}': double_sided belongs to the base scene's geometry and cannot be changed by an override"
            )));
        }
        match (&desc.factors, scene.factor_textures(index)) {
            (None, _) => {
                scene.set_material(index, desc.material())?;
            }
            (Some(f), Some(mt)) => {
                let mt = f.apply(mt);
                let m = mt.factor_material(f.emission.unwrap_or(scene.materials()[index].emission));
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
        let camera = camera_from(file.camera.as_ref(), path)?.unwrap_or(scene.camera());
        scene.set_camera(camera);
    }
    Ok(scene)
}

/// `choice` keeps the file's `[environment]`, drops it or replaces it
/// (`--env`).
pub(crate) fn build_scene(
    file: &SceneFile,
    source: &Source,
    path: &str,
    depth: u32,
    choice: &EnvironmentChoice,
) -> Result<Scene, SceneError> {
    let mut warning = None;
    let env = match (choice, &file.environment) {
        (EnvironmentChoice::Replace(e), _) => Some(e.clone()),
        (EnvironmentChoice::Own, Some(desc)) => {
            let (e, w) = desc.environment(source, path)?;
            warning = w;
            Some(e)
        }
        (EnvironmentChoice::Own | EnvironmentChoice::None, _) => None,
    };
    if let Some(base) = &file.base {
        let mut scene = build_on_base(file, base, source, path, depth, env, choice)?;
        if let Some(w) = warning {
            scene.warn(w);
        }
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
        push_box(&mut b, bx, m);
    }
    for mesh in &file.meshes {
        let override_mat = mesh
            .material
            .as_deref()
            .map(|n| lookup(n, "a mesh"))
            .transpose()?;
        append_mesh(&mut b, mesh, override_mat, source, path)?;
    }
    let camera = camera_from(file.camera.as_ref(), path)?;
    b.finish(camera)
}

/// A `[[boxes]]` entry: six outward-facing quads of two triangles.
fn push_box(b: &mut Builder, bx: &BoxDesc, m: u32) {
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

/// A `[[meshes]]` entry: its OBJ (with the file's material) or glTF file
/// (with its own materials or the file's), under the entry's transform.
fn append_mesh(
    b: &mut Builder,
    mesh: &MeshDesc,
    override_mat: Option<u32>,
    source: &Source,
    path: &str,
) -> Result<(), SceneError> {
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
        load_obj(&bytes, &mesh.file, &xf, m, b)?;
    } else if lower.ends_with(".gltf") || lower.ends_with(".glb") {
        let dir = match (&full, source) {
            (Some(p), _) => Source::Dir(p.parent().map(Path::to_path_buf).unwrap_or_default()),
            (None, s) => s.clone(),
        };
        append_gltf(&bytes, &mesh.file, &dir, &xf, override_mat, b)?;
    } else {
        return Err(SceneError::Unsupported {
            path: mesh.file.clone(),
            message: "unknown mesh format: use .obj, .gltf or .glb".into(),
        });
    }
    Ok(())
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
    .filter(|_| c.ortho_half_height.is_none_or(|h| h > 0.0 && h.is_finite()))
    .map(|cam| Some(cam.orthographic(c.ortho_half_height.unwrap_or(0.0))))
    .ok_or_else(|| {
        SceneError::Invalid(format!(
            "{path}: camera needs position ≠ look_at, up not parallel to the view, 0 < yfov_deg < 180, aspect > 0 and a positive, finite ortho_half_height if it has one"
        ))
    })
}
