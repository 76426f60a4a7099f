//! The geometric evidence beside the spectrum's curvature verdict: the
//! Gaussian curvature of the net around the vertex, level by level.
//!
//! # What is measured
//!
//! The neighbourhood's net is laid out flat (point `(i, j)` of sector `s`
//! at `i·d_s + j·d_{s+1}`, `d_s` the unit vector at angle `2πs/n`, divided
//! by the number of rings) and lifted onto the elliptic quadric
//! [`height`], which has parts in every rotational mode. Each level applies
//! the local subdivision matrix `S` once, so level `m`'s net is `S^m` of
//! the start: the same neighbourhood, shrunk by about `λ` a level towards
//! the vertex.
//!
//! At each vertex of ring 1 of that net (the vertex's neighbours across
//! its edges and faces) the Gaussian curvature is estimated by the angle
//! defect over a quarter of the area of the quads around it,
//!
//! `K(v) = (2π − Σ θ_f(v)) / (¼ Σ A_f)`,
//!
//! with `θ_f(v)` the corner angle of quad `f` at `v` and `A_f` the quad's
//! area (half the length of the cross product of its diagonals). The level
//! reports the largest `|K|` over the ring and the range `[min K, max K]`.
//!
//! # What it shows
//!
//! The first-order part of the net shrinks by `λ` a level and its
//! second-order part by `μ`, so second derivatives in the characteristic
//! map's parameter scale by `μ/λ²` a level (see
//! [`curvature`](super::Curvature)): the ring's curvature grows when
//! `μ > λ²` (Catmull–Clark at valence 5), settles to a bounded value when
//! `μ = λ²` (the regular grid, Li–Ma–Bao) and fades when `μ < λ²`. The
//! net's own curvature is not the limit surface's (for Catmull–Clark the
//! net's points are not on the surface), but it scales the same way, which
//! is what the plot is for.

use std::f64::consts::TAU;

use glam::DVec3;
use serde::Serialize;

use super::{AnalysisError, CurvatureVerdict, LocalMatrix, local_matrix};
use crate::subdivision::Params;

/// Levels reported: 1 to this.
pub const LEVELS: u32 = 6;

/// A change of the ring's curvature ([`RingCurvature::size`]) of less than
/// this share a level
/// over the last three levels counts as settled. The smallest growth of an
/// unbounded case among the presets is Catmull–Clark's at valence 5,
/// `μ/λ² − 1 ≈ 12 %` a level; the slowest settling is Li–Ma–Bao's at
/// valence 5, 6 and 8, whose `¼` is defective (as the regular grid's is,
/// see [`curvature`](super::Curvature)) beside eigenvalues just under `¼`,
/// so its curvature still creeps by 1–1.5 % a level at level 6. At
/// valence 12 it is still falling from its start (5 % a level) at level 6.
pub const SETTLED: f64 = 0.02;

/// The height of the start net over the plane: an elliptic quadric with a
/// cross term, so that modes 0, 2 and `n − 2` all take part.
///
/// # Equation
///
/// `y = 0.3 x² + 0.2 z² + 0.1 x z`
pub fn height(x: f64, z: f64) -> f64 {
    0.3 * x * x + 0.2 * z * z
}

/// The Gaussian curvature of [`height`] at the origin, `y_xx · y_zz`.
pub const QUADRIC_CURVATURE: f64 = 0.24;

/// Levels the curvature-variation measure looks at: those of the plot.
pub const VARIATION_LEVELS: u32 = LEVELS;

/// How unevenly the net bends near the vertex: the sum over levels 1 to
/// `levels` of the ring's spread `max K − min K`, squared, each over the
/// quadric's own curvature [`QUADRIC_CURVATURE`] (zero for a net that
/// keeps the quadric's curvature even around the vertex at every level).
///
/// # Equation
///
/// `V = Σ_{m=1}^{levels} ((max_m K − min_m K) / 0.24)²`
pub fn variation(m: &LocalMatrix, levels: u32) -> Result<f64, AnalysisError> {
    Ok(by_level(m, levels)?
        .levels
        .iter()
        .map(|l| ((l.max - l.min) / QUADRIC_CURVATURE).powi(2))
        .sum())
}

/// The ring's Gaussian curvature at one level.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RingCurvature {
    /// The level, 1 to [`LEVELS`].
    pub level: u32,
    /// The largest `|K|` over ring 1.
    pub max_abs: f64,
    /// The smallest `K`.
    pub min: f64,
    /// The largest `K`.
    pub max: f64,
}

impl RingCurvature {
    /// What the trend follows: the larger of the largest `|K|` and the
    /// spread `max − min`. A saddle part growing through an elliptic one
    /// first cancels `|K|` (Kobbelt's rule at valence 5 takes the ring's
    /// `K` through zero at levels 4 to 6) while the spread grows.
    pub fn size(&self) -> f64 {
        self.max_abs.max(self.max - self.min)
    }
}

