//! ptt-sph command line: the explorer by default, `--headless` for batch runs.

use clap::Parser;
use ptt_sph::case::Case;
use ptt_sph::headless::{self, RunError, RunOptions};
use ptt_sph::output::checkpoint::Checkpoint;
use ptt_sph::render::{Field, FrameSettings};
use std::path::PathBuf;
use std::process::ExitCode;

/// The system allocator with a count of the heap, for the peak memory that `bench` and
/// `summary.json` report.
#[global_allocator]
static ALLOCATOR: ptt_sph::memory::Counting = ptt_sph::memory::Counting;

/// println! that ignores a closed stdout (`ptt-sph bench | head -1`) instead of panicking on it.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($arg)*);
    }};
}

/// Exit codes fixed by the interface.
const EXIT_INVALID: u8 = 2;
const EXIT_DIVERGED: u8 = 3;
/// A result file could not be written during the run (disk full, folder removed, size limit).
const EXIT_OUTPUT: u8 = 4;

#[derive(Parser, Debug)]
#[command(name = "ptt-sph", version, about = "Viscoelastic PTT fluids with SPH: explorer and headless runs")]
#[command(args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Action>,
    /// Case file (TOML) or the name of a built-in case (`ptt-sph cases` lists them). The explorer
    /// opens the PTT drop when none is given.
    case: Option<String>,
    /// Write the built-in case NAME to NAME.toml (in --out, default the current folder) to edit.
    #[arg(long, value_name = "NAME")]
    export_case: Option<String>,
    /// Run without a window: write probes, profiles, frames and a summary.
    #[arg(long)]
    headless: bool,
    /// Output folder (default out/<case name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override a case value, e.g. --set model.epsilon=0.1 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// End time [s]; the same as --set time.end=T.
    #[arg(long)]
    end_time: Option<f64>,
    /// Write no PNG frames.
    #[arg(long)]
    no_frames: bool,
    /// Write the particles for ParaView at every frame time: vtk/*.vtp and particles.pvd (the same
    /// as --set output.vtk=true).
    #[arg(long)]
    vtk: bool,
    /// Join the frames into one animated PNG, animation.png, that browsers and slides play.
    #[arg(long, conflicts_with = "no_frames")]
    animate: bool,
    /// Simulated time between frames [s]; the same as --set output.frame_interval=T.
    #[arg(long)]
    frame_interval: Option<f64>,
    /// The world box the frames show, X_MIN,Y_MIN,X_MAX,Y_MAX [m]; the same as --set
    /// output.view=[X_MIN,Y_MIN,X_MAX,Y_MAX]. Default: the flow's own box.
    #[arg(long, value_name = "X_MIN,Y_MIN,X_MAX,Y_MAX")]
    view: Option<String>,
    /// Frame size WxH in pixels.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    size: (u32, u32),
    /// Field the particles are coloured by: speed, u, v, p, rho, tau_xx, tau_xy, tau_yy, tr_tau.
    #[arg(long, default_value = "speed", value_parser = parse_field)]
    field: Field,
    /// Stop at this simulated time [s] with a checkpoint (checkpoint.bin in the output folder), to
    /// continue later with --restart.
    #[arg(long, value_name = "T")]
    stop_at: Option<f64>,
    /// Continue a run from a checkpoint (the case is the checkpoint's; a CASE given must be the
    /// same case; only its end time may differ).
    #[arg(long, value_name = "FILE")]
    restart: Option<PathBuf>,
    /// Replace another case's results in the output folder.
    #[arg(long)]
    overwrite: bool,
    /// Worker threads (default: all cores), also for bench, soak, sweep and figures. Results do not
    /// depend on it.
    #[arg(long, global = true)]
    threads: Option<usize>,
    /// Explorer: close the window after this many seconds (for scripted screenshots).
    #[arg(long)]
    exit_after: Option<f64>,
}

