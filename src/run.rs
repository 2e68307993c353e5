//! The run driver: a case's solver advanced step by step towards its end time, with the
//! reference solution beside it, and one sampling rule for everything that watches a run.
//!
//! Every consumer — the headless run's files, the explorer's plots, the in-memory runs of the
//! tests and figures, the soak and the bench — is a closure called after each step by
//! [`Run::advance`]; it asks [`Run::due`] whether an interval of simulated time has passed.

use crate::analysis::analytical::LineState;
use crate::analysis::probes::{ProbeRow, Reference};
use crate::case::Case;
use crate::scenario;
use crate::sph::{Divergence, Real, SavedSolver, Solver};
use std::ops::ControlFlow;

/// A case's simulation in progress.
pub struct Run {
    pub case: Case,
    pub solver: Solver,
    /// The exact or method-of-lines solution of the case, when it has one; it advances only when
    /// asked ([`Run::probes`]), to the solver's time.
    pub reference: Option<Reference>,
    /// Step and time at which the current Δt took effect (the explorer can change it mid-run):
    /// the origin of every interval counted in steps.
    origin: (u64, Real),
}

/// How a call of [`Run::advance`] ended.
#[derive(Debug)]
pub enum Advanced<B> {
    /// It took the steps it was given; the end time is still ahead.
    Steps,
    /// The run reached its end time.
    Finished,
    Diverged(Box<Divergence>),
    /// The closure broke off with this value.
    Broke(B),
}

impl Run {
    /// A run of `case` from its initial state.
    pub fn new(case: Case) -> Self {
        let solver = scenario::build(&case);
        let reference = reference_of(&case);
        Self { case, solver, reference, origin: (0, 0.0) }
    }

    /// A run of `case` continued from a solver's saved values and, where the case has a
    /// time-stepped reference, that reference's saved values.
    pub fn resume(case: Case, saved: SavedSolver, reference_state: Option<LineState>) -> Self {
        let mut reference = reference_of(&case);
        if let Some(r) = reference.as_mut() {
            r.restore(reference_state);
        }
        let solver = Solver::resume(scenario::params(&case), saved);
        Self { case, solver, reference, origin: (0, 0.0) }
    }

    /// New parameters for the running simulation (rheology, artificial stress, end time; not the
    /// geometry), without laying out particles; intervals count from here when Δt changes.
    pub fn retune(&mut self, case: Case) {
        let params = scenario::retuned(&self.solver.params, &case);
        if params.dt != self.solver.params.dt {
            self.origin = (self.solver.step, self.solver.time);
        }
        self.solver.params = params;
        self.reference = reference_of(&case);
        self.case = case;
    }

    /// The step at which the run reaches `time.end` (the last step may end just past it).
    pub fn end_step(&self) -> u64 {
        let (step, time) = self.origin;
        step + ((self.case.time().end - time) / self.solver.params.dt - 1e-9).ceil().max(0.0) as u64
    }

    pub fn finished(&self) -> bool {
        self.solver.step >= self.end_step()
    }

    /// Whether `interval` of simulated time has passed since the last time it was due (a whole
    /// number of steps, at least one), or the run has just finished.
    pub fn due(&self, interval: Real) -> bool {
        let every = ((interval / self.solver.params.dt).round() as u64).max(1);
        (self.solver.step - self.origin.0).is_multiple_of(every) || self.finished()
    }

    /// Brings the reference solution to the solver's time.
    pub fn advance_reference(&mut self) {
        if let Some(r) = self.reference.as_mut() {
            r.advance_to(self.solver.time);
        }
    }

    /// The probes of the current state, with the reference advanced to it.
    pub fn probes(&mut self) -> ProbeRow {
        self.advance_reference();
        self.case.flow().probes(&self.solver, self.reference.as_ref())
    }

    /// Advances up to `steps` steps, stopping at the end time, calling `each` after every step;
    /// `each` may break off the run with a value.
    pub fn advance<B>(
        &mut self,
        steps: u64,
        mut each: impl FnMut(&mut Run) -> ControlFlow<B>,
    ) -> Advanced<B> {
        for _ in 0..steps {
            if self.finished() {
                return Advanced::Finished;
            }
            if let Err(d) = self.solver.advance() {
                return Advanced::Diverged(Box::new(d));
            }
            if let ControlFlow::Break(b) = each(self) {
                return Advanced::Broke(b);
            }
        }
        if self.finished() { Advanced::Finished } else { Advanced::Steps }
    }

    /// Advances to the end time, calling `each` after every step.
    pub fn complete<B>(&mut self, each: impl FnMut(&mut Run) -> ControlFlow<B>) -> Advanced<B> {
        self.advance(u64::MAX, each)
    }
}

/// The exact or method-of-lines solution of a case's flow and fluid, when it has one.
pub fn reference_of(case: &Case) -> Option<Reference> {
    case.flow().reference(case.fluid().density, case.rheology(), case.walls().slip_length)
}

/// Runs a case in memory (no files) to its end time, calling `each_step` after every step;
/// returns the solver at the end or the divergence.
pub fn simulate(case: &Case, mut each_step: impl FnMut(&Solver)) -> Result<Solver, Box<Divergence>> {
    let mut run = Run::new(case.clone());
    match run.complete(|r| {
        each_step(&r.solver);
        ControlFlow::<()>::Continue(())
    }) {
        Advanced::Diverged(d) => Err(d),
        _ => Ok(run.solver),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_ends_at_the_step_the_case_names_and_samples_on_its_interval() {
        let case = Case::builtin("poiseuille_ptt", &["time.end=0.02".into()]).unwrap();
        let (steps, dt) = (case.steps(), case.dt());
        let every = (case.output().probe_interval / dt).round() as u64;
        let mut run = Run::new(case);
        let mut sampled = Vec::new();
        let ended = run.complete(|r| {
            if r.due(r.case.output().probe_interval) {
                sampled.push(r.solver.step);
            }
            ControlFlow::<()>::Continue(())
        });
        assert!(matches!(ended, Advanced::Finished));
        assert_eq!(run.solver.step, steps);
        let expected: Vec<u64> = (1..=steps).filter(|s| s % every == 0 || *s == steps).collect();
        assert_eq!(sampled, expected);
        // Raising the end time lets a finished run go on; intervals keep their origin.
        run.retune(run.case.with_overrides(&["time.end=0.03".into()]).unwrap());
        assert!(matches!(run.advance(1, |_| ControlFlow::<()>::Continue(())), Advanced::Steps));
        assert_eq!(run.solver.step, steps + 1);
    }

    #[test]
    fn a_changed_time_step_counts_intervals_and_the_end_from_where_it_changed() {
        let case = Case::builtin("poiseuille_ptt", &["time.end=0.02".into()]).unwrap();
        let mut run = Run::new(case.clone());
        run.advance(10, |_| ControlFlow::<()>::Continue(()));
        let (step, time) = (run.solver.step, run.solver.time);
        let slower = case.with_overrides(&[format!("time.dt={}", 0.5 * run.solver.params.dt)]).unwrap();
        run.retune(slower);
        let dt = run.solver.params.dt;
        assert_eq!(run.end_step(), step + ((0.02 - time) / dt - 1e-9).ceil() as u64);
        assert!(run.due(dt * 7.0));
        run.advance(1, |_| ControlFlow::<()>::Continue(()));
        assert!(!run.due(dt * 7.0));
    }
}
