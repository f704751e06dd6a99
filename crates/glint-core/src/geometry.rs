//! The primitives a scene is made of, as flat `#[repr(C)]` structs:
//! triangles (as faces over shared vertices, which the GPU uploads as
//! words, [`Geometry::gpu_word`]) and spheres. A leaf module: rays,
//! the BVH, lights and the scene build on it.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

/// Marks "no light" in [`Triangle::light`] and [`Sphere::light`].
pub const NO_LIGHT: u32 = u32::MAX;

/// Marks "no texture coordinates" in [`Triangle::uvs`].
pub const NO_UV: u32 = u32::MAX;

/// A triangle's texture coordinates at its three vertices, one row per
/// distinct UV mapping its material's textures use (a `texCoord` set with
/// a `KHR_texture_transform` applied, [`crate::texture::uv_rows`]), so
/// slots that share a mapping share a row; and the vertex tangents a
/// normal texture is read in (xyz, and w = ±1, the bitangent's
/// handedness: glTF's `TANGENT`, or MikkTSpace's); a hit's, as
/// `Scene::triangle_uvs` ([`UvStore`]) stores it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct TriangleUvs {
    /// The UV rows: each a `texCoord` set under one `KHR_texture_transform`
    /// at the three vertices; a slot reads the row
    /// [`crate::texture::MaterialTextures::row`] names.
    pub rows: [[[f32; 2]; 3]; crate::texture::UV_ROWS],
    pub tangent: [[f32; 4]; 3],
}

/// Words a [`UvStore`] block takes per UV row (three vertices' `(u, v)`)
/// and for the tangents (three vertices' `(x, y, z, w)`); its layout word's
/// bit that says it has tangents (the rest is its row count).
pub const UV_ROW_WORDS: u32 = 6;
pub const UV_TANGENT_WORDS: u32 = 12;
pub const UV_HAS_TANGENTS: u32 = 1 << 3;

/// The scene's texture coordinates (`triangle_uvs` on the GPU): each
/// textured triangle's block of words (`f32` bits), which its
/// [`Triangle::uvs`] names by its first word. A block is a layout word
/// (`rows | UV_HAS_TANGENTS` where it has tangents), then its material's
/// UV rows ([`crate::texture::uv_rows`]: as many as its slots have distinct
/// mappings) at the three vertices, [`UV_ROW_WORDS`] a row, then the three
/// vertex tangents where a normal texture reads them. A material whose
/// slots share one mapping stores 7 words (28 bytes) a triangle, 19 (76
/// bytes) with a normal texture, where a [`TriangleUvs`] of every row and
/// the tangents took 192.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UvStore {
    pub words: Vec<u32>,
}

impl UvStore {
    /// Appends the block of `uvs`' first `rows` rows (at least one) and,
    /// with `tangents`, its tangents; returns its first word, the
    /// triangle's `uvs`.
    pub fn push(&mut self, uvs: &TriangleUvs, rows: usize, tangents: bool) -> u32 {
        let rows = rows.clamp(1, crate::texture::UV_ROWS);
        let at = self.words.len();
        let most = 1 + rows * UV_ROW_WORDS as usize + UV_TANGENT_WORDS as usize;
        assert!(
            at + most < NO_UV as usize,
            "the texture coordinates exceed 16 GiB"
        );
        let layout = rows as u32 | if tangents { UV_HAS_TANGENTS } else { 0 };
        self.words.push(layout);
        let bits = |x: &f32| x.to_bits();
        for row in &uvs.rows[..rows] {
            self.words.extend(row.iter().flatten().map(bits));
        }
        if tangents {
            self.words.extend(uvs.tangent.iter().flatten().map(bits));
        }
        at as u32
    }

    /// A store of each of `uvs` with every row and its tangents, and each
    /// one's first word (for scenes made in code).
    pub fn of_every_row(uvs: &[TriangleUvs]) -> (Self, Vec<u32>) {
        let mut store = Self::default();
        let at = uvs
            .iter()
            .map(|u| store.push(u, crate::texture::UV_ROWS, true))
            .collect();
        (store, at)
    }

