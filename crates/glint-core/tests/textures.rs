//! Textures prove themselves in a render: a checker-textured diffuse quad
//! under a constant environment shows exactly its texels times the
//! environment, each texel where the glTF UV convention puts it.

use glint_core::brdf::Material;
use glint_core::glam::Vec3;
use glint_core::integrator::TraceSettings;
use glint_core::light::EnvironmentLight;
use glint_core::mis::MisMode;
use glint_core::progressive::render;
use glint_core::scene::{Scene, SceneParts, Triangle, TriangleUvs, UvStore};
use glint_core::texture::{MaterialTextures, Slot, TextureInfo, Textures, WRAP_CLAMP};

mod support;
use support::{square_camera, test_data};

/// An upward-facing 2 × 2 quad at y = 0 whose UV (0, 0) is at (−1, 0, −1)
/// and (1, 1) at (1, 0, 1), textured with a 2 × 2 nearest checker (rows
/// from the top: red, green / blue, white) as its base colour, metallic 0,
/// F0 0: a Lambertian of Kd = texel. Under a constant environment
/// L = (1, 2, 0.5) the open quad sees the environment alone over its
/// hemisphere, so `L_out = Kd·L`, with MIS off exactly (each BRDF sample
/// weighs Kd and escapes), and seen from above with −Z up the image shows
/// red top-left, green top-right, blue bottom-left, white bottom-right.
fn checker_quad(linear: bool) -> Scene {
    let corners = [
        Vec3::new(-1.0, 0.0, -1.0),
        Vec3::new(1.0, 0.0, -1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(-1.0, 0.0, 1.0),
    ];
    let uv = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let mut tris = Vec::new();
    let mut uvs = Vec::new();
    for f in [[0usize, 3, 2], [0, 2, 1]] {
        let t = Triangle::new(f.map(|i| corners[i]), None, 0, false);
        assert!(t.area_normal().y > 0.0, "faces up");
        tris.push(t);
        let set = f.map(|i| uv[i]);
        uvs.push(TriangleUvs {
            rows: [set; glint_core::texture::UV_ROWS],
            tangent: [[1.0, 0.0, 0.0, 1.0]; 3],
        });
    }
    let (uvs, at) = UvStore::of_every_row(&uvs);
    for (t, at) in tris.iter_mut().zip(at) {
        t.uvs = at;
    }
    let cam = square_camera(
        Vec3::new(0.0, 3.0, 0.0),
        Vec3::ZERO,
        Vec3::NEG_Z,
        30f32.to_radians(),
    );
    let mut scene = Scene::build(SceneParts {
        materials: vec![(
            "checker".into(),
            Material::cook_torrance(Vec3::ONE, Vec3::ZERO, 0.0),
        )],
        triangles: tris,
        environment: Some(EnvironmentLight {
            radiance: Vec3::new(1.0, 2.0, 0.5),
            radius: 1.5,
        }),
        ..SceneParts::new(cam)
    })
    .unwrap();
    let mut tex = Textures::default();
    let texels = [
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 1.0],
        [0.0, 0.0, 1.0, 1.0],
        [1.0, 1.0, 1.0, 1.0],
    ];
    tex.push(
        2,
        2,
        &texels,
        TextureInfo::sampler_bits(WRAP_CLAMP, WRAP_CLAMP, linear),
    );
    let mut mt = MaterialTextures::factors(Vec3::ONE, 0.0, 1.0).with_specular(0.0, Vec3::ONE, 1.5);
    mt.slots[Slot::BaseColor as usize] = 0;
    scene.set_textures(tex, vec![mt, MaterialTextures::default()], uvs);
    scene
}

