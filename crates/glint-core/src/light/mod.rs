//! The emitters and how the integrator samples them. Light *selection*
//! (here: an emitter chosen with probability proportional to its power) is
//! separate from light *sampling*, which each kind does in its own file:
//! [`triangle`] (a point uniform by area), [`sphere`] (a direction
//! uniform in the cone it subtends), [`environment`] (a direction
//! uniform over the sphere, for rays that leave the scene),
//! [`environment_map`] (a direction ∝ an image's luminance × sin θ) and
//! [`punctual`] (point, spot and directional lights: deltas, reached by
//! light sampling only). The kinds are a closed set,
//! [`LightKind`], matched exhaustively here and by `switch` in
//! `shaders/light.wgsl`, whose default contributes nothing. Every pdf is in
//! solid angle at the shading point; an area density becomes one in
//! [`pdf_area_to_solid_angle`] only. `docs/extending.md` says how a kind
//! is added.

pub mod environment;
pub mod environment_map;
pub mod punctual;
pub mod sphere;
pub mod studio;
pub mod triangle;

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use crate::brdf::Material;
use crate::geometry::{Geometry, NO_LIGHT, Sphere, UvStore};
use crate::texture::{MaterialTextures, Textures};
pub use environment_map::EnvironmentMap;
pub use punctual::PunctualLight;

/// What [`LightSet::build`] weighs the emitters by, beside the geometry.
#[derive(Clone, Copy)]
pub struct Emitters<'a> {
    /// Per triangle, its mean emitted radiance.
    pub triangle_emission: &'a [Vec3],
    pub materials: &'a [Material],
    pub environment: Option<EnvironmentLight>,
    pub environment_map: Option<&'a EnvironmentMap>,
    pub punctual_lights: &'a [PunctualLight],
    /// The scene's bounding radius, for the environment's and a
    /// directional light's power.
    pub radius: f32,
}

/// The probability with which light sampling chooses the environment when
/// the scene has other emitters too (they share the rest in proportion to
/// their power).
///
/// By power, the environment's `π·L·4πr²` counts the flux through the
/// whole bounding sphere, most of which a receiver inside the scene never
/// sees, and outweighs the local lights: on the Cornell variant opened to
/// a constant environment of 0.5 it took 92% of the light samples, and the
/// image was 1.8× noisier than Mitsuba 3's, which chooses uniformly between
/// its two emitters (docs/speed-vs-accuracy.md, "Choosing the
/// environment").
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum EnvironmentShare {
    /// Measured where the camera looks, at load: of the power share and a
    /// ladder of others, the one whose small pilot render is the least
    /// noisy ([`crate::integrator::pilot_relative_moment`]). A scene built
    /// without the loader keeps the power share until
    /// `Scene::measure_environment_share` runs.
    #[default]
    Auto,
    /// One half: pbrt-v4's `BVHLightSampler` rule for one infinite light
    /// (`n_inf / (n_inf + 1)`), and Mitsuba's uniform choice between two
    /// emitters.
    Half,
    /// By its power, like every other emitter.
    Power,
    /// This probability, in (0, 1).
    Fixed(f32),
}

/// Each light's probability in proportion to its weight, and the CDF the
/// sampler searches (its last entry exactly 1).
fn set_probabilities(lights: &mut [Light], weight: &[f64]) {
    let total: f64 = weight.iter().sum();
    let mut acc = 0.0f64;
    for (l, &w) in lights.iter_mut().zip(weight) {
        l.pmf = (w / total) as f32;
        acc += w / total;
        l.cdf = acc as f32;
    }
    if let Some(last) = lights.last_mut() {
        last.cdf = 1.0;
    }
}

