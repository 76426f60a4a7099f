//! Stencil analysis: the local subdivision matrix of an extraordinary vertex,
//! its spectrum, and Reif's (1995) conditions for a C1 limit surface there.
//!
//! # The neighbourhood
//!
//! A vertex `p` of valence `n` sits in an otherwise regular quad net: `n`
//! sectors, sector `s` a grid of points `(i, j)` spanned by the edges to
//! `q_s` and `q_{s+1}` (the layout and numbering of
//! [`shapes::extraordinary_patch`]: vertex 0 is `p`, then per sector its
//! `R` points on the ray `(i, 0)` and its `R²` inner points row by row). The
//! *ring* of `(i, j)` is `max(i, j)`; the neighbourhood of `R` rings has
//! `1 + n·R(R + 1)` vertices.
//!
//! One step maps the net onto one twice as fine; the fine point `(i, j)` lies
//! at the coarse parameter `(i/2, j/2)` (an old vertex when both are even, an
//! edge point when one is odd, a face point when both are). The local
//! subdivision matrix `S` has one row per fine vertex of the neighbourhood
//! and one column per coarse one: `fine = S · coarse`, coordinate by
//! coordinate. It is the same size both ways, so it can be iterated.
//!
//! Which rings:
//!
//! * **Interpolating, `R = 3`** (`12n + 1` vertices). The smallest net that
//!   maps onto itself is two rings: a fine point of ring `≤ 2` lies at coarse
//!   parameter `≤ 1`; an edge point there needs the vertex beyond each end of
//!   its edge (coarse ring `≤ 2`) and a face point the 4×4 grid around its
//!   face (also ring `≤ 2`), and the points beyond `p` are made by the rule
//!   from `p`'s own ring. But the 4-point basis functions reach three coarse
//!   intervals (1-D support `(−3, 3)`), so the surface on any neighbourhood
//!   of `p` depends on ring 3 as well. With three rings the net still maps
//!   onto itself (fine ring 3 lies at coarse 1½ and needs coarse ring 3) and
//!   it determines the surface over the whole first ring of faces, which is
//!   what Reif's analysis needs; the two-ring spectrum is contained in it
//!   (the three-ring matrix is block triangular with the two-ring one as a
//!   block), the extra eigenvalues are those of the ring-3 band.
//! * **Catmull–Clark, `R = 2`** (`6n + 1` vertices). One ring (`2n + 1`,
//!   the matrix of most papers) already maps onto itself and holds the
//!   subdominant eigenvalue, but the bicubic B-spline basis reaches two
//!   intervals, so the surface around `p` depends on ring 2; its extra
//!   eigenvalues are the regular ones `1/8, 1/16, …`.
//!
//! [`local_matrix_with_rings`] takes another size (at least the smallest
//! invariant one) for comparisons.
//!
//! The weights are evaluated in `f64` by the same rules as [`step`](super::step)
//! (all rows come from interior vertices, the patch's own boundary is outside
//! the neighbourhood): old vertices kept, edge points `b(u + w) + a(s_u + s_w)`,
//! face points the tensor product with the points beyond each corner, those
//! beyond `p` made by the [`RuleSet`]'s straight and diagonal stencils
//! counted from the edge or face in question; Catmull–Clark's face, edge and
//! vertex rules. A test checks `S` against `step` itself by linearity.
//!
//! # Spectrum
//!
//! Every rule is applied the same way from each edge, so `S` commutes with
//! turning the neighbourhood by one sector. A discrete Fourier transform
//! over the sectors splits it into blocks, one per rotational mode `k`
//! (`R(R + 1)` square, with `p` added for `k = 0`); mode `n − k` is the
//! complex conjugate of mode `k`. The eigenvalues are those of the blocks
//! (complex Schur form), each labelled with its mode, sorted by modulus
//! (descending; ties by real part, then imaginary part, descending, then the
//! lower mode first, a mode-`k` value followed by its mode-`(n − k)`
//! conjugate) and grouped within [`TOLERANCE`]. An eigenvector of mode `k`
//! turns by `e^{2πik/n}` from one sector to the next.
//!
//! The interpolating matrices have defective eigenvalues: the 1-D 4-point
//! matrix has `¼` twice with a single eigenvector, so its tensor product has
//! Jordan blocks at `¼` and `1/16`. Any eigenvalue routine returns such a
//! value split into a small circle (about `ε^{1/m}` wide for a block of size
//! `m`, here up to a few `1e-6`), so values of one block closer than
//! [`CLUSTER`] are replaced by their mean, which is accurate to rounding.
//!
//! # Conditions
//!
//! With `λ0, λ1, λ2, λ3, …` the sorted eigenvalues:
//!
//! * **affine** — the rows of `S` sum to 1 (so the constant vector is an
//!   eigenvector for 1: the surface moves with the mesh) and 1 is a simple
//!   dominant eigenvalue (`λ0 = 1 > |λ1|`);
//! * **subdominant real double** — `λ1 = λ2` is real and positive with two
//!   independent eigenvectors;
//! * **dominant gap** — the subdominant pair strictly dominates the rest,
//!   `|λ2| > |λ3|` (`λ1 > |λ3|` when the pair is real and double);
//! * **characteristic map regular** — the neighbourhood laid out in the plane
//!   by the two subdominant eigenvectors (the control net of the
//!   characteristic map; for the interpolating scheme its points lie on the
//!   map itself): every quad is strictly convex with the same orientation,
//!   and the outermost ring is a simple closed polygon winding once around
//!   the centre. A piecewise-linear map whose cells all keep their
//!   orientation and whose border is a simple loop is one-to-one, so this
//!   checks regularity and injectivity numerically, cell by cell, over the
//!   segments of the map. The next level is the same picture scaled by `λ1`.
//!
//! All four together are Reif's sufficient condition for a C1 limit surface
//! at the vertex (the verdict "C1 conditions hold").

// Indexing review (the crate denies `clippy::indexing_slicing`): every
// index here comes from the neighbourhood layout this module builds for a
// valence already checked to lie in 3 ..= 16 (`check_valence`), so rows,
// columns and ring entries are below `Layout::size()` by construction;
// eigenvalue runs index within `0..values.len()`. The tests build and
// analyse every valence of that range for every scheme and preset.
#![allow(clippy::indexing_slicing)]

use std::f64::consts::TAU;
use std::ops::RangeInclusive;

use nalgebra::{Complex, DMatrix, DVector, Schur};
use serde::{Deserialize, Serialize};

use super::rules::{MAX_RULE_VALENCE, Preset, RuleSet, exam_rule};
use super::symbolic::{Evaluator, PatchError};
use super::topology::PolyMesh;
use super::{Params, Scheme, SubdivisionError};
use crate::shapes;

type C64 = Complex<f64>;

/// Smallest valence analysed.
pub const MIN_VALENCE: usize = 3;

/// Largest valence analysed.
pub const MAX_VALENCE: usize = 16;

/// Largest neighbourhood [`local_matrix_with_rings`] builds.
pub const MAX_RINGS: usize = 6;

/// Eigenvalues closer than this (in the complex plane) count as one,
/// and `|λ2| − |λ3|` must exceed it for a gap.
pub const TOLERANCE: f64 = 1e-7;

/// Eigenvalues of one rotational block closer than this are taken as one
/// multiple eigenvalue and reported as their mean (see the module
/// documentation).
pub const CLUSTER: f64 = 1e-4;

/// Largest deviation of a row sum from 1 that still counts as affine.
pub const AFFINE_TOLERANCE: f64 = 1e-9;

/// Most samples one [`sweep`] takes.
pub const MAX_SAMPLES: usize = 10_000;

