//! The path tracer: iterative, with an explicit shadow ray to one emitter
//! per bounce and multiple importance sampling between that light sample
//! and the BRDF sample (Veach 1997, ch. 9), with the weights the user picks.
//!
//! Everything that depends on the material comes from the lobe flags of
//! the hit's [`Bsdf`], as in pbrt-v4's
//! `PathIntegrator::Li`: whether light sampling can pay there (some lobe is
//! not specular), the side a ray leaves from (reflection above the
//! geometric surface, transmission below), whether the emitter a BRDF ray
//! hits gets an MIS weight (not after a specular lobe), and the product of
//! η² over the interfaces crossed, by which Russian roulette undoes the
//! `1/η²` radiance scale a crossing leaves in the throughput.
//!
//! Media: a path that refracts into a closed mesh (η ≠ 1, from its front)
//! is inside the material's volume until it refracts out (from its back),
//! and every segment inside is attenuated by Beer–Lambert, `e^{−σ·t}`
//! with σ the material's [`Bsdf::absorption`]. Media do not nest: leaving
//! any volume puts the path outside all of them. Shadow rays do not cross
//! interfaces (glass occludes them: caustics come from BSDF paths), so one
//! from a point inside a volume is attenuated by that volume alone.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::brdf::{Bsdf, BsdfContext, BsdfFlags, BsdfSample, G1Form, HitShading, beer_lambert};
use crate::light::luminance;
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
    /// Energy compensation of glTF's GGX lobes (Turquin 2019): the light
    /// single scattering loses between microfacets, returned. Off by
    /// default, as glTF's BRDF has none (docs/speed-vs-accuracy.md, "GGX's
    /// missing energy").
    #[serde(default)]
    pub ggx_compensation: bool,
}

impl TraceSettings {
    /// What every BSDF of this trace is told beside its parameters.
    pub fn bsdf_context(&self) -> BsdfContext {
        BsdfContext {
            g1: self.g1,
            near_mirror_alpha: self.near_mirror_alpha,
            ggx_compensation: self.ggx_compensation,
        }
    }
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
            ggx_compensation: false,
        }
    }
}

/// Distance by which secondary rays leave a surface, relative to the
/// magnitude of the point's coordinates (floating-point spacing there).
pub const RAY_EPS: f32 = 1e-4;

fn offset(p: Vec3, n: Vec3) -> Vec3 {
    p + n * (RAY_EPS * p.abs().max_element().max(1.0))
}

/// Where a ray in direction `dir` leaves the surface point `p` whose
/// geometric normal on the viewer's side is `ng`: offset to the side `dir`
/// goes to (pbrt-v4's `SpawnRay`), so reflected and transmitted rays both
/// start clear of the surface.
fn leave(p: Vec3, ng: Vec3, dir: Vec3) -> Vec3 {
    offset(p, if dir.dot(ng) > 0.0 { ng } else { -ng })
}

/// The point light sampling measures from, at a surface with lobes
/// `flags`: offset to the one side they scatter to, or the point itself
/// when they scatter to both. The BRDF sample's MIS pdf at the next
/// vertex is measured from the same point.
fn light_reference(p: Vec3, ng: Vec3, flags: BsdfFlags) -> Vec3 {
    match (flags.is_reflective(), flags.is_transmissive()) {
        (true, true) => p,
        (false, true) => offset(p, -ng),
        _ => offset(p, ng),
    }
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
    let (ray, mut rng) = pixel_ray(scene, s, x, y, width, height, pass);
    trace(scene, s, ray, &mut rng)
}

/// The primary ray of pixel `(x, y)` in pass `pass`, through a point of
/// the pixel from its own first two random numbers, and the pixel's
/// stream after them.
fn pixel_ray(
    scene: &Scene,
    s: &TraceSettings,
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    pass: u32,
) -> (Ray, SampleStream) {
    let mut rng = SampleStream::new(s.seed, y * width + x, pass);
    let u = (x as f32 + rng.next_f32()) / width as f32;
    let v = (y as f32 + rng.next_f32()) / height as f32;
    (scene.camera().ray(u, v, width as f32 / height as f32), rng)
}