/// What light sampling reads of a scene: its surfaces and their materials
/// (`Scene::surfaces`).
#[derive(Clone, Copy, Debug)]
pub struct Surfaces<'a> {
    pub triangles: &'a Geometry,
    pub spheres: &'a [Sphere],
    pub materials: &'a [Material],
    pub punctual: &'a [PunctualLight],
    /// The environment's radiance (a map's tint; 0 without an
    /// environment): [`EnvironmentLight::radiance`].
    pub environment: Vec3,
    pub environment_map: Option<&'a EnvironmentMap>,
    pub textures: &'a Textures,
    pub material_textures: &'a [MaterialTextures],
    pub triangle_uvs: &'a UvStore,
}

/// The kinds of emitter. The discriminant is [`Light::kind`] as stored and
/// uploaded (`LIGHT_*` in `shaders/common.wgsl`, checked by naga).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightKind {
    Triangle = 0,
    Sphere = 1,
    /// Index: none (0). Its radiance is the scene's [`EnvironmentLight`]
    /// (`Params::environment_radiance` on the GPU).
    Environment = 2,
    /// Index (for this and the next two): a [`PunctualLight`].
    Point = 3,
    Spot = 4,
    Directional = 5,
    /// Index: none (0). The [`EnvironmentLight`]'s radiance tints the map
    /// (`Scene::environment_map`): its strength.
    EnvironmentMap = 6,
}

impl LightKind {
    /// Every kind, in the order of the discriminants.
    pub const ALL: [LightKind; 7] = [
        LightKind::Triangle,
        LightKind::Sphere,
        LightKind::Environment,
        LightKind::Point,
        LightKind::Spot,
        LightKind::Directional,
        LightKind::EnvironmentMap,
    ];

    /// The kind stored as `k`, if there is one ([`LightKind::ALL`] is in
    /// the order of the discriminants).
    pub fn from_u32(k: u32) -> Option<Self> {
        Self::ALL.get(k as usize).copied()
    }

    /// The bits of the delta kinds, which only light sampling reaches.
    pub const DELTA_BITS: u32 =
        LightKind::Point.bit() | LightKind::Spot.bit() | LightKind::Directional.bit();

    /// This kind's bit in the GPU pipeline's specialisation mask
    /// (`LIGHT_KINDS` in `shaders/pathtrace_bindings.wgsl`).
    pub const fn bit(self) -> u32 {
        1 << self as u32
    }
}

/// One emitter: a triangle or sphere index, its selection probability and
/// the cumulative probability up to and including it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Light {
    pub kind: u32,
    pub index: u32,
    pub pmf: f32,
    pub cdf: f32,
}

impl Light {
    /// Its kind; `None` for a value no kind has (nothing glint builds).
    pub fn kind(&self) -> Option<LightKind> {
        LightKind::from_u32(self.kind)
    }
}

/// The scene's emitters with their power-proportional selection
/// probabilities: the light *selection* of the integrator.
#[derive(Clone, Debug)]
pub struct LightSet {
    pub lights: Vec<Light>,
    /// The environment's index in `lights`, or [`NO_LIGHT`].
    pub environment: u32,
    /// Whether `lights` holds a delta kind (the integrator asks per path).
    deltas: bool,
}

impl Default for LightSet {
    fn default() -> Self {
        Self {
            lights: Vec::new(),
            environment: NO_LIGHT,
            deltas: false,
        }
    }
}

/// The scene's environment as a light record: its radiance (a constant
/// environment's, or the tint of `Scene::environment_map`: its strength)
/// and the radius of the scene's bounds when it was placed, which its
/// power `π·L·4πr²` assumes ([`environment::power`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvironmentLight {
    pub radiance: Vec3,
    pub radius: f32,
}

/// What lights a scene from infinitely far: a constant `radiance`, or an
/// image `map` tinted by it (its strength).
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    pub radiance: Vec3,
    pub map: Option<EnvironmentMap>,
}

impl Environment {
    pub fn constant(radiance: Vec3) -> Self {
        Self {
            radiance,
            map: None,
        }
    }
}

