//! The neighbourhood of an extraordinary vertex: where each vertex lies
//! ([`Site`]), how the vertices are numbered ([`Layout`]), and how many rings
//! each scheme needs.

use serde::{Deserialize, Serialize};

use super::AnalysisError;
use crate::subdivision::Scheme;

/// Smallest valence analysed.
pub const MIN_VALENCE: usize = 3;

/// Largest valence analysed.
pub const MAX_VALENCE: usize = 16;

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
pub(super) struct Layout {
    pub(super) n: usize,
    pub(super) rings: usize,
}

impl Layout {
    pub(super) fn per_sector(self) -> usize {
        self.rings * (self.rings + 1)
    }

    pub(super) fn size(self) -> usize {
        1 + self.n * self.per_sector()
    }

    /// Index of point `(i, j)` of sector `s` (`i, j ≤ rings`), numbered as
    /// [`shapes::extraordinary_patch`](crate::shapes::extraordinary_patch) numbers its vertices.
    pub(super) fn id(self, s: usize, i: usize, j: usize) -> usize {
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
    pub(super) fn offset(self, s: usize, a: usize) -> usize {
        1 + s * self.per_sector() + a
    }

    pub(super) fn site(self, index: usize) -> Site {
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
    pub(super) fn quads(self) -> Vec<[usize; 4]> {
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
    pub(super) fn outer_loop(self) -> Vec<usize> {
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

/// The rings [`local_matrix`](super::local_matrix) takes for `scheme` (see the module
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

/// Refuses a valence outside [`MIN_VALENCE`] … [`MAX_VALENCE`].
pub(super) fn check_valence(valence: usize) -> Result<(), AnalysisError> {
    if (MIN_VALENCE..=MAX_VALENCE).contains(&valence) {
        Ok(())
    } else {
        Err(AnalysisError::Valence(valence))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::float_cmp)]

    use std::f64::consts::TAU;

    use super::*;
    use crate::shapes;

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
}
