//! Parameter sweeps and the seed paper's figures: every point is an ordinary headless run in a
//! folder of its own; plots are read back from those folders' CSV files.

use crate::case::{Case, CaseError};
use crate::headless::{self, RunError, RunOptions};
use crate::render::{FrameSettings, Snapshot};
use crate::sph::Real;
use anyhow::Context;
use plotters::prelude::*;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Progress of long work: one bar per run in flight and one for the whole, with the time left.
/// Drawn only on a terminal; log lines go to stderr either way.
#[derive(Clone)]
pub struct Progress {
    multi: indicatif::MultiProgress,
    overall: indicatif::ProgressBar,
    started: Instant,
}

/// Bar resolution: thousandths of a run.
const STEPS_PER_RUN: u64 = 1000;

impl Progress {
    /// Progress of `runs` runs of equal weight.
    pub fn new(runs: u64) -> Self {
        let multi = indicatif::MultiProgress::new();
        let overall = multi.add(indicatif::ProgressBar::new(runs * STEPS_PER_RUN));
        overall.set_style(
            indicatif::ProgressStyle::with_template(
                "{prefix:>14} {bar:40} {percent:>3}%  {elapsed} elapsed, ~{eta} left",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        overall.set_prefix("all runs");
        Self { multi, overall, started: Instant::now() }
    }

    /// A line above the bars (or on stderr where there are none), with the time since the start.
    pub fn log(&self, message: &str) {
        let line = format!("{message} ({:.0} s)", self.started.elapsed().as_secs_f64());
        if self.multi.is_hidden() {
            eprintln!("{line}");
        } else {
            let _ = self.multi.println(line);
        }
    }

    /// Runs `work` with a bar labelled `label`; `work` reports the fraction done in [0, 1].
    fn run<T>(&self, label: &str, work: impl FnOnce(&mut dyn FnMut(Real)) -> T) -> T {
        let bar = self.multi.insert_before(&self.overall, indicatif::ProgressBar::new(STEPS_PER_RUN));
        bar.set_style(
            indicatif::ProgressStyle::with_template("{prefix:>14} {bar:40} {percent:>3}%")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.set_prefix(label.to_string());
        let mut done = 0;
        let result = work(&mut |fraction: Real| {
            let now = ((fraction.clamp(0.0, 1.0) * STEPS_PER_RUN as Real) as u64).max(done);
            self.overall.inc(now - done);
            bar.set_position(now);
            done = now;
        });
        self.overall.inc(STEPS_PER_RUN - done);
        bar.finish_and_clear();
        result
    }

    pub fn finish(&self) {
        self.overall.finish_and_clear();
    }
}

/// A CSV file read back: header and rows of numbers.
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<Real>>,
}

impl Table {
    pub fn read(path: &Path) -> anyhow::Result<Table> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
        let mut lines = text.lines();
        let header: Vec<String> = lines.next().unwrap_or_default().split(',').map(str::to_string).collect();
        let rows =
            lines.map(|l| l.split(',').map(|v| v.parse::<Real>().unwrap_or(Real::NAN)).collect()).collect();
        Ok(Table { header, rows })
    }

    pub fn column(&self, name: &str) -> Option<Vec<Real>> {
        let k = self.header.iter().position(|h| h == name)?;
        Some(self.rows.iter().map(|r| r.get(k).copied().unwrap_or(Real::NAN)).collect())
    }

    /// The rows whose `column` equals `value` (to 1e-9).
    pub fn rows_where(&self, column: &str, value: Real) -> Table {
        let k = self.header.iter().position(|h| h == column);
        let rows =
            self.rows.iter().filter(|r| k.and_then(|k| r.get(k)).is_some_and(|v| (v - value).abs() < 1e-9));
        Table { header: self.header.clone(), rows: rows.cloned().collect() }
    }

    /// (x, y) pairs of two columns.
    pub fn xy(&self, x: &str, y: &str) -> Vec<(Real, Real)> {
        match (self.column(x), self.column(y)) {
            (Some(a), Some(b)) => {
                a.into_iter().zip(b).filter(|(a, b)| a.is_finite() && b.is_finite()).collect()
            }
            _ => vec![],
        }
    }
}

/// One finished point of a sweep.
pub struct Point {
    pub value: String,
    pub dir: PathBuf,
    pub case: Case,
}

/// The folder name of a point: `KEY=VALUE` with path separators replaced.
fn point_dir(out: &Path, key: &str, value: &str) -> PathBuf {
    out.join(format!("{key}={value}").replace(['/', '\\'], "_"))
}

/// Runs `case_file` once per value of `key`, in parallel, each into `out/KEY=VALUE/`, then writes
/// `out/sweep.csv` (the probe rows of every run, with the value in front) and `out/sweep.png`.
/// Every value is validated before anything runs.
pub fn sweep(
    case_spec: &str,
    overrides: &[String],
    key: &str,
    values: &[String],
    out: &Path,
    frames: bool,
    progress: &Progress,
) -> Result<Vec<Point>, SweepError> {
    let cases: Vec<Case> = values
        .iter()
        .map(|v| {
            let mut sets = overrides.to_vec();
            sets.push(format!("{key}={v}"));
            Case::open(case_spec, &sets)
        })
        .collect::<Result<_, _>>()
        .map_err(SweepError::Invalid)?;
    std::fs::create_dir_all(out).map_err(|e| SweepError::Output(format!("{}: {e}", out.display())))?;
    let results: Vec<Result<Point, SweepError>> = values
        .par_iter()
        .zip(&cases)
        .map(|(v, case)| run_point(case, point_dir(out, key, v), &format!("{key}={v}"), v, frames, progress))
        .collect();
    let points: Vec<Point> = results.into_iter().collect::<Result<_, _>>()?;
    combine(&points, key, out).map_err(|e| SweepError::Output(format!("{e:#}")))?;
    Ok(points)
}

/// One headless run into `dir` (replacing an earlier run there), its progress on a bar `label`.
fn run_point(
    case: &Case,
    dir: PathBuf,
    label: &str,
    value: &str,
    frames: bool,
    progress: &Progress,
) -> Result<Point, SweepError> {
    let opts = RunOptions {
        out: dir.clone(),
        overwrite: true,
        frames: frames.then(FrameSettings::default),
        animate: false,
        stop_at: None,
    };
    let end = case.time().end;
    match progress.run(label, |report| headless::run(case, &opts, |t| report(t / end))) {
        Ok(_) => Ok(Point { value: value.to_string(), dir, case: case.clone() }),
        Err(RunError::Diverged(d, _)) => Err(SweepError::Diverged(format!("{label}: {d}"))),
        Err(e) => Err(SweepError::Output(format!("{label}: {e}"))),
    }
}

/// Why a sweep failed: bad input (exit 2), a diverged point (exit 3), or output.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{0}")]
    Invalid(CaseError),
    #[error("{0}")]
    Input(String),
    #[error("{0}")]
    Diverged(String),
    #[error("{0}")]
    Output(String),
}

