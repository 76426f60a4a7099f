//! Extraordinary-vertex rules as data.
//!
//! Near a vertex `p` of valence `v ≠ 4` the tensor-product 4-point stencils
//! need vertices that do not exist:
//!
//! * the vertex **straight on** beyond `p`, opposite the edge neighbour `q_0`
//!   (for the edge point of edge `p q_0`, and for the two `−9/256` terms of a
//!   face point at `p`), and
//! * the **diagonal** vertex beyond `p`, opposite the face `(p, q_0, r_0, q_1)`
//!   (the `1/256` term of that face's point).
//!
//! A [`RuleSet`] says how each is made from `p`'s ring as a [`Stencil`]:
//! weights on `p`, on its edge neighbours `q_0 … q_{v−1}` and on its
//! face-diagonal vertices `r_0 … r_{v−1}` (counter-clockwise; `r_i` is the
//! corner opposite `p` in the face between `q_i` and `q_{i+1}`), counted from
//! the edge (straight) or the face (diagonal) in question. Weights should sum
//! to 1 so the virtual point moves with the mesh (affine invariance).
//!
//! # Presets
//!
//! * **Exam** (the model answer's proposal): straight on — zero weight to the
//!   two neighbours next to `q_0` (`q_1`, `q_{v−1}`), the rest `q_2 … q_{v−2}`
//!   share it equally, `1/(v − 3)` each, so the edge point gives each of them
//!   `−1/(16(v − 3))`. Diagonal — the same idea one step round: the diagonals
//!   `r_2 … r_{v−2}` (all but the face's own and its two neighbours) share it
//!   equally. The formula breaks at valence 3 (`v − 3 = 0`); there the two
//!   other neighbours `q_1, q_2` share the straight-on point (½ each) and the
//!   two other diagonals `r_1, r_2` the diagonal one. Valence 5 keeps its own
//!   entry in the table, by default the formula's.
//! * **Kobbelt 1996**: his virtual point ([`kobbelt_virtual_point`]) with
//!   tension `ω` (`ω = 1` standard), which is the real opposite vertex `q_2`
//!   at `n = 4`; and his face points, the 4-point rule applied to the new
//!   edge points ([`FaceRule::FromEdgePoints`]), so the diagonal stencil is
//!   not used. In the paper `ω` is also the 4-point tension (`w = ω/16`);
//!   here the virtual point's `ω` and the tension `w` of the edge and face
//!   rules are two numbers, and they agree at the defaults (`ω = 1`,
//!   `w = 1/16`): any other pair is a hybrid ([`RuleSet::kobbelt_tension`]
//!   says which `w` the paper's scheme would use).
//! * **Li, Ma & Bao 2005** ("A new interpolatory subdivision for
//!   quadrilateral meshes", CGF 24(1)): each new point is the mean of
//!   estimates made from the old vertices around it, each vertex's estimate
//!   a quadratic fit over its own ring ([`li_ma_bao`]). Written in this
//!   module's terms it is a virtual point straight on and one diagonally
//!   beyond, both exact (the same surface as the paper's rules, not an
//!   approximation of it), with the tensor-product face rule.
//! * **Opposite only**: the single opposite neighbour `q_{v/2}` for even `v`,
//!   the two most opposite averaged for odd `v`; the diagonal likewise from
//!   the `r`s opposite the face.
//! * **Custom**: any weights typed into the table; valences without an entry
//!   use the base preset's formula.
//!
//! Valence 4 always uses the real vertices (the regular scheme). Interior
//! vertices of valence 2 (rare: a pillow of two quads) use the opposite
//! neighbour under every preset.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

pub use super::weights::FaceRule;

/// Valences with an explicit, editable entry in every preset's table.
pub const TABLE_VALENCES: [usize; 9] = [3, 5, 6, 7, 8, 9, 10, 11, 12];

/// Largest valence a rule file may give an entry for.
pub const MAX_RULE_VALENCE: usize = 64;

/// Largest magnitude a single weight in a rule file may have: room for
/// every preset (Li–Ma–Bao's diagonal stencil has a weight of −8.37 at
/// valence 16 and tends to −9), far below weights that only a broken file
/// would hold.
pub const MAX_WEIGHT: f64 = 16.0;

