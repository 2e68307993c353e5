//! The rheology controls: the model, its parameters, the artificial stress, the wall slip, the
//! density diffusion, the derived values.

use super::Explorer;
use crate::case::{ArtificialStressForm, Constitutive, PairWeight};
use crate::ui::worker::Command;

impl Explorer {
    /// The model, its parameters, the artificial stress, the wall slip and the density diffusion; a
    /// change applies to the running simulation.
    pub(super) fn rheology_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Rheology");
        let mut m = self.controls.model.clone();
        egui::ComboBox::from_label("model").selected_text(m.model.constitutive.to_string()).show_ui(
            ui,
            |ui| {
                for v in Constitutive::ALL {
                    ui.selectable_value(&mut m.model.constitutive, v, v.to_string());
                }
            },
        );
        let scales = self.case.as_deref().map(|c| {
            let p = c.physics();
            format!(
                "U = {:.4} m/s, L = {:.4} m, ρ = {} kg/m³",
                p.velocity_scale,
                p.length_scale,
                c.fluid().density
            )
        });
        let scales = scales.unwrap_or_default();
        // Every model's parameters; one the chosen model does not read is greyed, with the reason.
        let unit = m.model.constitutive.unit();
        let unused = format!("not used by the {} model", m.model.constitutive);
        for key in Constitutive::all_keys() {
            let uses = unit.keys().iter().any(|k| k.name == key.name);
            let mut v = key.shown(&m.model);
            let (lo, hi) = key.slider.range;
            let slider =
                egui::Slider::new(&mut v, lo..=hi).logarithmic(key.slider.logarithmic).text(key.symbol);
            let hover = match key.name {
                "we" => format!("{}, with {scales}", key.doc),
                _ => key.doc.to_string(),
            };
            let why = if key.name == "beta" { ": the whole viscosity is the solvent's" } else { "" };
            let response = ui
                .add_enabled(uses, slider)
                .on_hover_text(hover)
                .on_disabled_hover_text(format!("{}: {unused}{why}", key.symbol));
            if response.changed() {
                m.model.set(key.name, Some(v));
            }
        }
        ui.add(egui::Slider::new(&mut m.model.re, 0.01..=100.0).logarithmic(true).text("Re"))
            .on_hover_text(format!("Reynolds number Re = ρUL/η, with {scales}"));
        ui.label("artificial stress");
        egui::ComboBox::from_label("form").selected_text(m.artificial_stress.form.to_string()).show_ui(
            ui,
            |ui| {
                for v in [
                    ArtificialStressForm::None,
                    ArtificialStressForm::Monaghan,
                    ArtificialStressForm::Principal,
                    ArtificialStressForm::Component,
                ] {
                    ui.selectable_value(&mut m.artificial_stress.form, v, v.to_string());
                }
            },
        );
        ui.add(egui::Slider::new(&mut m.artificial_stress.coefficient, 0.0..=1.0).text("coefficient"));
        egui::ComboBox::from_label("pairs")
            .selected_text(m.artificial_stress.pair_weight.to_string())
            .show_ui(ui, |ui| {
                for v in [PairWeight::Excess, PairWeight::Seed] {
                    ui.selectable_value(&mut m.artificial_stress.pair_weight, v, v.to_string());
                }
            })
            .response
            .on_hover_text(
                "excess: only pairs closer than r₀ are pushed apart. seed: every pair, min(f, 1)⁴",
            );
        // The slip length in units of the flow's length scale L (D for a drop).
        let length = self.case.as_deref().map_or(1.0, |c| c.physics().length_scale);
        let mut slip = m.slip_length / length;
        let response = ui.add(egui::Slider::new(&mut slip, 0.0..=0.2).text("wall slip ℓ/L"));
        if response.on_hover_text(format!(
            "Navier slip length ℓ = {:.3e} m: along a wall the fluid's velocity runs on to zero ℓ behind it \
             (0: no slip), with L = {length:.4} m",
            m.slip_length
        )).changed()
        {
            m.slip_length = slip * length;
        }
        ui.add(egui::Slider::new(&mut m.density_diffusion, 0.0..=0.2).text("density diffusion δ"))
            .on_hover_text(
                "Molteni–Colagrossi: Dρ/Dt gains δhc∇²ρ, which damps the particle-scale pressure noise \
                 (0: off; 0.1 is usual)",
            );
        if m != self.controls.model {
            self.controls.model = m.clone();
            self.send(Command::SetModel(m));
        }
        self.derived_ui(ui);
    }

    /// η_s, η_p, λ₁ and the dt limits the controls imply.
    pub(super) fn derived_ui(&mut self, ui: &mut egui::Ui) {
        let Some(case) = self.case.as_deref() else { return };
        match self.controls.model.apply_to(case) {
            Ok(c) => {
                let p = c.physics();
                let l = c.time_step_limits();
                ui.label(format!(
                    "η_s = {:.4} Pa·s   η_p = {:.4} Pa·s   λ₁ = {:.4} s",
                    p.eta_s, p.eta_p, p.lambda
                ));
                ui.label(format!(
                    "dt limits: acoustic {:.2e}, viscous {:.2e}, elastic {:.2e} s",
                    l.acoustic, l.viscous, l.elastic
                ));
            }
            Err(e) => {
                ui.colored_label(egui::Color32::LIGHT_RED, e.to_string());
            }
        }
    }
}