    fn f(&self, w: u32) -> f32 {
        f32::from_bits(self.words[w as usize])
    }

    /// How many UV rows the block at `at` holds (its layout word without
    /// the tangents bit).
    fn rows_of(&self, at: u32) -> u32 {
        self.words[at as usize] & (UV_HAS_TANGENTS - 1)
    }

    /// Row `row` of the block at `at` at the three vertices; a row past
    /// the block's reads its first (as a slot past [`crate::texture::UV_ROWS`]
    /// mappings does).
    pub fn row(&self, at: u32, row: usize) -> [[f32; 2]; 3] {
        let r = if row as u32 >= self.rows_of(at) {
            0
        } else {
            row as u32
        };
        let w = at + 1 + UV_ROW_WORDS * r;
        [0, 1, 2].map(|k| [self.f(w + 2 * k), self.f(w + 2 * k + 1)])
    }

    /// The block's vertex tangents (zero where it has none).
    pub fn tangents(&self, at: u32) -> [[f32; 4]; 3] {
        if self.words[at as usize] & UV_HAS_TANGENTS == 0 {
            return [[0.0; 4]; 3];
        }
        let w = at + 1 + UV_ROW_WORDS * self.rows_of(at);
        [0, 1, 2].map(|k| std::array::from_fn(|c| self.f(w + 4 * k + c as u32)))
    }

    /// The block at `at` as a [`TriangleUvs`] (the rows it lacks zero).
    pub fn triangle(&self, at: u32) -> TriangleUvs {
        let rows = self.rows_of(at) as usize;
        TriangleUvs {
            rows: std::array::from_fn(|r| {
                if r < rows {
                    self.row(at, r)
                } else {
                    [[0.0; 2]; 3]
                }
            }),
            tangent: self.tangents(at),
        }
    }

    pub fn bytes(&self) -> usize {
        self.words.len() * 4
    }
}

/// A triangle in world space with its vertex normals (the geometric normal
/// where the input had none). Emission, if its material has any, leaves the
/// front face only (counter-clockwise winding, the side `(p1−p0)×(p2−p0)`
/// faces) unless `double_sided` is 1. A camera ray passes through its back
/// face when `camera_culls_back` is 1 (a glTF material with `doubleSided:
/// false`, whose back faces the spec culls; [`Triangle::culls_camera_ray`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Triangle {
    pub p0: [f32; 3],
    pub material: u32,
    pub p1: [f32; 3],
    pub light: u32,
    pub p2: [f32; 3],
    pub double_sided: u32,
    pub n0: [f32; 3],
    /// Its block's first word in `Scene::triangle_uvs` ([`UvStore`]), or
    /// [`NO_UV`].
    pub uvs: u32,
    pub n1: [f32; 3],
    pub camera_culls_back: u32,
    pub n2: [f32; 3],
    /// Its vertex colours' index in `Scene::triangle_colors`, or
    /// [`NO_COLOR`].
    pub colors: u32,
}

/// [`Triangle::colors`] of a triangle without vertex colours.
pub const NO_COLOR: u32 = u32::MAX;

/// A triangle's vertex colours (glTF's `COLOR_0`, linear RGBA), which
/// multiply its material's base colour and alpha where they are
/// interpolated ([`TriangleColors::at`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct TriangleColors {
    pub rgba: [[f32; 4]; 3],
}

impl Default for TriangleColors {
    fn default() -> Self {
        Self {
            rgba: [[1.0; 4]; 3],
        }
    }
}

impl TriangleColors {
    /// The colour at barycentrics `(b0, b1, b2)`: `c₀·b0 + c₁·b1 + c₂·b2`.
    pub fn at(&self, b0: f32, b1: f32, b2: f32) -> glam::Vec4 {
        let [c0, c1, c2] = self.rgba.map(glam::Vec4::from);
        c0 * b0 + c1 * b1 + c2 * b2
    }
}

