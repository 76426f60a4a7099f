//! Exam part (a): where a ray meets a sphere, with two solvers in two
//! precisions.
//!
//! A ray starts at the eye point `E` and goes along the direction `D`:
//! `P(t) = E + tD`, `t ≥ 0`. A sphere has centre `C` and radius `r`. Putting
//! the ray into the sphere's equation `|P − C| = r` gives a quadratic in `t`
//! (see [`intersect`]), and the exam's algorithm reads the answer from its
//! two roots `t1 ≤ t2`:
//!
//! 1. no real roots: [`Case::Miss`];
//! 2. `t1 ≤ t2 < 0`: the sphere is behind the eye, [`Case::Behind`];
//! 3. `0 ≤ t1`: the eye is outside, the hit is at `t1` with the outward
//!    normal `P − C`, [`Case::Outside`];
//! 4. `t1 < 0 ≤ t2`: the eye is inside, the hit is at `t2` with the inward
//!    normal `C − P`, [`Case::Inside`].
//!
//! A double root (discriminant exactly 0) is a tangent, grazing hit.
//!
//! The same quadratic can be solved two ways ([`Solver`]) in two number
//! formats ([`Precision`]). The [`Solver::Textbook`] formula fails badly in
//! `f32` for small, far spheres: once `|E − C| > 4096 r` the radius is lost
//! entirely when `c = |E − C|² − r²` is rounded, and the discriminant of a
//! ray aimed near the centre rounds to zero — the solver reports a false
//! tangent hit at the centre's distance, even for rays that truly miss (see
//! [`textbook_f32_breakdown_distance`] and [`precision_sweep`]). The
//! [`Solver::Stable`] formulas of *Ray Tracing Gems* (2019), chapter 7, keep
//! it.
//!
//! The module also computes what the app's views draw: the closest approach
//! of the ray to the centre, the cross-section plane, a small ray-traced
//! image seen from the eye ([`render_eye_view`]), and fast batch versions for
//! benchmarks.

use std::f64::consts::PI;
use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

use glam::{DVec3, Vec3};
use serde::{Deserialize, Serialize};

/// Largest width and largest height, in pixels, of an image made by
/// [`render_eye_view`].
pub const MAX_IMAGE_SIZE: u32 = 4096;

/// Why a ray–sphere computation could not be done. Messages are written for
/// students.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum RayError {
    /// An input holds NaN or infinity.
    #[error("the {what} contains a value that is not a finite number (NaN or infinity)")]
    NonFinite {
        /// Which input: "eye point", "direction", "centre", "radius" or
        /// "light direction".
        what: &'static str,
    },
    /// The ray direction is `(0, 0, 0)`.
    #[error("the ray direction is the zero vector, so the ray does not point anywhere")]
    ZeroDirection,
    /// The radius is zero or negative.
    #[error("the sphere's radius must be greater than 0 (got {radius})")]
    NonPositiveRadius {
        /// The radius given.
        radius: f64,
    },
    /// An eye-view image is 0 or more than [`MAX_IMAGE_SIZE`] pixels wide
    /// or high.
    #[error("the image must be 1 to 4096 pixels wide and 1 to 4096 pixels high")]
    BadImageSize,
    /// The eye view's vertical field of view is not between 0 and π
    /// (0° and 180°), both excluded.
    #[error(
        "the vertical field of view must be more than 0 and less than 180 degrees \
         (got {} degrees)",
        .fov_y.to_degrees()
    )]
    BadFieldOfView {
        /// The field of view given, in radians.
        fov_y: f64,
    },
    /// The inputs are valid, but too large or too small for the chosen
    /// number format: a number became infinite when rounded to `f32`, the
    /// direction or radius rounded to zero, or an intermediate result
    /// (such as `a = D·D` or `b²`) overflowed.
    #[error(
        "the numbers in this scene are too large or too small to compute with in {precision}: \
         a result overflowed to infinity or rounded to zero"
    )]
    NotRepresentable {
        /// The number format that could not hold them.
        precision: Precision,
    },
}

/// A ray `P(t) = E + tD` and a sphere `|P − C| = r`, as the user entered
/// them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RaySphereQuery {
    /// The eye point `E`, where the ray starts.
    pub eye: DVec3,
    /// The ray direction `D`. It need not be unit length: `t` is measured in
    /// units of `D`, so doubling `D` halves every `t` and keeps every point.
    pub direction: DVec3,
    /// The centre `C` of the sphere.
    pub centre: DVec3,
    /// The radius `r` of the sphere.
    pub radius: f64,
}