/// The range of Kobbelt's tension `ω` accepted.
pub const OMEGA_RANGE: (f64, f64) = (0.0, 8.0);

/// How one missing vertex is made from the ring of `p`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stencil {
    /// Weight on `p` itself.
    pub centre: f64,
    /// Weights on the edge neighbours `q_0 … q_{v−1}`.
    pub q: Vec<f64>,
    /// Weights on the face-diagonal vertices `r_0 … r_{v−1}`.
    pub r: Vec<f64>,
}

impl Stencil {
    /// All weights zero, for valence `v`.
    pub fn zero(v: usize) -> Stencil {
        Stencil {
            centre: 0.0,
            q: vec![0.0; v],
            r: vec![0.0; v],
        }
    }

    /// Sum of all weights (1 for an affine-invariant rule).
    pub fn sum(&self) -> f64 {
        self.centre + self.q.iter().sum::<f64>() + self.r.iter().sum::<f64>()
    }

    /// The valence this stencil is for.
    pub fn valence(&self) -> usize {
        self.q.len()
    }

    /// Scales every weight so they sum to 1 (unchanged when the sum is 0).
    #[must_use]
    pub fn normalized(&self) -> Stencil {
        let s = self.sum();
        if s.abs() < 1e-12 {
            return self.clone();
        }
        Stencil {
            centre: self.centre / s,
            q: self.q.iter().map(|w| w / s).collect(),
            r: self.r.iter().map(|w| w / s).collect(),
        }
    }

    /// The same stencil counted from neighbour `k` instead of 0: the weight
    /// on `q_{i+k}` is this stencil's weight on `q_i`.
    #[must_use]
    pub fn rotated(&self, k: usize) -> Stencil {
        let turn = |w: &[f64]| {
            let mut w = w.to_vec();
            if !w.is_empty() {
                let k = k % w.len();
                w.rotate_right(k);
            }
            w
        };
        Stencil {
            centre: self.centre,
            q: turn(&self.q),
            r: turn(&self.r),
        }
    }

    fn plus(&self, other: &Stencil, scale: f64) -> Stencil {
        Stencil {
            centre: self.centre + scale * other.centre,
            q: self
                .q
                .iter()
                .zip(&other.q)
                .map(|(a, b)| a + scale * b)
                .collect(),
            r: self
                .r
                .iter()
                .zip(&other.r)
                .map(|(a, b)| a + scale * b)
                .collect(),
        }
    }

    fn check(&self, v: usize, what: &str) -> Result<(), RulesError> {
        if self.q.len() != v || self.r.len() != v {
            return Err(RulesError::WrongLength {
                valence: v,
                what: what.to_owned(),
                q: self.q.len(),
                r: self.r.len(),
            });
        }
        let all = std::iter::once(self.centre).chain(self.q.iter().copied());
        for w in all.chain(self.r.iter().copied()) {
            if !w.is_finite() || w.abs() > MAX_WEIGHT {
                return Err(RulesError::WeightOutOfRange {
                    valence: v,
                    what: what.to_owned(),
                    weight: w,
                });
            }
        }
        Ok(())
    }
}

/// The two stencils used at a vertex of one valence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValenceRule {
    /// The vertex straight on beyond `p`, opposite `q_0`.
    pub straight: Stencil,
    /// The vertex diagonally beyond `p`, opposite the face `(p, q_0, r_0, q_1)`.
    pub diagonal: Stencil,
}

/// Catmull–Clark's vertex rule at one valence `n`:
/// `S' = centre·S + neighbour·Σ q_i + face·Σ F_i` (`F_i` the new face points
/// around `S`). Standard: `((n − 2)/n, 1/n², 1/n²)`
/// ([`catmull_clark_vertex`](super::weights::catmull_clark_vertex)); the
/// tuner may change it, keeping `centre + n·neighbour + n·face = 1`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VertexRule {
    /// Weight on the vertex itself.
    pub centre: f64,
    /// Weight on each edge neighbour.
    pub neighbour: f64,
    /// Weight on each adjacent face point.
    pub face: f64,
}

