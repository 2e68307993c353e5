//! The run controls: end time and resolution.

use super::Explorer;
use crate::ui::worker::Command;

impl Explorer {
    /// The end time and the resolution.
    pub(super) fn run_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Run");
        let mut end = self.controls.end_time;
        let drag = egui::DragValue::new(&mut end).speed(0.001).range(1e-6..=1e6).suffix(" s");
        let response = ui.horizontal(|ui| {
            let label = ui.label("end time");
            ui.add(drag).labelled_by(label.id)
        });
        if response.inner.on_hover_text("A finished run goes on when its end time is raised").changed() {
            self.controls.end_time = end;
            self.send(Command::SetEndTime(end));
        }
        ui.heading("Resolution");
        let mut r0 = self.controls.spacing;
        let (lo, hi) = self.case.as_deref().map_or((0.005, 0.05), |c| c.flow().spacing_range());
        ui.add(egui::Slider::new(&mut r0, lo..=hi).logarithmic(true).text("r₀ [m]"));
        if ui.button("Apply resolution (restarts)").clicked() {
            self.send(Command::SetSpacing(r0));
        }
        self.controls.spacing = r0;
    }
}
