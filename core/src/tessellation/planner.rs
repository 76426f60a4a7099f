//! Choosing a method's parameter for a triangle budget, and comparing all
//! methods at one budget.

use serde::{Deserialize, Serialize};

use super::{
    MAX_TRIANGLES, Method, SphereSpec, TessError, check_radius, generate, metrics::Metrics,
    metrics::metrics,
};

/// How [`plan`] treats the budget.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Fit {
    /// The largest mesh with at most the budget's triangles (the default).
    #[default]
    Under,
    /// The mesh whose triangle count is closest to the budget, above or
    /// below (a tie goes to the one below). Never above [`MAX_TRIANGLES`].
    Nearest,
}

impl Fit {
    /// Both fits.
    pub const ALL: [Fit; 2] = [Fit::Under, Fit::Nearest];

    /// Command-line name: `"under"` or `"nearest"`.
    pub fn id(self) -> &'static str {
        match self {
            Fit::Under => "under",
            Fit::Nearest => "nearest",
        }
    }

    /// The fit with the command-line name `s`, or `None`.
    pub fn from_id(s: &str) -> Option<Fit> {
        Fit::ALL.into_iter().find(|f| f.id() == s)
    }
}

/// Which measure [`compare`] ranks by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Criterion {
    /// Smallest [`Metrics::max_deviation`].
    MaxDeviation,
    /// Smallest [`Metrics::mean_deviation`].
    MeanDeviation,
    /// Smallest [`Metrics::area_ratio`] (most even triangle sizes).
    AreaRatio,
    /// Largest [`Metrics::min_angle_deg`] (no slivers).
    MinAngle,
}

impl Criterion {
    /// Every criterion.
    pub const ALL: [Criterion; 4] = [
        Criterion::MaxDeviation,
        Criterion::MeanDeviation,
        Criterion::AreaRatio,
        Criterion::MinAngle,
    ];

    /// Command-line name: `"max-deviation"`, `"mean-deviation"`,
    /// `"area-ratio"` or `"min-angle"`.
    pub fn id(self) -> &'static str {
        match self {
            Criterion::MaxDeviation => "max-deviation",
            Criterion::MeanDeviation => "mean-deviation",
            Criterion::AreaRatio => "area-ratio",
            Criterion::MinAngle => "min-angle",
        }
    }

    /// The criterion with the command-line name `s`, or `None`.
    pub fn from_id(s: &str) -> Option<Criterion> {
        Criterion::ALL.into_iter().find(|c| c.id() == s)
    }

    /// The measure, oriented so that smaller is better.
    pub fn score(self, m: &Metrics) -> f64 {
        match self {
            Criterion::MaxDeviation => m.max_deviation,
            Criterion::MeanDeviation => m.mean_deviation,
            Criterion::AreaRatio => m.area_ratio,
            Criterion::MinAngle => -m.min_angle_deg,
        }
    }
}

/// The largest `x` with `x² ≤ n`.
fn isqrt(n: u64) -> u32 {
    // n ≤ MAX_TRIANGLES here, so the root fits easily.
    n.isqrt() as u32
}

/// The most rings (lines of latitude, both poles counted) a UV sphere of
/// `segments ≥ 1` lines of longitude has within `budget` triangles.
///
/// # Equation
///
/// `n = 2 + ⌊D/(2m)⌋`, so that `2m(n − 2) ≤ D`.
pub fn uv_rings(budget: u64, segments: u64) -> u64 {
    2 + budget / (2 * segments)
}

/// Chooses the parameter of `method` for a budget of `budget` triangles.
///
/// With [`Fit::Under`] the result has at most `budget` triangles:
///
/// * split: the largest level `n` with `N0·4^n ≤ D`;
/// * geodesic: the largest frequency `f` with `N0·f² ≤ D`;
/// * UV: `m = ⌊√D⌋` segments (at least 3) and `n = 2 + ⌊D/(2m)⌋` rings, so
///   `2m(n − 2) ≤ D` and `m ≈ 2n`;
/// * cubes: the largest `k` with `12k² ≤ D`.
///
/// With [`Fit::Nearest`] the next parameter up (level `n + 1`, `f + 1`,
/// `k + 1`, or for UV one more ring with the same `m`) is taken instead when
/// its count is strictly closer to `D` and at most [`MAX_TRIANGLES`].
///
/// Refuses a budget above [`MAX_TRIANGLES`] ([`TessError::BudgetTooLarge`])
/// and one below the method's smallest mesh, whatever the fit
/// ([`TessError::BudgetTooSmall`], whose message gives that minimum:
/// [`Method::min_triangles`]).
///
/// # Equation
///
/// `n = ⌊log₄(D/N0)⌋`, `f = ⌊√(D/N0)⌋`, `k = ⌊√(D/12)⌋`.
pub fn plan(method: Method, budget: u64, fit: Fit) -> Result<SphereSpec, TessError> {
    if budget > MAX_TRIANGLES {
        return Err(TessError::BudgetTooLarge {
            budget,
            maximum: MAX_TRIANGLES,
        });
    }
    let minimum = method.min_triangles();
    if budget < minimum {
        return Err(TessError::BudgetTooSmall {
            method,
            budget,
            minimum,
        });
    }
    let (under, above) = match method {
        Method::Split(base) => {
            let mut level = 0;
            while base.faces() << (2 * (level + 1)) <= budget {
                level += 1;
            }
            (
                SphereSpec::Split { base, level },
                SphereSpec::Split {
                    base,
                    level: level + 1,
                },
            )
        }
        Method::Geodesic(base) => {
            let frequency = isqrt(budget / base.faces());
            (
                SphereSpec::Geodesic { base, frequency },
                SphereSpec::Geodesic {
                    base,
                    frequency: frequency + 1,
                },
            )
        }
        Method::Uv => {
            let segments = isqrt(budget).max(3);
            let rings = uv_rings(budget, u64::from(segments)) as u32;
            (
                SphereSpec::Uv { rings, segments },
                SphereSpec::Uv {
                    rings: rings + 1,
                    segments,
                },
            )
        }
        Method::NormalizedCube | Method::SpherifiedCube => {
            let k = isqrt(budget / 12);
            let pick = |subdivisions| {
                if method == Method::NormalizedCube {
                    SphereSpec::NormalizedCube { subdivisions }
                } else {
                    SphereSpec::SpherifiedCube { subdivisions }
                }
            };
            (pick(k), pick(k + 1))
        }
    };
    let (low, high) = (under.triangle_count(), above.triangle_count());
    let take_above = fit == Fit::Nearest && high <= MAX_TRIANGLES && high - budget < budget - low;
    Ok(if take_above { above } else { under })
}