impl VertexRule {
    /// Catmull–Clark's own rule at valence `n`.
    pub fn standard(n: usize) -> VertexRule {
        let (centre, neighbour, face) = super::weights::catmull_clark_vertex(n);
        VertexRule {
            centre,
            neighbour,
            face,
        }
    }

    /// `centre + n·neighbour + n·face` (1 for an affine rule).
    pub fn sum(&self, n: usize) -> f64 {
        self.centre + n as f64 * (self.neighbour + self.face)
    }
}

/// A built-in family of rules, defined for every valence by a formula.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "preset", rename_all = "kebab-case")]
pub enum Preset {
    /// The exam answer's proposal.
    Exam,
    /// Kobbelt's virtual point with tension `omega`.
    Kobbelt {
        /// Kobbelt's tension ω (1 standard).
        omega: f64,
    },
    /// The opposite neighbour(s) only.
    Opposite,
    /// Li, Ma & Bao's (2005) rules.
    LiMaBao,
}

impl Preset {
    /// Every preset, in the order the app offers them (Kobbelt's at ω = 1).
    pub const ALL: [Preset; 4] = [
        Preset::Exam,
        Preset::Kobbelt { omega: 1.0 },
        Preset::Opposite,
        Preset::LiMaBao,
    ];

    /// The id used on the command line and in files.
    pub fn id(self) -> &'static str {
        match self {
            Preset::Exam => "exam",
            Preset::Kobbelt { .. } => "kobbelt",
            Preset::Opposite => "opposite",
            Preset::LiMaBao => "li-ma-bao",
        }
    }

    /// A name for people.
    pub fn title(self) -> &'static str {
        match self {
            Preset::Exam => "Exam proposal",
            Preset::Kobbelt { .. } => "Kobbelt 1996",
            Preset::Opposite => "Opposite only",
            Preset::LiMaBao => "Li–Ma–Bao 2005",
        }
    }

    /// Parses `exam`, `kobbelt` (ω = 1), `opposite` or `li-ma-bao`.
    pub fn from_id(id: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.id() == id)
    }

    /// The ids [`Preset::from_id`] reads, for messages: `exam, kobbelt, …`.
    pub fn ids() -> String {
        let ids: Vec<&str> = Preset::ALL.iter().map(|p| p.id()).collect();
        ids.join(", ")
    }

    /// How the preset makes face points: the exam's and the opposite rule
    /// by the tensor product, Kobbelt's from the edge points.
    pub fn face_rule(self) -> FaceRule {
        match self {
            Preset::Exam | Preset::Opposite | Preset::LiMaBao => FaceRule::TensorProduct,
            Preset::Kobbelt { .. } => FaceRule::FromEdgePoints,
        }
    }

    /// The preset's rule for valence `v ≥ 2` (`v = 4` gives the real
    /// opposite vertices, as the regular scheme uses).
    pub fn rule(self, v: usize) -> ValenceRule {
        let v = v.max(2);
        if v == 2 {
            return opposite(v);
        }
        match self {
            Preset::Exam => exam_rule(v, 1.0),
            Preset::Kobbelt { omega } => kobbelt(v, omega),
            Preset::Opposite => opposite(v),
            Preset::LiMaBao => li_ma_bao(v),
        }
    }
}

/// Weights `0 … v − 1`, each `weight(i)`.
fn weights(v: usize, weight: impl Fn(usize) -> f64) -> Vec<f64> {
    (0..v).map(weight).collect()
}

/// The rule whose straight stencil gives `q_i` the weight `share(i)` and
/// whose diagonal stencil gives `r_i` the same, counted from the face.
pub(crate) fn by_share(v: usize, share: impl Fn(usize) -> f64 + Copy) -> ValenceRule {
    ValenceRule {
        straight: Stencil {
            centre: 0.0,
            q: weights(v, share),
            r: vec![0.0; v],
        },
        diagonal: Stencil {
            centre: 0.0,
            q: vec![0.0; v],
            r: weights(v, share),
        },
    }
}

