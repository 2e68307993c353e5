//! The threads of one time step: the calling thread and the other workers of the current rayon
//! pool, which stay awake from one parallel loop of the step to the next.
//!
//! A step runs six to a dozen short parallel loops (≈ 0.3 ms each on the paper drop). Between two
//! of rayon's loops an idle worker falls asleep within some 30 µs and takes as long again to wake:
//! four context switches a step on the paper drop. Here each other worker of the pool takes one
//! helper job for the whole step, which spins (then yields) between loops. A loop hands out its
//! items one at a time, the caller taking them from the front and helpers from the back, so each
//! thread works on the same particles loop after loop and finds them in its cache (items handed
//! out in turn cost as much again as the sleeping did).
//!
//! Nothing waits for a helper to arrive: the calling thread takes items too, and waits only for
//! items a helper has already claimed. A worker that is busy elsewhere (a sweep runs several cases
//! on the pool) simply never joins, and the step runs on fewer threads; no co-scheduling is needed,
//! so there is no deadlock. Each item is computed the same way whichever thread takes it, and
//! [`Team::map_reduce`] reduces in item order, so results do not depend on the thread count.

use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::atomic::{AtomicBool, AtomicU16, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard};

/// The shared state of one step's team.
#[derive(Default)]
pub struct Team {
    /// The current loop, published by the caller.
    job: Mutex<Option<Job>>,
    /// Epoch of the latest loop (0: none yet); helpers watch it.
    epoch: AtomicU16,
    /// The items left to claim, `front..back`, with the loop's epoch: epoch << 48 | front << 24 |
    /// back. The caller claims from the front, helpers from the back, so that each thread works
    /// on the same part of the particles loop after loop, as it has them in its cache. A claim
    /// succeeds only in the current epoch, so a helper still holding an earlier loop's job can
    /// never run its closure.
    left: AtomicU64,
    /// Items of the current loop that have finished.
    done: AtomicUsize,
    /// Set when the step is over: helpers return.
    dismissed: AtomicBool,
    /// The first panic of a loop's items, raised again on the calling thread.
    panic: Mutex<Option<Box<dyn Any + Send>>>,
}

/// One parallel loop: call `f(k)` for every item k.
#[derive(Clone, Copy)]
struct Job {
    epoch: u16,
    /// The caller's closure with its lifetime erased (see [`Team::run`]).
    f: *const (dyn Fn(usize) + Sync),
}

// SAFETY: `f` points to a `Sync` closure, which may be called from any thread; it is called only
// while the loop that published it is running (see `Team::run`).
unsafe impl Send for Job {}

/// Most items of one loop (the counters of `left` have 24 bits).
const MAX_ITEMS: usize = 1 << 24;

/// Spins of a waiting thread before it starts yielding the core (≈ 1 µs each).
const SPINS: u32 = 64;

/// What the item of a loop has become.
enum Slot<T, R> {
    Item(T),
    Busy,
    Mapped(R),
}

/// Locks a mutex that no user code runs under (so a poisoned one holds a consistent value).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Waits until `ready()`: spins briefly, then yields the core between checks, so a thread that
/// waits for one that is not running gives it the core.
fn wait_until(ready: impl Fn() -> bool) {
    let mut spins = 0;
    while !ready() {
        if spins < SPINS {
            spins += 1;
            std::hint::spin_loop();
        } else {
            std::thread::yield_now();
        }
    }
}

