//! Ray queries of a [`Scene`]: the nearest hit, shadow tests and the
//! surface point at a hit.

use glam::{Vec3, Vec4};

use super::Scene;
use crate::brdf::Material;
use crate::coverage::{ALPHA_BLEND, hit_uniform};
use crate::geometry::{NO_UV, Triangle};
use crate::metallic_roughness::textured_material;
use crate::ray::{Hit, HitKind, NO_INSTANCE, Ray, SurfacePoint, intersect_sphere};
use crate::texture::{HitUvs, NO_TEXTURE, Slot, interpolate_uv, normal_mapped};

/// How many surfaces a ray passes through (culled back faces, or
/// transparent hits) before it is taken to meet nothing (the WGSL's
/// `MAX_PASSED_HITS`, the same bound).
pub const MAX_PASSED_HITS: u32 = 128;

/// Ray queries: the nearest hit (spheres by brute force, triangles through
/// the BVH), shadow tests and the surface point at a hit.
impl Scene {
    /// The nearest hit a camera ray sees: [`Scene::intersect`], passing
    /// through the back faces of triangles that cull them
    /// ([`Triangle::culls_camera_ray`]) by searching again beyond each
    /// (t strictly increases, so this ends; at most [`MAX_PASSED_HITS`]).
    /// Rays from surfaces see every face, so that a room of single-sided
    /// walls still holds its light.
    pub fn intersect_camera_ray(&self, ray: &Ray) -> Option<Hit> {
        let mut t_min = 0.0;
        for _ in 0..MAX_PASSED_HITS {
            let hit = self.intersect(ray, t_min, f32::INFINITY)?;
            match hit.kind {
                HitKind::Triangle(i)
                    if self.hit_triangle(i, hit.instance).culls_camera_ray(ray.dir) =>
                {
                    t_min = hit.t;
                }
                _ => return Some(hit),
            }
        }
        None
    }