/// Share of the budget a spec uses: `triangles / budget` (infinite for a
/// budget of 0, NaN when both are 0).
pub fn budget_share(spec: &SphereSpec, budget: u64) -> f64 {
    spec.triangle_count() as f64 / budget as f64
}

/// Every method planned for one budget, with its measures.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// One row per method whose smallest mesh fits the budget, in the order
    /// of [`Method::ALL`].
    pub rows: Vec<(SphereSpec, Metrics)>,
    /// Index into `rows` of the best by the criterion; `None` when there are
    /// no rows.
    pub best: Option<usize>,
}

/// Two scores closer than this (relative) are a tie.
const TIE: f64 = 1e-9;

/// Plans every method for `budget` with `fit`, builds each mesh on a sphere
/// of `radius`, measures it, and picks the best by `criterion` (the
/// smallest [`Criterion::score`]; scores within one part in 10⁹ are a tie,
/// which goes to the mesh with fewer triangles, then to the earlier row; a
/// NaN score never wins).
///
/// Methods whose smallest mesh is over the budget are left out. Refuses a
/// budget above [`MAX_TRIANGLES`] and a radius outside
/// [`super::RADIUS_RANGE`].
pub fn compare(
    budget: u64,
    fit: Fit,
    criterion: Criterion,
    radius: f32,
) -> Result<Comparison, TessError> {
    let mut rows = Vec::new();
    for method in Method::ALL {
        rows.extend(comparison_row(method, budget, fit, radius)?);
    }
    Ok(comparison_of(rows, criterion))
}

/// One row of [`compare`]: `method` planned for `budget`, built and
/// measured; `None` when its smallest mesh is over the budget. (A caller
/// that must not do all of [`compare`] at once, such as the browser's
/// single thread, builds the rows one by one, then calls [`comparison_of`].)
pub fn comparison_row(
    method: Method,
    budget: u64,
    fit: Fit,
    radius: f32,
) -> Result<Option<(SphereSpec, Metrics)>, TessError> {
    check_radius(radius)?;
    let spec = match plan(method, budget, fit) {
        Ok(spec) => spec,
        Err(TessError::BudgetTooSmall { .. }) => return Ok(None),
        Err(e) => return Err(e),
    };
    let mesh = generate(&spec, radius)?;
    Ok(Some((spec, metrics(&mesh, radius))))
}

/// The [`Comparison`] of `rows` (made by [`comparison_row`] in the order of
/// [`Method::ALL`]), with the best by `criterion`.
pub fn comparison_of(rows: Vec<(SphereSpec, Metrics)>, criterion: Criterion) -> Comparison {
    let best = best_row(&rows, criterion);
    Comparison { rows, best }
}

/// The index of the best row (see [`compare`]).
pub(crate) fn best_row(rows: &[(SphereSpec, Metrics)], criterion: Criterion) -> Option<usize> {
    let mut best: Option<(usize, f64, u64)> = None;
    for (i, (spec, m)) in rows.iter().enumerate() {
        let score = criterion.score(m);
        if score.is_nan() {
            continue;
        }
        let triangles = spec.triangle_count();
        let better = match best {
            None => true,
            Some((_, s, t)) => {
                let tolerance = TIE * s.abs().max(score.abs());
                score < s - tolerance || (score <= s + tolerance && triangles < t)
            }
        };
        if better {
            best = Some((i, score, triangles));
        }
    }
    best.map(|(i, _, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_and_criterion_ids_round_trip() {
        for f in [Fit::Under, Fit::Nearest] {
            assert_eq!(Fit::from_id(f.id()), Some(f));
        }
        for c in Criterion::ALL {
            assert_eq!(Criterion::from_id(c.id()), Some(c));
        }
        assert_eq!(Fit::default(), Fit::Under);
        assert_eq!(Fit::from_id("over"), None);
    }
}
