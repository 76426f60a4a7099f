//! The eigenvalues of `S`: its Fourier blocks (one per rotational mode),
//! their eigenvalues from the complex Schur form, the clusters of defective
//! eigenvalues merged, sorted by modulus and grouped.

// Indexing review (the crate denies `clippy::indexing_slicing`): block
// entries index within the block's `R(R + 1)` (+ 1) rows and columns, matrix
// entries within `Layout::size()`, and eigenvalue runs within
// `0..values.len()`, all by construction.
#![allow(clippy::indexing_slicing)]

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix, Schur};
use serde::Serialize;

use super::{AnalysisError, LocalMatrix};

pub(super) type C64 = Complex<f64>;

/// Eigenvalues closer than this (in the complex plane) count as one,
/// and `|λ2| − |λ3|` must exceed it for a gap.
pub const TOLERANCE: f64 = 1e-7;

/// Eigenvalues of one rotational block closer than this are taken as one
/// multiple eigenvalue and reported as their mean (see the module
/// documentation).
pub const CLUSTER: f64 = 1e-4;

/// One eigenvalue of `S`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Eigenvalue {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
    /// Modulus.
    pub modulus: f64,
    /// Rotational mode `k` (`0 … n − 1`): the eigenvector turns by
    /// `e^{2πik/n}` from one sector to the next.
    pub frequency: usize,
}

impl Eigenvalue {
    pub(super) fn new(z: C64, frequency: usize) -> Eigenvalue {
        // Rounding leaves ~1e-17 on the imaginary part of real eigenvalues.
        let im = if z.im.abs() < 1e-13 { 0.0 } else { z.im };
        let z = C64::new(z.re, im);
        Eigenvalue {
            re: z.re,
            im,
            modulus: z.norm(),
            frequency,
        }
    }

    pub(super) fn z(self) -> C64 {
        C64::new(self.re, self.im)
    }

    /// `[re, im]`.
    pub fn pair(self) -> [f64; 2] {
        [self.re, self.im]
    }

    /// Real within [`TOLERANCE`].
    pub fn is_real(self) -> bool {
        self.im.abs() < TOLERANCE
    }
}

/// Eigenvalues equal within [`TOLERANCE`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EigenGroup {
    /// Mean real part.
    pub re: f64,
    /// Mean imaginary part.
    pub im: f64,
    /// Modulus of the mean.
    pub modulus: f64,
    /// Algebraic multiplicity.
    pub multiplicity: usize,
    /// The rotational modes it occurs in (ascending, with repeats).
    pub frequencies: Vec<usize>,
}

/// The eigenvalues of `S`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spectrum {
    /// All of them (as many as `S` has rows), by modulus descending.
    pub eigenvalues: Vec<Eigenvalue>,
    /// The same, grouped within [`TOLERANCE`], in the same order.
    pub groups: Vec<EigenGroup>,
}

impl Spectrum {
    /// `λ_i` (0 the dominant one), if `S` has that many eigenvalues.
    pub fn lambda(&self, i: usize) -> Option<Eigenvalue> {
        self.eigenvalues.get(i).copied()
    }

    /// `λ0 … λ3` of a spectrum [`spectrum_of_blocks`] made.
    #[expect(
        clippy::expect_used,
        reason = "S of the smallest neighbourhood (valence 3, one ring) has 1 + 3·2 = 7 rows, \
                  and the spectrum one eigenvalue per row"
    )]
    pub(super) fn leading(&self) -> [Eigenvalue; 4] {
        *self
            .eigenvalues
            .first_chunk::<4>()
            .expect("a local subdivision matrix has at least 7 eigenvalues")
    }

    /// How often `λ0` occurs: the multiplicity of the first group.
    #[expect(
        clippy::expect_used,
        reason = "the groups hold every eigenvalue, so there is one when there are eigenvalues"
    )]
    pub(super) fn lambda0_multiplicity(&self) -> usize {
        self.groups
            .first()
            .expect("a local subdivision matrix has at least 7 eigenvalues")
            .multiplicity
    }
}