impl RaySphereQuery {
    /// Checks that the query describes a real ray and sphere.
    ///
    /// In this order: every number finite ([`RayError::NonFinite`] naming
    /// "eye point", "direction", "centre" or "radius"), the direction not
    /// zero ([`RayError::ZeroDirection`]), and the radius greater than 0
    /// ([`RayError::NonPositiveRadius`]). The first problem found is
    /// reported.
    pub fn validate(&self) -> Result<(), RayError> {
        for (what, v) in [
            ("eye point", self.eye),
            ("direction", self.direction),
            ("centre", self.centre),
        ] {
            if !v.is_finite() {
                return Err(RayError::NonFinite { what });
            }
        }
        if !self.radius.is_finite() {
            return Err(RayError::NonFinite { what: "radius" });
        }
        if self.direction == DVec3::ZERO {
            return Err(RayError::ZeroDirection);
        }
        if self.radius <= 0.0 {
            return Err(RayError::NonPositiveRadius {
                radius: self.radius,
            });
        }
        Ok(())
    }
}

/// How the quadratic is solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Solver {
    /// The school formula: `disc = b² − 4ac`, `t = (−b ± √disc) / 2a`.
    Textbook,
    /// *Ray Tracing Gems* chapter 7 (and pbrt-v4): the discriminant from the
    /// ray's distance to the centre, and roots that avoid cancellation.
    Stable,
}

impl Solver {
    /// Both solvers.
    pub const ALL: [Solver; 2] = [Solver::Textbook, Solver::Stable];

    /// Short name for files and the command line: "textbook" or "stable".
    pub fn id(self) -> &'static str {
        match self {
            Solver::Textbook => "textbook",
            Solver::Stable => "stable",
        }
    }

    /// The solver with this [`Solver::id`] (ASCII case ignored).
    pub fn from_id(id: &str) -> Option<Self> {
        Solver::ALL
            .into_iter()
            .find(|s| s.id().eq_ignore_ascii_case(id))
    }
}

impl fmt::Display for Solver {
    /// Writes [`Solver::id`].
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

/// The number format the solver computes in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Precision {
    /// 32-bit floats (about 7 decimal digits), as on most GPUs.
    F32,
    /// 64-bit floats (about 16 decimal digits).
    F64,
}

impl Precision {
    /// Both precisions.
    pub const ALL: [Precision; 2] = [Precision::F32, Precision::F64];

    /// Short name for files and the command line: "f32" or "f64".
    pub fn id(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }

    /// The precision with this [`Precision::id`] (ASCII case ignored).
    pub fn from_id(id: &str) -> Option<Self> {
        Precision::ALL
            .into_iter()
            .find(|p| p.id().eq_ignore_ascii_case(id))
    }
}

impl fmt::Display for Precision {
    /// Writes [`Precision::id`].
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

/// Which of the exam's four cases a ray falls into.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Case {
    /// No real roots: the ray's line misses the sphere.
    Miss,
    /// `t1 ≤ t2 < 0`: the sphere lies behind the eye.
    Behind,
    /// `0 ≤ t1`: the eye is outside and the ray hits at `t1`.
    Outside,
    /// `t1 < 0 ≤ t2`: the eye is inside and the ray leaves at `t2`.
    Inside,
}

impl Case {
    /// All four cases, in the exam's order.
    pub const ALL: [Case; 4] = [Case::Miss, Case::Behind, Case::Outside, Case::Inside];

    /// Short name: "miss", "behind", "outside" or "inside".
    pub fn id(self) -> &'static str {
        match self {
            Case::Miss => "miss",
            Case::Behind => "behind",
            Case::Outside => "outside",
            Case::Inside => "inside",
        }
    }

    /// One plain sentence saying what the case means.
    pub fn describe(self) -> &'static str {
        match self {
            Case::Miss => {
                "The quadratic has no real roots, so the ray's line never touches the sphere."
            }
            Case::Behind => {
                "Both roots are negative, so the sphere lies behind the eye and is not hit."
            }
            Case::Outside => {
                "Both roots are zero or positive, so the eye is outside and the ray hits the \
                 sphere at the smaller root t1."
            }
            Case::Inside => {
                "One root is negative and one is not, so the eye is inside and the ray leaves \
                 the sphere at the larger root t2."
            }
        }
    }
}

