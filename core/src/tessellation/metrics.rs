//! How good a sphere mesh is: counts, closedness, distance from the true
//! sphere, area and volume error, triangle shapes.
//!
//! Everything is accumulated in `f64`. Per-triangle work runs on rayon in
//! fixed chunks whose partial results are added in order, so the numbers do
//! not depend on the number of threads.

use glam::DVec3;
use rayon::prelude::*;
use serde::Serialize;

use super::TriMesh;

/// Triangles per parallel work item.
const CHUNK: usize = 4096;

/// Quadrature sub-triangles per triangle are chosen so that each is at most
/// this fraction of the triangle's smallest distance from the centre across.
const QUADRATURE_STEP: f64 = 0.02;

/// Total quadrature sub-triangles a whole mesh may use beyond one per
/// triangle (bounds the cost on coarse or unusual meshes).
const QUADRATURE_BUDGET: f64 = 200_000.0;

/// Quality measures of a triangle mesh approximating the sphere of radius `r`
/// centred at the origin. Distances are relative to `r`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// Number of positions `V` (including any no triangle uses).
    pub vertices: u64,
    /// Number of distinct undirected edges `E`.
    pub edges: u64,
    /// Number of triangles `F`.
    pub faces: u64,
    /// Euler characteristic `χ = V − E + F` (2 for a sphere).
    pub euler: i64,
    /// Every edge is used by exactly two triangles, once in each direction
    /// (closed and consistently oriented), the triangles around every vertex
    /// form a single fan, no triangle repeats a vertex, every vertex is used,
    /// every index is in range, and there is at least one triangle.
    pub closed_manifold: bool,
    /// Largest distance from the true sphere over the whole surface,
    /// relative to `r`: `max ||p| − r| / r` over every point `p` of every
    /// triangle.
    ///
    /// `|p|` is convex over a triangle, so its largest value is at a corner
    /// and its smallest at the triangle's point closest to the centre: the
    /// foot of the perpendicular on the face plane when that lies inside
    /// the triangle, otherwise a point on an edge. Both are computed exactly.
    pub max_deviation: f64,
    /// Area-weighted mean distance from the sphere, relative to `r`:
    /// `∫ ||p| − r| dA / (A·r)`, integrated with a degree-5 7-point rule on
    /// sub-triangles small against their distance from the centre (for a
    /// fine mesh, one per triangle).
    pub mean_deviation: f64,
    /// `(A − 4πr²)/(4πr²)`, signed (negative: less area than the sphere).
    pub area_error: f64,
    /// `(V − 4/3·πr³)/(4/3·πr³)`, signed, with the enclosed volume
    /// `V = Σ a·(b × c)/6` (divergence theorem; outward faces give a positive
    /// volume).
    pub volume_error: f64,
    /// Largest triangle area over the smallest (1 is perfectly even; infinite
    /// when a triangle has zero area).
    pub area_ratio: f64,
    /// Smallest corner angle of any triangle, in degrees (60 is best).
    pub min_angle_deg: f64,
    /// Largest corner angle of any triangle, in degrees (60 is best).
    pub max_angle_deg: f64,
}

/// The [`Metrics`] of `mesh` against the sphere of `radius` centred at the
/// origin. Never fails: triangles with an index out of range are left out of
/// the geometry (and make `closed_manifold` false); a mesh without triangles
/// gives zero deviations, angles and area ratio; a radius that is not
/// positive gives infinite or NaN relative values.
pub fn metrics(mesh: &TriMesh, radius: f32) -> Metrics {
    let positions: Vec<DVec3> = mesh.positions.iter().map(|p| p.as_dvec3()).collect();
    metrics_f64(&positions, &mesh.triangles, f64::from(radius))
}

