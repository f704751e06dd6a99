//! A mesh primitive's triangles: positions, normals, both texture
//! coordinate sets and tangents (the file's TANGENT, else MikkTSpace's),
//! each checked, then pushed transformed with its material's UV rows.

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use super::gerr;
use crate::builder::Builder;
use crate::error::SceneError;
use crate::geometry::{TriangleColors, TriangleUvs, Vertex};
use crate::texture::{NO_TEXTURE, SLOTS, Slot, TextureRef, UV_ROWS, uv_rows};
use crate::transform::MeshTransform;

/// A primitive's vertex data, read and checked.
pub(super) struct Primitive {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    /// TEXCOORD_0 and TEXCOORD_1 (a missing TEXCOORD_1 repeats
    /// TEXCOORD_0), for a textured material.
    uvs: Option<[Vec<[f32; 2]>; 2]>,
    indices: Vec<u32>,
    /// A normal texture's tangents, per face corner.
    tangents: Option<Vec<Vec4>>,
    /// COLOR_0 as linear RGBA (RGB gets alpha 1; normalized integers
    /// are read as the spec maps them).
    colors: Option<Vec<[f32; 4]>>,
}

impl Primitive {
    /// Reads `prim` from `buffers`; `refs` are its material's texture slots
    /// when it is textured, `at` names the primitive in messages.
    pub fn read(
        prim: &gltf::Primitive,
        buffers: &[gltf::buffer::Data],
        refs: Option<&[TextureRef; SLOTS]>,
        at: &str,
        path: &str,
        b: &mut Builder,
    ) -> Result<Self, SceneError> {
        let reader = prim.reader(|buf| buffers.get(buf.index()).map(|d| &d.0[..]));
        let positions: Vec<Vec3> = reader
            .read_positions()
            .ok_or_else(|| gerr(path, format!("{at} has no POSITION")))?
            .map(Vec3::from)
            .collect();
        if let Some(bad) = positions.iter().position(|p| !p.is_finite()) {
            return Err(gerr(path, format!("{at}: position {bad} is not finite")));
        }
        let normals: Option<Vec<Vec3>> = reader.read_normals().map(|n| n.map(Vec3::from).collect());
        if let Some(n) = normals.as_ref().filter(|n| n.len() != positions.len()) {
            return Err(gerr(
                path,
                format!(
                    "{at}: NORMAL has {} elements and POSITION {}: a primitive's attributes must have one each per vertex",
                    n.len(),
                    positions.len()
                ),
            ));
        }
        let uvs = if refs.is_some() {
            let read = |set: u32| -> Option<Vec<[f32; 2]>> {
                reader
                    .read_tex_coords(set)
                    .map(|t| t.into_f32().collect::<Vec<_>>())
                    .filter(|t| t.len() == positions.len())
            };
            match read(0) {
                Some(s0) => {
                    let s1 = read(1).unwrap_or_else(|| s0.clone());
                    Some([s0, s1])
                }
                None => {
                    b.warn_once(format!(
                        "{path}: {at} has a textured material but no TEXCOORD_0: its factors are used alone"
                    ));
                    None
                }
            }
        } else {
            None
        };
        let indices: Vec<u32> = match reader.read_indices() {
            Some(ix) => ix.into_u32().collect(),
            None => (0..positions.len() as u32).collect(),
        };
        if let Some(&bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
            return Err(gerr(
                path,
                format!(
                    "{at}: index {bad} is beyond its {} vertices",
                    positions.len()
                ),
            ));
        }
        if !indices.len().is_multiple_of(3) {
            return Err(gerr(
                path,
                format!("{at}: index count {} is not a multiple of 3", indices.len()),
            ));
        }
        let colors = reader
            .read_colors(0)
            .map(|c| c.into_rgba_f32().collect::<Vec<_>>())
            .filter(|c| c.len() == positions.len());
        if colors.is_some() && uvs.is_none() {
            b.warn_once(format!(
                "{path}: {at} has vertex colours (COLOR_0) on an untextured material: glint applies them to textured materials only, so its base colour is used"
            ));
        }
        let mut p = Self {
            positions,
            normals,
            uvs,
            indices,
            tangents: None,
            colors,
        };
        p.tangents = p.tangents(reader.read_tangents(), refs, at, path, b);
        Ok(p)
    }

