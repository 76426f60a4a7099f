//! The characteristic map: the neighbourhood laid out in the plane by the two
//! subdominant eigenvectors, and the numerical check that it is regular and
//! one-to-one.

// Indexing review (the crate denies `clippy::indexing_slicing`): quads and
// the outer loop hold vertex indices below `Layout::size()`, the length of
// `points`, by construction.
#![allow(clippy::indexing_slicing)]

use std::f64::consts::TAU;

use serde::Serialize;

use super::layout::Layout;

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
    /// [`LocalMatrix`](super::LocalMatrix)). `q_0` (the first vertex of sector 0) lies at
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
    /// The net of `layout` laid out by `x` and `y` (one value per vertex of
    /// the layout each), made round ([`normalise`]) when `round`, turned
    /// counter-clockwise, and checked; `scale` is `|λ1|`.
    pub(super) fn new(
        layout: Layout,
        x: &[f64],
        y: &[f64],
        round: bool,
        scale: f64,
    ) -> CharacteristicMap {
        debug_assert!(x.len() == layout.size() && y.len() == layout.size());
        let mut points: Vec<[f64; 2]> = x.iter().zip(y).map(|(&x, &y)| [x, y]).collect();
        if round {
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
        CharacteristicMap {
            points,
            quads,
            quad_sites,
            outer_loop,
            scale,
            check,
        }
    }

    /// The points `levels` steps finer (scaled by `scale^levels`).
    pub fn level(&self, levels: u32) -> Vec<[f64; 2]> {
        let f = self.scale.powi(levels as i32);
        self.points.iter().map(|p| [p[0] * f, p[1] * f]).collect()
    }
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
    let [cx, cy] = points[q0];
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

pub(super) fn check_map(points: &[[f64; 2]], quads: &[[usize; 4]], outer: &[usize]) -> MapCheck {
    let radius = points.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
    let eps = 1e-10 * radius * radius;
    let outer_points: Vec<[f64; 2]> = outer.iter().map(|&i| points[i]).collect();
    // `f64::max` passes over NaN, so a point that is not finite is looked for
    // on its own.
    let finite = points.iter().flatten().all(|c| c.is_finite());
    let degenerate = !finite
        || !radius.is_finite()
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
    // The angle is finite for finite points; otherwise the map is already
    // `degenerate`, which the verdict reports before the winding.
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

#[cfg(test)]
mod tests {
    #![allow(clippy::float_cmp)]

    use super::*;
    use crate::subdivision::Scheme;
    use crate::subdivision::analysis::analyse;
    use crate::subdivision::analysis::test_support::params;
    use crate::subdivision::rules::Preset;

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
}
