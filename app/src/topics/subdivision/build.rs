//! The subdivision topic's surfaces: built on the UI thread up to
//! [`SYNC_FACES`](super::SYNC_FACES) faces, above that on a worker a level at
//! a time with progress and cancel.

use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

use gfxlab_core::Mesh;
use gfxlab_core::subdivision::{self, Params, Refiner, faces_after, prepare};
use glam::Vec3;

use super::{SYNC_FACES, SubdivisionTopic};
use crate::notices::plain;
use crate::viewport::scene::next_mesh_key;
use crate::worker::Checkpoint;

/// One computed surface, ready to draw.
pub struct Built {
    pub params: Params,
    pub level: u32,
    pub faces: usize,
    pub vertices: usize,
    pub edges: usize,
    /// The mesh to draw.
    pub mesh: Option<Arc<Mesh>>,
    pub key: u64,
    /// Extraordinary vertices (interior, valence ≠ 4): position on the
    /// shown level and valence.
    pub extraordinary: Vec<(Vec3, usize)>,
    /// Control net (level 0, after any linear split).
    pub net: Vec<[Vec3; 2]>,
    /// The input was split linearly into quads first.
    pub split: bool,
}

/// Inputs a surface is built for, to know when to rebuild.
#[derive(Clone, PartialEq)]
pub(super) struct BuildKey {
    pub(super) input: u64,
    pub(super) params: Params,
    pub(super) level: u32,
}

/// A background build: the input mesh, the parameters and the level.
pub(super) type Request = (Mesh, Params, u32);

/// Subdivide `mesh` in `refiner`'s buffers (kept by the caller between
/// builds, on the UI thread) and prepare what the view draws.
pub(super) fn build_with(
    refiner: &mut Refiner,
    mesh: &Mesh,
    params: &Params,
    level: u32,
) -> Result<Built, String> {
    let prepared = prepare(mesh, params.scheme).map_err(|e| plain(&e.into()))?;
    let base = &prepared.mesh;
    let last = refiner
        .subdivide(base, params, level)
        .map_err(|e| plain(&e))?;
    finish_built(base, last, prepared.split, params, level)
}

/// The background build: the same levels as [`build_with`] (bit for bit:
/// one [`subdivision::step`] each, in fresh buffers, so that the largest
/// surface's memory is not kept after it is shown), pausing after each
/// level (`progress` counts them) and stopping when a newer request
/// overtook it.
pub(super) async fn build_in_background(
    mesh: &Mesh,
    params: &Params,
    level: u32,
    checkpoint: &Checkpoint,
    progress: &AtomicU32,
) -> Result<Built, String> {
    let prepared = prepare(mesh, params.scheme).map_err(|e| plain(&e.into()))?;
    let base = &prepared.mesh;
    params.validate().map_err(|e| plain(&e))?;
    subdivision::check_size(base, level).map_err(|e| plain(&e))?;
    let mut last = None;
    for done in 1..=level {
        let next = subdivision::step(last.as_ref().unwrap_or(base), params);
        last = Some(next);
        progress.store(done, Ordering::Relaxed);
        if checkpoint.pause().await {
            return Err(plain(&subdivision::SubdivisionError::Cancelled));
        }
    }
    finish_built(
        base,
        last.as_ref().unwrap_or(base),
        prepared.split,
        params,
        level,
    )
}

/// What the view draws of `last`, level `level` of `base`.
fn finish_built(
    base: &subdivision::PolyMesh,
    last: &subdivision::PolyMesh,
    split: bool,
    params: &Params,
    level: u32,
) -> Result<Built, String> {
    let net = base
        .edge_segments()
        .into_iter()
        .filter_map(|[a, b]| {
            Some([
                *base.positions().get(a as usize)?,
                *base.positions().get(b as usize)?,
            ])
        })
        .collect();
    let extraordinary = base
        .extraordinary_vertices()
        .into_iter()
        .filter_map(|(v, n)| Some((*last.positions().get(v as usize)?, n)))
        .collect();
    let mesh = Some(Arc::new(last.to_mesh().map_err(|e| plain(&e.into()))?));
    Ok(Built {
        params: params.clone(),
        level,
        faces: last.face_count(),
        vertices: last.vertex_count(),
        edges: last.edge_count(),
        mesh,
        key: next_mesh_key(),
        extraordinary,
        net,
        split,
    })
}

/// Faces a build will make (0 when the mesh cannot be subdivided; the build
/// then reports why at once).
pub(super) fn planned(mesh: &Mesh, key: &BuildKey) -> u64 {
    prepare(mesh, key.params.scheme).map_or(0, |p| faces_after(&p.mesh, key.level))
}

impl SubdivisionTopic {
    /// True while a heavy level is computed in the background.
    pub fn is_busy(&self) -> bool {
        self.building.is_some()
    }

    /// How many background builds have started; requests replaced before
    /// the worker reached them are skipped and not counted.
    pub fn builds_started(&self) -> u64 {
        self.worker.builds_started()
    }

    /// Finished levels of the background build and its target level.
    pub fn progress(&self) -> Option<(u32, u32)> {
        self.building.as_ref().map(|key| {
            (
                self.progress.load(Ordering::Relaxed).min(key.level),
                key.level,
            )
        })
    }

    /// Stops the background build (at its next level). The surface on
    /// screen stays, and nothing more is asked for these settings.
    pub fn cancel_job(&mut self) {
        if let Some(key) = self.building.take() {
            self.worker.cancel();
            self.cancelled = Some(key.level);
            self.built_for = Some(key);
        }
    }

    /// Faces the current settings will produce.
    pub fn planned_faces(&self) -> Option<u64> {
        let prepared = prepare(&self.input.mesh, self.state.params.scheme).ok()?;
        Some(faces_after(&prepared.mesh, self.state.level))
    }

    pub(super) fn start_build(&mut self, ctx: &egui::Context, key: BuildKey) {
        self.cancelled = None;
        if let Err(e) = key.params.validate() {
            self.build_error = Some(plain(&e));
            self.built_for = Some(key);
            return;
        }
        if planned(&self.input.mesh, &key) <= SYNC_FACES {
            self.worker.cancel();
            self.building = None;
            let result = build_with(&mut self.refiner, &self.input.mesh, &key.params, key.level);
            self.finish(result);
            self.built_for = Some(key);
            return;
        }
        // A build still running is replaced: the worker tells it to stop.
        self.progress.store(0, Ordering::Relaxed);
        let request = (self.input.mesh.clone(), key.params.clone(), key.level);
        match self.worker.submit(request, Some(ctx)) {
            Ok(()) => self.building = Some(key),
            Err(error) => {
                self.building = None;
                self.build_error = Some(format!("The surface could not be built: {error}."));
                self.built_for = Some(key);
            }
        }
        ctx.request_repaint_after(std::time::Duration::from_millis(50));
    }

    pub(super) fn poll_job(&mut self, ctx: &egui::Context) {
        if self.building.is_none() {
            return;
        }
        match self.worker.poll() {
            Some(Ok(result)) => {
                self.built_for = self.building.take();
                self.finish(result);
            }
            Some(Err(error)) => {
                // Not asked again for these settings: the thread is gone.
                self.built_for = self.building.take();
                self.build_error = Some(format!("The surface could not be built: {error}."));
            }
            None => ctx.request_repaint_after(std::time::Duration::from_millis(50)),
        }
    }

    fn finish(&mut self, result: Result<Built, String>) {
        match result {
            Ok(built) => {
                self.built = Some(built);
                self.build_error = None;
            }
            Err(message) => self.build_error = Some(message),
        }
    }
}
