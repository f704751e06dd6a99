//! The inspector's plots, all computed by glint-core: the lobe (f·cos in
//! the plane of incidence), the directional albedo against the view angle,
//! and the accumulation's own noise estimate against time.

use eframe::egui;
use egui_plot::{Legend, Line, Plot, PlotPoints};
use glint_core::brdf::{Material, directional_albedo_by_side, eval_scattering};
use glint_core::glam::Vec3;

/// f·|cos| in the plane of incidence for view angle `theta_in` (radians),
/// over the whole circle of directions: the reflected lobe above the
/// surface and, for a material that transmits, the transmitted lobe below
/// it (with its `1/η²` radiance scale, seen from outside). Polar curves (x
/// = r·sin θ, y = r·cos θ) normalised to their common peak, so that sharp
/// and broad lobes both show their shape and the two their proportion; the
/// peak is in the legend, and the surface is drawn as a line.
pub fn lobe(ui: &mut egui::Ui, m: &Material, theta_in: f32) {
    let v = Vec3::new(theta_in.sin(), 0.0, theta_in.cos());
    let curve = |from: f32| -> Vec<(f64, f64)> {
        (0..=720)
            .map(|i| {
                let a = from + std::f32::consts::PI * i as f32 / 720.0;
                let l = Vec3::new(a.sin(), 0.0, a.cos());
                let f = eval_scattering(Vec3::Z, l, v, m).element_sum() / 3.0;
                (f64::from(a), f64::from(f))
            })
            .collect()
    };
    let reflected = curve(-std::f32::consts::FRAC_PI_2);
    let transmitted = curve(std::f32::consts::FRAC_PI_2);
    let peak = reflected
        .iter()
        .chain(&transmitted)
        .map(|s| s.1)
        .fold(0.0, f64::max);
    let scale = if peak > 0.0 { 1.0 / peak } else { 0.0 };
    let polar = |samples: &[(f64, f64)]| -> Vec<[f64; 2]> {
        samples
            .iter()
            .map(|&(a, f)| [f * scale * a.sin(), f * scale * a.cos()])
            .collect()
    };
    let transmits = transmitted.iter().any(|s| s.1 > 0.0);
    let view = vec![[0.0, 0.0], [v.x.into(), v.z.into()]];
    Plot::new("lobe")
        .height(if transmits { 220.0 } else { 150.0 })
        .data_aspect(1.0)
        .include_x(-1.0)
        .include_x(1.0)
        .include_y(1.0)
        .include_y(if transmits { -1.0 } else { 0.0 })
        .legend(Legend::default())
        .show(ui, |p| {
            p.line(Line::new(
                format!("f·cos (peak {})", three_digits(peak)),
                PlotPoints::from(polar(&reflected)),
            ));
            if transmits {
                p.line(Line::new(
                    "transmitted",
                    PlotPoints::from(polar(&transmitted)),
                ));
                p.line(Line::new(
                    "surface",
                    PlotPoints::from(vec![[-1.0, 0.0], [1.0, 0.0]]),
                ));
            }
            p.line(Line::new("view", PlotPoints::from(view)));
        });
}

/// View angles of the albedo curve, in degrees.
const ALBEDO_ANGLES: [f32; 19] = [
    0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0, 65.0, 70.0, 75.0,
    80.0, 85.0, 89.0,
];

/// Samples per angle: 512 keep the standard error near 2–4% for diffuse
/// and glossy lobes and the whole curve near 2 ms, so that it can follow a
/// slider every frame (`glint brdf` gives converged albedos).
const ALBEDO_SAMPLES: u32 = 512;

/// The directional albedo of each lobe (channel mean) against the view
/// angle, cached for the material it was computed for.
#[derive(Default)]
pub struct AlbedoCurve {
    material: Option<Material>,
    diffuse: Vec<[f64; 2]>,
    specular: Vec<[f64; 2]>,
    total: Vec<[f64; 2]>,
    /// The transmitted flux's fraction (empty for an opaque material).
    transmitted: Vec<[f64; 2]>,
}

impl AlbedoCurve {
    pub fn show(&mut self, ui: &mut egui::Ui, m: &Material) {
        if self.material != Some(*m) {
            self.material = Some(*m);
            self.diffuse.clear();
            self.specular.clear();
            self.total.clear();
            self.transmitted.clear();
            for deg in ALBEDO_ANGLES {
                let a = directional_albedo_by_side(m, deg.to_radians(), ALBEDO_SAMPLES, 7);
                let d = f64::from(a.lobes.diffuse.element_sum() / 3.0);
                let s = f64::from(a.lobes.specular.element_sum() / 3.0);
                let x = f64::from(deg);
                self.diffuse.push([x, d]);
                self.specular.push([x, s]);
                self.total.push([x, d + s]);
                self.transmitted
                    .push([x, f64::from(a.transmitted.element_sum() / 3.0)]);
            }
            if self.transmitted.iter().all(|p| p[1] == 0.0) {
                self.transmitted.clear();
            }
        }
        Plot::new("albedo")
            .height(110.0)
            .legend(Legend::default())
            .x_axis_label("view angle θ (°)")
            .y_axis_label("albedo")
            .include_y(0.0)
            .include_y(1.0)
            .show(ui, |p| {
                p.line(Line::new("diffuse", PlotPoints::from(self.diffuse.clone())));
                p.line(Line::new(
                    "specular",
                    PlotPoints::from(self.specular.clone()),
                ));
                p.line(Line::new("total", PlotPoints::from(self.total.clone())));
                if !self.transmitted.is_empty() {
                    p.line(Line::new(
                        "transmitted (flux)",
                        PlotPoints::from(self.transmitted.clone()),
                    ));
                }
            });
    }
}

/// The accumulation's estimated relMSE against time since the last reset,
/// log-log, one curve per renderer (the two MIS modes of the split view).
/// Returns where the plot was drawn.
pub fn noise(ui: &mut egui::Ui, curves: &[(String, &[[f64; 2]])]) -> egui::Rect {
    Plot::new("noise")
        .height(110.0)
        .legend(Legend::default())
        .x_axis_label("log10 seconds since reset")
        .y_axis_label("log10 est. relMSE")
        .show(ui, |p| {
            for (name, pts) in curves {
                let logs: Vec<[f64; 2]> = pts
                    .iter()
                    .filter(|[t, e]| *t > 0.0 && *e > 0.0)
                    .map(|[t, e]| [t.log10(), e.log10()])
                    .collect();
                p.line(Line::new(name.as_str(), PlotPoints::from(logs)));
            }
        })
        .response
        .rect
}

/// `x` with three significant digits (0.0123, 1.23, 123, 1.23e4).
fn three_digits(x: f64) -> String {
    match x.abs() {
        0.0 => "0".into(),
        a if !(1e-3..1e4).contains(&a) => format!("{x:.2e}"),
        a => {
            let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
            format!("{x:.decimals$}")
        }
    }
}
