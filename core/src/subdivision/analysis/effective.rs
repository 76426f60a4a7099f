//! The effective weights of the stencil editor's table: what each real
//! vertex around an extraordinary vertex finally gets in a new point, by
//! the same evaluation as the rows of the local subdivision matrix.

// Indexing review (the crate denies `clippy::indexing_slicing`): rows have
// one weight per vertex of the patch, and every index is a vertex of its
// layout (`Layout::id` of a site inside the patch's rings).
#![allow(clippy::indexing_slicing)]

use super::error::{AnalysisError, InternalError};
use super::layout::{Layout, Site, check_valence};
use crate::shapes;
use crate::subdivision::Params;
use crate::subdivision::symbolic::Evaluator;
use crate::subdivision::topology::PolyMesh;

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
    let mesh = shapes::extraordinary_patch(valence as u32, layout.rings as u32)
        .map_err(InternalError::Patch)?;
    let poly = PolyMesh::from_mesh(&mesh).map_err(InternalError::Topology)?;
    let eval = Evaluator::new(&poly, params);
    let id = |s: usize, i: usize, j: usize| layout.id(s, i, j);
    let mut edge = vec![0.0; layout.size()];
    eval.edge(&mut edge, 1.0, 0, id(0, 1, 0))
        .map_err(InternalError::Rules)?;
    let mut face = vec![0.0; layout.size()];
    eval.face(&mut face, 1.0, [0, id(0, 1, 0), id(0, 1, 1), id(0, 0, 1)])
        .map_err(InternalError::Rules)?;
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
