//! The real inspector in egui_kittest's headless harness, on the
//! software adapter. Edits go through the widgets (accesskit actions
//! and clicks), and each test checks what reached the GPU renderer.

use super::*;
use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::{Harness, SnapshotOptions};
use glint_core::io::{LoadOptions, load_scene};

/// The Phong exponent of a (Cook–Torrance) material.
fn alpha(m: &Material) -> f32 {
    m.model.as_cook_torrance().expect("Cook–Torrance").alpha
}

fn harness() -> Harness<'static, Inspector> {
    harness_and_render_state().0
}

/// The harness, and the egui-wgpu render state it draws with (which
/// holds the textures the inspector registers).
fn harness_and_render_state() -> (Harness<'static, Inspector>, egui_wgpu::RenderState) {
    harness_for("mirrors")
}

/// The harness over the scene `spec` (a built-in name or a path), on the
/// GPU backend.
fn harness_for(spec: &str) -> (Harness<'static, Inspector>, egui_wgpu::RenderState) {
    harness_on(spec, Backend::Gpu)
}

/// The harness over the scene `spec` on `backend`.
fn harness_on(
    spec: &str,
    backend: Backend,
) -> (Harness<'static, Inspector>, egui_wgpu::RenderState) {
    let mut setup = egui_kittest::wgpu::default_wgpu_setup();
    request_adapter_limits(&mut setup, "glint kittest");
    let scene = load_scene(spec, &LoadOptions::default()).unwrap();
    let name = spec.to_string();
    let rs =
        egui_kittest::wgpu::create_render_state(setup, egui_wgpu::RendererOptions::PREDICTABLE);
    let h = Harness::builder()
        .with_size(egui::vec2(1200.0, 760.0))
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            rs.clone(),
        ))
        .build_eframe(move |cc| {
            let opts = ViewerOptions {
                backend,
                ..ViewerOptions::default()
            };
            Inspector::new(cc, scene, name, opts).expect("inspector")
        });
    (h, rs)
}

fn run_until_passes(h: &mut Harness<'static, Inspector>, n: u32) {
    for _ in 0..400 {
        if h.state().a.tracer.passes() >= n {
            return;
        }
        h.step();
    }
    panic!("the accumulation did not reach {n} passes");
}