/// [`trace_pixel`] with the path's [`Features`].
pub fn trace_pixel_with_features(
    scene: &Scene,
    s: &TraceSettings,
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    pass: u32,
) -> (Vec3, Features) {
    let (ray, mut rng) = pixel_ray(scene, s, x, y, width, height, pass);
    trace_with_features(scene, s, ray, &mut rng)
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

/// A surface vertex of a path: the hit point, its geometric and shading
/// normals on the viewer's side, the direction to the viewer, the point
/// light sampling measures from ([`light_reference`]) and the side the
/// viewer is on.
struct Vertex {
    p: Vec3,
    ng: Vec3,
    ns: Vec3,
    wo: Vec3,
    reference: Vec3,
    /// The viewer is on the surface's front.
    front: bool,
}

/// What an emitter hit by a BSDF ray needs of the vertex the ray left:
/// its light-sampling point, the BSDF pdf of the ray, and whether light
/// sampling there could have drawn it (MIS applies).
#[derive(Clone, Copy)]
struct PrevVertex {
    reference: Vec3,
    pdf: f32,
    mis: bool,
}

/// The MIS weight of emitter `light` reached at `p` (normal `n`) by a BSDF
/// ray from `prev`: against the light sampler's pdf of the same point, or 1
/// where light sampling could not have drawn it (the camera ray, a
/// specular lobe, MIS off, an emitter that is no light).
fn hit_emitter_weight(
    scene: &Scene,
    mis: MisMode,
    prev: Option<PrevVertex>,
    light: u32,
    p: Vec3,
    n: Vec3,
) -> f32 {
    match prev {
        Some(v) if v.mis && light != NO_LIGHT => {
            let p_light = scene
                .lights()
                .pdf(&scene.surfaces(), light, v.reference, p, n);
            mis_weight(mis, v.pdf, p_light)
        }
        _ => 1.0,
    }
}

/// The absorption σ of the medium a ray leaving a surface point enters:
/// `medium` (the one the path arrived through) on the viewer's side
/// (`towards_viewer`); across it, the material's volume where the path
/// arrived at its front, and outside all volumes where at its back.
fn medium_beyond(medium: Vec3, towards_viewer: bool, front: bool, bsdf: &Bsdf) -> Vec3 {
    if towards_viewer {
        medium
    } else if front {
        bsdf.absorption()
    } else {
        Vec3::ZERO
    }
}

/// The medium after the BSDF sample `bs`: a transmission that bends
/// (η ≠ 1) crosses into or out of the volume ([`medium_beyond`]); a
/// reflection or a thin wall's transmission stay where they were.
fn medium_after(medium: Vec3, bs: &BsdfSample, front: bool, bsdf: &Bsdf) -> Vec3 {
    let crosses = bs.flags.is_transmissive() && bs.eta != 1.0;
    medium_beyond(medium, !crosses, front, bsdf)
}

/// One light sample at `v` with its shadow ray (next-event estimation):
/// `throughput · f · Le · w / p_light · e^{−σ·d}`, weighted against the
/// BSDF's pdf unless the light is a delta, σ the medium the shadow ray
/// crosses ([`medium_beyond`]); `None` where it adds nothing. Non-delta
/// lights are sampled only where `sample_lights_here`.
#[allow(clippy::too_many_arguments)]
fn direct_light(
    scene: &Scene,
    mis: MisMode,
    bsdf: &Bsdf,
    v: &Vertex,
    throughput: Vec3,
    u: [f32; 3],
    sample_lights_here: bool,
    medium: Vec3,
) -> Option<Vec3> {
    let lobes = bsdf.flags();
    let ls = scene.lights().sample(&scene.surfaces(), v.reference, u)?;
    if !((sample_lights_here || ls.delta)
        && ls.radiance != Vec3::ZERO
        && lobes.scatters_to(ls.wi.dot(v.ng)))
    {
        return None;
    }
    let (f, pdf_brdf) = bsdf.eval_pdf(v.ns, ls.wi, v.wo);
    if f == Vec3::ZERO {
        return None;
    }
    let shadow = Ray {
        origin: leave(v.p, v.ng, ls.wi),
        dir: ls.wi,
    };
    if scene.occluded(&shadow, 0.0, ls.dist * (1.0 - 1e-4)) {
        return None;
    }
    let w = if ls.delta {
        1.0
    } else {
        mis_weight(mis, ls.pdf, pdf_brdf)
    };
    let sigma = medium_beyond(medium, ls.wi.dot(v.ng) > 0.0, v.front, bsdf);
    let absorbed = if sigma == Vec3::ZERO {
        Vec3::ONE
    } else {
        beer_lambert(sigma, ls.dist)
    };
    Some(throughput * f * ls.radiance * (w / ls.pdf) * absorbed)
}

/// Radiance arriving along −`ray.dir` at its origin.
pub fn trace(scene: &Scene, s: &TraceSettings, ray: Ray, rng: &mut SampleStream) -> Vec3 {
    trace_with_features(scene, s, ray, rng).0
}

/// What a denoiser is told of a path besides its radiance (Intel Open
/// Image Denoise's auxiliary `albedo` and `normal` images): at the first
/// vertex with a non-specular lobe, reached through any chain of delta
/// (mirror, smooth glass) vertices as OIDN's documentation asks, the
/// shading normal on the viewer's side and the BSDF sample's weight
/// `f·cos/pdf` times the chain's throughput. The weight's mean over
/// samples is the directional albedo ρ(ωo) (reflected and transmitted),
/// tinted by the chain, so the accumulated feature converges to the
/// albedo without a query of its own. A path that leaves the scene first
/// has the environment's radiance through the chain as its albedo and a
/// zero normal; one that ends on delta vertices has zeros. The
/// radiance's random numbers are untouched: `trace` is this function's
/// radiance.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Features {
    pub albedo: Vec3,
    pub normal: Vec3,
}

