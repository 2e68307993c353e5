//! A sweep's plan, `runs.tsv`: one row per run of the product of the `--vary` lists, each with a
//! stable id (made of its values, so that re-planning the same sweep with one more value adds rows
//! and keeps the old ones), its folder, the case and overrides, and the memory and time a
//! scheduler should give it.

use super::SweepError;
use crate::Real;
use crate::case::{Case, CaseError};
use std::path::{Path, PathBuf};

/// The plan's file in the plan folder.
pub const PLAN_FILE: &str = "runs.tsv";

/// The columns before the varied keys'.
const FIXED: [&str; 6] = ["id", "out", "case", "set", "mem_mb", "runtime_min"];

/// Particle-steps per second of one thread that a plan's run times assume until a measured rate is
/// given: about what `ptt-sph bench` measures for drop-ptt on one core of a 2020s machine.
pub const NOMINAL_RATE: Real = 1e6;

/// How much longer than the estimate a job may run: a slower node, start-up and output.
const RUNTIME_MARGIN: Real = 3.0;

/// One `--vary KEY=V1,V2,…`.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    pub key: String,
    pub values: Vec<String>,
}

impl Vary {
    pub fn parse(arg: &str) -> Result<Vary, SweepError> {
        let Some((key, list)) = arg.split_once('=') else {
            return Err(SweepError::Input(format!(
                "--vary {arg}: expected KEY=V1,V2,..., e.g. model.epsilon=0.01,0.1"
            )));
        };
        let values: Vec<String> =
            list.split(',').map(|v| v.trim().to_string()).filter(|v| !v.is_empty()).collect();
        if values.is_empty() {
            return Err(SweepError::Input(format!("--vary {arg}: no values")));
        }
        Ok(Vary { key: key.trim().to_string(), values })
    }
}

/// One run of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub id: String,
    /// The value of each varied key, in the plan's key order.
    pub values: Vec<String>,
    /// The memory a job of this run asks for [MiB]: the case's estimate with a margin.
    pub mem_mb: u64,
    /// The time a job of this run asks for [min].
    pub runtime_min: u64,
}

impl Row {
    /// The run's folder, relative to the plan folder.
    pub fn dir(&self) -> PathBuf {
        Path::new("runs").join(&self.id)
    }
}

/// A sweep: a case, overrides every run shares, the varied keys and the rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// A built-in case's name or a case file's absolute path.
    pub case: String,
    pub set: Vec<String>,
    pub keys: Vec<String>,
    pub rows: Vec<Row>,
}

fn text_error(what: &str, value: &str) -> SweepError {
    SweepError::Input(format!("{what} {value}: a tab, a newline or ';' cannot be stored in the plan"))
}

impl Plan {
    /// The product of `varies` over the case `spec` with `set`, every run validated before anything
    /// is written; each run's memory from its case's estimate, its time from [`NOMINAL_RATE`] until
    /// [`Plan::size_runs`] gives a measured one. A case without `output.checkpoint_interval` gets
    /// one tenth of its end time, so that a killed run continues from a checkpoint.
    pub fn new(spec: &str, set: &[String], varies: &[Vary]) -> Result<Plan, SweepError> {
        let path = Path::new(spec);
        let case = match (path.is_file(), std::fs::canonicalize(path)) {
            (true, Ok(abs)) => abs.display().to_string(),
            _ => spec.to_string(),
        };
        let mut set = set.to_vec();
        for s in &set {
            if s.contains(['\t', '\n', ';']) {
                return Err(text_error("--set", s));
            }
        }
        if varies.is_empty() {
            return Err(SweepError::Input("a sweep needs at least one --vary KEY=V1,V2,...".into()));
        }
        let base = Case::open(&case, &set).map_err(SweepError::Invalid)?;
        for (k, v) in varies.iter().enumerate() {
            let given = |s: &String| s.split_once('=').is_some_and(|(key, _)| key.trim() == v.key);
            if varies[..k].iter().any(|w| w.key == v.key) {
                return Err(SweepError::Input(format!("--vary {}: the key is varied twice", v.key)));
            }
            if set.iter().any(given) {
                return Err(SweepError::Input(format!("--vary {}: the key is also given with --set", v.key)));
            }
            if let Some(bad) = v.values.iter().find(|x| x.contains(['\t', '\n', ';'])) {
                return Err(text_error(&format!("--vary {}", v.key), bad));
            }
        }
        if base.output().checkpoint_interval.is_none()
            && !varies.iter().any(|v| v.key == "output.checkpoint_interval")
        {
            set.push(format!("output.checkpoint_interval={}", base.time().end / 10.0));
        }
        let keys: Vec<String> = varies.iter().map(|v| v.key.clone()).collect();
        let mut plan = Plan { case, set, keys, rows: vec![] };
        let mut combos: Vec<Vec<String>> = vec![vec![]];
        for v in varies {
            combos = combos
                .into_iter()
                .flat_map(|c| v.values.iter().map(move |x| [c.clone(), vec![x.clone()]].concat()))
                .collect();
        }
        for values in combos {
            let id = plan.id_of(&values);
            if plan.rows.iter().any(|r| r.id == id) {
                return Err(SweepError::Input(format!("--vary: the run {id} is listed twice")));
            }
            let mut row = Row { id, values, mem_mb: 0, runtime_min: 0 };
            let case = plan.case_of(&row).map_err(|e| match e {
                // A bad value of a varied key: name the option it came from.
                CaseError::Override { set, message }
                    if plan.keys.iter().any(|k| set.starts_with(&format!("{k}="))) =>
                {
                    SweepError::Input(format!("--vary {set}: {message}"))
                }
                e => SweepError::Invalid(e),
            })?;
            let unused =
                case.warnings().iter().find(|w| plan.keys.iter().any(|k| w.starts_with(&format!("{k} "))));
            if let Some(w) = unused {
                return Err(SweepError::Input(format!(
                    "--vary: {w} (run {}): its runs would not differ",
                    row.id
                )));
            }
            row.mem_mb = (1.5 * case.memory_estimate() / 1048576.0).ceil() as u64 + 100;
            row.runtime_min = Self::minutes(&case, NOMINAL_RATE);
            plan.rows.push(row);
        }
        Ok(plan)
    }

