//! The checks [`Scene::build`](super::Scene::build) and its edits make
//! before they take a part.

use glam::Vec3;
use rayon::prelude::*;

use crate::brdf::Material;
use crate::error::SceneError;
use crate::geometry::{FACE_FLAT, Geometry, Sphere, Vertex};
use crate::light::PunctualLight;

/// Refuses an environment radiance that is not finite and non-negative.
pub(super) fn check_environment_radiance(radiance: Vec3) -> Result<(), SceneError> {
    if !radiance.is_finite() || radiance.min_element() < 0.0 {
        return Err(SceneError::Invalid(format!(
            "environment radiance {radiance} must be finite and non-negative"
        )));
    }
    Ok(())
}

/// Refuses the first material with an unusable value, by name; notes the
/// values a model clamps.
pub(super) fn check_materials(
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
pub(super) fn check_spheres(spheres: &[Sphere], n_mat: u32) -> Result<(), SceneError> {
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
/// refused. A face with an unusable vertex normal gets its three corners
/// of their own, the face normal at that one, so that the faces sharing
/// the vertex keep theirs: each triangle ends with the normals it had when
/// every triangle held its own. A flat face's normal is made when it is
/// read ([`Geometry::triangle`]).
pub(super) fn kept_triangles(
    mut g: Geometry,
    n_mat: u32,
    warnings: &mut Vec<String>,
) -> Result<Geometry, SceneError> {
    // In place and on all threads: a second copy of a large mesh would
    // double the load's peak memory. The first refused triangle (in
    // order) is the one named.
    let refused = (0..g.len())
        .into_par_iter()
        .filter_map(|i| {
            let p = g.positions(i);
            if !p.iter().all(|p| p.is_finite()) {
                let [a, b, c] = p.map(|v| v.to_array());
                return Some(format!(
                    "a triangle has a non-finite vertex ({a:?}, {b:?}, {c:?})"
                ));
            }
            let m = g.faces[i].material;
            if m >= n_mat {
                return Some(format!("triangle refers to material #{m} of {n_mat}"));
            }
            None
        })
        .find_first(|_| true);
    if let Some(why) = refused {
        return Err(SceneError::Invalid(why));
    }
    let usable = |n: [f32; 3]| {
        let n = Vec3::from(n);
        n.is_finite() && n.length_squared() > 0.0
    };
    let unit = |n: [f32; 3]| Vec3::from(n).normalize().to_array();
    let own_corners: Vec<(usize, [Vertex; 3])> = (0..g.len())
        .into_par_iter()
        .filter(|&i| {
            let f = &g.faces[i];
            f.flags & FACE_FLAT == 0 && f.v.iter().any(|&v| !usable(g.vertices[v as usize].n))
        })
        .map(|i| {
            let [a, b, c] = g.positions(i);
            let face_normal = (b - a).cross(c - a).normalize().to_array();
            let corners = g.faces[i].v.map(|v| {
                let Vertex { p, n } = g.vertices[v as usize];
                let n = if usable(n) { unit(n) } else { face_normal };
                Vertex { p, n }
            });
            (i, corners)
        })
        .collect();
    g.vertices.par_iter_mut().for_each(|v| {
        if usable(v.n) {
            v.n = unit(v.n);
        }
    });
    for (i, corners) in own_corners {
        let base = g.vertices.len() as u32;
        g.vertices.extend(corners);
        g.faces[i].v = [base, base + 1, base + 2];
    }
    let before = g.len();
    let Geometry { faces, vertices } = &mut g;
    faces.retain(|f| {
        let [a, b, c] = f.v.map(|v| Vec3::from(vertices[v as usize].p));
        let scale = [a, b, c]
            .iter()
            .map(|p| p.abs().max_element())
            .fold(1e-30f32, f32::max);
        (b - a).cross(c - a).length() > 1e-12 * scale * scale
    });
    let degenerate = before - g.len();
    if degenerate > 0 {
        warnings.push(format!(
            "dropped {degenerate} zero-area or degenerate triangle(s)"
        ));
    }
    Ok(g)
}

/// Refuses the first punctual light that is not valid, by its index.
pub(super) fn check_punctual_lights(lights: &[PunctualLight]) -> Result<(), SceneError> {
    for (i, l) in lights.iter().enumerate() {
        if let Some(why) = l.invalid() {
            return Err(SceneError::Invalid(format!("punctual light #{i}: {why}")));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Face, Triangle};
    use crate::rng::SampleStream;

    /// Faces over shared vertices load to the triangles that the same faces
    /// holding vertices of their own load to, bit for bit, with the same
    /// warning: each vertex normal made unit once; the face normal at a
    /// corner whose normal is zero or not finite, in the faces there and
    /// not in the others sharing the vertex; flat faces' normals made as
    /// [`Triangle::new`] makes them when they are read; the degenerate
    /// face dropped. A 7 × 7 grid of vertices with random unnormalised
    /// normals, every seventh zero and every seventh (from the fourth) NaN,
    /// one row of cells flat, and a face over a repeated vertex.
    #[test]
    fn shared_vertices_load_as_triangles_of_their_own() {
        let n = 7u32;
        let mut g = Geometry::default();
        for k in 0..n * n {
            let mut r = SampleStream::new(3, k, 0);
            let (i, j) = (k % n, k / n);
            let mut next = || r.next_f32();
            let p = [i as f32 + 0.3 * next(), j as f32, next()];
            let normal = match k % 7 {
                0 => [0.0; 3],
                3 => [f32::NAN, 0.0, 1.0],
                _ => [next() - 0.5, next() - 0.5, 1.0 + next()],
            };
            g.vertices.push(Vertex { p, n: normal });
        }
        let at = |i: u32, j: u32| j * n + i;
        // What a triangle made without normals holds besides.
        let face = Face {
            light: crate::geometry::NO_LIGHT,
            uvs: crate::geometry::NO_UV,
            colors: crate::geometry::NO_COLOR,
            ..Face::default()
        };
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let flags = if j == 2 { FACE_FLAT } else { 0 };
                let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                for v in [[a, b, c], [a, c, d]] {
                    g.faces.push(Face { v, flags, ..face });
                }
            }
        }
        g.faces.push(Face {
            v: [0, 0, 1],
            ..face
        });
        // The same triangles, each on its own (a flat one as a triangle
        // made without normals).
        let own: Vec<Triangle> = (0..g.len())
            .map(|i| match g.faces[i].flags & FACE_FLAT {
                0 => g.triangle(i),
                _ => Triangle::new(g.positions(i), None, 0, false),
            })
            .collect();
        let (mut warned_shared, mut warned_own) = (Vec::new(), Vec::new());
        let shared = kept_triangles(g, 1, &mut warned_shared).unwrap();
        let alone = kept_triangles(Geometry::from_triangles(&own), 1, &mut warned_own).unwrap();
        assert_eq!(shared.len(), 2 * 6 * 6);
        assert_eq!(warned_shared, warned_own);
        assert_eq!(
            warned_shared,
            ["dropped 1 zero-area or degenerate triangle(s)"]
        );
        for i in 0..shared.len() {
            let (a, b) = (shared.triangle(i), alone.triangle(i));
            assert_eq!(
                bytemuck::bytes_of(&a),
                bytemuck::bytes_of(&b),
                "face {i}: {a:?} and {b:?}"
            );
        }
        // The corners given normals of their own are the faces' next to
        // an unusable normal, three each.
        assert!(shared.vertices.len() > (n * n) as usize);
    }
}
