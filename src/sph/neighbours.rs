//! Cell-linked-list neighbour search, optionally periodic in x.
//!
//! Targets (the particles that gather) are the first `n_targets` positions; every position is a
//! candidate. The result is a compressed list per target, in a fixed order (cells in raster order,
//! particles by index inside a cell), so every pass that walks it sums in the same order for any
//! thread count.
//!
//! The lists hold indices only: the solver builds them with a skin (a radius larger than the
//! kernel support) and recomputes distances on every evaluation until a particle has moved
//! half the skin.

use super::Real;
use crate::team::Team;
use glam::DVec2;
use std::ops::Range;

/// Periodicity in x: positions live in [x_min, x_min + length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicX {
    pub x_min: Real,
    pub length: Real,
}

impl PeriodicX {
    /// Minimum-image displacement x_i − x_j, for |d.x| < 1.5 length (positions are wrapped, so
    /// |d.x| < length). Branches instead of `round`, which is a library call on baseline x86-64.
    #[inline]
    pub fn wrap_delta(&self, mut d: DVec2) -> DVec2 {
        let half = 0.5 * self.length;
        if d.x > half {
            d.x -= self.length;
        } else if d.x < -half {
            d.x += self.length;
        }
        d
    }

    /// Brings a position back into [x_min, x_min + length).
    pub fn wrap_position(&self, mut x: DVec2) -> DVec2 {
        x.x = self.x_min + (x.x - self.x_min).rem_euclid(self.length);
        if x.x >= self.x_min + self.length {
            x.x = self.x_min; // rem_euclid may round up to `length`
        }
        x
    }
}

/// Displacement x_i − x_j with the periodic minimum image where there is one.
pub fn delta(periodic: Option<PeriodicX>, x_i: DVec2, x_j: DVec2) -> DVec2 {
    match periodic {
        Some(p) => p.wrap_delta(x_i - x_j),
        None => x_i - x_j,
    }
}

/// Neighbour lists in compressed form: the neighbours j of target i are `pairs[start[i]..start[i + 1]]`.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    pub start: Vec<usize>,
    pub pairs: Vec<u32>,
    // Scratch reused between builds.
    cell_of: Vec<usize>,
    cell_start: Vec<usize>,
    sorted: Vec<u32>,
    /// Positions in the order of `sorted`, so that a cell's candidates are read contiguously.
    sorted_x: Vec<DVec2>,
    /// Per block of targets: their neighbours and the count of each target.
    blocks: Vec<(Vec<u32>, Vec<usize>)>,
}

/// Targets per block of the parallel search, and positions per item of the other parallel loops.
const BLOCK: usize = 256;

impl NeighbourList {
    pub fn of(&self, i: usize) -> &[u32] {
        &self.pairs[self.start[i]..self.start[i + 1]]
    }

