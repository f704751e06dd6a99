//! Textures prove themselves in a render: a checker-textured diffuse quad
//! under a constant environment shows exactly its texels times the
//! environment, each texel where the glTF UV convention puts it.

use glint_core::brdf::Material;
use glint_core::camera::Camera;
use glint_core::film::render;
use glint_core::glam::Vec3;
use glint_core::integrator::TraceSettings;
use glint_core::light::EnvironmentSource;
use glint_core::mis::MisMode;
use glint_core::scene::{Scene, Triangle, TriangleUvs};
use glint_core::texture::{MaterialTextures, TextureInfo, Textures, WRAP_CLAMP};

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
    for (k, f) in [[0usize, 3, 2], [0, 2, 1]].iter().enumerate() {
        let mut t = Triangle::new(f.map(|i| corners[i]), None, 0, false);
        t.uvs = k as u32;
        assert!(t.area_normal().y > 0.0, "faces up");
        tris.push(t);
        let set = f.map(|i| uv[i]);
        uvs.push(TriangleUvs {
            base_color: set,
            metallic_roughness: set,
        });
    }
    let cam = Camera::look_at(
        Vec3::new(0.0, 3.0, 0.0),
        Vec3::ZERO,
        Vec3::NEG_Z,
        30f32.to_radians(),
        1.0,
    )
    .unwrap();
    let mut scene = Scene::with_lights(
        cam,
        vec![
            (
                "checker".into(),
                Material::cook_torrance(Vec3::ONE, Vec3::ZERO, 0.0),
            ),
            (
                "glint-environment".into(),
                Material::emitter(Vec3::new(1.0, 2.0, 0.5)),
            ),
        ],
        vec![],
        tris,
        Some(EnvironmentSource {
            material: 1,
            radius: 1.5,
        }),
        None,
        vec![],
        vec![],
    )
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
    let mut mt = MaterialTextures::factors(Vec3::ONE, 0.0, Vec3::ZERO, 1.0);
    mt.base_color = 0;
    scene.textures = tex;
    scene.material_textures = vec![mt, MaterialTextures::default()];
    scene.triangle_uvs = uvs;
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
        let ray = scene.camera.ray(u, v, 1.0);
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