/// A file dropped on the window, as winit would hand it to egui.
#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glint-app-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// An alpha edit reaches the GPU's materials and resets; exposure, its
/// "auto" and the tone mapper are display-only, and the texture shown
/// under the tone mapper picked in its combo is what a PNG of the same
/// passes gets, to 1/255 (the texture left at `clamp` is 73/255 off).
#[test]
fn alpha_slider_reaches_the_gpu_resets_and_the_accumulation_grows() {
    let mut h = harness();
    run_until_passes(&mut h, 2);
    h.get_by_label("blue").click();
    h.step();
    // "metal" is scrolled out of the list's view: an accesskit click.
    h.get_by_label("metal").click_accesskit();
    h.step();
    let metal = h.state().doc.scene.material_index("metal").unwrap();
    assert_eq!(
        h.state().doc.selected,
        metal,
        "clicking a material selects it"
    );
    h.get_by_role_and_label(Role::Slider, "alpha (Phong exponent)")
        .set_value_accesskit(50.0);
    h.step();
    let app = h.state();
    assert_eq!(alpha(&app.doc.scene.materials()[metal]), 50.0);
    let gpu = app.a.tracer.gpu().unwrap().read_materials().unwrap();
    assert_eq!(
        gpu[metal].payload[0], 50.0,
        "the GPU's material buffer was not updated"
    );
    assert!(
        app.a.tracer.passes() == 0,
        "the edit did not reset the accumulation ({} passes)",
        app.a.tracer.passes()
    );
    run_until_passes(&mut h, 2);
    // Display-only: exposure does not reset the accumulation.
    let passes = h.state().a.tracer.passes();
    h.get_by_role_and_label(Role::Slider, "exposure (stops)")
        .set_value_accesskit(1.0);
    h.step();
    assert_eq!(h.state().exposure, 1.0);
    assert!(
        h.state().a.tracer.passes() >= passes,
        "exposure reset the accumulation"
    );
    // "auto" sets it from the accumulation as `render --exposure auto`
    // does, from whole passes (paused, so none starts after it).
    h.state_mut().paused = true;
    h.get_by_label("auto").click_accesskit();
    h.step();
    let app = h.state_mut();
    app.a.tracer.complete_pass().unwrap();
    let film = app.a.tracer.readback().unwrap();
    let want = glint_core::image_io::auto_exposure(&film.mean()).unwrap();
    assert!(
        app.exposure == want.stops && app.exposure != 1.0,
        "exposure {} against {want:?}: {}",
        app.exposure,
        app.message
    );
    assert!(
        app.message.starts_with("exposure auto: "),
        "{}",
        app.message
    );
    // The tone mapper is display-only too, and the texture the inspector
    // shows is the bytes a PNG of the same passes gets under it.
    let passes = h.state().a.tracer.passes();
    h.get_by_label("tone mapper").click();
    h.run_steps(3);
    h.get_by_label("neutral").click();
    // The texture is registered before the panel runs: one frame more
    // shows the choice.
    h.run_steps(2);
    let app = h.state_mut();
    assert_eq!(app.tonemap, glint_core::tonemap::Tonemap::Neutral);
    assert_eq!(
        app.a.tracer.passes(),
        passes,
        "the tone mapper reset the accumulation"
    );
    let shown = app.a.tracer.read_display().unwrap();
    let film = app.a.tracer.readback().unwrap();
    let want = glint_core::image_io::to_srgb8_with(
        &film.mean(),
        app.exposure,
        glint_core::tonemap::Tonemap::Neutral,
    );
    let worst = shown
        .chunks_exact(4)
        .zip(want.chunks_exact(3))
        .flat_map(|(a, b)| (0..3).map(move |c| (i32::from(a[c]) - i32::from(b[c])).abs()))
        .max()
        .unwrap();
    // Within 1/255: the display divides the f32 sums, the read-back mean
    // adds their Kahan compensation. The texture left at clamp is 73/255 off.
    assert!(
        worst <= 1,
        "the display differs from the PNG's bytes by {worst}/255"
    );
}

#[test]
fn mis_switch_split_view_and_reset_through_the_ui() {
    let mut h = harness();
    run_until_passes(&mut h, 1);
    h.get_by_label("MIS").click();
    h.run_steps(3);
    h.get_by_label("equal").click();
    h.step();
    assert_eq!(h.state().settings.mis, MisMode::Equal);
    assert!(
        h.state().a.tracer.passes() <= 1,
        "the MIS switch kept the old accumulation"
    );
    run_until_passes(&mut h, 1);
    h.get_by_label("reset").click();
    h.step();
    assert!(
        h.state().a.tracer.passes() <= 1,
        "reset did not restart the accumulation"
    );
    h.get_by_label("A/B split view").click();
    h.step();
    h.step();
    assert!(
        h.state().b.is_some(),
        "split view did not start a second renderer"
    );
    run_until_passes(&mut h, 3);
    let a = &h.state().a.noise.points;
    assert!(a.len() >= 2, "the noise plot has no points: {a:?}");
    assert!(
        a.iter()
            .all(|p| p[0] > 0.0 && p[1].is_finite() && p[1] > 0.0),
        "{a:?}"
    );
}

