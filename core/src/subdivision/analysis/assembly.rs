//! The local subdivision matrix `S`: one row per fine vertex of the
//! neighbourhood, the step's rules evaluated symbolically as weights over
//! the coarse vertices (by the shared evaluation of `symbolic.rs`, the one
//! the effective-weights table uses too).

// Indexing review (the crate denies `clippy::indexing_slicing`): every
// index here comes from the neighbourhood layout built for a valence already
// checked to lie in 3 ..= 16 (`check_valence`), so rows, columns and ring
// entries are below `Layout::size()` by construction. The tests build and
// analyse every valence of that range for every scheme and preset.
#![allow(clippy::indexing_slicing)]

use super::error::{AnalysisError, InternalError};
use super::layout::{Layout, Site, check_valence, minimal_rings, neighbourhood_rings};
use crate::shapes;
use crate::subdivision::symbolic::{Evaluator, PatchError};
use crate::subdivision::topology::PolyMesh;
use crate::subdivision::{Params, Scheme};

/// Largest neighbourhood [`local_matrix_with_rings`] builds.
pub const MAX_RINGS: usize = 6;

/// The local subdivision matrix `S` of a vertex (see the module
/// documentation), in `f64`, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalMatrix {
    pub(super) valence: usize,
    pub(super) scheme: Scheme,
    pub(super) layout: Layout,
    weights: Vec<f64>,
}

impl LocalMatrix {
    /// Valence of the centre vertex.
    pub fn valence(&self) -> usize {
        self.valence
    }

    /// The scheme it was built for.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// Rings of the neighbourhood.
    pub fn rings(&self) -> usize {
        self.layout.rings
    }

    /// Rows (= columns): vertices of the neighbourhood.
    pub fn size(&self) -> usize {
        self.layout.size()
    }

    /// The weight of coarse vertex `col` in fine vertex `row`, if both lie
    /// in the neighbourhood.
    pub fn weight(&self, row: usize, col: usize) -> Option<f64> {
        let n = self.size();
        (row < n && col < n).then(|| self.weights[row * n + col])
    }

    /// Row `row`: the weights of fine vertex `row` over the coarse vertices,
    /// if it lies in the neighbourhood.
    pub fn row(&self, row: usize) -> Option<&[f64]> {
        self.rows().nth(row)
    }

    /// The rows, in order.
    fn rows(&self) -> std::slice::ChunksExact<'_, f64> {
        self.weights.chunks_exact(self.size())
    }

    /// Where vertex `index` lies (the same for rows and columns).
    pub fn site(&self, index: usize) -> Site {
        self.layout.site(index)
    }

    /// The index of `site`, if it lies in the neighbourhood.
    pub fn index(&self, site: Site) -> Option<usize> {
        let ok = site.sector < self.valence && site.ring() <= self.layout.rings;
        ok.then(|| self.layout.id(site.sector, site.i, site.j))
    }

    /// The neighbourhood's quads (vertex indices, counter-clockwise).
    pub fn quads(&self) -> Vec<[usize; 4]> {
        self.layout.quads()
    }

    /// The outermost ring as a closed loop of vertex indices.
    pub fn outer_loop(&self) -> Vec<usize> {
        self.layout.outer_loop()
    }

    /// Largest deviation of a row sum from 1 (0 for an affine scheme).
    pub fn row_sum_error(&self) -> f64 {
        self.rows()
            .map(|row| (row.iter().sum::<f64>() - 1.0).abs())
            .fold(0.0, f64::max)
    }

    /// `S · x` for a vector of coarse values (one per vertex, so
    /// [`size`](Self::size) of them).
    pub fn apply(&self, x: &[f64]) -> Result<Vec<f64>, AnalysisError> {
        if x.len() != self.size() {
            return Err(AnalysisError::VectorLength {
                expected: self.size(),
                found: x.len(),
            });
        }
        Ok(self
            .rows()
            .map(|row| row.iter().zip(x).map(|(w, v)| w * v).sum())
            .collect())
    }

    pub(super) fn at(&self, row: usize, col: usize) -> f64 {
        self.weights[row * self.size() + col]
    }
}

/// The local subdivision matrix of a vertex of `valence` in an otherwise
/// regular quad net, for `params` (its tension and rules for the
/// interpolating scheme), over [`neighbourhood_rings`] rings.
pub fn local_matrix(valence: usize, params: &Params) -> Result<LocalMatrix, AnalysisError> {
    local_matrix_with_rings(valence, params, neighbourhood_rings(params.scheme))
}

