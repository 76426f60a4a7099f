//! Exam part (b): tessellating a sphere to a triangle budget `D`, and
//! measuring how good the result is.
//!
//! Five ways to build a triangle mesh on a sphere of radius `r` centred at
//! the origin ([`Method`]):
//!
//! * **Split** ([`Method::Split`]): a platonic solid ([`Base`]: tetrahedron,
//!   octahedron or icosahedron) whose triangles are split 1-to-4 through their
//!   edge midpoints `n` times, each new vertex pushed out along the ray from
//!   the centre onto the sphere ([`split_step`] shows one step in its two
//!   halves).
//! * **UV** ([`Method::Uv`]): lines of latitude and longitude; triangle fans
//!   at the poles (one shared vertex per pole) and quads split in two between.
//! * **Geodesic** ([`Method::Geodesic`]): each base triangle cut into an
//!   `f × f` triangular grid (frequency `f`), projected onto the sphere.
//! * **Normalized cube** and **spherified cube**: a `k × k` grid on each cube
//!   face mapped onto the sphere, each grid quad split in two triangles.
//!
//! [`plan`] picks the parameter for a budget, [`generate`] builds the mesh,
//! [`metrics`] measures it against the true sphere and [`compare`] does all
//! three for every method.
//!
//! Every generated mesh is closed, has counter-clockwise faces seen from
//! outside (right-handed, Y up), no two vertices at the same position and no
//! zero-area triangle. Geometry is computed in `f64` and rounded to `f32` once.

mod cube;
mod geodesic;
mod metrics;
mod planner;
mod platonic;
pub mod practice;
mod split;
mod uv;

#[cfg(test)]
mod tests;

use std::fmt;

use glam::Vec3;
use serde::{Deserialize, Serialize};

pub use metrics::{Metrics, edge_deviation, metrics, metrics_f64};
pub use planner::{
    Comparison, Criterion, Fit, budget_share, compare, comparison_of, comparison_row, plan,
    uv_rings,
};
pub use platonic::platonic;
pub use split::{SplitStep, split_step};

use crate::mesh::{Mesh, MeshError};

/// Largest number of triangles [`generate`] builds and [`plan`] accepts as a
/// budget. Bigger requests are refused before anything is allocated.
pub const MAX_TRIANGLES: u64 = 20_000_000;

/// Bytes one generated triangle and one generated vertex take in a
/// [`TriMesh`] (three `u32` indices; three `f32` coordinates).
const BYTES_PER_ELEMENT: u64 = 12;

/// The platonic solid a split or geodesic sphere starts from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Base {
    /// 4 faces, 4 vertices.
    Tetrahedron,
    /// 8 faces, 6 vertices.
    Octahedron,
    /// 20 faces, 12 vertices.
    Icosahedron,
}

impl Base {
    /// The three bases, smallest first.
    pub const ALL: [Base; 3] = [Base::Tetrahedron, Base::Octahedron, Base::Icosahedron];

    /// Number of faces `N0` of the solid: 4, 8 or 20.
    pub fn faces(self) -> u64 {
        match self {
            Base::Tetrahedron => 4,
            Base::Octahedron => 8,
            Base::Icosahedron => 20,
        }
    }

    /// Lower-case name: `"tetrahedron"`, `"octahedron"` or `"icosahedron"`.
    pub fn id(self) -> &'static str {
        match self {
            Base::Tetrahedron => "tetrahedron",
            Base::Octahedron => "octahedron",
            Base::Icosahedron => "icosahedron",
        }
    }
}

impl fmt::Display for Base {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

/// A way of tessellating the sphere (the parameter is chosen by [`plan`] or
/// given in a [`SphereSpec`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Method {
    /// A platonic solid split 1-to-4 `level` times.
    Split(Base),
    /// A platonic solid with every face cut into an `f × f` grid.
    Geodesic(Base),
    /// Latitude/longitude sphere.
    Uv,
    /// Cube face grids, normalized onto the sphere.
    NormalizedCube,
    /// Cube face grids, mapped with the spherified-cube formula.
    SpherifiedCube,
}

impl Method {
    /// Every method, in the order the command line lists them.
    pub const ALL: [Method; 9] = [
        Method::Split(Base::Tetrahedron),
        Method::Split(Base::Octahedron),
        Method::Split(Base::Icosahedron),
        Method::Uv,
        Method::Geodesic(Base::Tetrahedron),
        Method::Geodesic(Base::Octahedron),
        Method::Geodesic(Base::Icosahedron),
        Method::NormalizedCube,
        Method::SpherifiedCube,
    ];