fn combine(points: &[Point], key: &str, out: &Path) -> anyhow::Result<()> {
    let Some(first) = points.first() else { return Ok(()) };
    let mut csv = String::new();
    let mut series = vec![];
    let (q, q_label) = first.case.flow().main_quantity();
    for (k, p) in points.iter().enumerate() {
        let t = Table::read(&p.dir.join("probes.csv"))?;
        if k == 0 {
            csv += &format!("{key},{}\n", t.header.join(","));
        }
        for row in &t.rows {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:.9e}")).collect();
            csv += &format!("{},{}\n", p.value, cells.join(","));
        }
        series.push(Curve::solid(format!("{key} = {}", p.value), t.xy("t", q)));
    }
    crate::output::write_atomic(&out.join("sweep.csv"), csv.as_bytes())?;
    line_chart(
        &out.join("sweep.png"),
        &format!("{} — {key} sweep", first.case.name()),
        "t [s]",
        q_label,
        &series,
    )
}

/// One line (or set of marked points) of a chart.
pub struct Curve {
    pub label: String,
    pub points: Vec<(Real, Real)>,
    pub style: Style,
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    Solid,
    Dashed,
    /// Marked points without a line (reference values).
    Markers,
}

impl Curve {
    pub fn solid(label: impl Into<String>, points: Vec<(Real, Real)>) -> Self {
        Self { label: label.into(), points, style: Style::Solid }
    }
    pub fn dashed(label: impl Into<String>, points: Vec<(Real, Real)>) -> Self {
        Self { label: label.into(), points, style: Style::Dashed }
    }
    pub fn markers(label: impl Into<String>, points: Vec<(Real, Real)>) -> Self {
        Self { label: label.into(), points, style: Style::Markers }
    }
}