/// The exam answer's proposal for the vertex straight on beyond `p`
/// (opposite `q_0`) and diagonally beyond it (opposite the face
/// `(p, q_0, r_0, q_1)`), at valence `v ≥ 3`, with the far neighbours'
/// share `t` (`t = 1` is the exam's answer; the stencil analysis sweeps it).
///
/// # Equation
///
/// The two neighbours next to `q_0` get `(1 − t)/2` each (zero in the
/// exam's answer), the rest share `t` equally:
///
/// ```text
/// s = ((1 − t)/2)(q_1 + q_{v−1}) + (t/(v − 3))(q_2 + q_3 + … + q_{v−2})   (v ≥ 5)
/// d = ((1 − t)/2)(r_1 + r_{v−1}) + (t/(v − 3))(r_2 + r_3 + … + r_{v−2})
/// ```
///
/// so at `t = 1` the edge point gives each far neighbour `−1/(16(v − 3))`
/// where the regular rule gives the opposite vertex `−1/16`. At valence 3
/// (`v − 3 = 0`, no far neighbours) the two other neighbours share it,
/// whatever `t`: `s = (q_1 + q_2)/2`, `d = (r_1 + r_2)/2`.
pub fn exam_rule(v: usize, t: f64) -> ValenceRule {
    let share = |i: usize| {
        if v == 3 {
            if i == 1 || i == 2 { 0.5 } else { 0.0 }
        } else if (2..=v - 2).contains(&i) {
            t / (v - 3) as f64
        } else if i == 1 || i == v - 1 {
            (1.0 - t) / 2.0
        } else {
            0.0
        }
    };
    by_share(v, share)
}

/// The opposite neighbour(s) only, at valence `v ≥ 2`.
///
/// # Equation
///
/// ```text
/// s = q_{v/2},                      d = r_{v/2}                      (v even)
/// s = (q_{(v−1)/2} + q_{(v+1)/2})/2, d = (r_{(v−1)/2} + r_{(v+1)/2})/2 (v odd)
/// ```
///
/// (the face's bisector runs through `r_0`, so the `r`s opposite it are
/// numbered as the `q`s opposite `q_0`).
fn opposite(v: usize) -> ValenceRule {
    let share = |i: usize| {
        if v.is_multiple_of(2) {
            if i == v / 2 { 1.0 } else { 0.0 }
        } else if i == (v - 1) / 2 || i == v.div_ceil(2) {
            0.5
        } else {
            0.0
        }
    };
    by_share(v, share)
}

/// Kobbelt's (1996) virtual point: the vertex straight on beyond `p`
/// (opposite `q_0`) at valence `n ≥ 3`, with tension `ω` (1 standard).
///
/// # Equation
///
/// ```text
/// v = (4/n) Σ q_i − (q_{−1} + q_0 + q_1)
///     + (ω/(4 + ω)) (r_{−2} + r_{−1} + r_0 + r_1) − (4ω/((4 + ω) n)) Σ r_i
/// ```
///
/// (indices modulo `n`; at `n = 3` the index `−2` is `1`, so `r_1` has the
/// term twice). At `n = 4` it is the real opposite vertex `q_2`. The
/// weights sum to 1.
pub fn kobbelt_virtual_point(n: usize, omega: f64) -> Stencil {
    let nf = n as f64;
    let c = omega / (4.0 + omega);
    // How many of `offsets` (taken modulo n) land on i.
    let hits = |offsets: &[isize], i: usize| {
        offsets
            .iter()
            .filter(|&&o| o.rem_euclid(n as isize) as usize == i)
            .count() as f64
    };
    Stencil {
        centre: 0.0,
        q: weights(n, |i| 4.0 / nf - hits(&[-1, 0, 1], i)),
        r: weights(n, |i| -4.0 * c / nf + c * hits(&[-2, -1, 0, 1], i)),
    }
}

/// Kobbelt's rule at valence `v`: his virtual point straight on, and for
/// the tensor-product face rule (which Kobbelt does not use: his face
/// points come from the edge points, [`FaceRule::FromEdgePoints`]) the
/// parallelogram of the two virtual points next to the face,
/// `s(q_0) + s(q_1) − p`, which is exact on a flat regular grid.
fn kobbelt(v: usize, omega: f64) -> ValenceRule {
    let straight = kobbelt_virtual_point(v, omega);
    let mut diagonal = straight.plus(&straight.rotated(1), 1.0);
    diagonal.centre -= 1.0;
    ValenceRule { straight, diagonal }
}