/// The Fourier blocks of `S`, for modes `0 ..= n/2` (block 0 has `p` first).
pub(super) fn fourier_blocks(m: &LocalMatrix) -> Vec<DMatrix<C64>> {
    (0..=m.layout.n / 2).map(|k| fourier_block(m, k)).collect()
}

/// The Fourier block of `S` for mode `k` (`0 ≤ k ≤ n/2`; block 0 has `p`
/// first).
pub(super) fn fourier_block(m: &LocalMatrix, k: usize) -> DMatrix<C64> {
    let layout = m.layout;
    let (n, ps) = (layout.n, layout.per_sector());
    let turn = |k: usize, s: usize| C64::from_polar(1.0, TAU * ((k * s) % n) as f64 / n as f64);
    let extra = usize::from(k == 0);
    let mut b = DMatrix::<C64>::zeros(ps + extra, ps + extra);
    for a in 0..ps {
        let row = layout.offset(0, a);
        for c in 0..ps {
            let mut sum = C64::new(0.0, 0.0);
            for s in 0..n {
                sum += turn(k, s) * m.at(row, layout.offset(s, c));
            }
            b[(a + extra, c + extra)] = sum;
        }
    }
    if k == 0 {
        b[(0, 0)] = C64::new(m.at(0, 0), 0.0);
        for a in 0..ps {
            b[(a + 1, 0)] = C64::new(m.at(layout.offset(0, a), 0), 0.0);
            let to_centre: f64 = (0..n).map(|s| m.at(0, layout.offset(s, a))).sum();
            b[(0, a + 1)] = C64::new(to_centre, 0.0);
        }
    }
    b
}

/// The eigenvalues of mode `k`'s block alone (`0 ≤ k ≤ n/2`), clustered as
/// in the spectrum: what the tuner's mode-by-mode search looks at.
pub(super) fn mode_eigenvalues(m: &LocalMatrix, k: usize) -> Result<Vec<C64>, AnalysisError> {
    block_eigenvalues(&fourier_block(m, k), k)
}

/// Eigenvalues of a complex matrix (the block of mode `mode`) from its
/// Schur form.
fn block_eigenvalues(b: &DMatrix<C64>, mode: usize) -> Result<Vec<C64>, AnalysisError> {
    let dim = b.nrows();
    if b.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(AnalysisError::NotFinite { mode });
    }
    // The strictest stopping test first; a looser one if that stalls.
    let schur = [f64::EPSILON, 1e-14, 1e-12]
        .into_iter()
        .find_map(|eps| Schur::try_new(b.clone(), eps, 20_000))
        .ok_or(AnalysisError::NoConvergence { mode, size: dim })?;
    let (_, t) = schur.unpack();
    let mut out = Vec::with_capacity(dim);
    let mut i = 0;
    while i < dim {
        if i + 1 < dim && t[(i + 1, i)].norm() > 0.0 {
            // A 2×2 block left on the diagonal: its two roots.
            let (p, q, r, s) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let half = (p + s) * 0.5;
            let root = (half * half - (p * s - q * r)).sqrt();
            out.push(half + root);
            out.push(half - root);
            i += 2;
        } else {
            out.push(t[(i, i)]);
            i += 1;
        }
    }
    merge_clusters(&mut out);
    Ok(out)
}

/// Replaces each cluster of values closer than [`CLUSTER`] to its first
/// member by the cluster's mean. A defective eigenvalue of multiplicity `m`
/// (a Jordan block) comes out of any eigenvalue routine split into `m`
/// values up to about `ε^{1/m}` apart; their mean is accurate to `ε`.
pub(super) fn merge_clusters(values: &mut [C64]) {
    let mut done = vec![false; values.len()];
    for i in 0..values.len() {
        if done[i] {
            continue;
        }
        let centre = values[i];
        let members: Vec<usize> = (i..values.len())
            .filter(|&j| !done[j] && (values[j] - centre).norm() < CLUSTER)
            .collect();
        let mean = members.iter().map(|&j| values[j]).sum::<C64>() / members.len() as f64;
        for j in members {
            values[j] = mean;
            done[j] = true;
        }
    }
}