/// Luminance weights of linear sRGB (ITU-R BT.709).
pub fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// `p_ω = p_A · d² / |cos θ_light|`: the one place where an area density
/// becomes a solid-angle density. 0 when the light is seen edge-on.
pub fn pdf_area_to_solid_angle(pdf_area: f32, dist2: f32, cos_light: f32) -> f32 {
    let c = cos_light.abs();
    if c <= 0.0 { 0.0 } else { pdf_area * dist2 / c }
}

/// A point drawn on an emitter, as seen from the shading point.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// Unit direction from the shading point to the light point.
    pub wi: Vec3,
    pub dist: f32,
    /// Radiance arriving along −wi (0 from an emitter's back).
    pub radiance: Vec3,
    /// Solid-angle pdf, including the choice of this emitter.
    pub pdf: f32,
    /// A delta distribution (a point or a direction, which BRDF rays never
    /// hit): the integrator gives it no MIS weight, and `radiance` is the
    /// delta's weight (the illuminance it delivers normal to `wi`).
    pub delta: bool,
}

impl LightSet {
    /// The environment's radiance along `dir` ([`environment::radiance`],
    /// [`EnvironmentMap::lookup`] tinted by [`Surfaces::environment`]), or
    /// `None` for a scene without one.
    pub fn environment_radiance(&self, s: &Surfaces, dir: Vec3) -> Option<Vec3> {
        let l = self.lights.get(self.environment as usize)?;
        let e = s.environment;
        match (l.kind(), s.environment_map) {
            (Some(LightKind::EnvironmentMap), Some(map)) => Some(e * map.lookup(dir)),
            (Some(LightKind::Environment), _) => Some(environment::radiance(e, dir)),
            _ => None,
        }
    }

    /// Collects every emissive triangle (weighed by
    /// `emitters.triangle_emission`, each one's mean radiance) and sphere,
    /// writing each one's light index back into it, the environment and the
    /// punctual lights.
    pub fn build(
        triangles: &mut Geometry,
        own: usize,
        spheres: &mut [Sphere],
        emitters: &Emitters,
    ) -> Self {
        let Emitters {
            triangle_emission,
            materials,
            environment,
            environment_map,
            punctual_lights,
            radius,
        } = *emitters;
        let mut lights = Vec::new();
        let mut power = Vec::new();
        let mut add = |kind: LightKind, index: usize, p: f32| -> u32 {
            if !(p > 0.0) {
                return NO_LIGHT;
            }
            lights.push(Light {
                kind: kind as u32,
                index: index as u32,
                ..Default::default()
            });
            power.push(p);
            (lights.len() - 1) as u32
        };
        for (i, &e) in triangle_emission.iter().enumerate().take(own) {
            // A triangle that emits nothing has no power: its area (a
            // decode of its vertices) is not needed.
            let lum = luminance(e);
            let p = if lum > 0.0 {
                triangle::power(&triangles.triangle(i), lum)
            } else {
                0.0
            };
            triangles.faces[i].light = add(LightKind::Triangle, i, p);
        }
        for (i, s) in spheres.iter_mut().enumerate() {
            let e = materials[s.material as usize].emission;
            s.light = add(LightKind::Sphere, i, sphere::power(s, luminance(e)));
        }
        let environment = match (environment, environment_map) {
            (Some(env), None) => {
                let p = environment::power(luminance(env.radiance), env.radius);
                add(LightKind::Environment, 0, p)
            }
            (Some(env), Some(map)) => {
                let p = map.power(luminance(env.radiance), env.radius);
                add(LightKind::EnvironmentMap, 0, p)
            }
            (None, _) => NO_LIGHT,
        };
        for (i, l) in punctual_lights.iter().enumerate() {
            if let Some(kind) = l.kind() {
                let p = punctual::power(l, luminance(Vec3::from(l.intensity)), radius);
                add(kind, i, p);
            }
        }
        let weight: Vec<f64> = power.iter().map(|&p| f64::from(p)).collect();
        set_probabilities(&mut lights, &weight);
        let mut set = Self {
            lights,
            environment,
            deltas: false,
        };
        set.deltas = set.kinds_mask() & LightKind::DELTA_BITS != 0;
        set
    }