#[derive(clap::Subcommand, Debug)]
enum Action {
    /// Particle-steps per second of the benchmark cases, with 1 and 2 threads.
    Bench {
        /// Only the cases whose name contains this (ceiling, render, channel-seed, channel-newtonian,
        /// drop-ptt, drop-round, drop-giesekus, drop-fene-p, drop-carreau).
        #[arg(long)]
        only: Option<String>,
        /// Repeats per measurement (the median is printed).
        #[arg(long, default_value_t = 3)]
        repeats: usize,
    },
    /// Regenerate the seed paper's figures 2–7, the round drop's 8–9 and the models on the drop, 10 (PNG plots and the runs behind them).
    Figures {
        #[arg(long, default_value = "out/figures")]
        out: PathBuf,
        /// Coarse resolution: the whole set in a few minutes on 2 cores.
        #[arg(long)]
        quick: bool,
        /// Only these figures, e.g. --only 3,8 (numbers 2 to 10).
        #[arg(long, value_delimiter = ',')]
        only: Option<Vec<u32>>,
    },
    /// List the built-in cases.
    Cases,
    /// A case over the product of value lists: in this process (--out), or as a plan (--plan DIR)
    /// whose rows run one by one (--run DIR ID, what workflow/Snakefile calls) and are gathered into
    /// DIR/results.csv and plots (--gather DIR).
    Sweep {
        /// Case file or built-in case name (not with --run or --gather).
        #[arg(required_unless_present_any = ["run", "gather"], conflicts_with_all = ["run", "gather"])]
        case: Option<String>,
        /// KEY=V1,V2,... e.g. model.epsilon=0.01,0.1,0.25,0.5; several give their product.
        #[arg(long, required_unless_present_any = ["run", "gather"])]
        vary: Vec<String>,
        /// Folder of an in-process sweep (default out/sweep_<case>_<keys>).
        #[arg(long, conflicts_with_all = ["plan", "run", "gather"])]
        out: Option<PathBuf>,
        /// Further overrides for every run.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Write PNG frames in every run's folder.
        #[arg(long)]
        frames: bool,
        /// Write the plan DIR/runs.tsv and nothing else (add its new rows to a plan of the same sweep there).
        #[arg(long, value_name = "DIR", conflicts_with_all = ["run", "gather"])]
        plan: Option<PathBuf>,
        /// Run one row of a plan: skipped where completed, continued from its checkpoint where killed.
        #[arg(long, num_args = 2, value_names = ["DIR", "ID"], conflicts_with = "gather")]
        run: Option<Vec<String>>,
        /// Read a plan's runs back into DIR/results.csv, sweep.csv, sweep.png and DIR/plots/.
        #[arg(long, value_name = "DIR")]
        gather: Option<PathBuf>,
        /// Particle-steps per second of one thread that sizes each run's time in the plan (default:
        /// measured now, as `ptt-sph bench`'s drop-ptt on one thread).
        #[arg(long, value_name = "RATE", requires = "plan")]
        rate: Option<f64>,
        /// With --plan: also write DIR/sweep.sbatch, the plan as a Slurm job array (`slurm`), for
        /// clusters without Snakemake.
        #[arg(long, value_name = "KIND", value_parser = ["slurm"], requires = "plan")]
        emit: Option<String>,
    },
    /// The material functions of a case's fluid: steady shear viscosity and N₁ against shear rate,
    /// and the start-up extensional viscosity at four rates (CSV and PNG), from the solver's own
    /// rate functions.
    Rheology {
        /// Case file or built-in case name.
        case: String,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Every model beside the case's, with the same η_s, η_p and λ.
        #[arg(long)]
        compare: bool,
        /// Output folder (default out/rheology_<case name>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run the seed channel for many steps and report drift in mass, density and symmetry.
    Soak {
        #[arg(long, default_value_t = 1_000_000)]
        steps: u64,
        /// Steps between reports.
        #[arg(long, default_value_t = 100_000)]
        every: u64,
        /// Override a value of the seed channel, e.g. --set fluid.background_pressure=0 (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
}

fn sweep_exit(e: ptt_sph::sweep::SweepError) -> ExitCode {
    use ptt_sph::sweep::SweepError;
    eprintln!("error: {e}");
    ExitCode::from(match e {
        SweepError::Invalid(_) | SweepError::Input(_) => EXIT_INVALID,
        SweepError::Diverged(_) => EXIT_DIVERGED,
        SweepError::Output(_) => EXIT_OUTPUT,
    })
}

fn figures_main(out: &std::path::Path, quick: bool, only: Option<&[u32]>) -> ExitCode {
    let start = std::time::Instant::now();
    match ptt_sph::figures::figures(out, quick, only) {
        Ok(()) => {
            say!("figures in {} after {:.0} s", out.display(), start.elapsed().as_secs_f64());
            ExitCode::SUCCESS
        }
        Err(e) => sweep_exit(e),
    }
}

/// The sweep subcommand's arguments.
struct SweepArgs<'a> {
    case: Option<&'a str>,
    vary: &'a [String],
    out: Option<&'a std::path::Path>,
    set: &'a [String],
    frames: bool,
    plan: Option<&'a std::path::Path>,
    run: Option<&'a [String]>,
    gather: Option<&'a std::path::Path>,
    rate: Option<f64>,
    emit_slurm: bool,
}

fn sweep_main(a: SweepArgs) -> ExitCode {
    use ptt_sph::sweep::{self, Plan, Progress, Vary};
    if let Some(dir) = a.gather {
        return match sweep::gather(dir) {
            Ok(g) => {
                say!("{g}; results in {}", dir.join("results.csv").display());
                ExitCode::SUCCESS
            }
            Err(e) => sweep_exit(e),
        };
    }
    if let Some([dir, id]) = a.run {
        let progress = Progress::new(1);
        let done = sweep::run_row(std::path::Path::new(dir), id, a.frames, &progress);
        progress.finish();
        return match done {
            Ok(d) => {
                let how = match d {
                    sweep::Done::Skipped => "already completed, not run again".to_string(),
                    sweep::Done::Ran { resumed_at_step: Some(s) } => {
                        format!("completed, from its checkpoint at step {s}")
                    }
                    sweep::Done::Ran { resumed_at_step: None } => "completed".to_string(),
                };
                say!("{id}: {how}");
                ExitCode::SUCCESS
            }
            Err(e) => sweep_exit(e),
        };
    }
    let Some(case) = a.case else { return sweep_exit(sweep::SweepError::Input("no CASE given".into())) };
    let varies: Result<Vec<Vary>, _> = a.vary.iter().map(|v| Vary::parse(v)).collect();
    let varies = match varies {
        Ok(v) => v,
        Err(e) => return sweep_exit(e),
    };
    // An in-process sweep asks no scheduler for time: its plan's run times stay nominal.
    let mut plan = match Plan::new(case, a.set, &varies) {
        Ok(p) => p,
        Err(e) => return sweep_exit(e),
    };
    let rate = match (a.rate, a.plan) {
        (Some(r), _) if !(r.is_finite() && r > 0.0) => {
            eprintln!("error: --rate {r}: must be a positive number of particle-steps per second");
            return ExitCode::from(EXIT_INVALID);
        }
        (Some(r), _) => Some(r),
        (None, Some(_)) => match ptt_sph::bench::single_thread_rate() {
            Ok(r) => {
                say!(
                    "run times from {r:.3e} particle-steps/s (bench drop-ptt, 1 thread, measured now) × 3 + 1 min"
                );
                Some(r)
            }
            Err(e) => {
                eprintln!("error: measuring the rate for the run times: {e:#}; give --rate");
                return ExitCode::FAILURE;
            }
        },
        (None, None) => None,
    };
    if let Some(r) = rate
        && let Err(e) = plan.size_runs(r)
    {
        return sweep_exit(e);
    }
    if let Some(dir) = a.plan {
        return match plan.write(dir) {
            Ok(written) => {
                say!("{} runs in {}", written.rows.len(), dir.join("runs.tsv").display());
                if a.emit_slurm {
                    match written.write_sbatch(dir) {
                        Ok(p) => say!("Slurm job array: sbatch {}", p.display()),
                        Err(e) => return sweep_exit(e),
                    }
                }
                ExitCode::SUCCESS
            }
            Err(e) => sweep_exit(e),
        };
    }
    let stem =
        std::path::Path::new(case).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let keys: Vec<&str> = varies.iter().map(|v| v.key.as_str()).collect();
    let out = a
        .out
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("out").join(format!("sweep_{stem}_{}", keys.join("_"))));
    let progress = Progress::new(plan.rows.len() as u64);
    let swept = sweep::in_process(&plan, &out, a.frames, &progress);
    progress.finish();
    match swept {
        Ok(s) => {
            say!("{}; in {}: results.csv, sweep.csv, sweep.png, plots/", s.gathered, out.display());
            s.error.map_or(ExitCode::SUCCESS, sweep_exit)
        }
        Err(e) => sweep_exit(e),
    }
}

