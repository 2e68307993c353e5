//! The status bar: time, step, Δt, particles, speed, Mach number, the share of each stage; the UI's
//! own frame time on hover.

use super::Explorer;

impl Explorer {
    pub(super) fn status_ui(&mut self, ui: &mut egui::Ui) {
        let s = &self.status;
        let stages: Vec<String> = s.stages.iter().map(|(n, f)| format!("{n} {:.0}%", 100.0 * f)).collect();
        ui.horizontal_wrapped(|ui| {
            ui.label(format!(
                "t = {:.5} s   step {}   dt = {:.3e} s   {} particles   {:.0} steps/s   Ma = {:.3}{}",
                s.time,
                s.step,
                s.dt,
                s.particles,
                s.steps_per_s,
                s.mach,
                if s.diverged {
                    "   DIVERGED"
                } else if s.finished {
                    "   finished (raise the end time to go on)"
                } else if s.paused {
                    "   paused"
                } else {
                    ""
                }
            ))
            // The window's own drawing time, a measurement of this machine: on hover, so that a
            // picture of the window (the snapshot test) holds only the simulation's numbers.
            .on_hover_text(format!("egui-side time per UI frame: {:.1} ms (moving average)", self.ui_ms));
            ui.label(stages.join("  "));
        });
    }
}
