//! The case controls: the shipped cases' buttons, the flow's switches, the built-in menu, a path.

use super::{Dialog, Explorer};
use crate::case::Case;
use crate::ui::worker::{Command, ModelChange};
use std::path::PathBuf;

impl Explorer {
    /// The case: the shipped cases' buttons, the flow's switches, the menu of built-in cases and a path to open.
    pub(super) fn case_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Case");
        // Each flow's shipped cases.
        ui.horizontal_wrapped(|ui| {
            for b in crate::flow::FLOWS.iter().flat_map(|f| f.buttons) {
                if ui.button(b.label).clicked() {
                    self.load(b.case, b.sets);
                }
            }
        });
        self.switches_ui(ui);
        ui.horizontal(|ui| {
            let mut chosen = None;
            egui::ComboBox::from_label("built-in case").selected_text("open…").show_ui(ui, |ui| {
                for c in crate::builtin::CASES {
                    if ui.selectable_label(false, c.name).on_hover_text(c.summary()).clicked() {
                        chosen = Some(c.name);
                    }
                }
            });
            if let Some(name) = chosen {
                self.load(name, &[]);
            }
        });
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut self.controls.case_path)
                    .hint_text("case file or built-in name")
                    .desired_width(180.0),
            );
            if ui.button("Open").on_hover_text("The path or built-in name typed here").clicked() {
                let spec = self.controls.case_path.trim().to_string();
                if spec.ends_with(".bin") {
                    self.view = None;
                    self.send(Command::LoadState(PathBuf::from(spec)));
                } else {
                    self.load(&spec, &[]);
                }
            }
            if ui.button("Browse…").on_hover_text("A case file (.toml) or a saved state (.bin)").clicked() {
                self.open_dialog(Dialog::OpenCase);
            }
        });
    }

    /// The flow's switches (a drop's Planar / Axisymmetric): the same case with another value of
    /// the key (restarts it).
    pub(super) fn switches_ui(&mut self, ui: &mut egui::Ui) {
        let Some(case) = self.case.clone() else { return };
        let table = case.flow().to_table();
        for switch in case.flow().switches() {
            let field = switch.key.rsplit('.').next().unwrap_or(switch.key);
            let now = table.get(field).and_then(|v| v.as_str()).unwrap_or_default().to_string();
            let mut chosen = now.clone();
            ui.horizontal(|ui| {
                ui.label(switch.label);
                for (value, text, tooltip) in switch.values {
                    ui.radio_value(&mut chosen, value.to_string(), *text).on_hover_text(*tooltip);
                }
            });
            if chosen != now {
                match case.with_overrides(&[format!("{}={chosen}", switch.key)]) {
                    Ok(changed) => {
                        self.view = None;
                        self.send(Command::LoadCase(Box::new(changed)));
                    }
                    Err(e) => self.message = Some((e.to_string(), true)),
                }
            }
        }
    }

    /// Opens a case file, or a built-in case by name.
    pub(super) fn load(&mut self, spec: &str, sets: &[&str]) {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        match Case::open(spec, &sets) {
            Ok(case) => {
                self.controls.model = ModelChange::of(&case);
                self.controls.spacing = case.discretisation().spacing;
                self.view = None;
                self.send(Command::LoadCase(Box::new(case)));
            }
            Err(e) => self.message = Some((e.to_string(), true)),
        }
    }
}