/// Whether mode `k` has a distinct conjugate partner `n − k`.
pub(super) fn paired(k: usize, n: usize) -> bool {
    k != 0 && 2 * k != n
}

pub(super) fn spectrum_of_blocks(
    n: usize,
    blocks: &[DMatrix<C64>],
) -> Result<Spectrum, AnalysisError> {
    let mut eigenvalues = Vec::new();
    for (k, b) in blocks.iter().enumerate() {
        for z in block_eigenvalues(b, k)? {
            eigenvalues.push(Eigenvalue::new(z, k));
            if paired(k, n) {
                eigenvalues.push(Eigenvalue::new(z.conj(), n - k));
            }
        }
    }
    sort_eigenvalues(&mut eigenvalues, n);
    let groups = group_eigenvalues(&eigenvalues);
    Ok(Spectrum {
        eigenvalues,
        groups,
    })
}

/// By modulus descending; moduli within [`TOLERANCE`] of each other by real
/// part, then imaginary part, descending, then by mode (lower first), and a
/// mode-`k` value followed by its mode-`(n − k)` conjugate where that is
/// among them.
fn sort_eigenvalues(values: &mut [Eigenvalue], n: usize) {
    values.sort_by(|x, y| y.modulus.total_cmp(&x.modulus));
    let mut start = 0;
    while start < values.len() {
        let m = values[start].modulus;
        let end = values[start..]
            .iter()
            .position(|e| m - e.modulus > TOLERANCE)
            .map_or(values.len(), |p| start + p);
        // Quantised so that the order is total; lower modes first on ties.
        values[start..end].sort_by_key(|e| {
            let q = |x: f64| -(x / TOLERANCE).round() as i64;
            (
                q(e.re),
                q(e.im),
                e.frequency.min(n - e.frequency),
                e.frequency,
            )
        });
        let run = &mut values[start..end];
        let mut i = 0;
        while i + 1 < run.len() {
            let e = run[i];
            let partner = |x: &Eigenvalue| {
                x.frequency + e.frequency == n && (x.z() - e.z().conj()).norm() < TOLERANCE
            };
            if paired(e.frequency, n)
                && !partner(&run[i + 1])
                && let Some(j) = run[i + 2..].iter().position(partner)
            {
                run[i + 1..=i + 2 + j].rotate_right(1);
            }
            i += if paired(e.frequency, n) && partner(&run[i + 1]) {
                2
            } else {
                1
            };
        }
        start = end;
    }
}

fn group_eigenvalues(values: &[Eigenvalue]) -> Vec<EigenGroup> {
    let mut members: Vec<Vec<Eigenvalue>> = Vec::new();
    for &e in values {
        match members.iter_mut().find(|g| {
            g.first()
                .is_some_and(|f| (f.z() - e.z()).norm() < TOLERANCE)
        }) {
            Some(g) => g.push(e),
            None => members.push(vec![e]),
        }
    }
    members
        .into_iter()
        .map(|g| {
            let count = g.len() as f64;
            let mean = g.iter().map(|e| e.z()).sum::<C64>() / count;
            let mut frequencies: Vec<usize> = g.iter().map(|e| e.frequency).collect();
            frequencies.sort_unstable();
            EigenGroup {
                re: mean.re,
                im: mean.im,
                modulus: mean.norm(),
                multiplicity: g.len(),
                frequencies,
            }
        })
        .collect()
}

