//! The particle view (the shared renderer, as a texture, with pan and zoom) and its controls.

use super::Explorer;
use crate::render::{self, Field, FrameSettings, Range, Snapshot};
use crate::sph::Real;
use glam::DVec2;

impl Explorer {
    /// What the picture shows: the field, its colour range, the view and the earlier runs.
    pub(super) fn view_controls_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("View");
        egui::ComboBox::from_label("colour by").selected_text(self.controls.field.label()).show_ui(
            ui,
            |ui| {
                for f in Field::ALL {
                    ui.selectable_value(&mut self.controls.field, f, f.label());
                }
            },
        );
        ui.checkbox(&mut self.controls.auto_range, "auto range");
        if !self.controls.auto_range {
            ui.add(egui::DragValue::new(&mut self.controls.range.0).speed(0.01).prefix("min "));
            ui.add(egui::DragValue::new(&mut self.controls.range.1).speed(0.01).prefix("max "));
        }
        if ui.button("Reset view").clicked() {
            self.view = None;
        }
        if ui.button("Clear earlier runs").clicked() {
            self.previous.clear();
        }
    }

    pub(super) fn frame_settings(&self, width: u32, height: u32) -> FrameSettings {
        FrameSettings {
            width,
            height,
            field: self.controls.field,
            range: if self.controls.auto_range {
                Range::Auto
            } else {
                Range::Fixed(self.controls.range.0, self.controls.range.1)
            },
        }
    }

    /// The snapshot as shown: with the user's pan/zoom.
    pub(super) fn shown_snapshot(&self) -> Option<Snapshot> {
        let s = self.snapshot.as_deref()?;
        let mut shown = s.clone();
        if let Some(v) = self.shown_view() {
            shown.view = v;
        }
        Some(shown)
    }

    pub(super) fn view_ui(&mut self, ui: &mut egui::Ui) {
        let size = ui.available_size();
        let ppp = ui.ctx().pixels_per_point();
        let px = [((size.x * ppp) as usize).max(64), ((size.y * ppp) as usize).max(64)];
        let Some(snapshot) = self.shown_snapshot() else {
            ui.label("waiting for the solver…");
            return;
        };
        let key = (
            snapshot.step,
            px,
            self.controls.field,
            self.controls.auto_range,
            self.controls.range,
            self.view,
        );
        if self.texture_key != Some(key) {
            let img = render::render(&snapshot, &self.frame_settings(px[0] as u32, px[1] as u32));
            let colour = egui::ColorImage::from_rgba_unmultiplied(px, img.as_raw());
            match &mut self.texture {
                Some(t) => t.set(colour, egui::TextureOptions::NEAREST),
                None => {
                    self.texture =
                        Some(ui.ctx().load_texture("particles", colour, egui::TextureOptions::NEAREST))
                }
            }
            self.texture_key = Some(key);
        }
        let Some(texture) = &self.texture else { return };
        let sized = egui::load::SizedTexture::new(texture.id(), size);
        let response = ui.add(egui::Image::new(sized).sense(egui::Sense::click_and_drag()));
        // Pan by dragging, zoom with the scroll wheel about the pointer.
        let (lo, hi) = self.view.unwrap_or(snapshot.view);
        let world_per_point = (hi - lo) / DVec2::new(size.x as Real, size.y as Real);
        let mut view = (lo, hi);
        let drag = response.drag_delta();
        if drag != egui::Vec2::ZERO {
            let d = DVec2::new(-drag.x as Real, drag.y as Real) * world_per_point.max_element();
            view = (lo + d, hi + d);
        }
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if response.hovered() && scroll != 0.0 {
            let factor = (-scroll as Real * 0.002).exp();
            let c = 0.5 * (lo + hi);
            view = (c + (lo - c) * factor, c + (hi - c) * factor);
        }
        if view != (lo, hi) {
            self.view = Some(view);
        }
    }
}