/// [`metrics`] for `f64` positions (to measure a mesh before rounding, or to
/// check the measures themselves without `f32` rounding in the way).
pub fn metrics_f64(positions: &[DVec3], triangles: &[[u32; 3]], radius: f64) -> Metrics {
    let topology = topology(positions.len(), triangles);
    let cap = (QUADRATURE_BUDGET / triangles.len().max(1) as f64)
        .sqrt()
        .clamp(1.0, 16.0);
    let parts: Vec<Accumulator> = triangles
        .par_chunks(CHUNK)
        .map(|chunk| {
            let mut acc = Accumulator::EMPTY;
            for t in chunk {
                if let Some([a, b, c]) = corners(positions, *t) {
                    acc.add(a, b, c, radius, cap);
                }
            }
            acc
        })
        .collect();
    let acc = parts
        .into_iter()
        .fold(Accumulator::EMPTY, Accumulator::merge);

    let sphere_area = 4.0 * std::f64::consts::PI * radius * radius;
    let sphere_volume = sphere_area * radius / 3.0;
    let vertices = positions.len() as u64;
    let faces = triangles.len() as u64;
    let (max_deviation, mean_deviation, area_ratio, min_angle, max_angle) = if acc.count == 0 {
        (0.0, 0.0, 0.0, 0.0, 0.0)
    } else {
        let mean = if acc.area > 0.0 {
            acc.deviation_integral / (acc.area * radius)
        } else {
            0.0
        };
        (
            acc.max_deviation / radius,
            mean,
            acc.max_area / acc.min_area,
            acc.min_angle.to_degrees(),
            acc.max_angle.to_degrees(),
        )
    };
    Metrics {
        vertices,
        edges: topology.edges,
        faces,
        euler: vertices as i64 - topology.edges as i64 + faces as i64,
        closed_manifold: topology.closed_manifold,
        max_deviation,
        mean_deviation,
        area_error: (acc.area - sphere_area) / sphere_area,
        volume_error: (acc.volume6 / 6.0 - sphere_volume) / sphere_volume,
        area_ratio,
        min_angle_deg: min_angle,
        max_angle_deg: max_angle,
    }
}

/// Largest distance from the sphere along the mesh's edges, relative to `r`
/// (the same measure as [`Metrics::max_deviation`], over edges only). For a
/// platonic solid with its vertices on the sphere it sits at the edge
/// midpoints: `1 − midradius/circumradius`, 0.149349 for the icosahedron.
pub fn edge_deviation(mesh: &TriMesh, radius: f32) -> f64 {
    let r = f64::from(radius);
    let positions: Vec<DVec3> = mesh.positions.iter().map(|p| p.as_dvec3()).collect();
    let largest = mesh
        .triangles
        .iter()
        .filter_map(|t| corners(&positions, *t))
        .flat_map(|[a, b, c]| [(a, b), (b, c), (c, a)])
        .map(|(a, b)| {
            let outside = a.length().max(b.length()) - r;
            let inside = r - closest_on_segment(a, b).length();
            outside.max(inside)
        })
        .fold(0.0, f64::max);
    largest / r
}

/// The three corner positions of triangle `t`, or `None` when an index is
/// out of range.
fn corners(positions: &[DVec3], t: [u32; 3]) -> Option<[DVec3; 3]> {
    Some([
        *positions.get(t[0] as usize)?,
        *positions.get(t[1] as usize)?,
        *positions.get(t[2] as usize)?,
    ])
}

/// Running sums and extremes over triangles.
#[derive(Clone, Copy, Debug)]
struct Accumulator {
    count: u64,
    area: f64,
    /// Six times the signed enclosed volume.
    volume6: f64,
    /// `∫ ||p| − r| dA`.
    deviation_integral: f64,
    /// Largest `||p| − r|` (absolute).
    max_deviation: f64,
    min_area: f64,
    max_area: f64,
    /// Radians.
    min_angle: f64,
    max_angle: f64,
}

impl Accumulator {
    const EMPTY: Accumulator = Accumulator {
        count: 0,
        area: 0.0,
        volume6: 0.0,
        deviation_integral: 0.0,
        max_deviation: 0.0,
        min_area: f64::INFINITY,
        max_area: 0.0,
        min_angle: f64::INFINITY,
        max_angle: 0.0,
    };

