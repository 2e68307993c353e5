//! The live plots of the current and earlier runs: the flow's declared plots.

use super::{Explorer, Series};
use egui_plot::{Legend, Line, Plot, VLine};

impl Explorer {
    pub(super) fn plots_ui(&mut self, ui: &mut egui::Ui) {
        let Some(case) = self.case.clone() else { return };
        let plots = case.flow().plots();
        let runs: Vec<&Series> = self.previous.iter().chain(std::iter::once(&self.current)).collect();
        let height = (ui.available_height() / plots.len().max(1) as f32 - 20.0).max(80.0);
        let reset = std::mem::take(&mut self.reset_plots);
        let mut bounds = Vec::new();
        let mut column = 0;
        for p in plots {
            ui.label(p.label);
            let mut plot = Plot::new(p.id).height(height).legend(Legend::default()).x_axis_label("t [s]");
            if reset {
                plot = plot.reset();
            }
            let first = column;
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
            column += p.lines.len() + usize::from(p.reference.is_some());
            let b = shown.transform.bounds();
            bounds.push(([b.min()[0], b.max()[0]], [b.min()[1], b.max()[1]]));
        }
        self.plot_bounds = bounds;
    }
}
