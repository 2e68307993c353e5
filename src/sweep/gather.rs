//! A sweep gathered: `results.csv` (one row per run: its values, its status and the results its flow
//! reports), `sweep.csv` and `sweep.png` (every completed run's probe rows and main quantity against
//! time), and `plots/RESULT_vs_KEY.png` (each plotted result against each numeric varied key, one
//! line per combination of the other keys).

use super::{Plan, Status, SweepError};
use crate::Real;
use crate::analysis::Table;
use crate::flow::Measure;
use crate::output::{csv_cell, write_atomic};
use crate::plot::{Curve, line_chart};
use std::path::Path;

/// What [`gather`] found: the number of runs of each status, in the order of [`Status::name`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Gathered {
    pub runs: usize,
    pub counts: Vec<(&'static str, usize)>,
}

impl std::fmt::Display for Gathered {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let parts: Vec<String> = self.counts.iter().map(|(s, n)| format!("{n} {s}")).collect();
        write!(f, "{} runs: {}", self.runs, parts.join(", "))
    }
}

/// One run read back.
struct Gathered1 {
    status: Status,
    measures: Vec<Measure>,
    probes: Option<Table>,
}

fn number(v: Real) -> String {
    if v.is_finite() { format!("{v:.9e}") } else { String::new() }
}

/// Reads every run of the plan in `dir` back and writes the sweep's table and plots.
pub fn gather(dir: &Path) -> Result<Gathered, SweepError> {
    let plan = Plan::read(dir)?;
    let io = |e: anyhow::Error| SweepError::Output(format!("{e:#}"));
    let first = plan.rows.first().ok_or_else(|| SweepError::Input("the plan has no runs".into()))?;
    let flow_case = plan.case_of(first).map_err(SweepError::Invalid)?;
    let names: Vec<&'static str> = flow_case
        .flow()
        .results(&Table { header: vec![], rows: vec![] }, 1.0, 1.0)
        .iter()
        .map(|m| m.name)
        .collect();
    let mut runs = vec![];
    for row in &plan.rows {
        let out = dir.join(row.dir());
        let status = Status::of(&out);
        let (measures, probes) = match status {
            Status::Completed => {
                let case = plan.case_of(row).map_err(SweepError::Invalid)?;
                let probes = Table::read(&out.join("probes.csv")).map_err(io)?;
                let (u, r0) = (case.physics().velocity_scale, case.discretisation().spacing);
                (case.flow().results(&probes, u, r0), Some(probes))
            }
            _ => (vec![], None),
        };
        runs.push(Gathered1 { status, measures, probes });
    }

    let mut csv = ["id".to_string(), "status".into()]
        .into_iter()
        .chain(plan.keys.iter().cloned())
        .chain(names.iter().map(|n| n.to_string()))
        .chain(["message".to_string()])
        .collect::<Vec<_>>()
        .join(",")
        + "\n";
    for (row, run) in plan.rows.iter().zip(&runs) {
        let mut cells = vec![csv_cell(&row.id), run.status.name().to_string()];
        cells.extend(row.values.iter().map(|v| csv_cell(v)));
        cells.extend(
            names.iter().map(|n| {
                run.measures.iter().find(|m| m.name == *n).map_or(String::new(), |m| number(m.value))
            }),
        );
        cells.push(csv_cell(run.status.message()));
        csv += &(cells.join(",") + "\n");
    }
    write_atomic(&dir.join("results.csv"), csv.as_bytes()).map_err(io)?;

    time_series(dir, &plan, &runs).map_err(io)?;
    result_plots(dir, &plan, &runs).map_err(io)?;

    let mut counts: Vec<(&'static str, usize)> = vec![];
    for run in &runs {
        match counts.iter_mut().find(|(s, _)| *s == run.status.name()) {
            Some((_, n)) => *n += 1,
            None => counts.push((run.status.name(), 1)),
        }
    }
    Ok(Gathered { runs: runs.len(), counts })
}

/// `KEY = VALUE, …` of the keys `which` of a row.
fn label(plan: &Plan, values: &[String], which: impl Fn(usize) -> bool) -> String {
    let parts: Vec<String> = plan
        .keys
        .iter()
        .zip(values)
        .enumerate()
        .filter(|(k, _)| which(*k))
        .map(|(_, (k, v))| format!("{k} = {v}"))
        .collect();
    parts.join(", ")
}

/// `sweep.csv` (the probe rows of every completed run, its values in front) and `sweep.png` (the
/// flow's main quantity against time, one line per run).
fn time_series(dir: &Path, plan: &Plan, runs: &[Gathered1]) -> anyhow::Result<()> {
    let case = plan.case_of(&plan.rows[0])?;
    let (q, q_label) = case.flow().main_quantity();
    let mut csv = String::new();
    let mut series = vec![];
    for (row, run) in plan.rows.iter().zip(runs) {
        let Some(t) = &run.probes else { continue };
        if csv.is_empty() {
            csv = format!("{},{}\n", plan.keys.join(","), t.header.join(","));
        }
        let values: Vec<String> = row.values.iter().map(|v| csv_cell(v)).collect();
        for r in &t.rows {
            let cells: Vec<String> = r.iter().map(|v| format!("{v:.9e}")).collect();
            csv += &format!("{},{}\n", values.join(","), cells.join(","));
        }
        series.push(Curve::solid(label(plan, &row.values, |_| true), t.xy("t", q)));
    }
    if series.is_empty() {
        return Ok(());
    }
    write_atomic(&dir.join("sweep.csv"), csv.as_bytes())?;
    let title = format!("{} — sweep of {}", case.name(), plan.keys.join(", "));
    line_chart(&dir.join("sweep.png"), &title, "t [s]", q_label, &series)
}

/// Each plotted result against each varied key whose values are numbers, one line per
/// combination of the other keys' values.
fn result_plots(dir: &Path, plan: &Plan, runs: &[Gathered1]) -> anyhow::Result<()> {
    let plotted: Vec<(&'static str, &'static str)> = runs
        .iter()
        .flat_map(|r| &r.measures)
        .filter_map(|m| m.plot.map(|l| (m.name, l)))
        .fold(vec![], |mut v, p| {
            if !v.contains(&p) {
                v.push(p);
            }
            v
        });
    let folder = dir.join("plots");
    for (k, key) in plan.keys.iter().enumerate() {
        let xs: Option<Vec<Real>> = plan.rows.iter().map(|r| r.values[k].parse::<Real>().ok()).collect();
        let Some(xs) = xs else { continue };
        for (name, axis) in &plotted {
            let mut curves: Vec<(String, Vec<(Real, Real)>)> = vec![];
            for ((row, run), x) in plan.rows.iter().zip(runs).zip(&xs) {
                let Some(m) = run.measures.iter().find(|m| m.name == *name && m.value.is_finite()) else {
                    continue;
                };
                let others = label(plan, &row.values, |j| j != k);
                match curves.iter_mut().find(|(l, _)| *l == others) {
                    Some((_, pts)) => pts.push((*x, m.value)),
                    None => curves.push((others, vec![(*x, m.value)])),
                }
            }
            if curves.is_empty() {
                continue;
            }
            std::fs::create_dir_all(&folder)?;
            let series: Vec<Curve> = curves
                .into_iter()
                .map(|(l, mut pts)| {
                    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                    Curve::marked(if l.is_empty() { axis.to_string() } else { l }, pts)
                })
                .collect();
            let file = folder.join(format!("{name}_vs_{key}.png"));
            line_chart(&file, &format!("{axis} against {key}"), key, axis, &series)?;
        }
    }
    Ok(())
}