const CHART: (u32, u32) = (900, 560);

fn register_font() {
    // egui's bundled font, so plots need no system fonts.
    let _ =
        plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
}

/// A line chart with axes, units and a legend, saved as PNG.
pub fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Curve],
) -> anyhow::Result<()> {
    register_font();
    let (w, h) = CHART;
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let all = series.iter().flat_map(|s| s.points.iter());
        let (x0, x1, y0, y1) = all
            .fold((Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY), |a, p| {
                (a.0.min(p.0), a.1.max(p.0), a.2.min(p.1), a.3.max(p.1))
            });
        let (x0, x1) = if x1 > x0 { (x0, x1) } else { (0.0, 1.0) };
        let pad = if y1 > y0 { 0.05 * (y1 - y0) } else { 1.0 };
        let (y0, y1) = if y1 > y0 { (y0 - pad, y1 + pad) } else { (y0 - 1.0, y0 + 1.0) };
        let draw = |e: DrawingAreaErrorKind<_>| anyhow::anyhow!("plot {}: {e:?}", path.display());
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(74)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 15))
            .draw()
            .map_err(draw)?;
        for (k, s) in series.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            let style = colour.stroke_width(2);
            let drawn = match s.style {
                Style::Dashed => {
                    chart.draw_series(DashedLineSeries::new(s.points.iter().copied(), 8, 5, style))
                }
                Style::Solid => chart.draw_series(LineSeries::new(s.points.iter().copied(), style)),
                Style::Markers => {
                    chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 6, colour.filled())))
                }
            }
            .map_err(draw)?;
            drawn
                .label(s.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], colour.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(draw)?;
        root.present().map_err(draw)?;
    }
    let img = image::RgbImage::from_raw(w, h, buf).ok_or_else(|| anyhow::anyhow!("plot buffer size"))?;
    img.save(path).with_context(|| format!("cannot write {}", path.display()))
}

/// Resolution and duration choices of `figures`.
struct Plan {
    channel: Vec<String>,
    drop: Vec<String>,
    newtonian_drop: Vec<String>,
    round_drop: Vec<String>,
}

impl Plan {
    fn new(quick: bool) -> Self {
        if quick {
            Plan {
                channel: vec!["channel.length=0.24".into(), "discretisation.spacing=0.04".into()],
                // At 8e-4 the PTT drop ejects particles along the plate, which the x-extent counts.
                drop: vec!["discretisation.spacing=5e-4".into()],
                newtonian_drop: vec!["discretisation.spacing=8e-4".into()],
                round_drop: vec!["discretisation.spacing=5e-4".into()],
            }
        } else {
            // The round drop at the resolution its benchmark was validated at (docs/validation.md).
            Plan {
                channel: vec![],
                drop: vec![],
                newtonian_drop: vec![],
                round_drop: vec!["discretisation.spacing=2.5e-4".into()],
            }
        }
    }
}

