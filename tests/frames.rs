//! Screenshot-diff tests of the renderer: fixed states against references in `screenshots/`.
//! `UPDATE_SNAPSHOTS=1 cargo test --release` rewrites the references that differ (egui_kittest's
//! convention), except under CI, where it is ignored and a difference fails.
//! On failure the new image and a diff image are written next to the reference.

use image::{Rgba, RgbaImage};
use ptt_sph::case::Case;
use ptt_sph::render::{Field, FrameSettings, Range, Snapshot, render};
use ptt_sph::scenario;
use std::path::{Path, PathBuf};

/// A pixel differs when any channel differs by more than this (of 255).
const CHANNEL_THRESHOLD: u8 = 24;
/// At most this many differing pixels pass (anti-aliasing noise across platforms).
const MAX_DIFFERING: usize = 16;

fn state(file: &str, sets: &[&str], steps: u64) -> Snapshot {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let case = Case::load(Path::new(file), &sets).expect("valid case");
    let mut solver = scenario::build(&case);
    for _ in 0..steps {
        solver.advance().expect("stable");
    }
    Snapshot::of(&solver, &case)
}

fn settings(field: Field) -> FrameSettings {
    FrameSettings { width: 640, height: 400, field, range: Range::Auto }
}

/// Pixels whose largest channel difference exceeds the threshold, and a diff image (red where they differ).
fn differing(a: &RgbaImage, b: &RgbaImage) -> (usize, RgbaImage) {
    let mut diff = RgbaImage::from_pixel(a.width(), a.height(), Rgba([0, 0, 0, 255]));
    let mut n = 0;
    for (x, y, pa) in a.enumerate_pixels() {
        let pb = b.get_pixel(x, y);
        let d = (0..4).map(|k| pa.0[k].abs_diff(pb.0[k])).max().unwrap_or(0);
        if d > CHANNEL_THRESHOLD {
            n += 1;
            diff.put_pixel(x, y, Rgba([255, 0, 0, 255]));
        } else {
            let g = pa.0[0] / 4;
            diff.put_pixel(x, y, Rgba([g, g, g, 255]));
        }
    }
    (n, diff)
}

/// Compares `img` with `screenshots/<name>.png`; Err names the files written.
fn check(name: &str, img: &RgbaImage) -> Result<(), String> {
    let reference = PathBuf::from("screenshots").join(format!("{name}.png"));
    let update = std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| !v.is_empty() && v != "0");
    let old = image::open(&reference).ok().map(|i| i.to_rgba8());
    let ok = match &old {
        Some(o) if o.dimensions() == img.dimensions() => differing(o, img).0 <= MAX_DIFFERING,
        _ => false,
    };
    if ok {
        return Ok(());
    }
    // Under CI a reference is never rewritten: a stray UPDATE_SNAPSHOTS there would pass every check.
    if update && std::env::var_os("CI").is_none() {
        img.save(&reference).map_err(|e| e.to_string())?;
        eprintln!("{name}: reference rewritten ({})", reference.display());
        return Ok(());
    }
    let new = reference.with_extension("new.png");
    img.save(&new).map_err(|e| e.to_string())?;
    let mut msg = format!("{name}: differs from {}; new image: {}", reference.display(), new.display());
    if let Some(o) = old.filter(|o| o.dimensions() == img.dimensions()) {
        let (n, diff) = differing(&o, img);
        let d = reference.with_extension("diff.png");
        diff.save(&d).map_err(|e| e.to_string())?;
        msg += &format!("; {n} pixels differ (allowed {MAX_DIFFERING}); diff: {}", d.display());
    } else {
        msg += " (missing or of another size; UPDATE_SNAPSHOTS=1 writes it)";
    }
    Err(msg)
}

const DROP: &str = "cases/drop_ptt.toml";
const COARSE: &str = "discretisation.spacing=8e-4";

#[test]
fn drop_frames_match_their_references() {
    let mut failures = vec![];
    let at_rest = state(DROP, &[COARSE], 0);
    failures.extend(check("frame_drop_t0", &render(&at_rest, &settings(Field::Speed))).err());
    // 1 900 steps at dt = 1.43e-5 s: t = 0.0272 s, just after impact.
    let impact = state(DROP, &[COARSE], 1900);
    failures.extend(check("frame_drop_impact_p", &render(&impact, &settings(Field::Pressure))).err());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn channel_frame_matches_its_reference() {
    let s = state("cases/poiseuille_oldroyd_b.toml", &[], 1300); // t ≈ 0.47, the first overshoot
    let img = render(&s, &FrameSettings { width: 400, height: 640, field: Field::U, range: Range::Auto });
    check("frame_channel_overshoot_u", &img).unwrap();
}

#[test]
fn a_moved_particle_fails_the_comparison() {
    // One particle displaced by 3 r₀ must exceed the tolerance (it moves a disc of ~40 pixels).
    let s = state(DROP, &[COARSE], 0);
    let mut moved = s.clone();
    moved.x[0].x += 3.0 * moved.spacing;
    let (a, b) = (render(&s, &settings(Field::Speed)), render(&moved, &settings(Field::Speed)));
    let (n, _) = differing(&a, &b);
    assert!(n > MAX_DIFFERING, "moving a particle changed only {n} pixels");
    // And a changed field value shows too.
    let mut hot = s.clone();
    hot.v[10].x = 5.0;
    assert!(differing(&a, &render(&hot, &settings(Field::Speed))).0 > MAX_DIFFERING);
}

#[test]
fn frames_are_identical_for_one_and_two_threads() {
    let frame = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| render(&state(DROP, &[COARSE], 1900), &settings(Field::TauXx)).into_raw())
    };
    assert!(frame(1) == frame(2), "frames differ between 1 and 2 threads");
}

#[test]
fn output_view_zooms_the_frame_onto_its_box() {
    // The drop at rest, framed by the flow's box and by a box 1.25 times the drop's size around it:
    // the snapshot takes the box, and the drop is drawn 2.3 times larger across (the flow's box is
    // 5 D wide; 640x400 pixels), so it covers more than three times the pixels.
    let whole = state(DROP, &[COARSE], 0);
    let (lo, hi) = (
        whole.x.iter().fold(whole.x[0], |a, &b| a.min(b)),
        whole.x.iter().fold(whole.x[0], |a, &b| a.max(b)),
    );
    let (c, half) = ((lo + hi) * 0.5, (hi - lo) * 0.5 * 1.25);
    let view =
        format!("output.view=[{}, {}, {}, {}]", c.x - half.x, c.y - half.y, c.x + half.x, c.y + half.y);
    let zoomed = state(DROP, &[COARSE, &view], 0);
    assert!((zoomed.view.0 - (c - half)).length() < 1e-12 && (zoomed.view.1 - (c + half)).length() < 1e-12);
    // Coloured pixels (the particles; not the grey plate and text) left of the colour bar.
    let lit = |s: &Snapshot| {
        let img = render(s, &settings(Field::Speed));
        let plot = img.enumerate_pixels().filter(|(x, _, _)| *x < img.width() * 4 / 5);
        plot.filter(|(_, _, p)| p.0[..3].iter().max().unwrap() - p.0[..3].iter().min().unwrap() > 40).count()
    };
    let (a, b) = (lit(&whole), lit(&zoomed));
    assert!(b > 3 * a, "the drop covers {b} pixels zoomed against {a}");
}
