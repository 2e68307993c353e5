//! `ptt-sph bench`: particle-steps per second of fixed cases, one line per case and thread count:
//! `case=NAME particles=N threads=T particle_steps_per_s=X ...`.

use crate::case::Case;
use crate::scenario;
use crate::sph::Real;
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
/// impact.
pub const CASES: [BenchCase; 3] = [
    BenchCase { name: "channel-seed", file: "cases/poiseuille_ptt.toml", overrides: &[], steps: 400 },
    BenchCase {
        name: "channel-newtonian",
        file: "cases/poiseuille_newtonian.toml",
        overrides: &["channel.length=0.4", "discretisation.spacing=0.0025"],
        steps: 60,
    },
    // The paper drop at impact: free fall is uniform motion of a stress-free drop, so starting it
    // 0.6 mm above the plate at the impact speed gives the state with which it reaches the plate
    // (t = 0.0265 s of the full run); the 200 steps (0.7 ms) then include the wall, its mirrors
    // and the first spreading, which is what a drop run spends its time on.
    BenchCase {
        name: "drop-ptt",
        file: "cases/drop_ptt.toml",
        overrides: &["drop.centre=[0.0, 0.0106]", "drop.velocity=[0.0, -1.26]"],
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
    pub peak_heap_bytes_per_particle: Real,
}

impl BenchResult {
    /// `case=NAME particles=N threads=T particle_steps_per_s=X ...`
    pub fn line(&self, name: &str) -> String {
        format!(
            "case={name} particles={} threads={} particle_steps_per_s={:.0} neighbours={:.1} \
             wall_s_per_sim_ms={:.4} peak_heap_bytes_per_particle={:.0}",
            self.particles,
            self.threads,
            self.particle_steps_per_s,
            self.neighbours,
            self.wall_per_sim_ms,
            self.peak_heap_bytes_per_particle
        )
    }
}

/// Steps run before the clock starts: the first builds the neighbour lists and touches every
/// buffer for the first time (page faults, which do not share between threads).
const WARM_UP_STEPS: u64 = 5;

/// Runs `case` for its steps `repeats` times in a pool of `threads` and keeps the median rate.
pub fn measure(c: &BenchCase, threads: usize, repeats: usize) -> anyhow::Result<BenchResult> {
    let overrides: Vec<String> = c.overrides.iter().map(|s| s.to_string()).collect();
    let case = Case::load(std::path::Path::new(c.file), &overrides)?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    pool.install(|| {
        let mut rates = Vec::new();
        let mut last = None;
        for _ in 0..repeats.max(1) {
            let baseline = memory::reset_peak();
            let mut solver = scenario::build(&case);
            for _ in 0..WARM_UP_STEPS {
                solver.advance()?;
            }
            let start = Instant::now();
            for _ in 0..c.steps {
                solver.advance()?;
            }
            let secs = start.elapsed().as_secs_f64();
            let n = solver.n_fluid();
            let peak = memory::peak().saturating_sub(baseline) as Real / n as Real;
            rates.push(n as Real * c.steps as Real / secs);
            last =
                Some((n, solver.mean_neighbours(), secs / (c.steps as Real * solver.params.dt * 1e3), peak));
        }
        rates.sort_by(Real::total_cmp);
        let (particles, neighbours, wall_per_sim_ms, peak_heap_bytes_per_particle) =
            last.ok_or_else(|| anyhow::anyhow!("no repeat ran"))?;
        Ok(BenchResult {
            particles,
            neighbours,
            threads,
            particle_steps_per_s: rates[rates.len() / 2],
            wall_per_sim_ms,
            peak_heap_bytes_per_particle,
        })
    })
}

/// The render line and every case with 1 and 2 threads whose name contains `only`, one line each.
pub fn report(only: Option<&str>, repeats: usize, mut line: impl FnMut(String)) -> anyhow::Result<()> {
    if only.is_none_or(|o| "render".contains(o)) {
        let (n, s) = render_seconds(5 * repeats.max(1))?;
        line(format!("case=render-drop-ptt particles={n} frame=1280x720 seconds_per_frame={s:.4}"));
    }
    for case in CASES.iter().filter(|c| only.is_none_or(|o| c.name.contains(o))) {
        for threads in [1, 2] {
            let r = measure(case, threads, repeats).map_err(|e| e.context(format!("bench {}", case.name)))?;
            line(r.line(case.name));
        }
    }
    Ok(())
}

/// Heap bytes of the whole process, counted by the global allocator (installed in lib.rs).
pub mod memory {
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

    /// The system allocator with a count of live and peak bytes.
    pub struct Counting;

    static LIVE: AtomicUsize = AtomicUsize::new(0);
    static PEAK: AtomicUsize = AtomicUsize::new(0);

    fn grew(bytes: usize) {
        let now = LIVE.fetch_add(bytes, Relaxed) + bytes;
        PEAK.fetch_max(now, Relaxed);
    }

    // SAFETY: every call is passed on unchanged to the system allocator; only counters are added.
    unsafe impl GlobalAlloc for Counting {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            let p = unsafe { System.alloc(layout) };
            if !p.is_null() {
                grew(layout.size());
            }
            p
        }

        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            unsafe { System.dealloc(ptr, layout) };
            LIVE.fetch_sub(layout.size(), Relaxed);
        }

        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
            let p = unsafe { System.realloc(ptr, layout, new_size) };
            if !p.is_null() {
                LIVE.fetch_sub(layout.size(), Relaxed);
                grew(new_size);
            }
            p
        }
    }

    /// Sets the peak to the live heap and returns it [bytes].
    pub fn reset_peak() -> usize {
        let now = LIVE.load(Relaxed);
        PEAK.store(now, Relaxed);
        now
    }

    /// Largest live heap since the last reset [bytes].
    pub fn peak() -> usize {
        PEAK.load(Relaxed)
    }
}