/// Why an analysis could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// Valence outside [`MIN_VALENCE`] … [`MAX_VALENCE`].
    #[error("the valence must be {MIN_VALENCE} to {MAX_VALENCE}, not {0}")]
    Valence(usize),
    /// A neighbourhood too small to map onto itself, or too large.
    #[error(
        "the {scheme} scheme needs a neighbourhood of {min} to {max} rings, not {rings}",
        scheme = .scheme.id()
    )]
    Rings {
        /// The scheme.
        scheme: Scheme,
        /// Rings asked for.
        rings: usize,
        /// The smallest invariant neighbourhood.
        min: usize,
        /// [`MAX_RINGS`].
        max: usize,
    },
    /// Tension or rules refused.
    #[error(transparent)]
    Params(#[from] SubdivisionError),
    /// A sweep that cannot be made (range, sample count, parameter).
    #[error("{0}")]
    Sweep(String),
    /// The eigenvalue iteration did not converge (absurd weights).
    #[error("the eigenvalue computation did not converge")]
    NoConvergence,
    /// The generated neighbourhood was not the grid expected (a bug).
    #[error("the neighbourhood is not the expected quad grid: {0}")]
    Internal(String),
}

/// A vertex of the neighbourhood: point `(i, j)` of sector `sector`
/// (`(0, 0)` is the centre, `(0, j)` is `(j, 0)` of the next sector).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Site {
    /// Sector, counter-clockwise from the one that starts at `q_0`.
    pub sector: usize,
    /// Steps along the sector's first edge direction.
    pub i: usize,
    /// Steps along its second edge direction.
    pub j: usize,
}

impl Site {
    /// The ring the vertex lies on (0 for the centre).
    pub fn ring(self) -> usize {
        self.i.max(self.j)
    }
}

/// Index layout of `rings` rings around a vertex of valence `n`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Layout {
    n: usize,
    rings: usize,
}

impl Layout {
    fn per_sector(self) -> usize {
        self.rings * (self.rings + 1)
    }

    fn size(self) -> usize {
        1 + self.n * self.per_sector()
    }

    /// Index of point `(i, j)` of sector `s` (`i, j ≤ rings`), numbered as
    /// [`shapes::extraordinary_patch`] numbers its vertices.
    fn id(self, s: usize, i: usize, j: usize) -> usize {
        let (n, r, ps) = (self.n, self.rings, self.per_sector());
        let s = s % n;
        match (i, j) {
            (0, 0) => 0,
            (i, 0) => 1 + s * ps + (i - 1),
            (0, j) => 1 + ((s + 1) % n) * ps + (j - 1),
            (i, j) => 1 + s * ps + r + (i - 1) * r + (j - 1),
        }
    }

    /// First index of sector `s`'s own vertices, and the offset within.
    fn offset(self, s: usize, a: usize) -> usize {
        1 + s * self.per_sector() + a
    }

    fn site(self, index: usize) -> Site {
        if index == 0 {
            return Site {
                sector: 0,
                i: 0,
                j: 0,
            };
        }
        let (r, ps) = (self.rings, self.per_sector());
        let sector = (index - 1) / ps;
        let local = (index - 1) % ps;
        if local < r {
            Site {
                sector,
                i: local + 1,
                j: 0,
            }
        } else {
            let l = local - r;
            Site {
                sector,
                i: l / r + 1,
                j: l % r + 1,
            }
        }
    }

    /// The neighbourhood's quads, counter-clockwise, sector by sector, row by row.
    fn quads(self) -> Vec<[usize; 4]> {
        let r = self.rings;
        let mut out = Vec::with_capacity(self.n * r * r);
        for s in 0..self.n {
            for i in 0..r {
                for j in 0..r {
                    out.push([
                        self.id(s, i, j),
                        self.id(s, i + 1, j),
                        self.id(s, i + 1, j + 1),
                        self.id(s, i, j + 1),
                    ]);
                }
            }
        }
        out
    }

    /// The outermost ring as a closed loop, counter-clockwise.
    fn outer_loop(self) -> Vec<usize> {
        let r = self.rings;
        let mut out = Vec::with_capacity(2 * r * self.n);
        for s in 0..self.n {
            for j in 0..r {
                out.push(self.id(s, r, j));
            }
            for i in (1..=r).rev() {
                out.push(self.id(s, i, r));
            }
        }
        out
    }
}

/// The rings [`local_matrix`] takes for `scheme` (see the module
/// documentation): 3 for the interpolating scheme, 2 for Catmull–Clark.
pub fn neighbourhood_rings(scheme: Scheme) -> usize {
    match scheme {
        Scheme::Interpolating => 3,
        Scheme::CatmullClark => 2,
    }
}

/// The smallest neighbourhood that one step maps onto itself: 2 rings for
/// the interpolating scheme, 1 for Catmull–Clark.
pub fn minimal_rings(scheme: Scheme) -> usize {
    match scheme {
        Scheme::Interpolating => 2,
        Scheme::CatmullClark => 1,
    }
}

/// The local subdivision matrix `S` of a vertex (see the module
/// documentation), in `f64`, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalMatrix {
    valence: usize,
    scheme: Scheme,
    layout: Layout,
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

    /// The weight of coarse vertex `col` in fine vertex `row` (0 outside).
    pub fn weight(&self, row: usize, col: usize) -> f64 {
        let n = self.size();
        if row >= n || col >= n {
            return 0.0;
        }
        self.weights[row * n + col]
    }

    /// Row `row`: the weights of fine vertex `row` over the coarse vertices.
    pub fn row(&self, row: usize) -> &[f64] {
        let n = self.size();
        self.weights.get(row * n..(row + 1) * n).unwrap_or(&[])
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
        (0..self.size())
            .map(|r| (self.row(r).iter().sum::<f64>() - 1.0).abs())
            .fold(0.0, f64::max)
    }

    /// `S · x` for a vector of coarse values (one per vertex).
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        (0..self.size())
            .map(|r| self.row(r).iter().zip(x).map(|(w, v)| w * v).sum())
            .collect()
    }

    fn at(&self, row: usize, col: usize) -> f64 {
        self.weights[row * self.size() + col]
    }
}

