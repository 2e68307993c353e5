//! `ptt-sph bench`: particle-steps per second of fixed cases, one line per case and thread count:
//! `case=NAME particles=N threads=T particle_steps_per_s=X ...`.

use crate::case::Case;
use crate::run::{Advanced, Run};
use crate::sph::Real;
use std::ops::ControlFlow;
use std::sync::Barrier;
use std::time::Instant;

/// A benchmark case: a shipped case file with overrides.
pub struct BenchCase {
    pub name: &'static str,
    pub file: &'static str,
    pub overrides: &'static [&'static str],
    pub steps: u64,
}

/// The seed channel, the PySPH-comparable Newtonian channel (walls at y = 0 and 1, periodic length
/// 0.4, r₀ = 1/400: 64 000 fluid particles, h = 0.9 r₀), and the paper-resolution PTT drop at
/// impact, planar and round (the same drop, axisymmetric: half as many particles, with the axis
/// ghosts and the hoop terms).
/// The drop's other fluids (Giesekus, FENE-P, Carreau–Yasuda) give the new models' cost per
/// particle-step beside drop-ptt's.
pub const CASES: [BenchCase; 7] = [
    BenchCase { name: "channel-seed", file: "poiseuille_ptt", overrides: &[], steps: 400 },
    BenchCase {
        name: "channel-newtonian",
        file: "poiseuille_newtonian",
        overrides: &["channel.length=0.4", "discretisation.spacing=0.0025"],
        steps: 60,
    },
    // The paper drop from 0.6 mm above the plate in its free-fall state (case file), so that the
    // 200 steps (0.7 ms) include the wall, its mirrors and the first spreading, which is what a
    // drop run spends its time on.
    BenchCase { name: "drop-ptt", file: "drop_ptt_impact", overrides: &[], steps: 200 },
    BenchCase {
        name: "drop-round",
        file: "drop_ptt_impact",
        overrides: &["drop.symmetry=axisymmetric"],
        steps: 200,
    },
    BenchCase {
        name: "drop-giesekus",
        file: "drop_ptt_impact",
        overrides: &["model.constitutive=giesekus", "model.alpha=0.2"],
        steps: 200,
    },
    BenchCase {
        name: "drop-fene-p",
        file: "drop_ptt_impact",
        overrides: &["model.constitutive=fene-p", "model.extensibility=100"],
        steps: 200,
    },
    BenchCase {
        name: "drop-carreau",
        file: "drop_ptt_impact",
        overrides: &["model.constitutive=carreau-yasuda", "model.power_index=0.5", "model.carreau_we=1"],
        steps: 200,
    },
];

/// One measurement.
pub struct BenchResult {
    pub particles: usize,
    pub neighbours: Real,
    pub threads: usize,
    pub particle_steps_per_s: Real,
    pub wall_per_sim_ms: Real,
    /// Peak heap added while the solver was built and run, per fluid particle [bytes]; the
    /// solver's whole working memory (state, walls, mirrors, neighbour lists, pair kernels).
    /// `None` where the counting allocator is not installed ([`crate::memory`]).
    pub peak_heap_bytes_per_particle: Option<Real>,
    /// Median over the repeats of this rate over the 1-thread rate of the same repeat (for
    /// more than one thread).
    pub speedup: Option<Real>,
    /// Median over the repeats of [`copies_rate`] over the 1-thread rate of the same repeat (on
    /// the 2-thread line): what this machine gives two threads with nothing shared, for the work
    /// of this very case, to read `speedup` against.
    pub copies_speedup: Option<Real>,
}

impl BenchResult {
    /// `case=NAME particles=N threads=T particle_steps_per_s=X ...`
    pub fn line(&self, name: &str) -> String {
        let speedup = self.speedup.map_or(String::new(), |s| format!(" speedup={s:.3}"));
        let copies = self.copies_speedup.map_or(String::new(), |s| format!(" copies_speedup={s:.3}"));
        let peak = self.peak_heap_bytes_per_particle.map_or("unmeasured".into(), |p| format!("{p:.0}"));
        format!(
            "case={name} particles={} threads={} particle_steps_per_s={:.0} neighbours={:.1} \
             wall_s_per_sim_ms={:.4} peak_heap_bytes_per_particle={peak}{speedup}{copies}",
            self.particles, self.threads, self.particle_steps_per_s, self.neighbours, self.wall_per_sim_ms,
        )
    }
}