/// The quadratic `a t² + b t + c = 0` as the chosen solver computed it, in
/// the chosen precision, widened to `f64` (a negative zero is reported as 0).
///
/// # Equation
///
/// `a = D·D`, `b = 2(E − C)·D`, `c = |E − C|² − r²`. The `discriminant` is
/// `b² − 4ac` for [`Solver::Textbook`] and `4a(r² − l²)` for
/// [`Solver::Stable`], where `l` is the distance from `C` to the ray's line;
/// the two are equal in exact arithmetic.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Quadratic {
    /// Coefficient of `t²`.
    pub a: f64,
    /// Coefficient of `t`.
    pub b: f64,
    /// Constant term.
    pub c: f64,
    /// The discriminant, computed the solver's way.
    pub discriminant: f64,
}

/// Where the ray hits the sphere, following the exam's rule.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Hit {
    /// The ray parameter of the hit, in units of `D`.
    pub t: f64,
    /// The hit point `P = E + tD`.
    pub point: DVec3,
    /// Unit length; outward `P − C` for [`Case::Outside`], inward `C − P`
    /// for [`Case::Inside`]. Either way it faces the eye: `normal·D ≤ 0` in
    /// exact arithmetic (an `f32` root can be far enough off to tip a
    /// grazing normal very slightly past perpendicular).
    /// When a badly rounded root puts `P` on the centre itself (textbook
    /// `f32` on a far sphere), it falls back to `−D` normalized.
    pub normal: DVec3,
}

/// The full answer for one ray and one sphere.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Intersection {
    /// The solver used.
    pub solver: Solver,
    /// The precision used.
    pub precision: Precision,
    /// The quadratic as computed.
    pub quadratic: Quadratic,
    /// Sorted `t1 <= t2`; `None` when no real roots.
    pub roots: Option<(f64, f64)>,
    /// The exam's case.
    pub case: Case,
    /// Discriminant exactly 0: a double root, a tangent (grazing) ray. It
    /// still hits when the root is not negative.
    pub tangent: bool,
    /// The hit, for [`Case::Outside`] and [`Case::Inside`].
    pub hit: Option<Hit>,
}

/// The exam's algorithm.
///
/// All arithmetic of the solver (`a`, `b`, `c`, the discriminant and the
/// roots) happens in `precision`; for [`Precision::F32`] the inputs are the
/// `f64` query rounded to `f32`. The hit point and normal are then computed
/// in `f64` from the root.
///
/// Fails with the errors of [`RaySphereQuery::validate`], and with
/// [`RayError::NotRepresentable`] when a valid query cannot be computed in
/// `precision` (a coordinate beyond `f32`'s range, a direction so short that
/// `D·D` rounds to 0, or an intermediate overflow).
///
/// # Equation
///
/// `a t² + b t + c = 0` with `a = D·D`, `b = 2(E − C)·D`,
/// `c = |E − C|² − r²`.
///
/// * Textbook: `disc = b² − 4ac`, `t = (−b ± √disc) / 2a`, evaluated with
///   `b' = b/2` as `(−b' ± √(b'² − ac))·(1/a)` (the factors 2 and 4 cancel
///   exactly).
/// * Stable: with `f = E − C` and `d̂ = D/|D|`,
///   `l² = |f − (f·d̂)d̂|²`, `disc = 4a(r² − l²)`,
///   `q = −½(b + sign(b)√disc)` (`sign(0) = +1`), roots `c/q` and `q/a`,
///   sorted. When `q = 0` (`b = 0` and `disc = 0`) the double root is
///   `−b/2a = 0`. `a·l²` is computed as `|f × D|²` (Lagrange's identity),
///   so `disc = 4(a·r² − |f × D|²)`: no square root or division for `l`.
pub fn intersect(
    query: &RaySphereQuery,
    solver: Solver,
    precision: Precision,
) -> Result<Intersection, RayError> {
    query.validate()?;
    let solved = match precision {
        Precision::F32 => solve_in::<f32>(query, solver),
        Precision::F64 => solve_in::<f64>(query, solver),
    }
    .ok_or(RayError::NotRepresentable { precision })?;
    let case = classify(solved.roots);
    let hit = match (case, solved.roots) {
        (Case::Outside, Some((t1, _))) => Some(make_hit(query, t1, true)?),
        (Case::Inside, Some((_, t2))) => Some(make_hit(query, t2, false)?),
        _ => None,
    };
    Ok(Intersection {
        solver,
        precision,
        quadratic: solved.quadratic,
        roots: solved.roots,
        case,
        tangent: solved.quadratic.discriminant == 0.0,
        hit,
    })
}

