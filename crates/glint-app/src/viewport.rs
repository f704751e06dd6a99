//! The viewport: the render at the camera's aspect, the A/B split with its
//! divider, and picking a material by clicking the image.

use eframe::egui;

/// Draws `a` (and `b` right of the divider at `split`, a fraction of the
/// width) fitted into the space left, at `aspect`. Returns the clicked
/// point in image coordinates ([0, 1]², y down), if the image was clicked.
pub fn show(
    ui: &mut egui::Ui,
    a: Option<egui::TextureId>,
    b: Option<egui::TextureId>,
    split: f32,
    aspect: f32,
) -> Option<(f32, f32)> {
    let avail = ui.available_size();
    let size = if avail.x / avail.y > aspect {
        egui::vec2(avail.y * aspect, avail.y)
    } else {
        egui::vec2(avail.x, avail.x / aspect)
    };
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click());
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
    let pos = response
        .interact_pointer_pos()
        .filter(|_| response.clicked())?;
    Some((
        (pos.x - rect.left()) / rect.width(),
        (pos.y - rect.top()) / rect.height(),
    ))
}
