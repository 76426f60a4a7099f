//! The weights of both schemes' rules, each written once.
//!
//! Every place that makes a new point uses these: the fast refinement
//! steps (`interpolating.rs`, `catmull_clark.rs`) take the numbers once per
//! step and run them over the whole mesh; the local subdivision matrix, the
//! effective-weights table and the stencil editor evaluate the same rules
//! symbolically ([`analysis`](super::analysis)). How the points that a rule
//! needs are found next to an extraordinary vertex — the virtual points —
//! is the [`RuleSet`](super::RuleSet)'s business (`rules.rs`).
//!
//! # The interpolating scheme
//!
//! * [`FourPoint`] — the 1-D 4-point rule, the exam's edge rule.
//! * [`FourPoint::face`] — its tensor product, the exam's face rule.
//! * [`FaceRule::FromEdgePoints`] — Kobbelt's face rule: the 4-point rule
//!   applied to the new edge points ([`FourPoint::face_from_edge_points`]).
//!
//! # Catmull–Clark
//!
//! * [`catmull_clark_edge`] and [`catmull_clark_vertex`]; the face point is
//!   the centroid of the face's corners.

use serde::{Deserialize, Serialize};

/// The 1-D interpolating 4-point rule with tension `w` — the exam's edge
/// rule.
///
/// # Equation
///
/// The new point between `P1` and `P2` of the polygon `P0, P1, P2, P3` is
///
/// ```text
/// P = (½ + w)(P1 + P2) − w(P0 + P3)
/// ```
///
/// so `w = 1/16` gives the weights `−1/16, 9/16, 9/16, −1/16`. (Kobbelt
/// writes the same rule with `ω = 16w`: `((8 + ω)/16)(P1 + P2) −
/// (ω/16)(P0 + P3)`.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FourPoint {
    /// Weight on each outer point `P0`, `P3`: `−w`.
    pub outer: f64,
    /// Weight on each inner point `P1`, `P2`: `½ + w`.
    pub inner: f64,
}

/// The weights of the tensor-product face point: `inner²` on the face's
/// four corners, `inner·outer` on the eight points straight on beyond them
/// along the face's edges, `outer²` on the four points diagonally beyond
/// them (`81/256`, `−9/256`, `1/256` for `w = 1/16`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TensorFace {
    /// Weight on each corner.
    pub corner: f64,
    /// Weight on each of the two points straight on beyond a corner.
    pub side: f64,
    /// Weight on the point diagonally beyond a corner.
    pub diagonal: f64,
}

impl FourPoint {
    /// The rule with tension `w`.
    pub fn new(tension: f64) -> FourPoint {
        FourPoint {
            outer: -tension,
            inner: 0.5 + tension,
        }
    }

    /// The weights on `P0, P1, P2, P3`.
    pub fn weights(self) -> [f64; 4] {
        [self.outer, self.inner, self.inner, self.outer]
    }

    /// The face point of a regular quad: the tensor product of the rule with
    /// itself over the face's 4×4 neighbourhood, `Σ w_i w_j P_ij`.
    pub fn face(self) -> TensorFace {
        TensorFace {
            corner: self.inner * self.inner,
            side: self.inner * self.outer,
            diagonal: self.outer * self.outer,
        }
    }

    /// Kobbelt's face point: the rule applied to the new edge points. The
    /// weights on `E_−1, E_0, E_1, E_2` of each of the face's two lines.
    ///
    /// # Equation
    ///
    /// For a face with corners `c0 c1 c2 c3`, `E_0` the edge point of
    /// `c0 c1`, `E_1` of the opposite edge `c3 c2`, `E_−1` and `E_2` of the
    /// edges beyond them (opposite `c0 c1` in the face across it, and
    /// opposite `c3 c2` in the face across that), the face point "along
    /// the rows" is
    ///
    /// ```text
    /// F_rows = (½ + w)(E_0 + E_1) − w(E_−1 + E_2)
    /// ```
    ///
    /// and `F_columns` the same through the other two edges. On a regular
    /// net both are the tensor product [`FourPoint::face`]. Next to an
    /// extraordinary vertex `p` of valence `n` they differ: with Kobbelt's
    /// virtual point, `F_rows − F_columns = w(w − (½ + w)c)(r_{k−2} −
    /// r_{k+2})` for face `k` of `p` (`c = ω/(4 + ω)`, the virtual point's
    /// weight on the `r`s; the two would agree only for `c = w/(½ + w) =
    /// ω/(8 + ω)`), so neither order can be taken without favouring one of
    /// the face's two directions.
    /// The face point is their mean,
    ///
    /// ```text
    /// F = ½ (F_rows + F_columns)
    /// ```
    ///
    /// which is the same under a mirror image of the mesh: each line's
    /// edge points get half the 4-point weights.
    pub fn face_from_edge_points(self) -> [f64; 4] {
        self.weights().map(|w| 0.5 * w)
    }
}

/// How an interpolating step makes its face points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaceRule {
    /// The tensor product over the face's 4×4 neighbourhood
    /// ([`FourPoint::face`]), with the points beyond an extraordinary
    /// vertex made by the rule set's straight and diagonal stencils (the
    /// exam's reading).
    #[default]
    TensorProduct,
    /// The 4-point rule applied to the new edge points
    /// ([`FourPoint::face_from_edge_points`]), as Kobbelt (1996) does; the
    /// diagonal stencils are not used.
    FromEdgePoints,
}