    /// The same emitters with the environment chosen with probability
    /// `share` and the others sharing the rest as they share theirs now
    /// ([`EnvironmentShare`]); unchanged without an environment or
    /// without other emitters.
    pub fn with_environment_share(&self, share: f64) -> LightSet {
        let mut set = self.clone();
        let env = self.environment as usize;
        let Some(e) = self.lights.get(env) else {
            return set;
        };
        let others = 1.0 - f64::from(e.pmf);
        if self.lights.len() < 2 || !(others > 0.0) {
            return set;
        }
        let weight: Vec<f64> = (0..self.lights.len())
            .map(|k| match k == env {
                true => share,
                false => f64::from(self.lights[k].pmf) / others * (1.0 - share),
            })
            .collect();
        set_probabilities(&mut set.lights, &weight);
        set
    }

    pub fn is_empty(&self) -> bool {
        self.lights.is_empty()
    }

    /// The emitter for uniform `u` (binary search of the CDF).
    pub fn choose(&self, u: f32) -> Option<&Light> {
        let i = self.lights.partition_point(|l| l.cdf <= u);
        self.lights.get(i.min(self.lights.len().saturating_sub(1)))
    }

    /// Samples a direction towards an emitter from `p`: `u[0]` selects
    /// the emitter, `u[1..]` sample it.
    pub fn sample(&self, s: &Surfaces, p: Vec3, u: [f32; 3]) -> Option<LightSample> {
        let light = self.choose(u[0])?;
        Self::sample_light(s, light, p, [u[1], u[2]])
    }

    /// Samples a direction towards the emitter `light` from `p` (its pdf
    /// includes `light.pmf`).
    pub fn sample_light(s: &Surfaces, light: &Light, p: Vec3, u: [f32; 2]) -> Option<LightSample> {
        let i = light.index as usize;
        match light.kind()? {
            LightKind::Triangle => triangle::sample(s, &s.triangles.triangle(i), light.pmf, p, u),
            LightKind::Sphere => {
                let sph = &s.spheres[i];
                let e = s.materials[sph.material as usize].emission;
                sphere::sample(sph, e, light.pmf, p, u)
            }
            LightKind::Environment => environment::sample(s.environment, light.pmf, u),
            LightKind::Point | LightKind::Spot => {
                punctual::sample_point(&s.punctual[i], light.pmf, p)
            }
            LightKind::Directional => punctual::sample_directional(&s.punctual[i], light.pmf),
            LightKind::EnvironmentMap => {
                environment_map::sample(s.environment_map?, s.environment, light.pmf, u)
            }
        }
    }

    /// Solid-angle pdf with which [`LightSet::sample`] would have produced
    /// the direction from `p` that hit emitter `light` at `y` (normal `ng`;
    /// for the environment, `y` is the direction the ray left along and
    /// `ng` plays no part).
    pub fn pdf(&self, s: &Surfaces, light: u32, p: Vec3, y: Vec3, ng: Vec3) -> f32 {
        let Some(l) = self.lights.get(light as usize) else {
            return 0.0;
        };
        let i = l.index as usize;
        match l.kind() {
            Some(LightKind::Triangle) => triangle::pdf(&s.triangles.triangle(i), l.pmf, p, y, ng),
            Some(LightKind::Sphere) => sphere::pdf(&s.spheres[i], l.pmf, p),
            Some(LightKind::Environment) => environment::pdf(l.pmf),
            Some(LightKind::Point | LightKind::Spot | LightKind::Directional) => punctual::pdf(),
            Some(LightKind::EnvironmentMap) => match s.environment_map {
                Some(map) => environment_map::pdf(map, l.pmf, y),
                None => 0.0,
            },
            None => 0.0,
        }
    }