/// Steps run before the clock starts: the first builds the neighbour lists and touches every
/// buffer for the first time (page faults, which do not share between threads).
const WARM_UP_STEPS: u64 = 5;

/// The thread counts measured.
const THREADS: [usize; 2] = [1, 2];

fn pool(threads: usize) -> anyhow::Result<rayon::ThreadPool> {
    Ok(rayon::ThreadPoolBuilder::new().num_threads(threads).build()?)
}

/// A thread pool of each count of [`THREADS`].
fn pools() -> anyhow::Result<[rayon::ThreadPool; 2]> {
    Ok([pool(THREADS[0])?, pool(THREADS[1])?])
}

/// One timed run of a case: rate, particles, neighbours, simulated time per step, peak heap.
struct Timed {
    rate: Real,
    particles: usize,
    neighbours: Real,
    sim_ms_per_step: Real,
    peak: Option<Real>,
}

/// A run of the case after its warm-up steps; it has no end time (the bench counts steps).
fn warmed_up(case: &Case) -> anyhow::Result<Run> {
    let unending = case.with_overrides(&["time.end=1e30".into()])?;
    let mut run = Run::new(unending);
    take_steps(&mut run, WARM_UP_STEPS)?;
    Ok(run)
}

fn take_steps(run: &mut Run, steps: u64) -> anyhow::Result<()> {
    match run.advance(steps, |_| ControlFlow::<()>::Continue(())) {
        Advanced::Diverged(d) => Err((*d).into()),
        _ => Ok(()),
    }
}

/// Wall time of `steps` steps [s].
fn seconds_of(run: &mut Run, steps: u64) -> anyhow::Result<Real> {
    let start = Instant::now();
    take_steps(run, steps)?;
    Ok(start.elapsed().as_secs_f64())
}

fn run_once(case: &Case, steps: u64) -> anyhow::Result<Timed> {
    let baseline = crate::memory::reset_peak();
    let mut run = warmed_up(case)?;
    let secs = seconds_of(&mut run, steps)?;
    let solver = &run.solver;
    let n = solver.n_fluid();
    Ok(Timed {
        rate: n as Real * steps as Real / secs,
        particles: n,
        neighbours: solver.mean_neighbours(),
        sim_ms_per_step: solver.params.dt * 1e3,
        peak: crate::memory::peak_since(baseline).map(|p| p as Real / n as Real),
    })
}

/// Particle-steps per second of one thread on the bench's `drop-ptt` case (the drop at impact,
/// what a drop run spends its time on), from one run of 50 steps: the rate a sweep plan sizes each
/// job's run time by.
pub fn single_thread_rate() -> anyhow::Result<Real> {
    let c = CASES
        .iter()
        .find(|c| c.name == "drop-ptt")
        .ok_or_else(|| anyhow::anyhow!("no drop-ptt bench case"))?;
    let case = Case::builtin(c.file, &[])?;
    Ok(pool(1)?.install(|| run_once(&case, 50))?.rate)
}

/// Particle-steps per second of two copies of the case run at once, each on its own 1-thread
/// pool (nothing shared but the machine), their clocks started together: 2 · particles · steps /
/// the time until both have finished.
fn copies_rate(case: &Case, steps: u64, pools: &[rayon::ThreadPool; 2]) -> anyhow::Result<Real> {
    let start = Barrier::new(pools.len());
    let copy = |pool: &rayon::ThreadPool| {
        pool.install(|| {
            let warm = warmed_up(case);
            start.wait(); // also when the warm-up failed, so that the other copy is not left waiting
            let mut run = warm?;
            Ok::<_, anyhow::Error>((run.solver.n_fluid(), seconds_of(&mut run, steps)?))
        })
    };
    let runs = std::thread::scope(|s| {
        let handles = pools.each_ref().map(|pool| s.spawn(move || copy(pool)));
        handles.map(|h| h.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)))
    });
    let (mut work, mut secs) = (0.0, 0.0);
    for run in runs {
        let (n, s) = run?;
        work += n as Real * steps as Real;
        secs = Real::max(secs, s);
    }
    Ok(work / secs)
}