/// [`local_matrix`] over `rings` rings ([`minimal_rings`] … [`MAX_RINGS`]).
pub fn local_matrix_with_rings(
    valence: usize,
    params: &Params,
    rings: usize,
) -> Result<LocalMatrix, AnalysisError> {
    check_valence(valence)?;
    params.validate()?;
    let min = minimal_rings(params.scheme);
    if !(min..=MAX_RINGS).contains(&rings) {
        return Err(AnalysisError::Rings {
            scheme: params.scheme,
            rings,
            min,
            max: MAX_RINGS,
        });
    }
    let layout = Layout { n: valence, rings };
    // One ring more than the rows: every vertex whose ring a rule reads
    // is then interior (Kobbelt's face points read the rings of ring-R
    // vertices); no row reaches the extra ring, which is checked.
    let big = Layout {
        n: valence,
        rings: rings + 1,
    };
    let mesh = shapes::extraordinary_patch(valence as u32, big.rings as u32)
        .map_err(InternalError::Patch)?;
    let poly = PolyMesh::from_mesh(&mesh).map_err(InternalError::Topology)?;
    if poly.vertex_count() != big.size() {
        return Err(InternalError::VertexCount {
            found: poly.vertex_count(),
            expected: big.size(),
        }
        .into());
    }
    let size = layout.size();
    let eval = Evaluator::new(&poly, params);
    let mut weights = vec![0.0; size * size];
    let mut wide = vec![0.0; big.size()];
    for (index, row) in weights.chunks_exact_mut(size).enumerate() {
        wide.fill(0.0);
        fine_vertex(&eval, big, layout.site(index), &mut wide).map_err(InternalError::Rules)?;
        for (col, &w) in wide.iter().enumerate() {
            if w == 0.0 {
                continue;
            }
            let site = big.site(col);
            if site.ring() > rings {
                return Err(InternalError::OutsideRings {
                    row: index,
                    site,
                    rings,
                }
                .into());
            }
            row[layout.id(site.sector, site.i, site.j)] += w;
        }
    }
    Ok(LocalMatrix {
        valence,
        scheme: params.scheme,
        layout,
        weights,
    })
}