/// A replaced renderer's display texture is unregistered from egui-wgpu
/// (it holds the old renderer's texture alive): after a MIS switch, and
/// when the split view is switched off.
#[test]
fn replaced_display_textures_are_freed() {
    let (mut h, rs) = harness_and_render_state();
    h.run_steps(2);
    let registered = |id: egui::TextureId| rs.renderer.read().texture(&id).is_some();
    let first = h.state().a.texture.expect("a display texture");
    assert!(registered(first));
    h.get_by_label("MIS").click();
    h.run_steps(3);
    h.get_by_label("equal").click();
    h.run_steps(2);
    let second = h.state().a.texture.expect("a display texture");
    assert_ne!(first, second, "the MIS switch kept the old renderer");
    assert!(registered(second));
    assert!(
        !registered(first),
        "the replaced renderer's texture is still registered"
    );
    h.get_by_label("A/B split view").click();
    h.run_steps(2);
    let b = h
        .state()
        .b
        .as_ref()
        .and_then(|b| b.texture)
        .expect("the split view's texture");
    assert!(registered(b));
    h.get_by_label("A/B split view").click();
    h.run_steps(2);
    assert!(h.state().b.is_none());
    assert!(
        !registered(b),
        "the split view's texture is still registered after closing it"
    );
}

