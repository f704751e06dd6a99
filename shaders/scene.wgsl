// Mirror of glint-core::scene's ray queries: the nearest hit (spheres by
// brute force, triangles through the BVH of bvh.wgsl), the shadow test, and
// the surface point at a hit.

// Scene::intersect: the nearest surface the ray meets, passing through
// those its coverage lets it (coverage.wgsl).
fn scene_intersect(ray: Ray, t_min: f32, t_max: f32) -> Hit {
    if (!HAS_COVERAGE) {
        return scene_nearest_hit(ray, t_min, t_max);
    }
    var t_lo = t_min;
    for (var k = 0u; k < MAX_PASSED_HITS; k = k + 1u) {
        let hit = scene_nearest_hit(ray, t_lo, t_max);
        if (hit.kind == 0u || !passes_through(ray, hit)) {
            return hit;
        }
        t_lo = hit.t;
    }
    return no_hit();
}

// Scene::nearest_hit.
fn scene_nearest_hit(ray: Ray, t_min: f32, t_max: f32) -> Hit {
    var best = no_hit();
    var t_best = t_max;
    if (HAS_SPHERES) {
        for (var i = 0u; i < arrayLength(&spheres); i = i + 1u) {
            let t = intersect_sphere(ray, spheres[i], t_min, t_best);
            if (t >= 0.0) {
                t_best = t;
                best = Hit(t, 1u, i, 0.0, 0.0, NO_INSTANCE);
            }
        }
    }
    if (HAS_TRIANGLES) {
        best = bvh_intersect(ray, t_min, t_best, best);
        if (best.kind != 0u) {
            t_best = best.t;
        }
    }
    if (HAS_INSTANCES) {
        best = instances_intersect(ray, t_min, t_best, best);
    }
    return best;
}

// Triangle::culls_camera_ray.
fn triangle_culls_camera_ray(t: Triangle, dir: vec3<f32>) -> bool {
    return t.camera_culls_back != 0u && dot3(dir, cross3(t.p1 - t.p0, t.p2 - t.p0)) > 0.0;
}

// Scene::intersect_camera_ray: the nearest hit, passing through the back
// faces of triangles that cull them.
fn scene_intersect_camera_ray(ray: Ray) -> Hit {
    var t_min = 0.0;
    for (var k = 0u; k < MAX_PASSED_HITS; k = k + 1u) {
        let hit = scene_intersect(ray, t_min, f32_inf());
        if (HAS_CAMERA_CULLING && hit.kind == 2u && triangle_culls_camera_ray(hit_triangle(hit), ray.dir)) {
            t_min = hit.t;
            continue;
        }
        return hit;
    }
    return no_hit();
}

fn scene_occluded(ray: Ray, t_min: f32, t_max: f32) -> bool {
    if (HAS_COVERAGE) {
        return scene_intersect(ray, t_min, t_max).kind != 0u;
    }
    if (HAS_SPHERES) {
        for (var i = 0u; i < arrayLength(&spheres); i = i + 1u) {
            if (intersect_sphere(ray, spheres[i], t_min, t_max) >= 0.0) {
                return true;
            }
        }
    }
    if (HAS_TRIANGLES && bvh_occluded(ray, t_min, t_max)) {
        return true;
    }
    if (HAS_INSTANCES) {
        return instances_occluded(ray, t_min, t_max);
    }
    return false;
}

struct SurfacePoint {
    p: vec3<f32>,
    ng: vec3<f32>,
    ns: vec3<f32>,
    // The clear coat's shading normal, 0 where it is ns.
    nc: vec3<f32>,
    material: u32,
    light: u32,
    double_sided: bool,
}

