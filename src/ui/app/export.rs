//! Exports: frames, the plotted series, the case, the state; recordings; the native file dialogs.

use super::{Dialog, Explorer, Recording};
use crate::render::{self, FrameSettings};
use crate::ui::worker::Command;
use std::path::PathBuf;

impl Explorer {
    /// The export buttons of the toolbar: the folder saves go to, and what can be saved.
    pub(super) fn export_ui(&mut self, ui: &mut egui::Ui) {
        let folder = format!("Saves go to {} (choose another)", self.out_dir.display());
        if ui.button("Folder…").on_hover_text(folder).clicked() {
            self.open_dialog(Dialog::OutputFolder);
        }
        if ui.button("Save frame").clicked() {
            self.save_frame();
        }
        if ui.button("Save CSV").clicked() {
            self.save_csv();
        }
        if ui.button("Save case").clicked() {
            self.save_case();
        }
        if ui
            .button("Save state")
            .on_hover_text("A checkpoint: Load state or --restart continues it")
            .clicked()
        {
            let path = self.out_dir.join("state.bin");
            if self.ensure_out().is_some() {
                self.send(Command::SaveState(path));
            }
        }
        if ui
            .button("Load state")
            .on_hover_text("Continue from the last saved state (or the .bin in the path field)")
            .clicked()
        {
            let typed = self.controls.case_path.trim();
            let path =
                if typed.ends_with(".bin") { PathBuf::from(typed) } else { self.out_dir.join("state.bin") };
            self.view = None;
            self.send(Command::LoadState(path));
        }
        let record = if self.recording.is_some() { "Stop recording" } else { "Record" };
        if ui.button(record).on_hover_text("The frames shown, as one animated PNG").clicked() {
            self.toggle_recording();
        }
    }

    pub(super) fn ensure_out(&mut self) -> Option<PathBuf> {
        match std::fs::create_dir_all(&self.out_dir) {
            Ok(()) => Some(self.out_dir.clone()),
            Err(e) => {
                self.message = Some((format!("cannot create {}: {e}", self.out_dir.display()), true));
                None
            }
        }
    }

    /// The current frame through the headless renderer at the headless default size.
    pub fn save_frame(&mut self) {
        let (Some(dir), Some(s)) = (self.ensure_out(), self.shown_snapshot()) else { return };
        let d = FrameSettings::default();
        let img = render::render(&s, &self.frame_settings(d.width, d.height));
        let path = dir.join(format!("frame_{:06}.png", s.step));
        self.message = Some(match crate::output::png::save_png_atomic(&img, &path) {
            Ok(()) => (format!("saved {}", path.display()), false),
            Err(e) => (format!("cannot save {}: {e}", path.display()), true),
        });
    }

    /// The plotted series of the current run: `t` and the plotted probe columns, named as in
    /// `probes.csv`.
    pub(super) fn save_csv(&mut self) {
        let (Some(dir), Some(case)) = (self.ensure_out(), self.case.clone()) else { return };
        let path = dir.join("probes.csv");
        let columns = crate::flow::plotted_columns(case.flow().plots());
        let mut text = format!("t,{}\n", columns.join(","));
        for s in &self.current.samples {
            let values = s.values.iter().map(|v| v.map_or(String::new(), |v| format!("{v:.9e}")));
            text += &format!("{:.9e},{}\n", s.t, values.collect::<Vec<_>>().join(","));
        }
        self.message = Some(match crate::output::write_atomic(&path, text.as_bytes()) {
            Ok(()) => (format!("saved {}", path.display()), false),
            Err(e) => (format!("{e:#}"), true),
        });
    }

    pub(super) fn save_case(&mut self) {
        let (Some(dir), Some(case)) = (self.ensure_out(), self.case.clone()) else { return };
        let path = dir.join(format!("{}_explorer.toml", case.name()));
        let written = case
            .to_toml()
            .map_err(|e| anyhow::anyhow!("cannot write the case as TOML: {e}"))
            .and_then(|text| crate::output::write_atomic(&path, text.as_bytes()));
        self.message = Some(match written {
            Ok(()) => (format!("saved {} (run it with --headless)", path.display()), false),
            Err(e) => (format!("{e:#}"), true),
        });
    }

