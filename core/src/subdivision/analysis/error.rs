//! Why an analysis could not be made.

use super::layout::{MAX_VALENCE, MIN_VALENCE, Site};
use super::sweep::SweepError;
use crate::mesh::MeshError;
use crate::subdivision::symbolic::PatchError;
use crate::subdivision::{Scheme, SubdivisionError, TopologyError};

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
        /// [`MAX_RINGS`](super::MAX_RINGS).
        max: usize,
    },
    /// Tension or rules refused.
    #[error(transparent)]
    Params(#[from] SubdivisionError),
    /// A sweep that cannot be made (range, sample count, parameter).
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A rotational block of `S` has an entry that is not finite.
    #[error("the eigenvalue computation did not converge: the block of mode {mode} is not finite")]
    NotFinite {
        /// The block's rotational mode.
        mode: usize,
    },
    /// The eigenvalue iteration did not converge (absurd weights).
    #[error(
        "the eigenvalue computation did not converge (the {size} × {size} block of mode {mode})"
    )]
    NoConvergence {
        /// The block's rotational mode.
        mode: usize,
        /// Its rows.
        size: usize,
    },
    /// Fewer independent null vectors of `B − λI` than asked for came out of
    /// the singular value decomposition of a rotational block `B`.
    #[error(
        "{found} of the {wanted} eigenvectors of mode {mode} for λ = {} were found",
        complex_text(.lambda)
    )]
    MissingEigenvector {
        /// The eigenvalue's rotational mode.
        mode: usize,
        /// The eigenvalue, `[re, im]`.
        lambda: [f64; 2],
        /// Eigenvectors asked for.
        wanted: usize,
        /// Eigenvectors found.
        found: usize,
    },
    /// A vector whose length is not the size of `S`.
    #[error("a vector of {found} values was given for a matrix of {expected} columns")]
    VectorLength {
        /// The size of `S`.
        expected: usize,
        /// The vector's length.
        found: usize,
    },
    /// The generated neighbourhood was not the grid expected (a bug).
    #[error("the neighbourhood is not the expected quad grid: {0}")]
    Internal(#[from] InternalError),
}

/// How the generated neighbourhood differed from the quad grid expected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum InternalError {
    /// The patch could not be generated.
    #[error(transparent)]
    Patch(MeshError),
    /// The patch is not a surface.
    #[error(transparent)]
    Topology(TopologyError),
    /// The patch has another number of vertices.
    #[error("{found} vertices, expected {expected}")]
    VertexCount {
        /// Vertices of the patch.
        found: usize,
        /// Vertices of the layout.
        expected: usize,
    },
    /// The shared evaluation of the rules failed on the patch.
    #[error(transparent)]
    Rules(PatchError),
    /// A row reads a vertex outside the neighbourhood's rings.
    #[error("row {row} reads {site:?}, outside the {rings} rings")]
    OutsideRings {
        /// The row.
        row: usize,
        /// The vertex read.
        site: Site,
        /// The neighbourhood's rings.
        rings: usize,
    },
}

/// `re ± im i`, as the messages write a complex number.
fn complex_text(z: &[f64; 2]) -> String {
    let [re, im] = *z;
    let sign = if im < 0.0 { '−' } else { '+' };
    format!("{re} {sign} {}i", im.abs())
}
