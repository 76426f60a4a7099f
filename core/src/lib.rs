//! # gfxlab-core
//!
//! The maths and geometry behind **gfxlab**, a desktop app for learning
//! computer graphics. Nothing here knows about the GUI: every computation the
//! app shows can be tested on its own.
//!
//! * [`mesh`] — the polygon [`Mesh`] (triangles, quads and n-gons kept as
//!   they are), normals, edges and fan triangulation.
//! * [`stats`] — [`MeshStats`]: counts, boundary and non-manifold edges,
//!   Euler characteristic and the valence histogram.
//! * [`io`] — import of glTF (`.gltf`, `.glb`) and Wavefront OBJ files with
//!   strict checks on untrusted input, and export to GLB.
//! * [`shapes`] — generated teaching meshes (cube, torus, grid, patches
//!   around extraordinary vertices, a quad sphere).
//! * [`assets`] — the built-in meshes shipped inside the app.
//! * [`ray_sphere`] — exam part (a): ray–sphere intersection, two solvers in two precisions.
//! * [`tessellation`] — exam part (b): spheres to a triangle budget, and their error measures.
//! * [`subdivision`] — exam part (c): interpolating 4-point quad subdivision with
//!   extraordinary-vertex rules as data, and Catmull–Clark.
//! * [`practice`] — exam-style questions drawn from the three parts, their
//!   worked answers step by step, and grading of a student's numbers.
//! * [`units`] — counts and byte sizes as messages write them.
//! * [`parallel`] — how the heavy steps use every core, with the same bits
//!   as on one.
//!
//! Conventions: right-handed coordinates, Y up, counter-clockwise front faces.

// No panics on any input: `unwrap` is denied workspace-wide; here `expect`
// and indexing that can go out of range are denied too (tests may use them,
// see clippy.toml). The few hot loops that index by validated topology say
// why in a module-level `allow` with its reason.
#![deny(clippy::expect_used, clippy::indexing_slicing)]

pub mod assets;
pub mod io;
pub mod mesh;
pub mod parallel;
pub mod practice;
pub mod ray_sphere;
pub mod shapes;
pub mod stats;
pub mod subdivision;
pub mod tessellation;
pub mod units;

pub use io::{
    ImportError, Imported, MeshFormat, load_mesh_bytes, load_mesh_bytes_noting, load_mesh_file,
    load_mesh_file_noting,
};
pub use mesh::{Aabb, Mesh, MeshError};
pub use stats::MeshStats;