    /// The nearest surface `ray` meets in (t_min, t_max): the nearest hit,
    /// or where the ray passes through it ([`Scene::passes_through`]), the
    /// next beyond it (at most [`MAX_PASSED_HITS`] passed).
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        if self.coverage.is_empty() {
            return self.nearest_hit(ray, t_min, t_max);
        }
        let mut t_min = t_min;
        for _ in 0..MAX_PASSED_HITS {
            let hit = self.nearest_hit(ray, t_min, t_max)?;
            if !self.passes_through(ray, &hit) {
                return Some(hit);
            }
            t_min = hit.t;
        }
        None
    }

    /// Whether `ray` passes through the surface at `hit`, as its
    /// material's coverage decides ([`crate::coverage`]; opaque without).
    pub fn passes_through(&self, ray: &Ray, hit: &Hit) -> bool {
        let HitKind::Triangle(i) = hit.kind else {
            return false;
        };
        let tri = &self.triangles.faces[i as usize];
        let Some(c) = self.coverage.get(tri.material as usize) else {
            return false;
        };
        if c.is_opaque() {
            return false;
        }
        // A texture's alpha needs the triangle's UVs (which a scene has
        // only where some texture loaded).
        let mut alpha = c.alpha;
        let b0 = 1.0 - hit.b1 - hit.b2;
        if tri.uvs != NO_UV && c.texture != NO_TEXTURE {
            // The base colour's row (an unlit material's texture, its only
            // one, is in row 0 too).
            let row = self
                .material_textures
                .get(tri.material as usize)
                .map_or(0, |m| m.row(Slot::BaseColor));
            let uvs = self.triangle_uvs.row(tri.uvs, row);
            alpha = c.alpha_at(&self.textures, &uvs, Vec3::new(b0, hit.b1, hit.b2));
        }
        if let Some(vc) = self.triangle_colors.get(tri.colors as usize) {
            alpha *= vc.at(b0, hit.b1, hit.b2).w;
        }
        let u = if c.mode == ALPHA_BLEND {
            hit_uniform(i, hit.t, ray.dir)
        } else {
            0.0
        };
        !c.meets(alpha, u)
    }

    /// The nearest hit along `ray` in (t_min, t_max), whatever its coverage.
    pub fn nearest_hit(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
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
                    instance: NO_INSTANCE,
                });
            }
        }
        if let Some(bvh) = &self.bvh
            && let Some(h) = bvh.intersect(ray, t_min, t_best)
        {
            t_best = h.t;
            best = Some(h);
        }
        if let Some(inst) = &self.instances
            && let Some(h) = inst.intersect(ray, t_min, t_best)
        {
            best = Some(h);
        }
        best
    }

    /// Triangle `i` in world space: as stored for the scene's own, through
    /// its instance's transform for an instanced mesh's.
    pub fn hit_triangle(&self, i: u32, instance: u32) -> Triangle {
        let t = self.triangles.triangle(i as usize);
        match &self.instances {
            Some(inst) if instance != NO_INSTANCE => {
                inst.instances[instance as usize].world_triangle(&t)
            }
            _ => t,
        }
    }

    /// Whether anything blocks the segment from `ray.origin` to distance
    /// `t_max` (a surface the ray passes through does not).
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        if !self.coverage.is_empty() {
            return self.intersect(ray, t_min, t_max).is_some();
        }
        if self
            .spheres
            .iter()
            .any(|s| intersect_sphere(ray, s, t_min, t_max).is_some())
        {
            return true;
        }
        self.bvh
            .as_ref()
            .is_some_and(|bvh| bvh.occluded(ray, t_min, t_max))
            || self
                .instances
                .as_ref()
                .is_some_and(|inst| inst.occluded(ray, t_min, t_max))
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
        let t = &self.triangles.faces[i as usize];
        if t.uvs == NO_UV || !mt.is_textured() {
            return m;
        }
        let b0 = 1.0 - hit.b1 - hit.b2;
        // Vertex colours multiply the base colour factor (glTF 2.0
        // §3.9.2: factor × texel × COLOR_0).
        let mut mt = *mt;
        if let Some(vc) = self.triangle_colors.get(t.colors as usize) {
            let c = vc.at(b0, hit.b1, hit.b2);
            for k in 0..3 {
                mt.base_metallic[k] *= c[k];
            }
        }
        let at = HitUvs {
            store: &self.triangle_uvs,
            at: t.uvs,
            b: [b0, hit.b1, hit.b2],
        };
        textured_material(&self.textures, &mt, &at, m.emission)
    }

    /// The shading normals at `hit` on triangle `t` of interpolated vertex
    /// normal `s`: the base's, `s` bent by its material's normal texture,
    /// and the clear coat's, `s` bent by its clearcoatNormalTexture (both
    /// [`normal_mapped`]: the tangent interpolated like the normal, its
    /// handedness vertex 0's). The coat's is `ZERO` (the base's) where the
    /// material has neither texture, as KHR_materials_clearcoat has the
    /// coat keep the vertex normal where the base's is mapped.
    fn mapped_normals(&self, t: &Triangle, hit: &Hit, s: Vec3, ng: Vec3) -> (Vec3, Vec3) {
        let Some(mt) = self.material_textures.get(t.material as usize) else {
            return (s, Vec3::ZERO);
        };
        let has = |slot| mt.slot(slot) != NO_TEXTURE;
        if t.uvs == NO_UV || !(has(Slot::Normal) || has(Slot::ClearcoatNormal)) {
            return (s, Vec3::ZERO);
        }
        let b0 = 1.0 - hit.b1 - hit.b2;
        let [t0, t1, t2] = self.triangle_uvs.tangents(t.uvs).map(Vec4::from);
        let mut tangent = t0.truncate() * b0 + t1.truncate() * hit.b1 + t2.truncate() * hit.b2;
        if let Some(inst) = &self.instances
            && hit.instance != NO_INSTANCE
        {
            tangent = inst.instances[hit.instance as usize].world_vector(tangent);
        }
        let tangent = tangent.extend(t0.w);
        let mapped = |slot| {
            if !has(slot) {
                return s;
            }
            let uv_n = interpolate_uv(
                &self.triangle_uvs.row(t.uvs, mt.row(slot)),
                b0,
                hit.b1,
                hit.b2,
            );
            normal_mapped(&self.textures, mt, slot, uv_n, s, tangent, ng)
        };
        (mapped(Slot::Normal), mapped(Slot::ClearcoatNormal))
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
                    nc: Vec3::ZERO,
                    material: s.material,
                    light: s.light,
                    double_sided: false,
                }
            }
            HitKind::Triangle(i) => {
                let t = &self.hit_triangle(i, hit.instance);
                let ng = t.area_normal().normalize();
                let b0 = 1.0 - hit.b1 - hit.b2;
                let s =
                    (Vec3::from(t.n0) * b0 + Vec3::from(t.n1) * hit.b1 + Vec3::from(t.n2) * hit.b2)
                        .try_normalize()
                        .unwrap_or(ng);
                let (s, sc) = self.mapped_normals(t, hit, s, ng);
                let to_ng_side = |s: Vec3| if s.dot(ng) < 0.0 { -s } else { s };
                SurfacePoint {
                    p,
                    ng,
                    ns: to_ng_side(s),
                    nc: to_ng_side(sc),
                    material: t.material,
                    light: t.light,
                    double_sided: t.double_sided != 0,
                }
            }
        }
    }
}
