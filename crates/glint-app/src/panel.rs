//! The panel: the material list, the selected material's widgets (built
//! from its model's parameter list), the MIS and split-view settings,
//! exposure, saving, the status line and the plots.

use std::path::PathBuf;

use eframe::egui;
use glint_core::brdf::{Param, ParamKind, ParamMut, Scale};
use glint_core::glam::Vec3;
use glint_core::mis::MisMode;
use glint_core::texture::{MaterialTextures, NO_TEXTURE, Slot};

use crate::{EXPOSURE_STOPS, Inspector, plots};

impl Inspector {
    pub(crate) fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading(format!("glint — {}", self.doc.name));
        ui.label("drop a .toml, .gltf or .glb here to open it");
        ui.horizontal(|ui| {
            if ui.button("frame scene (F)").clicked() {
                self.frame_scene();
            }
            ui.label("drag: orbit · right/shift-drag: pan · wheel: zoom");
        });
        self.environment_widgets(ui);
        ui.separator();
        ui.label("Materials (click one, or click the image)");
        egui::ScrollArea::vertical()
            .max_height(90.0)
            .show(ui, |ui| {
                for i in 0..self.doc.scene.materials().len() {
                    let name = self.doc.scene.material_names()[i].clone();
                    if ui.selectable_label(self.doc.selected == i, name).clicked() {
                        self.doc.selected = i;
                    }
                }
            });
        if !self.picked.is_empty() {
            ui.label(&self.picked);
        }
        let mut m = self.doc.material();
        let before = m;
        if let Some(mt) = self.doc.textures() {
            self.factor_widgets(ui, mt, m.emission);
            return self.settings_and_plots(ui);
        }
        for (p, v) in m.model.params().iter().zip(m.model.values_mut()) {
            param_widget(ui, p, v);
        }
        if m != before {
            self.set_material(m);
        }
        self.settings_and_plots(ui);
    }

    /// The environment's radiance (a colour and a strength up to 100), or
    /// its map's tint and rotation, when the scene has one.
    fn environment_widgets(&mut self, ui: &mut egui::Ui) {
        let Some(env) = self.doc.scene.environment() else {
            return;
        };
        let label = match self.doc.scene.environment_map() {
            Some(_) => "environment map tint",
            None => "environment",
        };
        let mut radiance = env.radiance;
        color_strength(ui, label, &mut radiance, 100.0);
        if radiance != env.radiance {
            self.set_environment_radiance(radiance);
        }
        if let Some(map) = &self.doc.scene.environment_map() {
            let mut deg = map.rotate_deg;
            let slider =
                egui::Slider::new(&mut deg, -180.0..=180.0).text("environment rotation (°)");
            if ui.add(slider).changed() {
                self.set_environment_rotation(deg);
            }
        }
    }

    /// A textured material's glTF factors, which multiply its texels: base
    /// colour, metallic, roughness, F0 (0.04 × the specular factors), the
    /// clear coat and the sheen, the transmission with its volume's
    /// thickness and attenuation, the normal scale and the emission; and a
    /// toggle that shows the factors alone.
    fn factor_widgets(&mut self, ui: &mut egui::Ui, mt: MaterialTextures, emission: Vec3) {
        ui.label("textured (glTF): these factors multiply its textures");
        let mut f = mt;
        let mut e = emission;
        colour_factor(ui, "base colour factor", &mut f.base_metallic);
        ui.add(egui::Slider::new(&mut f.base_metallic[3], 0.0..=1.0).text("metallic factor"));
        ui.add(
            egui::Slider::new(&mut f.specular_color_roughness[3], 0.0..=1.0)
                .text("roughness factor"),
        );
        ui.add(egui::Slider::new(&mut f.specular_factor, 0.0..=1.0).text("specular factor"));
        let mut tint = [
            f.specular_color_roughness[0],
            f.specular_color_roughness[1],
            f.specular_color_roughness[2],
        ];
        ui.horizontal(|ui| {
            ui.label("specular colour factor");
            for c in &mut tint {
                ui.add(egui::DragValue::new(c).range(0.0..=10.0).speed(0.01));
            }
        });
        f.specular_color_roughness[..3].copy_from_slice(&tint);
        ui.add(egui::Slider::new(&mut f.ior, 0.0..=3.0).text("ior (0: F0 = the specular colour)"));
        ui.add(egui::Slider::new(&mut f.clearcoat, 0.0..=1.0).text("clear coat factor"));
        ui.add(
            egui::Slider::new(&mut f.clearcoat_roughness, 0.0..=1.0).text("coat roughness factor"),
        );
        colour_factor(ui, "sheen colour factor", &mut f.sheen_color_roughness);
        ui.add(
            egui::Slider::new(&mut f.sheen_color_roughness[3], 0.0..=1.0)
                .text("sheen roughness factor"),
        );
        ui.add(egui::Slider::new(&mut f.transmission, 0.0..=1.0).text("transmission factor"));
        if f.transmission > 0.0 {
            ui.add(
                egui::Slider::new(&mut f.thickness, 0.0..=10.0)
                    .text("thickness factor (0: thin-walled)"),
            );
            colour_factor(ui, "attenuation colour", &mut f.attenuation);
            ui.add(
                egui::Slider::new(&mut f.attenuation[3], 1e-4..=1e4)
                    .logarithmic(true)
                    .text("attenuation distance"),
            );
        }
        let factors_only = self.doc.factors_alone();
        if mt.slot(Slot::Normal) != NO_TEXTURE || factors_only {
            ui.add(egui::Slider::new(&mut f.normal_scale, 0.0..=2.0).text("normal scale"));
        }
        if mt.slot(Slot::ClearcoatNormal) != NO_TEXTURE || factors_only {
            ui.add(
                egui::Slider::new(&mut f.clearcoat_normal_scale, 0.0..=2.0)
                    .text("coat normal scale"),
            );
        }
        color_strength(ui, "emission", &mut e, 100.0);
        if f != mt || e != emission {
            self.set_factors(f, e);
        }
        let mut alone = factors_only;
        ui.checkbox(&mut alone, "factors alone (textures off)");
        if alone != factors_only {
            self.set_factors_only(alone);
        }
    }

    fn settings_and_plots(&mut self, ui: &mut egui::Ui) {
        ui.separator();
        let mut mis = self.settings.mis;
        mis_combo(ui, "MIS", &mut mis);
        let mut depth = self.settings.max_depth;
        ui.add(egui::Slider::new(&mut depth, 1..=65).text("max depth"));
        if mis != self.settings.mis || depth != self.settings.max_depth {
            self.settings.mis = mis;
            self.settings.max_depth = depth;
            self.rebuild();
        }
        let mut split = self.b.is_some();
        ui.checkbox(&mut split, "A/B split view");
        if split {
            let mut mis_b = self.mis_b;
            mis_combo(ui, "right half MIS", &mut mis_b);
            if mis_b != self.mis_b || self.b.is_none() {
                self.mis_b = mis_b;
                self.set_view_b(true);
            }
            ui.add(egui::Slider::new(&mut self.split, 0.0..=1.0).text("divider"));
        } else if self.b.is_some() {
            self.set_view_b(false);
        }
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(&mut self.exposure, EXPOSURE_STOPS).text("exposure (stops)"));
            if ui
                .button("auto")
                .on_hover_text("the image's log-average luminance at middle grey 0.18")
                .clicked()
            {
                self.auto_exposure();
            }
        });
        egui::ComboBox::from_label("tone mapper")
            .selected_text(self.tonemap.name())
            .show_ui(ui, |ui| {
                for t in glint_core::tonemap::Tonemap::ALL {
                    ui.selectable_value(&mut self.tonemap, t, t.name());
                }
            });
        let mut denoise = self.denoiser.is_some();
        if ui
            .checkbox(&mut denoise, "denoise (Open Image Denoise)")
            .changed()
        {
            self.set_denoise(denoise);
        }
        if let Some(d) = &mut self.denoiser {
            ui.checkbox(&mut d.split, "raw | denoised split");
            let state = match (&d.error, d.shown_passes) {
                (Some(e), _) => format!("the denoise failed: {e}"),
                (None, Some(spp)) => {
                    format!("denoised at {spp} spp in {:.0} ms", d.last_seconds * 1e3)
                }
                (None, None) => "denoising after the first pass …".into(),
            };
            ui.label(state);
        }
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.paused, "pause");
            if ui.button("reset").clicked() {
                self.reset();
            }
        });
        ui.separator();
        ui.horizontal(|ui| {
            ui.text_edit_singleline(&mut self.doc.image_path);
            if ui.button("save image").clicked() {
                self.save_image();
            }
        });
        ui.horizontal(|ui| {
            ui.text_edit_singleline(&mut self.doc.scene_path);
            if ui.button("save scene").clicked() {
                let path = PathBuf::from(&self.doc.scene_path);
                self.message = match self.doc.save_tweaks(&path) {
                    Ok(()) => format!(
                        "saved {0}: `glint render {0}` renders this tweak",
                        path.display()
                    ),
                    Err(e) => format!("cannot save the scene: {e}"),
                };
            }
        });
        ui.separator();
        let on = match &self.a.tracer {
            crate::view::Tracer::Gpu(_) => self.ctx.adapter_name.clone(),
            crate::view::Tracer::Cpu { .. } => format!(
                "the CPU reference ({} threads; display on {})",
                std::thread::available_parallelism().map_or(1, |n| n.get()),
                self.ctx.adapter_name
            ),
        };
        ui.label(
            self.telemetry
                .status(self.a.tracer.passes(), self.size, &on),
        );
        if !self.message.is_empty() {
            ui.colored_label(egui::Color32::LIGHT_RED, &self.message);
        }
        ui.separator();
        ui.add(egui::Slider::new(&mut self.theta_in_deg, 0.0..=89.0).text("incidence θ (°)"));
        let m = self.doc.material();
        plots::lobe(ui, &m, self.theta_in_deg.to_radians());
        self.albedo.show(ui, &m);
        let mut curves = vec![(
            format!("A: {}", self.settings.mis.name()),
            self.a.noise.points.as_slice(),
        )];
        if let Some(b) = &self.b {
            curves.push((
                format!("B: {}", self.mis_b.name()),
                b.noise.points.as_slice(),
            ));
        }
        self.noise_plot_rect = plots::noise(ui, &curves);
    }
}