/// Li, Ma & Bao's (2005) rules at valence `n ≥ 3`, as the two virtual
/// points of this module.
///
/// # Equation
///
/// The paper reads the regular 4-point rule as the mean of two quadratic
/// estimates, one from each end, with `α = (−1/8, 6/8, 3/8)`:
///
/// ```text
/// ½(α0 P_{−1} + α1 P_0 + α2 P_1) + ½(α2 P_0 + α1 P_1 + α0 P_2)
/// ```
///
/// and a face point as the
/// mean of four such tensor-product estimates, one from each corner. At a
/// vertex `p` of valence `n` (`θ = 2π/n`) the estimates from `p` are
///
/// ```text
/// edge p q_0:             E = ¾ p + ¼ q_0 + (1/2n) Σ_j cos(jθ) q_j
/// face (p, q_0, r_0, q_1): F = α1² p + Σ_j β_j q_j + Σ_j γ_j r_j   (mirrored about the face)
///   β_j (before the mirror) = (2/n) α1 ((1 + cos jθ + sin jθ) α2 + (1 − cos jθ − sin jθ) α0)
///   γ_0 = α2² − 2(1 − 4/n) α0 α2 + (1 − 4/n) α0²,  γ_j = (4/n) α0 (α2 + (α2 − α0) cos jθ)  (j ≥ 1)
/// ```
///
/// The edge point `b(p + q_0) + a(s + …)` takes the estimate from `p` exactly
/// when the point straight on is
///
/// ```text
/// s = q_0 − (4/n) Σ_j cos(jθ) q_j
/// ```
///
/// and the tensor-product face point takes the estimate from `p` (with the
/// regular corners' estimates from their own rings) when the diagonal point is
///
/// ```text
/// d = 64 F + 9 (s_0 + s_1) − 36 p − 18 (q_0 + q_1) − 9 r_0 − 3 (q_2 + q_{n−1}) + 3 (r_1 + r_{n−1})
/// ```
///
/// (`s_0`, `s_1` the straight points counted from `q_0` and `q_1`): the
/// difference between the two face rules is then the same at `p` as at a
/// regular vertex, where it is zero. Both sums are 1; at `n = 4` they are
/// the real `q_2` and `r_2`.
pub fn li_ma_bao(n: usize) -> ValenceRule {
    use std::f64::consts::TAU;
    let nf = n as f64;
    let (a0, a1, a2) = (-1.0 / 8.0, 6.0 / 8.0, 3.0 / 8.0);
    let angle = |j: usize| TAU * j as f64 / nf;
    let hits = |at: &[usize], i: usize| at.iter().filter(|&&a| a % n == i).count() as f64;
    let straight = Stencil {
        centre: 0.0,
        q: weights(n, |j| {
            let own = if j == 0 { 1.0 } else { 0.0 };
            own - 4.0 / nf * angle(j).cos()
        }),
        r: vec![0.0; n],
    };
    // The face estimate from p before the mirror: on q_j and on r_j.
    let beta = |j: usize| {
        let (c, s) = (angle(j).cos(), angle(j).sin());
        2.0 / nf * a1 * ((1.0 + c + s) * a2 + (1.0 - c - s) * a0)
    };
    let gamma = |j: usize| {
        if j == 0 {
            a2 * a2 - 2.0 * (1.0 - 4.0 / nf) * a0 * a2 + (1.0 - 4.0 / nf) * a0 * a0
        } else {
            4.0 / nf * a0 * (a2 + (a2 - a0) * angle(j).cos())
        }
    };
    // The mirror about the face's bisector takes q_j to q_{1−j} and r_j to r_{−j}.
    let face = Stencil {
        centre: a1 * a1,
        q: weights(n, |j| 0.5 * (beta(j) + beta((n + 1 - j) % n))),
        r: weights(n, |j| 0.5 * (gamma(j) + gamma((n - j) % n))),
    };
    let mut diagonal = Stencil::zero(n)
        .plus(&face, 64.0)
        .plus(&straight, 9.0)
        .plus(&straight.rotated(1), 9.0);
    diagonal.centre -= 36.0;
    // q_2 and q_{n−1} are one vertex at n = 3: its weights add.
    let near_q = |i: usize| -18.0 * hits(&[0, 1], i) - 3.0 * hits(&[2, n - 1], i);
    let near_r = |i: usize| -9.0 * hits(&[0], i) + 3.0 * hits(&[1, n - 1], i);
    for (i, w) in diagonal.q.iter_mut().enumerate() {
        *w += near_q(i);
    }
    for (i, w) in diagonal.r.iter_mut().enumerate() {
        *w += near_r(i);
    }
    ValenceRule { straight, diagonal }
}

