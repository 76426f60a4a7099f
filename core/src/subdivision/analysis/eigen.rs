//! Eigenvectors from the Fourier blocks (null vectors of `B − λI`), spread
//! over the neighbourhood, and the subdominant pair with the characteristic
//! map they span.

// Indexing review (the crate denies `clippy::indexing_slicing`): block
// vectors index within the block's rows, neighbourhood vectors within
// `Layout::size()`, by construction.
#![allow(clippy::indexing_slicing)]

use std::f64::consts::TAU;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::characteristic_map::CharacteristicMap;
use super::layout::Layout;
use super::spectrum::{C64, Eigenvalue, Spectrum, TOLERANCE, paired};
use super::{AnalysisError, LocalMatrix};

/// Right singular vectors of `b − z·I` for its `count` smallest singular
/// values, with those values (ascending); fewer when the decomposition has
/// fewer (`count` above the block's size).
fn null_vectors(b: &DMatrix<C64>, z: C64, count: usize) -> Vec<(f64, DVector<C64>)> {
    let dim = b.nrows();
    let shifted = b - DMatrix::<C64>::identity(dim, dim) * z;
    let svd = shifted.svd(false, true);
    // Asked for above; `None` would leave no vectors, which the caller reports.
    let Some(v_t) = svd.v_t else {
        return Vec::new();
    };
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]));
    order
        .into_iter()
        .take(count)
        .map(|i| {
            let v = v_t.row(i).transpose().map(|c| c.conj());
            (svd.singular_values[i], v)
        })
        .collect()
}

/// A block vector of mode `k` spread over the whole neighbourhood.
fn lift(layout: Layout, k: usize, u: &DVector<C64>) -> Vec<C64> {
    let (n, ps) = (layout.n, layout.per_sector());
    let mut out = vec![C64::new(0.0, 0.0); layout.size()];
    let extra = usize::from(k == 0);
    if k == 0 {
        out[0] = u[0];
    }
    for s in 0..n {
        let turn = C64::from_polar(1.0, TAU * ((k * s) % n) as f64 / n as f64);
        for a in 0..ps {
            out[layout.offset(s, a)] = u[a + extra] * turn;
        }
    }
    out
}

/// The block of mode `k` (`k > n/2` is the conjugate of `n − k`'s).
fn block_for(n: usize, k: usize) -> (usize, bool) {
    if k <= n / 2 {
        (k, false)
    } else {
        (n - k, true)
    }
}

/// `N` eigenvectors of mode `k` (`0 … n − 1`) for `z`, spread over the
/// neighbourhood (`Layout::size()` entries each), each with the singular
/// value of `B − zI` it belongs to. `blocks` are the Fourier blocks of modes
/// `0 ..= n/2`, so the block of every mode is among them.
pub(super) fn eigenvectors<const N: usize>(
    layout: Layout,
    blocks: &[DMatrix<C64>],
    k: usize,
    z: C64,
) -> Result<[(f64, Vec<C64>); N], AnalysisError> {
    let (base, conj) = block_for(layout.n, k);
    let zb = if conj { z.conj() } else { z };
    let found: Vec<(f64, Vec<C64>)> = null_vectors(&blocks[base], zb, N)
        .into_iter()
        .map(|(sigma, u)| {
            let mut v = lift(layout, base, &u);
            if conj {
                for c in &mut v {
                    *c = c.conj();
                }
            }
            (sigma, v)
        })
        .collect();
    <[(f64, Vec<C64>); N]>::try_from(found).map_err(|found| AnalysisError::MissingEigenvector {
        mode: k,
        lambda: [z.re, z.im],
        wanted: N,
        found: found.len(),
    })
}

/// The phase that makes `v` as real as possible, applied.
fn realify(v: &[C64]) -> Vec<f64> {
    let z: C64 = v.iter().map(|c| c * c).sum();
    let phase = C64::from_polar(1.0, -z.arg() / 2.0);
    v.iter().map(|c| (c * phase).re).collect()
}

/// The subdominant pair and its eigenvectors.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Subdominant {
    /// `λ1`.
    pub lambda1: Eigenvalue,
    /// `λ2`.
    pub lambda2: Eigenvalue,
    /// `λ3` (the largest of the rest).
    pub lambda3: Eigenvalue,
    /// Two real vectors spanning the pair's invariant subspace: the
    /// eigenvectors of `λ1 = λ2` when it is real and double (for a complex
    /// pair the real and imaginary parts of `λ1`'s), scaled and turned as
    /// the characteristic map is drawn.
    pub eigenvectors: [Vec<f64>; 2],
    /// The two vectors are independent (for a double eigenvalue: it has two
    /// eigenvectors, not one with a Jordan chain).
    pub independent: bool,
}