    /// The command-line name: `"tetrahedron"`, `"octahedron"`,
    /// `"icosahedron"`, `"uv"`, `"geodesic-tetrahedron"`,
    /// `"geodesic-octahedron"`, `"geodesic-icosahedron"`, `"normalized-cube"`
    /// or `"spherified-cube"`.
    pub fn id(self) -> &'static str {
        match self {
            Method::Split(base) => base.id(),
            Method::Geodesic(Base::Tetrahedron) => "geodesic-tetrahedron",
            Method::Geodesic(Base::Octahedron) => "geodesic-octahedron",
            Method::Geodesic(Base::Icosahedron) => "geodesic-icosahedron",
            Method::Uv => "uv",
            Method::NormalizedCube => "normalized-cube",
            Method::SpherifiedCube => "spherified-cube",
        }
    }

    /// The method with the command-line name `s` (exact, lower case), or
    /// `None`.
    pub fn from_id(s: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.id() == s)
    }

    /// A short title for menus and tables.
    pub fn title(self) -> &'static str {
        match self {
            Method::Split(Base::Tetrahedron) => "Tetrahedron, split 1-to-4",
            Method::Split(Base::Octahedron) => "Octahedron, split 1-to-4",
            Method::Split(Base::Icosahedron) => "Icosahedron, split 1-to-4",
            Method::Geodesic(Base::Tetrahedron) => "Geodesic tetrahedron",
            Method::Geodesic(Base::Octahedron) => "Geodesic octahedron",
            Method::Geodesic(Base::Icosahedron) => "Geodesic icosahedron",
            Method::Uv => "UV (latitude/longitude) sphere",
            Method::NormalizedCube => "Normalized cube",
            Method::SpherifiedCube => "Spherified cube",
        }
    }

    /// Triangle count of the smallest mesh the method can make: `N0` for a
    /// split or geodesic base, 6 for a UV sphere (3 segments, 3 rings), 12
    /// for a cube.
    pub fn min_triangles(self) -> u64 {
        match self {
            Method::Split(base) | Method::Geodesic(base) => base.faces(),
            Method::Uv => 6,
            Method::NormalizedCube | Method::SpherifiedCube => 12,
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.title())
    }
}

/// A fully specified sphere mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SphereSpec {
    /// `base` split 1-to-4 `level` times (level 0 is the solid itself).
    Split {
        /// The starting solid.
        base: Base,
        /// Number of 1-to-4 steps.
        level: u32,
    },
    /// Every face of `base` cut into a triangular grid with `frequency`
    /// parts per edge (frequency 1 is the solid itself).
    Geodesic {
        /// The starting solid.
        base: Base,
        /// Parts per base edge, `f ≥ 1`.
        frequency: u32,
    },
    /// Latitude/longitude sphere.
    Uv {
        /// `n`: lines of latitude counting both poles, `n ≥ 3`.
        rings: u32,
        /// `m`: lines of longitude, `m ≥ 3`.
        segments: u32,
    },
    /// `k × k` quads per cube face (each split in two triangles), normalized
    /// onto the sphere.
    NormalizedCube {
        /// `k ≥ 1`.
        subdivisions: u32,
    },
    /// `k × k` quads per cube face (each split in two triangles), mapped with
    /// the spherified-cube formula.
    SpherifiedCube {
        /// `k ≥ 1`.
        subdivisions: u32,
    },
}

impl SphereSpec {
    /// The method this spec belongs to.
    pub fn method(&self) -> Method {
        match *self {
            SphereSpec::Split { base, .. } => Method::Split(base),
            SphereSpec::Geodesic { base, .. } => Method::Geodesic(base),
            SphereSpec::Uv { .. } => Method::Uv,
            SphereSpec::NormalizedCube { .. } => Method::NormalizedCube,
            SphereSpec::SpherifiedCube { .. } => Method::SpherifiedCube,
        }
    }

    /// The method's parameter: level, frequency, subdivisions, or for a UV
    /// sphere the number of segments `m`.
    pub fn parameter(&self) -> u32 {
        match *self {
            SphereSpec::Split { level, .. } => level,
            SphereSpec::Geodesic { frequency, .. } => frequency,
            SphereSpec::Uv { segments, .. } => segments,
            SphereSpec::NormalizedCube { subdivisions }
            | SphereSpec::SpherifiedCube { subdivisions } => subdivisions,
        }
    }

    /// A short description such as `"icosahedron, level 3"` or
    /// `"UV, 9 rings × 16 segments"`.
    pub fn label(&self) -> String {
        match *self {
            SphereSpec::Split { base, level } => format!("{base}, level {level}"),
            SphereSpec::Geodesic { base, frequency } => {
                format!("geodesic {base}, frequency {frequency}")
            }
            SphereSpec::Uv { rings, segments } => {
                format!("UV, {rings} rings × {segments} segments")
            }
            SphereSpec::NormalizedCube { subdivisions } => {
                format!("normalized cube, {subdivisions} × {subdivisions} per face")
            }
            SphereSpec::SpherifiedCube { subdivisions } => {
                format!("spherified cube, {subdivisions} × {subdivisions} per face")
            }
        }
    }

