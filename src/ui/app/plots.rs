//! The live plots of the current and earlier runs: the flow's declared plots.

use super::{Explorer, Series};
use crate::Real;
use egui_plot::{Legend, Line, Plot, VLine};

/// The legend's height in points: its frame, and one row an entry.
const LEGEND_PADDING: f32 = 14.0;
const LEGEND_ROW: f32 = 18.0;

impl Explorer {
    pub(super) fn plots_ui(&mut self, ui: &mut egui::Ui) {
        let Some(case) = self.case.clone() else { return };
        let plots = case.flow().plots();
        let runs: Vec<&Series> = self.previous.iter().chain(std::iter::once(&self.current)).collect();
        let height = (ui.available_height() / plots.len().max(1) as f32 - 20.0).max(80.0);
        let reset = std::mem::take(&mut self.reset_plots);
        let mut bounds = Vec::new();
        let mut legend_floors = Vec::new();
        let mut column = 0;
        for p in plots {
            ui.label(p.label);
            let first = column;
            let columns = first..first + p.lines.len() + usize::from(p.reference.is_some());
            let (lo, hi) = runs
                .iter()
                .flat_map(|s| columns.clone().flat_map(|k| s.column(k)))
                .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), [_, v]| (lo.min(v), hi.max(v)));
            // Headroom above the data for the legend, which sits over the top of the plot.
            let rows = runs.len() * p.lines.len() + usize::from(p.reference.is_some());
            let band = LEGEND_PADDING + LEGEND_ROW * rows as f32;
            let headroom = (hi - lo) * (band / (height - band).max(1.0)) as Real;
            let mut plot = Plot::new(p.id).height(height).legend(Legend::default()).x_axis_label("t [s]");
            if hi > lo {
                plot = plot.include_y(hi + headroom);
            }
            if reset {
                plot = plot.reset();
            }
            let shown = plot.show(ui, |plot_ui| {
                for s in &runs {
                    for (k, (suffix, _)) in p.lines.iter().enumerate() {
                        let name =
                            if suffix.is_empty() { s.label.clone() } else { format!("{} {suffix}", s.label) };
                        plot_ui.line(Line::new(name, s.points(first + k)));
                    }
                    for &t in &s.changes {
                        plot_ui.vline(VLine::new("parameter change", t));
                    }
                }
                if p.reference.is_some() {
                    let exact = self.current.points(first + p.lines.len());
                    plot_ui.line(Line::new("analytical", exact).style(egui_plot::LineStyle::dashed_dense()));
                }
            });
            column = columns.end;
            let b = shown.transform.bounds();
            bounds.push(([b.min()[0], b.max()[0]], [b.min()[1], b.max()[1]]));
            let legend_px = band / shown.response.rect.height();
            legend_floors.push(b.max()[1] - legend_px as Real * (b.max()[1] - b.min()[1]));
        }
        self.plot_bounds = bounds;
        self.legend_floors = legend_floors;
    }
}