fn median(mut values: Vec<Real>) -> Real {
    values.sort_by(Real::total_cmp);
    values[values.len() / 2]
}

/// Runs `case` for its steps `repeats` times with each thread count of [`THREADS`] and as two
/// copies at once ([`copies_rate`]), the three taking turns within each repeat so that a slow
/// spell of a shared machine falls on all of them; keeps the median rate of each count and the
/// medians of the per-repeat speed-ups.
pub fn measure(c: &BenchCase, repeats: usize) -> anyhow::Result<Vec<BenchResult>> {
    let overrides: Vec<String> = c.overrides.iter().map(|s| s.to_string()).collect();
    let case = Case::builtin(c.file, &overrides)?;
    let (pools, copy_pools) = (pools()?, [pool(1)?, pool(1)?]);
    let mut runs: Vec<Vec<Timed>> = THREADS.iter().map(|_| Vec::new()).collect();
    let mut copies = Vec::new();
    for _ in 0..repeats.max(1) {
        for (pool, runs) in pools.iter().zip(&mut runs) {
            runs.push(pool.install(|| run_once(&case, c.steps))?);
        }
        copies.push(copies_rate(&case, c.steps, &copy_pools)?);
    }
    let serial: Vec<Real> = runs[0].iter().map(|r| r.rate).collect();
    let copies_speedup = median(copies.iter().zip(&serial).map(|(c, s)| c / s).collect());
    Ok(THREADS
        .iter()
        .zip(&runs)
        .map(|(&threads, runs)| {
            let last = &runs[runs.len() - 1];
            let ratios = runs.iter().zip(&serial).map(|(r, s)| r.rate / s).collect();
            let rate = median(runs.iter().map(|r| r.rate).collect());
            BenchResult {
                particles: last.particles,
                neighbours: last.neighbours,
                threads,
                particle_steps_per_s: rate,
                // From the median rate, as particle_steps_per_s is, not from one repeat.
                wall_per_sim_ms: last.particles as Real / (rate * last.sim_ms_per_step),
                peak_heap_bytes_per_particle: last.peak,
                speedup: (threads > 1).then(|| median(ratios)),
                copies_speedup: (threads == 2).then_some(copies_speedup),
            }
        })
        .collect())
}

/// The machine's own limit on the 2-thread speed-up: independent arithmetic on each thread (square
/// roots and divisions, as in the pair loops, with no shared data and no synchronisation), run on 1
/// and 2 threads in turn; the median over `repeats` of 2 · t(1 thread) / t(2 threads, twice the work).
/// On a shared virtual machine this is below 2, and it is what the cases' speed-ups compare with.
pub fn parallel_ceiling(repeats: usize) -> anyhow::Result<Real> {
    fn spin(seed: Real) -> Real {
        let mut a: [Real; 8] = std::array::from_fn(|k| seed + k as Real);
        for _ in 0..4_000_000 {
            for x in &mut a {
                *x = (*x + 1.5).sqrt() + 1.0 / (*x + 2.0);
            }
        }
        a.iter().sum()
    }
    let [one, two] = pools()?;
    let timed = |f: &dyn Fn()| {
        let start = Instant::now();
        f();
        start.elapsed().as_secs_f64()
    };
    let ratios = (0..repeats.max(1))
        .map(|_| {
            let t1 = timed(&|| {
                std::hint::black_box(one.install(|| spin(std::hint::black_box(0.5))));
            });
            let t2 = timed(&|| {
                std::hint::black_box(two.install(|| rayon::join(|| spin(0.5), || spin(1.5))));
            });
            2.0 * t1 / t2
        })
        .collect();
    Ok(median(ratios))
}