    /// The time a job asks for [min]: particles × steps at `rate`, times [`RUNTIME_MARGIN`], plus a
    /// minute.
    fn minutes(case: &Case, rate: Real) -> u64 {
        let seconds = case.fluid_particles() * case.steps() as Real / rate;
        ((RUNTIME_MARGIN * seconds + 60.0) / 60.0).ceil() as u64
    }

    /// Each run's time at `rate` particle-steps per second of one thread.
    pub fn size_runs(&mut self, rate: Real) -> Result<(), SweepError> {
        for k in 0..self.rows.len() {
            let case = self.case_of(&self.rows[k]).map_err(SweepError::Invalid)?;
            self.rows[k].runtime_min = Self::minutes(&case, rate);
        }
        Ok(())
    }

    /// `KEY=VALUE` of each varied key, joined by `_`, path separators and spaces replaced.
    fn id_of(&self, values: &[String]) -> String {
        let parts: Vec<String> = self.keys.iter().zip(values).map(|(k, v)| format!("{k}={v}")).collect();
        parts.join("_").replace(['/', '\\', ' '], "_")
    }

    /// The overrides of a row: the shared ones, then its values.
    pub fn overrides(&self, row: &Row) -> Vec<String> {
        let own = self.keys.iter().zip(&row.values).map(|(k, v)| format!("{k}={v}"));
        self.set.iter().cloned().chain(own).collect()
    }

    pub fn case_of(&self, row: &Row) -> Result<Case, CaseError> {
        Case::open(&self.case, &self.overrides(row))
    }

    pub fn row(&self, id: &str) -> Result<&Row, SweepError> {
        self.rows.iter().find(|r| r.id == id).ok_or_else(|| {
            let ids: Vec<&str> = self.rows.iter().take(5).map(|r| r.id.as_str()).collect();
            SweepError::Input(format!(
                "no run '{id}' in the plan ({} runs: {}{})",
                self.rows.len(),
                ids.join(", "),
                if self.rows.len() > 5 { ", …" } else { "" }
            ))
        })
    }