fn surface(ray: Ray, hit: Hit) -> SurfacePoint {
    let p = ray.origin + ray.dir * hit.t;
    if (hit.kind == 1u) {
        let s = spheres[hit.index];
        let n = normalize3(p - s.center);
        return SurfacePoint(p, n, n, vec3<f32>(0.0), s.material, s.light, false);
    }
    let t = hit_triangle(hit);
    let ng = normalize3(cross3(t.p1 - t.p0, t.p2 - t.p0));
    let b0 = 1.0 - hit.b1 - hit.b2;
    let s = t.n0 * b0 + t.n1 * hit.b1 + t.n2 * hit.b2;
    let rcp = 1.0 / sqrt(dot3(s, s));
    var sn = ng;
    if (rcp < f32_inf() && rcp > 0.0) {
        sn = s * rcp;
    }
    var sc = vec3<f32>(0.0);
    if (HAS_TEXTURES) {
        let mapped = mapped_normals(t, hit, sn, ng);
        sn = mapped.base;
        sc = mapped.coat;
    }
    return SurfacePoint(p, ng, to_ng_side(sn, ng), to_ng_side(sc, ng), t.material, t.light, t.double_sided != 0u);
}

fn to_ng_side(s: vec3<f32>, ng: vec3<f32>) -> vec3<f32> {
    if (dot3(s, ng) < 0.0) {
        return -s;
    }
    return s;
}

// Scene::mapped_normals: the base's shading normal and the clear coat's (0
// where the material has neither normal texture).
struct MappedNormals {
    base: vec3<f32>,
    coat: vec3<f32>,
}

// Scene::mapped_normals: the vertex normal s bent by the material's normal
// texture and by its clearcoatNormalTexture, where it has them (the
// tangent interpolated like the normal, its handedness vertex 0's).
fn mapped_normals(t: Triangle, hit: Hit, s: vec3<f32>, ng: vec3<f32>) -> MappedNormals {
    let mt = material_textures[t.material];
    let has_base = mt.slots[SLOT_NORMAL] != NO_TEXTURE;
    let has_coat = mt.slots[SLOT_CLEARCOAT_NORMAL] != NO_TEXTURE;
    if (t.uvs == NO_UV || !(has_base || has_coat)) {
        return MappedNormals(s, vec3<f32>(0.0));
    }
    let tangents = triangle_uv_tangents(t.uvs);
    let b0 = 1.0 - hit.b1 - hit.b2;
    var tangent3 = tangents[0].xyz * b0 + tangents[1].xyz * hit.b1 + tangents[2].xyz * hit.b2;
    if (HAS_INSTANCES && hit.instance != NO_INSTANCE) {
        tangent3 = instance_world_vector(instances[hit.instance], tangent3);
    }
    let tangent = vec4<f32>(tangent3, tangents[0].w);
    var base = s;
    if (has_base) {
        let uv_n = interpolate_uv(triangle_uv_row(t.uvs, material_row(mt, SLOT_NORMAL)), b0, hit.b1, hit.b2);
        base = normal_mapped(mt, SLOT_NORMAL, uv_n, s, tangent, ng);
    }
    var coat = s;
    if (has_coat) {
        let uv_c = interpolate_uv(triangle_uv_row(t.uvs, material_row(mt, SLOT_CLEARCOAT_NORMAL)), b0, hit.b1, hit.b2);
        coat = normal_mapped(mt, SLOT_CLEARCOAT_NORMAL, uv_c, s, tangent, ng);
    }
    return MappedNormals(base, coat);
}

// TriangleColors::at.
fn triangle_color_at(i: u32, b0: f32, b1: f32, b2: f32) -> vec4<f32> {
    let c = triangle_colors[i].rgba;
    return c[0] * b0 + c[1] * b1 + c[2] * b2;
}

// Scene::shading_material: the stored material, or a textured material's
// value at the hit's UVs (interpolate_uv).
fn shading_material(hit: Hit, material: u32) -> Material {
    let m = materials[material];
    if (!HAS_TEXTURES || hit.kind != 2u) {
        return m;
    }
    let mt = material_textures[material];
    let t = triangle(hit.index);
    if (t.uvs == NO_UV || !is_textured(mt)) {
        return m;
    }
    let b0 = 1.0 - hit.b1 - hit.b2;
    // Vertex colours multiply the base colour factor.
    var mtc = mt;
    if (HAS_VERTEX_COLORS && t.colors != NO_COLOR) {
        let c = triangle_color_at(t.colors, b0, hit.b1, hit.b2);
        mtc.base_metallic = vec4<f32>(mt.base_metallic.xyz * c.xyz, mt.base_metallic.w);
    }
    return textured_material(mtc, HitUvs(t.uvs, vec3<f32>(b0, hit.b1, hit.b2)), m.emission);
}

