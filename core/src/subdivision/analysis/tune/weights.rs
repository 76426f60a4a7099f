//! The weights a tune may change: one vector of numbers read from and
//! written into a rule set, and the patterns in it that move one
//! rotational mode alone.

use super::Symmetry;
use crate::subdivision::rules::{Stencil, ValenceRule};
use crate::subdivision::{FaceRule, Params, Scheme};

/// The weights a tune may change, as one vector of numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct FreeWeights {
    valence: usize,
    scheme: Scheme,
    /// Interpolating: which stencils are free.
    pub(super) diagonal_free: bool,
    /// Each free number and the slots it fills.
    classes: Vec<Vec<Slot>>,
}

/// One weight of a stencil pair (or of Catmull–Clark's vertex rule).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Slot {
    /// Weight on `q_i` of the straight (false) or diagonal (true) stencil.
    Q(bool, usize),
    /// Weight on `r_i`.
    R(bool, usize),
    /// Catmull–Clark: the weight on each neighbour.
    Neighbour,
    /// Catmull–Clark: the weight on each diagonal.
    Diagonal,
}

impl FreeWeights {
    /// The free weights of `params` at valence `n`.
    pub fn new(n: usize, params: &Params, symmetry: Symmetry) -> FreeWeights {
        let mut classes = Vec::new();
        let diagonal_free =
            params.scheme == Scheme::Interpolating && params.rules.faces == FaceRule::TensorProduct;
        match params.scheme {
            Scheme::CatmullClark => {
                classes.push(vec![Slot::Neighbour]);
                classes.push(vec![Slot::Diagonal]);
            }
            Scheme::Interpolating => {
                let stencils: &[bool] = if diagonal_free {
                    &[false, true]
                } else {
                    &[false]
                };
                for &diagonal in stencils {
                    // The mirror: about q_0 (straight) or the face's bisector (diagonal).
                    let q_mirror = |i: usize| {
                        if diagonal {
                            (n + 1 - i) % n
                        } else {
                            (n - i) % n
                        }
                    };
                    let r_mirror = |i: usize| {
                        if diagonal {
                            (n - i) % n
                        } else {
                            (2 * n - 1 - i) % n
                        }
                    };
                    for (make, mirror) in [
                        (
                            Slot::Q as fn(bool, usize) -> Slot,
                            &q_mirror as &dyn Fn(usize) -> usize,
                        ),
                        (Slot::R, &r_mirror),
                    ] {
                        for i in 0..n {
                            let j = mirror(i);
                            match symmetry {
                                Symmetry::Free => classes.push(vec![make(diagonal, i)]),
                                Symmetry::Mirror if j == i => classes.push(vec![make(diagonal, i)]),
                                Symmetry::Mirror if j > i => {
                                    classes.push(vec![make(diagonal, i), make(diagonal, j)]);
                                }
                                Symmetry::Mirror => {}
                            }
                        }
                    }
                }
            }
        }
        FreeWeights {
            valence: n,
            scheme: params.scheme,
            diagonal_free,
            classes,
        }
    }

    /// How many numbers are free.
    pub fn len(&self) -> usize {
        self.classes.len()
    }

    /// True when nothing is free.
    pub fn is_empty(&self) -> bool {
        self.classes.is_empty()
    }

    /// The numbers of `params`' rule at this valence (each class's mean,
    /// so a rule that breaks the symmetry is read symmetrised).
    pub fn read(&self, params: &Params) -> Vec<f64> {
        let rule = params.rules.rule(self.valence);
        let vertex = params.rules.catmull_clark_vertex(self.valence);
        self.classes
            .iter()
            .map(|class| {
                let sum: f64 = class
                    .iter()
                    .map(|&slot| match slot {
                        Slot::Q(d, i) => stencil(&rule, d).q.get(i).copied().unwrap_or(0.0),
                        Slot::R(d, i) => stencil(&rule, d).r.get(i).copied().unwrap_or(0.0),
                        Slot::Neighbour => vertex.neighbour,
                        Slot::Diagonal => vertex.face,
                    })
                    .sum();
                sum / class.len() as f64
            })
            .collect()
    }