/// How the ring's curvature goes with the level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Trend {
    /// It grows by more than [`SETTLED`] a level.
    Grows,
    /// It changes by at most [`SETTLED`] a level.
    Settles,
    /// It falls by more than [`SETTLED`] a level.
    Fades,
}

impl Trend {
    /// Whether this trend is what `verdict` predicts: unbounded grows,
    /// bounded settles, zero does not grow (it may fade too slowly to see:
    /// Catmull–Clark at valence 3 has `μ/λ² = 0.991`).
    pub fn agrees_with(self, verdict: CurvatureVerdict) -> bool {
        match verdict {
            CurvatureVerdict::Unbounded => self == Trend::Grows,
            CurvatureVerdict::Bounded => self == Trend::Settles,
            CurvatureVerdict::Zero => self != Trend::Grows,
        }
    }

    /// The id used in JSON.
    pub fn id(self) -> &'static str {
        match self {
            Trend::Grows => "grows",
            Trend::Settles => "settles",
            Trend::Fades => "fades",
        }
    }
}

/// The ring's curvature at levels 1 to [`LEVELS`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CurvatureByLevel {
    /// One entry a level, in order.
    pub levels: Vec<RingCurvature>,
    /// How much the ring's curvature ([`RingCurvature::size`]) grows a
    /// level over the last three levels (the cube root of the last level's
    /// over the one three before).
    pub last_ratio: f64,
    /// What that ratio says.
    pub trend: Trend,
}

/// The ring's curvature level by level for the rules of `params` at
/// `valence` (4 is the regular grid).
pub fn curvature_by_level(
    valence: usize,
    params: &Params,
) -> Result<CurvatureByLevel, AnalysisError> {
    let m = local_matrix(valence, params)?;
    by_level(&m, LEVELS)
}

/// The ring's curvature at levels 1 to `levels` of `m`.
pub fn by_level(m: &LocalMatrix, levels: u32) -> Result<CurvatureByLevel, AnalysisError> {
    let ring = Ring::of(m);
    let mut net = start_net(m);
    let mut out = Vec::with_capacity(levels as usize);
    for level in 1..=levels {
        net = step(m, &net)?;
        out.push(ring.curvature(level, &net));
    }
    let ratio = match out.as_slice() {
        [.., before, _, _, last] if before.size() > 0.0 => (last.size() / before.size()).cbrt(),
        _ => 1.0,
    };
    let trend = if ratio > 1.0 + SETTLED {
        Trend::Grows
    } else if ratio < 1.0 - SETTLED {
        Trend::Fades
    } else {
        Trend::Settles
    };
    Ok(CurvatureByLevel {
        levels: out,
        last_ratio: ratio,
        trend,
    })
}

/// The start net: the flat layout lifted onto [`height`].
fn start_net(m: &LocalMatrix) -> Vec<DVec3> {
    let n = m.valence();
    let r = m.rings() as f64;
    let dir = |s: usize| {
        let theta = TAU * (s % n) as f64 / n as f64;
        (theta.cos(), theta.sin())
    };
    (0..m.size())
        .map(|index| {
            let site = m.site(index);
            let (a, b) = (dir(site.sector), dir(site.sector + 1));
            let x = (site.i as f64 * a.0 + site.j as f64 * b.0) / r;
            let z = (site.i as f64 * a.1 + site.j as f64 * b.1) / r;
            DVec3::new(x, height(x, z), z)
        })
        .collect()
}

/// `S` applied to each coordinate.
fn step(m: &LocalMatrix, net: &[DVec3]) -> Result<Vec<DVec3>, AnalysisError> {
    let coordinate = |f: fn(&DVec3) -> f64| m.apply(&net.iter().map(f).collect::<Vec<_>>());
    let (x, y, z) = (
        coordinate(|p| p.x)?,
        coordinate(|p| p.y)?,
        coordinate(|p| p.z)?,
    );
    Ok(x.into_iter()
        .zip(y)
        .zip(z)
        .map(|((x, y), z)| DVec3::new(x, y, z))
        .collect())
}

/// The vertices of ring 1 and, for each, the quads around it (as the
/// corner's index in the quad and the quad).
struct Ring {
    vertices: Vec<Vec<(usize, [usize; 4])>>,
}

impl Ring {
    fn of(m: &LocalMatrix) -> Ring {
        let quads = m.quads();
        let vertices = (0..m.size())
            .filter(|&v| m.site(v).ring() == 1)
            .map(|v| {
                quads
                    .iter()
                    .filter_map(|q| q.iter().position(|&c| c == v).map(|corner| (corner, *q)))
                    .collect()
            })
            .collect();
        Ring { vertices }
    }

