//! Scene loading: glTF import mapped exactly as the spec and the issue say,
//! the TOML format's round trip and clear errors (the BVH against brute
//! force is a unit test in `bvh.rs`).

use std::path::PathBuf;

use glint_core::brdf::{ALPHA_MAX, CookTorrance, Material};
use glint_core::error::SceneError;
use glint_core::glam::{Vec3, vec3};
use glint_core::io::{
    EnvironmentChoice, GltfBrdf, Instancing, LoadOptions, SceneFile, TriangleCapacity, load_scene,
    save_scene_text, tweaks_toml,
};
use glint_core::metallic_roughness::alpha_from_roughness;
use glint_core::texture::Slot;

mod support;
use support::test_data;

/// The Cook–Torrance parameters of a test material.
fn ct(m: &Material) -> CookTorrance {
    *m.model
        .as_cook_torrance()
        .expect("a Cook–Torrance material")
}

/// The chapter's mapping of glTF materials (`--gltf-brdf phong`), which
/// the tests of that mapping load with.
fn phong() -> LoadOptions {
    LoadOptions {
        gltf_brdf: GltfBrdf::Phong,
        ..LoadOptions::default()
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glint-test-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// One triangle (and optionally a POINTS primitive) in an external .bin.
fn write_gltf(dir: &std::path::Path, mode: Option<u32>) -> PathBuf {
    let positions: [f32; 9] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let bytes: Vec<u8> = positions.iter().flat_map(|f| f.to_le_bytes()).collect();
    std::fs::write(dir.join("tri.bin"), &bytes).unwrap();
    let mode = mode
        .map(|m| format!(r#", "mode": {m}"#))
        .unwrap_or_default();
    // Hierarchy: `parent` translates by (0, 0, −5) and rotates 90° about +Y
    // (quaternion [0, √½, 0, √½]); child `tri` translates by (1, 0, 0) and
    // scales by 2. The camera node sits at (0, 0, 3) under the root.
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "extensionsUsed": ["KHR_materials_specular", "KHR_materials_emissive_strength", "KHR_materials_clearcoat", "KHR_materials_sheen", "KHR_materials_iridescence"],
  "scene": 0,
  "scenes": [{{"nodes": [0, 2]}}],
  "nodes": [
    {{"name": "parent", "translation": [0, 0, -5], "rotation": [0, 0.70710678, 0, 0.70710678], "children": [1]}},
    {{"name": "tri", "mesh": 0, "translation": [1, 0, 0], "scale": [2, 2, 2]}},
    {{"name": "cam", "camera": 0, "translation": [0, 0, 3]}}
  ],
  "cameras": [{{"name": "main", "type": "perspective", "perspective": {{"yfov": 0.7, "aspectRatio": 1.5, "znear": 0.01}}}}],
  "meshes": [{{"name": "m", "primitives": [{{"attributes": {{"POSITION": 0}}, "material": 0{mode}}}]}}],
  "materials": [{{
    "name": "glow",
    "pbrMetallicRoughness": {{"baseColorFactor": [0.8, 0.4, 0.2, 1], "metallicFactor": 0.25, "roughnessFactor": 0.5}},
    "emissiveFactor": [1, 0.5, 0.25],
    "extensions": {{
      "KHR_materials_emissive_strength": {{"emissiveStrength": 4}},
      "KHR_materials_specular": {{"specularFactor": 0.5, "specularColorFactor": [1, 0.5, 0.25]}},
      "KHR_materials_clearcoat": {{"clearcoatFactor": 0.75, "clearcoatRoughnessFactor": 0.25}},
      "KHR_materials_sheen": {{"sheenColorFactor": [0.5, 0.25, 0.125], "sheenRoughnessFactor": 0.625}}
    }}
  }}],
  "buffers": [{{"uri": "tri.bin", "byteLength": 36}}],
  "bufferViews": [{{"buffer": 0, "byteLength": 36}}],
  "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}}]
}}"#
    );
    let p = dir.join("scene.gltf");
    std::fs::write(&p, json).unwrap();
    p
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-5
}

#[test]
fn gltf_import_maps_transforms_camera_and_materials() {
    let dir = temp_dir("gltf");
    let path = write_gltf(&dir, None);
    let scene = load_scene(path.to_str().unwrap(), &phong()).expect("loads");
    let alone = LoadOptions::own_light();
    let own_light = load_scene(path.to_str().unwrap(), &alone).expect("loads");
    // glTF's own BRDF by default: the factors are its parameters.
    let g = *own_light.materials()[0]
        .model
        .as_gltf_pbr()
        .expect("glTF's BRDF");
    assert_eq!(
        (
            g.base_color,
            g.metallic,
            g.roughness,
            g.specular,
            g.specular_color,
            g.ior
        ),
        (
            vec3(0.8, 0.4, 0.2),
            0.25,
            0.5,
            0.5,
            vec3(1.0, 0.5, 0.25),
            1.5
        )
    );
    // KHR_materials_clearcoat's and KHR_materials_sheen's factors.
    assert_eq!(
        (
            g.clearcoat,
            g.clearcoat_roughness,
            g.sheen_color,
            g.sheen_roughness
        ),
        (0.75, 0.25, vec3(0.5, 0.25, 0.125), 0.625)
    );
    assert!(
        scene
            .warnings()
            .iter()
            .any(|w| w.contains("clear coat and sheen are ignored under --gltf-brdf phong")),
        "the chapter's model drops the layers silently: {:?}",
        scene.warnings()
    );

    // World = parent · child: p ↦ T(0,0,−5) · R_y(90°) · (T(1,0,0) · S(2) · p).
    // R_y(90°) maps +X to −Z and +Y to +Y: (0,0,0) ↦ (1,0,0) ↦ (0,0,−1) ↦
    // (0,0,−6); (1,0,0) ↦ (3,0,0) ↦ (0,0,−8); (0,1,0) ↦ (1,2,0) ↦ (0,2,−6).
    let t = &scene.triangles().triangle(0);
    let [a, b, c] = t.vertices();
    assert!(close(a, vec3(0.0, 0.0, -6.0)), "{a}");
    assert!(close(b, vec3(0.0, 0.0, -8.0)), "{b}");
    assert!(close(c, vec3(0.0, 2.0, -6.0)), "{c}");

    let cam = &scene.camera();
    assert!(close(cam.position, vec3(0.0, 0.0, 3.0)));
    assert!(close(cam.forward, -Vec3::Z) && close(cam.up, Vec3::Y) && close(cam.right, Vec3::X));
    assert_eq!((cam.yfov, cam.aspect), (0.7, 1.5));

    let m = scene.materials()[0];
    let base = vec3(0.8, 0.4, 0.2);
    let f0 = 0.04 * 0.5 * vec3(1.0, 0.5, 0.25);
    assert_eq!(ct(&m).kd, base * 0.75);
    assert_eq!(ct(&m).ks, f0 + (base - f0) * 0.25);
    assert_eq!(m.emission, vec3(4.0, 2.0, 1.0));
    // roughness 0.5: αb = 0.25, alpha = 2/0.0625 − 2 = 30.
    assert_eq!(ct(&m).alpha, 30.0);
    assert_eq!(own_light.lights().lights.len(), 1);
    assert_eq!(scene.lights().lights.len(), 2, "and the studio environment");
    assert!(
        scene
            .warnings()
            .iter()
            .any(|w| w.contains("KHR_materials_iridescence")),
        "unsupported extension not reported: {:?}",
        scene.warnings()
    );
}

#[test]
fn gltf_points_primitive_is_an_error_naming_it() {
    let dir = temp_dir("points");
    let path = write_gltf(&dir, Some(0));
    let err = load_scene(path.to_str().unwrap(), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("mesh 0 ('m') primitive 0") && err.contains("Points"),
        "{err}"
    );
}

#[test]
fn roughness_maps_to_walter_alpha_with_a_documented_maximum() {
    assert_eq!(alpha_from_roughness(1.0), 0.0);
    assert_eq!(alpha_from_roughness(0.0), ALPHA_MAX);
    assert!((alpha_from_roughness(0.1) - (2.0 / 1e-4 - 2.0)).abs() < 1.0);
}

#[test]
fn toml_scene_round_trips() {
    for name in ["mirrors", "mirrors-meshes", "two-spheres"] {
        let text = glint_core::builtin::scene(name).unwrap().1;
        let file = SceneFile::parse(text, name).unwrap();
        let saved = file.to_toml();
        let again = SceneFile::parse(&saved, "saved").unwrap();
        assert_eq!(file, again, "{name} does not round-trip:\n{saved}");
        assert_eq!(saved, again.to_toml());
    }
}

/// An orthographic camera survives every way in and out: a glTF file's
/// (the real Cameras asset, `--camera` by name: `ymag` 1, `xmag/ymag` 1)
/// is saved in a tweak as `ortho_half_height` and loads back the same; a
/// scene file's is read; a non-positive one is refused.
#[test]
fn an_orthographic_camera_loads_saves_and_loads_back() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/gltf/Cameras/Cameras.gltf")
        .canonicalize()
        .unwrap();
    let opts = LoadOptions {
        camera: Some("#1".into()),
        ..LoadOptions::default()
    };
    let scene = load_scene(path.to_str().unwrap(), &opts).unwrap();
    assert_eq!(
        (scene.camera().ortho_half_height, scene.camera().aspect),
        (1.0, 1.0)
    );
    let perspective = load_scene(path.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert_eq!(
        perspective.camera().ortho_half_height,
        0.0,
        "the first is perspective"
    );
    let dir = temp_dir("ortho");
    let saved = dir.join("ortho.toml");
    save_scene_text(&saved, &tweaks_toml(path.to_str().unwrap(), &scene)).unwrap();
    let text = std::fs::read_to_string(&saved).unwrap();
    assert!(text.contains("ortho_half_height = 1"), "{text}");
    let again = load_scene(saved.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert_eq!(again.camera().ortho_half_height, 1.0);
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        text.replace("ortho_half_height = 1.0", "ortho_half_height = -2.0"),
    )
    .unwrap();
    let e = load_scene(bad.to_str().unwrap(), &LoadOptions::default()).unwrap_err();
    assert!(e.to_string().contains("ortho_half_height"), "{e}");
}

/// What the inspector saves — `base` plus the tweaked materials — loads
/// back as the same geometry with the new materials, for a built-in base
/// and for a file base given relative to the saved file; misuse is an error.
#[test]
fn tweaked_materials_saved_on_a_base_scene_load_back() {
    let dir = temp_dir("tweaks");
    let mut scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
    let metal = scene.material_index("metal").unwrap();
    let mut m = scene.materials()[metal];
    let c = m.model.as_cook_torrance_mut().unwrap();
    c.alpha = 123.0;
    c.ks = vec3(0.2, 0.4, 0.6);
    scene.set_material(metal, m).unwrap();

    let saved = dir.join("tweak.toml");
    save_scene_text(&saved, &tweaks_toml("mirrors", &scene)).unwrap();
    let again = load_scene(saved.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert_eq!(again.materials(), scene.materials());
    assert_eq!(again.material_names(), scene.material_names());
    assert_eq!(again.triangles().len(), scene.triangles().len());
    assert_eq!(again.spheres().len(), scene.spheres().len());

    // A file base, relative to the saving file: a tweak of the tweak.
    let mut m2 = m;
    m2.model.as_cook_torrance_mut().unwrap().alpha = 7.0;
    scene.set_material(metal, m2).unwrap();
    let second = dir.join("tweak2.toml");
    save_scene_text(&second, &tweaks_toml("tweak.toml", &scene)).unwrap();
    let again = load_scene(second.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert_eq!(ct(&again.materials()[metal]).alpha, 7.0);

    let err = |text: &str, name: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        load_scene(p.to_str().unwrap(), &LoadOptions::default())
            .unwrap_err()
            .to_string()
    };
    let e = err(
        "base = \"mirrors\"\n[materials.nosuch]\nalpha = 2\n",
        "unknown.toml",
    );
    assert!(e.contains("'nosuch' is not in the base scene"), "{e}");
    let e = err("base = \"cycle.toml\"\n", "cycle.toml");
    assert!(e.contains("nest deeper"), "{e}");
    let e = err(
        "base = \"mirrors\"\n[[spheres]]\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"metal\"\n",
        "geometry.toml",
    );
    assert!(e.contains("takes its geometry from the base"), "{e}");
    let e = err(
        "base = \"mirrors\"\n[materials.metal]\nalpha = nan\n",
        "nan.toml",
    );
    assert!(e.contains("alpha must be finite"), "{e}");
    // A save that cannot complete leaves what was there and no temporary
    // file: here the rename fails because the target is a non-empty directory.
    let bad = dir.join("no-such-dir").join("x.toml");
    assert!(save_scene_text(&bad, "x").is_err());
    assert!(!bad.exists());
    let occupied = dir.join("occupied");
    std::fs::create_dir_all(&occupied).unwrap();
    std::fs::write(occupied.join("keep"), "kept").unwrap();
    let e = save_scene_text(&occupied, "x").unwrap_err().to_string();
    assert!(
        e.contains("cannot move the finished file into place"),
        "{e}"
    );
    assert!(
        !dir.join("occupied.tmp").exists(),
        "the temporary file was left behind"
    );
    assert_eq!(
        std::fs::read_to_string(occupied.join("keep")).unwrap(),
        "kept"
    );
}

#[test]
fn builtin_scenes_load_and_only_mesh_scenes_have_a_bvh() {
    for name in glint_core::builtin::names() {
        let s = load_scene(name, &LoadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!s.lights().is_empty());
        assert!(s.warnings().is_empty(), "{name}: {:?}", s.warnings());
    }
    let dir = temp_dir("spheres");
    let p = dir.join("spheres.toml");
    std::fs::write(
        &p,
        "[camera]\nposition = [0, 0, 3]\nlook_at = [0, 0, 0]\nyfov_deg = 40\n\n[materials.l]\nemission = [1, 1, 1]\n\n[[spheres]]\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"l\"\n",
    )
    .unwrap();
    let s = load_scene(p.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert!(
        s.bvh().is_none() && s.triangles().is_empty(),
        "a spheres-only scene must build no BVH"
    );
}

#[test]
fn bad_scenes_give_clear_errors() {
    let dir = temp_dir("bad");
    let cases = [
        (
            "empty.toml",
            "[camera]\nposition = [0, 0, 3]\nlook_at = [0, 0, 0]\nyfov_deg = 40\n[materials.a]\nkd = [0.5, 0.5, 0.5]\n",
            "the scene has no geometry",
        ),
        (
            "typo.toml",
            "[camera]\nposition = [0, 0, 3]\nlookat = [0, 0, 0]\n",
            "unknown table or key `lookat` in a glint scene file (valid here: position, look_at",
        ),
        (
            "nan.toml",
            "[camera]\nposition = [0, 0, 3]\nlook_at = [0, 0, 0]\nyfov_deg = 40\n[materials.a]\nkd = [nan, 0.5, 0.5]\nemission = [1, 1, 1]\n[[spheres]]\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"a\"\n",
            "material 'a': kd must be finite",
        ),
        (
            "material-typo.toml",
            "[materials.a]\nkd = [0.5, 0.5, 0.5]\nroughness = 0.5\n",
            "unknown table or key `roughness` for model `cook-torrance` in a glint scene file (valid here: model, alpha, kd, ks, emission, double_sided, factors)",
        ),
        (
            "material-model.toml",
            "[materials.a]\nmodel = \"ggx\"\n",
            "unknown model `ggx`, expected one of `cook-torrance`",
        ),
        (
            "material-scalar-colour.toml",
            "[materials.a]\nkd = 0.5\n",
            "`kd` must be a colour: an array of 3 numbers [r, g, b]",
        ),
        (
            "material-colour-scalar.toml",
            "[materials.a]\nalpha = [1, 2, 3]\n",
            "`alpha` must be a number",
        ),
        (
            "undefined.toml",
            "[camera]\nposition = [0, 0, 3]\nlook_at = [0, 0, 0]\nyfov_deg = 40\n[[spheres]]\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"b\"\n",
            "material 'b', which is not defined",
        ),
        (
            "nothing.toml",
            "[materials.l]\nemission = [1, 1, 1]\n",
            "scene has no camera",
        ),
        (
            "missing.toml",
            "[camera]\nposition = [0, 0, 3]\nlook_at = [0, 0, 0]\nyfov_deg = 40\n[materials.l]\nemission = [1, 1, 1]\n[[meshes]]\nfile = \"nope.obj\"\nmaterial = \"l\"\n",
            "nope.obj",
        ),
    ];
    for (file, text, needle) in cases {
        let p = dir.join(file);
        std::fs::write(&p, text).unwrap();
        let err = load_scene(p.to_str().unwrap(), &LoadOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(needle),
            "{file}: error '{err}' does not say '{needle}'"
        );
    }
    assert!(matches!(
        load_scene("no-such-scene", &LoadOptions::default()),
        Err(SceneError::UnknownScene(_))
    ));
}

/// An `[environment]` map loads from `.hdr` (RGBE) and `.exr` with its
/// texels, rotation and strength (texel values exact in RGBE: powers of
/// two); a saved tweak names the map by absolute path with its rotation
/// and loads back to the same environment; bad tables say what is wrong.
#[test]
fn environment_maps_load_save_and_refuse_bad_tables() {
    use glint_core::light::environment_map;
    let dir = temp_dir("envmap");
    let (w, h) = (8u32, 4u32);
    let texels: Vec<[f32; 3]> = (0..w * h)
        .map(|k| {
            let e = 2f32.powi((k % 5) as i32 - 2);
            [e, e * 0.5, 0.25]
        })
        .collect();
    let file = std::fs::File::create(dir.join("sky.hdr")).unwrap();
    let rgb: Vec<image::Rgb<f32>> = texels.iter().map(|t| image::Rgb(*t)).collect();
    image::codecs::hdr::HdrEncoder::new(file)
        .encode(&rgb, w as usize, h as usize)
        .unwrap();
    glint_core::image_io::save_image(&dir.join("sky.exr"), w, h, &texels, 0.0).unwrap();
    let body = "[materials.white]\nkd = [0.8, 0.8, 0.8]\n\
                [[spheres]]\ncenter = [0, 0, 0]\nradius = 0.5\nmaterial = \"white\"\n";
    for name in ["sky.hdr", "sky.exr"] {
        let toml = dir.join(format!("{name}.toml"));
        std::fs::write(
            &toml,
            format!("[environment]\nfile = \"{name}\"\nrotate_deg = 30.0\nstrength = 2.0\n{body}"),
        )
        .unwrap();
        let scene = load_scene(toml.to_str().unwrap(), &LoadOptions::default()).unwrap();
        let map = scene.environment_map().expect("a map");
        assert_eq!((map.width, map.height, map.rotate_deg), (w, h, 30.0));
        assert_eq!(&map.texels[..], &texels[..], "{name}: texels");
        let env = scene.environment().unwrap();
        assert_eq!(env.radiance, Vec3::splat(2.0));
        assert_eq!(
            scene.lights().lights[scene.lights().environment as usize].kind,
            glint_core::light::LightKind::EnvironmentMap as u32
        );
        let saved = dir.join(format!("{name}-tweak.toml"));
        save_scene_text(&saved, &tweaks_toml(toml.to_str().unwrap(), &scene)).unwrap();
        let text = std::fs::read_to_string(&saved).unwrap();
        assert!(text.contains("rotate_deg = 30"), "{text}");
        let again = load_scene(saved.to_str().unwrap(), &LoadOptions::default()).unwrap();
        assert_eq!(again.environment_map(), scene.environment_map());
        assert_eq!(again.environment().unwrap().radiance, Vec3::splat(2.0));
    }
    // Halving to fit a binding keeps the mean radiance and says so.
    let bytes = std::fs::read(dir.join("sky.exr")).unwrap();
    let (small, warning) = environment_map::decode_within(&bytes, "sky.exr", 0.0, 200).unwrap();
    assert_eq!((small.width, small.height), (4, 2));
    assert!(warning.unwrap().contains("downsampled to 4×2"));
    let mean = |t: &[[f32; 3]]| t.iter().map(|x| f64::from(x[0])).sum::<f64>() / t.len() as f64;
    assert!((mean(&small.texels) - mean(&texels)).abs() < 1e-6);
    for (table, want) in [
        ("rotate_deg = 10.0", "`rotate_deg` turns a map"),
        (
            "file = \"sky.png\"",
            "must be an equirectangular .hdr or .exr",
        ),
        ("file = \"nowhere.hdr\"", "nowhere.hdr"),
        (
            "file = \"sky.hdr\"\nrotate_deg = nan",
            "rotate_deg = NaN must be finite",
        ),
    ] {
        let toml = dir.join("bad.toml");
        std::fs::write(&toml, format!("[environment]\n{table}\n{body}")).unwrap();
        let e = load_scene(toml.to_str().unwrap(), &LoadOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains(want), "{table}: {e}");
    }
}

/// `base` tweaks apply on the loaded base, before the light check: a
/// tweak of an unlit glTF (Box, lit by the studio rig under `--env none`)
/// with a `[camera]` and an emission override renders with its own light,
/// the studio gone; a tweak that only changes a colour keeps the studio;
/// and the inspector's save of the studio-lit scene loads back studio-lit.
#[test]
fn base_tweaks_bring_their_own_light_or_keep_the_studio() {
    let dir = temp_dir("tweak-box");
    let box_gltf = box_gltf();
    let none = LoadOptions::own_light();
    let base = load_scene(box_gltf.to_str().unwrap(), &none).unwrap();
    assert_eq!(base.studio().map(|s| s.environment), Some(true));
    assert_eq!(base.spheres().len(), 2, "the studio's key and fill");
    let lit = dir.join("lit.toml");
    std::fs::write(
        &lit,
        format!(
            "base = {:?}\n[camera]\nposition = [1.5, 1.2, 2.0]\nlook_at = [0, 0, 0]\nyfov_deg = 40\n\
             [environment]\nradiance = [0.2, 0.3, 0.4]\n[materials.Red]\nemission = [0.5, 0.1, 0.1]\n",
            box_gltf.to_str().unwrap()
        ),
    )
    .unwrap();
    let scene = load_scene(lit.to_str().unwrap(), &none).unwrap();
    assert!(
        scene.studio().is_none() && scene.spheres().is_empty(),
        "the studio stayed"
    );
    assert!(!scene.warnings().iter().any(|w| w.contains("studio")));
    assert_eq!(scene.camera().position, Vec3::new(1.5, 1.2, 2.0));
    assert!(
        scene.environment().is_none(),
        "--env none keeps the tweak's out"
    );
    assert_eq!(scene.lights().lights.len(), 12, "12 emitting triangles");
    // Without --env the tweak's sky replaces the base's.
    let scene = load_scene(lit.to_str().unwrap(), &LoadOptions::default()).unwrap();
    let env = scene.environment().unwrap();
    assert_eq!(env.radiance, Vec3::new(0.2, 0.3, 0.4));
    assert!(scene.environment_map().is_none());
    assert_eq!(
        scene.lights().lights.len(),
        12 + 1,
        "12 emitting triangles and the sky"
    );
    let recolour = dir.join("recolour.toml");
    std::fs::write(
        &recolour,
        format!(
            "base = {:?}\n[materials.Red]\nkd = [0.1, 0.2, 0.7]\n",
            box_gltf.to_str().unwrap()
        ),
    )
    .unwrap();
    let scene = load_scene(recolour.to_str().unwrap(), &none).unwrap();
    assert_eq!(
        (scene.studio().map(|s| s.environment), scene.spheres().len()),
        (Some(true), 2)
    );
    let saved = dir.join("saved.toml");
    save_scene_text(&saved, &tweaks_toml(box_gltf.to_str().unwrap(), &base)).unwrap();
    let text = std::fs::read_to_string(&saved).unwrap();
    assert!(
        !text.contains("glint-studio") && !text.contains("[environment]"),
        "{text}"
    );
    let again = load_scene(saved.to_str().unwrap(), &none).unwrap();
    assert_eq!(
        (again.studio().map(|s| s.environment), again.spheres().len()),
        (Some(true), 2)
    );
    assert_eq!(again.lights().lights.len(), base.lights().lights.len());
}

fn box_gltf() -> PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/gltf/Box/Box.gltf")
        .canonicalize()
        .unwrap()
}

/// A glTF file with no `--env` is lit by glint's studio environment, as
/// the glTF viewers light every asset, and says so: the unlit Box gets the
/// studio map and no rig; an asset with its own emitters keeps them and
/// gets the map beside them; `--env none` takes it away and `--env` of
/// another replaces it; a saved tweak names it (`file = "studio"`) and
/// loads back under the same map. Built-in scenes, glTF or not, keep
/// their own light.
#[test]
fn a_gltf_asset_is_lit_by_the_studio_environment() {
    use glint_core::light::LightKind;
    use glint_core::light::studio::STUDIO_ENVIRONMENT_NAME;
    let box_gltf = box_gltf();
    let scene = load_scene(box_gltf.to_str().unwrap(), &LoadOptions::default()).unwrap();
    let map = scene.environment_map().expect("the studio map");
    assert_eq!(map.source, STUDIO_ENVIRONMENT_NAME);
    assert!(
        scene.studio().is_none() && scene.spheres().is_empty(),
        "no rig"
    );
    assert_eq!(scene.lights().kinds_mask(), LightKind::EnvironmentMap.bit());
    assert!(
        scene
            .warnings()
            .iter()
            .any(|w| w.contains("studio environment") && w.contains("no light of its own")),
        "{:?}",
        scene.warnings()
    );
    let emissive = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/gltf/EmissiveStrengthTest/EmissiveStrengthTest.gltf");
    let lit = load_scene(emissive.to_str().unwrap(), &LoadOptions::default()).unwrap();
    let alone = load_scene(emissive.to_str().unwrap(), &LoadOptions::own_light()).unwrap();
    assert!(alone.environment().is_none() && alone.studio().is_none());
    assert_eq!(lit.lights().lights.len(), alone.lights().lights.len() + 1);
    assert!(
        lit.warnings()
            .iter()
            .any(|w| w.contains("its own lights and emitters add to it")),
        "{:?}",
        lit.warnings()
    );
    let grey = load_scene(
        box_gltf.to_str().unwrap(),
        &LoadOptions {
            environment: EnvironmentChoice::Replace(glint_core::light::Environment::constant(
                Vec3::splat(0.5),
            )),
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert!(grey.environment_map().is_none());
    assert!(!grey.warnings().iter().any(|w| w.contains("studio")));
    let dir = temp_dir("studio-env");
    let saved = dir.join("saved.toml");
    save_scene_text(&saved, &tweaks_toml(box_gltf.to_str().unwrap(), &scene)).unwrap();
    let text = std::fs::read_to_string(&saved).unwrap();
    assert!(text.contains("file = \"studio\""), "{text}");
    let again = load_scene(saved.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert_eq!(again.environment_map(), scene.environment_map());
    let cornell = load_scene("cornell", &LoadOptions::default()).unwrap();
    assert!(
        cornell.environment().is_none(),
        "a built-in keeps its own light"
    );
}

/// Two triangles in `dir`: material `tex` with a 2×2 PNG base-colour
/// texture (mirrored-repeat S, clamped T, nearest), `texCoord` 1 through
/// `KHR_texture_transform`; material `sg` untextured,
/// `KHR_materials_pbrSpecularGlossiness`.
fn textured_gltf(dir: &std::path::Path) -> PathBuf {
    let px: [u8; 12] = [255, 0, 0, 0, 128, 0, 0, 0, 255, 64, 64, 64];
    image::save_buffer(dir.join("checker.png"), &px, 2, 2, image::ColorType::Rgb8).unwrap();
    let f = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let mut bin = f(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    bin.extend(f(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0]));
    bin.extend(f(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]));
    std::fs::write(dir.join("tri.bin"), &bin).unwrap();
    let gltf = r#"{
      "asset": {"version": "2.0"},
      "extensionsUsed": ["KHR_texture_transform", "KHR_materials_pbrSpecularGlossiness"],
      "extensionsRequired": ["KHR_texture_transform", "KHR_materials_pbrSpecularGlossiness"],
      "scene": 0,
      "scenes": [{"nodes": [0, 1]}],
      "nodes": [{"mesh": 0}, {"mesh": 1, "translation": [2, 0, 0]}],
      "images": [{"uri": "checker.png"}],
      "samplers": [{"magFilter": 9728, "wrapS": 33648, "wrapT": 33071}],
      "textures": [{"source": 0, "sampler": 0}],
      "materials": [
        {"name": "tex", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 1, 1, 1], "metallicFactor": 0,
          "baseColorTexture": {"index": 0, "texCoord": 0,
            "extensions": {"KHR_texture_transform": {"offset": [0.5, 0], "scale": [2, 1], "texCoord": 1}}}}},
        {"name": "sg", "extensions": {"KHR_materials_pbrSpecularGlossiness": {
          "diffuseFactor": [0.4, 0.3, 0.2, 1], "specularFactor": [0.1, 0.2, 0.3], "glossinessFactor": 0.5}}}
      ],
      "meshes": [
        {"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "TEXCOORD_1": 2}, "material": 0}]},
        {"primitives": [{"attributes": {"POSITION": 0}, "material": 1}]}
      ],
      "buffers": [{"uri": "tri.bin", "byteLength": 84}],
      "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": 36},
        {"buffer": 0, "byteOffset": 36, "byteLength": 24},
        {"buffer": 0, "byteOffset": 60, "byteLength": 24}
      ],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"},
        {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"}
      ]
    }"#;
    let path = dir.join("textured.gltf");
    std::fs::write(&path, gltf).unwrap();
    path
}