    /// Opens a native file dialog on a thread of its own, so the window keeps drawing; the answer
    /// arrives in [`Self::dialog_answer`].
    pub(super) fn open_dialog(&mut self, purpose: Dialog) {
        if self.dialog.is_some() {
            return;
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let start = std::env::current_dir().unwrap_or_default();
        std::thread::spawn(move || {
            let dialog = rfd::FileDialog::new().set_directory(start);
            let answer = match purpose {
                Dialog::OpenCase => dialog
                    .add_filter("case or saved state", &["toml", "bin"])
                    .set_title("Open a case or a saved state")
                    .pick_file(),
                Dialog::OutputFolder => {
                    dialog.set_title("Folder for saved frames, CSV, cases and states").pick_folder()
                }
            };
            let _ = tx.send(answer);
        });
        self.dialog = Some((purpose, rx));
    }

    /// Acts on a file dialog's answer, once it has one (a cancelled dialog answers nothing).
    pub(super) fn dialog_answer(&mut self) {
        let Some((purpose, rx)) = &self.dialog else { return };
        let answer = match rx.try_recv() {
            Ok(answer) => answer,
            Err(std::sync::mpsc::TryRecvError::Empty) => return,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => None,
        };
        let purpose = *purpose;
        self.dialog = None;
        let Some(path) = answer else { return };
        match purpose {
            Dialog::OpenCase => {
                // The path field shows what was opened, for the next Open or a script.
                self.controls.case_path = path.display().to_string();
                if path.extension().is_some_and(|e| e == "bin") {
                    self.view = None;
                    self.send(Command::LoadState(path));
                } else {
                    self.load(&path.display().to_string(), &[]);
                }
            }
            Dialog::OutputFolder => {
                self.message = Some((format!("saves go to {}", path.display()), false));
                self.out_dir = path;
            }
        }
    }

    /// Starts a recording, or ends one and joins its frames into an animated PNG.
    pub fn toggle_recording(&mut self) {
        match self.recording.take() {
            None => {
                let Some(out) = self.ensure_out() else { return };
                let n = (0..).find(|n| !out.join(format!("recording_{n:03}")).exists()).unwrap_or(0);
                let dir = out.join(format!("recording_{n:03}"));
                match std::fs::create_dir_all(&dir) {
                    Ok(()) => {
                        self.message = Some((format!("recording into {}", dir.display()), false));
                        self.recording = Some(Recording { dir, frames: Vec::new(), last_step: None });
                        self.record_frame();
                    }
                    Err(e) => self.message = Some((format!("cannot create {}: {e}", dir.display()), true)),
                }
            }
            Some(r) => {
                let path = r.dir.with_extension("png");
                self.message = Some(match crate::output::png::write_animation(&r.frames, &path) {
                    Ok(()) => (format!("saved {} ({} frames)", path.display(), r.frames.len()), false),
                    Err(e) => (format!("{e:#}"), true),
                });
            }
        }
    }

    /// While recording: the snapshot shown, once per solver step, as the next PNG frame.
    pub(super) fn record_frame(&mut self) {
        let Some(step) = self.snapshot.as_ref().map(|s| s.step) else { return };
        if self.recording.as_ref().is_none_or(|r| r.last_step == Some(step)) {
            return;
        }
        let Some(shown) = self.shown_snapshot() else { return };
        let d = FrameSettings::default();
        let img = render::render(&shown, &self.frame_settings(d.width, d.height));
        let Some(r) = self.recording.as_mut() else { return };
        let path = r.dir.join(format!("frame_{:06}.png", r.frames.len()));
        match crate::output::png::save_png_atomic(&img, &path) {
            Ok(()) => {
                r.frames.push(path);
                r.last_step = Some(step);
            }
            Err(e) => {
                self.message =
                    Some((format!("recording stopped: cannot write {}: {e}", path.display()), true));
                self.recording = None;
            }
        }
    }

    /// Sets where exports go (tests use a scratch folder).
    pub fn set_out_dir(&mut self, dir: PathBuf) {
        self.out_dir = dir;
    }
}