/// Why a rule set was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RulesError {
    /// Not JSON, or not the expected shape.
    #[error("it is not a gfxlab rule-set file: {0}")]
    Parse(String),
    /// A file from a newer gfxlab, or not a rule set.
    #[error(
        "it is a {format:?} file of version {version}; this gfxlab reads \"gfxlab-rules\" version 1"
    )]
    Version {
        /// The `format` field found.
        format: String,
        /// The `version` field found.
        version: u32,
    },
    /// An entry for a valence that has no extraordinary rule.
    #[error(
        "it has an entry for valence {0}; entries are for valences 3 and 5 to {MAX_RULE_VALENCE}"
    )]
    BadValence(usize),
    /// A stencil's lists do not have one weight per ring vertex.
    #[error(
        "the {what} stencil for valence {valence} has {q} neighbour and {r} diagonal weights; \
         it needs {valence} of each"
    )]
    WrongLength {
        /// Valence of the entry.
        valence: usize,
        /// "straight" or "diagonal".
        what: String,
        /// Neighbour weights found.
        q: usize,
        /// Diagonal weights found.
        r: usize,
    },
    /// A weight that is not a number or absurdly large.
    #[error(
        "the {what} stencil for valence {valence} has the weight {weight}, outside \
         −{MAX_WEIGHT} … {MAX_WEIGHT}"
    )]
    WeightOutOfRange {
        /// Valence of the entry.
        valence: usize,
        /// "straight" or "diagonal".
        what: String,
        /// The weight.
        weight: f64,
    },
    /// Kobbelt's ω outside its range.
    #[error("Kobbelt's tension ω = {0} is outside {lo} … {hi}", lo = OMEGA_RANGE.0, hi = OMEGA_RANGE.1)]
    Omega(f64),
}

/// Largest rule-set file read: 1 MiB (a full table is a few kilobytes).
pub const MAX_RULE_FILE_BYTES: u64 = 1 << 20;

/// Why a rule-set file could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RuleFileError {
    /// The file could not be read.
    #[error("{0}")]
    Io(String),
    /// Larger than [`MAX_RULE_FILE_BYTES`].
    #[error("it is {0} bytes, too large for a rule set (at most 1 MiB)")]
    TooLarge(u64),
    /// Not UTF-8 text.
    #[error("it is not a gfxlab rule-set file: it is not text")]
    NotText,
    /// Read, but refused.
    #[error(transparent)]
    Rules(#[from] RulesError),
}

/// A complete set of extraordinary-vertex rules: a base preset (the formula
/// for any valence) and a table of explicit entries, editable, for the
/// valences in [`TABLE_VALENCES`] (and any other a file gives).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RuleFile", into = "RuleFile")]
pub struct RuleSet {
    /// The formula for valences without an entry, and the starting point of
    /// the table.
    pub base: Preset,
    /// How face points are made ([`Preset::face_rule`] for a preset's
    /// table; with [`FaceRule::FromEdgePoints`] the diagonal stencils are
    /// not used).
    pub faces: FaceRule,
    /// Explicit rules by valence.
    pub entries: BTreeMap<usize, ValenceRule>,
    /// Catmull–Clark vertex rules other than the standard one, by valence
    /// (a tuned rule; empty otherwise).
    pub vertex_rules: BTreeMap<usize, VertexRule>,
}

impl Default for RuleSet {
    fn default() -> Self {
        RuleSet::preset(Preset::Exam)
    }
}

