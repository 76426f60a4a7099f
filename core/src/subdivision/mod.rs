//! Exam part (c): interpolating subdivision on quad meshes, extraordinary
//! vertices, and Catmull–Clark for comparison.
//!
//! * [`PolyMesh`] — polygons with half-edge adjacency and the checks that a
//!   mesh is a surface ([`TopologyError`]).
//! * [`rules`] — the extraordinary-vertex rules as data ([`RuleSet`],
//!   presets exam / Kobbelt / opposite, custom tables, JSON files).
//! * [`step`] / [`subdivide`] — one or more refinement steps of
//!   [`Scheme::Interpolating`] (the 4-point tensor scheme, old vertices kept,
//!   see [`interpolating`](self#interpolating)) or [`Scheme::CatmullClark`];
//!   [`Refiner`] and [`step_into`] do the same in buffers kept between
//!   calls, for refining again and again.
//!
//! Every step makes one vertex per edge and one per face and keeps the old
//! ones (moved by Catmull–Clark, kept bit for bit by the interpolating
//! scheme); every face of `n` corners becomes `n` quads. So after the first
//! step `V' = V + E + F`, `E' = 2E + C` (C corners), `F' = C`.
//!
//! The interpolating scheme needs quads: other input is first made all-quad
//! by one linear split ([`prepare`] says when it did).
//!
//! How the 4-point stencils are completed at extraordinary and boundary
//! vertices is written at the top of `interpolating.rs` and in [`rules`].

pub mod analysis;
mod catmull_clark;
mod interpolating;
pub mod practice;
pub mod rules;
mod symbolic;
mod topology;
pub mod weights;

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::mesh::{Mesh, MeshError};
use crate::parallel::Scatter;
pub use analysis::{
    AnalysisError, LocalMatrix, RingWeights, StencilAnalysis, SweepParameter, SweepSample, analyse,
    effective_weights, local_matrix, sweep,
};
pub use rules::{
    Preset, RuleFileError, RuleSet, RulesError, Stencil, TABLE_VALENCES, ValenceRule, VertexRule,
};
pub use topology::{PolyMesh, Ring, TopologyError};
pub use weights::{FaceRule, FourPoint};

/// Largest number of faces a subdivision may produce. Requests above it are
/// refused before anything is allocated.
pub const MAX_FACES: u64 = 20_000_000;

/// Accepted range of the 4-point tension `w` (`1/16` standard; the 1-D
/// scheme is C1 for `0 < w < (√5 − 1)/8 ≈ 0.154`).
pub const TENSION_RANGE: (f64, f64) = (0.0, 0.25);

/// The standard 4-point tension, `1/16`.
pub const DEFAULT_TENSION: f64 = 1.0 / 16.0;

/// Which subdivision scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// The interpolating 4-point quad scheme with extraordinary-vertex rules.
    Interpolating,
    /// Catmull–Clark, approximating.
    CatmullClark,
}

impl Scheme {
    /// Both schemes.
    pub const ALL: [Scheme; 2] = [Scheme::Interpolating, Scheme::CatmullClark];

    /// The id used on the command line and in JSON.
    pub fn id(self) -> &'static str {
        match self {
            Scheme::Interpolating => "interpolating",
            Scheme::CatmullClark => "catmull-clark",
        }
    }

    /// A name for people.
    pub fn title(self) -> &'static str {
        match self {
            Scheme::Interpolating => "Interpolating (4-point)",
            Scheme::CatmullClark => "Catmull–Clark",
        }
    }

    /// Parses an id.
    pub fn from_id(id: &str) -> Option<Scheme> {
        Scheme::ALL.into_iter().find(|s| s.id() == id)
    }
}

/// Everything a subdivision step depends on. Serialised as
/// `{"scheme", "tension", "rules"}` (the rules as their file, validated on
/// reading; call [`Params::validate`] for the tension).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// The scheme.
    pub scheme: Scheme,
    /// The 4-point tension `w` (interpolating only).
    pub tension: f64,
    /// Extraordinary-vertex rules (interpolating only).
    pub rules: RuleSet,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            scheme: Scheme::Interpolating,
            tension: DEFAULT_TENSION,
            rules: RuleSet::default(),
        }
    }
}

impl Params {
    /// The 4-point rule with this tension.
    pub fn four_point(&self) -> FourPoint {
        FourPoint::new(self.tension)
    }

    /// Checks the tension and the rules.
    pub fn validate(&self) -> Result<(), SubdivisionError> {
        if !(self.tension.is_finite()
            && (TENSION_RANGE.0..=TENSION_RANGE.1).contains(&self.tension))
        {
            return Err(SubdivisionError::Tension(self.tension));
        }
        self.rules.validate()?;
        Ok(())
    }
}