impl Triangle {
    pub fn new(p: [Vec3; 3], n: Option<[Vec3; 3]>, material: u32, double_sided: bool) -> Self {
        let ng = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        let n = n.unwrap_or([ng; 3]);
        Self {
            p0: p[0].into(),
            p1: p[1].into(),
            p2: p[2].into(),
            n0: n[0].into(),
            n1: n[1].into(),
            n2: n[2].into(),
            material,
            light: NO_LIGHT,
            double_sided: u32::from(double_sided),
            uvs: NO_UV,
            colors: NO_COLOR,
            ..Default::default()
        }
    }

    /// Whether a camera ray along `dir` passes through it: it culls back
    /// faces, and `dir` leaves through the back (along the front's normal).
    pub fn culls_camera_ray(&self, dir: Vec3) -> bool {
        self.camera_culls_back != 0 && dir.dot(self.area_normal()) > 0.0
    }

    pub fn vertices(&self) -> [Vec3; 3] {
        [self.p0.into(), self.p1.into(), self.p2.into()]
    }

    /// `(p1 − p0) × (p2 − p0)`: twice the area, pointing out of the front.
    pub fn area_normal(&self) -> Vec3 {
        let [a, b, c] = self.vertices();
        (b - a).cross(c - a)
    }

    pub fn area(&self) -> f32 {
        0.5 * self.area_normal().length()
    }
}

/// A vertex a mesh's triangles share: its position and normal (in the
/// scene's frame, or an instanced mesh's own).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    pub p: [f32; 3],
    pub n: [f32; 3],
}

/// [`Face::flags`]: emission leaves the back face too
/// ([`Triangle::double_sided`]).
pub const FACE_DOUBLE_SIDED: u32 = 1;
/// [`Face::flags`]: camera rays pass through the back face
/// ([`Triangle::camera_culls_back`]).
pub const FACE_CULLS_CAMERA: u32 = 2;
/// [`Face::flags`]: flat, its normal the face's at every vertex (a mesh
/// without normals, whose vertices' normals go unread).
pub const FACE_FLAT: u32 = 4;

/// A stored triangle: its vertices' indices in [`Geometry::vertices`] and
/// the rest of what a [`Triangle`] carries (32 bytes where a `Triangle`
/// is 96: a closed mesh has about half as many vertices as triangles).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Face {
    pub v: [u32; 3],
    pub material: u32,
    pub light: u32,
    pub uvs: u32,
    pub colors: u32,
    /// [`FACE_DOUBLE_SIDED`] | [`FACE_CULLS_CAMERA`] | [`FACE_FLAT`].
    pub flags: u32,
}

/// Triangles as indexed vertices: each [`Face`] names three of
/// `vertices`, which the faces of a mesh share. [`Geometry::triangle`]
/// gives face `i` as the [`Triangle`] it stands for, bit for bit the
/// values the triangle held.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Geometry {
    pub faces: Vec<Face>,
    pub vertices: Vec<Vertex>,
}

impl Geometry {
    pub fn len(&self) -> usize {
        self.faces.len()
    }

    pub fn is_empty(&self) -> bool {
        self.faces.is_empty()
    }

    /// The vertices of face `i`.
    #[inline]
    pub fn positions(&self, i: usize) -> [Vec3; 3] {
        self.faces[i]
            .v
            .map(|v| Vec3::from(self.vertices[v as usize].p))
    }