/// The file layout (JSON), versioned. Saved app state uses it too.
#[derive(Clone, Serialize, Deserialize)]
struct RuleFile {
    format: String,
    version: u32,
    /// Human note: which preset the table started from, or "custom".
    name: String,
    base: Preset,
    /// Missing in files written before face rules were a choice: the base
    /// preset's own rule.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    faces: Option<FaceRule>,
    valences: BTreeMap<String, ValenceRule>,
    /// Catmull–Clark vertex rules by valence; missing when there are none.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    catmull_clark_vertex: BTreeMap<String, VertexRule>,
}

const FORMAT: &str = "gfxlab-rules";

impl From<RuleSet> for RuleFile {
    fn from(set: RuleSet) -> RuleFile {
        RuleFile {
            format: FORMAT.into(),
            version: 1,
            name: set.id().into(),
            base: set.base,
            faces: Some(set.faces),
            valences: set
                .entries
                .into_iter()
                .map(|(v, r)| (v.to_string(), r))
                .collect(),
            catmull_clark_vertex: set
                .vertex_rules
                .into_iter()
                .map(|(v, r)| (v.to_string(), r))
                .collect(),
        }
    }
}

impl TryFrom<RuleFile> for RuleSet {
    type Error = RulesError;

    fn try_from(file: RuleFile) -> Result<RuleSet, RulesError> {
        if file.format != FORMAT || file.version != 1 {
            return Err(RulesError::Version {
                format: file.format,
                version: file.version,
            });
        }
        let valence = |key: &str| -> Result<usize, RulesError> {
            key.parse().map_err(|_| {
                RulesError::Parse(format!("{key:?} is not a valence (a whole number)"))
            })
        };
        let mut entries = BTreeMap::new();
        for (key, rule) in file.valences {
            entries.insert(valence(&key)?, rule);
        }
        let mut vertex_rules = BTreeMap::new();
        for (key, rule) in file.catmull_clark_vertex {
            vertex_rules.insert(valence(&key)?, rule);
        }
        let set = RuleSet {
            base: file.base,
            faces: file.faces.unwrap_or(file.base.face_rule()),
            entries,
            vertex_rules,
        };
        set.validate()?;
        Ok(set)
    }
}

impl RuleSet {
    /// The preset's table for [`TABLE_VALENCES`].
    pub fn preset(base: Preset) -> RuleSet {
        RuleSet {
            base,
            faces: base.face_rule(),
            entries: TABLE_VALENCES.iter().map(|&v| (v, base.rule(v))).collect(),
            vertex_rules: BTreeMap::new(),
        }
    }

    /// Catmull–Clark's vertex rule at valence `v`: the table's, else the
    /// standard one.
    pub fn catmull_clark_vertex(&self, v: usize) -> VertexRule {
        self.vertex_rules
            .get(&v)
            .copied()
            .unwrap_or_else(|| VertexRule::standard(v))
    }

    /// The rule used at valence `v`.
    pub fn rule(&self, v: usize) -> ValenceRule {
        self.entries
            .get(&v)
            .cloned()
            .unwrap_or_else(|| self.base.rule(v))
    }

    /// True when `self` and `other` make the same new points around a vertex
    /// of valence `v`: the same stencils there and the same face rule. (The
    /// exam's proposal and opposite-only do at valences 3 and 5, so comparing
    /// them there shows no difference.)
    pub fn same_stencils_at(&self, other: &RuleSet, v: usize) -> bool {
        self.faces == other.faces && self.rule(v) == other.rule(v)
    }

    /// True when the table and the face rule are exactly the base preset's.
    pub fn is_preset(&self) -> bool {
        self.vertex_rules.is_empty()
            && self.faces == self.base.face_rule()
            && self.entries.iter().all(|(&v, r)| *r == self.base.rule(v))
    }