/// The exam's case for sorted roots.
pub(super) fn classify(roots: Option<(f64, f64)>) -> Case {
    match roots {
        None => Case::Miss,
        Some((_, t2)) if t2 < 0.0 => Case::Behind,
        Some((t1, _)) if t1 >= 0.0 => Case::Outside,
        Some(_) => Case::Inside,
    }
}

/// Hit point and normal in `f64` from the root `t`.
fn make_hit(query: &RaySphereQuery, t: f64, outside: bool) -> Result<Hit, RayError> {
    let point = query.eye + t * query.direction;
    if !point.is_finite() {
        return Err(RayError::NotRepresentable {
            precision: Precision::F64,
        });
    }
    let normal = robust_normalize(exam_normal(query, point, outside))
        .or_else(|| robust_normalize(-query.direction))
        .unwrap_or(DVec3::NEG_Z);
    Ok(Hit { t, point, normal })
}

/// The exam's normal at a hit point `P`, not normalized: `N = P − C`
/// (outward) when the eye is outside, `N = C − P` (inward, facing the eye)
/// when it is inside.
pub fn exam_normal(query: &RaySphereQuery, point: DVec3, outside: bool) -> DVec3 {
    if outside {
        point - query.centre
    } else {
        query.centre - point
    }
}

/// `v` scaled to unit length, or `None` when it is zero or not finite.
/// Dividing by the largest coordinate first avoids overflow and underflow in
/// `v·v`.
fn robust_normalize(v: DVec3) -> Option<DVec3> {
    let largest = v.abs().max_element();
    if largest > 0.0 && largest.is_finite() {
        (v / largest).try_normalize()
    } else {
        None
    }
}

/// `|v|` without overflow or underflow in `v·v` (for finite `v`).
fn robust_length(v: DVec3) -> f64 {
    let largest = v.abs().max_element();
    if largest > 0.0 {
        largest * (v / largest).length()
    } else {
        0.0
    }
}

// ---------------------------------------------------------------------------
// The solvers, written once for f32 and f64.

/// The float operations the solvers need, so one generic solver serves both
/// precisions with exactly the same sequence of operations.
trait Real:
    Copy
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    const ZERO: Self;
    const ONE: Self;
    const TWO: Self;
    const FOUR: Self;
    fn root(self) -> Self;
    fn finite(self) -> bool;
    fn from_f64(x: f64) -> Self;
    fn widen(self) -> f64;
    /// `−self` when `negate`, else `self`: a sign-bit flip, written with
    /// bits so that vectorised loops need no blend.
    fn neg_if(self, negate: bool) -> Self;
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const TWO: Self = 2.0;
    const FOUR: Self = 4.0;
    fn root(self) -> Self {
        self.sqrt()
    }
    fn finite(self) -> bool {
        self.is_finite()
    }
    fn from_f64(x: f64) -> Self {
        x as f32
    }
    fn widen(self) -> f64 {
        f64::from(self)
    }
    fn neg_if(self, negate: bool) -> Self {
        f32::from_bits(self.to_bits() ^ (u32::from(negate) << 31))
    }
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const TWO: Self = 2.0;
    const FOUR: Self = 4.0;
    fn root(self) -> Self {
        self.sqrt()
    }
    fn finite(self) -> bool {
        self.is_finite()
    }
    fn from_f64(x: f64) -> Self {
        x
    }
    fn widen(self) -> f64 {
        self
    }
    fn neg_if(self, negate: bool) -> Self {
        f64::from_bits(self.to_bits() ^ (u64::from(negate) << 63))
    }
}

type V3<T> = [T; 3];

#[inline]
fn dot<T: Real>([ax, ay, az]: V3<T>, [bx, by, bz]: V3<T>) -> T {
    ax * bx + ay * by + az * bz
}

#[inline]
fn sub<T: Real>([ax, ay, az]: V3<T>, [bx, by, bz]: V3<T>) -> V3<T> {
    [ax - bx, ay - by, az - bz]
}

#[inline]
fn cross<T: Real>([ax, ay, az]: V3<T>, [bx, by, bz]: V3<T>) -> V3<T> {
    [ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx]
}