    /// Writes the plan to `dir/runs.tsv`, or where the folder holds a plan of the same sweep (case,
    /// shared overrides and varied keys), adds the rows it lacks and keeps the rest; returns the
    /// plan as written. Refuses a folder that holds another sweep or other files.
    pub fn write(&self, dir: &Path) -> Result<Plan, SweepError> {
        let file = dir.join(PLAN_FILE);
        let merged = if file.exists() {
            let old = Plan::read(dir)?;
            if (&old.case, &old.set, &old.keys) != (&self.case, &self.set, &self.keys) {
                return Err(SweepError::Input(format!(
                    "--plan {}: holds another sweep (case {}, --set {}, varying {}); choose another folder",
                    dir.display(),
                    old.case,
                    old.set.join(" "),
                    old.keys.join(", ")
                )));
            }
            let new = self.rows.iter().filter(|r| !old.rows.iter().any(|o| o.id == r.id));
            Plan { rows: old.rows.iter().chain(new).cloned().collect(), ..old }
        } else {
            if dir.is_file() {
                return Err(SweepError::Input(format!("--plan {}: is a file, not a folder", dir.display())));
            }
            if std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_some()) {
                return Err(SweepError::Input(format!(
                    "--plan {}: holds other files and no {PLAN_FILE}; choose an empty or new folder",
                    dir.display()
                )));
            }
            self.clone()
        };
        std::fs::create_dir_all(dir).map_err(|e| SweepError::Output(format!("{}: {e}", dir.display())))?;
        crate::output::write_atomic(&file, merged.to_tsv().as_bytes())
            .map_err(|e| SweepError::Output(format!("{e:#}")))?;
        Ok(merged)
    }

    /// A Slurm job array of the plan in `dir`, one task a row, for clusters without Snakemake:
    /// `sbatch DIR/sweep.sbatch`, then `ptt-sph sweep --gather DIR`. The tasks of an array share one
    /// request, the largest memory and time of the rows. Written to `dir/sweep.sbatch`.
    pub fn write_sbatch(&self, dir: &Path) -> Result<PathBuf, SweepError> {
        let abs =
            std::fs::canonicalize(dir).map_err(|e| SweepError::Output(format!("{}: {e}", dir.display())))?;
        let mem = self.rows.iter().map(|r| r.mem_mb).max().unwrap_or(100);
        let minutes = self.rows.iter().map(|r| r.runtime_min).max().unwrap_or(1);
        let script = format!(
            "#!/bin/bash\n\
             # The sweep in this folder as a Slurm job array, one task a row of runs.tsv:\n\
             #   sbatch sweep.sbatch && ptt-sph sweep --gather . (when the array has ended)\n\
             # A completed run is not run again; a killed one continues from its checkpoint.\n\
             #SBATCH --job-name=ptt-sph-sweep\n\
             #SBATCH --array=1-{n}\n\
             #SBATCH --cpus-per-task=1\n\
             #SBATCH --mem={mem}M\n\
             #SBATCH --time={minutes}\n\
             #SBATCH --chdir={dir}\n\
             #SBATCH --output=slurm-%A_%a.out\n\
             id=$(awk -F'\\t' -v n=\"$SLURM_ARRAY_TASK_ID\" 'NR == n + 1 {{print $1}}' runs.tsv)\n\
             # A diverged run is a result: its status file says so.\n\
             ptt-sph sweep --run . \"$id\" --threads \"${{SLURM_CPUS_PER_TASK:-1}}\" || test -s \"runs/$id/status.txt\"\n",
            n = self.rows.len(),
            dir = abs.display(),
        );
        let path = dir.join("sweep.sbatch");
        crate::output::write_atomic(&path, script.as_bytes())
            .map_err(|e| SweepError::Output(format!("{e:#}")))?;
        Ok(path)
    }

    fn to_tsv(&self) -> String {
        let mut header: Vec<&str> = FIXED.to_vec();
        header.extend(self.keys.iter().map(String::as_str));
        let mut text = header.join("\t") + "\n";
        for r in &self.rows {
            let dir = r.dir().display().to_string();
            let (mem, time) = (r.mem_mb.to_string(), r.runtime_min.to_string());
            let set = self.set.join(";");
            let mut cells = vec![r.id.as_str(), &dir, &self.case, &set, &mem, &time];
            cells.extend(r.values.iter().map(String::as_str));
            text += &(cells.join("\t") + "\n");
        }
        text
    }

    /// Reads `dir/runs.tsv`.
    pub fn read(dir: &Path) -> Result<Plan, SweepError> {
        let file = dir.join(PLAN_FILE);
        let text = std::fs::read_to_string(&file).map_err(|e| {
            SweepError::Input(format!(
                "{}: {e}; plan a sweep first: ptt-sph sweep CASE --vary KEY=V1,V2 --plan {}",
                file.display(),
                dir.display()
            ))
        })?;
        let bad = |why: String| SweepError::Input(format!("{}: {why}", file.display()));
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap_or_default().split('\t').collect();
        if header.len() <= FIXED.len() || header[..FIXED.len()] != FIXED {
            return Err(bad(format!("not a sweep plan: its header does not start with {}", FIXED.join(" "))));
        }
        let keys: Vec<String> = header[FIXED.len()..].iter().map(|k| k.to_string()).collect();
        let mut plan: Option<Plan> = None;
        for (n, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split('\t').collect();
            if cells.len() != header.len() {
                return Err(bad(format!(
                    "row {}: {} cells, the header has {}",
                    n + 1,
                    cells.len(),
                    header.len()
                )));
            }
            let number = |k: usize| {
                cells[k].parse::<u64>().map_err(|_| {
                    bad(format!("row {}: {} '{}' is not a whole number", n + 1, FIXED[k], cells[k]))
                })
            };
            let row = Row {
                id: cells[0].to_string(),
                values: cells[FIXED.len()..].iter().map(|v| v.to_string()).collect(),
                mem_mb: number(4)?,
                runtime_min: number(5)?,
            };
            let set: Vec<String> =
                cells[3].split(';').filter(|s| !s.is_empty()).map(str::to_string).collect();
            let p = plan.get_or_insert_with(|| Plan {
                case: cells[2].to_string(),
                set: set.clone(),
                keys: keys.clone(),
                rows: vec![],
            });
            if p.case != cells[2] || p.set != set {
                return Err(bad(format!("row {}: another case or --set than the first row's", n + 1)));
            }
            p.rows.push(row);
        }
        plan.ok_or_else(|| bad("no runs".into()))
    }
}