/// The subdominant pair `λ1`, `λ2` (and `λ3`) of `spectrum`, two real
/// vectors spanning its invariant subspace, and the characteristic map they
/// lay out.
pub(super) fn subdominant_and_map(
    m: &LocalMatrix,
    blocks: &[DMatrix<C64>],
    spectrum: &Spectrum,
) -> Result<(Subdominant, CharacteristicMap), AnalysisError> {
    let layout = m.layout;
    let n = layout.n;
    let [_, l1, l2, l3] = spectrum.leading();
    let conjugate_modes = paired(l1.frequency, n)
        && l1.frequency + l2.frequency == n
        && (l2.z() - l1.z().conj()).norm() < TOLERANCE;
    let mut independent = true;
    let (x, y) = if conjugate_modes {
        // One complex eigenvector v of mode k; v̄ belongs to mode n − k.
        let [(_, mut v)] = eigenvectors::<1>(layout, blocks, l1.frequency, l1.z())?;
        // Turn so that q_0 lies on the positive real axis at 1.
        let c = v[layout.id(0, 1, 0)];
        if c.norm() > 1e-12 {
            let f = c.conj() / c.norm_sqr();
            for z in &mut v {
                *z *= f;
            }
        }
        (
            v.iter().map(|z| z.re).collect::<Vec<f64>>(),
            v.iter().map(|z| z.im).collect::<Vec<f64>>(),
        )
    } else if l1.frequency == l2.frequency && (l1.z() - l2.z()).norm() < TOLERANCE {
        // A double eigenvalue inside one mode: its null space, if 2-D.
        let [(_, first), (sigma, second)] =
            eigenvectors::<2>(layout, blocks, l1.frequency, l1.z())?;
        let scale = blocks[block_for(n, l1.frequency).0].norm().max(1.0);
        independent = sigma < 1e-6 * scale;
        (realify(&first), realify(&second))
    } else {
        let [(_, first)] = eigenvectors::<1>(layout, blocks, l1.frequency, l1.z())?;
        let [(_, second)] = eigenvectors::<1>(layout, blocks, l2.frequency, l2.z())?;
        (realify(&first), realify(&second))
    };
    let map = CharacteristicMap::new(layout, &x, &y, !conjugate_modes, l1.modulus);
    let eigenvectors = [
        map.points.iter().map(|p| p[0]).collect(),
        map.points.iter().map(|p| p[1]).collect(),
    ];
    let subdominant = Subdominant {
        lambda1: l1,
        lambda2: l2,
        lambda3: l3,
        eigenvectors,
        independent,
    };
    Ok((subdominant, map))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_cmp)]

    use std::f64::consts::TAU;

    use super::*;
    use crate::subdivision::Scheme;
    use crate::subdivision::analysis::spectrum::fourier_blocks;
    use crate::subdivision::analysis::test_support::params;
    use crate::subdivision::analysis::{Site, analyse, local_matrix};
    use crate::subdivision::rules::Preset;

    #[test]
    fn the_characteristic_map_is_round_and_scaled_by_lambda_one() {
        let p = params(Scheme::CatmullClark, Preset::Exam);
        let a = analyse(5, &p).unwrap();
        let map = &a.characteristic_map;
        let m = local_matrix(5, &p).unwrap();
        // q_0 at (1, 0), the centre at the origin, q_k at angle 2πk/n.
        let q0 = map.points[m
            .index(Site {
                sector: 0,
                i: 1,
                j: 0,
            })
            .unwrap()];
        assert!((q0[0] - 1.0).abs() < 1e-9 && q0[1].abs() < 1e-9);
        assert!(map.points[0][0].abs() < 1e-9 && map.points[0][1].abs() < 1e-9);
        let q1 = map.points[m
            .index(Site {
                sector: 1,
                i: 1,
                j: 0,
            })
            .unwrap()];
        assert!((q1[1].atan2(q1[0]) - TAU / 5.0).abs() < 1e-9);
        // Both coordinates are eigenvectors for λ1.
        for v in &a.subdominant.eigenvectors {
            let sv = m.apply(v).unwrap();
            for (x, y) in sv.iter().zip(v) {
                assert!((x - a.subdominant.lambda1.re * y).abs() < 1e-9);
            }
        }
        assert_eq!(map.quads.len(), 5 * 4);
        assert_eq!(map.outer_loop.len(), 5 * 4);
        assert!(map.check.holds());
        assert_eq!(map.check.winding, 1);
        let finer = map.level(2);
        assert!((finer[1][0] - map.points[1][0] * map.scale * map.scale).abs() < 1e-12);
    }

    #[test]
    fn more_eigenvectors_than_a_block_has_are_an_error_not_zeros() {
        let p = params(Scheme::CatmullClark, Preset::Exam);
        let m = local_matrix(3, &p).unwrap();
        let blocks = fourier_blocks(&m);
        // Two rings: the block of mode 1 has R(R + 1) = 6 rows.
        assert_eq!(blocks[1].nrows(), 6);
        let z = C64::new(0.5, 0.0);
        assert_eq!(
            eigenvectors::<7>(m.layout, &blocks, 1, z).unwrap_err(),
            AnalysisError::MissingEigenvector {
                mode: 1,
                lambda: [0.5, 0.0],
                wanted: 7,
                found: 6
            }
        );
        // Mode 2 = n − 1 comes from the conjugate of mode 1's block, spread
        // over the whole neighbourhood.
        let [(_, v)] = eigenvectors::<1>(m.layout, &blocks, 2, z).unwrap();
        assert_eq!(v.len(), m.size());
    }
}
