//! Line charts of run results as PNG files (plotters, egui's bundled font): the figures and the
//! sweep plots.

use crate::Real;
use plotters::prelude::*;
use std::path::Path;

/// One line (or set of marked points) of a chart.
pub struct Curve {
    pub label: String,
    pub points: Vec<(Real, Real)>,
    pub style: Style,
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    Solid,
    Dashed,
    /// Marked points without a line (reference values).
    Markers,
    /// A line through marked points (results at a few parameter values).
    Marked,
}

impl Curve {
    pub fn solid(label: impl Into<String>, points: Vec<(Real, Real)>) -> Self {
        Self { label: label.into(), points, style: Style::Solid }
    }
    pub fn dashed(label: impl Into<String>, points: Vec<(Real, Real)>) -> Self {
        Self { label: label.into(), points, style: Style::Dashed }
    }
    pub fn marked(label: impl Into<String>, points: Vec<(Real, Real)>) -> Self {
        Self { label: label.into(), points, style: Style::Marked }
    }
    pub fn markers(label: impl Into<String>, points: Vec<(Real, Real)>) -> Self {
        Self { label: label.into(), points, style: Style::Markers }
    }
}

const CHART: (u32, u32) = (900, 560);

fn register_font() {
    // egui's bundled font, so plots need no system fonts.
    let _ =
        plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
}

/// A line chart with axes, units and a legend, saved as PNG.
pub fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Curve],
) -> anyhow::Result<()> {
    register_font();
    let (w, h) = CHART;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let all = series.iter().flat_map(|s| s.points.iter());
        let (x0, x1, y0, y1) = all
            .fold((Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY), |a, p| {
                (a.0.min(p.0), a.1.max(p.0), a.2.min(p.1), a.3.max(p.1))
            });
        let (x0, x1) = if x1 > x0 { (x0, x1) } else { (0.0, 1.0) };
        // Room for a marker at either end of the range.
        let marked = series.iter().any(|s| matches!(s.style, Style::Marked | Style::Markers));
        let (x0, x1) = if marked { (x0 - 0.04 * (x1 - x0), x1 + 0.04 * (x1 - x0)) } else { (x0, x1) };
        let pad = if y1 > y0 { 0.05 * (y1 - y0) } else { 1.0 };
        let (y0, y1) = if y1 > y0 { (y0 - pad, y1 + pad) } else { (y0 - 1.0, y0 + 1.0) };
        // Headroom for the legend in the upper right (14 px and 20 px an entry of a plot area about
        // 440 px high), so that it does not cover the largest values.
        let legend = ((14.0 + 20.0 * series.len() as Real) / 440.0).min(0.6);
        let y1 = y1 + (y1 - y0) * legend / (1.0 - legend);
        let draw = |e: DrawingAreaErrorKind<_>| anyhow::anyhow!("plot {}: {e:?}", path.display());
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(74)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 15))
            .draw()
            .map_err(draw)?;
        for (k, s) in series.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            let style = colour.stroke_width(2);
            let drawn = match s.style {
                Style::Dashed => {
                    chart.draw_series(DashedLineSeries::new(s.points.iter().copied(), 8, 5, style))
                }
                Style::Solid => chart.draw_series(LineSeries::new(s.points.iter().copied(), style)),
                Style::Marked => {
                    chart.draw_series(LineSeries::new(s.points.iter().copied(), style).point_size(5))
                }
                Style::Markers => {
                    chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 6, colour.filled())))
                }
            }
            .map_err(draw)?;
            drawn
                .label(s.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], colour.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(draw)?;
        root.present().map_err(draw)?;
    }
    let img = image::RgbImage::from_raw(w, h, buf).ok_or_else(|| anyhow::anyhow!("plot buffer size"))?;
    let mut png = std::io::Cursor::new(Vec::new());
    img.write_to(&mut png, image::ImageFormat::Png)?;
    crate::output::write_atomic(path, png.get_ref())
}