/// The render line, the machine's ceiling and every case with 1 and 2 threads whose name contains
/// `only`, one line each.
pub fn report(only: Option<&str>, repeats: usize, mut line: impl FnMut(String)) -> anyhow::Result<()> {
    if only.is_none_or(|o| "ceiling".contains(o)) {
        let ceiling = parallel_ceiling(5 * repeats.max(1))?;
        line(format!("case=ceiling threads={} speedup={ceiling:.3}", THREADS[1]));
    }
    if only.is_none_or(|o| "render".contains(o)) {
        let (n, s) = render_seconds(5 * repeats.max(1))?;
        line(format!("case=render-drop-ptt particles={n} frame=1280x720 seconds_per_frame={s:.4}"));
    }
    for case in CASES.iter().filter(|c| only.is_none_or(|o| c.name.contains(o))) {
        let results = measure(case, repeats).map_err(|e| e.context(format!("bench {}", case.name)))?;
        for r in results {
            line(r.line(case.name));
        }
    }
    Ok(())
}

/// Median time to render one 1280×720 frame of the paper-resolution PTT drop (7 854 particles),
/// coloured by |v|, over `repeats` renders [s].
pub fn render_seconds(repeats: usize) -> anyhow::Result<(usize, Real)> {
    let case = Case::builtin("drop_ptt", &[])?;
    let solver = crate::scenario::build(&case);
    let snapshot = crate::render::Snapshot::of(&solver, &case);
    let settings = crate::render::FrameSettings::default();
    let times = (0..repeats.max(1))
        .map(|_| {
            let start = Instant::now();
            let img = crate::render::render(&snapshot, &settings);
            std::hint::black_box(img);
            start.elapsed().as_secs_f64()
        })
        .collect();
    Ok((solver.n_fluid(), median(times)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The drop bench must run the paper drop, not a faster or more viscous one: the free fall of
    /// the full case brings the drop to the bench's start with the bench's speed, η, λ₁, c and Δt
    /// agree to the digits given, and every other value of the two case files is the same.
    #[test]
    fn the_drop_bench_starts_the_paper_drop_in_its_free_fall_state() {
        let bench = CASES.iter().find(|c| c.name == "drop-ptt").unwrap();
        let at_impact = Case::builtin(bench.file, &[]).unwrap();
        let full = Case::builtin("drop_ptt", &[]).unwrap();
        let drop_of =
            |c: &Case| c.flow().as_any().downcast_ref::<crate::flow::drop::Drop>().cloned().unwrap();
        let (d0, d1) = (drop_of(&full), drop_of(&at_impact));
        let g = d0.gravity.abs();
        // Time of the free fall from the release height to the bench's start, and the speed there.
        let (v0, fall) = (-d0.velocity[1], d0.centre[1] - d1.centre[1]);
        let t0 = ((v0 * v0 + 2.0 * g * fall).sqrt() - v0) / g;
        let close = |a: Real, b: Real| (a / b - 1.0).abs() < 1e-6;
        assert!(close(-d1.velocity[1], v0 + g * t0), "speed {} against {}", -d1.velocity[1], v0 + g * t0);
        assert!(close(at_impact.time().end + t0, full.time().end), "end {} + {t0}", at_impact.time().end);
        let (p0, p1) = (full.physics(), at_impact.physics());
        for (what, a, b) in [
            ("eta", p1.eta, p0.eta),
            ("lambda", p1.lambda, p0.lambda),
            ("c", p1.sound_speed, p0.sound_speed),
            ("dt", at_impact.dt(), full.dt()),
        ] {
            assert!(close(a, b), "{what}: bench {a} against the paper drop's {b}");
        }
        // The paper drop with the bench's name, start, Re, We, c and end is the bench's case.
        let m = at_impact.model();
        let sets = [
            format!("name={}", at_impact.name()),
            format!("description={:?}", at_impact.description()),
            format!("drop.centre=[{}, {}]", d1.centre[0], d1.centre[1]),
            format!("drop.velocity=[{}, {}]", d1.velocity[0], d1.velocity[1]),
            format!("model.re={}", m.re),
            format!("model.we={}", m.we.unwrap()),
            format!("fluid.sound_speed={}", at_impact.fluid().sound_speed.unwrap()),
            format!("time.end={}", at_impact.time().end),
        ];
        let same = full.with_overrides(&sets).unwrap();
        assert_eq!(same, at_impact, "the two drop cases differ in more than the start");
    }
}