#[inline]
fn sorted<T: Real>(x: T, y: T) -> (T, T) {
    if y < x { (y, x) } else { (x, y) }
}

/// What a solver computed for one ray, in its own precision, with no
/// `Option` and no branches (only selects), so that the batch loops
/// vectorise. [`intersect`] and the batch functions call the same solver
/// functions, so they see the same bits.
#[derive(Clone, Copy)]
struct Lanes<T> {
    a: T,
    b: T,
    c: T,
    disc: T,
    /// The two roots, in no particular order. Only meaningful when
    /// `disc ≥ 0`; for a negative or NaN discriminant they are NaN.
    x: T,
    y: T,
    /// The stable solver's `q = 0` (`b = 0` and `disc = 0`): the double root
    /// is `y` (which is ±0), and `x = c/q` is not a number to use.
    double_y: bool,
}

impl<T: Real> Lanes<T> {
    /// The sorted roots `t1 ≤ t2`, `None` when the discriminant is negative
    /// or NaN. For [`intersect`]; the batch loops use [`first_hit`] instead.
    fn roots(&self) -> Option<(T, T)> {
        let x = if self.double_y { self.y } else { self.x };
        (self.disc >= T::ZERO).then(|| sorted(x, self.y))
    }
}

/// The `t` of the exam's hit for the roots `x` and `y` (in either order): the
/// smaller one that is `≥ 0` (`t1` from outside, `t2` from inside), or
/// `miss` when neither is. NaN is never `≥ 0`, so a negative or NaN
/// discriminant (NaN roots) gives `miss`. Selects only, so it vectorises.
///
/// It agrees with [`intersect`]'s case and hit: those take `t1` when
/// `t1 ≥ 0`, else `t2` when `t2 ≥ 0`, which is the same root. In the stable
/// solver's `q = 0` case `y = ±0` is the double root and `x` is ±∞ or NaN,
/// so the answer is still `y` (`−0` and `0` compare equal).
#[inline]
fn first_hit<T: Real>(x: T, y: T, miss: T) -> T {
    let x = if x >= T::ZERO { x } else { miss };
    let y = if y >= T::ZERO { y } else { miss };
    if y < x { y } else { x }
}

/// Textbook solver: `disc = b² − 4ac`, roots `(−b ∓ √disc) / 2a`.
///
/// Evaluated with the half coefficient `b' = f·D = b/2`: `disc/4 = b'² − ac`
/// and roots `(−b' ∓ √(disc/4))·(1/a)`. The factors 2 and 4 cancel exactly
/// in floating point (away from overflow and underflow), so this is the
/// school formula with the same cancellation in `b'² − ac`; only `1/a`,
/// computed once, replaces two divisions by `2a`.
#[inline]
fn solve_textbook<T: Real>(eye: V3<T>, dir: V3<T>, centre: V3<T>, r: T) -> Lanes<T> {
    let f = sub(eye, centre);
    let a = dot(dir, dir);
    let half_b = dot(f, dir);
    let c = dot(f, f) - r * r;
    let quarter_disc = half_b * half_b - a * c;
    let s = quarter_disc.root();
    let inv_a = T::ONE / a;
    Lanes {
        a,
        b: T::TWO * half_b,
        c,
        disc: T::FOUR * quarter_disc,
        x: (-half_b - s) * inv_a,
        y: (s - half_b) * inv_a,
        double_y: false,
    }
}

/// Stable solver (*Ray Tracing Gems* ch. 7, pbrt-v4): the discriminant from
/// the distance `l` of `C` to the ray's line, and roots `c/q` and `q/a`
/// without cancellation.
///
/// `l = |f − (f·d̂)d̂|` with `d̂ = D/|D|`; by Lagrange's identity
/// `a·l² = |f × D|²`, so `disc/4 = a(r² − l²) = a·r² − |f × D|²` needs no
/// square root or division. Like `f − (f·d̂)d̂`, the cross product loses only
/// about `ε·|f||D|` to rounding, and the two terms subtracted are of the
/// size of the sphere (not of `|f|²|D|²` as in the textbook's `b'² − ac`),
/// so a small, far sphere keeps its radius. With `b' = f·D = b/2`,
/// `q = −(b' + sign(b')√(disc/4))` (`sign(0) = +1`), which is
/// `−½(b + sign(b)√disc)`.
#[inline]
fn solve_stable<T: Real>(eye: V3<T>, dir: V3<T>, centre: V3<T>, r: T) -> Lanes<T> {
    let f = sub(eye, centre);
    let a = dot(dir, dir);
    let half_b = dot(f, dir);
    let c = dot(f, f) - r * r;
    let fxd = cross(f, dir);
    let quarter_disc = a * (r * r) - dot(fxd, fxd);
    let s = quarter_disc.root();
    let q = -(half_b + s.neg_if(half_b < T::ZERO));
    Lanes {
        a,
        b: T::TWO * half_b,
        c,
        disc: T::FOUR * quarter_disc,
        x: c / q,
        y: q / a,
        // q = 0 only when b = 0 and disc = 0: the double root −b/2a = 0,
        // which q/a is (c/q would be 0/0).
        double_y: q == T::ZERO,
    }
}