/// Why a subdivision could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SubdivisionError {
    /// The mesh is not a surface the schemes work on.
    #[error(transparent)]
    Topology(#[from] TopologyError),
    /// The rule set is refused.
    #[error("the rule set is refused: {0}")]
    Rules(#[from] RulesError),
    /// Tension outside its range.
    #[error("the tension w = {0} is outside {lo} … {hi} (1/16 = 0.0625 is standard)", lo = TENSION_RANGE.0, hi = TENSION_RANGE.1)]
    Tension(f64),
    /// The result would be too large.
    #[error(
        "{levels} levels would make {} faces, more than the limit of {limit}; \
         use fewer levels or a smaller mesh",
        crate::units::count(*faces)
    )]
    TooLarge {
        /// Levels asked for.
        levels: u32,
        /// Faces they would need.
        faces: u64,
        /// The limit ([`MAX_FACES`]).
        limit: u64,
    },
    /// The output could not be made into a mesh (e.g. absurd custom weights
    /// pushed a position to infinity).
    #[error("the subdivided mesh is invalid: {0}")]
    Mesh(#[from] MeshError),
    /// The caller cancelled.
    #[error("cancelled")]
    Cancelled,
}

/// A mesh ready to subdivide: validated, and all-quad for the interpolating
/// scheme.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// Level 0.
    pub mesh: PolyMesh,
    /// A linear split was applied because the input was not all quads
    /// (interpolating scheme only).
    pub split: bool,
}

/// Validates `mesh` and, for the interpolating scheme, makes it all-quad by
/// one linear split when it has other faces.
pub fn prepare(mesh: &Mesh, scheme: Scheme) -> Result<Prepared, TopologyError> {
    let poly = PolyMesh::from_mesh(mesh)?;
    if scheme == Scheme::Interpolating && !poly.is_all_quads() {
        return Ok(Prepared {
            mesh: catmull_clark::linear_split(&poly),
            split: true,
        });
    }
    Ok(Prepared {
        mesh: poly,
        split: false,
    })
}

/// Faces after `levels` steps from `mesh` (saturating).
pub fn faces_after(mesh: &PolyMesh, levels: u32) -> u64 {
    if levels == 0 {
        return mesh.face_count() as u64;
    }
    let corners = mesh.half_edge_count() as u64;
    corners.saturating_mul(4u64.saturating_pow(levels - 1))
}

/// Refuses a request whose output would exceed [`MAX_FACES`].
pub fn check_size(mesh: &PolyMesh, levels: u32) -> Result<u64, SubdivisionError> {
    let faces = faces_after(mesh, levels);
    if faces > MAX_FACES {
        return Err(SubdivisionError::TooLarge {
            levels,
            faces,
            limit: MAX_FACES,
        });
    }
    Ok(faces)
}

/// One step. The interpolating scheme needs an all-quad mesh; given
/// anything else it first splits linearly (see [`prepare`]).
pub fn step(mesh: &PolyMesh, params: &Params) -> PolyMesh {
    let mut out = PolyMesh::empty();
    step_into(mesh, params, &mut out);
    out
}

/// [`step`] into `out`, whatever it held: its arrays are cleared and
/// refilled, so their capacity is reused and a step into a buffer that
/// has held a mesh this large allocates nothing for the result. The
/// result is the same, bit for bit, as [`step`]'s. (To refine several
/// levels again and again, [`Refiner`] keeps every level and the steps'
/// work space too.)
pub fn step_into(mesh: &PolyMesh, params: &Params, out: &mut PolyMesh) {
    step_with(mesh, params, out, &mut Work::default());
}

/// Work space of the steps, kept by a [`Refiner`] between calls.
#[derive(Clone, Debug, Default)]
struct Work {
    /// The interpolating step's tables of irregular vertices.
    irregular: interpolating::Scratch,
    /// Catmull–Clark's outgoing half-edges of one vertex.
    ring: Vec<u32>,
    /// What a parallel step writes by index (edge points, edge vertices'
    /// starts).
    scatter: Scatter,
    /// A mesh with other faces than quads, split linearly for the
    /// interpolating scheme.
    quads: Option<PolyMesh>,
}

/// The one implementation of a step: into `out`, with `work` as work space.
fn step_with(mesh: &PolyMesh, params: &Params, out: &mut PolyMesh, work: &mut Work) {
    match params.scheme {
        Scheme::CatmullClark => {
            let vertex = catmull_clark::VertexRules32::new(&params.rules);
            catmull_clark::step_into(mesh, &vertex, out, &mut work.ring, &mut work.scatter);
        }
        Scheme::Interpolating => {
            let mut rules = interpolating::Rules32::new(&params.rules);
            // The fast step computes in f32: the tension is taken to f32
            // first, the weights made from it in f64 and stored in f32.
            let rule = FourPoint::new(f64::from(params.tension as f32));
            if mesh.is_all_quads() {
                interpolating::step_into(
                    mesh,
                    rule,
                    &mut rules,
                    &mut work.irregular,
                    &mut work.scatter,
                    out,
                );
            } else {
                let quads = work.quads.get_or_insert_with(PolyMesh::empty);
                catmull_clark::linear_split_into(mesh, quads);
                interpolating::step_into(
                    quads,
                    rule,
                    &mut rules,
                    &mut work.irregular,
                    &mut work.scatter,
                    out,
                );
            }
        }
    }
}