/// The figures `figures` draws, with the number of runs behind each (4 and 5 share theirs).
pub const FIGURES: [(u32, u64); 8] = [(2, 1), (3, 1), (4, 9), (5, 9), (6, 2), (7, 4), (8, 1), (9, 6)];

/// Regenerates the seed's figures 2–7, and figures 8–9 of the round drop, into `out` (PNG plots
/// plus the run folders behind them); `only` picks some of them by number.
pub fn figures(out: &Path, quick: bool, only: Option<&[u32]>) -> Result<(), SweepError> {
    if let Some(bad) = only.and_then(|o| o.iter().find(|n| !FIGURES.iter().any(|(f, _)| f == *n))) {
        return Err(SweepError::Input(format!("--only {bad}: no such figure; figures are 2 to 9")));
    }
    let want = |n: u32| only.is_none_or(|o| o.contains(&n));
    let want_45 = want(4) || want(5);
    let runs_of = |n: u32| FIGURES.iter().find(|(f, _)| *f == n).map_or(0, |(_, r)| *r);
    let total: u64 = [2, 3, 6, 7, 8, 9].into_iter().filter(|&n| want(n)).map(runs_of).sum::<u64>()
        + if want_45 { runs_of(4) } else { 0 };
    let progress = Progress::new(total);
    // The drops' D₀ [m] and time unit D/V [s].
    let (d0, time_unit) = (0.02, 0.02);
    let plan = Plan::new(quick);
    let runs = out.join("runs");
    let io = |e: anyhow::Error| SweepError::Output(format!("{e:#}"));
    let one = |file: &str, sets: &[String], name: &str| -> Result<Point, SweepError> {
        let case = Case::builtin(file, sets).map_err(SweepError::Invalid)?;
        run_point(&case, runs.join(name), name, name, false, &progress)
    };

    if want(2) {
        // Fig 2: linear PTT velocity profiles at several times, with the 1-D reference dashed.
        progress.log("fig 2: PTT channel profiles");
        let ptt = one("poiseuille_ptt", &plan.channel, "fig2")?;
        let prof = Table::read(&ptt.dir.join("profiles.csv")).map_err(io)?;
        let mut series = vec![];
        let times: Vec<Real> = prof.column("t").unwrap_or_default().into_iter().fold(vec![], |mut v, t| {
            if v.last().is_none_or(|l: &Real| (l - t).abs() > 1e-9) {
                v.push(t);
            }
            v
        });
        for &t in times.iter().step_by(2) {
            let at = prof.rows_where("t", t);
            series.push(Curve::solid(format!("t = {t:.2} s"), at.xy("y", "u")));
            series.push(Curve::dashed(format!("t = {t:.2} s, 1-D ref."), at.xy("y", "u_ref")));
        }
        line_chart(
            &out.join("fig2_ptt_profiles.png"),
            "Fig 2: linear PTT (ε = 0.25) start-up, u(y)",
            "y [m]",
            "u [m/s]",
            &series,
        )
        .map_err(io)?;
    }

    if want(3) {
        // Fig 3: Oldroyd-B centreline velocity against Waters & King.
        progress.log("fig 3: Oldroyd-B vs Waters & King");
        let ob = one("poiseuille_oldroyd_b", &plan.channel, "fig3")?;
        let t = Table::read(&ob.dir.join("probes.csv")).map_err(io)?;
        let dev = t.xy("u_p2", "u_p2_ref").iter().map(|(a, b)| (a - b).abs()).fold(0.0, Real::max)
            / ob.case.physics().velocity_scale;
        line_chart(
            &out.join("fig3_oldroyd_b.png"),
            &format!("Fig 3: Oldroyd-B start-up, max deviation {:.2} % of U", 100.0 * dev),
            "t [s]",
            "u at point 2 [m/s]",
            &[Curve::solid("SPH", t.xy("t", "u_p2")), Curve::dashed("Waters & King", t.xy("t", "u_p2_ref"))],
        )
        .map_err(io)?;
    }

    if want_45 {
        // Figs 4 and 5: u at point 2 and τ_xy at points 1–2 for several We, Re and β.
        for (key, values, tag) in [
            ("model.we", ["0.05", "0.1", "0.2"], "we"),
            ("model.re", ["0.03", "0.05", "0.1"], "re"),
            ("model.beta", ["0.1", "0.3", "0.6"], "beta"),
        ] {
            progress.log(&format!("figs 4–5: {key} sweep"));
            let values: Vec<String> = values.iter().map(|s| s.to_string()).collect();
            let pts = sweep(
                "poiseuille_ptt",
                &plan.channel,
                key,
                &values,
                &runs.join(format!("fig45_{tag}")),
                false,
                &progress,
            )?;
            let mut u = vec![];
            let mut tau = vec![];
            for p in &pts {
                let t = Table::read(&p.dir.join("probes.csv")).map_err(io)?;
                u.push(Curve::solid(format!("{key} = {}", p.value), t.xy("t", "u_p2")));
                tau.push(Curve::solid(format!("point 1, {key} = {}", p.value), t.xy("t", "tau_xy_p1")));
                tau.push(Curve::dashed(format!("point 2, {key} = {}", p.value), t.xy("t", "tau_xy_p2")));
            }
            line_chart(
                &out.join(format!("fig4_{tag}.png")),
                &format!("Fig 4: u at point 2, {key} sweep"),
                "t [s]",
                "u [m/s]",
                &u,
            )
            .map_err(io)?;
            line_chart(
                &out.join(format!("fig5_{tag}.png")),
                &format!("Fig 5: τxy at points 1 and 2, {key} sweep"),
                "t [s]",
                "τxy [Pa]",
                &tau,
            )
            .map_err(io)?;
        }
    }

    if want(6) {
        // Fig 6: Newtonian (left) and PTT (right) drops at four times.
        progress.log("fig 6: drop sequences");
        let grid = drop_sequence(&plan, &progress).map_err(io)?;
        grid.save(out.join("fig6_drop_sequence.png")).map_err(|e| SweepError::Output(e.to_string()))?;
    }

    if want(7) {
        // Fig 7: drop width against time for several ε.
        progress.log("fig 7: drop width for several ε");
        let eps: Vec<String> = ["0.01", "0.1", "0.25", "0.5"].iter().map(|s| s.to_string()).collect();
        let pts = sweep("drop_ptt", &plan.drop, "model.epsilon", &eps, &runs.join("fig7"), false, &progress)?;
        let mut w = vec![];
        for p in &pts {
            w.push(Curve::solid(
                format!("ε = {}", p.value),
                Table::read(&p.dir.join("probes.csv")).map_err(io)?.xy("t", "body_width"),
            ));
        }
        // The body's width: a particle shed from the rim would otherwise set the x-extent.
        line_chart(
            &out.join("fig7_drop_width.png"),
            "Fig 7: PTT drop width (body) for several ε",
            "t [s]",
            "body width [m]",
            &w,
        )
        .map_err(io)?;
    }

    if want(8) {
        // Fig 8: the round Oldroyd-B drop's spreading diameter against the benchmark.
        progress.log("fig 8: round drop vs Figueiredo et al. (2016)");
        let round = one("drop_axisymmetric", &plan.round_drop, "fig8")?;
        let t = Table::read(&round.dir.join("probes.csv")).map_err(io)?;
        let scaled = |pts: Vec<(Real, Real)>| pts.into_iter().map(|(t, d)| (t / time_unit, d / d0)).collect();
        line_chart(
            &out.join("fig8_round_drop.png"),
            "Fig 8: round Oldroyd-B drop, spreading diameter",
            "t [D/V]",
            "D/D₀",
            &[
                Curve::solid("SPH, axisymmetric", scaled(t.xy("t", "diameter"))),
                Curve::markers("Figueiredo et al. (2016)", BENCHMARK.to_vec()),
            ],
        )
        .map_err(io)?;
    }

    if want(9) {
        // Fig 9: planar against round PTT drops at the seed's ε, as (body width + r₀)/D.
        progress.log("fig 9: planar vs round PTT drops");
        let mut series = vec![];
        // Each with its own validated artificial stress: the round drop's acts on every pair.
        for (symmetry, weight) in [("planar", "excess"), ("axisymmetric", "seed")] {
            let own =
                vec![format!("drop.symmetry={symmetry}"), format!("artificial_stress.pair_weight={weight}")];
            let sets = [plan.drop.clone(), own].concat();
            let pts = sweep(
                "drop_ptt",
                &sets,
                "model.epsilon",
                &["0.01".into(), "0.25".into(), "0.5".into()],
                &runs.join(format!("fig9_{symmetry}")),
                false,
                &progress,
            )?;
            for p in &pts {
                let r0 = p.case.discretisation().spacing;
                let d = Table::read(&p.dir.join("probes.csv")).map_err(io)?.xy("t", "body_width");
                let d = d.into_iter().map(|(t, w)| (t / time_unit, (w + r0) / d0)).collect();
                series.push(match symmetry {
                    "planar" => Curve::dashed(format!("planar, ε = {}", p.value), d),
                    _ => Curve::solid(format!("round, ε = {}", p.value), d),
                });
            }
        }
        line_chart(
            &out.join("fig9_planar_vs_round.png"),
            "Fig 9: PTT drops, planar (dashed) and round (solid)",
            "t [D/V]",
            "(body width + r₀)/D₀",
            &series,
        )
        .map_err(io)?;
    }

    progress.finish();
    Ok(())
}