impl FaceRule {
    /// Both rules.
    pub const ALL: [FaceRule; 2] = [FaceRule::TensorProduct, FaceRule::FromEdgePoints];

    /// The id used on the command line and in files.
    pub fn id(self) -> &'static str {
        match self {
            FaceRule::TensorProduct => "tensor-product",
            FaceRule::FromEdgePoints => "from-edge-points",
        }
    }

    /// A name for people.
    pub fn title(self) -> &'static str {
        match self {
            FaceRule::TensorProduct => "Tensor product (diagonal stencil)",
            FaceRule::FromEdgePoints => "4-point rule on the edge points (Kobbelt)",
        }
    }

    /// Parses an id.
    pub fn from_id(id: &str) -> Option<FaceRule> {
        FaceRule::ALL.into_iter().find(|r| r.id() == id)
    }
}

/// Catmull–Clark's edge point of an interior edge `p q` with the face
/// points `F_1`, `F_2` of its two faces: weight `¼` on each of the four.
///
/// # Equation
///
/// ```text
/// E = (p + q + F_1 + F_2) / 4      (on a boundary: (p + q) / 2)
/// ```
pub const CATMULL_CLARK_EDGE: f64 = 0.25;

/// Catmull–Clark's vertex point of an interior vertex `S` of valence `n`:
/// `(weight on S, weight on each neighbour, weight on each adjacent face
/// point)`.
///
/// # Equation
///
/// ```text
/// S' = (Q + R + (n − 2) S) / n
/// ```
///
/// with `Q` the mean of the `n` adjacent face points and `R` the mean of
/// the `n` neighbours (the same as the usual `(Q + 2R' + (n − 3)S)/n` with
/// edge midpoints `R'`): `((n − 2)/n, 1/n², 1/n²)`. On a boundary with two
/// faces or more, `(p_− + 6p + p_+)/8` along the boundary; a corner (one
/// face) stays.
pub fn catmull_clark_vertex(n: usize) -> (f64, f64, f64) {
    let n = n as f64;
    ((n - 2.0) / n, 1.0 / (n * n), 1.0 / (n * n))
}

#[cfg(test)]
mod tests {
    // The weights are dyadic fractions, exact in f64.
    #![allow(clippy::float_cmp)]

    use super::*;

    #[test]
    fn the_exam_weights() {
        let rule = FourPoint::new(1.0 / 16.0);
        assert_eq!(
            rule.weights(),
            [-1.0 / 16.0, 9.0 / 16.0, 9.0 / 16.0, -1.0 / 16.0]
        );
        let face = rule.face();
        assert_eq!(face.corner, 81.0 / 256.0);
        assert_eq!(face.side, -9.0 / 256.0);
        assert_eq!(face.diagonal, 1.0 / 256.0);
        // 4 corners, 8 sides, 4 diagonals: the weights sum to 1.
        let sum = 4.0 * face.corner + 8.0 * face.side + 4.0 * face.diagonal;
        assert!((sum - 1.0).abs() < 1e-15, "{sum}");
    }

    #[test]
    fn edge_points_of_a_regular_grid_give_the_tensor_face() {
        // On the grid P_ij = f(i, j), rows then columns (or the mean of
        // both orders) is the tensor product.
        let rule = FourPoint::new(0.07);
        let f = |i: i32, j: i32| {
            let (i, j) = (f64::from(i), f64::from(j));
            (1.3 * i - 0.4 * j + 0.2 * i * j + 0.05 * i * i * j).sin()
        };
        let w = rule.weights();
        let lines = [-1, 0, 1, 2];
        // Edge points of the rows j (along i) and of the columns i (along j).
        let rows = lines.map(|j| (0..4).map(|i| w[i] * f(i as i32 - 1, j)).sum::<f64>());
        let columns = lines.map(|i| (0..4).map(|j| w[j] * f(i, j as i32 - 1)).sum::<f64>());
        let half = rule.face_from_edge_points();
        let from_edges: f64 = (0..4).map(|k| half[k] * (rows[k] + columns[k])).sum();
        let t = rule.face();
        let mut tensor = 0.0;
        for i in -1..=2 {
            for j in -1..=2 {
                let inner = |k: i32| (0..=1).contains(&k);
                let weight = match (inner(i), inner(j)) {
                    (true, true) => t.corner,
                    (false, false) => t.diagonal,
                    _ => t.side,
                };
                tensor += weight * f(i, j);
            }
        }
        assert!(
            (from_edges - tensor).abs() < 1e-14,
            "{from_edges} vs {tensor}"
        );
    }

    #[test]
    fn catmull_clark_vertex_weights_sum_to_one() {
        for n in 3..=12 {
            let (s, q, f) = catmull_clark_vertex(n);
            let sum = s + n as f64 * (q + f);
            assert!((sum - 1.0).abs() < 1e-14, "valence {n}: {sum}");
        }
        // Valence 4: 1/2 on S, 1/16 on each neighbour and face point.
        assert_eq!(catmull_clark_vertex(4), (0.5, 1.0 / 16.0, 1.0 / 16.0));
    }

    #[test]
    fn face_rule_ids_round_trip() {
        for rule in FaceRule::ALL {
            assert_eq!(FaceRule::from_id(rule.id()), Some(rule));
        }
        assert_eq!(FaceRule::from_id("diagonal"), None);
    }
}