    /// Face `i` as a [`Triangle`]. A flat face's normal is
    /// [`Triangle::new`]'s, made unit once more as the load makes every
    /// vertex normal ([`Geometry::flat_normal`]).
    #[inline]
    pub fn triangle(&self, i: usize) -> Triangle {
        let f = &self.faces[i];
        let [mut a, mut b, mut c] = f.v.map(|v| self.vertices[v as usize]);
        if f.flags & FACE_FLAT != 0 {
            let n = Self::flat_normal([a.p, b.p, c.p].map(Vec3::from)).to_array();
            (a.n, b.n, c.n) = (n, n, n);
        }
        Triangle {
            p0: a.p,
            material: f.material,
            p1: b.p,
            light: f.light,
            p2: c.p,
            double_sided: u32::from(f.flags & FACE_DOUBLE_SIDED != 0),
            n0: a.n,
            uvs: f.uvs,
            n1: b.n,
            camera_culls_back: u32::from(f.flags & FACE_CULLS_CAMERA != 0),
            n2: c.n,
            colors: f.colors,
        }
    }

    /// A flat face's normal: `normalize(normalize_or_zero((p1 − p0) ×
    /// (p2 − p0)))`, the value a triangle made without normals held once
    /// loaded.
    pub fn flat_normal(p: [Vec3; 3]) -> Vec3 {
        (p[1] - p[0])
            .cross(p[2] - p[0])
            .normalize_or_zero()
            .normalize()
    }

    /// The positions of the vertices `faces` name, each once, in vertex
    /// order: what a box or bound over those faces' vertices reads (a
    /// mesh's vertex is shared by about six of its faces' corners). The
    /// marks span the faces' own vertex range, which for a mesh appended
    /// whole is its vertices, not the scene's.
    pub fn referenced_positions(&self, faces: std::ops::Range<usize>) -> Vec<Vec3> {
        let faces = &self.faces[faces];
        let Some((lo, hi)) = faces
            .iter()
            .flat_map(|f| f.v)
            .fold(None, |r: Option<(u32, u32)>, v| {
                Some(r.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
            })
        else {
            return Vec::new();
        };
        let mut used = vec![false; (hi - lo) as usize + 1];
        for v in faces.iter().flat_map(|f| f.v) {
            used[(v - lo) as usize] = true;
        }
        (self.vertices[lo as usize..=hi as usize].iter().zip(used))
            .filter(|(_, u)| *u)
            .map(|(v, _)| Vec3::from(v.p))
            .collect()
    }

    /// Every face as a [`Triangle`], in order.
    pub fn triangles(&self) -> impl ExactSizeIterator<Item = Triangle> + '_ {
        (0..self.len()).map(|i| self.triangle(i))
    }

    /// Appends `t` as a face of three vertices of its own.
    pub fn push(&mut self, t: &Triangle) {
        let v = self.vertices.len() as u32;
        self.vertices
            .extend([(t.p0, t.n0), (t.p1, t.n1), (t.p2, t.n2)].map(|(p, n)| Vertex { p, n }));
        self.faces.push(Face::of(t, [v, v + 1, v + 2]));
    }

    /// Appends `other`'s faces and vertices (its indices moved past ours).
    pub fn append(&mut self, other: &Geometry) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.faces.extend(other.faces.iter().map(|f| Face {
            v: f.v.map(|v| v + base),
            ..*f
        }));
    }

    /// The triangles, each a face of three vertices of its own.
    pub fn from_triangles(tris: &[Triangle]) -> Geometry {
        let mut g = Geometry::default();
        g.faces.reserve(tris.len());
        g.vertices.reserve(3 * tris.len());
        tris.iter().for_each(|t| g.push(t));
        g
    }

    /// The bytes its arrays hold (their lengths, not capacities).
    pub fn bytes(&self) -> usize {
        self.faces.len() * size_of::<Face>() + self.vertices.len() * size_of::<Vertex>()
    }
}

/// [`Geometry::gpu_word`]: the 16-byte words a face takes.
pub const FACE_WORDS: u32 = 2;

impl Geometry {
    /// The first word of the vertices in [`Geometry::gpu_word`]'s stream:
    /// past the faces, at a multiple of three.
    pub fn gpu_vertex_words_at(&self) -> u64 {
        (u64::from(FACE_WORDS) * self.faces.len() as u64).next_multiple_of(3)
    }

    /// How many 16-byte words the GPU's form takes.
    pub fn gpu_words(&self) -> u64 {
        Self::gpu_words_of(self.faces.len() as u64, self.vertices.len() as u64)
    }

