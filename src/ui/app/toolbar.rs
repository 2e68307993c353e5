//! The toolbar: pause, step, restart and the solver's speed, with the exports and the last message; the keyboard shortcuts.

use super::Explorer;
use crate::ui::worker::Command;

impl Explorer {
    pub(super) fn toolbar_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let pause = if self.paused { "Resume" } else { "Pause" };
            if ui.button(pause).on_hover_text("Space").clicked() {
                self.toggle_pause();
            }
            if ui.button("Step").on_hover_text("S: one step while paused").clicked() {
                self.send(Command::Step);
            }
            if ui.button("Restart").on_hover_text("R: from t = 0 with the parameters shown").clicked() {
                self.restart();
            }
            let mut speed = self.controls.steps_per_frame;
            if ui.add(egui::Slider::new(&mut speed, 1..=400).logarithmic(true).text("steps/frame")).changed()
            {
                self.controls.steps_per_frame = speed;
                self.send(Command::SetStepsPerFrame(speed));
            }
            ui.separator();
            self.export_ui(ui);
            if let Some((m, is_error)) = &self.message {
                let colour = if *is_error { egui::Color32::LIGHT_RED } else { egui::Color32::LIGHT_GREEN };
                ui.colored_label(colour, m);
            }
        });
    }

    /// Space: pause / resume, S: one step, R: restart — unless a text field has the keyboard.
    pub(super) fn shortcuts(&mut self, ui: &mut egui::Ui) {
        if ui.ctx().memory(|m| m.focused().is_some()) {
            return;
        }
        let (space, s, r) = ui.input(|i| {
            (i.key_pressed(egui::Key::Space), i.key_pressed(egui::Key::S), i.key_pressed(egui::Key::R))
        });
        if space {
            self.toggle_pause();
        }
        if s {
            self.send(Command::Step);
        }
        if r {
            self.restart();
        }
    }

    pub(super) fn toggle_pause(&mut self) {
        self.paused = !self.paused;
        self.send(if self.paused { Command::Pause } else { Command::Resume });
    }

    pub(super) fn restart(&mut self) {
        self.send(Command::SetModel(self.controls.model.clone()));
        self.send(Command::Restart);
    }
}
