//! Shared help for the steps that split their work across threads.
//!
//! Every heavy step (a subdivision step, a 1-to-4 split, the sphere
//! measures, a spectrum sweep) has one serial path and, for large inputs
//! when more than one thread is available, a parallel one on rayon. Both
//! compute every value with the same arithmetic in the same order, so the
//! results are the same bits; tests compare the two by running the step in
//! a one-thread pool ([`rayon::ThreadPool::install`]), where `worth_it` is
//! false and the serial path runs.
//!
//! Results written by index from parallel work go through `Scatter`: a
//! step that writes each index exactly once (an edge at its representative
//! half-edge, say) stores into atomic cells, and one parallel pass copies
//! them out.

#![allow(clippy::indexing_slicing)] // indices come from the validated topology

use std::sync::atomic::{AtomicU32, Ordering};

use glam::Vec3;
use rayon::prelude::*;

/// Items per parallel work item in the copy passes.
const COPY_CHUNK: usize = 1 << 14;

/// Whether work of `items` elements should be split across threads: more
/// than one thread in the current pool and at least `min_items` elements.
/// (On the web, without threads, there is one.)
pub(crate) fn worth_it(items: usize, min_items: usize) -> bool {
    items >= min_items && rayon::current_num_threads() > 1
}

/// Atomic cells written at distinct indices from parallel work, then copied
/// out in one parallel pass. Relaxed stores suffice: the copy runs after
/// the parallel loop has joined, which orders every store before it.
#[derive(Debug, Default)]
pub(crate) struct Scatter {
    cells: Vec<AtomicU32>,
}

impl Clone for Scatter {
    /// A clone is an empty work space (its contents are only meaningful
    /// inside one step).
    fn clone(&self) -> Scatter {
        Scatter::default()
    }
}

impl Scatter {
    /// Room for `len` `u32` values (the capacity is kept between steps; the
    /// cells' old values are left: every index a step reads is written).
    pub(crate) fn reset(&mut self, len: usize) {
        self.cells.truncate(len);
        self.cells.resize_with(len, || AtomicU32::new(0));
    }

    /// Stores `value` at `i`.
    #[inline]
    pub(crate) fn set(&self, i: usize, value: u32) {
        self.cells[i].store(value, Ordering::Relaxed);
    }

    /// Stores point `p` at index `i` of a scatter of points (three cells
    /// each).
    #[inline]
    pub(crate) fn set_point(&self, i: usize, p: Vec3) {
        for (cell, x) in self.cells[3 * i..3 * i + 3].iter().zip(p.to_array()) {
            cell.store(x.to_bits(), Ordering::Relaxed);
        }
    }

    /// Copies the values into `out` (of the length given to [`reset`]).
    ///
    /// [`reset`]: Scatter::reset
    pub(crate) fn copy_to(&self, out: &mut [u32]) {
        out.par_chunks_mut(COPY_CHUNK)
            .zip(self.cells.par_chunks(COPY_CHUNK))
            .for_each(|(out, cells)| {
                for (o, cell) in out.iter_mut().zip(cells) {
                    *o = cell.load(Ordering::Relaxed);
                }
            });
    }

    /// Copies the points into `out` (of a third of the length given to
    /// [`reset`]).
    ///
    /// [`reset`]: Scatter::reset
    pub(crate) fn copy_points_to(&self, out: &mut [Vec3]) {
        let (points, _) = self.cells.as_chunks::<3>();
        out.par_chunks_mut(COPY_CHUNK)
            .zip(points.par_chunks(COPY_CHUNK))
            .for_each(|(out, cells)| {
                for (o, c) in out.iter_mut().zip(cells) {
                    *o = Vec3::from_array(
                        c.each_ref()
                            .map(|c| f32::from_bits(c.load(Ordering::Relaxed))),
                    );
                }
            });
    }
}

/// Runs `f` on a pool of one thread: the serial paths of every step (the
/// baseline of the parallel ones, and what tests compare them with).
pub fn serially<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    match rayon::ThreadPoolBuilder::new().num_threads(1).build() {
        Ok(pool) => pool.install(f),
        // A pool that cannot start a thread: run here, where the global
        // pool decides (the result is the same bits either way).
        Err(_) => f(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scatter_copies_what_was_stored_at_each_index() {
        let mut s = Scatter::default();
        s.reset(6);
        (0..6u32)
            .into_par_iter()
            .for_each(|i| s.set(i as usize, 10 * i));
        let mut out = vec![0; 6];
        s.copy_to(&mut out);
        assert_eq!(out, [0, 10, 20, 30, 40, 50]);
        s.reset(6);
        s.set_point(1, Vec3::new(1.5, -2.0, 3.25));
        s.set_point(0, Vec3::ONE);
        let mut points = vec![Vec3::ZERO; 2];
        s.copy_points_to(&mut points);
        assert_eq!(points, [Vec3::ONE, Vec3::new(1.5, -2.0, 3.25)]);
    }

    #[test]
    fn one_thread_runs_serially() {
        assert!(!serially(|| worth_it(1 << 20, 1)));
        assert!(!worth_it(5, 6));
    }
}