fn rheology_main(spec: &str, sets: &[String], compare: bool, out: Option<&std::path::Path>) -> ExitCode {
    use ptt_sph::rheometer;
    let case = match Case::open(spec, sets) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_INVALID);
        }
    };
    warn(&case);
    let r = case.rheology();
    if compare && !r.has_polymer() {
        eprintln!(
            "error: --compare: the case's fluid is Newtonian, so it has no relaxation time to give the other models; set model.constitutive (and model.we, model.beta) to a viscoelastic model"
        );
        return ExitCode::from(EXIT_INVALID);
    }
    let fluids = rheometer::fluids(&case, compare);
    // The rates in units of the relaxation time; a Newtonian case's own time unit L/U.
    let p = case.physics();
    let lambda = if r.has_polymer() { r.lambda } else { p.length_scale / p.velocity_scale };
    let functions: Vec<rheometer::MaterialFunctions> =
        fluids.into_iter().map(|(label, r)| rheometer::material_functions(label, &r, lambda)).collect();
    let dir = out
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("out").join(format!("rheology_{}", case.name())));
    match rheometer::write(&dir, &functions) {
        Ok(()) => {
            say!(
                "{}: shear.csv, extension.csv, shear_viscosity.png, first_normal_difference.png, extensional_viscosity_wi*.png",
                dir.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(EXIT_OUTPUT)
        }
    }
}