    fn merge(self, o: Accumulator) -> Accumulator {
        Accumulator {
            count: self.count + o.count,
            area: self.area + o.area,
            volume6: self.volume6 + o.volume6,
            deviation_integral: self.deviation_integral + o.deviation_integral,
            max_deviation: self.max_deviation.max(o.max_deviation),
            min_area: self.min_area.min(o.min_area),
            max_area: self.max_area.max(o.max_area),
            min_angle: self.min_angle.min(o.min_angle),
            max_angle: self.max_angle.max(o.max_angle),
        }
    }

    fn add(&mut self, a: DVec3, b: DVec3, c: DVec3, r: f64, cap: f64) {
        let normal = (b - a).cross(c - a);
        let area = normal.length() * 0.5;
        self.count += 1;
        self.area += area;
        self.volume6 += a.dot(b.cross(c));
        self.min_area = self.min_area.min(area);
        self.max_area = self.max_area.max(area);
        // The smallest angle is opposite the shortest side, the largest
        // opposite the longest (law of sines).
        let sides = [
            b.distance_squared(c),
            c.distance_squared(a),
            a.distance_squared(b),
        ];
        // Side k with its opposite corner (first ties kept).
        let mut shortest = (sides[0], (a, b, c));
        let mut longest = shortest;
        for (side, corner) in [(sides[1], (b, c, a)), (sides[2], (c, a, b))] {
            if side < shortest.0 {
                shortest = (side, corner);
            }
            if side > longest.0 {
                longest = (side, corner);
            }
        }
        let (p, q, s) = shortest.1;
        self.min_angle = self.min_angle.min(corner_angle(p, q, s));
        let (p, q, s) = longest.1;
        self.max_angle = self.max_angle.max(corner_angle(p, q, s));
        let nearest = distance_to_triangle(a, b, c);
        let farthest = a.length().max(b.length()).max(c.length());
        self.max_deviation = self.max_deviation.max((farthest - r).max(r - nearest));
        if area > 0.0 {
            let longest = longest.0.sqrt();
            let parts = if nearest > 0.0 {
                (longest / (QUADRATURE_STEP * nearest))
                    .ceil()
                    .clamp(1.0, cap)
            } else {
                cap
            };
            self.deviation_integral += deviation_integral(a, b, c, area, r, parts as u32);
        }
    }
}

/// Angle at corner `p` of triangle `p, q, s`, in radians (0 for a
/// zero-length side).
fn corner_angle(p: DVec3, q: DVec3, s: DVec3) -> f64 {
    let (u, v) = (q - p, s - p);
    u.cross(v).length().atan2(u.dot(v))
}

/// Distance from the origin to the closest point of segment `a b`, as a
/// point.
fn closest_on_segment(a: DVec3, b: DVec3) -> DVec3 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 > 0.0 {
        let t = (-a.dot(ab) / len2).clamp(0.0, 1.0);
        a + ab * t
    } else {
        a
    }
}

/// Distance from the origin to the closest point of triangle `a b c`
/// (Ericson, *Real-Time Collision Detection*, 5.1.5: the Voronoi regions of
/// the corners, then the edges, then the face).
///
/// # Equation
///
/// Inside the face region the distance is the plane's: `|a·n|/|n|` with
/// `n = (b − a) × (c − a)`.
fn distance_to_triangle(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (ab, ac) = (b - a, c - a);
    let (d1, d2) = (-ab.dot(a), -ac.dot(a));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a.length();
    }
    let (d3, d4) = (-ab.dot(b), -ac.dot(b));
    if d3 >= 0.0 && d4 <= d3 {
        return b.length();
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return closest_on_segment(a, b).length();
    }
    let (d5, d6) = (-ab.dot(c), -ac.dot(c));
    if d6 >= 0.0 && d5 <= d6 {
        return c.length();
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return closest_on_segment(a, c).length();
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return closest_on_segment(b, c).length();
    }
    let n = ab.cross(ac);
    let len = n.length();
    if len > 0.0 && len.is_finite() {
        a.dot(n).abs() / len
    } else {
        // Degenerate (or non-finite) triangle: its edges are all of it.
        closest_on_segment(a, b)
            .length()
            .min(closest_on_segment(b, c).length())
            .min(closest_on_segment(c, a).length())
    }
}