/// Every pixel inside a quadrant shows its texel × L exactly with MIS off
/// (to float rounding, 1e-5), and within 4 standard errors per quadrant
/// and channel in every mode. A texture read upside down or mirrored, a
/// wrong sRGB-free texel, or a factor that does not multiply fails.
#[test]
fn a_checker_quad_shows_its_texels_times_the_environment() {
    let scene = checker_quad(false);
    let l = Vec3::new(1.0, 2.0, 0.5);
    let (w, h) = (32u32, 32u32);
    let quadrant = |x: u32, y: u32| -> Option<Vec3> {
        // Where the pixel's centre ray meets the plane: pixels 0.1 inside
        // a quadrant only (a pixel is 0.05 wide there).
        let (u, v) = ((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
        let ray = scene.camera().ray(u, v, 1.0);
        let t = -ray.origin.y / ray.dir.y;
        let p = ray.origin + ray.dir * t;
        let margin = 0.1;
        if p.x.abs() < margin
            || p.z.abs() < margin
            || p.x.abs() > 1.0 - margin
            || p.z.abs() > 1.0 - margin
        {
            return None;
        }
        Some(match (p.x < 0.0, p.z < 0.0) {
            (true, true) => Vec3::X,
            (false, true) => Vec3::Y,
            (true, false) => Vec3::Z,
            (false, false) => Vec3::ONE,
        })
    };
    for mis in MisMode::ALL {
        let s = TraceSettings {
            mis,
            seed: 8,
            ..Default::default()
        };
        let film = render(&scene, &s, w, h, 64);
        let (m, var) = (film.mean(), film.variance_of_mean());
        let mut seen = [0; 4];
        let mut sums = [[0.0f64; 3]; 4];
        let mut vars = [[0.0f64; 3]; 4];
        for y in 0..h {
            for x in 0..w {
                let Some(kd) = quadrant(x, y) else { continue };
                let k = if kd == Vec3::X {
                    0
                } else if kd == Vec3::Y {
                    1
                } else if kd == Vec3::Z {
                    2
                } else {
                    3
                };
                let px = m[(y * w + x) as usize];
                seen[k] += 1;
                for c in 0..3 {
                    sums[k][c] += f64::from(px[c]);
                    vars[k][c] += f64::from(var[(y * w + x) as usize][c]);
                    if mis == MisMode::None {
                        let want = kd[c] * l[c];
                        assert!(
                            (px[c] - want).abs() <= 1e-5 * want.max(1.0),
                            "pixel ({x}, {y}) channel {c}: {} vs Kd·L = {want}",
                            px[c]
                        );
                    }
                }
            }
        }
        assert!(seen.iter().all(|&n| n > 20), "quadrant pixels {seen:?}");
        for (k, kd) in [Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE].iter().enumerate() {
            for c in 0..3 {
                let n = f64::from(seen[k]);
                let mean = sums[k][c] / n;
                let se = vars[k][c].sqrt() / n;
                let want = f64::from(kd[c] * l[c]);
                assert!(
                    (mean - want).abs() <= 4.0 * se + 1e-6,
                    "mis {}: quadrant {k} channel {c}: {mean} ± {se} vs {want}",
                    mis.name()
                );
            }
        }
    }
}

/// The emissive texture of `tests/data/emissive-texture/emissive-quad.gltf`
/// (made by its `make.py`): 4 × 4 nearest texels, row j (from the top,
/// UV v = z) and column i (u = x); columns 0–1 black.
fn emissive_texel(i: usize, j: usize) -> Vec3 {
    let c2 = [Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE];
    let c3 = [
        Vec3::ONE,
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
    ];
    match i {
        2 => c2[j],
        3 => c3[j],
        _ => Vec3::ZERO,
    }
}

/// Irradiance at the origin from a rectangle `[x0, x1] × [z0, z1]` at
/// height `c` parallel to the plane, of unit radiance: the signed sum of
/// four corner rectangles (Howell's C-12 form factor times π).
fn irradiance_rect(x0: f64, x1: f64, z0: f64, z1: f64, c: f64) -> f64 {
    let corner = |a: f64, b: f64| {
        let (aa, bb) = (a.abs() / c, b.abs() / c);
        let (sa, sb) = ((1.0 + aa * aa).sqrt(), (1.0 + bb * bb).sqrt());
        a.signum() * b.signum() * 0.5 * (aa / sa * (bb / sa).atan() + bb / sb * (aa / sb).atan())
    };
    corner(x1, z1) - corner(x0, z1) - corner(x1, z0) + corner(x0, z0)
}

/// An emissive-textured quad emits exactly its texture: the real glTF path
/// (an sRGB PNG in a data URI, emissiveFactor (1, 0.8, 0.6) ×
/// emissiveStrength 5, nearest, clamped) over a Lambertian floor (Kd =
/// (0.8, 0.5, 0.2)). The quad spans x ∈ [−0.2, 0.8], z ∈ [−0.3, 0.7] at
/// height 1.5, facing down, so the origin sees each texel as a 0.25 m
/// rectangle off-centre: `E = Σ L_ij · E_rect(texel ij)` and
/// `L_out = Kd/π · E` with direct light only. Held to 4 standard errors in
/// every MIS mode: light sampling (the texel at the sampled point, the
/// triangle chosen by its texels' power) and BRDF hits (the texel at the
/// hit, weighed with the same pdf) must both see the texture. A mirrored
/// or transposed texture, a factor that does not multiply, a pdf that
/// disagrees between the strategies, or emission taken from the factor
/// alone (5× too much) fails. The second quad sees only black texels: it
/// is no light.
#[test]
fn an_emissive_texture_emits_exactly_its_texels() {
    use glint_core::io::{LoadOptions, load_scene};
    let path = &test_data("emissive-texture/emissive-quad.gltf");
    // Its own light alone: the studio environment would take a share.
    let own_light = LoadOptions::own_light();
    let mut scene = load_scene(path, &own_light).expect("loads");
    let factor = Vec3::new(1.0, 0.8, 0.6) * 5.0;
    // Which triangles are lights, and by how much.
    let texel_power = |upper: bool| -> f64 {
        // Triangle (0,0),(1,0),(0,1) in UV covers texels with i + j ≤ 2
        // and half of those with i + j = 3; the other, the rest.
        let mut sum = 0.0;
        for j in 0..4 {
            for i in 0..4 {
                let share = match (i + j).cmp(&3) {
                    std::cmp::Ordering::Less => 1.0,
                    std::cmp::Ordering::Equal => 0.5,
                    std::cmp::Ordering::Greater => 0.0,
                };
                let share = if upper { 1.0 - share } else { share };
                let l = emissive_texel(i, j) * factor;
                sum += share * f64::from(l.dot(Vec3::new(0.2126, 0.7152, 0.0722))) / 16.0;
            }
        }
        sum
    };
    let lights: Vec<_> = scene
        .triangles()
        .triangles()
        .filter(|t| t.light != glint_core::scene::NO_LIGHT)
        .collect();
    assert_eq!(
        lights.len(),
        2,
        "the textured quad's two triangles are lights, the black one's not"
    );
    // Each is weighed by its texels: the lower-left triangle holds the
    // black columns and the diagonal halves, 3.5× less power than the
    // other. The midpoint rule on 6² sub-triangles puts each within 4%
    // (measured 1.9% and 0.5%) of the exact texel integral; a weight
    // from the factor alone would be 1:1.
    let pmf = |t: &glint_core::scene::Triangle| scene.lights().lights[t.light as usize].pmf;
    let (lower, upper) = (texel_power(false), texel_power(true));
    for t in &lights {
        let uv = scene.triangle_uvs().row(t.uvs, 0);
        let is_upper = uv.iter().any(|v| v[0] + v[1] > 1.5);
        let want = if is_upper { upper } else { lower } / (lower + upper);
        let got = f64::from(pmf(t));
        eprintln!(
            "triangle {} pmf {got:.4} vs texels {want:.4}",
            if is_upper { "upper" } else { "lower" }
        );
        assert!(
            (got - want).abs() < 0.04 * want,
            "pmf {got} vs its texels' share {want}"
        );
    }
    let floor = scene.material_index("floor").expect("floor");
    let kd = Vec3::new(0.8, 0.5, 0.2);
    scene
        .set_material(floor, Material::cook_torrance(kd, Vec3::ZERO, 1.0))
        .unwrap();
    scene.set_camera(square_camera(
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::ZERO,
        Vec3::Z,
        0.2f32.to_radians(),
    ));
    let mut e = Vec3::ZERO.as_dvec3();
    for j in 0..4 {
        for i in 0..4 {
            let (x0, z0) = (-0.2 + 0.25 * i as f64, -0.3 + 0.25 * j as f64);
            let r = irradiance_rect(x0, x0 + 0.25, z0, z0 + 0.25, 1.5);
            e += (emissive_texel(i, j) * factor).as_dvec3() * r;
        }
    }
    let want = kd.as_dvec3() / std::f64::consts::PI * e;
    for mis in MisMode::ALL {
        let s = TraceSettings {
            mis,
            seed: 5,
            max_depth: 2,
            ..Default::default()
        };
        let film = render(&scene, &s, 4, 4, 4096);
        let (m, var) = (film.mean(), film.variance_of_mean());
        for c in 0..3 {
            let n = m.len() as f64;
            let mean = m.iter().map(|p| f64::from(p[c])).sum::<f64>() / n;
            let se = var.iter().map(|v| f64::from(v[c])).sum::<f64>().sqrt() / n;
            eprintln!(
                "mis {}: channel {c}: {mean:.5} ± {se:.5} vs {:.5}",
                mis.name(),
                want[c]
            );
            assert!(
                (mean - want[c]).abs() < 4.0 * se,
                "mis {}: channel {c}: {mean} ± {se} vs the texels' {}",
                mis.name(),
                want[c]
            );
        }
    }
}

/// The surface a ray straight down from `at` hits first.
fn surface_below(scene: &Scene, at: Vec3) -> glint_core::ray::SurfacePoint {
    let ray = glint_core::ray::Ray {
        origin: at,
        dir: Vec3::NEG_Y,
    };
    let hit = scene
        .intersect(&ray, 0.0, f32::INFINITY)
        .expect("hits the quad");
    scene.surface(&ray, &hit)
}

/// A normal texture bends the shading normal as glTF 2.0 §3.9.3 defines,
/// on `tests/data/normal-map/normal-quad.gltf` (made by its `make.py`): an
/// upward quad with no TANGENT, so MikkTSpace gives T = +x (along u) and
/// the bitangent cross(N, T)·w = −z, up the image (v runs along +z). The
/// left texel (128, 218, 218) must give `normalize(T·x + B·y + N·z)` with
/// `x = 2·128/255 − 1`, `y = z = 2·218/255 − 1`, tilted towards −z; the
/// right texel (218, 128, 218) tilts it towards +x. Checked to 1e-6, room
/// for f32 rounding of the Gram–Schmidt frame (measured: 0, the frame is
/// axis-aligned here). A bitangent of
/// the wrong handedness (w flipped, or MikkTSpace run on glTF's v-down
/// coordinates) tilts the left point towards +z, red and green swapped
/// rotate the tilts, and a map read as sRGB shortens them: each fails.
#[test]
fn a_normal_texture_bends_the_shading_normal_as_gltf_defines() {
    let scene = normal_map_fixture("normal-quad.gltf");
    let frame = (Vec3::X, Vec3::NEG_Z, Vec3::Y);
    for (at, texel) in [
        (Vec3::new(-0.5, 1.0, 0.3), [128.0, 218.0, 218.0]),
        (Vec3::new(0.5, 1.0, -0.5), [218.0, 128.0, 218.0]),
    ] {
        let sp = surface_below(&scene, at);
        let want = normal_of_texel(texel, frame, 1.0);
        let err = (sp.ns - want).length();
        assert!(
            err < 1e-6,
            "at {at}: shading normal {} ≠ glTF's {want} (off by {err:e})",
            sp.ns
        );
        assert_eq!(sp.ng, Vec3::Y, "the geometric normal stays the face's");
    }
}

/// Mirrored UVs and the normal scale, on `normal-quad-mirrored.gltf` (the
/// same `make.py`): u runs along −x, as on the mirrored half of a real
/// asset's UV layout, so the tangent is −x and its handedness w = −1, and
/// the bitangent cross(N, T)·w is still −z, up the image. One quad has no
/// TANGENT (MikkTSpace must find w = −1) and `normalTexture.scale` 0.5,
/// the other an explicit TANGENT (−1, 0, 0, −1) and scale 1.5. At each
/// texel the shading normal must be glTF 2.0 §3.9.3's
/// `normalize(T·x·scale + B·y·scale + N·z)`, to 1e-6 as above (measured:
/// 0). Every other fixture has w = +1 and scale 1, so a normal map that
/// ignored w tilted the green texel towards +z, and a loader that dropped
/// the scale bent each normal by ~0.2 too much or too little, unseen.
#[test]
fn a_mirrored_tangent_frame_and_a_normal_scale_bend_as_gltf_defines() {
    let scene = normal_map_fixture("normal-quad-mirrored.gltf");
    let frame = (Vec3::NEG_X, Vec3::NEG_Z, Vec3::Y);
    for (offset, scale) in [(0.0, 0.5), (2.5, 1.5)] {
        // u < ½ (the first texel) lies at x > 0 on a mirrored quad.
        for (at, texel) in [
            (Vec3::new(0.5 + offset, 1.0, -0.5), [128.0, 218.0, 218.0]),
            (Vec3::new(-0.5 + offset, 1.0, 0.3), [218.0, 128.0, 218.0]),
        ] {
            let sp = surface_below(&scene, at);
            let want = normal_of_texel(texel, frame, scale);
            let err = (sp.ns - want).length();
            assert!(
                err < 1e-6,
                "scale {scale}, at {at}: shading normal {} ≠ glTF's {want} (off by {err:e})",
                sp.ns
            );
        }
    }
}

/// A fixture of `tests/data/normal-map` (its `make.py`), loaded.
fn normal_map_fixture(name: &str) -> Scene {
    use glint_core::io::{LoadOptions, load_scene};
    let path = test_data(&format!("normal-map/{name}"));
    load_scene(&path, &LoadOptions::default()).expect("loads")
}

/// glTF 2.0 §3.9.3's shading normal for an 8-bit texel in the frame
/// `(T, B, N)`: `normalize(T·x·scale + B·y·scale + N·z)` with each channel
/// `2·c/255 − 1`.
fn normal_of_texel(texel: [f32; 3], (t, b, n): (Vec3, Vec3, Vec3), scale: f32) -> Vec3 {
    let c = |v: f32| 2.0 * v / 255.0 - 1.0;
    (t * (c(texel[0]) * scale) + b * (c(texel[1]) * scale) + n * c(texel[2])).normalize()
}

/// The real normal-mapped assets (Avocado, LightsPunctualLamp): at every
/// camera ray's hit on a 96 × 96 grid the shading normal is finite, unit
/// and on the geometric normal's side (docs/gltf.md's rule: a texel that
/// would bend it past the surface keeps the vertex normal), and the map
/// does bend it (measured: 100% of the Avocado's 2588 hits and of the lamp's 956
/// move by more than 1e-3 from the vertex normal; bound 50%, which a
/// dropped map fails).
#[test]
fn real_normal_maps_stay_in_the_geometric_hemisphere() {
    use glint_core::io::{LoadOptions, load_scene};
    for name in ["Avocado", "LightsPunctualLamp"] {
        let path = test_data(&format!("gltf/{name}/{name}.gltf"));
        let scene = load_scene(&path, &LoadOptions::default()).expect("loads");
        let mut flat = scene.clone();
        for i in 0..flat.materials().len() {
            let mut mt = flat.material_textures()[i];
            mt.slots[Slot::Normal as usize] = glint_core::texture::NO_TEXTURE;
            let m = flat.materials()[i];
            flat.set_material_textures(i, mt, m).unwrap();
        }
        let (mut hits, mut bent) = (0, 0);
        for y in 0..96 {
            for x in 0..96 {
                let ray = scene
                    .camera()
                    .ray((x as f32 + 0.5) / 96.0, (y as f32 + 0.5) / 96.0, 1.0);
                let Some(hit) = scene.intersect(&ray, 0.0, f32::INFINITY) else {
                    continue;
                };
                let sp = scene.surface(&ray, &hit);
                let t = match hit.kind {
                    glint_core::ray::HitKind::Triangle(i) => {
                        &scene.triangles().triangle(i as usize)
                    }
                    _ => continue,
                };
                if scene.material_textures()[t.material as usize].slot(Slot::Normal)
                    == glint_core::texture::NO_TEXTURE
                {
                    continue;
                }
                hits += 1;
                assert!(
                    sp.ns.is_finite() && (sp.ns.length() - 1.0).abs() < 1e-4,
                    "{name}: shading normal {} at pixel ({x}, {y})",
                    sp.ns
                );
                assert!(
                    sp.ns.dot(sp.ng) > 0.0,
                    "{name}: shading normal {} below the surface {} at pixel ({x}, {y})",
                    sp.ns,
                    sp.ng
                );
                if (sp.ns - flat.surface(&ray, &hit).ns).length() > 1e-3 {
                    bent += 1;
                }
            }
        }
        let frac = f64::from(bent) / f64::from(hits);
        eprintln!("{name}: {hits} hits, {:.1}% bent by the map", 100.0 * frac);
        assert!(hits > 500, "{name}: {hits} normal-mapped hits");
        assert!(
            frac > 0.5,
            "{name}: the map bent only {:.1}% of normals",
            100.0 * frac
        );
    }
}
