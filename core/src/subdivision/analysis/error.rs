//! Why an analysis could not be made.

use super::layout::{MAX_VALENCE, MIN_VALENCE};
use crate::subdivision::{Scheme, SubdivisionError};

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