/// The eigenvalues of `S`, from its rotational blocks.
pub fn spectrum(m: &LocalMatrix) -> Result<Spectrum, AnalysisError> {
    spectrum_of_blocks(m.valence, &fourier_blocks(m))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_cmp)]

    use super::*;
    use crate::subdivision::FourPoint;
    use crate::subdivision::analysis::test_support::every_params;
    use crate::subdivision::analysis::{local_matrix, local_matrix_with_rings, minimal_rings};
    use crate::subdivision::{DEFAULT_TENSION, Params};

    #[test]
    fn block_spectrum_is_the_spectrum_of_the_whole_matrix() {
        // Without the blocks: each value makes S − λI singular, and the
        // power sums Σλ^p equal trace(S^p) (which counts multiplicities,
        // Jordan blocks included).
        for p in every_params() {
            for n in [3, 4, 5, 8] {
                let m = local_matrix(n, &p).unwrap();
                let size = m.size();
                let dense =
                    DMatrix::from_fn(size, size, |r, c| C64::new(m.weight(r, c).unwrap(), 0.0));
                let s = spectrum(&m).unwrap();
                assert_eq!(s.eigenvalues.len(), size);
                for g in s.groups.iter().filter(|g| g.modulus > 1e-3) {
                    let z = C64::new(g.re, g.im);
                    let shifted = &dense - DMatrix::<C64>::identity(size, size) * z;
                    let sigma = shifted.singular_values().min();
                    assert!(sigma < 1e-6, "{:?} n={n}: {g:?} σ_min {sigma}", p.scheme);
                }
                let mut power = DMatrix::<C64>::identity(size, size);
                for k in 1..=4 {
                    power = &power * &dense;
                    let trace = power.trace();
                    let sum: C64 = s.eigenvalues.iter().map(|e| e.z().powi(k)).sum();
                    assert!((trace - sum).norm() < 1e-9, "{:?} n={n} p={k}", p.scheme);
                }
                // Sorted by modulus.
                for w in s.eigenvalues.windows(2) {
                    assert!(w[0].modulus >= w[1].modulus - TOLERANCE);
                }
                let total: usize = s.groups.iter().map(|g| g.multiplicity).sum();
                assert_eq!(total, size);
            }
        }
    }

    /// The 1-D 4-point scheme's matrix on the points −3 … 3.
    fn four_point_1d(w: f64) -> DMatrix<f64> {
        let rule = FourPoint::new(w);
        let (a, b) = (rule.outer, rule.inner);
        DMatrix::from_fn(7, 7, |fine, coarse| {
            let f = fine as i64 - 3;
            let c = coarse as i64 - 3;
            if f % 2 == 0 {
                f64::from(u8::from(c == f / 2))
            } else {
                let m = (f - 1).div_euclid(2);
                if c == m || c == m + 1 {
                    b
                } else if c == m - 1 || c == m + 2 {
                    a
                } else {
                    0.0
                }
            }
        })
    }

    #[test]
    fn valence_four_is_the_tensor_product_of_the_one_dimensional_scheme() {
        for w in [DEFAULT_TENSION, 0.1] {
            let schur = Schur::try_new(four_point_1d(w), f64::EPSILON, 100_000).unwrap();
            let mut one: Vec<C64> = schur.complex_eigenvalues().iter().copied().collect();
            merge_clusters(&mut one);
            let mut products: Vec<C64> = one
                .iter()
                .flat_map(|x| one.iter().map(move |y| x * y))
                .collect();
            merge_clusters(&mut products);
            let p = Params {
                tension: w,
                ..Params::default()
            };
            let s = spectrum(&local_matrix(4, &p).unwrap()).unwrap();
            assert_eq!(s.eigenvalues.len(), products.len());
            for e in &s.eigenvalues {
                let i = products
                    .iter()
                    .position(|z| (z - e.z()).norm() < 1e-6)
                    .unwrap_or_else(|| panic!("w={w}: {e:?} is no product"));
                products.swap_remove(i);
            }
        }
    }

    #[test]
    fn the_smallest_invariant_neighbourhood_has_a_part_of_the_spectrum() {
        for p in every_params() {
            for n in [3, 5, 6] {
                let big = spectrum(&local_matrix(n, &p).unwrap()).unwrap();
                let small = local_matrix_with_rings(n, &p, minimal_rings(p.scheme)).unwrap();
                for e in spectrum(&small).unwrap().eigenvalues {
                    assert!(
                        big.eigenvalues
                            .iter()
                            .any(|b| (b.z() - e.z()).norm() < 1e-6),
                        "{:?} n={n}: {e:?}",
                        p.scheme
                    );
                }
                // λ1 is the same either way.
                let s = spectrum(&small).unwrap();
                assert!((s.lambda(1).unwrap().z() - big.lambda(1).unwrap().z()).norm() < 1e-9);
            }
        }
    }
}
