//! Opening meshes: which topic a mesh goes to, files read on the UI thread
//! or in the background, the open dialog, dropped files (paths on the
//! desktop, bytes in the browser) and built-in meshes.

use std::path::PathBuf;
use std::sync::mpsc;

use gfxlab_core::Mesh;

use super::{GfxApp, Loading, SYNC_LOAD_LIMIT};
use crate::files::{Chosen, Dialog, DialogPoll, FileKind};
use crate::meshes::{self, MeshSource};

impl GfxApp {
    /// Where an opened mesh goes: the topic on screen when it shows meshes,
    /// otherwise the first topic in the list that does (the mesh viewer),
    /// which then comes on screen.
    pub(super) fn mesh_topic(&mut self) -> usize {
        if self.current_topic_mut().meshes().is_some() {
            return self.current;
        }
        let index = self
            .topics
            .iter_mut()
            .position(|topic| topic.meshes().is_some())
            .expect("the registry holds a topic that shows meshes (the mesh viewer)");
        self.current = index;
        index
    }

    pub(super) fn show_mesh(&mut self, topic: usize, source: MeshSource, mesh: Mesh) {
        if let Some(target) = self.topics.get_mut(topic).and_then(|t| t.meshes()) {
            target.show_mesh(source, mesh);
        }
    }

    /// Shows a mesh, with a notice of what of its file was left out.
    fn show_noted_mesh(
        &mut self,
        topic: usize,
        source: MeshSource,
        mesh: Mesh,
        note: Option<String>,
    ) {
        self.show_mesh(topic, source, mesh);
        if let Some(note) = note {
            self.notices.info(note);
        }
    }

    /// Open a mesh file (small files at once, large ones in the background)
    /// in the topic on screen when it shows meshes, otherwise in the mesh
    /// viewer. A failure leaves the current mesh as it was.
    pub fn open_path(&mut self, path: PathBuf) {
        let topic = self.mesh_topic();
        let size = std::fs::metadata(&path).map_or(0, |m| m.len());
        if size <= SYNC_LOAD_LIMIT {
            let source = MeshSource::File(path);
            match meshes::load_source_noting(&source) {
                Ok((mesh, note)) => self.show_noted_mesh(topic, source, mesh, note),
                Err(message) => self.notices.error(message),
            }
            return;
        }
        let (sender, receiver) = mpsc::channel();
        let worker_path = path.clone();
        std::thread::spawn(move || {
            let result = meshes::load_source_noting(&MeshSource::File(worker_path));
            // The receiver is gone when the user cancelled; nothing to do then.
            let _ = sender.send(result);
        });
        self.loading = Some(Loading {
            path,
            topic,
            receiver,
        });
    }

    /// Open a built-in mesh, as [`GfxApp::open_path`] opens a file.
    pub fn open_asset(&mut self, id: &str) {
        let topic = self.mesh_topic();
        let source = MeshSource::Asset(id.to_owned());
        match meshes::load_source(&source) {
            Ok(mesh) => self.show_mesh(topic, source, mesh),
            Err(message) => self.notices.error(message),
        }
    }

    pub(super) fn start_open_dialog(&mut self) {
        if self.open_dialog.is_some() || self.loading.is_some() {
            return;
        }
        self.open_dialog = Some(Dialog::open("Open a mesh", FileKind::Mesh, |chosen| chosen));
    }

    pub(super) fn poll_background(&mut self, ctx: &egui::Context) {
        #[cfg(target_arch = "wasm32")]
        if let Some(receiver) = self.dropped.take() {
            match receiver.try_recv() {
                Ok((topic, name, bytes)) => self.open_dropped(topic, name, bytes),
                Err(mpsc::TryRecvError::Empty) => self.dropped = Some(receiver),
                Err(mpsc::TryRecvError::Disconnected) => {}
            }
        }
        if let Some(mut dialog) = self.open_dialog.take() {
            match dialog.poll(ctx) {
                #[cfg(not(target_arch = "wasm32"))]
                DialogPoll::Done(Chosen::Path(path)) => self.open_path(path),
                #[cfg(target_arch = "wasm32")]
                DialogPoll::Done(Chosen::Bytes { name, bytes }) => {
                    let topic = self.mesh_topic();
                    self.open_dropped(topic, name, Ok(bytes));
                }
                DialogPoll::Closed => {}
                DialogPoll::Waiting => self.open_dialog = Some(dialog),
            }
        }
        let Some(loading) = self.loading.take() else {
            return;
        };
        match loading.receiver.try_recv() {
            Ok(Ok((mesh, note))) => {
                self.show_noted_mesh(loading.topic, MeshSource::File(loading.path), mesh, note);
            }
            Ok(Err(message)) => self.notices.error(message),
            Err(mpsc::TryRecvError::Disconnected) => self.notices.error(format!(
                "Loading {} stopped unexpectedly; the current mesh is unchanged.",
                loading.path.display()
            )),
            Err(mpsc::TryRecvError::Empty) => {
                self.loading = Some(loading);
                ctx.request_repaint_after(std::time::Duration::from_millis(50));
            }
        }
    }

    pub(super) fn handle_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        // One mesh is shown at a time: the last file dropped wins.
        let Some(file) = dropped.into_iter().last() else {
            return;
        };
        let path = file.path().to_path_buf();
        if path.is_file() {
            self.open_path(path);
            return;
        }
        let name = path.file_name().map_or_else(
            || "the dropped file".to_owned(),
            |n| n.to_string_lossy().into_owned(),
        );
        let topic = self.mesh_topic();
        #[cfg(not(target_arch = "wasm32"))]
        self.open_dropped(topic, name, file.bytes());
        #[cfg(target_arch = "wasm32")]
        {
            // The browser reads a dropped file asynchronously; its bytes
            // arrive in a later frame (`poll_background`).
            let (sender, receiver) = mpsc::channel();
            let ctx = ctx.clone();
            wasm_bindgen_futures::spawn_local(async move {
                let bytes = file.bytes_async().await;
                // The receiver is gone when another file was dropped since.
                let _ = sender.send((topic, name, bytes));
                ctx.request_repaint();
            });
            self.dropped = Some(receiver);
        }
    }

    /// Show a dropped file's bytes (or why they could not be read).
    pub(super) fn open_dropped(
        &mut self,
        topic: usize,
        name: String,
        bytes: Result<Vec<u8>, String>,
    ) {
        match bytes {
            Ok(bytes) => match meshes::load_bytes_noting(&name, &bytes) {
                Ok((mesh, note)) => {
                    self.show_noted_mesh(topic, MeshSource::Dropped(name), mesh, note);
                }
                Err(message) => self.notices.error(message),
            },
            Err(reason) => self.notices.error(format!("cannot open {name}: {reason}")),
        }
    }
}