    /// [`Geometry::gpu_words`] of `faces` faces over `vertices` vertices.
    pub fn gpu_words_of(faces: u64, vertices: u64) -> u64 {
        (u64::from(FACE_WORDS) * faces).next_multiple_of(3) + 3 * vertices.div_ceil(2)
    }

    /// Word `w` of the GPU's form (`triangle_words.wgsl`'s `triangle`
    /// rebuilds a [`Geometry::triangle`] from it): the faces first,
    /// [`FACE_WORDS`] each, `(v0, v1, v2, material)` and `(light, uvs,
    /// colors, flags)` with each `v` its vertex's word; then the vertices
    /// from [`Geometry::gpu_vertex_words_at`], three words a pair:
    /// `(p.xyz, n.x)` of the even vertex, of the odd, and `(n.yz)` of both.
    /// A position is then one word `w` and the rest of its normal half of
    /// word `w − w mod 3 + 2` (the half `w mod 3`): 16 bytes a face and 24
    /// a vertex, against a [`Triangle`]'s 96; a hit test uses a face's
    /// first word and its three positions (a shader compiler may drop the
    /// normals' reads where only the positions are used).
    pub fn gpu_word(&self, w: u64) -> [u32; 4] {
        let at = self.gpu_vertex_words_at();
        let faces = u64::from(FACE_WORDS) * self.faces.len() as u64;
        if w < faces {
            let f = &self.faces[(w / 2) as usize];
            return if w.is_multiple_of(2) {
                let [a, b, c] = f.v.map(|v| {
                    u32::try_from(at + 3 * u64::from(v / 2) + u64::from(v % 2))
                        .expect("the GPU's words are counted in u32")
                });
                [a, b, c, f.material]
            } else {
                [f.light, f.uvs, f.colors, f.flags]
            };
        }
        if w < at {
            return [0; 4];
        }
        let (pair, r) = ((w - at) / 3, (w - at) % 3);
        let vertex = |k: u64| self.vertices.get(k as usize).copied().unwrap_or_default();
        let (even, odd) = (vertex(2 * pair), vertex(2 * pair + 1));
        let bits = |x: f32| x.to_bits();
        match r {
            0 | 1 => {
                let v = if r == 0 { even } else { odd };
                [bits(v.p[0]), bits(v.p[1]), bits(v.p[2]), bits(v.n[0])]
            }
            _ => [even.n[1], even.n[2], odd.n[1], odd.n[2]].map(bits),
        }
    }
}

impl Face {
    /// `t`'s face over vertices `v`.
    pub fn of(t: &Triangle, v: [u32; 3]) -> Face {
        Face {
            v,
            material: t.material,
            light: t.light,
            uvs: t.uvs,
            colors: t.colors,
            flags: if t.double_sided != 0 {
                FACE_DOUBLE_SIDED
            } else {
                0
            } | if t.camera_culls_back != 0 {
                FACE_CULLS_CAMERA
            } else {
                0
            },
        }
    }
}

/// An analytic sphere; emission leaves its outside.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Sphere {
    pub center: [f32; 3],
    pub radius: f32,
    pub material: u32,
    pub light: u32,
    pub _pad: [u32; 2],
}

/// The centre and radius of the sphere around the bounding box of every
/// finite triangle vertex and sphere; `None` for an empty scene. (A flat
/// or point-like scene gets radius 1.)
pub fn bounding_sphere(triangles: &Geometry, spheres: &[Sphere]) -> Option<(Vec3, f32)> {
    bounding_sphere_of(&triangles.faces, triangles, spheres, &[])
}

