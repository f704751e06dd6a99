//! The inspector's CPU backend (`glint_core::background`): a copy of the
//! scene that follows the document's edits is the edited scene, and the
//! worker's passes, across edits, camera moves and pauses, are the batch
//! renderer's bit for bit.

use std::time::{Duration, Instant};

use glint_core::background::{BackgroundRenderer, PREVIEW_PASS, PREVIEW_STRIDE};
use glint_core::brdf::ParamValue;
use glint_core::film::Film;
use glint_core::glam::Vec3;
use glint_core::integrator::{TraceSettings, trace_pixel};
use glint_core::io::{EnvironmentChoice, LoadOptions, load_scene};
use glint_core::light::Environment;
use glint_core::progressive::render;
use glint_core::scene::{LightsChange, Scene, SceneChange};

mod support;
use support::test_data;

/// `copy.follow(scene, change)` and the two scenes, whole, as Debug
/// prints them (every field, derived state included).
fn follow_and_compare(copy: &mut Scene, scene: &Scene, change: &SceneChange, what: &str) {
    assert!(copy.follow(scene, change), "{what}: not followed");
    assert!(
        format!("{copy:?}") == format!("{scene:?}"),
        "{what}: the copy that followed differs from the edited scene"
    );
}

/// Each kind of edit the inspector makes, on an untextured scene and a
/// textured one: the copy equals the edited scene after each. Breaking
/// `follow` (not copying the light set, the textures' factors or the
/// texture toggle) fails the edit that needs it.
#[test]
fn a_copy_that_follows_each_edit_equals_the_edited_scene() {
    // The room under an environment beside its lamp: an emission or an
    // environment edit moves the light choice (the same emitters).
    let lit = LoadOptions {
        environment: EnvironmentChoice::Replace(Environment::constant(Vec3::splat(0.3))),
        ..LoadOptions::default()
    };
    let mut scene = load_scene("mirrors", &lit).unwrap();
    let mut copy = scene.clone();
    let metal = scene.material_index("metal").unwrap();
    let mut m = scene.materials()[metal];
    assert!(m.model.set("alpha", ParamValue::Scalar(77.0)));
    let change = scene.set_material(metal, m).unwrap();
    follow_and_compare(&mut copy, &scene, &change, "alpha");
    let lamp = (0..scene.materials().len())
        .find(|&i| scene.materials()[i].emission != Vec3::ZERO)
        .expect("mirrors has a lamp");
    let mut m = scene.materials()[lamp];
    m.emission *= Vec3::new(2.0, 1.0, 0.5);
    let change = scene.set_material(lamp, m).unwrap();
    assert_eq!(change.lights, LightsChange::Weights);
    follow_and_compare(&mut copy, &scene, &change, "emission");
    // An emitter that appears moves the light indices: not followed.
    let mut m = scene.materials()[metal];
    m.emission = Vec3::ONE;
    let change = scene.set_material(metal, m).unwrap();
    assert_eq!(change.lights, LightsChange::Emitters);
    assert!(!copy.follow(&scene, &change), "a new emitter was followed");
    let mut copy = scene.clone();
    let change = scene
        .set_environment_radiance(Vec3::new(0.2, 0.5, 3.0))
        .unwrap();
    assert!(change.environment && change.lights == LightsChange::Weights);
    follow_and_compare(&mut copy, &scene, &change, "environment");

    let spec = test_data("gltf/TextureSettingsTest/TextureSettingsTest.gltf");
    let mut scene = load_scene(&spec, &LoadOptions::default()).unwrap();
    let mut copy = scene.clone();
    let i = (0..scene.materials().len())
        .find(|&i| scene.factor_textures(i).is_some())
        .expect("a textured material");
    let mut mt = *scene.factor_textures(i).unwrap();
    mt.base_metallic = [0.3, 0.6, 0.9, 0.2];
    let emission = scene.materials()[i].emission;
    let change = scene
        .set_material_textures(i, mt, mt.factor_material(emission))
        .unwrap();
    follow_and_compare(&mut copy, &scene, &change, "factors");
    let change = scene.set_factors_alone(i, true).unwrap();
    assert_ne!(change, SceneChange::NONE);
    follow_and_compare(&mut copy, &scene, &change, "textures off");
    let change = scene.set_factors_alone(i, false).unwrap();
    follow_and_compare(&mut copy, &scene, &change, "textures on");
    let change = scene.set_environment_radiance(Vec3::ONE).unwrap();
    follow_and_compare(&mut copy, &scene, &change, "studio environment");
}

/// Waits (a minute at most) for `n` whole passes.
fn wait_for_passes(r: &BackgroundRenderer, n: u32) {
    wait_until(&format!("the worker did not reach {n} passes"), || {
        r.passes() >= n
    });
}

/// Polls `done` until it holds; fails with `what` after a minute.
fn wait_until(what: &str, mut done: impl FnMut() -> bool) {
    let t0 = Instant::now();
    while !done() {
        assert!(t0.elapsed() < Duration::from_secs(60), "{what}");
        std::thread::sleep(Duration::from_millis(1));
    }
}