fn soak_main(steps: u64, every: u64, sets: &[String]) -> ExitCode {
    let result = ptt_sph::soak::soak(sets, steps, every, |r| {
        say!(
            "step={} t={:.3} mass_change={:.3e} mean_density_drift={:.3e} tau_xy_antisymmetry={:.3e} u_asymmetry={:.3e} max_v={:.3e}",
            r.step,
            r.time,
            r.mass_change,
            r.mean_density_drift,
            r.tau_antisymmetry,
            r.u_asymmetry,
            r.max_v
        )
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: soak: {e:#}");
            // A bad --set is the user's input, as in headless; anything else is the run diverging.
            let invalid = e.downcast_ref::<ptt_sph::case::CaseError>().is_some();
            ExitCode::from(if invalid { EXIT_INVALID } else { EXIT_DIVERGED })
        }
    }
}

fn bench_main(only: Option<&str>, repeats: usize) -> ExitCode {
    match ptt_sph::bench::report(only, repeats, |line| say!("{line}")) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once('x').ok_or("expected WxH, e.g. 1280x720")?;
    let w: u32 = w.parse().map_err(|_| format!("width '{w}' is not a whole number"))?;
    let h: u32 = h.parse().map_err(|_| format!("height '{h}' is not a whole number"))?;
    if !(64..=8192).contains(&w) || !(64..=8192).contains(&h) {
        return Err("width and height must lie in 64..=8192".into());
    }
    Ok((w, h))
}

fn parse_field(s: &str) -> Result<Field, String> {
    Field::parse(s).ok_or_else(|| {
        let names: Vec<&str> = Field::ALL.iter().map(|f| f.name()).collect();
        format!("unknown field '{s}'; one of {}", names.join(", "))
    })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if n == 0 {
            eprintln!("error: --threads must be at least 1");
            return ExitCode::from(EXIT_INVALID);
        }
        if let Err(e) = rayon::ThreadPoolBuilder::new().num_threads(n).build_global() {
            eprintln!("error: --threads {n}: {e}");
            return ExitCode::from(EXIT_INVALID);
        }
    }
    if let Some(name) = &cli.export_case {
        return export_case(name, cli.out.as_deref(), cli.overwrite);
    }
    if cli.command.is_none() && !cli.headless {
        return explorer_main(&cli); // the window's event loop needs the main thread
    }
    // Batch commands run on a worker of the pool, so the solver's parallel loops start from a
    // thread that takes part in them instead of waking the pool and sleeping on every loop.
    rayon::scope(|_| batch_main(&cli))
}