/// Refines a mesh again and again without asking for new memory: the
/// arrays of every level and the steps' work space are kept between calls
/// and refilled. The subdivision topic refines again on every weight edit;
/// with a `Refiner` that costs only the arithmetic (fresh arrays of this
/// size are pages the kernel must fault in and zero each time).
///
/// Whatever was refined before (a larger mesh, more levels, the other
/// scheme), [`Refiner::subdivide`] gives the same mesh, bit for bit, as
/// the same number of [`step`]s. It holds the buffers of its last
/// subdivision (their capacity may be that of an earlier, larger mesh);
/// drop it to free them.
#[derive(Clone, Debug, Default)]
pub struct Refiner {
    /// Level `k + 1` of the last subdivision is `levels[k]`.
    levels: Vec<PolyMesh>,
    work: Work,
}

impl Refiner {
    /// A refiner with no buffers yet.
    pub fn new() -> Refiner {
        Refiner::default()
    }

    /// `base` refined `levels` times (checked as [`subdivide_levels`]
    /// checks: the parameters, then the size); `base` itself for 0.
    pub fn subdivide<'a>(
        &'a mut self,
        base: &'a PolyMesh,
        params: &Params,
        levels: u32,
    ) -> Result<&'a PolyMesh, SubdivisionError> {
        self.subdivide_with(base, params, levels, &mut |_| true)
    }

    /// [`Refiner::subdivide`], asking `keep_going(level)` after each
    /// finished level and stopping with [`SubdivisionError::Cancelled`]
    /// when it returns false.
    pub fn subdivide_with<'a>(
        &'a mut self,
        base: &'a PolyMesh,
        params: &Params,
        levels: u32,
        keep_going: &mut dyn FnMut(u32) -> bool,
    ) -> Result<&'a PolyMesh, SubdivisionError> {
        params.validate()?;
        check_size(base, levels)?;
        let n = levels as usize;
        self.levels.truncate(n);
        self.levels.resize_with(n, PolyMesh::empty);
        for level in 1..=n {
            let (done, rest) = self.levels.split_at_mut(level - 1);
            let coarse = done.last().unwrap_or(base);
            let Some(out) = rest.first_mut() else { break };
            step_with(coarse, params, out, &mut self.work);
            if !keep_going(level as u32) {
                return Err(SubdivisionError::Cancelled);
            }
        }
        Ok(self.levels.last().unwrap_or(base))
    }

    /// The finest level of the last subdivision, taken out (`None` after 0
    /// levels).
    fn take_finest(&mut self) -> Option<PolyMesh> {
        self.levels.pop()
    }
}

/// Levels 0 ..= `levels` of a subdivision; `keep_going(level)` is asked
/// after each finished level and stops the work when it returns false.
pub fn subdivide_levels(
    base: &PolyMesh,
    params: &Params,
    levels: u32,
    keep_going: &mut dyn FnMut(u32) -> bool,
) -> Result<Vec<PolyMesh>, SubdivisionError> {
    params.validate()?;
    check_size(base, levels)?;
    let mut out = Vec::with_capacity(levels as usize + 1);
    out.push(base.clone());
    for level in 1..=levels {
        let Some(last) = out.last() else { break };
        let next = step(last, params);
        out.push(next);
        if !keep_going(level) {
            return Err(SubdivisionError::Cancelled);
        }
    }
    Ok(out)
}

/// Summary of a subdivided mesh, as the command line reports it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Faces.
    pub faces: usize,
    /// Vertices.
    pub vertices: usize,
    /// Edges.
    pub edges: usize,
    /// Edges with one face.
    pub boundary_edges: usize,
    /// Interior vertices of valence ≠ 4, by valence.
    pub extraordinary: BTreeMap<usize, usize>,
}

impl Counts {
    /// Counts of `mesh`.
    pub fn of(mesh: &PolyMesh) -> Counts {
        Counts {
            faces: mesh.face_count(),
            vertices: mesh.vertex_count(),
            edges: mesh.edge_count(),
            boundary_edges: mesh.boundary_edge_count(),
            extraordinary: mesh.extraordinary_histogram(),
        }
    }
}

/// The result of [`subdivide`].
#[derive(Clone, Debug)]
pub struct Subdivision {
    /// The finest level as a plain mesh.
    pub mesh: Mesh,
    /// Its adjacency.
    pub poly: PolyMesh,
    /// A linear split made the input all-quad first.
    pub split: bool,
}

/// Validates `mesh` and subdivides it `levels` times.
pub fn subdivide(
    mesh: &Mesh,
    params: &Params,
    levels: u32,
) -> Result<Subdivision, SubdivisionError> {
    params.validate()?;
    let prepared = prepare(mesh, params.scheme)?;
    let mut refiner = Refiner::new();
    refiner.subdivide(&prepared.mesh, params, levels)?;
    let poly = refiner.take_finest().unwrap_or(prepared.mesh);
    let mesh = poly.to_mesh()?;
    Ok(Subdivision {
        mesh,
        poly,
        split: prepared.split,
    })
}

#[cfg(test)]
mod tests;