/// [`trace`] with the path's [`Features`].
pub fn trace_with_features(
    scene: &Scene,
    s: &TraceSettings,
    mut ray: Ray,
    rng: &mut SampleStream,
) -> (Vec3, Features) {
    let ctx = s.bsdf_context();
    let mut features: Option<Features> = None;
    let mut radiance = Vec3::ZERO;
    let mut throughput = Vec3::ONE;
    // The product of η² over the interfaces crossed (pbrt-v4's `etaScale`):
    // the radiance scale 1/η² it undoes is in the throughput, not in what
    // roulette should weigh.
    let mut eta_scale = 1.0f32;
    // The absorption σ of the volume the path is in (0 outside all).
    let mut medium = Vec3::ZERO;
    // `None` for the camera ray (a delta: weight 1).
    let mut prev: Option<PrevVertex> = None;
    let light_sampling = s.mis != MisMode::None;
    // A delta light is reached by light sampling only, so with MIS off
    // (BRDF sampling) its samples are still taken, with weight 1.
    let delta_sampling = light_sampling || scene.lights().has_deltas();
    // Emission seen directly is kept out of the firefly clamp.
    let mut direct = Vec3::ZERO;
    for depth in 1..=s.max_depth {
        let hit = if depth == 1 {
            scene.intersect_camera_ray(&ray)
        } else {
            scene.intersect(&ray, 0.0, f32::INFINITY)
        };
        if medium != Vec3::ZERO {
            throughput *= beer_lambert(medium, hit.map_or(f32::INFINITY, |h| h.t));
        }
        let Some(hit) = hit else {
            // The ray leaves the scene: the environment's radiance, weighed
            // against the light sampler's pdf of the same direction.
            if let Some(le) = scene
                .lights()
                .environment_radiance(&scene.surfaces(), ray.dir)
            {
                let env = scene.lights().environment;
                features.get_or_insert(Features {
                    albedo: throughput * le,
                    normal: Vec3::ZERO,
                });
                let w = hit_emitter_weight(scene, s.mis, prev, env, ray.dir, Vec3::ZERO);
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
        let mat = scene.shading_material(&hit, sp.material);
        // The normals on the viewer's side, the clear coat's with them.
        let (ng, ns, nc) = if front {
            (sp.ng, sp.ns, sp.nc)
        } else {
            (-sp.ng, -sp.ns, -sp.nc)
        };
        let bsdf = mat.bsdf(&ctx).at_hit(&HitShading {
            coat_normal: nc,
            front,
        });

        // An emitter's radiance, MIS-weighted against light sampling; a
        // textured emitter whose mean emission is 0 (no light) can still
        // emit at a texel, reached by BRDF sampling alone (weight 1).
        if mat.emission != Vec3::ZERO && (front || sp.double_sided) {
            let w = hit_emitter_weight(scene, s.mis, prev, sp.light, sp.p, sp.ng);
            if depth == 1 {
                direct = mat.emission;
            } else {
                radiance += throughput * mat.emission * w;
            }
        }
        let lobes = bsdf.flags();
        // Where the features are taken: a vertex the path ends at counts
        // 0 (no sample), with its normal.
        let features_here = features.is_none() && lobes.is_non_specular();
        if features_here {
            features = Some(Features {
                albedo: Vec3::ZERO,
                normal: ns,
            });
        }
        if depth == s.max_depth {
            break;
        }
        let base = DIMS_CAMERA + (depth - 1) * DIMS_PER_BOUNCE;
        let v = Vertex {
            p: sp.p,
            ng,
            ns,
            wo,
            reference: light_reference(sp.p, ng, lobes),
            front,
        };
        let sample_lights_here = light_sampling && lobes.is_non_specular();
        if delta_sampling {
            let u =
                [rng.at(base), rng.at(base + 1), rng.at(base + 2)].map(crate::rng::u32_to_unit_f32);
            if let Some(c) = direct_light(
                scene,
                s.mis,
                &bsdf,
                &v,
                throughput,
                u,
                sample_lights_here,
                medium,
            ) {
                radiance += c;
            }
        }

        let u =
            [rng.at(base + 3), rng.at(base + 4), rng.at(base + 5)].map(crate::rng::u32_to_unit_f32);
        let Some(bs) = bsdf.sample(ns, wo, u) else {
            break;
        };
        // A shading normal can turn a lobe's direction to the wrong side of
        // the geometric surface: such a path ends.
        if !bs.flags.scatters_to(bs.l.dot(ng)) {
            break;
        }
        if features_here && let Some(f) = features.as_mut() {
            f.albedo = throughput * bs.weight;
        }
        throughput *= bs.weight;
        if bs.flags.is_transmissive() {
            eta_scale *= bs.eta * bs.eta;
        }
        medium = medium_after(medium, &bs, front, &bsdf);
        if depth >= s.rr_depth {
            let q = (throughput * eta_scale).max_element().min(0.95);
            if !(crate::rng::u32_to_unit_f32(rng.at(base + 6)) < q) {
                break;
            }
            throughput /= q;
        }
        prev = Some(PrevVertex {
            reference: v.reference,
            pdf: bs.pdf,
            mis: sample_lights_here && !bs.flags.is_specular(),
        });
        ray = Ray {
            origin: leave(sp.p, ng, bs.l),
            dir: bs.l,
        };
    }
    (
        direct + clamp_sample(radiance, s.clamp),
        features.unwrap_or_default(),
    )
}

/// The pilot image: `PILOT_WIDTH × PILOT_HEIGHT` pixels, `PILOT_PASSES`
/// samples each.
const PILOT_WIDTH: u32 = 32;
const PILOT_HEIGHT: u32 = 24;
const PILOT_PASSES: u32 = 8;
/// The environment shares the pilot compares besides the power share.
pub const PILOT_SHARES: [f32; 8] = [0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9];

/// The sums `(Σ lum(L̂), Σ lum(L̂)²)` of each pixel's samples in a small
/// image (the pilot of [`crate::light::EnvironmentShare::Auto`]): the whole
/// path tracer at its default settings, with the scene's light
/// probabilities as they are, from the pilot's own seed, so that two light
/// tables are compared on the same random numbers. It depends on the
/// scene and its camera alone, on the CPU, so both backends then read the
/// same light probabilities ([`pilot_relative_moment`] scores it).
pub fn pilot_pixel_moments(scene: &Scene) -> Vec<(f64, f64)> {
    use rayon::prelude::*;
    let settings = TraceSettings {
        seed: 0x9110_7000,
        ..TraceSettings::default()
    };
    (0..PILOT_WIDTH * PILOT_HEIGHT)
        .into_par_iter()
        .map(|pixel| {
            let (x, y) = (pixel % PILOT_WIDTH, pixel / PILOT_WIDTH);
            (0..PILOT_PASSES).fold((0.0, 0.0), |(s, s2), pass| {
                let c = trace_pixel(scene, &settings, x, y, PILOT_WIDTH, PILOT_HEIGHT, pass);
                let v = f64::from(luminance(c));
                match v.is_finite() {
                    true => (s + v, s2 + v * v),
                    false => (s, s2),
                }
            })
        })
        .collect()
}

/// The pilot's score of each light table whose [`pilot_pixel_moments`]
/// are `runs`: its summed relative second moment `Σ_pixels E[L̂²] / (m² +
/// ε)`, with `m` each pixel's mean over every run (all of them render the
/// same mean) and `ε = 10⁻²` (the relMSE of `glint converge`). Relative,
/// because an image is judged by its noise against its brightness: an
/// absolute moment follows the brightest pixels (LightsPunctualLamp's
/// bulb chose a share 3.5× noisier in relMSE than another).
pub fn pilot_relative_moment(runs: &[Vec<(f64, f64)>]) -> Vec<f64> {
    let samples = f64::from(PILOT_PASSES) * runs.len() as f64;
    let pixels = runs.first().map_or(0, Vec::len);
    let mean: Vec<f64> = (0..pixels)
        .map(|p| runs.iter().map(|r| r[p].0).sum::<f64>() / samples)
        .collect();
    runs.iter()
        .map(|r| {
            r.iter()
                .zip(&mean)
                .map(|(&(_, s2), &m)| s2 / f64::from(PILOT_PASSES) / (m * m + 1e-2))
                .sum()
        })
        .collect()
}
