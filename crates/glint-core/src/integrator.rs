//! The path tracer: iterative, with an explicit shadow ray to one emitter
//! per bounce and multiple importance sampling between that light sample
//! and the BRDF sample (Veach 1997, ch. 9), with the weights the user picks.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::brdf::{G1Form, Material, eval_pdf, sample_brdf};
use crate::mis::{MisMode, mis_weight};
use crate::ray::Ray;
use crate::rng::SampleStream;
use crate::scene::{NO_LIGHT, Scene};

/// Random dimensions: 2 for the pixel position, then per bounce 1 to choose
/// an emitter, 2 for the point on it, 3 for the BRDF and 1 for Russian
/// roulette. Shared with `shaders/integrator.wgsl`.
pub const DIMS_CAMERA: u32 = 2;
pub const DIMS_PER_BOUNCE: u32 = 7;

/// How paths are traced. `max_depth` counts path segments as Mitsuba does:
/// 1 = emitters seen directly, 2 = direct lighting, d = at most d − 1
/// bounces. The default (65) with Russian roulette from depth 5 is
/// unbiased for every scene glint ships.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceSettings {
    pub mis: MisMode,
    pub max_depth: u32,
    pub rr_depth: u32,
    pub seed: u32,
    /// Firefly clamp: the indirect part of a pixel sample (all but the
    /// emission seen directly) is scaled down so that its largest channel
    /// is at most this. 0 = off (unbiased). Biased: it removes energy.
    #[serde(default)]
    pub clamp: f32,
    /// The Smith G1 form of every Phong lobe: the chapter's rational fit
    /// (default) or the closed form it fits.
    #[serde(default)]
    pub g1: G1Form,
    /// The near-mirror rule: at a surface with no diffuse lobe (Kd = 0)
    /// and `alpha ≥` this, no light is sampled (the lobe almost never
    /// points at a sampled light point) and an emitter its BRDF ray hits
    /// gets weight 1. Delta lights are still sampled. 0 = off (always
    /// sample). Unbiased either way: it trades shadow rays for variance.
    #[serde(default)]
    pub near_mirror_alpha: f32,
}

pub const DEFAULT_MAX_DEPTH: u32 = 65;
pub const DEFAULT_RR_DEPTH: u32 = 5;

impl Default for TraceSettings {
    fn default() -> Self {
        Self {
            mis: MisMode::Power,
            max_depth: DEFAULT_MAX_DEPTH,
            rr_depth: DEFAULT_RR_DEPTH,
            seed: 0,
            clamp: 0.0,
            g1: G1Form::Fit,
            near_mirror_alpha: 0.0,
        }
    }
}

/// Distance by which secondary rays leave a surface, relative to the
/// magnitude of the point's coordinates (floating-point spacing there).
pub const RAY_EPS: f32 = 1e-4;

fn offset(p: Vec3, n: Vec3) -> Vec3 {
    p + n * (RAY_EPS * p.abs().max_element().max(1.0))
}

/// Radiance along the primary ray of `pixel` (index `y·width + x`) in pass
/// `pass`, with `(u, v)` from the pixel's own random numbers.
pub fn trace_pixel(
    scene: &Scene,
    s: &TraceSettings,
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    pass: u32,
) -> Vec3 {
    let mut rng = SampleStream::new(s.seed, y * width + x, pass);
    let u = (x as f32 + rng.next_f32()) / width as f32;
    let v = (y as f32 + rng.next_f32()) / height as f32;
    let ray = scene.camera.ray(u, v, width as f32 / height as f32);
    trace(scene, s, ray, &mut rng)
}

/// The firefly clamp: `c · min(1, clamp / max(c))`, off for `clamp ≤ 0`.
pub fn clamp_sample(c: Vec3, clamp: f32) -> Vec3 {
    let m = c.max_element();
    if clamp > 0.0 && m > clamp {
        c * (clamp / m)
    } else {
        c
    }
}

/// The near-mirror rule ([`TraceSettings::near_mirror_alpha`]): whether
/// light sampling is skipped at a surface of material `mat`.
pub fn skips_light_sampling(s: &TraceSettings, mat: &Material) -> bool {
    s.near_mirror_alpha > 0.0
        && mat
            .model
            .as_cook_torrance()
            .is_some_and(|ct| ct.kd == Vec3::ZERO && ct.alpha >= s.near_mirror_alpha)
}