    /// A normal texture's tangents (the base's or the clear coat's), per
    /// face corner: the primitive's TANGENT, else MikkTSpace's (glTF 2.0
    /// §3.7.2.1); none without a normal texture, or without normals to
    /// build them on.
    fn tangents(
        &self,
        file: Option<gltf::mesh::util::ReadTangents>,
        refs: Option<&[TextureRef; SLOTS]>,
        at: &str,
        path: &str,
        b: &mut Builder,
    ) -> Option<Vec<Vec4>> {
        let (Some(sets), Some(refs)) = (&self.uvs, refs) else {
            return None;
        };
        // One tangent frame serves both normal textures, built on the
        // base's UV set if it has one, else the coat's.
        let normal = [Slot::Normal, Slot::ClearcoatNormal]
            .map(|slot| refs[slot as usize])
            .into_iter()
            .find(|r| r.index != NO_TEXTURE)?;
        match (file, &self.normals) {
            (Some(t), _) => {
                let t: Vec<Vec4> = t.map(Vec4::from).collect();
                (t.len() == self.positions.len())
                    .then(|| self.indices.iter().map(|&i| t[i as usize]).collect())
            }
            (None, Some(n)) => Some(mikktspace_tangents(
                &self.positions,
                n,
                &sets[(normal.tex_coord & 1) as usize],
                &self.indices,
            )),
            (None, None) => {
                b.warn_once(format!(
                    "{path}: {at} has a normal texture but no NORMAL: the texture is ignored there (give the mesh normals)"
                ));
                None
            }
        }
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The vertices [`Self::push_triangles`] pushes: its positions.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Pushes the triangles transformed by `xf` with `material`, and the
    /// UV rows of its slots (`refs`, [`uv_rows`]) where the primitive has
    /// texture coordinates: the vertices once, then the faces over them,
    /// flat where it has no normals.
    pub fn push_triangles(
        &self,
        xf: &MeshTransform,
        refs: Option<&[TextureRef; SLOTS]>,
        material: u32,
        b: &mut Builder,
    ) {
        let base = self.push_vertices(xf, b);
        let flat = self.normals.is_none();
        // The face over vertices `f`, wound for `xf`'s sign.
        let face = |f: &[u32]| {
            let [v0, v1, v2] = [f[0], f[1], f[2]].map(|v| base + v);
            if xf.flip { [v0, v2, v1] } else { [v0, v1, v2] }
        };
        // The material's loader has reported rows past UV_ROWS.
        let rows = refs.map(uv_rows);
        let (Some(sets), Some(rows)) = (&self.uvs, &rows) else {
            // Untextured: the faces on all threads.
            b.push_faces(self.indices.par_chunks_exact(3).map(face), material, flat);
            return;
        };
        let tangents = self.tangents.is_some();
        for (fi, f) in self.indices.chunks_exact(3).enumerate() {
            let tuv = self.triangle_uvs(sets, &rows.rows, xf, fi, f);
            b.push_face_with_uvs(face(f), &tuv, (rows.count, tangents), material, flat);
            if let Some(c) = &self.colors {
                let mut rgba = [0, 1, 2].map(|k| c[f[k] as usize]);
                // The winding flip swaps vertices 1 and 2.
                if xf.flip {
                    rgba.swap(1, 2);
                }
                b.color_last_triangle(TriangleColors { rgba });
            }
        }
    }

    /// Pushes the positions under `xf` with their normals (none, unread,
    /// without normals), on all threads; returns the first one's index.
    fn push_vertices(&self, xf: &MeshTransform, b: &mut Builder) -> u32 {
        let normal = |k: usize| match &self.normals {
            Some(ns) => xf.normal(ns[k]).into(),
            None => [0.0; 3],
        };
        b.push_vertices(self.positions.par_iter().enumerate().map(|(k, &p)| Vertex {
            p: xf.point(p).into(),
            n: normal(k),
        }))
    }

    /// Face `fi`'s (vertices `f`) UVs of every row, transformed at the
    /// vertices, and its tangents.
    fn triangle_uvs(
        &self,
        sets: &[Vec<[f32; 2]>; 2],
        rows: &[TextureRef; UV_ROWS],
        xf: &MeshTransform,
        fi: usize,
        f: &[u32],
    ) -> TriangleUvs {
        // Each row's set, transformed at the vertices.
        let row = |r: &TextureRef| {
            let s = &sets[(r.tex_coord & 1) as usize];
            [0, 1, 2].map(|k| r.uv(Vec2::from(s[f[k] as usize])).to_array())
        };
        // A tangent turns with the mesh; a mirror flips the bitangent's
        // handedness.
        let handedness = if xf.flip { -1.0 } else { 1.0 };
        let tangent = [0, 1, 2].map(|k| match &self.tangents {
            Some(t) => {
                let t = t[fi * 3 + k];
                xf.vector(t.truncate())
                    .normalize_or_zero()
                    .extend(t.w * handedness)
                    .to_array()
            }
            None => [0.0; 4],
        });
        let mut tuv = TriangleUvs {
            rows: rows.map(|r| row(&r)),
            tangent,
        };
        // The winding flip of a mirroring transform swaps vertices 1 and 2;
        // their UVs follow.
        if xf.flip {
            for r in &mut tuv.rows {
                r.swap(1, 2);
            }
            tuv.tangent.swap(1, 2);
        }
        tuv
    }
}

/// MikkTSpace tangents (`bevy_mikktspace`, byte-identical to Mikkelsen's
/// reference) of a primitive's triangles from its positions, normals and
/// the normal texture's UV set, per face corner; a corner the algorithm
/// leaves without one gets none (zero), where the normal texture is
/// then not applied.
fn mikktspace_tangents(
    positions: &[Vec3],
    normals: &[Vec3],
    uvs: &[[f32; 2]],
    indices: &[u32],
) -> Vec<Vec4> {
    struct Mesh<'a> {
        positions: &'a [Vec3],
        normals: &'a [Vec3],
        uvs: &'a [[f32; 2]],
        indices: &'a [u32],
        tangents: Vec<Vec4>,
    }
    impl bevy_mikktspace::Geometry for Mesh<'_> {
        fn num_faces(&self) -> usize {
            self.indices.len() / 3
        }
        fn num_vertices_of_face(&self, _face: usize) -> usize {
            3
        }
        fn position(&self, face: usize, vert: usize) -> [f32; 3] {
            self.positions[self.indices[face * 3 + vert] as usize].to_array()
        }
        fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
            self.normals[self.indices[face * 3 + vert] as usize].to_array()
        }
        fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
            // MikkTSpace's bitangent follows +v; glTF's v points down the
            // image while a normal texture's green points up it (glTF 2.0
            // §3.9.3), so v is flipped: a right-handed mapping gets w = +1
            // and B = cross(N, T) points up the image, as the Khronos sample
            // viewer's derivative tangents do.
            let [u, v] = self.uvs[self.indices[face * 3 + vert] as usize];
            [u, 1.0 - v]
        }
        fn set_tangent(
            &mut self,
            t: Option<bevy_mikktspace::TangentSpace>,
            face: usize,
            vert: usize,
        ) {
            self.tangents[face * 3 + vert] =
                t.map_or(Vec4::ZERO, |t| Vec4::from(t.tangent_encoded()));
        }
    }
    let mut mesh = Mesh {
        positions,
        normals,
        uvs,
        indices,
        tangents: vec![Vec4::ZERO; indices.len()],
    };
    // The crate's error type has no variants: generation cannot fail.
    let _ = bevy_mikktspace::generate_tangents(&mut mesh);
    mesh.tangents
}
