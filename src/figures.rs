//! The seed paper's figures 2–7, the round drop's 8–9 and the models on the drop, 10: every point is an ordinary headless run
//! in a folder of its own; plots are read back from those folders' CSV files.

use crate::analysis::Table;
use crate::case::Case;
use crate::plot::{Curve, line_chart};
use crate::render::{FrameSettings, Snapshot};
use crate::sph::Real;
use crate::sweep::{Progress, SweepError, run_case};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// One finished run of a figure.
struct Point {
    value: String,
    dir: PathBuf,
    case: Case,
}

/// Runs the built-in case `file` once per value of `key`, in parallel, each into `out/KEY=VALUE/`
/// (replacing an earlier run there). Every value is validated before anything runs.
fn runs_over(
    file: &str,
    overrides: &[String],
    key: &str,
    values: &[&str],
    out: &Path,
    progress: &Progress,
) -> Result<Vec<Point>, SweepError> {
    let cases: Vec<Case> = values
        .iter()
        .map(|v| Case::builtin(file, &[overrides, &[format!("{key}={v}")]].concat()))
        .collect::<Result<_, _>>()
        .map_err(SweepError::Invalid)?;
    values
        .par_iter()
        .zip(cases)
        .map(|(v, case)| {
            let label = format!("{key}={v}");
            let dir = out.join(&label);
            run_case(&case, &dir, &label, false, progress)?;
            Ok(Point { value: v.to_string(), dir, case })
        })
        .collect()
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
pub const FIGURES: [(u32, u64); 9] =
    [(2, 1), (3, 1), (4, 9), (5, 9), (6, 2), (7, 4), (8, 1), (9, 6), (10, 2 * MODEL_FLUIDS.len() as u64)];

/// The fluids of fig 10: label and `--set`s, the same η₀, λ, β and Re (the seed drop's). The
/// Carreau–Yasuda fluid is fitted to the linear PTT's shear viscosity ([`carreau_fit`]).
const MODEL_FLUIDS: [(&str, &[&str]); 6] = [
    ("Oldroyd-B", &["model.constitutive=oldroyd-b"]),
    ("linear PTT ε = 0.25", &["model.constitutive=ptt-linear", "model.epsilon=0.25"]),
    ("Giesekus α = 0.2", &["model.constitutive=giesekus", "model.alpha=0.2"]),
    ("FENE-P L² = 100", &["model.constitutive=fene-p", "model.extensibility=100"]),
    ("FENE-CR L² = 100", &["model.constitutive=fene-cr", "model.extensibility=100"]),
    ("Carreau–Yasuda", &["model.constitutive=carreau-yasuda"]),
];

/// A Carreau fluid (a = 2) with linear PTT's shear viscosity at ε = 0.25 and the case's β and We:
/// η_∞/η₀ = β (the solvent), n = 1/3 (PTT's η_p/f falls as (λγ̇)^(−2/3)), and λ_c so that η(γ̇) is
/// PTT's at λγ̇ = 1: (1 + (λ_cγ̇)²)^((n−1)/2) = 1/f(Wi = 1). The `--set`s.
pub fn carreau_fit(case: &Case) -> Vec<String> {
    let r = case.rheology();
    let ptt = crate::models::Rheology {
        law: crate::models::Law::Ptt(crate::models::ptt::PttLaw {
            kind: crate::models::ptt::Kind::Linear,
            epsilon: 0.25,
        }),
        ..r
    };
    let (tau_xy, _) = crate::rheometer::steady_shear(&ptt, 1.0 / r.lambda);
    let ratio = tau_xy / (r.eta_p / r.lambda); // 1/f at Wi = 1
    let n = 1.0 / 3.0;
    let lambda_c = (ratio.powf(2.0 / (n - 1.0)) - 1.0).sqrt();
    let (we, beta) = (case.model().we.unwrap_or(1.0), r.eta_s / (r.eta_s + r.eta_p));
    vec![
        format!("model.power_index={n}"),
        "model.yasuda=2".to_string(),
        format!("model.carreau_we={}", lambda_c * we),
        format!("model.viscosity_ratio_inf={beta}"),
    ]
}

/// Regenerates the seed's figures 2–7, figures 8–9 of the round drop and 10 of the models, into `out` (PNG plots
/// plus the run folders behind them); `only` picks some of them by number.
pub fn figures(out: &Path, quick: bool, only: Option<&[u32]>) -> Result<(), SweepError> {
    if let Some(bad) = only.and_then(|o| o.iter().find(|n| !FIGURES.iter().any(|(f, _)| f == *n))) {
        return Err(SweepError::Input(format!("--only {bad}: no such figure; figures are 2 to 10")));
    }
    let want = |n: u32| only.is_none_or(|o| o.contains(&n));
    let want_45 = want(4) || want(5);
    let runs_of = |n: u32| FIGURES.iter().find(|(f, _)| *f == n).map_or(0, |(_, r)| *r);
    let total: u64 = [2, 3, 6, 7, 8, 9, 10].into_iter().filter(|&n| want(n)).map(runs_of).sum::<u64>()
        + if want_45 { runs_of(4) } else { 0 };
    let progress = Progress::new(total);
    // The drops' D₀ [m] and time unit D/V [s].
    let (d0, time_unit) = (0.02, 0.02);
    let plan = Plan::new(quick);
    let runs = out.join("runs");
    let io = |e: anyhow::Error| SweepError::Output(format!("{e:#}"));
    let one = |file: &str, sets: &[String], name: &str| -> Result<Point, SweepError> {
        let case = Case::builtin(file, sets).map_err(SweepError::Invalid)?;
        let dir = runs.join(name);
        run_case(&case, &dir, name, false, &progress)?;
        Ok(Point { value: name.to_string(), dir, case })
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
            let pts = runs_over(
                "poiseuille_ptt",
                &plan.channel,
                key,
                &values,
                &runs.join(format!("fig45_{tag}")),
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
        let eps = ["0.01", "0.1", "0.25", "0.5"];
        let pts = runs_over("drop_ptt", &plan.drop, "model.epsilon", &eps, &runs.join("fig7"), &progress)?;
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
            let pts = runs_over(
                "drop_ptt",
                &sets,
                "model.epsilon",
                &["0.01", "0.25", "0.5"],
                &runs.join(format!("fig9_{symmetry}")),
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

    if want(10) {
        // Fig 10: the seed's drop, planar and round, with every model at the same η₀, λ, β, Re.
        progress.log("fig 10: the drop with each model");
        let base = Case::builtin("drop_ptt", &plan.drop).map_err(SweepError::Invalid)?;
        let carreau = carreau_fit(&base);
        let mut series = vec![];
        // Each symmetry with its own validated artificial stress, as in fig 9.
        for (symmetry, weight) in [("planar", "excess"), ("axisymmetric", "seed")] {
            let fluids: Vec<(&str, Vec<String>)> = MODEL_FLUIDS
                .iter()
                .map(|(label, sets)| {
                    let own = sets.iter().map(|s| s.to_string());
                    let fit = if label.starts_with("Carreau") { carreau.clone() } else { vec![] };
                    let geometry = vec![
                        format!("drop.symmetry={symmetry}"),
                        format!("artificial_stress.pair_weight={weight}"),
                    ];
                    (*label, [plan.drop.clone(), geometry, own.collect(), fit].concat())
                })
                .collect();
            let pts: Vec<(String, Point)> = fluids
                .par_iter()
                .map(|(label, sets)| {
                    let name = format!("fig10_{symmetry}_{}", slug(label));
                    Ok((label.to_string(), one("drop_ptt", sets, &name)?))
                })
                .collect::<Result<_, SweepError>>()?;
            for (label, p) in pts {
                let r0 = p.case.discretisation().spacing;
                let d = Table::read(&p.dir.join("probes.csv")).map_err(io)?.xy("t", "body_width");
                let d = d.into_iter().map(|(t, w)| (t / time_unit, (w + r0) / d0)).collect();
                series.push(match symmetry {
                    "planar" => Curve::dashed(format!("planar, {label}"), d),
                    _ => Curve::solid(format!("round, {label}"), d),
                });
            }
        }
        line_chart(
            &out.join("fig10_drop_models.png"),
            "Fig 10: the seed's drop with each model, planar (dashed) and round (solid)",
            "t [D/V]",
            "(body width + r₀)/D₀",
            &series,
        )
        .map_err(io)?;
    }

    progress.finish();
    Ok(())
}

/// A label as a folder name: letters and digits, the rest as '_'.
fn slug(label: &str) -> String {
    label.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect()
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
            // Both columns framed alike, around the spreading drop.
            let framing = ["time.end=0.1".to_string(), "output.view=[-0.04, -0.002, 0.04, 0.03]".to_string()];
            let case = Case::builtin(file, &[sets.as_slice(), &framing].concat())?;
            let mut shots = vec![];
            let mut next = 0;
            let end = case.time().end;
            progress
                .run(file, |report| {
                    crate::run::simulate(&case, |s| {
                        report(s.time / end);
                        if next < times.len() && s.time >= times[next] {
                            let snap = Snapshot::of(s, &case);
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