/// The degree-5 7-point rule on a triangle (Radon 1948; Dunavant 1985):
/// barycentric points and weights (summing to 1).
///
/// # Equation
///
/// Centroid, weight `9/40`; `(α, α, 1 − 2α)` and permutations with
/// `α = (6 ∓ √15)/21`, weights `(155 ∓ √15)/1200`.
fn radon_rule() -> [([f64; 3], f64); 7] {
    let s15 = 15f64.sqrt();
    let a1 = (6.0 - s15) / 21.0;
    let w1 = (155.0 - s15) / 1200.0;
    let a2 = (6.0 + s15) / 21.0;
    let w2 = (155.0 + s15) / 1200.0;
    let third = 1.0 / 3.0;
    [
        ([third, third, third], 9.0 / 40.0),
        ([a1, a1, 1.0 - 2.0 * a1], w1),
        ([a1, 1.0 - 2.0 * a1, a1], w1),
        ([1.0 - 2.0 * a1, a1, a1], w1),
        ([a2, a2, 1.0 - 2.0 * a2], w2),
        ([a2, 1.0 - 2.0 * a2, a2], w2),
        ([1.0 - 2.0 * a2, a2, a2], w2),
    ]
}

/// `∫ ||p| − r| dA` over triangle `a b c` (of area `area`), cut into
/// `parts²` equal sub-triangles with the 7-point rule on each.
fn deviation_integral(a: DVec3, b: DVec3, c: DVec3, area: f64, r: f64, parts: u32) -> f64 {
    let rule = radon_rule();
    let m = f64::from(parts.max(1));
    let (e1, e2) = ((b - a) / m, (c - a) / m);
    let on = |p: DVec3, q: DVec3, s: DVec3| -> f64 {
        rule.iter()
            .map(|&([wp, wq, ws], w)| w * ((p * wp + q * wq + s * ws).length() - r).abs())
            .sum()
    };
    let mut sum = 0.0;
    for j in 0..parts {
        for i in 0..parts - j {
            let p = a + e1 * f64::from(i) + e2 * f64::from(j);
            sum += on(p, p + e1, p + e2);
            if i + j + 1 < parts {
                sum += on(p + e1, p + e1 + e2, p + e2);
            }
        }
    }
    sum * area / (m * m)
}

/// Edge count and closedness.
struct Topology {
    edges: u64,
    closed_manifold: bool,
}