    /// Checks the parameters: frequency and cube subdivisions at least 1,
    /// UV rings and segments at least 3. (Any split level is valid here; a
    /// mesh that is too big is refused by [`generate`].)
    pub fn validate(&self) -> Result<(), TessError> {
        let at_least = |parameter: &'static str, value: u32, min: u32| {
            if value < min {
                Err(TessError::BadParameter {
                    parameter,
                    message: format!("must be at least {min} (got {value})"),
                })
            } else {
                Ok(())
            }
        };
        match *self {
            SphereSpec::Split { .. } => Ok(()),
            SphereSpec::Geodesic { frequency, .. } => at_least("frequency", frequency, 1),
            SphereSpec::Uv { rings, segments } => {
                at_least("rings", rings, 3)?;
                at_least("segments", segments, 3)
            }
            SphereSpec::NormalizedCube { subdivisions }
            | SphereSpec::SpherifiedCube { subdivisions } => {
                at_least("subdivisions", subdivisions, 1)
            }
        }
    }

    /// Number of triangles `F`, from the closed form (nothing is built).
    /// Saturates at `u64::MAX`; 0 for a spec that [`SphereSpec::validate`]
    /// refuses.
    ///
    /// # Equation
    ///
    /// * split: `F = N0·4^n` (`N0` = 4, 8, 20);
    /// * geodesic: `F = N0·f²`;
    /// * UV: `F = 2m(n − 2)` (`m` fan triangles at each pole, `2m` per band
    ///   between two inner rings, `n − 3` bands);
    /// * cubes: `F = 6·k²·2 = 12k²`.
    pub fn triangle_count(&self) -> u64 {
        if self.validate().is_err() {
            return 0;
        }
        match *self {
            SphereSpec::Split { base, level } => 4u64
                .checked_pow(level)
                .map_or(u64::MAX, |p| p.saturating_mul(base.faces())),
            SphereSpec::Geodesic { base, frequency } => {
                let f = u64::from(frequency);
                base.faces().saturating_mul(f * f)
            }
            SphereSpec::Uv { rings, segments } => {
                (2 * u64::from(segments)).saturating_mul(u64::from(rings) - 2)
            }
            SphereSpec::NormalizedCube { subdivisions }
            | SphereSpec::SpherifiedCube { subdivisions } => {
                let k = u64::from(subdivisions);
                (k * k).saturating_mul(12)
            }
        }
    }

    /// Number of vertices `V`, from the closed form. Saturates; 0 for a spec
    /// that [`SphereSpec::validate`] refuses.
    ///
    /// # Equation
    ///
    /// Every mesh here is a closed genus-0 triangle mesh, so
    /// `V = F/2 + 2`. In the methods' own terms: UV `V = m(n − 2) + 2`
    /// (one vertex per pole), cubes `V = 6k² + 2`, geodesic icosahedron
    /// `V = 10f² + 2`.
    pub fn vertex_count(&self) -> u64 {
        match self.triangle_count() {
            0 => 0,
            f => (f / 2).saturating_add(2),
        }
    }

    /// Number of edges `E`, from the closed form. Saturates; 0 for a spec
    /// that [`SphereSpec::validate`] refuses.
    ///
    /// # Equation
    ///
    /// Each triangle has three edges and each edge borders two triangles:
    /// `E = 3F/2`, so that `V − E + F = 2`.
    pub fn edge_count(&self) -> u64 {
        (self.triangle_count() / 2).saturating_mul(3)
    }

    /// Approximate memory the generated [`TriMesh`] takes, in bytes
    /// (saturating).
    ///
    /// # Equation
    ///
    /// `bytes = 12·F + 12·V` (three `u32` indices per triangle, three `f32`
    /// coordinates per vertex).
    pub fn bytes_needed(&self) -> u64 {
        self.triangle_count()
            .saturating_add(self.vertex_count())
            .saturating_mul(BYTES_PER_ELEMENT)
    }
}

/// A triangle mesh: positions and counter-clockwise (seen from outside)
/// index triples.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TriMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Triangles as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The same mesh as the crate's polygon [`Mesh`] (all faces triangles),
    /// with its checks (finite positions, indices in range, size limits).
    pub fn to_mesh(&self) -> Result<Mesh, MeshError> {
        let sizes = vec![3u32; self.triangles.len()];
        Mesh::from_flat(
            self.positions.clone(),
            &sizes,
            self.triangles.iter().flatten().copied().collect(),
        )
    }
}