/// The solver's result widened to `f64`.
struct Solved {
    quadratic: Quadratic,
    roots: Option<(f64, f64)>,
}

/// Turns −0 into +0 so printed results do not show "-0".
fn tidy(x: f64) -> f64 {
    x + 0.0
}

fn to_real<T: Real>(v: DVec3) -> V3<T> {
    [T::from_f64(v.x), T::from_f64(v.y), T::from_f64(v.z)]
}

/// Runs `solver` in precision `T` on a validated query; `None` when the
/// numbers do not fit `T` (see [`RayError::NotRepresentable`]).
fn solve_in<T: Real>(query: &RaySphereQuery, solver: Solver) -> Option<Solved> {
    let eye = to_real::<T>(query.eye);
    let dir = to_real::<T>(query.direction);
    let centre = to_real::<T>(query.centre);
    let r = T::from_f64(query.radius);
    let inputs_fit =
        eye.iter().chain(&dir).chain(&centre).all(|x| x.finite()) && r.finite() && r > T::ZERO;
    if !inputs_fit {
        return None;
    }
    let raw = match solver {
        Solver::Textbook => solve_textbook(eye, dir, centre, r),
        Solver::Stable => solve_stable(eye, dir, centre, r),
    };
    let roots = raw.roots();
    let all_finite = [raw.a, raw.b, raw.c, raw.disc].iter().all(|x| x.finite())
        && roots.is_none_or(|(t1, t2)| t1.finite() && t2.finite());
    if !all_finite || raw.a <= T::ZERO {
        return None;
    }
    Some(Solved {
        quadratic: Quadratic {
            a: tidy(raw.a.widen()),
            b: tidy(raw.b.widen()),
            c: tidy(raw.c.widen()),
            discriminant: tidy(raw.disc.widen()),
        },
        roots: roots.map(|(t1, t2)| (tidy(t1.widen()), tidy(t2.widen()))),
    })
}

/// Fast batch path for benchmarks: `f32` rays (`origins[i]`,
/// `directions[i]`) against one sphere, with the same arithmetic as
/// [`intersect`] in [`Precision::F32`].
///
/// Writes into `out[i]` the `t` of the exam's hit (`t1` when the eye is
/// outside, `t2` when inside), or `f32::INFINITY` when there is no hit
/// (miss, behind, or inputs that cannot be computed such as NaN or a zero
/// direction). Only `min(origins.len(), directions.len(), out.len())`
/// entries are written; the rest of `out` is left alone. Allocates nothing
/// and never panics.
///
/// The loop body has no branches (the solvers use selects, not `Option`),
/// so the compiler vectorises it: 4 rays at a time with baseline SSE2.
pub fn intersect_batch_f32(
    origins: &[Vec3],
    directions: &[Vec3],
    centre: Vec3,
    radius: f32,
    solver: Solver,
    out: &mut [f32],
) {
    let c = centre.to_array();
    let rays = origins.iter().zip(directions).zip(out.iter_mut());
    match solver {
        Solver::Textbook => {
            for ((o, d), t) in rays {
                let l = solve_textbook(o.to_array(), d.to_array(), c, radius);
                *t = first_hit(l.x, l.y, f32::INFINITY);
            }
        }
        Solver::Stable => {
            for ((o, d), t) in rays {
                let l = solve_stable(o.to_array(), d.to_array(), c, radius);
                *t = first_hit(l.x, l.y, f32::INFINITY);
            }
        }
    }
}