/// The clear coat's and the sheen's textures load into their slots, each
/// with its `texCoord` and `KHR_texture_transform`, and slots that share a
/// mapping share a UV row: the base colour, the coat's roughness and the
/// sheen's roughness (TEXCOORD_0, untransformed) read row 0, the coat
/// (TEXCOORD_1) and the coat's normal texture (TEXCOORD_1, linear, with
/// its scale) row 1 and the sheen colour (TEXCOORD_0 scaled by 2, sRGB:
/// a second decoding of the image) row 2. A slot read through another's
/// row, a layer texture left unread, or the coat normal's scale dropped,
/// fails.
#[test]
fn layer_textures_load_into_their_slots_and_rows() {
    let dir = temp_dir("layer-textures");
    textured_gltf(&dir);
    let tx = |extra: &str| format!(r#"{{"index": 0{extra}}}"#);
    let gltf = format!(
        r#"{{
      "asset": {{"version": "2.0"}},
      "extensionsUsed": ["KHR_texture_transform", "KHR_materials_clearcoat", "KHR_materials_sheen"],
      "scene": 0,
      "scenes": [{{"nodes": [0]}}],
      "nodes": [{{"mesh": 0}}],
      "images": [{{"uri": "checker.png"}}],
      "textures": [{{"source": 0}}],
      "materials": [{{"name": "cloth",
        "pbrMetallicRoughness": {{"baseColorTexture": {base}}},
        "extensions": {{
          "KHR_materials_clearcoat": {{"clearcoatFactor": 1, "clearcoatTexture": {coat},
            "clearcoatRoughnessFactor": 0.5, "clearcoatRoughnessTexture": {base},
            "clearcoatNormalTexture": {coat_normal}}},
          "KHR_materials_sheen": {{"sheenColorFactor": [1, 1, 1], "sheenColorTexture": {sheen},
            "sheenRoughnessFactor": 1, "sheenRoughnessTexture": {base}}}
        }}}}],
      "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "TEXCOORD_0": 1, "TEXCOORD_1": 2}}, "material": 0}}]}}],
      "buffers": [{{"uri": "tri.bin", "byteLength": 84}}],
      "bufferViews": [
        {{"buffer": 0, "byteOffset": 0, "byteLength": 36}},
        {{"buffer": 0, "byteOffset": 36, "byteLength": 24}},
        {{"buffer": 0, "byteOffset": 60, "byteLength": 24}}
      ],
      "accessors": [
        {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
        {{"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}},
        {{"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"}}
      ]
    }}"#,
        base = tx(""),
        coat = tx(r#", "texCoord": 1"#),
        coat_normal = tx(r#", "texCoord": 1, "scale": 0.5"#),
        sheen = tx(r#", "extensions": {"KHR_texture_transform": {"scale": [2, 2]}}"#),
    );
    let path = dir.join("layers.gltf");
    std::fs::write(&path, gltf).unwrap();
    let scene = load_scene(path.to_str().unwrap(), &LoadOptions::default()).unwrap();
    let mt = scene.material_textures()[0];
    let (linear, srgb) = (mt.slot(Slot::ClearcoatRoughness), mt.slot(Slot::SheenColor));
    assert_ne!(linear, srgb, "the sheen colour is decoded from sRGB");
    for (slot, texture, row) in [
        (Slot::BaseColor, srgb, 0),
        (Slot::Clearcoat, linear, 1),
        (Slot::ClearcoatRoughness, linear, 0),
        (Slot::SheenColor, srgb, 2),
        (Slot::SheenRoughness, linear, 0),
        (Slot::ClearcoatNormal, linear, 1),
    ] {
        assert_eq!((mt.slot(slot), mt.row(slot)), (texture, row), "{slot:?}");
    }
    let uv = scene
        .triangle_uvs()
        .triangle(scene.triangles().faces[0].uvs);
    // TEXCOORD_0 = (0, 0), (1, 0), (0, 1); TEXCOORD_1 starts at (0.1, 0.2).
    assert_eq!(uv.rows[0][1], [1.0, 0.0]);
    assert_eq!(uv.rows[1][0], [0.1, 0.2]);
    assert_eq!(uv.rows[2][1], [2.0, 0.0]);
    assert_eq!(mt.clearcoat_normal_scale, 0.5);
    assert!(
        !scene.warnings().iter().any(|w| w.contains("not read")),
        "{:?}",
        scene.warnings()
    );
}

/// A glTF that requires `KHR_texture_transform` and
/// `KHR_materials_pbrSpecularGlossiness` loads: its base-colour texture
/// (a PNG, sRGB-decoded) with the sampler's wrap modes and nearest filter,
/// `texCoord` 1 and the transform applied to the vertices' UVs; the
/// specular-glossiness material maps diffuse → Kd, specular → Ks and
/// glossiness g → alpha as roughness 1 − g.
#[test]
fn gltf_textures_transforms_and_specular_glossiness_load() {
    use glint_core::texture::{TextureInfo, WRAP_CLAMP, WRAP_MIRROR, srgb_to_linear};
    let path = textured_gltf(&temp_dir("textured"));
    let scene = load_scene(path.to_str().unwrap(), &phong()).unwrap();
    assert_eq!(scene.textures().infos.len(), 1);
    let info = scene.textures().infos[0];
    assert_eq!((info.width, info.height), (2, 2));
    assert_eq!(
        info.sampler & 31,
        TextureInfo::sampler_bits(WRAP_MIRROR, WRAP_CLAMP, false)
    );
    // An 8-bit PNG: its bytes, decoded through sRGB at each fetch.
    assert_eq!(info.format(), glint_core::texture::TEXELS_RGBA8_SRGB);
    let tex = scene.textures();
    assert_eq!(tex.texel(&info, 1).y, srgb_to_linear(128.0 / 255.0));
    assert_eq!(tex.texel(&info, 0).to_array(), [1.0, 0.0, 0.0, 1.0]);
    let tex = scene.material_index("tex").unwrap();
    assert_eq!(scene.material_textures()[tex].slot(Slot::BaseColor), 0);
    let t = scene
        .triangles()
        .triangles()
        .find(|t| t.material == tex as u32)
        .unwrap();
    let mt = scene.material_textures()[tex];
    let uv = scene.triangle_uvs().row(t.uvs, mt.row(Slot::BaseColor));
    // TEXCOORD_1 (0.1, 0.2) scaled by (2, 1) and offset by (0.5, 0).
    let want = [[0.7, 0.2], [1.1, 0.4], [1.5, 0.6]];
    for (got, want) in uv.iter().zip(want) {
        assert!(
            (got[0] - want[0]).abs() < 1e-6 && (got[1] - want[1]).abs() < 1e-6,
            "{uv:?}"
        );
    }
    let sg = ct(&scene.materials()[scene.material_index("sg").unwrap()]);
    assert_eq!(sg.kd, vec3(0.4, 0.3, 0.2));
    assert_eq!(sg.ks, vec3(0.1, 0.2, 0.3));
    assert_eq!(sg.alpha, alpha_from_roughness(0.5));
}

/// A saved tweak keeps what the inspector edits on a textured material:
/// its glTF factors (which multiply its texels) with its texture slots,
/// and the "factors alone" toggle; the untextured material keeps its
/// Kd, Ks and alpha. A hand-written `factors` table may set some factors
/// only, and a wrong one is an error naming the key.
#[test]
fn a_saved_tweak_keeps_a_textured_materials_factors() {
    let dir = temp_dir("textured-tweak");
    let base = textured_gltf(&dir);
    let spec = base.to_str().unwrap();
    let mut scene = load_scene(spec, &LoadOptions::default()).unwrap();
    let (tex, sg) = (
        scene.material_index("tex").unwrap(),
        scene.material_index("sg").unwrap(),
    );
    let imported = scene.material_textures()[tex];
    assert!(imported.is_textured());
    // As the inspector's factor sliders set them.
    let mut mt = imported;
    mt.base_metallic = [0.25, 0.5, 0.75, 0.3];
    mt.specular_color_roughness = [0.5, 0.75, 1.25, 0.6];
    mt.specular_factor = 0.4;
    mt.ior = 1.7;
    mt.normal_scale = 0.5;
    mt.clearcoat = 0.8;
    mt.clearcoat_roughness = 0.3;
    mt.sheen_color_roughness = [0.5, 0.25, 0.75, 0.4];
    let emission = vec3(0.5, 0.25, 0.0);
    scene
        .set_material_textures(tex, mt, mt.factor_material(emission))
        .unwrap();
    // The untextured material, edited by its Kd, Ks and alpha.
    let mut sg_material = scene.materials()[sg];
    sg_material.emission = vec3(0.0, 0.1, 0.0);
    scene.set_material(sg, sg_material).unwrap();
    let saved = dir.join("tweak.toml");
    save_scene_text(&saved, &tweaks_toml(spec, &scene)).unwrap();
    let text = std::fs::read_to_string(&saved).unwrap();
    assert!(text.contains("[materials.tex.factors]"), "{text}");
    let again = load_scene(saved.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert_eq!(again.material_textures()[tex], mt, "{text}");
    assert_eq!(again.materials()[tex], scene.materials()[tex]);
    assert_eq!(again.materials()[sg], sg_material);

    // The factors alone: the slots come back empty and set aside, the
    // factors kept, and turning the textures on gives them back.
    scene.set_factors_alone(tex, true).unwrap();
    let alone = mt.factors_alone();
    assert_eq!(scene.material_textures()[tex], alone);
    save_scene_text(&saved, &tweaks_toml(spec, &scene)).unwrap();
    let text = std::fs::read_to_string(&saved).unwrap();
    assert!(text.contains("textures = false"), "{text}");
    let mut again = load_scene(saved.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert_eq!(again.material_textures()[tex], alone, "{text}");
    assert_eq!(again.materials()[tex], alone.factor_material(emission));
    again.set_factors_alone(tex, false).unwrap();
    assert_eq!(again.material_textures()[tex], mt, "the slots came back");
    assert_eq!(again.factors_alone().count(), 0);

    // A tweak of that tweak: what it leaves out (the emission, whether the
    // textures are off) stays the base tweak's, and `textures = true`
    // gives the slots back.
    let nested = |body: &str| {
        let path = dir.join("nested.toml");
        let base = saved.to_str().unwrap();
        std::fs::write(
            &path,
            format!("base = {base:?}\n[materials.tex.factors]\n{body}"),
        )
        .unwrap();
        load_scene(path.to_str().unwrap(), &LoadOptions::default()).unwrap()
    };
    let rough = nested("roughness = 0.9\n");
    let mut want = alone;
    want.specular_color_roughness[3] = 0.9;
    assert_eq!(rough.material_textures()[tex], want);
    assert_eq!(rough.materials()[tex].emission, emission);
    let on = nested("textures = true\n");
    assert_eq!(on.material_textures()[tex], mt);
    assert_eq!(on.materials()[tex], scene.materials()[tex]);

    // Some factors by hand: the others stay the base's.
    let load = |body: &str| {
        let path = dir.join("hand.toml");
        std::fs::write(&path, format!("base = {spec:?}\n{body}")).unwrap();
        load_scene(path.to_str().unwrap(), &LoadOptions::default())
    };
    // KHR_materials_specular's colour has no upper bound.
    let bright = load("[materials.tex.factors]\nspecular_color = [2.0, 0.5, 0.5]\n").unwrap();
    assert_eq!(
        bright.material_textures()[tex].specular_color_roughness[0],
        2.0
    );
    let rough = load("[materials.tex.factors]\nroughness = 0.9\n").unwrap();
    let got = rough.material_textures()[tex];
    assert_eq!(got.specular_color_roughness[3], 0.9);
    assert_eq!(got.base_metallic, imported.base_metallic);
    assert_eq!(got.slot(Slot::BaseColor), imported.slot(Slot::BaseColor));
    for (body, says) in [
        (
            "[materials.tex]\nkd = [0.5, 0.5, 0.5]\n[materials.tex.factors]\nroughness = 0.9\n",
            "`kd` next to `factors`",
        ),
        (
            "[materials.tex.factors]\nmetallic = 1.5\n",
            "`factors.metallic` must be a number in [0, 1]",
        ),
        (
            "[materials.tex.factors]\nbase_color = [0.5, 2.0, 0.5]\n",
            "`factors.base_color` must have each channel in [0, 1]",
        ),
        (
            "[materials.tex.factors]\nshininess = 3.0\n",
            "unknown table or key `factors.shininess`",
        ),
        (
            "[materials.tex.factors]\nspecular_color = [0.5, -0.1, 0.5]\n",
            "`factors.specular_color` must have each channel finite and ≥ 0",
        ),
        (
            "[materials.tex.factors]\nior = 0.5\n",
            "`factors.ior` must be 0 or a number of at least 1",
        ),
        // The untextured material's MaterialTextures holds defaults, not
        // its factors.
        (
            "[materials.sg.factors]\nroughness = 0.5\n",
            "material 'sg': `factors` sets a textured glTF material's factors",
        ),
    ] {
        let e = load(body).unwrap_err().to_string();
        assert!(e.contains(says), "{body}: {e}");
    }
    // Not a textured base, and not a tweak at all.
    let plain = dir.join("plain.toml");
    for (text, says) in [
        (
            "base = \"mirrors\"\n[materials.metal.factors]\nroughness = 0.5\n",
            "in base 'mirrors' it has no textures",
        ),
        (
            "[materials.white.factors]\nroughness = 0.5\n[[spheres]]\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = \"white\"\n",
            "`factors` tweaks a glTF material of a `base` scene",
        ),
    ] {
        std::fs::write(&plain, text).unwrap();
        let e = load_scene(plain.to_str().unwrap(), &LoadOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains(says), "{text}: {e}");
    }
}

/// An `.obj` given directly loads with its `.mtl` (diffuse `Kd` → Kd,
/// specular `Ks` → Ks, `Ns` → alpha), framed and lit like any scene
/// without a camera or light; a missing `.mtl` is a warning and a grey
/// default; in a `[[meshes]]` entry the OBJ's `.mtl` is named as ignored.
#[test]
fn obj_loads_directly_with_its_mtl() {
    let dir = temp_dir("obj-mtl");
    let obj = "mtllib box.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
               usemtl red\nf 1 2 3\nusemtl shiny\nf 1 3 4\n";
    std::fs::write(dir.join("box.obj"), obj).unwrap();
    std::fs::write(
        dir.join("box.mtl"),
        "newmtl red\nKd 0.8 0.1 0.1\nKs 0 0 0\nNs 10\nnewmtl shiny\nKd 0.1 0.1 0.1\nKs 0.7 0.6 0.5\nNs 500\n",
    )
    .unwrap();
    let path = dir.join("box.obj");
    let scene = load_scene(path.to_str().unwrap(), &LoadOptions::default()).unwrap();
    let red = ct(&scene.materials()[scene.material_index("red").unwrap()]);
    assert_eq!(
        (red.kd, red.ks, red.alpha),
        (vec3(0.8, 0.1, 0.1), Vec3::ZERO, 10.0)
    );
    let shiny = ct(&scene.materials()[scene.material_index("shiny").unwrap()]);
    assert_eq!((shiny.ks, shiny.alpha), (vec3(0.7, 0.6, 0.5), 500.0));
    assert_eq!(scene.triangles().len(), 2);
    assert!(scene.warnings().iter().any(|w| w.contains("no camera")));
    assert_eq!(scene.studio().map(|s| s.environment), Some(true));
    std::fs::remove_file(dir.join("box.mtl")).unwrap();
    let scene = load_scene(path.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert!(
        scene
            .warnings()
            .iter()
            .any(|w| w.contains("box.mtl cannot be read")),
        "{:?}",
        scene.warnings()
    );
    assert!(scene.material_index("obj-default").is_some());
    let toml = dir.join("mesh.toml");
    std::fs::write(
        &toml,
        "[materials.white]\nkd = [0.8, 0.8, 0.8]\n[[meshes]]\nfile = \"box.obj\"\nmaterial = \"white\"\n",
    )
    .unwrap();
    let scene = load_scene(toml.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert!(
        scene
            .warnings()
            .iter()
            .any(|w| w.contains("material library box.mtl is ignored")),
        "{:?}",
        scene.warnings()
    );
}

/// An OBJ's faces share its vertices, as a glTF mesh's do: a quad of four
/// vertices and two faces stores four vertices, not six, with or without
/// normals, and each face reads back as the triangle the file and the
/// mesh's transform make: under a mirror (`scale = [-1, 1, 1]`) its
/// winding is turned so that its front still faces the file's normal
/// (+Z), and without normals its normal is its face's. Faces naming their
/// vertices by corner (three each) fail the count; a mirror that keeps
/// the winding fails the front.
#[test]
fn obj_faces_share_their_vertices() {
    let dir = temp_dir("obj-shared");
    let positions = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    for (file, obj) in [
        ("flat.obj", format!("{positions}f 1 2 3\nf 1 3 4\n")),
        (
            "normals.obj",
            format!("{positions}vn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n"),
        ),
    ] {
        std::fs::write(dir.join(file), obj).unwrap();
        let toml = dir.join("quad.toml");
        std::fs::write(
            &toml,
            format!(
                "[materials.white]\nkd = [0.8, 0.8, 0.8]\n[[meshes]]\nfile = \"{file}\"\nmaterial = \"white\"\nscale = [-1, 1, 1]\n"
            ),
        )
        .unwrap();
        let scene = load_scene(toml.to_str().unwrap(), &LoadOptions::default()).unwrap();
        let g = scene.triangles();
        assert_eq!((g.len(), g.vertices.len()), (2, 4), "{file}");
        for i in 0..2 {
            let t = g.triangle(i);
            let front = t.area_normal().normalize();
            assert!(
                front.abs_diff_eq(Vec3::Z, 1e-6),
                "{file}: face {i} faces {front}"
            );
            for n in [t.n0, t.n1, t.n2] {
                assert_eq!(Vec3::from(n), Vec3::Z, "{file}: face {i}");
            }
            assert!(t.vertices().iter().all(|p| p.x <= 0.0), "{file}: mirrored");
        }
    }
}

/// The real SpecularTest asset reads its `KHR_materials_specular` textures
/// (its "specular texture" and "color texture" rows), with no warning
/// left about them: the texture rows then render like the factor rows, as
/// the asset is built to show (docs/images/specular-textures-before-after.png).
#[test]
fn specular_textures_of_the_real_asset_are_read() {
    use glint_core::texture::NO_TEXTURE;
    let path = &test_data("gltf/SpecularTest/SpecularTest.gltf");
    let scene = load_scene(path, &LoadOptions::default()).unwrap();
    let slots = |name: &str| {
        let i = scene
            .material_index(name)
            .unwrap_or_else(|| panic!("material {name}"));
        scene.material_textures()[i]
    };
    assert_ne!(slots("M2_SpecTex").slot(Slot::Specular), NO_TEXTURE);
    assert_ne!(slots("M4_whiteTex").slot(Slot::SpecularColor), NO_TEXTURE);
    assert_ne!(slots("M6_yellowTex").slot(Slot::SpecularColor), NO_TEXTURE);
    assert!(
        !scene
            .warnings()
            .iter()
            .any(|w| w.contains("KHR_materials_specular")),
        "{:?}",
        scene.warnings()
    );
}

/// An edit says what it changed (`SceneChange`), which glint-gpu's
/// `GpuRenderer::apply` and the inspector act on: a colour edit rewrites
/// the material alone; emission on a surface that had none adds an
/// emitter (the views are rebuilt); a brighter one of two emitters moves
/// only the choice between them (new probabilities are uploaded); an
/// untextured material's factors-alone toggle changes nothing; a material
/// turned glass (and back), or glTF with its transmission turned on and
/// off, changes the scene's model kinds. A wrong answer
/// here leaves a GPU light table or pipeline stale.
#[test]
fn an_edit_says_what_it_changed() {
    use glint_core::scene::{LightsChange, SceneChange};
    let mut scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
    let metal = scene.material_index("metal").unwrap();
    let mut tinted = scene.materials()[metal];
    tinted.model.as_cook_torrance_mut().unwrap().ks = Vec3::new(0.9, 0.5, 0.2);
    assert_eq!(
        scene.set_material(metal, tinted).unwrap(),
        SceneChange {
            material: Some(metal),
            environment: false,
            lights: LightsChange::Unchanged,
            models: false,
        }
    );
    // A material turned glass brings a model kind the scene lacked (the
    // GPU's pipeline is specialised on them); turned back, it takes it away.
    let before = scene.model_kinds_mask();
    let glass = Material {
        model: glint_core::brdf::ModelKind::Dielectric.default_model(),
        emission: Vec3::ZERO,
    };
    assert!(scene.set_material(metal, glass).unwrap().models);
    assert_eq!(
        scene.model_kinds_mask(),
        before | 1 << glint_core::brdf::MODEL_DIELECTRIC
    );
    assert!(scene.set_material(metal, tinted).unwrap().models);
    assert_eq!(scene.model_kinds_mask(), before);
    // So does glTF's BRDF, and its transmission turned on (the GPU
    // compiles the glass branch only then), and off.
    let gltf = |transmission| Material {
        model: glint_core::brdf::Model::GltfPbr(glint_core::brdf::GltfPbr {
            metallic: 0.0,
            transmission,
            ..Default::default()
        }),
        emission: Vec3::ZERO,
    };
    assert!(scene.set_material(metal, gltf(0.0)).unwrap().models);
    let opaque_gltf = scene.model_kinds_mask();
    assert_eq!(opaque_gltf, before | 1 << glint_core::brdf::MODEL_GLTF_PBR);
    assert!(scene.set_material(metal, gltf(0.5)).unwrap().models);
    assert_eq!(
        scene.model_kinds_mask(),
        opaque_gltf | glint_core::scene::GLTF_TRANSMISSION_FEATURE
    );
    assert!(scene.set_material(metal, gltf(0.0)).unwrap().models);
    assert!(scene.set_material(metal, tinted).unwrap().models);
    assert_eq!(scene.model_kinds_mask(), before);
    let glowing = tinted.with_emission(Vec3::splat(0.5));
    assert_eq!(
        scene.set_material(metal, glowing).unwrap().lights,
        LightsChange::Emitters
    );
    let brighter = tinted.with_emission(Vec3::splat(2.0));
    assert_eq!(
        scene.set_material(metal, brighter).unwrap().lights,
        LightsChange::Weights
    );
    assert_eq!(
        scene.set_factors_alone(metal, true).unwrap(),
        SceneChange::NONE
    );
    // The environment is its own light record: without one there is no
    // radiance to set; with one, a brighter sky moves the choice between
    // it and the ceiling light, and a black one leaves the light set (the
    // views are rebuilt).
    assert!(scene.set_environment_radiance(Vec3::ONE).is_err());
    scene
        .set_environment(glint_core::light::Environment::constant(Vec3::splat(0.1)))
        .unwrap();
    let materials = scene.materials().len();
    assert_eq!(
        scene
            .set_environment_radiance(Vec3::new(0.4, 0.3, 0.2))
            .unwrap(),
        SceneChange {
            material: None,
            environment: true,
            lights: LightsChange::Weights,
            models: false,
        }
    );
    assert_eq!(scene.materials().len(), materials, "no material holds it");
    assert_eq!(
        scene.surfaces().environment,
        Vec3::new(0.4, 0.3, 0.2),
        "light sampling reads the record"
    );
    assert!(scene.set_environment_radiance(Vec3::splat(-1.0)).is_err());
    assert_eq!(
        scene.environment().unwrap().radiance,
        Vec3::new(0.4, 0.3, 0.2)
    );
    assert_eq!(
        scene.set_environment_radiance(Vec3::ZERO).unwrap().lights,
        LightsChange::Emitters
    );
}

/// A glass whose metalness comes from its metallicRoughnessTexture with
/// glTF's default metallicFactor 1 (GlassHurricaneCandleHolder's): its
/// factors alone give τ = (1 − 1)·1 = 0, its texels metal 0 and τ = 1, so
/// the scene must ask for the GPU's glass branch by the transmission
/// factor. Deciding it by the factors' τ compiled the glass out and drew
/// the holder opaque on the GPU only.
#[test]
fn a_textured_glass_asks_for_the_glass_pipeline() {
    let path = format!(
        "{}/../../tests/data/gltf/GlassHurricaneCandleHolder/GlassHurricaneCandleHolder.gltf",
        env!("CARGO_MANIFEST_DIR")
    );
    let scene = load_scene(&path, &LoadOptions::default()).unwrap();
    assert_ne!(
        scene.model_kinds_mask() & glint_core::scene::GLTF_TRANSMISSION_FEATURE,
        0,
        "mask {:#x}",
        scene.model_kinds_mask()
    );
}

/// A renderer's triangle capacity ([`LoadOptions::triangle_capacity`], the
/// GPU's bindings) refuses a scene that stores more triangles, before its
/// BVH is built, and never one that fits. Assets that store other than
/// they declare each load under a capacity of exactly what they store,
/// and not under one of none, the error naming what the scene stores, what
/// holds less and what to do: MetalRoughSpheresNoTextures (its spheres'
/// poles are degenerate triangles the load drops), NegativeScaleTest
/// (meshes drawn mirrored and not: two windings stored), SimpleInstancing
/// (a 12-triangle cube drawn 125 times by `EXT_mesh_gpu_instancing`:
/// 1,500 triangles copied, 12 instanced), and Box. One word below the
/// cube's is refused with its count.
#[test]
fn a_scene_over_the_triangle_capacity_is_refused_before_its_bvh() {
    let capacity = |words: u64| TriangleCapacity {
        words,
        holder: "the test's renderer".into(),
    };
    let load = |path: &std::path::Path, cap: Option<u64>, instancing: Instancing| {
        let opts = LoadOptions {
            triangle_capacity: cap.map(capacity),
            instancing,
            ..LoadOptions::default()
        };
        load_scene(path.to_str().unwrap(), &opts)
    };
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/gltf");
    let mut dropping = 0;
    for name in [
        "MetalRoughSpheresNoTextures",
        "NegativeScaleTest",
        "SimpleInstancing",
        "Box",
    ] {
        let file = root.join(format!("{name}/{name}.gltf"));
        let scene = load(&file, None, Instancing::Auto).unwrap();
        dropping += usize::from(scene.warnings().iter().any(|w| w.contains("degenerate")));
        let stored = scene.triangles().len() as u64;
        let words = scene.triangles().gpu_words();
        if let Err(e) = load(&file, Some(words), Instancing::Auto) {
            panic!("{name}: refused under a capacity of the {words} words it stores: {e}");
        }
        let e = load(&file, Some(0), Instancing::Auto)
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains(&format!("the scene stores {stored} triangles"))
                && e.contains("more than the test's renderer holds (0.0 MB)")
                && e.contains("--backend cpu"),
            "{name}: {e}"
        );
    }
    assert_eq!(
        dropping, 1,
        "MetalRoughSpheresNoTextures drops degenerate triangles"
    );
    let cube = root.join("SimpleInstancing/SimpleInstancing.gltf");
    for (instancing, stored) in [(Instancing::Never, 1500), (Instancing::Always, 12)] {
        let scene = load(&cube, None, instancing).unwrap();
        assert_eq!(scene.triangles().len(), stored);
        let words = scene.triangles().gpu_words();
        assert!(load(&cube, Some(words), instancing).is_ok());
        let e = load(&cube, Some(words - 1), instancing)
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains(&format!("the scene stores {stored} triangles")),
            "{e}"
        );
    }
}