/// [`bounding_sphere`] of `faces` (of `geometry`'s) with more points (the
/// corners of instances' world boxes).
pub fn bounding_sphere_of(
    faces: &[Face],
    geometry: &Geometry,
    spheres: &[Sphere],
    points: &[Vec3],
) -> Option<(Vec3, f32)> {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    let mut add = |p: Vec3, r: f32| {
        if p.is_finite() && r.is_finite() {
            lo = lo.min(p - r);
            hi = hi.max(p + r);
        }
    };
    for f in faces {
        for v in f.v {
            add(Vec3::from(geometry.vertices[v as usize].p), 0.0);
        }
    }
    for s in spheres {
        add(Vec3::from(s.center), s.radius.max(0.0));
    }
    for &p in points {
        add(p, 0.0);
    }
    if !(lo.cmple(hi).all()) {
        return None;
    }
    let r = 0.5 * (hi - lo).length();
    Some((0.5 * (lo + hi), if r > 0.0 { r } else { 1.0 }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `triangle_words.wgsl`'s `triangle`, over [`Geometry::gpu_word`]'s
    /// words: the faces' words name their vertices' positions, each
    /// normal's rest in its pair's third word.
    fn triangle_from_words(words: &[[u32; 4]], i: usize) -> Triangle {
        let (f0, f1) = (words[2 * i], words[2 * i + 1]);
        let f = |x: u32| f32::from_bits(x);
        let vertex = |w: u32| {
            let word = words[w as usize];
            let yz = words[(w - w % 3 + 2) as usize];
            let (y, z) = if w.is_multiple_of(3) {
                (yz[0], yz[1])
            } else {
                (yz[2], yz[3])
            };
            (
                [f(word[0]), f(word[1]), f(word[2])],
                [f(word[3]), f(y), f(z)],
            )
        };
        let [(p0, mut n0), (p1, mut n1), (p2, mut n2)] = [f0[0], f0[1], f0[2]].map(vertex);
        if f1[3] & FACE_FLAT != 0 {
            let n = Geometry::flat_normal([p0, p1, p2].map(Vec3::from)).to_array();
            (n0, n1, n2) = (n, n, n);
        }
        Triangle {
            p0,
            material: f0[3],
            p1,
            light: f1[0],
            p2,
            double_sided: u32::from(f1[3] & FACE_DOUBLE_SIDED != 0),
            n0,
            uvs: f1[1],
            n1,
            camera_culls_back: u32::from(f1[3] & FACE_CULLS_CAMERA != 0),
            n2,
            colors: f1[2],
        }
    }

    /// The GPU's words rebuild every face's triangle bit for bit: faces
    /// over even and odd vertices (an odd count, so the last pair is half
    /// empty), one face flat, flags, lights, UV and colour rows; an odd
    /// number of faces, so the vertices start past a word of padding. A
    /// vertex named by its index instead of its word, or a normal's half
    /// swapped, fails it.
    #[test]
    fn gpu_words_rebuild_the_triangles() {
        let vertices: Vec<Vertex> = (0..7)
            .map(|k| {
                let x = k as f32;
                Vertex {
                    p: [x, x * x * 0.5, 1.0 - x],
                    n: [0.1 * x, 0.5 + 0.01 * x, -0.3 * x],
                }
            })
            .collect();
        let faces = [[0, 1, 2], [3, 5, 6], [6, 4, 1], [2, 3, 4], [5, 0, 6]]
            .iter()
            .enumerate()
            .map(|(i, &v)| Face {
                v,
                material: i as u32,
                light: if i == 1 { 9 } else { NO_LIGHT },
                uvs: if i == 2 { 4 } else { NO_UV },
                colors: if i == 3 { 7 } else { NO_COLOR },
                flags: [0, FACE_DOUBLE_SIDED, FACE_FLAT, FACE_CULLS_CAMERA, 7][i],
            })
            .collect();
        let g = Geometry { faces, vertices };
        assert_eq!(g.gpu_vertex_words_at(), 12);
        assert_eq!(g.gpu_words(), 12 + 3 * 4);
        let words: Vec<[u32; 4]> = (0..g.gpu_words()).map(|w| g.gpu_word(w)).collect();
        for i in 0..g.len() {
            let (gpu, cpu) = (triangle_from_words(&words, i), g.triangle(i));
            assert_eq!(
                bytemuck::bytes_of(&gpu),
                bytemuck::bytes_of(&cpu),
                "face {i}"
            );
        }
    }

    /// A mesh's referenced positions are its faces' vertices, each once in
    /// vertex order: not a vertex no face names, not another mesh's. Two
    /// meshes appended, the second with an unreferenced vertex between
    /// its used ones and a vertex two faces share.
    #[test]
    fn referenced_positions_are_the_faces_vertices_once() {
        let vertex = |x: f32| Vertex {
            p: [x, 0.0, 0.0],
            n: [0.0, 0.0, 1.0],
        };
        let mesh = |xs: &[f32], faces: &[[u32; 3]]| Geometry {
            vertices: xs.iter().map(|&x| vertex(x)).collect(),
            faces: faces
                .iter()
                .map(|&v| Face {
                    v,
                    ..Face::default()
                })
                .collect(),
        };
        let mut g = mesh(&[0.0, 1.0, 2.0], &[[0, 1, 2]]);
        g.append(&mesh(
            &[10.0, 11.0, 12.0, 13.0, 14.0],
            &[[0, 2, 3], [3, 2, 4]],
        ));
        let xs = |ps: Vec<Vec3>| ps.iter().map(|p| p.x).collect::<Vec<_>>();
        assert_eq!(xs(g.referenced_positions(1..3)), [10.0, 12.0, 13.0, 14.0]);
        assert_eq!(xs(g.referenced_positions(0..1)), [0.0, 1.0, 2.0]);
        assert_eq!(
            xs(g.referenced_positions(0..3)),
            [0.0, 1.0, 2.0, 10.0, 12.0, 13.0, 14.0]
        );
        assert!(g.referenced_positions(1..1).is_empty());
    }

    /// Blocks of every layout (one to six rows, with and without tangents)
    /// give back the rows and tangents pushed, each at its own first word
    /// and in its own size (1 + 6·rows + 12 words); a row past a block's
    /// reads its first, and a block without tangents reads zero ones. A
    /// row read at the wrong stride, tangents read before the rows, or
    /// the row count taken with the tangents bit, fails.
    #[test]
    fn uv_blocks_give_back_what_was_pushed() {
        let uvs = |seed: f32| TriangleUvs {
            rows: std::array::from_fn(|r| {
                std::array::from_fn(|k| [seed + r as f32 + 0.1 * k as f32, -seed - 0.01 * r as f32])
            }),
            tangent: std::array::from_fn(|k| {
                [seed, k as f32, 0.5, if k == 1 { -1.0 } else { 1.0 }]
            }),
        };
        let mut store = UvStore::default();
        let mut blocks = Vec::new();
        for rows in 1..=crate::texture::UV_ROWS {
            for tangents in [false, true] {
                let t = uvs(10.0 * blocks.len() as f32);
                let before = store.words.len();
                let at = store.push(&t, rows, tangents);
                assert_eq!(at as usize, before);
                let size = 1 + 6 * rows + if tangents { 12 } else { 0 };
                assert_eq!(
                    store.words.len() - before,
                    size,
                    "{rows} rows, tangents {tangents}"
                );
                blocks.push((at, t, rows, tangents));
            }
        }
        for (at, t, rows, tangents) in blocks {
            for r in 0..crate::texture::UV_ROWS {
                let want = if r < rows { t.rows[r] } else { t.rows[0] };
                assert_eq!(store.row(at, r), want, "block at {at}, row {r}");
            }
            let want = if tangents { t.tangent } else { [[0.0; 4]; 3] };
            assert_eq!(store.tangents(at), want, "block at {at}");
            let whole = store.triangle(at);
            assert_eq!(whole.rows[..rows], t.rows[..rows]);
            assert!(
                whole.rows[rows..]
                    .iter()
                    .flatten()
                    .flatten()
                    .all(|&x| x == 0.0)
            );
        }
    }
}