/// Fine vertex `site` (fine coordinates) as weights over the coarse
/// vertices of the patch laid out by `layout`, added to `row`: an old
/// vertex, an edge point or a face point by the parity of its coordinates.
fn fine_vertex(
    eval: &Evaluator,
    layout: Layout,
    site: Site,
    row: &mut [f64],
) -> Result<(), PatchError> {
    let Site { sector: s, i, j } = site;
    let id = |i: usize, j: usize| layout.id(s, i, j);
    match (i % 2, j % 2) {
        (0, 0) => eval.vertex(row, 1.0, id(i / 2, j / 2)),
        (1, 0) => eval.edge(row, 1.0, id((i - 1) / 2, j / 2), id(i.div_ceil(2), j / 2)),
        (0, _) => eval.edge(row, 1.0, id(i / 2, (j - 1) / 2), id(i / 2, j.div_ceil(2))),
        _ => {
            let (i0, j0) = ((i - 1) / 2, (j - 1) / 2);
            let corners = [
                id(i0, j0),
                id(i0 + 1, j0),
                id(i0 + 1, j0 + 1),
                id(i0, j0 + 1),
            ];
            eval.face(row, 1.0, corners)
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_cmp)]

    use glam::Vec3;

    use super::*;
    use crate::Mesh;
    use crate::subdivision::analysis::test_support::{every_params, params};
    use crate::subdivision::rules::Preset;
    use crate::subdivision::step;

    /// Points of the fine mesh that the neighbourhood's rows describe, found
    /// through the fine mesh's rings (old vertices keep their index; an edge
    /// point is the one fine neighbour its two ends share; a face point the
    /// one fine diagonal two opposite corners share).
    fn fine_index(coarse_layout: Layout, fine: &PolyMesh, site: Site) -> usize {
        let Site { sector: s, i, j } = site;
        let id = |i: usize, j: usize| coarse_layout.id(s, i, j);
        let common = |a: usize, b: usize, diagonal: bool| -> usize {
            let (ra, rb) = (fine.ring(a), fine.ring(b));
            let (la, lb) = if diagonal { (ra.r, rb.r) } else { (ra.q, rb.q) };
            let hits: Vec<u32> = la.into_iter().filter(|x| lb.contains(x)).collect();
            assert_eq!(hits.len(), 1, "{site:?}");
            hits[0] as usize
        };
        match (i % 2, j % 2) {
            (0, 0) => id(i / 2, j / 2),
            (1, 0) => common(id((i - 1) / 2, j / 2), id(i.div_ceil(2), j / 2), false),
            (0, _) => common(id(i / 2, (j - 1) / 2), id(i / 2, j.div_ceil(2)), false),
            _ => {
                let (i0, j0) = ((i - 1) / 2, (j - 1) / 2);
                common(id(i0, j0), id(i0 + 1, j0 + 1), true)
            }
        }
    }

    /// `S` against the real step: positions = geometry + unit vectors, so by
    /// linearity the difference of the two fine meshes is a column of `S`.
    fn check_against_step(n: usize, p: &Params) {
        let m = local_matrix(n, p).unwrap();
        let rings = m.rings();
        let size = m.size();
        // One ring more, so the patch's boundary rules stay outside.
        let big = Layout {
            n,
            rings: rings + 1,
        };
        let mesh = shapes::extraordinary_patch(n as u32, big.rings as u32).unwrap();
        let faces: Vec<Vec<u32>> = mesh.faces().map(<[u32]>::to_vec).collect();
        let base = mesh.positions().to_vec();
        let small = m.layout;
        // Neighbourhood vertex k of the small layout in the big patch.
        let in_big: Vec<usize> = (0..size)
            .map(|k| {
                let s = small.site(k);
                big.id(s.sector, s.i, s.j)
            })
            .collect();
        let poly = PolyMesh::from_mesh(&mesh).unwrap();
        let fine0 = step(&poly, p);
        let rows: Vec<usize> = (0..size)
            .map(|k| {
                let s = small.site(k);
                fine_index(big, &fine0, s)
            })
            .collect();
        for first in (0..size).step_by(3) {
            let mut moved = base.clone();
            for (axis, col) in (first..(first + 3).min(size)).enumerate() {
                moved[in_big[col]][axis] += 1.0;
            }
            let moved = Mesh::new(moved, faces.clone()).unwrap();
            let fine = step(&PolyMesh::from_mesh(&moved).unwrap(), p);
            for (row, &f) in rows.iter().enumerate() {
                let d: Vec3 = fine.positions()[f] - fine0.positions()[f];
                for axis in 0..3 {
                    let col = first + axis;
                    let expected = if col < size {
                        m.weight(row, col).unwrap()
                    } else {
                        0.0
                    };
                    let got = f64::from(d[axis]);
                    assert!(
                        (got - expected).abs() < 1e-5,
                        "{:?} n={n} row {row} ({:?}) col {col}: step {got} vs S {expected}",
                        p.scheme,
                        small.site(row)
                    );
                }
            }
        }
    }

    #[test]
    fn the_matrix_is_the_step_by_linearity() {
        let mut custom = params(Scheme::Interpolating, Preset::Kobbelt { omega: 0.6 });
        // An asymmetric edit, so a mirrored or rotated stencil would show.
        let rule = custom.rules.entries.get_mut(&5).unwrap();
        rule.straight.q[1] += 0.2;
        rule.straight.q[3] -= 0.15;
        rule.diagonal.r[4] += 0.1;
        rule.diagonal.centre -= 0.05;
        custom.tension = 0.1;
        let mut all = every_params();
        all.push(custom);
        for p in &all {
            for n in [3, 4, 5, 6, 9] {
                check_against_step(n, p);
            }
        }
    }

    #[test]
    fn the_matrix_turns_with_the_sectors() {
        for p in every_params() {
            for n in [3, 5, 7] {
                let m = local_matrix(n, &p).unwrap();
                let l = m.layout;
                let ps = l.per_sector();
                for s in 0..n {
                    for t in 0..n {
                        for a in 0..ps {
                            for b in 0..ps {
                                let here = m.weight(l.offset(s, a), l.offset(t, b)).unwrap();
                                let there = m
                                    .weight(l.offset(0, a), l.offset((t + n - s) % n, b))
                                    .unwrap();
                                assert!((here - there).abs() < 1e-14);
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn entries_and_vectors_outside_the_neighbourhood_are_refused() {
        let m = local_matrix(5, &Params::default()).unwrap();
        let size = m.size();
        assert_eq!(size, 61);
        assert_eq!(m.weight(0, 0), Some(1.0));
        assert_eq!(m.weight(size, 0), None);
        assert_eq!(m.weight(0, size), None);
        assert_eq!(m.row(size - 1).map(<[f64]>::len), Some(size));
        assert_eq!(m.row(size), None);
        assert_eq!(
            m.apply(&[1.0; 60]),
            Err(AnalysisError::VectorLength {
                expected: 61,
                found: 60
            })
        );
    }

    #[test]
    fn bad_input_is_refused() {
        let p = Params::default();
        assert_eq!(local_matrix(2, &p).unwrap_err(), AnalysisError::Valence(2));
        assert_eq!(
            local_matrix(17, &p).unwrap_err(),
            AnalysisError::Valence(17)
        );
        assert!(matches!(
            local_matrix_with_rings(5, &p, 1),
            Err(AnalysisError::Rings { min: 2, .. })
        ));
        let bad = Params {
            tension: 0.3,
            ..Params::default()
        };
        assert!(matches!(
            local_matrix(5, &bad),
            Err(AnalysisError::Params(_))
        ));
    }
}