    /// Whether some emitter is a delta (a punctual light).
    pub fn has_deltas(&self) -> bool {
        self.deltas
    }

    /// The [`LightKind::bit`]s of the kinds present.
    pub fn kinds_mask(&self) -> u32 {
        self.lights
            .iter()
            .filter_map(Light::kind)
            .fold(0, |m, k| m | k.bit())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::{Source, scene_from_toml};
    use crate::scene::Scene;

    /// `from_u32` reads a stored kind back, which holds only while `ALL`
    /// is in discriminant order; no other value is a kind.
    #[test]
    fn a_stored_kind_reads_back() {
        for kind in LightKind::ALL {
            assert_eq!(LightKind::from_u32(kind as u32), Some(kind));
        }
        assert_eq!(LightKind::from_u32(LightKind::ALL.len() as u32), None);
        assert_eq!(LightKind::from_u32(NO_LIGHT), None);
    }

    /// A floor lit by a unit quad of radiance (4, 2, 1), an off-axis
    /// sphere of radius 0.1 and radiance (20, 30, 10), an environment
    /// of radiance (0.2, 0.3, 0.1), a point light of (1, 2, 3) cd, a spot
    /// of (3, 1, 1) cd with cones 20° and 40°, and a directional light of
    /// (0.5, 0.4, 0.3) lux: every kind, unequal power, coloured.
    fn every_kind() -> Scene {
        let toml = r#"
            [camera]
            position = [0.0, 1.0, 4.0]
            look_at = [0.0, 0.0, 0.0]
            yfov_deg = 40.0
            [environment]
            radiance = [0.2, 0.3, 0.1]
            [materials.floor]
            kd = [0.5, 0.4, 0.3]
            [materials.quad]
            emission = [4.0, 2.0, 1.0]
            [materials.bulb]
            emission = [20.0, 30.0, 10.0]
            [[quads]]
            corner = [-2.0, 0.0, -2.0]
            u = [0.0, 0.0, 4.0]
            v = [4.0, 0.0, 0.0]
            material = "floor"
            [[quads]]
            corner = [-0.5, 2.0, -0.5]
            u = [1.0, 0.0, 0.0]
            v = [0.0, 0.0, 1.0]
            material = "quad"
            [[spheres]]
            center = [1.2, 1.0, 0.3]
            radius = 0.1
            material = "bulb"
            [[lights]]
            type = "point"
            position = [-1.0, 1.5, 0.5]
            intensity = 1.0
            color = [1.0, 2.0, 3.0]
            [[lights]]
            type = "spot"
            position = [0.5, 1.5, -0.5]
            direction = [0.0, -1.0, 0.0]
            intensity = 1.0
            color = [3.0, 1.0, 1.0]
            inner_cone_deg = 20.0
            outer_cone_deg = 40.0
            [[lights]]
            type = "directional"
            direction = [0.3, -1.0, 0.2]
            intensity = 1.0
            color = [0.5, 0.4, 0.3]
        "#;
        scene_from_toml(toml, "two-kinds", &Source::Builtin).expect("scene")
    }

    fn lum(c: [f32; 3]) -> f64 {
        0.2126 * f64::from(c[0]) + 0.7152 * f64::from(c[1]) + 0.0722 * f64::from(c[2])
    }

    /// `ALL` and `from_u32` list the same kinds, so a variant left out of
    /// either is caught here rather than silently giving no light.
    #[test]
    fn kinds_are_a_closed_set() {
        for k in LightKind::ALL {
            assert_eq!(LightKind::from_u32(k as u32), Some(k));
        }
        let stored: Vec<u32> = (0..64)
            .filter(|&k| LightKind::from_u32(k).is_some())
            .collect();
        assert_eq!(stored.len(), LightKind::ALL.len(), "kinds {stored:?}");
        assert_eq!(every_kind().lights().kinds_mask(), 0b111111);
    }

    /// Selection probabilities follow Φ = π·L·A, written out here (the
    /// quad's two triangles share its 1 m²; the sphere has 4π·0.1² m²; the
    /// environment Φ = π·L·4πr² with r = 3, half the diagonal of the
    /// scene's 4 × 2 × 4 bounding box), the point light's Φ = 4π·I, the
    /// spot's 2π·I·((1 − cos 20°) + (cos 20° − cos 40°)/3) and the
    /// directional light's E·πr², and
    /// the CDF the sampler searches accumulates exactly those pmfs: drawn on
    /// a fine grid of u, each emitter is chosen with its pmf.
    #[test]
    fn selection_is_proportional_to_power_and_cdf_matches_pmf() {
        let mut scene = every_kind();
        scene.set_environment_share(EnvironmentShare::Power);
        let lights = &scene.lights().lights;
        assert_eq!(
            lights.len(),
            7,
            "two quad triangles, the sphere, the environment, three punctual lights"
        );
        let pi = std::f64::consts::PI;
        let quad = pi * lum([4.0, 2.0, 1.0]) * 1.0;
        let bulb = pi * lum([20.0, 30.0, 10.0]) * 4.0 * pi * 0.01;
        let env = pi * lum([0.2, 0.3, 0.1]) * 4.0 * pi * 9.0;
        let point = 4.0 * pi * lum([1.0, 2.0, 3.0]);
        let (ci, co) = (20f64.to_radians().cos(), 40f64.to_radians().cos());
        let spot = 2.0 * pi * lum([3.0, 1.0, 1.0]) * ((1.0 - ci) + (ci - co) / 3.0);
        let directional = lum([0.5, 0.4, 0.3]) * pi * 9.0;
        let total = quad + bulb + env + point + spot + directional;
        let expected = [
            quad / 2.0 / total,
            quad / 2.0 / total,
            bulb / total,
            env / total,
            point / total,
            spot / total,
            directional / total,
        ];
        let mut acc = 0.0;
        for (l, e) in lights.iter().zip(expected) {
            assert!((f64::from(l.pmf) - e).abs() < 1e-6, "pmf {} ≠ {e}", l.pmf);
            acc += f64::from(l.pmf);
            assert!(
                (f64::from(l.cdf) - acc).abs() < 1e-6,
                "cdf {} ≠ Σ pmf {acc}",
                l.cdf
            );
        }
        let n = 1_000_000;
        let mut hits = [0u32; 7];
        for i in 0..n {
            let u = (i as f32 + 0.5) / n as f32;
            let chosen = scene.lights().choose(u).unwrap();
            let k = lights.iter().position(|l| l == chosen).unwrap();
            hits[k] += 1;
        }
        for (h, e) in hits.iter().zip(expected) {
            let f = f64::from(*h) / f64::from(n);
            // The grid resolves a pmf to 1/n; f32 cdfs to ~1e-7.
            assert!((f - e).abs() < 2e-6, "chosen {f} of the time, pmf {e}");
        }

        // A share of the environment: it gets that probability, the others
        // the rest in proportion to their power (the environment is
        // light 3); the CDF ends at 1.
        for (share, p) in [
            (EnvironmentShare::Fixed(0.3), 0.3),
            (EnvironmentShare::Half, 0.5),
        ] {
            scene.set_environment_share(share);
            let lights = &scene.lights().lights;
            let others = 1.0 - expected[3];
            for (k, (l, e)) in lights.iter().zip(expected).enumerate() {
                let want = if k == 3 { p } else { e / others * (1.0 - p) };
                assert!(
                    (f64::from(l.pmf) - want).abs() < 1e-6,
                    "{share:?}: light {k} pmf {} ≠ {want}",
                    l.pmf
                );
            }
            assert_eq!(lights.last().unwrap().cdf, 1.0);
            let sum: f64 = lights.iter().map(|l| f64::from(l.pmf)).sum();
            assert!((sum - 1.0).abs() < 1e-6, "{share:?}: Σ pmf {sum}");
        }
    }

    /// For every kind, the pdf the BRDF-hit MIS weight uses equals the one
    /// the light sample reported, at the sampled point (for an environment,
    /// along the sampled direction); a delta kind
    /// reports itself as one, with pdf = its pmf, and a BRDF ray's pdf of
    /// 0 (it is never hit).
    #[test]
    fn pdf_agrees_with_sample_for_every_kind() {
        let p = Vec3::new(0.3, 0.0, -0.2);
        let mut seen = [false; 7];
        let mut with_map = every_kind();
        let texels = (0..32).map(|k| [1.0 + k as f32, 2.0, 0.5]).collect();
        let map = EnvironmentMap::new(8, 4, texels, 20.0, "test".into());
        with_map
            .set_environment(Environment {
                radiance: Vec3::ONE,
                map: Some(map),
            })
            .unwrap();
        for (scene, i) in [every_kind(), with_map]
            .iter()
            .flat_map(|s| (0..4096u32).map(move |i| (s, i)))
        {
            let u = [
                (i as f32 + 0.5) / 4096.0,
                ((i * 37) % 64) as f32 / 64.0 + 0.007,
                ((i * 11) % 64) as f32 / 64.0 + 0.003,
            ];
            let Some(ls) = scene.lights().sample(&scene.surfaces(), p, u) else {
                continue;
            };
            let chosen = scene.lights().choose(u[0]).unwrap();
            let index = scene
                .lights()
                .lights
                .iter()
                .position(|l| l == chosen)
                .unwrap();
            let kind = chosen.kind().unwrap();
            seen[kind as usize] = true;
            let y = if ls.dist.is_finite() {
                p + ls.wi * ls.dist
            } else {
                ls.wi
            };
            let ng = match kind {
                LightKind::Triangle => scene
                    .triangles()
                    .triangle(chosen.index as usize)
                    .area_normal()
                    .normalize(),
                LightKind::Sphere => {
                    (y - Vec3::from(scene.spheres()[chosen.index as usize].center)).normalize()
                }
                LightKind::Environment | LightKind::EnvironmentMap => Vec3::ZERO,
                LightKind::Point | LightKind::Spot | LightKind::Directional => {
                    assert!(ls.delta, "{kind:?} is a delta");
                    assert_eq!(ls.pdf, chosen.pmf);
                    assert_eq!(
                        scene
                            .lights()
                            .pdf(&scene.surfaces(), index as u32, p, y, Vec3::Y),
                        0.0
                    );
                    continue;
                }
            };
            let pdf = scene
                .lights()
                .pdf(&scene.surfaces(), index as u32, p, y, ng);
            assert!(!ls.delta);
            assert!(
                (pdf - ls.pdf).abs() <= 1e-4 * ls.pdf,
                "{kind:?}: pdf {pdf} ≠ sampled {}",
                ls.pdf
            );
        }
        assert_eq!(seen, [true; 7], "every kind sampled");
    }

    /// A stored kind no [`LightKind`] has is never sampled as another kind.
    #[test]
    fn an_unknown_kind_contributes_nothing() {
        let mut scene = every_kind();
        let sphere = 2;
        scene.lights_mut().lights[sphere].kind = 7;
        let p = Vec3::new(0.3, 0.0, -0.2);
        let l = &scene.lights().lights;
        let u0 = 0.5 * (l[sphere - 1].cdf + l[sphere].cdf);
        assert!(
            scene
                .lights()
                .sample(&scene.surfaces(), p, [u0, 0.3, 0.6])
                .is_none()
        );
        assert_eq!(
            scene
                .lights()
                .pdf(&scene.surfaces(), sphere as u32, p, Vec3::Y, Vec3::Y),
            0.0
        );
        assert_eq!(
            scene.lights().kinds_mask(),
            0b111111 & !LightKind::Sphere.bit()
        );
    }
}