/// Median time to render one 1280×720 frame of the paper-resolution PTT drop (7 854 particles),
/// coloured by |v|, over `repeats` renders [s].
pub fn render_seconds(repeats: usize) -> anyhow::Result<(usize, Real)> {
    let case = Case::load(std::path::Path::new("cases/drop_ptt.toml"), &[])?;
    let solver = scenario::build(&case);
    let snapshot = crate::render::Snapshot::of(&solver, &case);
    let settings = crate::render::FrameSettings::default();
    let mut times: Vec<Real> = (0..repeats.max(1))
        .map(|_| {
            let start = Instant::now();
            let img = crate::render::render(&snapshot, &settings);
            std::hint::black_box(img);
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(Real::total_cmp);
    Ok((solver.n_fluid(), times[times.len() / 2]))
}

/// One soak report of the seed channel.
pub struct SoakReport {
    pub step: u64,
    pub time: Real,
    /// (M − M₀)/M₀.
    pub mass_change: Real,
    /// mean ρ/ρ₀ − 1.
    pub mean_density_drift: Real,
    /// max_y |τ_xy(y) + τ_xy(L − y)| / max|τ_xy| (τ_xy is odd about the centreline).
    pub tau_antisymmetry: Real,
    /// max_y |u(y) − u(L − y)| / max u.
    pub u_asymmetry: Real,
    /// max |v| over the fluid (the flow is parallel: v = 0 exactly).
    pub max_v: Real,
}

/// Runs the seed PTT channel for `steps`, calling `report` every `every` steps.
pub fn soak(steps: u64, every: u64, mut report: impl FnMut(&SoakReport)) -> anyhow::Result<()> {
    let case = Case::load(std::path::Path::new("cases/poiseuille_ptt.toml"), &["time.end=1e9".into()])?;
    let mut solver = scenario::build(&case);
    let height = match case.geometry() {
        crate::case::Geometry::Channel(c) => c.height,
        crate::case::Geometry::Drop(_) => anyhow::bail!("the soak case must be a channel"),
    };
    let m0 = solver.total_mass();
    let rho0 = solver.params.eos.rho0;
    for _ in 0..steps {
        solver.advance()?;
        if solver.step.is_multiple_of(every.max(1)) || solver.step == steps {
            let profile = crate::analysis::probes::channel_profile(&solver, height, 40);
            let n = profile.len();
            let tau_max = profile.iter().fold(0.0, |a: Real, p| a.max(p[2].abs())).max(1e-300);
            let u_max = profile.iter().fold(0.0, |a: Real, p| a.max(p[1].abs())).max(1e-300);
            let (mut ta, mut ua) = (0.0, 0.0);
            for k in 0..n {
                ta = Real::max(ta, (profile[k][2] + profile[n - 1 - k][2]).abs() / tau_max);
                ua = Real::max(ua, (profile[k][1] - profile[n - 1 - k][1]).abs() / u_max);
            }
            let s = &solver.state;
            report(&SoakReport {
                step: solver.step,
                time: solver.time,
                mass_change: solver.total_mass() / m0 - 1.0,
                mean_density_drift: s.rho.iter().sum::<Real>() / (s.len() as Real * rho0) - 1.0,
                tau_antisymmetry: ta,
                u_asymmetry: ua,
                max_v: s.v.iter().fold(0.0, |a: Real, v| a.max(v.y.abs())),
            });
        }
    }
    Ok(())
}