fn mis_combo(ui: &mut egui::Ui, label: &str, mis: &mut MisMode) {
    egui::ComboBox::from_label(label)
        .selected_text(mis.name())
        .show_ui(ui, |ui| {
            for mode in MisMode::ALL {
                ui.selectable_value(mis, mode, mode.name());
            }
        });
}

/// The widget of one model parameter, from its declaration: a slider over
/// its range (logarithmic where it spans decades) or a colour.
fn param_widget(ui: &mut egui::Ui, p: &Param, v: ParamMut<'_>) {
    match (p.kind, v) {
        (
            ParamKind::Scalar {
                min, max, scale, ..
            },
            ParamMut::Scalar(x),
        ) => {
            ui.add(
                egui::Slider::new(x, min..=max)
                    .logarithmic(scale == Scale::Log)
                    .text(p.label),
            )
            .on_hover_text(p.doc);
        }
        (_, ParamMut::Colour(c)) => color_strength(ui, p.label, c, 1.0),
        // A model's values follow its list's kinds (glint-core's
        // `defaults_come_from_the_parameter_list`).
        (ParamKind::Colour { .. }, ParamMut::Scalar(_)) => {}
    }
}

/// A colour as a hue (egui's colour button) times a strength in
/// [0, `max`] (logarithmic above 1).
fn color_strength(ui: &mut egui::Ui, label: &str, c: &mut Vec3, max: f32) {
    let strength = c.max_element();
    let mut rgb = if strength > 0.0 {
        (*c / strength).to_array()
    } else {
        [0.0; 3]
    };
    let mut s = strength;
    ui.horizontal(|ui| {
        ui.label(label);
        ui.color_edit_button_rgb(&mut rgb);
        ui.add(
            egui::Slider::new(&mut s, 0.0..=max)
                .logarithmic(max > 1.0)
                .text(format!("{label} strength")),
        );
    });
    let new = Vec3::from_array(rgb) * s;
    if (new - *c).abs().max_element() > 1e-7 {
        *c = new;
    }
}

/// A colour factor's picker on the first three channels of `rgba` (its
/// fourth is another factor: metalness, the sheen's roughness).
fn colour_factor(ui: &mut egui::Ui, label: &str, rgba: &mut [f32; 4]) {
    let mut rgb = [rgba[0], rgba[1], rgba[2]];
    ui.horizontal(|ui| {
        ui.label(label);
        ui.color_edit_button_rgb(&mut rgb);
    });
    rgba[..3].copy_from_slice(&rgb);
}