fn assert_same_film(got: &Film, want: &Film, what: &str) {
    assert_eq!(got.passes, want.passes, "{what}");
    assert!(
        got.sum == want.sum && got.sum_sq == want.sum_sq && got.dropped == want.dropped,
        "{what}: the background film differs from the batch renderer's after {} passes",
        got.passes
    );
}

/// The worker's film equals `glint render --backend cpu`'s (`render`)
/// at its pass count, bit for bit: from the start, after an edit that
/// resets it mid-pass, after a camera move, and for a pass asked for
/// while paused. A chunk traced with the wrong pass index, stored on the
/// wrong rows or kept across a reset fails it.
#[test]
fn background_passes_are_the_batch_renderers_across_edits() {
    let (w, h) = (24, 16);
    let settings = TraceSettings::default();
    let mut scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
    let mut r = BackgroundRenderer::new(scene.clone(), &settings, w, h, true);
    wait_for_passes(&r, 3);
    let film = r.film();
    assert_same_film(
        &film,
        &render(&scene, &settings, w, h, film.passes),
        "start",
    );

    let metal = scene.material_index("metal").unwrap();
    let mut m = scene.materials()[metal];
    assert!(m.model.set("alpha", ParamValue::Scalar(9.0)));
    let change = scene.set_material(metal, m).unwrap();
    assert!(r.apply(&scene, &change));
    let mut camera = scene.camera();
    camera.position += Vec3::new(0.1, 0.05, 0.0);
    scene.set_camera(camera);
    r.set_camera(camera);
    wait_for_passes(&r, 2);
    let film = r.film();
    assert_same_film(
        &film,
        &render(&scene, &settings, w, h, film.passes),
        "edited",
    );

    r.set_running(false);
    r.reset();
    r.complete_pass().unwrap();
    let film = r.film();
    assert_eq!(
        film.passes, 1,
        "paused, the worker went past the pass asked for"
    );
    assert_same_film(&film, &render(&scene, &settings, w, h, 1), "paused");
    // Whole passes are shown as the PNG writer's mean.
    let frame = r.display_frame().expect("a new frame");
    assert_eq!(frame.row_cursor, 0);
    let mean: Vec<[f32; 3]> = frame.mean.iter().map(|p| [p[0], p[1], p[2]]).collect();
    assert!(
        mean == film.mean(),
        "the display's means are not the film's"
    );
    assert!(
        r.display_frame().is_none(),
        "an unchanged frame was returned again"
    );
}

/// The preview traces each block's centre pixel from the stream no pass
/// uses, as the GPU's does (`integrator.wgsl`'s `pathtrace_pass`).
#[test]
fn the_preview_is_the_block_centres_from_the_preview_stream() {
    let (w, h) = (20, 12);
    let settings = TraceSettings::default();
    let scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
    let mut r = BackgroundRenderer::new(scene.clone(), &settings, w, h, true);
    wait_until("no preview", || r.preview_done());
    r.set_running(false);
    let frame = r.display_frame().unwrap();
    assert_eq!(frame.preview_stride, PREVIEW_STRIDE);
    let cols = w.div_ceil(PREVIEW_STRIDE);
    assert_eq!(frame.preview_rows, h.div_ceil(PREVIEW_STRIDE));
    for by in 0..frame.preview_rows {
        for bx in 0..cols {
            let x = (bx * PREVIEW_STRIDE + PREVIEW_STRIDE / 2).min(w - 1);
            let y = (by * PREVIEW_STRIDE + PREVIEW_STRIDE / 2).min(h - 1);
            let c = trace_pixel(&scene, &settings, x, y, w, h, PREVIEW_PASS);
            let got = frame.preview[(by * cols + bx) as usize];
            assert_eq!([got[0], got[1], got[2]], c.to_array(), "block ({bx}, {by})");
        }
    }
}

/// With the features kept, the worker's film and features are the batch
/// renderer's with features (`CpuRenderer::with_features`), bit for bit.
#[test]
fn background_features_are_the_batch_renderers() {
    let (w, h) = (20, 14);
    let settings = TraceSettings::default();
    let scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
    let mut r = BackgroundRenderer::with_features(scene.clone(), &settings, w, h, true);
    wait_for_passes(&r, 2);
    r.set_running(false);
    let (film, features) = r.film_and_features();
    let features = features.expect("kept");
    let mut want = glint_core::progressive::CpuRenderer::with_features(&scene, &settings, w, h);
    for _ in 0..film.passes {
        want.add_pass();
    }
    let want_features = glint_core::progressive::Progressive::features(&want)
        .unwrap()
        .unwrap();
    assert_same_film(&film, &want.into_film(), "features kept");
    assert!(features.albedo.sum == want_features.albedo.sum);
    assert!(features.normal.sum == want_features.normal.sum);
}