    /// `exam`, `kobbelt`, `opposite`, or `custom` once any entry was edited.
    pub fn id(&self) -> &'static str {
        if self.is_preset() {
            self.base.id()
        } else {
            "custom"
        }
    }

    /// Largest distance of any stencil's sum from 1, with its valence.
    pub fn worst_sum(&self) -> Option<(usize, f64)> {
        self.entries
            .iter()
            .flat_map(|(&v, r)| [(v, r.straight.sum()), (v, r.diagonal.sum())])
            .max_by(|a, b| (a.1 - 1.0).abs().total_cmp(&(b.1 - 1.0).abs()))
    }

    /// For a Kobbelt base, the tension `w = ω/16` at which the 4-point
    /// rule is the paper's (Kobbelt writes the rule with `ω` as its
    /// tension); `None` for the other presets.
    pub fn kobbelt_tension(&self) -> Option<f64> {
        match self.base {
            Preset::Kobbelt { omega } => Some(omega / 16.0),
            Preset::Exam | Preset::Opposite | Preset::LiMaBao => None,
        }
    }

    /// Checks every entry and the preset's parameter.
    pub fn validate(&self) -> Result<(), RulesError> {
        if let Preset::Kobbelt { omega } = self.base
            && !(omega.is_finite() && (OMEGA_RANGE.0..=OMEGA_RANGE.1).contains(&omega))
        {
            return Err(RulesError::Omega(omega));
        }
        for (&v, rule) in &self.entries {
            if v < 3 || v == 4 || v > MAX_RULE_VALENCE {
                return Err(RulesError::BadValence(v));
            }
            rule.straight.check(v, "straight")?;
            rule.diagonal.check(v, "diagonal")?;
        }
        for (&v, rule) in &self.vertex_rules {
            if v < 3 || v == 4 || v > MAX_RULE_VALENCE {
                return Err(RulesError::BadValence(v));
            }
            for w in [rule.centre, rule.neighbour, rule.face] {
                if !w.is_finite() || w.abs() > MAX_WEIGHT {
                    return Err(RulesError::WeightOutOfRange {
                        valence: v,
                        what: "Catmull–Clark vertex".to_owned(),
                        weight: w,
                    });
                }
            }
        }
        Ok(())
    }

    /// The human-readable file (JSON).
    #[allow(
        clippy::expect_used,
        reason = "the file is strings, numbers and maps with string keys, \
                  which serde_json always writes (non-finite numbers as null)"
    )]
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&RuleFile::from(self.clone()))
            .expect("a rule file always serialises")
    }

    /// Reads a rule-set file's bytes (at most [`MAX_RULE_FILE_BYTES`]),
    /// refusing anything corrupt or out of range.
    pub fn from_bytes(bytes: &[u8]) -> Result<RuleSet, RuleFileError> {
        if bytes.len() as u64 > MAX_RULE_FILE_BYTES {
            return Err(RuleFileError::TooLarge(bytes.len() as u64));
        }
        let text = std::str::from_utf8(bytes).map_err(|_| RuleFileError::NotText)?;
        Ok(RuleSet::from_json(text)?)
    }

    /// Reads a rule-set file (at most [`MAX_RULE_FILE_BYTES`]; its size is
    /// checked before it is read).
    pub fn read_file(path: &std::path::Path) -> Result<RuleSet, RuleFileError> {
        let size = std::fs::metadata(path)
            .map_err(|e| RuleFileError::Io(e.to_string()))?
            .len();
        if size > MAX_RULE_FILE_BYTES {
            return Err(RuleFileError::TooLarge(size));
        }
        let bytes = std::fs::read(path).map_err(|e| RuleFileError::Io(e.to_string()))?;
        RuleSet::from_bytes(&bytes)
    }

    /// Reads a file written by [`RuleSet::to_json`], refusing anything
    /// corrupt or out of range.
    pub fn from_json(text: &str) -> Result<RuleSet, RulesError> {
        #[derive(Deserialize)]
        struct Header {
            format: String,
            version: u32,
        }
        let header: Header =
            serde_json::from_str(text).map_err(|e| RulesError::Parse(e.to_string()))?;
        if header.format != FORMAT || header.version != 1 {
            return Err(RulesError::Version {
                format: header.format,
                version: header.version,
            });
        }
        let file: RuleFile =
            serde_json::from_str(text).map_err(|e| RulesError::Parse(e.to_string()))?;
        RuleSet::try_from(file)
    }
}
