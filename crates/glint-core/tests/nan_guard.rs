//! NaN never reaches a pixel: scenes built to provoke non-finite values
//! (coordinates near f32 overflow, subnormal radii, needle lobes at grazing,
//! a camera inside an emitter, emitters seen edge-on) render finite images;
//! any non-finite sample is dropped and counted, never accumulated.

use glint_core::brdf::{ALPHA_MAX, Material};
use glint_core::glam::Vec3;
use glint_core::integrator::TraceSettings;
use glint_core::progressive::render;
use glint_core::scene::{Scene, Sphere, Triangle};

mod support;
use support::square_camera;

fn mat(kd: f32, ks: f32, alpha: f32, e: f32) -> Material {
    Material::cook_torrance(Vec3::splat(kd), Vec3::splat(ks), alpha).with_emission(Vec3::splat(e))
}

fn check(name: &str, scene: Scene) -> u64 {
    let mut dropped = 0;
    for mis in glint_core::mis::MisMode::ALL {
        let film = render(
            &scene,
            &TraceSettings {
                mis,
                ..Default::default()
            },
            8,
            8,
            4,
        );
        let img = film.mean();
        assert!(
            img.iter().flatten().all(|v| v.is_finite()),
            "{name} ({}): non-finite pixel",
            mis.name()
        );
        assert!(
            film.sum.iter().flatten().all(|v| v.is_finite()),
            "{name}: non-finite accumulation"
        );
        eprintln!(
            "{name} ({}): {} non-finite samples dropped",
            mis.name(),
            film.dropped
        );
        dropped += film.dropped;
    }
    dropped
}

#[test]
fn provoking_scenes_render_finite_images() {
    let mats = vec![
        ("needle".to_string(), mat(0.0, 1.0, ALPHA_MAX, 0.0)),
        ("light".to_string(), mat(0.0, 0.0, 0.0, 1e30)),
        ("rough".to_string(), mat(0.5, 0.5, 0.0, 0.0)),
    ];
    // Huge coordinates: squared distances near f32::MAX.
    let big = 1e18f32;
    let cam = square_camera(Vec3::new(0.0, 0.0, 3.0 * big), Vec3::ZERO, Vec3::Y, 0.5);
    let tris = vec![
        Triangle::new(
            [
                Vec3::new(-big, -big, 0.0),
                Vec3::new(big, -big, 0.0),
                Vec3::new(0.0, big, 0.0),
            ],
            None,
            0,
            false,
        ),
        Triangle::new(
            [
                Vec3::new(-big, big, big),
                Vec3::new(big, big, big),
                Vec3::new(0.0, big, -big),
            ],
            None,
            1,
            true,
        ),
    ];
    check(
        "huge coordinates",
        Scene::new(cam, mats.clone(), vec![], tris, vec![]).unwrap(),
    );

    // A tiny emitting sphere (radius² subnormal) over a needle-lobe floor
    // seen at grazing.
    let cam = square_camera(
        Vec3::new(0.0, 1e-3, 5.0),
        Vec3::new(0.0, 0.0, -5.0),
        Vec3::Y,
        0.3,
    );
    let floor = vec![
        Triangle::new(
            [
                Vec3::new(-9.0, 0.0, 9.0),
                Vec3::new(9.0, 0.0, 9.0),
                Vec3::new(9.0, 0.0, -9.0),
            ],
            None,
            0,
            false,
        ),
        Triangle::new(
            [
                Vec3::new(-9.0, 0.0, 9.0),
                Vec3::new(9.0, 0.0, -9.0),
                Vec3::new(-9.0, 0.0, -9.0),
            ],
            None,
            0,
            false,
        ),
    ];
    let spheres = vec![
        Sphere {
            center: [0.0, 1.0, -3.0],
            radius: 1e-20,
            material: 1,
            ..Default::default()
        },
        Sphere {
            center: [0.5, 0.5, -2.0],
            radius: 0.3,
            material: 1,
            ..Default::default()
        },
    ];
    check(
        "needle lobe at grazing, tiny light",
        Scene::new(cam, mats.clone(), spheres, floor.clone(), vec![]).unwrap(),
    );

    // The camera inside an emitting sphere, and an emitter seen edge-on.
    let cam = square_camera(
        Vec3::new(0.0, 0.5, 0.0),
        Vec3::new(0.0, 0.5, -1.0),
        Vec3::Y,
        1.0,
    );
    let mut tris = floor;
    tris.push(Triangle::new(
        [
            Vec3::new(-1.0, 0.5, -2.0),
            Vec3::new(1.0, 0.5, -2.0),
            Vec3::new(0.0, 0.5, -3.0),
        ],
        None,
        1,
        false,
    ));
    let spheres = vec![Sphere {
        center: [0.0, 0.5, 0.0],
        radius: 2.0,
        material: 2,
        ..Default::default()
    }];
    let mut m = mats.clone();
    m[2].1.emission = Vec3::splat(1.0);
    check(
        "camera inside an emitter",
        Scene::new(cam, m, spheres, tris.clone(), vec![]).unwrap(),
    );

    // Emission near f32::MAX: sums overflow to +inf. Those samples must be
    // dropped and counted, and the image stays finite.
    let mut m = mats;
    m[1].1.emission = Vec3::splat(f32::MAX / 2.0);
    let cam = square_camera(
        Vec3::new(0.0, 2.0, 4.0),
        Vec3::new(0.0, 0.0, -2.0),
        Vec3::Y,
        1.0,
    );
    let spheres = vec![Sphere {
        center: [0.0, 1.5, -2.0],
        radius: 0.5,
        material: 1,
        ..Default::default()
    }];
    for t in &mut tris {
        t.material = 2;
    }
    let dropped = check(
        "emission near f32::MAX",
        Scene::new(cam, m, spheres, tris, vec![]).unwrap(),
    );
    assert!(
        dropped > 0,
        "overflowing samples were expected (and must be counted)"
    );
}
