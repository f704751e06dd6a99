//! `EXT_mesh_gpu_instancing`: a node that draws its mesh once per instance,
//! each under its own TRANSLATION, ROTATION and SCALE (accessors of one
//! count), applied before the node's world transform: instance `i`'s world
//! transform is `world · T_i·R_i·S_i` (the extension's README).

use glam::{Mat4, Quat, Vec3};

use super::gerr;
use super::validate::label;
use crate::error::SceneError;

const EXTENSION: &str = "EXT_mesh_gpu_instancing";

/// How many times the node draws its mesh: its instances' count (that of
/// its first attribute; [`instance_transforms`] checks the rest), else 1.
pub(super) fn draws(node: &gltf::Node, doc: &gltf::Document) -> usize {
    let count = |ext: &gltf::json::Value| -> Option<usize> {
        let attributes = ext.get("attributes")?.as_object()?;
        let index = attributes.values().next()?.as_u64()?;
        Some(doc.accessors().nth(index as usize)?.count())
    };
    node.extension_value(EXTENSION).and_then(count).unwrap_or(1)
}

/// The node's instance transforms (`T·R·S` each), or `None` when it has no
/// instancing extension. An attribute that is not an accessor of the type
/// the extension allows, or attributes of unequal counts, are refused.
pub(super) fn instance_transforms(
    node: &gltf::Node,
    doc: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    path: &str,
) -> Result<Option<Vec<Mat4>>, SceneError> {
    let Some(ext) = node.extension_value(EXTENSION) else {
        return Ok(None);
    };
    let at = label("node", node.index(), node.name());
    let fail = |what: String| gerr(path, format!("{at}: {EXTENSION}: {what}"));
    let attributes = ext
        .get("attributes")
        .and_then(|a| a.as_object())
        .ok_or_else(|| fail("it has no `attributes` object".into()))?;
    let accessor = |name: &str| -> Result<Option<gltf::Accessor>, SceneError> {
        let Some(v) = attributes.get(name) else {
            return Ok(None);
        };
        let index = v
            .as_u64()
            .ok_or_else(|| fail(format!("{name} is not an accessor index")))?;
        doc.accessors()
            .nth(index as usize)
            .map(Some)
            .ok_or_else(|| {
                fail(format!(
                    "{name} names accessor {index}, and the file has {}",
                    doc.accessors().len()
                ))
            })
    };
    let get = |b: gltf::Buffer| buffers.get(b.index()).map(|d| &d.0[..]);
    let vec3s = |name: &str| -> Result<Option<Vec<Vec3>>, SceneError> {
        let Some(a) = accessor(name)? else {
            return Ok(None);
        };
        check_type(&a, name, gltf::accessor::Dimensions::Vec3, &fail)?;
        if a.data_type() != gltf::accessor::DataType::F32 {
            return Err(fail(format!(
                "{name} must be FLOAT, not {:?}",
                a.data_type()
            )));
        }
        let it = gltf::accessor::Iter::<[f32; 3]>::new(a, get)
            .ok_or_else(|| fail(format!("{name}'s data lies outside its buffer")))?;
        Ok(Some(it.map(Vec3::from).collect()))
    };
    let translations = vec3s("TRANSLATION")?;
    let scales = vec3s("SCALE")?;
    let rotations = match accessor("ROTATION")? {
        None => None,
        Some(a) => Some(rotations(a, get, &fail)?),
    };
    let counts: Vec<(&str, usize)> = [
        ("TRANSLATION", translations.as_ref().map(Vec::len)),
        ("ROTATION", rotations.as_ref().map(Vec::len)),
        ("SCALE", scales.as_ref().map(Vec::len)),
    ]
    .into_iter()
    .filter_map(|(n, c)| c.map(|c| (n, c)))
    .collect();
    let Some(&(_, count)) = counts.first() else {
        return Err(fail(
            "it has none of TRANSLATION, ROTATION and SCALE".into(),
        ));
    };
    if let Some((name, c)) = counts.iter().find(|(_, c)| *c != count) {
        return Err(fail(format!(
            "{name} has {c} elements and {} has {count}: every attribute must have one per instance",
            counts[0].0
        )));
    }
    let transforms = (0..count)
        .map(|i| {
            let t = translations.as_ref().map_or(Vec3::ZERO, |v| v[i]);
            let r = rotations.as_ref().map_or(Quat::IDENTITY, |v| v[i]);
            let s = scales.as_ref().map_or(Vec3::ONE, |v| v[i]);
            Mat4::from_scale_rotation_translation(s, r, t)
        })
        .collect::<Vec<_>>();
    if let Some(i) = transforms.iter().position(|m| !m.is_finite()) {
        return Err(fail(format!("instance {i}'s transform is not finite")));
    }
    Ok(Some(transforms))
}

fn check_type(
    a: &gltf::Accessor,
    name: &str,
    dims: gltf::accessor::Dimensions,
    fail: &impl Fn(String) -> SceneError,
) -> Result<(), SceneError> {
    if a.dimensions() != dims {
        let upper = |d: gltf::accessor::Dimensions| format!("{d:?}").to_uppercase();
        return Err(fail(format!(
            "{name} must be a {} accessor, not {}",
            upper(dims),
            upper(a.dimensions())
        )));
    }
    Ok(())
}

/// ROTATION's unit quaternions (x, y, z, w): FLOAT, or normalized BYTE or
/// SHORT, which decode as `max(c / (2ⁿ⁻¹ − 1), −1)` (glTF 2.0 §3.11).
fn rotations<'a>(
    a: gltf::Accessor<'a>,
    get: impl Clone + Fn(gltf::Buffer<'a>) -> Option<&'a [u8]>,
    fail: &impl Fn(String) -> SceneError,
) -> Result<Vec<Quat>, SceneError> {
    use gltf::accessor::{DataType, Iter};
    check_type(&a, "ROTATION", gltf::accessor::Dimensions::Vec4, fail)?;
    let outside = || fail("ROTATION's data lies outside its buffer".into());
    let q = |c: [f32; 4]| Quat::from_array(c).normalize();
    let unorm = |c: f32, max: f32| (c / max).max(-1.0);
    let quats: Vec<Quat> = match (a.data_type(), a.normalized()) {
        (DataType::F32, _) => Iter::<[f32; 4]>::new(a, get)
            .ok_or_else(outside)?
            .map(q)
            .collect(),
        (DataType::I8, true) => Iter::<[i8; 4]>::new(a, get)
            .ok_or_else(outside)?
            .map(|c| q(c.map(|c| unorm(f32::from(c), 127.0))))
            .collect(),
        (DataType::I16, true) => Iter::<[i16; 4]>::new(a, get)
            .ok_or_else(outside)?
            .map(|c| q(c.map(|c| unorm(f32::from(c), 32767.0))))
            .collect(),
        (t, n) => {
            return Err(fail(format!(
                "ROTATION must be FLOAT, or normalized BYTE or SHORT, not {}{}",
                component_name(t),
                if n { " (normalized)" } else { "" }
            )));
        }
    };
    if let Some(i) = quats.iter().position(|q| !q.is_finite()) {
        return Err(fail(format!(
            "instance {i}'s ROTATION is zero or not finite"
        )));
    }
    Ok(quats)
}

/// glTF's name of a component type.
fn component_name(t: gltf::accessor::DataType) -> &'static str {
    use gltf::accessor::DataType::*;
    match t {
        I8 => "BYTE",
        U8 => "UNSIGNED_BYTE",
        I16 => "SHORT",
        U16 => "UNSIGNED_SHORT",
        U32 => "UNSIGNED_INT",
        F32 => "FLOAT",
    }
}
