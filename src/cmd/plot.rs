//! Log-log plots of error against time and samples (plotters → SVG), and
//! their PNG rendering (resvg, with the embedded DejaVu Sans font so that no
//! system font is needed).

use std::path::Path;

use anyhow::{Context, Result, anyhow};
use plotters::prelude::*;

const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// One line: a label and (x, y) points.
pub struct Series {
    pub label: String,
    pub points_time: Vec<(f64, f64)>,
    pub points_spp: Vec<(f64, f64)>,
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite() && *x > 0.0) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !lo.is_finite() {
        return (1e-3, 1.0);
    }
    (lo / 1.5, hi * 1.5)
}

/// Writes `stem.svg` and `stem.png`: relMSE vs seconds and vs spp.
pub fn error_plot(title: &str, series: &[Series], stem: &Path) -> Result<()> {
    let (w, h) = (1400u32, 560u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("plot: {e}"))?;
        let root = root
            .titled(title, ("sans-serif", 22))
            .map_err(|e| anyhow!("plot: {e}"))?;
        let panels = root.split_evenly((1, 2));
        let ys = range(
            series
                .iter()
                .flat_map(|s| s.points_time.iter().map(|p| p.1)),
        );
        for (k, panel) in panels.iter().enumerate() {
            let pts = |s: &Series| {
                if k == 0 {
                    s.points_time.clone()
                } else {
                    s.points_spp.clone()
                }
            };
            let xs = range(series.iter().flat_map(|s| pts(s).into_iter().map(|p| p.0)));
            let xlabel = if k == 0 {
                "render time (s)"
            } else {
                "samples per pixel"
            };
            let mut chart = ChartBuilder::on(panel)
                .margin(14)
                .x_label_area_size(44)
                .y_label_area_size(70)
                .build_cartesian_2d((xs.0..xs.1).log_scale(), (ys.0..ys.1).log_scale())
                .map_err(|e| anyhow!("plot: {e}"))?;
            chart
                .configure_mesh()
                .x_desc(xlabel)
                .y_desc("relMSE")
                .label_style(("sans-serif", 14))
                .y_label_formatter(&|y| format!("{y:.0e}"))
                .x_label_formatter(&|x| {
                    if *x >= 1.0 {
                        format!("{x:.0}")
                    } else {
                        format!("{x:.2}")
                    }
                })
                .draw()
                .map_err(|e| anyhow!("plot: {e}"))?;
            for (i, s) in series.iter().enumerate() {
                let color = Palette99::pick(i).to_rgba();
                let style = ShapeStyle {
                    color,
                    filled: true,
                    stroke_width: 2,
                };
                chart
                    .draw_series(LineSeries::new(pts(s), style))
                    .map_err(|e| anyhow!("plot: {e}"))?
                    .label(s.label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
                chart
                    .draw_series(pts(s).into_iter().map(|p| Circle::new(p, 3, style)))
                    .map_err(|e| anyhow!("plot: {e}"))?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 13))
                .position(SeriesLabelPosition::LowerLeft)
                .draw()
                .map_err(|e| anyhow!("plot: {e}"))?;
        }
        root.present().map_err(|e| anyhow!("plot: {e}"))?;
    }
    std::fs::write(stem.with_extension("svg"), &svg).context("writing the SVG plot")?;
    write_png(&svg, w, h, &stem.with_extension("png"))
}

fn write_png(svg: &str, w: u32, h: u32, path: &Path) -> Result<()> {
    use resvg::{tiny_skia, usvg};
    let mut opt = usvg::Options::default();
    opt.fontdb_mut().load_font_data(FONT.to_vec());
    opt.fontdb_mut().set_sans_serif_family("DejaVu Sans");
    opt.font_family = "DejaVu Sans".into();
    let tree = usvg::Tree::from_str(svg, &opt).map_err(|e| anyhow!("plot SVG: {e}"))?;
    let mut pixmap = tiny_skia::Pixmap::new(w, h).ok_or_else(|| anyhow!("plot size {w}×{h}"))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    let rgba: Vec<u8> = pixmap.data().to_vec();
    image::save_buffer(path, &rgba, w, h, image::ColorType::Rgba8)
        .with_context(|| format!("writing {}", path.display()))
}