/// Radiance arriving along −`ray.dir` at its origin.
pub fn trace(scene: &Scene, s: &TraceSettings, mut ray: Ray, rng: &mut SampleStream) -> Vec3 {
    let mut radiance = Vec3::ZERO;
    let mut throughput = Vec3::ONE;
    // The previous vertex, its BRDF pdf and whether it sampled lights, for
    // weighting emitters hit by BRDF sampling; `None` for the camera ray
    // (a delta: weight 1).
    let mut prev: Option<(Vec3, f32, bool)> = None;
    let light_sampling = s.mis != MisMode::None;
    // A delta light is reached by light sampling only, so with MIS off
    // (BRDF sampling) its samples are still taken, with weight 1.
    let delta_sampling = light_sampling || scene.lights.has_deltas();
    // Emission seen directly is kept out of the firefly clamp.
    let mut direct = Vec3::ZERO;
    for depth in 1..=s.max_depth {
        let Some(hit) = scene.intersect(&ray, 0.0, f32::INFINITY) else {
            // The ray leaves the scene: the environment's radiance, weighed
            // against the light sampler's pdf of the same direction.
            if let Some(le) = scene
                .lights
                .environment_radiance(&scene.surfaces(), ray.dir)
            {
                let w = match prev {
                    Some((p_prev, pdf_brdf_prev, true)) => {
                        let p_light = scene.lights.pdf(
                            &scene.surfaces(),
                            scene.lights.environment,
                            p_prev,
                            ray.dir,
                            Vec3::ZERO,
                        );
                        mis_weight(s.mis, pdf_brdf_prev, p_light)
                    }
                    _ => 1.0,
                };
                if depth == 1 {
                    direct = le;
                } else {
                    radiance += throughput * le * w;
                }
            }
            break;
        };
        let sp = scene.surface(&ray, &hit);
        let wo = -ray.dir;
        let front = wo.dot(sp.ng) > 0.0;
        let mat = &scene.shading_material(&hit, sp.material).with_g1(s.g1);

        // An emitter's radiance, MIS-weighted against light sampling; a
        // textured emitter whose mean emission is 0 (no light) can still
        // emit at a texel, reached by BRDF sampling alone (weight 1).
        if mat.emission != Vec3::ZERO && (front || sp.double_sided) {
            let w = match prev {
                Some((p_prev, pdf_brdf_prev, true)) if sp.light != NO_LIGHT => {
                    let p_light =
                        scene
                            .lights
                            .pdf(&scene.surfaces(), sp.light, p_prev, sp.p, sp.ng);
                    mis_weight(s.mis, pdf_brdf_prev, p_light)
                }
                _ => 1.0,
            };
            if depth == 1 {
                direct = mat.emission;
            } else {
                radiance += throughput * mat.emission * w;
            }
        }
        if depth == s.max_depth {
            break;
        }
        let base = DIMS_CAMERA + (depth - 1) * DIMS_PER_BOUNCE;
        let (ng, ns) = if front {
            (sp.ng, sp.ns)
        } else {
            (-sp.ng, -sp.ns)
        };
        let p = offset(sp.p, ng);
        let sample_lights_here = light_sampling && !skips_light_sampling(s, mat);

        if delta_sampling {
            let u =
                [rng.at(base), rng.at(base + 1), rng.at(base + 2)].map(crate::rng::u32_to_unit_f32);
            if let Some(ls) = scene.lights.sample(&scene.surfaces(), p, u)
                && (sample_lights_here || ls.delta)
                && ls.radiance != Vec3::ZERO
                && ls.wi.dot(ng) > 0.0
            {
                let (f, pdf_brdf) = eval_pdf(ns, ls.wi, wo, mat);
                if f != Vec3::ZERO {
                    let shadow = Ray {
                        origin: p,
                        dir: ls.wi,
                    };
                    if !scene.occluded(&shadow, 0.0, ls.dist * (1.0 - 1e-4)) {
                        let w = if ls.delta {
                            1.0
                        } else {
                            mis_weight(s.mis, ls.pdf, pdf_brdf)
                        };
                        radiance += throughput * f * ls.radiance * (w / ls.pdf);
                    }
                }
            }
        }

        let u =
            [rng.at(base + 3), rng.at(base + 4), rng.at(base + 5)].map(crate::rng::u32_to_unit_f32);
        let Some(bs) = sample_brdf(ns, wo, mat, u) else {
            break;
        };
        if bs.l.dot(ng) <= 0.0 {
            break;
        }
        throughput *= bs.weight;
        if depth >= s.rr_depth {
            let q = throughput.max_element().min(0.95);
            if !(crate::rng::u32_to_unit_f32(rng.at(base + 6)) < q) {
                break;
            }
            throughput /= q;
        }
        prev = Some((p, bs.pdf, sample_lights_here));
        ray = Ray {
            origin: p,
            dir: bs.l,
        };
    }
    direct + clamp_sample(radiance, s.clamp)
}