/// Counts the distinct edges and checks that the mesh is a closed, oriented
/// manifold, with a per-vertex table of corners (no hashing): every corner
/// at vertex `v` is stored under `v` as the pair (next vertex, previous
/// vertex) of its triangle.
///
/// At each vertex `v`: the edges `v–w` are the distinct next and previous
/// vertices (each edge counted at its smaller end). The mesh is closed and
/// consistently oriented around `v` when the next vertices are distinct, the
/// previous vertices are distinct and both are the same set (each edge
/// `v → w` used once and `w → v` once). The triangles form one fan when
/// stepping from a corner to the corner whose next vertex is this one's
/// previous vertex visits all of them before returning.
fn topology(vertex_count: usize, triangles: &[[u32; 3]]) -> Topology {
    let valid = |t: &[u32; 3]| t.iter().all(|&i| (i as usize) < vertex_count);
    let mut all_valid = true;
    let mut start = vec![0usize; vertex_count + 1];
    for t in triangles {
        if valid(t) {
            for &i in t {
                if let Some(count) = start.get_mut(i as usize + 1) {
                    *count += 1;
                }
            }
        } else {
            all_valid = false;
        }
    }
    let mut sum = 0usize;
    for s in &mut start {
        sum += *s;
        *s = sum;
    }
    let mut fill = start.clone();
    let mut corners = vec![(0u32, 0u32); sum];
    for &[a, b, c] in triangles.iter().filter(|t| valid(t)) {
        // Each corner with the next and the previous corner.
        for (v, next_prev) in [(a, (b, c)), (b, (c, a)), (c, (a, b))] {
            if let Some(at) = fill.get_mut(v as usize)
                && let Some(slot) = corners.get_mut(*at)
            {
                *slot = next_prev;
                *at += 1;
            }
        }
    }

    let vertex_chunks: Vec<(usize, usize)> = (0..vertex_count)
        .step_by(CHUNK)
        .map(|s| (s, (s + CHUNK).min(vertex_count)))
        .collect();
    let (edges, manifold) = vertex_chunks
        .par_iter()
        .map(|&(first, end)| {
            let mut scratch = Scratch::default();
            let mut edges = 0u64;
            let mut manifold = true;
            let starts = start.get(first..=end).unwrap_or_default();
            for (v, range) in (first..end).zip(starts.windows(2)) {
                let &[from, to] = range else {
                    continue;
                };
                let fan = corners.get(from..to).unwrap_or_default();
                let (e, ok) = scratch.vertex(v as u32, fan);
                edges += e;
                manifold &= ok;
            }
            (edges, manifold)
        })
        .reduce(|| (0, true), |x, y| (x.0 + y.0, x.1 && y.1));
    Topology {
        edges,
        closed_manifold: manifold && all_valid && !triangles.is_empty(),
    }
}

/// Reused per-vertex work space of [`topology`].
#[derive(Default)]
struct Scratch {
    neighbours: Vec<u32>,
    by_next: Vec<(u32, u32)>,
    prev_sorted: Vec<u32>,
}

impl Scratch {
    /// The number of edges `v–w` with `w ≥ v`, and whether `v`'s
    /// neighbourhood is a closed, oriented, single fan.
    fn vertex(&mut self, v: u32, fan: &[(u32, u32)]) -> (u64, bool) {
        self.neighbours.clear();
        self.neighbours
            .extend(fan.iter().flat_map(|&(next, prev)| [next, prev]));
        self.neighbours.sort_unstable();
        self.neighbours.dedup();
        let edges = self.neighbours.iter().filter(|&&w| w >= v).count() as u64;
        if fan.is_empty() {
            return (edges, false);
        }

        self.by_next.clear();
        self.by_next.extend_from_slice(fan);
        self.by_next.sort_unstable();
        self.prev_sorted.clear();
        self.prev_sorted.extend(fan.iter().map(|&(_, prev)| prev));
        self.prev_sorted.sort_unstable();
        let distinct = self
            .by_next
            .windows(2)
            .all(|w| matches!(w, [x, y] if x.0 != y.0))
            && self
                .prev_sorted
                .windows(2)
                .all(|w| matches!(w, [x, y] if x != y));
        let same = self
            .by_next
            .iter()
            .map(|&(next, _)| next)
            .eq(self.prev_sorted.iter().copied());
        let no_loops = self.neighbours.binary_search(&v).is_err();
        if !(distinct && same && no_loops) {
            return (edges, false);
        }
        // One cycle: follow corner -> corner whose next is this one's prev.
        let mut at = 0usize;
        for step in 1..=self.by_next.len() {
            let Some(&(_, prev)) = self.by_next.get(at) else {
                return (edges, false);
            };
            match self.by_next.binary_search_by_key(&prev, |&(next, _)| next) {
                Ok(i) => at = i,
                Err(_) => return (edges, false),
            }
            if at == 0 {
                return (edges, step == self.by_next.len());
            }
        }
        (edges, false)
    }
}