    /// `params` with its rule at this valence made from `x`, each stencil's
    /// weight on `p` set so it sums to 1.
    pub fn write(&self, params: &Params, x: &[f64]) -> Params {
        let n = self.valence;
        let mut out = params.clone();
        match self.scheme {
            Scheme::CatmullClark => {
                let mut vertex = crate::subdivision::rules::VertexRule::standard(n);
                for (class, &value) in self.classes.iter().zip(x) {
                    for &slot in class {
                        match slot {
                            Slot::Neighbour => vertex.neighbour = value,
                            Slot::Diagonal => vertex.face = value,
                            Slot::Q(..) | Slot::R(..) => {}
                        }
                    }
                }
                vertex.centre = 1.0 - n as f64 * (vertex.neighbour + vertex.face);
                out.rules.vertex_rules.insert(n, vertex);
            }
            Scheme::Interpolating => {
                let mut rule = params.rules.rule(n);
                let mut straight = Stencil::zero(n);
                let mut diagonal = if self.diagonal_free {
                    Stencil::zero(n)
                } else {
                    rule.diagonal.clone()
                };
                for (class, &value) in self.classes.iter().zip(x) {
                    for &slot in class {
                        let (st, list, i) = match slot {
                            Slot::Q(d, i) => (d, true, i),
                            Slot::R(d, i) => (d, false, i),
                            Slot::Neighbour | Slot::Diagonal => continue,
                        };
                        let target = if st { &mut diagonal } else { &mut straight };
                        let weights = if list { &mut target.q } else { &mut target.r };
                        if let Some(w) = weights.get_mut(i) {
                            *w = value;
                        }
                    }
                }
                straight.centre = 1.0 - (straight.sum() - straight.centre);
                if self.diagonal_free {
                    diagonal.centre = 1.0 - (diagonal.sum() - diagonal.centre);
                }
                rule.straight = straight;
                rule.diagonal = diagonal;
                out.rules.entries.insert(n, rule);
            }
        }
        out
    }
}

impl FreeWeights {
    /// The directions in these numbers that change the stencils' mode-`k`
    /// part alone (`0 ≤ k ≤ n/2`), one a stencil list: a cosine of
    /// frequency `k` about the list's mirror (`q` straight on: `q_0`; `r`
    /// straight on: between `r_{n−1}` and `r_0`; `q` diagonal: between `q_0`
    /// and `q_1`; `r` diagonal: `r_0`). A weight pattern `cos(2πk(i − c)/n)`
    /// has Fourier parts `±k` only, so it moves the eigenvalues of blocks
    /// `k` and `n − k` and no other (for `k > 0` it sums to zero, so the
    /// weight on `p` stays). `None` unless the weights are the interpolating
    /// scheme's, mirror-symmetric.
    pub(super) fn mode_directions(&self, k: usize, symmetry: Symmetry) -> Option<Vec<Vec<f64>>> {
        if self.scheme != Scheme::Interpolating || symmetry != Symmetry::Mirror {
            return None;
        }
        let n = self.valence as f64;
        let mut out = Vec::new();
        for diagonal in [false, true] {
            for list_q in [true, false] {
                let centre = match (diagonal, list_q) {
                    (false, true) | (true, false) => 0.0,
                    (false, false) => -0.5,
                    (true, true) => 0.5,
                };
                let wave =
                    |i: usize| (std::f64::consts::TAU * k as f64 * (i as f64 - centre) / n).cos();
                let direction: Vec<f64> = self
                    .classes
                    .iter()
                    .map(|class| match class.first() {
                        Some(&Slot::Q(d, i)) if d == diagonal && list_q => wave(i),
                        Some(&Slot::R(d, i)) if d == diagonal && !list_q => wave(i),
                        _ => 0.0,
                    })
                    .collect();
                if direction.iter().any(|v| v.abs() > 1e-9) {
                    out.push(direction);
                }
            }
        }
        Some(out)
    }
}

fn stencil(rule: &ValenceRule, diagonal: bool) -> &Stencil {
    if diagonal {
        &rule.diagonal
    } else {
        &rule.straight
    }
}