    fn curvature(&self, level: u32, net: &[DVec3]) -> RingCurvature {
        let mut out = RingCurvature {
            level,
            max_abs: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        };
        for around in &self.vertices {
            let k = gaussian(around, net);
            out.max_abs = out.max_abs.max(k.abs());
            out.min = out.min.min(k);
            out.max = out.max.max(k);
        }
        out
    }
}

/// The angle-defect estimate at the vertex the quads `around` share.
fn gaussian(around: &[(usize, [usize; 4])], net: &[DVec3]) -> f64 {
    let mut angles = 0.0;
    let mut area = 0.0;
    for &(corner, q) in around {
        #[expect(
            clippy::expect_used,
            reason = "the quads are the layout's own, numbered within the net S maps onto itself"
        )]
        let at = |i: usize| {
            q.get((corner + i) % 4)
                .and_then(|&c| net.get(c))
                .copied()
                .expect("a quad's corner is a vertex of the net")
        };
        let (v, next, opposite, previous) = (at(0), at(1), at(2), at(3));
        angles += (next - v).angle_between(previous - v);
        area += 0.5 * (opposite - v).cross(previous - next).length();
    }
    (TAU - angles) / (0.25 * area)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdivision::Scheme;
    use crate::subdivision::analysis::test_support::params;
    use crate::subdivision::rules::Preset;

    fn levels(scheme: Scheme, preset: Preset, n: usize) -> CurvatureByLevel {
        curvature_by_level(n, &params(scheme, preset)).expect("the presets analyse at 3 to 16")
    }

    /// Catmull–Clark at valence 5: μ = 0.340107 > λ² = 0.302487, so the
    /// ring's curvature grows by about μ/λ² = 1.12 a level; the net's
    /// grows by 1.13 a level from level 3 to 6.
    #[test]
    fn catmull_clark_at_valence_5_grows() {
        let c = levels(Scheme::CatmullClark, Preset::Exam, 5);
        assert_eq!(c.trend, Trend::Grows);
        assert_eq!(c.levels.len(), LEVELS as usize);
        for pair in c.levels.windows(2).skip(1) {
            assert!(pair[1].max_abs > pair[0].max_abs, "{pair:?}");
        }
        assert!((1.10..1.16).contains(&c.last_ratio), "{}", c.last_ratio);
    }

    /// The regular grid reproduces the quadric (both schemes reproduce
    /// quadratics: the 4-point scheme cubics, the bicubic B-spline's limit
    /// quadratics), so the ring's curvature settles to the quadric's at
    /// the origin, `K = y_xx·y_zz = 0.6 · 0.4 = 0.24`.
    #[test]
    fn the_regular_grid_settles_to_the_quadrics_curvature() {
        for scheme in [Scheme::Interpolating, Scheme::CatmullClark] {
            let c = levels(scheme, Preset::Exam, 4);
            assert_eq!(c.trend, Trend::Settles, "{scheme:?}");
            let last = c.levels.last().expect("six levels");
            assert!((last.max_abs - 0.24).abs() < 1e-4, "{scheme:?} {last:?}");
            assert!((last.min - 0.24).abs() < 1e-4, "{scheme:?} {last:?}");
        }
    }

    /// Li–Ma–Bao: μ = ¼ = λ², and the plot settles at the valences of the
    /// preset's tests; at 12 it is still falling at level 6, never growing.
    #[test]
    fn li_ma_bao_settles() {
        for n in [3, 5, 6, 8] {
            let c = levels(Scheme::Interpolating, Preset::LiMaBao, n);
            assert_eq!(c.trend, Trend::Settles, "valence {n}: {c:?}");
        }
        let c = levels(Scheme::Interpolating, Preset::LiMaBao, 12);
        assert_eq!(c.trend, Trend::Fades, "{c:?}");
        assert!(c.last_ratio > 0.9, "{c:?}");
    }

    /// The trend agrees with the spectrum's verdict for every preset at
    /// 3, 5, 6 and 8.
    #[test]
    fn the_trend_agrees_with_the_verdict() {
        use super::super::analyse;
        for (scheme, preset) in [
            (Scheme::Interpolating, Preset::Exam),
            (Scheme::Interpolating, Preset::Kobbelt { omega: 1.0 }),
            (Scheme::Interpolating, Preset::LiMaBao),
            (Scheme::CatmullClark, Preset::Exam),
        ] {
            for n in [3, 5, 6, 8] {
                let p = params(scheme, preset);
                let verdict = analyse(n, &p).expect("presets analyse").curvature.verdict;
                let trend = curvature_by_level(n, &p).expect("presets analyse").trend;
                let agrees = match verdict {
                    CurvatureVerdict::Unbounded => trend == Trend::Grows,
                    CurvatureVerdict::Bounded => trend == Trend::Settles,
                    CurvatureVerdict::Zero => trend != Trend::Grows,
                };
                assert!(
                    agrees,
                    "{scheme:?} {preset:?} at {n}: {verdict:?} but {trend:?}"
                );
            }
        }
    }
}