/// Why a sphere could not be planned or built. Messages are written for
/// students.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum TessError {
    /// The budget is smaller than the method's smallest mesh.
    #[error(
        "a budget of {budget} triangles is too small for the {method}: its smallest mesh has \
         {minimum} triangles, so the budget must be at least {minimum}"
    )]
    BudgetTooSmall {
        /// The method asked for.
        method: Method,
        /// The budget given.
        budget: u64,
        /// The method's smallest triangle count.
        minimum: u64,
    },
    /// The budget is above [`MAX_TRIANGLES`].
    #[error(
        "a budget of {budget} triangles is more than the limit of {maximum} triangles; choose a \
         smaller budget"
    )]
    BudgetTooLarge {
        /// The budget given.
        budget: u64,
        /// The limit, [`MAX_TRIANGLES`].
        maximum: u64,
    },
    /// The mesh would have more than [`MAX_TRIANGLES`] triangles; nothing
    /// was allocated.
    #[error(
        "that sphere would have {} triangles, more than the limit of {MAX_TRIANGLES}; \
         it would need {} of memory",
        crate::units::count(*triangles),
        about_bytes(*bytes_needed)
    )]
    TooLarge {
        /// Triangles the mesh would have.
        triangles: u64,
        /// Memory it would need, in bytes.
        bytes_needed: u64,
    },
    /// A parameter is outside its range.
    #[error("{parameter} {message}")]
    BadParameter {
        /// Name of the parameter.
        parameter: &'static str,
        /// What is wrong with it, e.g. "must be at least 3 (got 2)".
        message: String,
    },
    /// A triangle of an input mesh refers to a vertex that does not exist.
    #[error(
        "triangle {triangle} refers to vertex {index}, but the mesh has only {vertex_count} \
         vertices (numbered from 0)"
    )]
    IndexOutOfRange {
        /// Index of the offending triangle.
        triangle: usize,
        /// The vertex index it uses.
        index: u32,
        /// How many vertices the mesh has.
        vertex_count: usize,
    },
}

/// "about 1.2 GB", or "more than 18 EB" when the estimate saturated.
fn about_bytes(bytes: u64) -> String {
    if bytes == u64::MAX {
        crate::units::bytes(bytes)
    } else {
        format!("about {}", crate::units::bytes(bytes))
    }
}

/// Smallest and largest radius [`generate`] and [`split_step`] accept: far
/// enough from `f32`'s limits that every promise (distinct vertices, no
/// zero-area triangle, positions on the sphere to 10⁻⁶) holds.
pub const RADIUS_RANGE: std::ops::RangeInclusive<f32> = 1e-6..=1e6;

/// Checks that `radius` is a number in [`RADIUS_RANGE`].
fn check_radius(radius: f32) -> Result<(), TessError> {
    if RADIUS_RANGE.contains(&radius) {
        Ok(())
    } else {
        Err(TessError::BadParameter {
            parameter: "radius",
            message: format!(
                "must be a number from {} to {} (got {radius})",
                RADIUS_RANGE.start(),
                RADIUS_RANGE.end()
            ),
        })
    }
}

/// Builds the triangle mesh `spec` describes on a sphere of `radius` centred
/// at the origin: counter-clockwise outward faces, no two vertices at the
/// same position, one shared vertex per UV pole, no zero-area triangles.
///
/// Refuses, before allocating anything: a spec that
/// [`SphereSpec::validate`] refuses or a radius outside [`RADIUS_RANGE`]
/// ([`TessError::BadParameter`]), and a mesh of more than
/// [`MAX_TRIANGLES`] triangles ([`TessError::TooLarge`], whose message says
/// how much memory it would need).
///
/// The vertex and triangle counts are those of
/// [`SphereSpec::vertex_count`] and [`SphereSpec::triangle_count`].
pub fn generate(spec: &SphereSpec, radius: f32) -> Result<TriMesh, TessError> {
    spec.validate()?;
    check_radius(radius)?;
    let triangles = spec.triangle_count();
    if triangles > MAX_TRIANGLES {
        return Err(TessError::TooLarge {
            triangles,
            bytes_needed: spec.bytes_needed(),
        });
    }
    let r = f64::from(radius);
    match *spec {
        SphereSpec::Split { base, level } => Ok(split::split_sphere(base, level, radius)),
        SphereSpec::Geodesic { base, frequency } => Ok(geodesic::geodesic(base, frequency, r)),
        SphereSpec::Uv { rings, segments } => Ok(uv::uv_sphere(rings, segments, r)),
        SphereSpec::NormalizedCube { subdivisions } => Ok(cube::cube_sphere(
            subdivisions,
            cube::CubeMap::Normalized,
            r,
        )),
        SphereSpec::SpherifiedCube { subdivisions } => Ok(cube::cube_sphere(
            subdivisions,
            cube::CubeMap::Spherified,
            r,
        )),
    }
}