fn batch_main(cli: &Cli) -> ExitCode {
    match &cli.command {
        Some(Action::Bench { only, repeats }) => return bench_main(only.as_deref(), *repeats),
        Some(Action::Soak { steps, every, set }) => return soak_main(*steps, *every, set),
        Some(Action::Figures { out, quick, only }) => return figures_main(out, *quick, only.as_deref()),
        Some(Action::Rheology { case, set, compare, out }) => {
            return rheology_main(case, set, *compare, out.as_deref());
        }
        Some(Action::Cases) => {
            for c in ptt_sph::builtin::CASES {
                say!("{:<22} {}", c.name, c.summary());
            }
            return ExitCode::SUCCESS;
        }
        Some(Action::Sweep { case, vary, out, set, frames, plan, run, gather, rate, emit }) => {
            return sweep_main(SweepArgs {
                case: case.as_deref(),
                vary,
                out: out.as_deref(),
                set,
                frames: *frames,
                plan: plan.as_deref(),
                run: run.as_deref(),
                gather: gather.as_deref(),
                rate: *rate,
                emit_slurm: emit.is_some(),
            });
        }
        None => {}
    }
    headless_main(cli)
}

/// The explorer; with no CASE, the PTT drop at a resolution that reaches impact in seconds.
fn explorer_main(cli: &Cli) -> ExitCode {
    let (spec, mut sets) = match &cli.case {
        Some(p) => (p.as_str(), vec![]),
        None => ("drop_ptt", vec!["discretisation.spacing=5e-4".to_string()]),
    };
    sets.extend(overrides(cli));
    let case = match Case::open(spec, &sets) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_INVALID);
        }
    };
    warn(&case);
    if let Err(e) = ptt_sph::ui::worker::fits_explorer(&case) {
        eprintln!("error: {e}");
        return ExitCode::from(EXIT_INVALID);
    }
    match ptt_sph::ui::run(case, cli.exit_after) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e @ ptt_sph::ui::ExplorerError::NoDisplay) => {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_INVALID)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// `--export-case NAME`: the built-in case's text, comments included, as NAME.toml.