/// The round drop benchmark (Figueiredo et al. 2016, as reproduced by an independent VOF code):
/// (t [D/V], D/D₀) of the first maximum, the recoil minimum and the plateau of the second spreading,
/// at the middle of their published ranges.
pub const BENCHMARK: [(Real, Real); 3] = [(2.1, 1.71), (3.35, 1.455), (4.75, 1.56)];

/// Fig 6: frames of the Newtonian (left column) and PTT (right column) drops at four times.
fn drop_sequence(plan: &Plan, progress: &Progress) -> anyhow::Result<image::RgbaImage> {
    let times = [0.03, 0.04, 0.06, 0.1];
    let (fw, fh) = (640u32, 300u32);
    let columns = [("drop_newtonian", &plan.newtonian_drop), ("drop_ptt", &plan.drop)];
    let frames: Vec<Vec<image::RgbaImage>> = columns
        .par_iter()
        .map(|(file, sets)| -> anyhow::Result<Vec<image::RgbaImage>> {
            let case = Case::builtin(file, &[sets.as_slice(), &["time.end=0.1".to_string()]].concat())?;
            let mut shots = vec![];
            let mut next = 0;
            let end = case.time().end;
            progress
                .run(file, |report| {
                    crate::run::simulate(&case, |s| {
                        report(s.time / end);
                        if next < times.len() && s.time >= times[next] {
                            let mut snap = Snapshot::of(s, &case);
                            snap.view = (glam::DVec2::new(-0.04, -0.002), glam::DVec2::new(0.04, 0.03));
                            let settings =
                                FrameSettings { width: fw, height: fh, ..FrameSettings::default() };
                            shots.push(crate::render::render(&snap, &settings));
                            next += 1;
                        }
                    })
                })
                .map_err(|d| anyhow::anyhow!("{file}: {d}"))?;
            Ok(shots)
        })
        .collect::<anyhow::Result<_>>()?;
    let mut grid = image::RgbaImage::new(2 * fw, times.len() as u32 * fh);
    for (c, column) in frames.iter().enumerate() {
        for (r, f) in column.iter().enumerate() {
            image::imageops::replace(&mut grid, f, (c as u32 * fw) as i64, (r as u32 * fh) as i64);
        }
    }
    Ok(grid)
}
