// Mirror of glint-core::instance: an instance's transforms, which take a
// ray into its mesh's frame and the mesh's surface back to the world, in
// the CPU's order of operations (each row's dot product, then its last
// column), so that both backends meet the same triangles at the same t.

struct Instance {
    world_from_object: array<vec4<f32>, 3>,
    object_from_world: array<vec4<f32>, 3>,
    mesh: u32,
    // Its mesh's root in wide_nodes (glint-core's bvh::instances::pack).
    root: u32,
    _pad: vec2<u32>,
}

// affine_apply: M·[p; w] for the rows of a 3×4 matrix.
fn affine_apply(m: array<vec4<f32>, 3>, p: vec3<f32>, w: f32) -> vec3<f32> {
    return vec3<f32>(
        dot3(m[0].xyz, p) + m[0].w * w,
        dot3(m[1].xyz, p) + m[1].w * w,
        dot3(m[2].xyz, p) + m[2].w * w);
}

// Instance::ray_to_object: the same parameter t in the mesh's frame.
fn instance_ray_to_object(inst: Instance, ray: Ray) -> Ray {
    return Ray(affine_apply(inst.object_from_world, ray.origin, 1.0),
        affine_apply(inst.object_from_world, ray.dir, 0.0));
}

// Instance::world_vector: W·[v; 0].
fn instance_world_vector(inst: Instance, v: vec3<f32>) -> vec3<f32> {
    return affine_apply(inst.world_from_object, v, 0.0);
}

// Instance::world_normal: Oᵀ·n, normalised (glam's normalize_or_zero).
fn instance_world_normal(inst: Instance, n: vec3<f32>) -> vec3<f32> {
    let o = inst.object_from_world;
    let v = vec3<f32>(
        dot3(vec3<f32>(o[0].x, o[1].x, o[2].x), n),
        dot3(vec3<f32>(o[0].y, o[1].y, o[2].y), n),
        dot3(vec3<f32>(o[0].z, o[1].z, o[2].z), n));
    let rcp = 1.0 / sqrt(dot3(v, v));
    if (rcp < f32_inf() && rcp > 0.0) {
        return v * rcp;
    }
    return vec3<f32>(0.0);
}

// Instance::world_triangle: the points by W, the normals by Oᵀ.
fn instance_world_triangle(inst: Instance, t: Triangle) -> Triangle {
    var w = t;
    w.p0 = affine_apply(inst.world_from_object, t.p0, 1.0);
    w.p1 = affine_apply(inst.world_from_object, t.p1, 1.0);
    w.p2 = affine_apply(inst.world_from_object, t.p2, 1.0);
    w.n0 = instance_world_normal(inst, t.n0);
    w.n1 = instance_world_normal(inst, t.n1);
    w.n2 = instance_world_normal(inst, t.n2);
    return w;
}
