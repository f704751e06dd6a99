//! The viewport: the render at the camera's aspect, the A/B split with its
//! divider, picking a material by clicking the image, and the camera
//! controls (drag to orbit, right-, middle- or shift-drag to pan, the
//! wheel to zoom).

use eframe::egui;

/// What the pointer did on the image this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ViewportInput {
    /// The clicked point in image coordinates ([0, 1]², y down).
    pub clicked: Option<(f32, f32)>,
    /// Orbit drag, in image heights (x right, y down).
    pub orbit: egui::Vec2,
    /// Pan drag, in image heights.
    pub pan: egui::Vec2,
    /// Wheel steps towards the scene (positive: zoom in).
    pub zoom: f32,
}

impl ViewportInput {
    pub fn moves_camera(&self) -> bool {
        self.orbit != egui::Vec2::ZERO || self.pan != egui::Vec2::ZERO || self.zoom != 0.0
    }
}

/// Draws `a` (and `b` right of the divider at `split`, a fraction of the
/// width) fitted into the space left, at `aspect`, and reads the pointer.
pub fn show(
    ui: &mut egui::Ui,
    a: Option<egui::TextureId>,
    b: Option<egui::TextureId>,
    split: f32,
    aspect: f32,
) -> ViewportInput {
    let avail = ui.available_size();
    let size = if avail.x / avail.y > aspect {
        egui::vec2(avail.y * aspect, avail.y)
    } else {
        egui::vec2(avail.x, avail.x / aspect)
    };
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
    if let Some(tid) = a {
        let full = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        match b {
            Some(bid) => {
                let x = rect.left() + rect.width() * split;
                let left = egui::Rect::from_min_max(rect.min, egui::pos2(x, rect.bottom()));
                let right = egui::Rect::from_min_max(egui::pos2(x, rect.top()), rect.max);
                let uv_l = egui::Rect::from_min_max(full.min, egui::pos2(split, 1.0));
                let uv_r = egui::Rect::from_min_max(egui::pos2(split, 0.0), full.max);
                ui.painter().image(tid, left, uv_l, egui::Color32::WHITE);
                ui.painter().image(bid, right, uv_r, egui::Color32::WHITE);
                ui.painter().vline(
                    x,
                    rect.y_range(),
                    egui::Stroke::new(2.0, egui::Color32::YELLOW),
                );
            }
            None => {
                ui.painter().image(tid, rect, full, egui::Color32::WHITE);
            }
        }
    }
    let mut input = ViewportInput::default();
    let height = rect.height().max(1.0);
    let drag = response.drag_delta() / height;
    let shift = ui.input(|i| i.modifiers.shift);
    if response.dragged_by(egui::PointerButton::Primary) && !shift {
        input.orbit = drag;
    } else if response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
        || response.dragged_by(egui::PointerButton::Primary)
    {
        input.pan = drag;
    }
    if response.hovered() {
        input.zoom = ui.input(|i| i.smooth_scroll_delta.y) / 50.0;
    }
    input.clicked = response
        .interact_pointer_pos()
        .filter(|_| response.clicked())
        .map(|pos| {
            (
                (pos.x - rect.left()) / rect.width(),
                (pos.y - rect.top()) / rect.height(),
            )
        });
    input
}