impl Team {
    /// Runs `step` on the calling thread with a team of it and every other worker of the current
    /// rayon pool that is free to join.
    pub fn scope<R>(step: impl FnOnce(&Team) -> R) -> R {
        let team = Team::default();
        let helpers = rayon::current_num_threads().saturating_sub(1);
        if helpers == 0 {
            return step(&team);
        }
        rayon::in_place_scope(|s| {
            for _ in 0..helpers {
                s.spawn(|_| team.help());
            }
            // Dismiss the helpers even if `step` panics, or the scope would wait for them forever.
            struct Dismiss<'a>(&'a Team);
            impl Drop for Dismiss<'_> {
                fn drop(&mut self) {
                    self.0.dismissed.store(true, Ordering::Release);
                }
            }
            let _dismiss = Dismiss(&team);
            step(&team)
        })
    }

    /// Calls `f` on every item, on the threads of the team; items are handed out one at a time.
    pub fn for_each<T: Send>(&self, items: impl IntoIterator<Item = T>, f: impl Fn(T) + Sync) {
        self.map_reduce(items, f, (), |(), ()| ());
    }

    /// `reduce(… reduce(reduce(identity, map(item₀)), map(item₁)) …)` in item order, the maps on
    /// the threads of the team.
    pub fn map_reduce<T: Send, R: Send>(
        &self,
        items: impl IntoIterator<Item = T>,
        map: impl Fn(T) -> R + Sync,
        identity: R,
        reduce: impl Fn(R, R) -> R,
    ) -> R {
        let slots: Vec<Mutex<Slot<T, R>>> = items.into_iter().map(|t| Mutex::new(Slot::Item(t))).collect();
        self.run(slots.len(), &|k| {
            let Slot::Item(item) = std::mem::replace(&mut *lock(&slots[k]), Slot::Busy) else {
                unreachable!("item {k} claimed twice");
            };
            let r = map(item);
            *lock(&slots[k]) = Slot::Mapped(r);
        });
        slots.into_iter().fold(identity, |acc, slot| {
            match slot.into_inner().unwrap_or_else(|e| e.into_inner()) {
                Slot::Mapped(r) => reduce(acc, r),
                _ => unreachable!("every item of a finished loop has been mapped"),
            }
        })
    }

    /// Calls `f(k)` for k in 0..n on the calling thread and the helpers, and returns when all n
    /// calls have returned; a panic in one of them is raised here.
    fn run(&self, n: usize, f: &(dyn Fn(usize) + Sync)) {
        assert!(n < MAX_ITEMS, "{n} items in one parallel loop");
        // A team lives for one step, which runs up to some fifteen loops.
        let epoch = self.epoch.load(Ordering::Relaxed).checked_add(1).expect("65 535 loops in one step");
        // SAFETY: the lifetime of `f` is erased so that helpers can hold it. A helper calls it only
        // after claiming an index of this epoch (`claim`), which is possible only until all n are
        // claimed; this function returns only once every claimed call has returned (`done == n`),
        // and the next loop's epoch makes any stale copy of the job unclaimable.
        let f: *const (dyn Fn(usize) + Sync + '_) = f;
        let f: *const (dyn Fn(usize) + Sync + 'static) = unsafe { std::mem::transmute(f) };
        let job = Job { epoch, f };
        self.done.store(0, Ordering::Relaxed);
        self.left.store((epoch as u64) << 48 | n as u64, Ordering::Release);
        *lock(&self.job) = Some(job);
        self.epoch.store(epoch, Ordering::Release);
        self.work(job, Side::Front);
        wait_until(|| self.done.load(Ordering::Acquire) == n);
        if let Some(payload) = lock(&self.panic).take() {
            resume_unwind(payload);
        }
    }

    /// Claims and runs items of `job` from one side until none is left.
    fn work(&self, job: Job, side: Side) {
        while let Some(k) = self.claim(job, side) {
            // SAFETY: `k` was claimed in `job`'s epoch, so its loop is still running (see `run`).
            let f = unsafe { &*job.f };
            if let Err(payload) = catch_unwind(AssertUnwindSafe(|| f(k))) {
                lock(&self.panic).get_or_insert(payload);
            }
            self.done.fetch_add(1, Ordering::Release);
        }
    }

    /// The first (front) or last (back) unclaimed index of `job`, if `job` is still the current
    /// loop and one is left.
    fn claim(&self, job: Job, side: Side) -> Option<usize> {
        const MASK: u64 = (MAX_ITEMS - 1) as u64;
        let mut left = self.left.load(Ordering::Acquire);
        loop {
            let (epoch, front, back) = ((left >> 48) as u16, (left >> 24) & MASK, left & MASK);
            if epoch != job.epoch || front >= back {
                return None;
            }
            let (claimed, rest) = match side {
                Side::Front => (front, left + (1 << 24)),
                Side::Back => (back - 1, left - 1),
            };
            match self.left.compare_exchange_weak(left, rest, Ordering::AcqRel, Ordering::Acquire) {
                Ok(_) => return Some(claimed as usize),
                Err(now) => left = now,
            }
        }
    }

    /// A helper's loop: joins each new parallel loop until the step is over.
    fn help(&self) {
        let mut seen = 0;
        loop {
            wait_until(|| {
                self.dismissed.load(Ordering::Acquire) || self.epoch.load(Ordering::Acquire) != seen
            });
            if self.dismissed.load(Ordering::Acquire) {
                return;
            }
            let Some(job) = *lock(&self.job) else { continue };
            seen = job.epoch;
            self.work(job, Side::Back);
        }
    }
}

/// Which end of a loop's items a thread takes.
#[derive(Clone, Copy)]
enum Side {
    Front,
    Back,
}

/// Calls `f(i, slice, value)` on the threads of `team` for each i, where slice is
/// `data[start[i]..start[i + 1]]` and value is `per_target[i]`. Items of 64 targets (~10 µs on the
/// drop) keep the threads finishing together.
pub fn fill_ranges<T: Send, U: Send>(
    team: &Team,
    data: &mut [T],
    start: &[usize],
    per_target: &mut [U],
    f: impl Fn(usize, &mut [T], &mut U) + Sync,
) {
    const CHUNK: usize = 64;
    let n = start.len().saturating_sub(1);
    let mut chunks = Vec::with_capacity(n / CHUNK + 1);
    let (mut rest, mut rest_targets) = (data, &mut per_target[..n]);
    let mut offset = 0;
    for c0 in (0..n).step_by(CHUNK) {
        let c1 = (c0 + CHUNK).min(n);
        let (head, tail) = rest.split_at_mut(start[c1] - offset);
        let (targets, targets_tail) = rest_targets.split_at_mut(c1 - c0);
        chunks.push((c0, c1, head, targets));
        offset = start[c1];
        rest = tail;
        rest_targets = targets_tail;
    }
    team.for_each(chunks, |(c0, c1, chunk, targets)| {
        let base = start[c0];
        for (i, value) in (c0..c1).zip(targets) {
            f(i, &mut chunk[start[i] - base..start[i + 1] - base], value);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pool(threads: usize) -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool")
    }

    #[test]
    fn every_item_once_and_the_reduction_in_item_order() {
        for threads in [1, 2, 4] {
            let (sum, order) = pool(threads).install(|| {
                Team::scope(|team| {
                    let mut out = vec![0u64; 1000];
                    for round in 0..50u64 {
                        team.for_each(out.chunks_mut(7), |chunk| chunk.iter_mut().for_each(|x| *x += round));
                    }
                    let sum: u64 = out.iter().sum();
                    // String concatenation is not commutative: the order shows.
                    let order = team.map_reduce(0..20, |k| k.to_string(), String::new(), |a, b| a + &b + ",");
                    (sum, order)
                })
            });
            assert_eq!(sum, 1000 * (0..50).sum::<u64>(), "{threads} threads");
            assert_eq!(order, (0..20).map(|k| format!("{k},")).collect::<String>(), "{threads} threads");
        }
    }

    #[test]
    fn teams_on_a_busy_pool_do_not_wait_for_each_other() {
        // Four steps at once on a 2-thread pool: most helpers never join, and nothing hangs.
        let totals: Vec<u64> = pool(2).install(|| {
            use rayon::prelude::*;
            (0..4u64)
                .into_par_iter()
                .map(|s| Team::scope(|team| team.map_reduce(0..1000u64, |k| k * s, 0, |a, b| a + b)))
                .collect()
        });
        assert_eq!(totals, (0..4u64).map(|s| s * 999 * 1000 / 2).collect::<Vec<_>>());
    }

    #[test]
    fn a_panic_in_an_item_reaches_the_caller_after_the_loop() {
        let finished = AtomicUsize::new(0);
        let result = pool(2).install(|| {
            catch_unwind(AssertUnwindSafe(|| {
                Team::scope(|team| {
                    team.for_each(0..100, |k| {
                        assert_ne!(k, 37, "item 37");
                        finished.fetch_add(1, Ordering::Relaxed);
                    })
                })
            }))
        });
        assert!(result.is_err());
        assert_eq!(finished.load(Ordering::Relaxed), 99);
    }
}