/// Save image and scene through the buttons; the saved scene loads back
/// with the tweak; dropping a broken file keeps the scene and says why;
/// dropping the saved tweak opens it.
#[test]
fn save_and_drag_and_drop() {
    let dir = temp_dir("save");
    let mut h = harness();
    run_until_passes(&mut h, 1);
    let metal = h.state().doc.scene.material_index("metal").unwrap();
    h.get_by_role_and_label(Role::Slider, "alpha (Phong exponent)")
        .set_value_accesskit(321.0);
    h.step();
    run_until_passes(&mut h, 2);
    let scene_path = dir.join("tweak.toml");
    let image_path = dir.join("shot.exr");
    h.state_mut().doc.scene_path = scene_path.to_string_lossy().into_owned();
    h.state_mut().doc.image_path = image_path.to_string_lossy().into_owned();
    h.step();
    h.get_by_label("save scene").scroll_to_me();
    h.step();
    h.get_by_label("save scene").click();
    h.step();
    h.get_by_label("save image").click();
    h.step();
    let saved = load_scene(scene_path.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert_eq!(
        alpha(&saved.materials()[metal]),
        321.0,
        "{}",
        h.state().message
    );
    let (w, hh, px) = glint_core::image_io::read_exr(&image_path).unwrap();
    assert_eq!((w, hh), h.state().size);
    assert!(px.iter().flatten().all(|c| c.is_finite()));
    assert!(
        px.iter().flatten().any(|&c| c > 0.0),
        "the saved image is black"
    );

    let broken = dir.join("broken.toml");
    std::fs::write(&broken, "camera = [").unwrap();
    h.input_mut().dropped_files.push(Arc::new(Dropped(broken)));
    h.step();
    let app = h.state();
    assert_eq!(app.doc.name, "mirrors");
    assert!(
        app.message.contains("malformed TOML") && app.message.contains("kept the current scene"),
        "{}",
        app.message
    );
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(scene_path.clone())));
    h.step();
    assert_eq!(h.state().doc.name, scene_path.to_string_lossy());
    assert_eq!(alpha(&h.state().doc.scene.materials()[metal]), 321.0);
    run_until_passes(&mut h, 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Dragging the image orbits the camera about the scene (the scene's
/// camera and the renderer's, the accumulation restarted, the distance to
/// the target kept), F frames the scene's bounds, and a saved tweak loads
/// back with the moved camera. A window on a small monitor is sized to fit.
#[test]
fn orbit_frame_and_save_the_camera() {
    let dir = temp_dir("orbit");
    let mut h = harness();
    run_until_passes(&mut h, 2);
    let before = h.state().doc.scene.camera();
    let target = h.state().orbit.target;
    let p0 = egui::pos2(300.0, 380.0);
    h.hover_at(p0);
    h.step();
    h.drag_at(p0);
    h.step();
    for k in 1..=6 {
        h.hover_at(p0 + egui::vec2(15.0 * k as f32, -5.0 * k as f32));
        h.step();
    }
    h.drop_at(p0 + egui::vec2(90.0, -30.0));
    h.step();
    let after = h.state().doc.scene.camera();
    assert!(
        (after.position - before.position).length() > 0.1,
        "the drag did not move the camera: {:?} → {:?}",
        before.position,
        after.position
    );
    let d = |c: &glint_core::camera::Camera| (c.position - target).length();
    assert!(
        (d(&after) - d(&before)).abs() < 1e-3 * d(&before),
        "orbit changed the distance"
    );
    assert!(((target - after.position).normalize() - after.forward).length() < 1e-4);
    assert!(
        h.state().a.tracer.passes() <= 1,
        "the camera move kept the old accumulation"
    );
    run_until_passes(&mut h, 1);
    let scene_path = dir.join("orbit.toml");
    h.state_mut().doc.scene_path = scene_path.to_string_lossy().into_owned();
    h.step();
    h.get_by_label("save scene").scroll_to_me();
    h.step();
    h.get_by_label("save scene").click();
    h.step();
    let saved = load_scene(scene_path.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert!((saved.camera().position - after.position).length() < 1e-4);
    assert!((saved.camera().forward - after.forward).length() < 1e-4);
    h.key_press(egui::Key::F);
    h.step();
    let scene = &h.state().doc.scene;
    let (c, r) = scene.bounding_sphere().unwrap();
    let framed = glint_core::builder::framing_camera(c, r).unwrap();
    assert!((scene.camera().position - framed.position).length() < 1e-3);
    assert!((scene.camera().forward - framed.forward).length() < 1e-4);
    assert_eq!(
        window_size_for(egui::vec2(1280.0, 800.0)),
        egui::vec2(1152.0, 680.0)
    );
    assert_eq!(
        window_size_for(egui::vec2(2560.0, 1440.0)),
        egui::vec2(1200.0, 760.0)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A device lost mid-session (destroyed here, as a driver reset would)
/// stops GPU work, says so in the panel, keeps the scene and saves the
/// materials to a recovery file; the UI keeps running.
#[test]
fn device_lost_is_reported_and_the_tweak_saved() {
    let dir = temp_dir("lost");
    let mut h = harness();
    run_until_passes(&mut h, 1);
    let metal = h.state().doc.scene.material_index("metal").unwrap();
    h.get_by_role_and_label(Role::Slider, "alpha (Phong exponent)")
        .set_value_accesskit(77.0);
    h.step();
    h.state_mut().doc.scene_path = dir.join("x.toml").to_string_lossy().into_owned();
    h.state().ctx.device.destroy();
    h.step();
    h.step();
    let app = h.state();
    assert!(app.lost);
    assert!(app.message.contains("was lost"), "{}", app.message);
    let rec = dir.join("glint-recovered.toml");
    let saved = load_scene(rec.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert_eq!(alpha(&saved.materials()[metal]), 77.0);
    assert_eq!(alpha(&app.doc.scene.materials()[metal]), 77.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The whole window after exactly two passes, paused. Masked: the
/// status line and the noise plot (they show timings). The threshold is
/// egui's default colour tolerance (0.6) with 64 pixels allowed over it:
/// lavapipe renders the same image bit for bit on this machine, and the
/// allowance covers a few path-traced pixels whose paths could branch
/// differently if another CPU's llvmpipe code rounds differently; any
/// layout, text or plot change moves thousands of pixels.
#[test]
fn window_snapshot() {
    let mut h = harness();
    run_until_passes(&mut h, 2);
    h.state_mut().paused = true;
    h.step();
    h.step();
    assert_eq!(h.state().a.tracer.passes(), 2);
    // The status line's width follows its text: mask to the window edge.
    let status = h.get_by_label_contains("ms/pass").rect();
    h.mask(egui::Rect::from_min_max(
        status.min - egui::vec2(2.0, 2.0),
        egui::pos2(1200.0, status.max.y + 2.0),
    ));
    let noise = h.state().noise_plot_rect;
    h.mask(noise.expand(2.0));
    h.snapshot_options(
        "inspector",
        &SnapshotOptions::new().threshold(0.6).max_failed_pixels(64),
    );
}

/// A textured material's panel edits its glTF factors, which reach the
/// GPU's factor buffer and multiply the texels; "factors alone" empties
/// its slots and gives them back; a click on the image reports the texels
/// it hit. On the emissive quad: its emission factor is an edit that
/// changes the light set's weights, so the views are rebuilt with it.
#[test]
fn textured_factors_toggle_and_pick_through_the_ui() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/emissive-texture/emissive-quad.gltf"
    );
    let (mut h, _rs) = harness_for(path);
    let floor = h.state().doc.scene.material_index("floor").unwrap();
    let emitter = h.state().doc.scene.material_index("emitter").unwrap();
    h.state_mut().doc.selected = floor;
    assert!(
        h.state().doc.textures().is_none(),
        "the floor is untextured"
    );
    h.state_mut().doc.selected = emitter;
    h.step();
    h.get_by_role_and_label(Role::Slider, "roughness factor")
        .set_value_accesskit(0.25);
    h.step();
    let app = h.state();
    assert_eq!(
        app.doc.scene.material_textures()[emitter].specular_color_roughness[3],
        0.25
    );
    let gpu = app
        .a
        .tracer
        .gpu()
        .unwrap()
        .read_material_textures()
        .unwrap();
    assert_eq!(
        gpu[emitter].specular_color_roughness[3], 0.25,
        "the GPU's factors were not updated"
    );
    assert_eq!(
        app.a.tracer.passes(),
        0,
        "the edit did not reset the accumulation"
    );
    let emissive =
        app.doc.scene.material_textures()[emitter].slot(glint_core::texture::Slot::Emissive);
    assert_ne!(emissive, glint_core::texture::NO_TEXTURE);
    // The textures off: every slot empty on both sides, and the factor's
    // emission now lights the whole quad, so the light set changed.
    let pmfs = |h: &Harness<'static, Inspector>| -> Vec<f32> {
        h.state()
            .doc
            .scene
            .lights()
            .lights
            .iter()
            .map(|l| l.pmf)
            .collect()
    };
    let before = pmfs(&h);
    h.get_by_label("factors alone (textures off)")
        .click_accesskit();
    h.step();
    let app = h.state();
    assert!(!app.doc.scene.material_textures()[emitter].is_textured());
    assert!(
        app.doc.textures().is_some(),
        "still shown with its factor widgets"
    );
    assert_eq!(
        app.a
            .tracer
            .gpu()
            .unwrap()
            .read_material_textures()
            .unwrap()[emitter]
            .slot(glint_core::texture::Slot::Emissive),
        glint_core::texture::NO_TEXTURE
    );
    assert_ne!(
        pmfs(&h),
        before,
        "the factor alone weighs the lights otherwise"
    );
    // The saved tweak keeps the edited factor and the textures off, with
    // the slots set aside to give back.
    let saved = std::env::temp_dir().join(format!("glint-factors-{}.toml", std::process::id()));
    h.state().doc.save_tweaks(&saved).unwrap();
    let reloaded =
        glint_core::io::load_scene(saved.to_str().unwrap(), &Default::default()).unwrap();
    std::fs::remove_file(&saved).unwrap();
    let scene = &h.state().doc.scene;
    assert_eq!(
        reloaded.material_textures()[emitter],
        scene.material_textures()[emitter]
    );
    assert_eq!(
        reloaded.material_textures()[emitter].specular_color_roughness[3],
        0.25
    );
    assert!(reloaded.factors_alone().eq(scene.factors_alone()));
    h.step();
    h.get_by_label("factors alone (textures off)")
        .click_accesskit();
    h.step();
    let back = h.state().doc.scene.material_textures()[emitter];
    assert_eq!(
        back.slot(glint_core::texture::Slot::Emissive),
        emissive,
        "the textures came back"
    );
    assert_eq!(
        back.specular_color_roughness[3], 0.25,
        "with the factor as edited"
    );
    assert_eq!(pmfs(&h), before);
    run_until_passes(&mut h, 1);
    // A click on the emitter's underside, seen from the camera: its
    // texels are reported, and the floor's click names the floor.
    let scene = &h.state().doc.scene;
    let aspect = scene.camera().aspect;
    let ray = scene.camera().ray(0.6, 0.25, aspect);
    let hit = scene
        .intersect(&ray, 0.0, f32::INFINITY)
        .expect("hits the emitter");
    assert_eq!(scene.surface(&ray, &hit).material as usize, emitter);
    let report = h.state().doc.pick(&ray, &hit);
    assert!(
        report.contains("picked 'emitter'") && report.contains("emissive texel"),
        "{report}"
    );
    let ray = scene.camera().ray(0.5, 0.9, aspect);
    let hit = scene
        .intersect(&ray, 0.0, f32::INFINITY)
        .expect("hits the floor");
    assert!(h.state().doc.pick(&ray, &hit).contains("picked 'floor'"));
}

/// An emission edit that moves the light choice reaches the GPU's light
/// buffer (the mirrors room with a second, orange sphere lamp, whose
/// ceiling lamp is made brighter: the same emitters, other power); the
/// pmfs the GPU holds are the scene's.
#[test]
fn an_emission_edit_updates_the_gpu_light_choice() {
    let dir = temp_dir("two-lamps");
    let (_, text) = glint_core::builtin::scene("mirrors").expect("built-in mirrors");
    let path = dir.join("two-lamps.toml");
    std::fs::write(
        &path,
        format!(
            "{text}\n[materials.lamp]\nemission = [30.0, 12.0, 4.0]\n\n\
             [[spheres]]\ncenter = [0.6, 0.5, 0.2]\nradius = 0.08\nmaterial = \"lamp\"\n"
        ),
    )
    .unwrap();
    let (mut h, _rs) = harness_for(path.to_str().unwrap());
    run_until_passes(&mut h, 1);
    let light = h
        .state()
        .doc
        .scene
        .material_index("light")
        .expect("the lamp");
    h.state_mut().doc.selected = light;
    let mut m = h.state().doc.scene.materials()[light];
    m.emission *= 3.0;
    let before = h.state().doc.scene.lights().lights.clone();
    h.state_mut().set_material(m);
    let app = h.state();
    assert_ne!(app.doc.scene.lights().lights, before, "the choice moved");
    let gpu = app.a.tracer.gpu().unwrap().read_lights().unwrap();
    assert_eq!(
        gpu,
        app.doc.scene.lights().lights,
        "the GPU holds the old light choice"
    );
}

/// A tweak is never saved over the scene it is based on, which it would
/// replace (an asset) or make its own base (a tweak); another name saves.
#[test]
fn a_tweak_is_not_saved_over_its_base() {
    let dir = std::env::temp_dir().join(format!("glint-self-base-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = dir.join("base.toml");
    let text = "base = \"mirrors\"\n";
    std::fs::write(&base, text).unwrap();
    let spec = base.to_string_lossy().into_owned();
    let doc = document::Document::new(
        document::Document::load(&spec, Default::default()).unwrap(),
        spec.clone(),
    );
    let e = doc.save_tweaks(&base).unwrap_err();
    assert!(e.contains("is the scene this tweak is based on"), "{e}");
    assert_eq!(std::fs::read_to_string(&base).unwrap(), text);
    let other = dir.join("other.toml");
    doc.save_tweaks(&other).unwrap();
    load_scene(other.to_str().unwrap(), &LoadOptions::default()).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `glint view --gltf-brdf phong` loads a glTF file's materials onto the
/// chapter's model, as `glint render` does, and the default onto glTF's
/// own (the inspector then shows Kd, Ks and alpha, or the glTF
/// parameters). A viewer that ignored the option fails.
#[test]
fn the_viewer_loads_gltf_materials_on_the_chosen_brdf() {
    use glint_core::io::GltfBrdf;
    let spec = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/gltf/SpecularTest/SpecularTest.gltf"
    );
    for (brdf, phong) in [(GltfBrdf::Ggx, false), (GltfBrdf::Phong, true)] {
        let scene = document::Document::load(spec, brdf).unwrap();
        assert!(
            scene
                .materials()
                .iter()
                .all(|m| m.model.as_cook_torrance().is_some() == phong),
            "{brdf:?}"
        );
    }
}

/// The texture bytes `shown` (RGBA) are the PNG writer's of `linear`
/// under `exposure` and `tonemap`: equal, but where the PNG's 255·sRGB
/// lies within 1e-3 of a rounding tie, where the shader's few ulps of
/// difference from the CPU (about 1.5e-5 each at 255·x ≈ 200: lavapipe
/// fuses some of AgX's products) may round the other way. Measured: 11 of
/// 129 600 pixels, each within 5e-5 of the tie and 1/255 off.
fn assert_png_bytes(
    shown: &[u8],
    linear: &[[f32; 3]],
    exposure: f32,
    tonemap: glint_core::tonemap::Tonemap,
) {
    let want = glint_core::image_io::to_srgb8_with(linear, exposure, tonemap);
    assert_eq!(shown.len() / 4, want.len() / 3);
    for (i, (a, b)) in shown.chunks_exact(4).zip(want.chunks_exact(3)).enumerate() {
        let t = tonemap.apply(glint_core::glam::Vec3::from(linear[i]) * exposure.exp2());
        for c in 0..3 {
            if a[c] != b[c] {
                let x = glint_core::image_io::linear_to_srgb(t[c]) * 255.0;
                assert!(
                    (x.fract() - 0.5).abs() < 1e-3 && a[c].abs_diff(b[c]) == 1,
                    "pixel {i} channel {c}: shown {} against the PNG's {} (255·sRGB {x})",
                    a[c],
                    b[c]
                );
            }
        }
    }
}

/// Steps the harness until the main view has `n` passes, letting the CPU
/// backend's worker run between frames (a minute at most).
fn wait_for_passes(h: &mut Harness<'static, Inspector>, n: u32) {
    step_until(
        h,
        &format!("the accumulation did not reach {n} passes"),
        |app| app.a.tracer.passes() >= n,
    );
}

/// Steps the harness until `done` holds of the inspector, letting the CPU
/// backend's worker run between frames; fails with `what` after a minute.
fn step_until(h: &mut Harness<'static, Inspector>, what: &str, done: impl Fn(&Inspector) -> bool) {
    let t0 = Instant::now();
    while !done(h.state()) {
        assert!(t0.elapsed().as_secs() < 60, "{what}");
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.step();
    }
}

/// The CPU backend (`--backend cpu`) through the same widgets: an alpha
/// edit reaches the worker's copy of the scene and restarts it; its film
/// is the one `glint render --backend cpu` makes of the edited scene with
/// the same seeds, bit for bit; the texture shown is the PNG writer's
/// bytes exactly (the means go up as they are); the split view runs a
/// second CPU view. Tracing the worker's unedited copy, or a display of
/// another pass count, fails it.
#[test]
fn the_cpu_backend_renders_what_render_does_through_the_ui() {
    let (mut h, _rs) = harness_on("mirrors", Backend::Cpu);
    assert!(matches!(h.state().a.tracer, view::Tracer::Cpu { .. }));
    wait_for_passes(&mut h, 1);
    // Paused, the worker stops: the counts below are exact.
    h.get_by_label("pause").click();
    h.step();
    h.get_by_label("metal").click_accesskit();
    h.step();
    h.get_by_role_and_label(Role::Slider, "alpha (Phong exponent)")
        .set_value_accesskit(50.0);
    h.step();
    let app = h.state_mut();
    let metal = app.doc.scene.material_index("metal").unwrap();
    assert_eq!(alpha(&app.doc.scene.materials()[metal]), 50.0);
    assert_eq!(
        app.a.tracer.passes(),
        0,
        "the edit did not reset the CPU's accumulation"
    );
    app.a.tracer.complete_pass().unwrap();
    let film = app.a.tracer.readback().unwrap();
    assert_eq!(film.passes, 1, "paused, the worker went on");
    let (w, hh) = app.size;
    let want = glint_core::progressive::render(&app.doc.scene, &app.settings, w, hh, 1);
    assert!(
        film.sum == want.sum && film.sum_sq == want.sum_sq,
        "the CPU view's pass is not `glint render --backend cpu`'s"
    );
    h.get_by_label("tone mapper").click();
    h.run_steps(3);
    h.get_by_label("agx").click();
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.tonemap, glint_core::tonemap::Tonemap::Agx);
    let shown = app.a.tracer.read_display().unwrap();
    assert_png_bytes(&shown, &film.mean(), app.exposure, app.tonemap);

    h.get_by_label("pause").click();
    h.get_by_label("A/B split view").click();
    h.step();
    h.step();
    let b = h.state().b.as_ref().expect("the split view's second view");
    assert!(matches!(b.tracer, view::Tracer::Cpu { .. }));
    wait_for_passes(&mut h, 2);
    step_until(&mut h, "the second CPU view made no pass", |app| {
        app.b.as_ref().unwrap().tracer.passes() >= 1
    });
}

/// `--backend auto` (the default) traces on the CPU where the adapter is a
/// software one, and says so in the status line.
#[test]
fn auto_picks_the_cpu_on_a_software_adapter() {
    let (mut h, _rs) = harness_on("mirrors", Backend::Auto);
    h.step();
    let app = h.state();
    let software = app.ctx.is_software();
    assert_eq!(
        matches!(app.a.tracer, view::Tracer::Cpu { .. }),
        software,
        "auto on {} (software: {software})",
        app.ctx.adapter_name
    );
    if software {
        h.get_by_label_contains("on the CPU reference");
    }
}

/// The denoiser through the UI, on the CPU backend: its toggle makes views
/// that keep the features; a denoised image of the main view arrives and
/// is shown alone, and it is Open Image Denoise's of the same passes
/// (`CpuRenderer::with_features`, the same seeds) as the PNG writer would
/// write it; the split shows raw | denoised; turning it off shows the raw
/// image again. Showing the raw image, or denoising another pass count,
/// fails it.
#[test]
fn the_denoise_toggle_and_split_through_the_ui() {
    let (mut h, _rs) = harness_on("mirrors", Backend::Cpu);
    wait_for_passes(&mut h, 1);
    h.get_by_label("denoise (Open Image Denoise)").click();
    h.step();
    assert!(h.state().denoiser.is_some(), "{}", h.state().message);
    step_until(&mut h, "no denoised image came", |app| {
        app.denoiser.as_ref().unwrap().ready()
    });
    h.get_by_label("pause").click();
    h.run_steps(2);
    let app = h.state();
    let d = app.denoiser.as_ref().unwrap();
    assert_eq!(app.shown_textures(), (d.texture, None));
    let passes = d.shown_passes.unwrap();
    let mut r = glint_core::progressive::CpuRenderer::with_features(
        &app.doc.scene,
        &app.settings,
        app.size.0,
        app.size.1,
    );
    for _ in 0..passes {
        r.add_pass();
    }
    let features = glint_core::progressive::Progressive::features(&r)
        .unwrap()
        .unwrap();
    let inputs = glint_core::denoise::DenoiserInputs::new(&r.into_film(), &features);
    let oidn = glint_core::denoise::Oidn::load().unwrap();
    let want = inputs.denoise(&oidn).unwrap();
    assert_png_bytes(&d.read_display().unwrap(), &want, app.exposure, app.tonemap);

    h.get_by_label("raw | denoised split").click();
    h.step();
    let app = h.state();
    let d = app.denoiser.as_ref().unwrap();
    assert_eq!(app.shown_textures(), (app.a.texture, d.texture));
    h.get_by_label("denoise (Open Image Denoise)").click();
    h.step();
    let app = h.state();
    assert!(app.denoiser.is_none());
    assert_eq!(app.shown_textures().1, None);
}