fn check_valence(valence: usize) -> Result<(), AnalysisError> {
    if (MIN_VALENCE..=MAX_VALENCE).contains(&valence) {
        Ok(())
    } else {
        Err(AnalysisError::Valence(valence))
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
    let internal = |e: &dyn std::fmt::Display| AnalysisError::Internal(e.to_string());
    let mesh =
        shapes::extraordinary_patch(valence as u32, big.rings as u32).map_err(|e| internal(&e))?;
    let poly = PolyMesh::from_mesh(&mesh).map_err(|e| internal(&e))?;
    if poly.vertex_count() != big.size() {
        return Err(AnalysisError::Internal(format!(
            "{} vertices, expected {}",
            poly.vertex_count(),
            big.size()
        )));
    }
    let size = layout.size();
    let eval = Evaluator::new(&poly, params);
    let mut weights = vec![0.0; size * size];
    let mut wide = vec![0.0; big.size()];
    for (index, row) in weights.chunks_exact_mut(size).enumerate() {
        wide.fill(0.0);
        fine_vertex(&eval, big, layout.site(index), &mut wide).map_err(|e| internal(&e))?;
        for (col, &w) in wide.iter().enumerate() {
            if w == 0.0 {
                continue;
            }
            let site = big.site(col);
            if site.ring() > rings {
                return Err(AnalysisError::Internal(format!(
                    "row {index} reads {site:?}, outside the {rings} rings"
                )));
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

/// Effective weights of the real vertices in one new point next to an
/// extraordinary vertex `p`, labelled by their place in `p`'s ring.
#[derive(Clone, Debug, PartialEq)]
pub struct RingWeights {
    /// Weight on the extraordinary vertex `p`.
    pub centre: f64,
    /// Weights on `q_0 … q_{v−1}`.
    pub q: Vec<f64>,
    /// Weights on `r_0 … r_{v−1}`.
    pub r: Vec<f64>,
    /// Weights on vertices outside `p`'s ring, which the regular part of the
    /// stencil uses (named as in the exam: `q_0'` is the vertex beyond `q_0`).
    pub outer: Vec<(String, f64)>,
}

impl RingWeights {
    /// Sum of all weights.
    pub fn sum(&self) -> f64 {
        self.centre
            + self.q.iter().sum::<f64>()
            + self.r.iter().sum::<f64>()
            + self.outer.iter().map(|(_, w)| w).sum::<f64>()
    }
}

/// The effective weights of the edge point of `p q_0` and of the face
/// point of the face `(p, q_0, r_0, q_1)`, where `p` has valence `valence`
/// in an otherwise regular net: the rules of `params` evaluated on the real
/// vertices (the same evaluation as the rows of [`local_matrix`]).
pub fn effective_weights(
    valence: usize,
    params: &Params,
) -> Result<(RingWeights, RingWeights), AnalysisError> {
    check_valence(valence)?;
    // Three rings: the rules of the face point read the rings of ring-2
    // vertices, which are then interior.
    let layout = Layout {
        n: valence,
        rings: 3,
    };
    let internal = |e: &dyn std::fmt::Display| AnalysisError::Internal(e.to_string());
    let mesh = shapes::extraordinary_patch(valence as u32, layout.rings as u32)
        .map_err(|e| internal(&e))?;
    let poly = PolyMesh::from_mesh(&mesh).map_err(|e| internal(&e))?;
    let eval = Evaluator::new(&poly, params);
    let id = |s: usize, i: usize, j: usize| layout.id(s, i, j);
    let mut edge = vec![0.0; layout.size()];
    eval.edge(&mut edge, 1.0, 0, id(0, 1, 0))
        .map_err(|e| internal(&e))?;
    let mut face = vec![0.0; layout.size()];
    eval.face(&mut face, 1.0, [0, id(0, 1, 0), id(0, 1, 1), id(0, 0, 1)])
        .map_err(|e| internal(&e))?;
    let n = valence;
    // The outer vertices the tensor-product rules read, in the order and
    // with the names of the exam's working.
    let edge_names = [(id(0, 2, 0), "q_0'")];
    let face_names = [
        (id(0, 2, 0), "q_0' (beyond q_0 along p q_0)"),
        (id(1, 2, 0), "q_1' (beyond q_1 along p q_1)"),
        (id(0, 1, 2), "beyond r_0 along q_0 r_0"),
        (id(0, 2, 1), "beyond r_0 along q_1 r_0"),
        (id(n - 1, 1, 2), "diagonal beyond q_0"),
        (id(1, 2, 1), "diagonal beyond q_1"),
        (id(0, 2, 2), "diagonal beyond r_0"),
    ];
    let label = |row: &[f64], names: &[(usize, &str)]| {
        let ring: Vec<usize> = (0..n).map(|k| id(k, 1, 0)).collect();
        let diagonal: Vec<usize> = (0..n).map(|k| id(k, 1, 1)).collect();
        let mut outer: Vec<(String, f64)> = names
            .iter()
            .map(|&(i, name)| (name.to_owned(), row[i]))
            .collect();
        // Any other vertex a rule reads (Kobbelt's face points read more
        // of the second ring), by its place in the net.
        for (i, &w) in row.iter().enumerate() {
            let known = i == 0
                || ring.contains(&i)
                || diagonal.contains(&i)
                || names.iter().any(|&(k, _)| k == i);
            if !known && w != 0.0 {
                let Site { sector, i, j } = layout.site(i);
                outer.push((format!("({i}, {j}) of sector {sector}"), w));
            }
        }
        RingWeights {
            centre: row[0],
            q: ring.iter().map(|&i| row[i]).collect(),
            r: diagonal.iter().map(|&i| row[i]).collect(),
            outer,
        }
    };
    Ok((label(&edge, &edge_names), label(&face, &face_names)))
}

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
    fn new(z: C64, frequency: usize) -> Eigenvalue {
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

    fn z(self) -> C64 {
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
    /// `λ_i` (0 the dominant one), or zero past the end.
    pub fn lambda(&self, i: usize) -> Eigenvalue {
        self.eigenvalues.get(i).copied().unwrap_or(Eigenvalue {
            re: 0.0,
            im: 0.0,
            modulus: 0.0,
            frequency: 0,
        })
    }
}

/// The Fourier blocks of `S`, for modes `0 ..= n/2` (block 0 has `p` first).
fn fourier_blocks(m: &LocalMatrix) -> Vec<DMatrix<C64>> {
    let layout = m.layout;
    let (n, ps) = (layout.n, layout.per_sector());
    let mut out = Vec::with_capacity(n / 2 + 1);
    let turn = |k: usize, s: usize| C64::from_polar(1.0, TAU * ((k * s) % n) as f64 / n as f64);
    for k in 0..=n / 2 {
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
        out.push(b);
    }
    out
}

/// Eigenvalues of a complex matrix from its Schur form.
fn block_eigenvalues(b: &DMatrix<C64>) -> Result<Vec<C64>, AnalysisError> {
    let dim = b.nrows();
    if b.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(AnalysisError::NoConvergence);
    }
    // The strictest stopping test first; a looser one if that stalls.
    let schur = [f64::EPSILON, 1e-14, 1e-12]
        .into_iter()
        .find_map(|eps| Schur::try_new(b.clone(), eps, 20_000))
        .ok_or(AnalysisError::NoConvergence)?;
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
fn merge_clusters(values: &mut [C64]) {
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
fn paired(k: usize, n: usize) -> bool {
    k != 0 && 2 * k != n
}

fn spectrum_of_blocks(n: usize, blocks: &[DMatrix<C64>]) -> Result<Spectrum, AnalysisError> {
    let mut eigenvalues = Vec::new();
    for (k, b) in blocks.iter().enumerate() {
        for z in block_eigenvalues(b)? {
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

/// Right singular vectors of `b − z·I` for its `count` smallest singular
/// values, with those values (ascending).
fn null_vectors(b: &DMatrix<C64>, z: C64, count: usize) -> Vec<(f64, DVector<C64>)> {
    let dim = b.nrows();
    let shifted = b - DMatrix::<C64>::identity(dim, dim) * z;
    let svd = shifted.svd(false, true);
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

/// Eigenvector(s) of mode `k` for `z`, spread over the neighbourhood.
fn eigenvectors(
    layout: Layout,
    blocks: &[DMatrix<C64>],
    k: usize,
    z: C64,
    count: usize,
) -> Vec<(f64, Vec<C64>)> {
    let (base, conj) = block_for(layout.n, k);
    let Some(b) = blocks.get(base) else {
        return Vec::new();
    };
    let zb = if conj { z.conj() } else { z };
    null_vectors(b, zb, count)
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
        .collect()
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

/// The result of the check of the characteristic map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MapCheck {
    /// The two eigenvectors are (numerically) dependent or vanish on the
    /// outer ring: the map collapses onto a line or a point.
    pub degenerate: bool,
    /// Quads (indices into [`CharacteristicMap::quads`]) that are not
    /// strictly convex with the common orientation.
    pub folded_quads: Vec<usize>,
    /// How often the outer ring winds around the centre.
    pub winding: i64,
    /// The outer ring does not cross itself.
    pub outer_ring_simple: bool,
}

impl MapCheck {
    /// Regular and injective on the net.
    pub fn holds(&self) -> bool {
        !self.degenerate
            && self.folded_quads.is_empty()
            && self.winding == 1
            && self.outer_ring_simple
    }
}

/// The neighbourhood laid out by the two subdominant eigenvectors: the
/// control net of the characteristic map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CharacteristicMap {
    /// One point per vertex of the neighbourhood (indices as in
    /// [`LocalMatrix`]). `q_0` (the first vertex of sector 0) lies at
    /// `(1, 0)` and the quads turn counter-clockwise.
    pub points: Vec<[f64; 2]>,
    /// The quads of the neighbourhood.
    pub quads: Vec<[usize; 4]>,
    /// For each quad, its sector and ring.
    pub quad_sites: Vec<(usize, usize)>,
    /// The outermost ring as a closed loop.
    pub outer_loop: Vec<usize>,
    /// One level finer is the same picture scaled by this (`|λ1|`).
    pub scale: f64,
    /// The numerical check.
    pub check: MapCheck,
}

impl CharacteristicMap {
    /// The points `levels` steps finer (scaled by `scale^levels`).
    pub fn level(&self, levels: u32) -> Vec<[f64; 2]> {
        let f = self.scale.powi(levels as i32);
        self.points.iter().map(|p| [p[0] * f, p[1] * f]).collect()
    }
}

fn subdominant_and_map(
    m: &LocalMatrix,
    blocks: &[DMatrix<C64>],
    spectrum: &Spectrum,
) -> (Subdominant, CharacteristicMap) {
    let layout = m.layout;
    let n = layout.n;
    let (l1, l2, l3) = (spectrum.lambda(1), spectrum.lambda(2), spectrum.lambda(3));
    let conjugate_modes = paired(l1.frequency, n)
        && l1.frequency + l2.frequency == n
        && (l2.z() - l1.z().conj()).norm() < TOLERANCE;
    let mut independent = true;
    let (x, y) = if conjugate_modes {
        // One complex eigenvector v of mode k; v̄ belongs to mode n − k.
        let mut v = eigenvectors(layout, blocks, l1.frequency, l1.z(), 1)
            .into_iter()
            .next()
            .map(|(_, v)| v)
            .unwrap_or_default();
        // Turn so that q_0 lies on the positive real axis at 1.
        if let Some(&c) = v.get(layout.id(0, 1, 0))
            && c.norm() > 1e-12
        {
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
        let pair = eigenvectors(layout, blocks, l1.frequency, l1.z(), 2);
        let scale = blocks
            .get(block_for(n, l1.frequency).0)
            .map_or(1.0, |b| b.norm().max(1.0));
        independent = pair.get(1).is_some_and(|(sigma, _)| *sigma < 1e-6 * scale);
        let mut it = pair.into_iter().map(|(_, v)| realify(&v));
        (it.next().unwrap_or_default(), it.next().unwrap_or_default())
    } else {
        let first = eigenvectors(layout, blocks, l1.frequency, l1.z(), 1);
        let second = eigenvectors(layout, blocks, l2.frequency, l2.z(), 1);
        (
            first.first().map(|(_, v)| realify(v)).unwrap_or_default(),
            second.first().map(|(_, v)| realify(v)).unwrap_or_default(),
        )
    };
    let size = layout.size();
    let mut points: Vec<[f64; 2]> = (0..size)
        .map(|i| {
            [
                x.get(i).copied().unwrap_or(0.0),
                y.get(i).copied().unwrap_or(0.0),
            ]
        })
        .collect();
    if !conjugate_modes {
        normalise(&mut points, layout.id(0, 1, 0));
    }
    let quads = layout.quads();
    // Counter-clockwise overall.
    let area: f64 = quads.iter().map(|q| signed_area(&points, q)).sum();
    if area < 0.0 {
        for p in &mut points {
            p[1] = -p[1];
        }
    }
    let outer_loop = layout.outer_loop();
    let check = check_map(&points, &quads, &outer_loop);
    let r = layout.rings;
    let quad_sites = (0..quads.len())
        .map(|q| {
            let local = q % (r * r);
            (q / (r * r), (local / r).max(local % r) + 1)
        })
        .collect();
    let eigenvectors = [
        points.iter().map(|p| p[0]).collect(),
        points.iter().map(|p| p[1]).collect(),
    ];
    let map = CharacteristicMap {
        points,
        quads,
        quad_sites,
        outer_loop,
        scale: l1.modulus,
        check,
    };
    (
        Subdominant {
            lambda1: l1,
            lambda2: l2,
            lambda3: l3,
            eigenvectors,
            independent,
        },
        map,
    )
}

/// Makes a pair of real vectors into a round picture: equal spread in
/// both directions (a linear change of basis keeps the map's regularity),
/// `q_0` at `(1, 0)`.
fn normalise(points: &mut [[f64; 2]], q0: usize) {
    let (mut xx, mut xy, mut yy) = (0.0, 0.0, 0.0);
    for p in points.iter() {
        xx += p[0] * p[0];
        xy += p[0] * p[1];
        yy += p[1] * p[1];
    }
    let det = xx * yy - xy * xy;
    let trace = xx + yy;
    if trace <= 0.0 || det <= 1e-18 * trace * trace {
        return;
    }
    // Inverse square root of the 2×2 covariance [[xx, xy], [xy, yy]].
    let s = det.sqrt();
    let t = (trace + 2.0 * s).sqrt();
    let root = [[(xx + s) / t, xy / t], [xy / t, (yy + s) / t]];
    let inv_det = 1.0 / (root[0][0] * root[1][1] - root[0][1] * root[1][0]);
    let inv = [
        [root[1][1] * inv_det, -root[0][1] * inv_det],
        [-root[1][0] * inv_det, root[0][0] * inv_det],
    ];
    for p in points.iter_mut() {
        *p = [
            inv[0][0] * p[0] + inv[0][1] * p[1],
            inv[1][0] * p[0] + inv[1][1] * p[1],
        ];
    }
    let Some(&[cx, cy]) = points.get(q0) else {
        return;
    };
    let r2 = cx * cx + cy * cy;
    if r2 < 1e-24 {
        return;
    }
    // Multiply by conj(c)/|c|² as complex numbers.
    let (fx, fy) = (cx / r2, -cy / r2);
    for p in points.iter_mut() {
        *p = [p[0] * fx - p[1] * fy, p[0] * fy + p[1] * fx];
    }
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn signed_area(points: &[[f64; 2]], quad: &[usize; 4]) -> f64 {
    let p = |i: usize| points[quad[i]];
    0.5 * (cross(p(0), p(1), p(2)) + cross(p(0), p(2), p(3)))
}

/// Proper crossing of segments `ab` and `cd`.
fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let d1 = cross(a, b, c);
    let d2 = cross(a, b, d);
    let d3 = cross(c, d, a);
    let d4 = cross(c, d, b);
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

fn check_map(points: &[[f64; 2]], quads: &[[usize; 4]], outer: &[usize]) -> MapCheck {
    let radius = points.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
    let eps = 1e-10 * radius * radius;
    let outer_points: Vec<[f64; 2]> = outer.iter().map(|&i| points[i]).collect();
    let degenerate = !radius.is_finite()
        || radius < 1e-12
        || outer_points
            .iter()
            .any(|p| p[0].hypot(p[1]) < 1e-9 * radius)
        || quads.iter().all(|q| signed_area(points, q).abs() <= eps);
    let folded_quads = quads
        .iter()
        .enumerate()
        .filter(|(_, q)| {
            (0..4).any(|c| {
                let turn = cross(points[q[c]], points[q[(c + 1) % 4]], points[q[(c + 2) % 4]]);
                turn.is_nan() || turn <= eps
            })
        })
        .map(|(i, _)| i)
        .collect();
    let m = outer_points.len();
    let mut angle = 0.0;
    for i in 0..m {
        let (a, b) = (outer_points[i], outer_points[(i + 1) % m]);
        angle += (a[0] * b[1] - a[1] * b[0]).atan2(a[0] * b[0] + a[1] * b[1]);
    }
    let winding = if angle.is_finite() {
        (angle / TAU).round() as i64
    } else {
        0
    };
    let mut simple = true;
    'outer: for i in 0..m {
        for j in i + 2..m {
            if i == 0 && j == m - 1 {
                continue;
            }
            let (a, b) = (outer_points[i], outer_points[(i + 1) % m]);
            let (c, d) = (outer_points[j], outer_points[(j + 1) % m]);
            if segments_cross(a, b, c, d) {
                simple = false;
                break 'outer;
            }
        }
    }
    MapCheck {
        degenerate,
        folded_quads,
        winding,
        outer_ring_simple: simple,
    }
}

/// Reif's conditions, each on its own.
// Four independent yes/no answers are what this struct is for.
#[allow(clippy::struct_excessive_bools)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Conditions {
    /// Rows sum to 1 and 1 is the simple dominant eigenvalue.
    pub affine: bool,
    /// `λ1 = λ2` real, positive, with two eigenvectors.
    pub subdominant_real_double: bool,
    /// `|λ2| > |λ3|`.
    pub dominant_gap: bool,
    /// The characteristic map's net is regular and one-to-one.
    pub characteristic_map_regular: bool,
}

impl Conditions {
    /// All four hold.
    pub fn all(self) -> bool {
        self.affine
            && self.subdominant_real_double
            && self.dominant_gap
            && self.characteristic_map_regular
    }
}

/// A sentence per condition: what was found, and on failure what it looks
/// like on the surface.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Explanations {
    /// For [`Conditions::affine`].
    pub affine: String,
    /// For [`Conditions::subdominant_real_double`].
    pub subdominant_real_double: String,
    /// For [`Conditions::dominant_gap`].
    pub dominant_gap: String,
    /// For [`Conditions::characteristic_map_regular`].
    pub characteristic_map_regular: String,
}

/// Everything the analysis finds for one vertex.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StencilAnalysis {
    /// Valence of the vertex.
    pub valence: usize,
    /// The scheme.
    pub scheme: Scheme,
    /// The rule set's id (`exam`, `kobbelt`, `opposite` or `custom`).
    pub rules: String,
    /// The 4-point tension.
    pub tension: f64,
    /// Rings of the neighbourhood.
    pub rings: usize,
    /// Size of `S`.
    pub size: usize,
    /// Largest deviation of a row sum of `S` from 1.
    pub row_sum_error: f64,
    /// Eigenvalues, grouped.
    pub spectrum: Spectrum,
    /// The subdominant pair.
    pub subdominant: Subdominant,
    /// The characteristic map's net.
    pub characteristic_map: CharacteristicMap,
    /// Reif's conditions.
    pub conditions: Conditions,
    /// What each condition found, in words.
    pub explanations: Explanations,
    /// All conditions hold.
    pub c1: bool,
    /// The verdict in words.
    pub verdict: String,
}

/// Builds `S` for `valence` under `params` and analyses it.
pub fn analyse(valence: usize, params: &Params) -> Result<StencilAnalysis, AnalysisError> {
    let m = local_matrix(valence, params)?;
    analyse_matrix(&m, params)
}

fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map_or_else(String::new, |c| c.to_uppercase().chain(chars).collect())
}

fn fmt_z(e: Eigenvalue) -> String {
    if e.is_real() {
        format!("{:.6}", e.re)
    } else {
        let sign = if e.im < 0.0 { '−' } else { '+' };
        format!("{:.6} {sign} {:.6}i", e.re, e.im.abs())
    }
}

/// Analyses a matrix built by [`local_matrix`] (`params` names the rules
/// and tension in the report).
pub fn analyse_matrix(m: &LocalMatrix, params: &Params) -> Result<StencilAnalysis, AnalysisError> {
    let blocks = fourier_blocks(m);
    let spectrum = spectrum_of_blocks(m.valence, &blocks)?;
    let (subdominant, map) = subdominant_and_map(m, &blocks, &spectrum);
    let row_sum_error = m.row_sum_error();
    let (l0, l1, l2, l3) = (
        spectrum.lambda(0),
        spectrum.lambda(1),
        subdominant.lambda2,
        subdominant.lambda3,
    );
    let one_simple = (l0.z() - C64::new(1.0, 0.0)).norm() < TOLERANCE
        && spectrum.groups.first().is_some_and(|g| g.multiplicity == 1)
        && l1.modulus < 1.0 - TOLERANCE;
    let affine = row_sum_error < AFFINE_TOLERANCE && one_simple;
    let affine_text = if affine {
        "every row of S sums to 1, so the constant vector is an eigenvector for 1, and 1 is \
         the single largest eigenvalue: the surface moves with the mesh and the neighbourhood \
         converges to one point"
            .to_owned()
    } else if row_sum_error >= AFFINE_TOLERANCE {
        format!(
            "the rows of S do not sum to 1 (off by up to {row_sum_error:.3e}): some stencil's \
             weights do not add up to 1, so the surface does not move with the mesh; moving \
             the mesh away from the origin pulls the vertex towards or away from the origin"
        )
    } else {
        format!(
            "the rows sum to 1, but 1 is not the single dominant eigenvalue (largest |λ| = {:.6}, \
             next {:.6}): the neighbourhood does not shrink to one point, the surface near the \
             vertex blows up or does not settle",
            l0.modulus, l1.modulus
        )
    };
    let real_double = l1.is_real()
        && l2.is_real()
        && (l1.z() - l2.z()).norm() < TOLERANCE
        && l1.re > TOLERANCE
        && subdominant.independent;
    let double_text = if real_double {
        format!(
            "λ1 = λ2 = {:.6} is real and double: the tangent directions shrink at the same \
             rate without turning",
            l1.re
        )
    } else if !(l1.is_real() && l2.is_real()) {
        format!(
            "λ1 = {}, λ2 = {} are complex: the ring around the vertex turns a little at every \
             level, so the surface spirals (twists) into the vertex",
            fmt_z(l1),
            fmt_z(l2)
        )
    } else if (l1.z() - l2.z()).norm() >= TOLERANCE {
        format!(
            "λ1 = {} and λ2 = {} differ: one tangent direction shrinks faster than the other, \
             the rings flatten into ever thinner ellipses and the surface forms a crease or \
             ridge through the vertex",
            fmt_z(l1),
            fmt_z(l2)
        )
    } else if l1.re <= TOLERANCE {
        format!(
            "λ1 = λ2 = {} is not positive: the ring around the vertex flips (or vanishes) from \
             level to level, the surface oscillates around the vertex",
            fmt_z(l1)
        )
    } else {
        format!(
            "λ1 = λ2 = {} has only one eigenvector (a Jordan block): the tangent plane is not \
             spanned, the surface is not smooth at the vertex",
            fmt_z(l1)
        )
    };
    let dominant_gap = l2.modulus - l3.modulus > TOLERANCE;
    let gap_text = if dominant_gap {
        format!(
            "|λ2| = {:.6} > |λ3| = {:.6}: everything but the tangent plane vanishes faster, so \
             the surface flattens into a plane at the vertex",
            l2.modulus, l3.modulus
        )
    } else {
        format!(
            "|λ3| = {:.6} is not smaller than |λ2| = {:.6}: a third direction shrinks as slowly \
             as the tangent ones, so the neighbourhood does not flatten into a plane; the \
             surface has a kink or a cone-like point at the vertex",
            l3.modulus, l2.modulus
        )
    };
    let check = &map.check;
    let regular = check.holds();
    let map_text = if regular {
        format!(
            "the characteristic map (the neighbourhood laid out by the two subdominant \
             eigenvectors) is regular and one-to-one: its {} quads keep their orientation and \
             the outer ring winds once around the centre without crossing itself",
            map.quads.len()
        )
    } else if check.degenerate {
        "the two subdominant eigenvectors do not span a plane (the characteristic map collapses \
         onto a line or a point): there is no tangent plane, the surface has a crease or a \
         point at the vertex"
            .to_owned()
    } else if check.winding != 1 {
        format!(
            "the characteristic map's outer ring winds {} times around the centre instead of \
             once: the surface wraps around the vertex more than once (or not at all), it \
             overlaps itself there",
            check.winding
        )
    } else if let Some(&q) = check.folded_quads.first() {
        let (sector, ring) = map.quad_sites.get(q).copied().unwrap_or((0, 0));
        format!(
            "{} of the characteristic map's {} quads fold over or are not convex (first: ring \
             {ring}, sector {sector}): the map is not regular, the surface creases or folds \
             near the vertex",
            check.folded_quads.len(),
            map.quads.len()
        )
    } else {
        "the characteristic map's outer ring crosses itself: the map is not one-to-one, the \
         surface overlaps itself near the vertex"
            .to_owned()
    };
    let conditions = Conditions {
        affine,
        subdominant_real_double: real_double,
        dominant_gap,
        characteristic_map_regular: regular,
    };
    let verdict = if conditions.all() {
        format!(
            "C1 conditions hold: by Reif's criterion the limit surface is smooth (C1) at a \
             vertex of valence {} (λ1 = {:.6}).",
            m.valence, l1.re
        )
    } else {
        let failed: Vec<(&str, &str)> = [
            (conditions.affine, "affine invariance", affine_text.as_str()),
            (
                conditions.subdominant_real_double,
                "a real double subdominant eigenvalue",
                double_text.as_str(),
            ),
            (conditions.dominant_gap, "a dominant gap", gap_text.as_str()),
            (
                conditions.characteristic_map_regular,
                "a regular characteristic map",
                map_text.as_str(),
            ),
        ]
        .into_iter()
        .filter(|(holds, _, _)| !holds)
        .map(|(_, name, text)| (name, text))
        .collect();
        let names: Vec<&str> = failed.iter().map(|(name, _)| *name).collect();
        let first = failed.first().map_or("", |(_, text)| *text);
        format!(
            "Not C1 by Reif's criterion: it lacks {}. {}.",
            names.join(", "),
            capitalised(first)
        )
    };
    Ok(StencilAnalysis {
        valence: m.valence,
        scheme: m.scheme,
        rules: params.rules.id().to_owned(),
        tension: params.tension,
        rings: m.layout.rings,
        size: m.size(),
        row_sum_error,
        spectrum,
        subdominant,
        characteristic_map: map,
        c1: conditions.all(),
        conditions,
        explanations: Explanations {
            affine: affine_text,
            subdominant_real_double: double_text,
            dominant_gap: gap_text,
            characteristic_map_regular: map_text,
        },
        verdict,
    })
}

/// Which stencil of a valence's rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StencilPart {
    /// The point straight on beyond the vertex.
    Straight,
    /// The point diagonally beyond it.
    Diagonal,
}

/// One weight of a stencil.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WeightSlot {
    /// The weight on the vertex itself.
    Centre,
    /// The weight on edge neighbour `q_i`.
    Q(usize),
    /// The weight on face-diagonal vertex `r_i`.
    R(usize),
}

/// The parameter a [`sweep`] varies.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "parameter", rename_all = "kebab-case")]
pub enum SweepParameter {
    /// Kobbelt's tension ω: the rules become the Kobbelt preset with that ω.
    KobbeltOmega,
    /// The exam preset's far-neighbour share `t` at the analysed valence
    /// (5 or more): the straight stencil gives `t/(v − 3)` to each of
    /// `q_2 … q_{v−2}` and `(1 − t)/2` to each of `q_1`, `q_{v−1}`; the
    /// diagonal likewise `r_2 … r_{v−2}` and `r_1`, `r_{v−1}`. `t = 1` is the
    /// exam preset; every stencil still sums to 1.
    ExamFarWeight,
    /// The 4-point tension `w`.
    Tension,
    /// One weight of one stencil of the rule for `valence` (only the
    /// analysed valence's entry changes its spectrum).
    Weight {
        /// The rule's valence.
        valence: usize,
        /// Which stencil.
        part: StencilPart,
        /// Which weight.
        slot: WeightSlot,
    },
}

impl SweepParameter {
    /// A name for people.
    pub fn title(self) -> String {
        match self {
            SweepParameter::KobbeltOmega => "Kobbelt's ω".to_owned(),
            SweepParameter::ExamFarWeight => "exam far-neighbour share t".to_owned(),
            SweepParameter::Tension => "tension w".to_owned(),
            SweepParameter::Weight {
                valence,
                part,
                slot,
            } => {
                let part = match part {
                    StencilPart::Straight => "straight",
                    StencilPart::Diagonal => "diagonal",
                };
                let slot = match slot {
                    WeightSlot::Centre => "p".to_owned(),
                    WeightSlot::Q(i) => format!("q_{i}"),
                    WeightSlot::R(i) => format!("r_{i}"),
                };
                format!("valence {valence} {part} weight on {slot}")
            }
        }
    }

    /// The parameter's value in `params` at `valence`, where it has one.
    pub fn current(self, params: &Params, valence: usize) -> Option<f64> {
        match self {
            SweepParameter::KobbeltOmega => match params.rules.base {
                Preset::Kobbelt { omega } => Some(omega),
                _ => None,
            },
            SweepParameter::ExamFarWeight => (valence >= 5).then(|| {
                let rule = params.rules.rule(valence);
                rule.straight.q.iter().take(valence - 1).skip(2).sum()
            }),
            SweepParameter::Tension => Some(params.tension),
            SweepParameter::Weight {
                valence,
                part,
                slot,
            } => {
                let rule = params.rules.rule(valence);
                let st = match part {
                    StencilPart::Straight => &rule.straight,
                    StencilPart::Diagonal => &rule.diagonal,
                };
                match slot {
                    WeightSlot::Centre => Some(st.centre),
                    WeightSlot::Q(i) => st.q.get(i).copied(),
                    WeightSlot::R(i) => st.r.get(i).copied(),
                }
            }
        }
    }

    /// `params` with the parameter set to `value` (at `valence` for the
    /// exam share), checked.
    pub fn apply(
        self,
        params: &Params,
        valence: usize,
        value: f64,
    ) -> Result<Params, AnalysisError> {
        let mut out = params.clone();
        match self {
            SweepParameter::KobbeltOmega => {
                out.rules = RuleSet::preset(Preset::Kobbelt { omega: value });
            }
            SweepParameter::Tension => out.tension = value,
            SweepParameter::ExamFarWeight => {
                if valence < 5 {
                    return Err(AnalysisError::Sweep(format!(
                        "valence {valence} has no far neighbours (q_2 … q_{{v−2}} is empty); \
                         the exam share is swept at valence 5 or more"
                    )));
                }
                out.rules.entries.insert(valence, exam_rule(valence, value));
            }
            SweepParameter::Weight {
                valence: v,
                part,
                slot,
            } => {
                if !(3..=MAX_RULE_VALENCE).contains(&v) || v == 4 {
                    return Err(AnalysisError::Sweep(format!(
                        "valence {v} has no editable rule (3 and 5 to {MAX_RULE_VALENCE} do)"
                    )));
                }
                let mut rule = out.rules.rule(v);
                let st = match part {
                    StencilPart::Straight => &mut rule.straight,
                    StencilPart::Diagonal => &mut rule.diagonal,
                };
                let target = match slot {
                    WeightSlot::Centre => Some(&mut st.centre),
                    WeightSlot::Q(i) => st.q.get_mut(i),
                    WeightSlot::R(i) => st.r.get_mut(i),
                };
                let Some(target) = target else {
                    return Err(AnalysisError::Sweep(format!(
                        "a valence-{v} stencil has weights 0 to {} on q and r",
                        v - 1
                    )));
                };
                *target = value;
                out.rules.entries.insert(v, rule);
            }
        }
        out.validate()?;
        Ok(out)
    }
}

/// One sample of a [`sweep`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SweepSample {
    /// The parameter's value.
    pub value: f64,
    /// `λ1`, `[re, im]`.
    pub lambda1: [f64; 2],
    /// `λ2`, `[re, im]`.
    pub lambda2: [f64; 2],
    /// `|λ3|`.
    pub lambda3_modulus: f64,
}

/// `λ1`, `λ2` and `|λ3|` at `samples` evenly spaced values of `parameter`
/// across `range` (both ends included), every other setting from `params`.
pub fn sweep(
    valence: usize,
    params: &Params,
    parameter: SweepParameter,
    range: RangeInclusive<f64>,
    samples: usize,
) -> Result<Vec<SweepSample>, AnalysisError> {
    check_valence(valence)?;
    let (lo, hi) = range.into_inner();
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(AnalysisError::Sweep(format!(
            "the range {lo} … {hi} is not finite"
        )));
    }
    if !(1..=MAX_SAMPLES).contains(&samples) {
        return Err(AnalysisError::Sweep(format!(
            "a sweep takes 1 to {MAX_SAMPLES} samples, not {samples}"
        )));
    }
    (0..samples)
        .map(|i| {
            let t = if samples == 1 {
                0.0
            } else {
                i as f64 / (samples - 1) as f64
            };
            let value = lo + (hi - lo) * t;
            let p = parameter.apply(params, valence, value)?;
            let s = spectrum(&local_matrix(valence, &p)?)?;
            Ok(SweepSample {
                value,
                lambda1: s.lambda(1).pair(),
                lambda2: s.lambda(2).pair(),
                lambda3_modulus: s.lambda(3).modulus,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_cmp)]

    use glam::Vec3;

    use super::*;
    use crate::Mesh;
    use crate::subdivision::{DEFAULT_TENSION, step};

    const PRESETS: [Preset; 3] = [
        Preset::Exam,
        Preset::Kobbelt { omega: 1.0 },
        Preset::Opposite,
    ];

    fn params(scheme: Scheme, base: Preset) -> Params {
        Params {
            scheme,
            tension: DEFAULT_TENSION,
            rules: RuleSet::preset(base),
        }
    }

    fn every_params() -> Vec<Params> {
        let mut out: Vec<Params> = PRESETS
            .into_iter()
            .map(|b| params(Scheme::Interpolating, b))
            .collect();
        out.push(params(Scheme::CatmullClark, Preset::Exam));
        out
    }

    fn catmull_clark_lambda(n: usize) -> f64 {
        let c = (TAU / n as f64).cos();
        let h = (std::f64::consts::PI / n as f64).cos();
        (5.0 + c + h * (2.0 * (9.0 + c)).sqrt()) / 16.0
    }

    #[test]
    fn layout_follows_the_patch_numbering() {
        for n in [3usize, 5, 8] {
            for rings in 1..=4usize {
                let layout = Layout { n, rings };
                let mesh = shapes::extraordinary_patch(n as u32, rings as u32).unwrap();
                assert_eq!(mesh.positions().len(), layout.size());
                let scale = 1.0 / (2.0 * (std::f64::consts::PI / n as f64).cos()).max(1.0);
                let dir = |s: usize| {
                    let t = TAU * (s % n) as f64 / n as f64;
                    (t.cos(), -t.sin())
                };
                for s in 0..n {
                    for i in 0..=rings {
                        for j in 0..=rings {
                            let id = layout.id(s, i, j);
                            let (a, b) = (dir(s), dir(s + 1));
                            let f = scale / rings as f64;
                            let x = (a.0 * i as f64 + b.0 * j as f64) * f;
                            let z = (a.1 * i as f64 + b.1 * j as f64) * f;
                            let p = mesh.positions()[id];
                            assert!((f64::from(p.x) - x).abs() < 1e-6, "{n} {rings} {s} {i} {j}");
                            assert!((f64::from(p.z) - z).abs() < 1e-6, "{n} {rings} {s} {i} {j}");
                            let site = layout.site(id);
                            assert_eq!(layout.id(site.sector, site.i, site.j), id);
                        }
                    }
                }
                // Every index has a site and back.
                for id in 0..layout.size() {
                    let site = layout.site(id);
                    assert_eq!(layout.id(site.sector, site.i, site.j), id);
                }
            }
        }
    }

    #[test]
    fn catmull_clark_subdominant_eigenvalue_is_the_closed_form() {
        let p = params(Scheme::CatmullClark, Preset::Exam);
        for n in 3..=12 {
            let a = analyse(n, &p).unwrap();
            let expected = catmull_clark_lambda(n);
            let (l1, l2) = (a.subdominant.lambda1, a.subdominant.lambda2);
            assert!(
                (l1.re - expected).abs() < 1e-9,
                "n={n}: {l1:?} vs {expected}"
            );
            assert!(
                (l2.re - expected).abs() < 1e-9,
                "n={n}: {l2:?} vs {expected}"
            );
            assert!(l1.im.abs() < 1e-9 && l2.im.abs() < 1e-9);
            assert_eq!(a.size, 6 * n + 1);
            // Catmull–Clark is C1 at every valence.
            assert!(a.c1, "n={n}: {}", a.verdict);
            assert!(a.verdict.starts_with("C1 conditions hold"));
            // The one-ring matrix of the literature has the same λ1.
            let small = local_matrix_with_rings(n, &p, 1).unwrap();
            let s = spectrum(&small).unwrap();
            assert!((s.lambda(1).re - expected).abs() < 1e-9);
            assert_eq!(small.size(), 2 * n + 1);
        }
    }

    #[test]
    fn valence_four_gives_one_half_double_under_every_preset() {
        for p in every_params() {
            let a = analyse(4, &p).unwrap();
            let (l1, l2, l3) = (
                a.subdominant.lambda1,
                a.subdominant.lambda2,
                a.subdominant.lambda3,
            );
            assert!((l1.re - 0.5).abs() < 1e-9, "{p:?}: {l1:?}");
            assert!((l2.re - 0.5).abs() < 1e-9, "{p:?}: {l2:?}");
            assert!(l1.im.abs() < 1e-9 && l2.im.abs() < 1e-9);
            assert!((l3.modulus - 0.25).abs() < 1e-9, "{p:?}: {l3:?}");
            assert!(a.c1, "{p:?}: {}", a.verdict);
            // The regular 4-point tensor product (see the test below).
            if p.scheme == Scheme::Interpolating {
                let g = &a.spectrum.groups;
                assert_eq!(g[0].multiplicity, 1);
                assert_eq!(g[1].multiplicity, 2);
                assert_eq!(g[1].frequencies, vec![1, 3]);
                // ¼ = 1·¼ = ½·½ = ¼·1, and the 1-D scheme's ¼ is double.
                assert_eq!(g[2].multiplicity, 5);
            }
        }
    }

    #[test]
    fn every_preset_has_eigenvalue_one_with_the_constant_eigenvector() {
        for p in every_params().into_iter().chain([params(
            Scheme::Interpolating,
            Preset::Kobbelt { omega: 0.3 },
        )]) {
            for n in MIN_VALENCE..=MAX_VALENCE {
                let m = local_matrix(n, &p).unwrap();
                assert!(m.row_sum_error() < 1e-12, "{p:?} n={n}");
                let ones = vec![1.0; m.size()];
                assert!(m.apply(&ones).iter().all(|x| (x - 1.0).abs() < 1e-12));
                let a = analyse_matrix(&m, &p).unwrap();
                let l0 = a.spectrum.lambda(0);
                assert!(
                    (l0.re - 1.0).abs() < 1e-9 && l0.im.abs() < 1e-9,
                    "{p:?} n={n}"
                );
                assert_eq!(l0.frequency, 0);
                assert!(
                    a.conditions.affine,
                    "{p:?} n={n}: {}",
                    a.explanations.affine
                );
            }
        }
    }

    #[test]
    fn weights_that_do_not_sum_to_one_are_not_affine() {
        let mut p = params(Scheme::Interpolating, Preset::Exam);
        p.rules.entries.get_mut(&5).unwrap().straight.q[2] += 0.1;
        assert_eq!(p.rules.id(), "custom");
        let a = analyse(5, &p).unwrap();
        assert!(!a.conditions.affine);
        assert!(a.row_sum_error > 1e-3);
        assert!(a.explanations.affine.contains("do not sum to 1"));
        assert!(!a.c1);
        assert!(a.verdict.starts_with("Not C1"), "{}", a.verdict);
        assert!(a.verdict.contains("affine invariance"), "{}", a.verdict);
        // Valences without the broken entry are untouched.
        assert!(analyse(6, &p).unwrap().conditions.affine);
    }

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
                    let expected = if col < size { m.weight(row, col) } else { 0.0 };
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
                                let here = m.weight(l.offset(s, a), l.offset(t, b));
                                let there = m.weight(l.offset(0, a), l.offset((t + n - s) % n, b));
                                assert!((here - there).abs() < 1e-14);
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn block_spectrum_is_the_spectrum_of_the_whole_matrix() {
        // Without the blocks: each value makes S − λI singular, and the
        // power sums Σλ^p equal trace(S^p) (which counts multiplicities,
        // Jordan blocks included).
        for p in every_params() {
            for n in [3, 4, 5, 8] {
                let m = local_matrix(n, &p).unwrap();
                let size = m.size();
                let dense = DMatrix::from_fn(size, size, |r, c| C64::new(m.weight(r, c), 0.0));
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
        let rule = super::super::FourPoint::new(w);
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
                assert!((s.lambda(1).z() - big.lambda(1).z()).norm() < 1e-9);
            }
        }
    }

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
            let sv = m.apply(v);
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
    fn a_map_that_wraps_twice_is_reported() {
        // A straight stencil that amplifies the second rotational mode
        // (weights 1/6 − ½cos(4πi/6), summing to 1): λ1 comes from mode 2,
        // real and double with a gap, but the map winds twice.
        let mut p = params(Scheme::Interpolating, Preset::Exam);
        let rule = p.rules.entries.get_mut(&6).unwrap();
        for (i, w) in rule.straight.q.iter_mut().enumerate() {
            *w = 1.0 / 6.0 - 0.5 * (2.0 * TAU * i as f64 / 6.0).cos();
        }
        let a = analyse(6, &p).unwrap();
        assert_eq!(a.subdominant.lambda1.frequency, 2);
        let c = a.conditions;
        assert!(
            c.affine && c.subdominant_real_double && c.dominant_gap,
            "{c:?}"
        );
        assert!(!c.characteristic_map_regular);
        assert_eq!(a.characteristic_map.check.winding, 2);
        assert!(
            a.explanations
                .characteristic_map_regular
                .contains("winds 2 times")
        );
        assert!(!a.c1);
        assert!(
            a.verdict
                .starts_with("Not C1 by Reif's criterion: it lacks a regular")
        );
    }

    #[test]
    fn the_map_check_finds_folds_and_crossings() {
        let a = analyse(5, &params(Scheme::CatmullClark, Preset::Exam)).unwrap();
        let map = &a.characteristic_map;
        assert!(map.check.holds());
        // Pull one corner of an outer quad back through the centre.
        let mut points = map.points.clone();
        let corner = map.quads[3][2];
        points[corner] = [-points[corner][0], -points[corner][1]];
        let check = check_map(&points, &map.quads, &map.outer_loop);
        assert!(!check.folded_quads.is_empty());
        assert!(!check.holds());
        // Mirror the whole picture: every quad turns the wrong way.
        let mirrored: Vec<[f64; 2]> = map.points.iter().map(|p| [p[0], -p[1]]).collect();
        let check = check_map(&mirrored, &map.quads, &map.outer_loop);
        assert_eq!(check.folded_quads.len(), map.quads.len());
        assert_eq!(check.winding, -1);
        // Everything on a line.
        let flat: Vec<[f64; 2]> = map.points.iter().map(|p| [p[0], 0.0]).collect();
        assert!(check_map(&flat, &map.quads, &map.outer_loop).degenerate);
    }

    #[test]
    fn sweeps_vary_the_chosen_parameter() {
        let exam = params(Scheme::Interpolating, Preset::Exam);
        // The regular scheme has λ1 = ½ whatever the tension.
        let s = sweep(4, &exam, SweepParameter::Tension, 0.0..=0.12, 7).unwrap();
        assert_eq!(s.len(), 7);
        assert!((s[6].value - 0.12).abs() < 1e-15);
        for x in &s {
            assert!((x.lambda1[0] - 0.5).abs() < 1e-9 && (x.lambda2[0] - 0.5).abs() < 1e-9);
        }
        // t = 1 is the exam preset itself.
        let s = sweep(6, &exam, SweepParameter::ExamFarWeight, 0.0..=1.0, 3).unwrap();
        let own = spectrum(&local_matrix(6, &exam).unwrap()).unwrap();
        assert!((s[2].lambda1[0] - own.lambda(1).re).abs() < 1e-12);
        assert!((s[2].lambda3_modulus - own.lambda(3).modulus).abs() < 1e-12);
        assert_eq!(SweepParameter::ExamFarWeight.current(&exam, 6), Some(1.0));
        // ω = 1 is the Kobbelt preset.
        let kobbelt = params(Scheme::Interpolating, Preset::Kobbelt { omega: 1.0 });
        let s = sweep(5, &exam, SweepParameter::KobbeltOmega, 0.5..=1.0, 2).unwrap();
        let own = spectrum(&local_matrix(5, &kobbelt).unwrap()).unwrap();
        assert!((s[1].lambda1[0] - own.lambda(1).re).abs() < 1e-12);
        assert!((s[0].lambda1[0] - s[1].lambda1[0]).abs() > 1e-6);
        // One custom weight: its current value reproduces the preset.
        let slot = SweepParameter::Weight {
            valence: 5,
            part: StencilPart::Straight,
            slot: WeightSlot::Q(2),
        };
        let now = slot.current(&exam, 5).unwrap();
        let s = sweep(5, &exam, slot, now..=now + 0.1, 2).unwrap();
        let own = spectrum(&local_matrix(5, &exam).unwrap()).unwrap();
        assert!((s[0].lambda1[0] - own.lambda(1).re).abs() < 1e-12);
        assert!((s[1].lambda1[0] - own.lambda(1).re).abs() > 1e-6);
        // Refused: no far neighbours at valence 3, out-of-range values, no samples.
        assert!(matches!(
            sweep(3, &exam, SweepParameter::ExamFarWeight, 0.0..=1.0, 3),
            Err(AnalysisError::Sweep(_))
        ));
        assert!(matches!(
            sweep(5, &exam, SweepParameter::Tension, 0.0..=0.5, 3),
            Err(AnalysisError::Params(_))
        ));
        assert!(sweep(5, &exam, SweepParameter::Tension, 0.0..=0.1, 0).is_err());
        assert!(sweep(5, &exam, SweepParameter::Tension, 0.0..=f64::NAN, 2).is_err());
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

    #[test]
    fn the_report_serialises() {
        let a = analyse(3, &Params::default()).unwrap();
        let json = serde_json::to_value(&a).unwrap();
        assert_eq!(json["valence"], 3);
        assert_eq!(json["scheme"], "interpolating");
        assert_eq!(json["rules"], "exam");
        assert_eq!(json["size"], 37);
        assert!(json["conditions"]["affine"].is_boolean());
        assert!(json["explanations"]["dominant_gap"].is_string());
    }
}
