//! ms per BVH build (`Bvh::build_in_order`: boxes, the binned SAH tree,
//! the reorder of the faces and the collapse to four children) over 64 UV spheres of
//! 3,968 triangles each in an 8 × 8 grid (253,952 triangles), the shape of
//! `scripts/make-instanced-grid.py`'s scenes at a quarter million.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use glint_core::bvh::Bvh;
use glint_core::geometry::{Geometry, Triangle};
use glint_core::glam::Vec3;
use std::f32::consts::{PI, TAU};

/// A UV sphere of `rings` × `segments` quads (two triangles each) at `c`.
fn sphere(c: Vec3, rings: u32, segments: u32, out: &mut Vec<Triangle>) {
    let at = |i: u32, j: u32| {
        let (theta, phi) = (
            PI * i as f32 / rings as f32,
            TAU * j as f32 / segments as f32,
        );
        c + Vec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            theta.sin() * phi.sin(),
        )
    };
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            out.push(Triangle::new([a, b, c], None, 0, false));
            out.push(Triangle::new([a, c, d], None, 0, false));
        }
    }
}

fn bench(c: &mut Criterion) {
    let mut tris = Vec::new();
    for x in 0..8 {
        for z in 0..8 {
            sphere(
                Vec3::new(2.5 * x as f32, 0.0, 2.5 * z as f32),
                31,
                64,
                &mut tris,
            );
        }
    }
    let tris = Geometry::from_triangles(&tris);
    let mut g = c.benchmark_group("bvh");
    g.sample_size(20);
    g.bench_function(format!("build {} triangles", tris.len()), |b| {
        b.iter_batched(
            || tris.clone(),
            |mut t| Bvh::build_in_order(&mut t),
            BatchSize::LargeInput,
        )
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