/// The `f64` version of [`intersect_batch_f32`]: `f64::INFINITY` for no
/// hit, same rules otherwise (2 rays at a time with SSE2).
pub fn intersect_batch_f64(
    origins: &[DVec3],
    directions: &[DVec3],
    centre: DVec3,
    radius: f64,
    solver: Solver,
    out: &mut [f64],
) {
    let c = centre.to_array();
    let rays = origins.iter().zip(directions).zip(out.iter_mut());
    match solver {
        Solver::Textbook => {
            for ((o, d), t) in rays {
                let l = solve_textbook(o.to_array(), d.to_array(), c, radius);
                *t = first_hit(l.x, l.y, f64::INFINITY);
            }
        }
        Solver::Stable => {
            for ((o, d), t) in rays {
                let l = solve_stable(o.to_array(), d.to_array(), c, radius);
                *t = first_hit(l.x, l.y, f64::INFINITY);
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Geometry for the views.

/// Foot of the perpendicular from `C` to the ray's line: its parameter `t`
/// (units of `D`; negative when it lies behind the eye), the point, and the
/// distance `l` from `C`. Computed in `f64`.
///
/// # Equation
///
/// `t = −(E − C)·D / (D·D)`, point `E + tD`,
/// `l = |f − (f·d̂)d̂|` with `f = E − C`, `d̂ = D/|D|`. The ray hits the
/// sphere's line when `l ≤ r`.
pub fn closest_approach(query: &RaySphereQuery) -> Result<(f64, DVec3, f64), RayError> {
    query.validate()?;
    let not_representable = RayError::NotRepresentable {
        precision: Precision::F64,
    };
    let d_hat = robust_normalize(query.direction).ok_or(not_representable)?;
    let f = query.eye - query.centre;
    let along = -f.dot(d_hat);
    let t = along / robust_length(query.direction);
    let point = query.eye + along * d_hat;
    let perp = f - f.dot(d_hat) * d_hat;
    let l = robust_length(perp);
    if f.is_finite() && t.is_finite() && point.is_finite() && l.is_finite() {
        Ok((t, point, l))
    } else {
        Err(not_representable)
    }
}

/// Orthonormal basis `(u, v)` of the cross-section plane: the plane through
/// `C` that contains the ray.
///
/// `u` is `D` normalized; `v` is the part of `E − C` perpendicular to `u`,
/// normalized, so the eye lies at `(f·u, |f − (f·u)u|)` in the plane's
/// coordinates. When the ray passes through `C` (that part is below
/// `1e-9 · max(|E − C|, r)`) the plane is not fixed by the ray, and `v` is
/// the world axis least aligned with `u` (Y preferred, then X, then Z),
/// made perpendicular to `u`. Never NaN.
pub fn cross_section_basis(query: &RaySphereQuery) -> Result<(DVec3, DVec3), RayError> {
    query.validate()?;
    let not_representable = RayError::NotRepresentable {
        precision: Precision::F64,
    };
    let u = robust_normalize(query.direction).ok_or(not_representable)?;
    let f = query.eye - query.centre;
    if !f.is_finite() {
        return Err(not_representable);
    }
    let scene = robust_length(f).max(query.radius);
    // In units of the scene's size: with tiny (subnormal) inputs the
    // products below would lose most of their bits, and v would not come
    // out perpendicular to u.
    let f = f / scene;
    let perp = f - f.dot(u) * u;
    let perp = perp - perp.dot(u) * u; // second pass: orthogonal to rounding
    let from_eye = if robust_length(perp) > 1e-9 {
        robust_normalize(perp)
    } else {
        None
    };
    let v = from_eye.unwrap_or_else(|| perpendicular_axis(u));
    Ok((u, v))
}

/// The world axis least aligned with the unit vector `u` (ties: Y, X, Z),
/// made perpendicular to `u` and normalized.
fn perpendicular_axis(u: DVec3) -> DVec3 {
    let mut best = DVec3::Y;
    for axis in [DVec3::X, DVec3::Z] {
        if axis.dot(u).abs() < best.dot(u).abs() {
            best = axis;
        }
    }
    let v = best - best.dot(u) * u;
    let v = v - v.dot(u) * u;
    // The least aligned axis has |axis·u| ≤ 1/√3, so v is never short.
    robust_normalize(v).unwrap_or(DVec3::Y)
}

mod eye_view;
pub mod practice;
mod precision;
mod presets;

pub use eye_view::{EyeImage, EyeSample, render_eye_view};
pub use precision::{PrecisionSample, precision_sweep, textbook_f32_breakdown_distance};
pub use presets::Preset;

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::float_cmp)]
mod tests;