fn export_case(name: &str, out: Option<&std::path::Path>, overwrite: bool) -> ExitCode {
    let Some(b) = ptt_sph::builtin::find(name) else {
        eprintln!(
            "error: --export-case {name}: no built-in case of that name (built in: {})",
            ptt_sph::builtin::names()
        );
        return ExitCode::from(EXIT_INVALID);
    };
    let dir = out.unwrap_or(std::path::Path::new("."));
    let path = dir.join(format!("{}.toml", b.name));
    if path.exists() && !overwrite {
        eprintln!("error: --export-case {name}: {} exists; pass --overwrite to replace it", path.display());
        return ExitCode::from(EXIT_INVALID);
    }
    let written = std::fs::create_dir_all(dir).and_then(|()| std::fs::write(&path, b.text));
    match written {
        Ok(()) => {
            say!("wrote {}", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: --export-case {name}: cannot write {}: {e}", path.display());
            ExitCode::FAILURE
        }
    }
}

/// The case's warnings (keys its model does not use) on stderr.
fn warn(case: &Case) {
    for w in case.warnings() {
        eprintln!("warning: {w}");
    }
}

fn overrides(cli: &Cli) -> Vec<String> {
    let mut o = cli.set.clone();
    if let Some(t) = cli.end_time {
        o.push(format!("time.end={t}"));
    }
    if let Some(t) = cli.frame_interval {
        o.push(format!("output.frame_interval={t}"));
    }
    if let Some(v) = &cli.view {
        o.push(format!("output.view=[{v}]"));
    }
    if cli.vtk {
        o.push("output.vtk=true".into());
    }
    o
}

fn headless_main(cli: &Cli) -> ExitCode {
    let checkpoint = match &cli.restart {
        Some(path) => match Checkpoint::read(path) {
            Ok(c) => Some((path, c)),
            Err(e) => {
                eprintln!("error: --restart: {e}");
                return ExitCode::from(EXIT_INVALID);
            }
        },
        None => None,
    };
    let case = match (&cli.case, &checkpoint) {
        (Some(spec), _) => Case::open(spec, &overrides(cli)),
        (None, Some((path, c))) => {
            Case::from_toml(&c.case_toml, &format!("checkpoint {}", path.display()), "", &overrides(cli))
        }
        (None, None) => {
            eprintln!(
                "error: --headless needs a CASE file or built-in case name, e.g. ptt-sph --headless drop_ptt (built in: {})",
                ptt_sph::builtin::names()
            );
            return ExitCode::from(EXIT_INVALID);
        }
    };
    let case = match case {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_INVALID);
        }
    };
    warn(&case);
    if let Err(e) = case.check_machine_memory() {
        eprintln!("error: {e}");
        return ExitCode::from(EXIT_INVALID);
    }
    if let Some((path, c)) = &checkpoint
        && let Err(e) = c.check_case(path, &case)
    {
        eprintln!("error: --restart: {e}");
        return ExitCode::from(EXIT_INVALID);
    }
    let start = match checkpoint {
        Some((_, c)) => headless::Start::Checkpoint(Box::new(c)),
        None => headless::Start::Initial,
    };
    let out = cli.out.clone().unwrap_or_else(|| PathBuf::from("out").join(case.name()));
    let frames = (!cli.no_frames).then(|| FrameSettings {
        width: cli.size.0,
        height: cli.size.1,
        field: cli.field,
        ..FrameSettings::default()
    });
    let opts = RunOptions {
        out: out.clone(),
        overwrite: cli.overwrite,
        frames,
        animate: cli.animate,
        stop_at: cli.stop_at,
    };
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}%  t = {msg}  eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let end = case.time().end;
    let result = headless::run_from(&case, &opts, start, |t| {
        bar.set_position((1000.0 * t / end) as u64);
        bar.set_message(format!("{t:.5} s"));
    });
    bar.finish_and_clear();
    match result {
        Ok(s) => {
            if let headless::Outcome::Stopped { checkpoint } = &s.status {
                say!(
                    "{}: stopped at t = {:.6} s (step {}); continue with: ptt-sph --headless --restart {}",
                    s.case_name,
                    s.simulated_time,
                    s.steps,
                    checkpoint.display()
                );
                return ExitCode::SUCCESS;
            }
            say!(
                "{}: {} steps to t = {:.6} s in {:.1} s wall ({} fluid particles); results in {}",
                s.case_name,
                s.steps,
                s.simulated_time,
                s.wall_time_s,
                s.particles.fluid,
                out.display()
            );
            if let Some(e) = s.max_u_p2_error {
                say!("max |u_p2 - reference| = {:.3}% of U ({})", 100.0 * e, s.reference.unwrap_or_default());
            }
            ExitCode::SUCCESS
        }
        Err(RunError::Diverged(d, _)) => {
            eprintln!("error: {d}\nwhat was written so far is in {}", out.display());
            ExitCode::from(EXIT_DIVERGED)
        }
        Err(RunError::Output(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(EXIT_INVALID)
        }
        Err(RunError::Io(e)) => {
            eprintln!(
                "error: {e:#}\nthe run stopped; what was written before is intact in {}",
                out.display()
            );
            ExitCode::from(EXIT_OUTPUT)
        }
    }
}