    pub fn n_targets(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// Rebuilds the lists for `positions[..n_targets]` against all `positions` within `radius`,
    /// leaving out the pairs of two particles in `rigid` (wall dummies, which move with their wall:
    /// such a pair adds nothing to any sum). Requires a periodic length of at least 2·radius
    /// (checked when the case is validated).
    pub fn build(
        &mut self,
        team: &Team,
        positions: &[DVec2],
        n_targets: usize,
        radius: Real,
        periodic: Option<PeriodicX>,
        rigid: Range<usize>,
    ) {
        let grid = Grid::new(team, positions, &rigid, radius, periodic);
        // Counting sort of the particles in the grid's window by cell, stable in particle index.
        let cells = grid.nx * grid.ny;
        self.cell_of.resize(positions.len(), 0);
        team.for_each(self.cell_of.chunks_mut(BLOCK).zip(positions.chunks(BLOCK)), |(cell_of, xs)| {
            for (c, &x) in cell_of.iter_mut().zip(xs) {
                *c = grid.cell_index(x).unwrap_or(cells);
            }
        });
        self.cell_start.clear();
        self.cell_start.resize(cells + 2, 0);
        for &c in &self.cell_of {
            self.cell_start[c + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_start.truncate(cells + 1);
        self.sorted.clear();
        self.sorted.resize(self.cell_start[cells], 0);
        let mut fill = self.cell_start.clone();
        for (p, &c) in self.cell_of.iter().enumerate() {
            if c < cells {
                self.sorted[fill[c]] = p as u32;
                fill[c] += 1;
            }
        }
        self.sorted_x.resize(self.sorted.len(), DVec2::ZERO);
        team.for_each(self.sorted_x.chunks_mut(BLOCK).zip(self.sorted.chunks(BLOCK)), |(xs, ps)| {
            for (x, &p) in xs.iter_mut().zip(ps) {
                *x = positions[p as usize];
            }
        });

        let search = Search {
            grid: &grid,
            positions,
            cell_start: &self.cell_start,
            sorted: &self.sorted,
            sorted_x: &self.sorted_x,
            radius2: radius * radius,
            rigid,
        };
        // Each block of targets searches once into its own buffer; the buffers are then joined in
        // block order, so the result does not depend on the thread count.
        self.blocks.resize_with(n_targets.div_ceil(BLOCK), Default::default);
        team.for_each(self.blocks.iter_mut().enumerate(), |(b, block)| {
            // The buffers grow on this thread's stack: the headers of neighbouring blocks share a
            // cache line, which two threads writing them at every push would pass back and forth.
            let (mut pairs, mut counts) = std::mem::take(block);
            pairs.clear();
            counts.clear();
            for i in b * BLOCK..((b + 1) * BLOCK).min(n_targets) {
                let before = pairs.len();
                search.visit(i, &mut pairs);
                counts.push(pairs.len() - before);
            }
            *block = (pairs, counts);
        });
        // Join: each block copies its pairs and its targets' starts into place.
        let total = self.blocks.iter().map(|(pairs, _)| pairs.len()).sum();
        self.start.resize(n_targets + 1, 0);
        self.pairs.resize(total, 0);
        self.start[0] = 0;
        let (mut start, mut pairs, mut offset) = (&mut self.start[1..], &mut self.pairs[..], 0);
        let mut jobs = Vec::with_capacity(self.blocks.len());
        for block in &self.blocks {
            let (block_start, rest_start) = start.split_at_mut(block.1.len());
            let (block_pairs, rest_pairs) = pairs.split_at_mut(block.0.len());
            jobs.push((block, block_start, block_pairs, offset));
            (start, pairs, offset) = (rest_start, rest_pairs, offset + block.0.len());
        }
        team.for_each(jobs, |((from, counts), start, pairs, mut offset)| {
            pairs.copy_from_slice(from);
            for (s, c) in start.iter_mut().zip(counts) {
                offset += c;
                *s = offset;
            }
        });
    }
}

/// The cells of side ≥ radius, in raster order, of the window of a grid anchored at the lowest
/// position: the window covers the non-rigid particles and their reach, and leaves out the rest
/// of a wall (the drop's plate is 25 times as wide as the drop). Cell boundaries do not depend on
/// the window, so neither does the order of the lists.
struct Grid {
    origin: DVec2,
    cell: DVec2,
    /// Grid coordinates of the window's first cell.
    first: (i64, i64),
    nx: usize,
    ny: usize,
    periodic: Option<PeriodicX>,
}

impl Grid {
    fn new(
        team: &Team,
        positions: &[DVec2],
        rigid: &Range<usize>,
        radius: Real,
        periodic: Option<PeriodicX>,
    ) -> Self {
        let empty = (DVec2::splat(Real::INFINITY), DVec2::splat(Real::NEG_INFINITY));
        let span = |(lo, hi): (DVec2, DVec2), (a, b): (DVec2, DVec2)| (lo.min(a), hi.max(b));
        let bounds = |xs: &[DVec2]| {
            let run = |xs: &[DVec2]| xs.iter().fold(empty, |acc, &x| span(acc, (x, x)));
            team.map_reduce(xs.chunks(BLOCK), run, empty, span)
        };
        let (lo, hi) = bounds(positions);
        let (lo, hi) = if positions.is_empty() { (DVec2::ZERO, DVec2::ONE) } else { (lo, hi) };
        let (free_lo, free_hi) = {
            let (a, b) = bounds(&positions[..rigid.start.min(positions.len())]);
            let (c, d) = bounds(&positions[rigid.end.min(positions.len())..]);
            let (free_lo, free_hi) = (a.min(c), b.max(d));
            // Without free particles no pair is kept: any window will do.
            if free_lo.x > free_hi.x { (lo, lo) } else { (free_lo, free_hi) }
        };
        let (free_lo, free_hi) = (free_lo - DVec2::splat(radius), free_hi + DVec2::splat(radius));
        let mut grid = Self { origin: lo, cell: DVec2::splat(radius), first: (0, 0), nx: 1, ny: 1, periodic };
        if let Some(p) = periodic {
            // Cells tile the period exactly, each at least `radius` wide.
            let nx = ((p.length / radius).floor() as usize).max(1);
            grid.origin.x = p.x_min;
            grid.cell.x = p.length / nx as Real;
            grid.nx = nx;
        }
        let last = grid.global(hi.min(free_hi));
        let first = grid.global(free_lo);
        grid.first = (if periodic.is_some() { 0 } else { first.0 }, first.1);
        if periodic.is_none() {
            grid.nx = (last.0 - first.0 + 1).max(1) as usize;
        }
        grid.ny = (last.1 - first.1 + 1).max(1) as usize;
        grid
    }

    /// Grid coordinates of the cell holding x (clamped to the grid: x ≥ origin, and within the
    /// period).
    fn global(&self, x: DVec2) -> (i64, i64) {
        let c = ((x - self.origin) / self.cell).floor().max(DVec2::ZERO);
        let cx = c.x as i64;
        let cx = if self.periodic.is_some() { cx.min(self.nx as i64 - 1) } else { cx };
        (cx, c.y as i64)
    }

    /// Window coordinates of the cell holding x, if it is in the window.
    fn coords(&self, x: DVec2) -> Option<(usize, usize)> {
        let (gx, gy) = self.global(x);
        let (cx, cy) = (gx - self.first.0, gy - self.first.1);
        let inside = (0..self.nx as i64).contains(&cx) && (0..self.ny as i64).contains(&cy);
        inside.then_some((cx as usize, cy as usize))
    }

    fn cell_index(&self, x: DVec2) -> Option<usize> {
        self.coords(x).map(|(cx, cy)| cy * self.nx + cx)
    }

    /// The columns next to and at column cx as runs of consecutive columns (first, last), in
    /// ascending order: one run, or two where the three columns wrap across the period.
    fn column_runs(&self, cx: usize) -> ([(usize, usize); 2], usize) {
        let mut runs = [(0, 0); 2];
        if self.periodic.is_none() || self.nx < 3 {
            runs[0] = (cx.saturating_sub(1), (cx + 1).min(self.nx - 1));
            return (runs, 1);
        }
        if cx == 0 {
            runs = [(0, 1), (self.nx - 1, self.nx - 1)];
        } else if cx == self.nx - 1 {
            runs = [(0, 0), (cx - 1, cx)];
        } else {
            return ([(cx - 1, cx + 1), (0, 0)], 1);
        }
        (runs, 2)
    }
}

struct Search<'a> {
    grid: &'a Grid,
    positions: &'a [DVec2],
    cell_start: &'a [usize],
    sorted: &'a [u32],
    sorted_x: &'a [DVec2],
    radius2: Real,
    rigid: Range<usize>,
}

impl Search<'_> {
    /// Appends the neighbours of i to `out`. Kept out of line: inlined into the block loop it
    /// compiles to slower code (docs/performance.md).
    #[inline(never)]
    fn visit(&self, i: usize, out: &mut Vec<u32>) {
        let x_i = self.positions[i];
        // Outside the window a particle has no free particle within the radius.
        let Some((cx, cy)) = self.grid.coords(x_i) else { return };
        let skip = if self.rigid.contains(&i) { self.rigid.clone() } else { i..i + 1 };
        let (runs, nruns) = self.grid.column_runs(cx);
        for row in cy.saturating_sub(1)..=(cy + 1).min(self.grid.ny - 1) {
            for &(first, last) in &runs[..nruns] {
                // The cells of a run are contiguous in the sorted order.
                let row_start = row * self.grid.nx;
                let cells = self.cell_start[row_start + first]..self.cell_start[row_start + last + 1];
                // Every candidate is written and the count advanced only for a neighbour: the
                // test is about even odds, which a branch would mispredict.
                let mut len = out.len();
                out.resize(len + cells.len(), 0);
                for (&j, &x_j) in self.sorted[cells.clone()].iter().zip(&self.sorted_x[cells]) {
                    out[len] = j;
                    let kept = (j as usize).wrapping_sub(skip.start) >= skip.len();
                    let near = delta(self.grid.periodic, x_i, x_j).length_squared() < self.radius2;
                    len += (kept & near) as usize;
                }
                out.truncate(len);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random numbers in [0, 1) (SplitMix64).
    fn uniform(seed: &mut u64) -> Real {
        *seed = seed.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = *seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        ((z ^ (z >> 31)) >> 11) as Real / (1u64 << 53) as Real
    }

    fn brute_force(
        positions: &[DVec2],
        n_targets: usize,
        radius: Real,
        periodic: Option<PeriodicX>,
        rigid: Range<usize>,
    ) -> Vec<Vec<u32>> {
        (0..n_targets)
            .map(|i| {
                (0..positions.len() as u32)
                    .filter(|&j| {
                        let j = j as usize;
                        j != i
                            && !(rigid.contains(&i) && rigid.contains(&j))
                            && delta(periodic, positions[i], positions[j]).length() < radius
                    })
                    .collect()
            })
            .collect()
    }

    fn check_rigid(
        positions: &[DVec2],
        n_targets: usize,
        radius: Real,
        periodic: Option<PeriodicX>,
        rigid: Range<usize>,
    ) {
        let mut list = NeighbourList::default();
        Team::scope(|team| list.build(team, positions, n_targets, radius, periodic, rigid.clone()));
        let expected = brute_force(positions, n_targets, radius, periodic, rigid);
        for (i, want) in expected.iter().enumerate() {
            let mut got = list.of(i).to_vec();
            got.sort_unstable();
            assert_eq!(&got, want, "neighbours of {i}");
        }
    }

    fn check(positions: &[DVec2], n_targets: usize, radius: Real, periodic: Option<PeriodicX>) {
        check_rigid(positions, n_targets, radius, periodic, 0..0);
    }

    #[test]
    fn rigid_pairs_are_left_out_and_far_wall_is_outside_the_window() {
        // A cloud above a long row of wall particles: only the row's part within reach of the
        // cloud pairs, and never with itself; with and without periodicity.
        let mut seed = 3;
        let mut positions: Vec<DVec2> =
            (0..300).map(|_| DVec2::new(0.3 * uniform(&mut seed), 0.02 + 0.2 * uniform(&mut seed))).collect();
        positions.extend((0..400).map(|k| DVec2::new(-1.0 + 0.005 * k as Real, 0.0)));
        let rigid = 300..700;
        check_rigid(&positions, 700, 0.07, None, rigid.clone());
        let periodic = Some(PeriodicX { x_min: -1.0, length: 2.0 });
        check_rigid(&positions, 700, 0.07, periodic, rigid);
    }

    #[test]
    fn random_points_match_brute_force() {
        let mut seed = 7;
        let positions: Vec<DVec2> =
            (0..600).map(|_| DVec2::new(uniform(&mut seed), 0.5 * uniform(&mut seed))).collect();
        check(&positions, 400, 0.07, None);
    }

    #[test]
    fn periodic_points_match_brute_force() {
        // Periods of 2.0, 3.5 and 7.3 support radii: the short one has only two cells per period.
        let mut seed = 11;
        for length in [0.14, 0.245, 0.511] {
            let periodic = Some(PeriodicX { x_min: -0.1, length });
            let positions: Vec<DVec2> = (0..500)
                .map(|_| DVec2::new(-0.1 + length * uniform(&mut seed), 0.3 * uniform(&mut seed)))
                .collect();
            check(&positions, 500, 0.07, periodic);
        }
    }

    #[test]
    fn edge_cases_at_the_radius_and_across_the_period() {
        // Pairs at r(1 ± 1e-4) of the radius, straight across the periodic seam.
        let radius = 0.1;
        let periodic = Some(PeriodicX { x_min: 0.0, length: 0.5 });
        let positions = vec![
            DVec2::new(0.001, 0.2),
            DVec2::new(0.5 - radius * (1.0 - 1e-4) + 0.001, 0.2), // inside, across the seam
            DVec2::new(0.001, 0.2 + radius * (1.0 + 1e-4)),       // just outside
            DVec2::new(0.001 + radius * (1.0 - 1e-4), 0.2),       // just inside
            DVec2::new(0.499_999, 0.25),
        ];
        check(&positions, positions.len(), radius, periodic);
        let mut list = NeighbourList::default();
        Team::scope(|team| list.build(team, &positions, 1, radius, periodic, 0..0));
        let mut js = list.of(0).to_vec();
        js.sort_unstable();
        assert_eq!(js, vec![1, 3, 4]);
    }

    #[test]
    fn wrap_position_stays_in_range() {
        let p = PeriodicX { x_min: 0.0, length: 0.2 };
        for x in [-0.2, -1e-18, 0.0, 0.1999999999999, 0.2, 0.45] {
            let w = p.wrap_position(DVec2::new(x, 0.0)).x;
            assert!((0.0..0.2).contains(&w), "{x} -> {w}");
        }
    }
}
