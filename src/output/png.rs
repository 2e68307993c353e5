//! PNG files: a snapshot's frame, a run's numbered frames, and frames joined into an animation.

use super::write_atomic;
use crate::case::Case;
use crate::render::{FrameSettings, Snapshot, render};
use crate::sph::Solver;
use image::RgbaImage;
use std::path::{Path, PathBuf};

/// Writes `frames/frame_NNNNNN.png` into a run folder.
pub struct FrameWriter {
    dir: PathBuf,
    settings: FrameSettings,
    case: Case,
    written: usize,
}

impl FrameWriter {
    pub fn new(out: &Path, settings: FrameSettings, case: &Case) -> anyhow::Result<Self> {
        Self::resume(out, settings, case, 0)
    }

    /// A writer whose next frame is number `written` (a resumed run).
    pub fn resume(out: &Path, settings: FrameSettings, case: &Case, written: usize) -> anyhow::Result<Self> {
        let dir = out.join("frames");
        std::fs::create_dir_all(&dir)?;
        Ok(Self { dir, settings, case: case.clone(), written })
    }

    pub fn write(&mut self, solver: &Solver) -> anyhow::Result<()> {
        let img = render(&Snapshot::of(solver, &self.case), &self.settings);
        let path = self.dir.join(format!("frame_{:06}.png", self.written));
        save_png_atomic(&img, &path)?;
        self.written += 1;
        Ok(())
    }

    pub fn written(&self) -> usize {
        self.written
    }

    /// The frames written so far, in order.
    pub fn paths(&self) -> Vec<PathBuf> {
        (0..self.written).map(|i| self.dir.join(format!("frame_{i:06}.png"))).collect()
    }
}

/// Frames per second of the animations (`--animate`, the explorer's Record).
pub const ANIMATION_FPS: u16 = 15;

/// Joins PNG frames of one size into one looping animated PNG (APNG: full colour, played by every
/// browser and slide program), written through a temporary file and a rename. The `png` crate
/// (image-rs, already behind `image`) writes it; GIF's 256 colours would band the colour maps.
pub fn write_animation(frames: &[PathBuf], path: &Path) -> anyhow::Result<()> {
    use anyhow::Context;
    let Some(first) = frames.first() else { anyhow::bail!("no frames to animate into {}", path.display()) };
    let size = image::image_dimensions(first).with_context(|| format!("cannot read {}", first.display()))?;
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, size.0, size.1);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_animated(frames.len() as u32, 0)?;
    encoder.set_frame_delay(1, ANIMATION_FPS)?;
    let mut writer = encoder.write_header()?;
    for frame in frames {
        let img = image::open(frame).with_context(|| format!("cannot read {}", frame.display()))?.to_rgba8();
        anyhow::ensure!(
            img.dimensions() == size,
            "{}: {}x{} pixels, the animation's frames are {}x{}",
            frame.display(),
            img.width(),
            img.height(),
            size.0,
            size.1
        );
        writer.write_image_data(img.as_raw())?;
    }
    writer.finish()?;
    write_atomic(path, &bytes)
}

/// Saves a PNG through a temporary file and a rename, so no half-written frame is ever seen.
pub fn save_png_atomic(img: &RgbaImage, path: &Path) -> anyhow::Result<()> {
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)?;
    write_atomic(path, &bytes)
}
