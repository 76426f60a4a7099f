//! Files in and out, written once for every topic and command: saves go to a
//! temporary file beside the target and are renamed into place (a crash
//! mid-write never leaves half a file); meshes are written in the format
//! their name asks for; native file dialogs run on a worker thread, with the
//! work on the chosen path, so the window keeps drawing.

use std::io::Write as _;
use std::path::{Path, PathBuf};
#[cfg(not(target_arch = "wasm32"))]
use std::sync::mpsc;

use gfxlab_core::{Mesh, MeshFormat, subdivision::RuleSet};

use crate::state::link::MAX_LINK_BYTES;

/// What a file dialog offers to open or save.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// Meshes to open: glTF, GLB or OBJ.
    Mesh,
    /// A mesh to write: GLB, glTF or OBJ by the name's ending.
    MeshExport,
    /// A gfxlab rule set (.json).
    Rules,
}

impl FileKind {
    /// The dialog's filters (the browser build has no dialog yet).
    #[cfg_attr(
        target_arch = "wasm32",
        expect(dead_code, reason = "no file dialog in the browser yet")
    )]
    fn filters(self) -> &'static [(&'static str, &'static [&'static str])] {
        match self {
            Self::Mesh => &[
                ("Meshes (glTF, GLB, OBJ)", &["glb", "gltf", "obj"]),
                ("All files", &["*"]),
            ],
            Self::MeshExport => &[
                ("Binary glTF (.glb)", &["glb"]),
                ("glTF (.gltf)", &["gltf"]),
                ("Wavefront OBJ (.obj)", &["obj"]),
            ],
            Self::Rules => &[("gfxlab rules (.json)", &["json"])],
        }
    }
}

/// What a [`Dialog`] has to say this frame.
#[derive(Debug, PartialEq)]
pub enum DialogPoll<T> {
    /// The dialog is open or the work on the chosen file is running.
    Waiting,
    /// The work on the chosen file finished with this.
    Done(T),
    /// The user closed the dialog without choosing a file.
    Closed,
    /// This platform opens no file dialog (the browser build, for now): why.
    Unsupported(&'static str),
}

/// A native open or save dialog on a worker thread, followed there by the
/// work to do with the chosen path (reading, subdividing, writing).
pub struct Dialog<T> {
    #[cfg(not(target_arch = "wasm32"))]
    receiver: mpsc::Receiver<T>,
    #[cfg(target_arch = "wasm32")]
    result: std::marker::PhantomData<T>,
}

#[cfg(not(target_arch = "wasm32"))]
impl<T: Send + 'static> Dialog<T> {
    /// Ask for a file to open, then run `work` on it.
    pub fn open(
        title: &str,
        kind: FileKind,
        work: impl FnOnce(PathBuf) -> T + Send + 'static,
    ) -> Self {
        Self::spawn(Self::dialog(title, kind), false, work)
    }

    /// Ask where to save (suggesting `file_name`), then run `work` on the path.
    pub fn save(
        title: &str,
        file_name: &str,
        kind: FileKind,
        work: impl FnOnce(PathBuf) -> T + Send + 'static,
    ) -> Self {
        Self::spawn(
            Self::dialog(title, kind).set_file_name(file_name),
            true,
            work,
        )
    }

    fn dialog(title: &str, kind: FileKind) -> rfd::FileDialog {
        kind.filters().iter().fold(
            rfd::FileDialog::new().set_title(title),
            |dialog, (name, extensions)| dialog.add_filter(*name, extensions),
        )
    }

    fn spawn(
        dialog: rfd::FileDialog,
        save: bool,
        work: impl FnOnce(PathBuf) -> T + Send + 'static,
    ) -> Self {
        let (sender, receiver) = mpsc::channel();
        std::thread::spawn(move || {
            let picked = if save {
                dialog.save_file()
            } else {
                dialog.pick_file()
            };
            if let Some(path) = picked {
                // The receiver is gone when the topic was dropped; nothing to do then.
                let _ = sender.send(work(path));
            }
        });
        Self { receiver }
    }

    /// What happened since the last frame; asks for another frame while waiting.
    pub fn poll(&self, ctx: &egui::Context) -> DialogPoll<T> {
        match self.receiver.try_recv() {
            Ok(result) => DialogPoll::Done(result),
            Err(mpsc::TryRecvError::Disconnected) => DialogPoll::Closed,
            Err(mpsc::TryRecvError::Empty) => {
                ctx.request_repaint_after(std::time::Duration::from_millis(100));
                DialogPoll::Waiting
            }
        }
    }
}

/// The browser build: no dialog yet; polling says so once.
#[cfg(target_arch = "wasm32")]
impl<T: Send + 'static> Dialog<T> {
    pub fn open(_title: &str, _kind: FileKind, _work: impl FnOnce(PathBuf) -> T) -> Self {
        Self {
            result: std::marker::PhantomData,
        }
    }

    pub fn save(
        title: &str,
        _file_name: &str,
        kind: FileKind,
        work: impl FnOnce(PathBuf) -> T,
    ) -> Self {
        Self::open(title, kind, work)
    }

    pub fn poll(&self, _ctx: &egui::Context) -> DialogPoll<T> {
        DialogPoll::Unsupported(
            "Opening and saving files is not in the browser version yet; use the \
             desktop app or the command line for files.",
        )
    }
}

/// The mesh format `path`'s name asks for, or why there is none.
pub fn mesh_format(path: &Path) -> Result<MeshFormat, String> {
    let name = path.display().to_string();
    MeshFormat::detect(&name, &[])
        .ok_or_else(|| format!("{name}: the file name must end in .glb, .gltf or .obj"))
}

/// Write `mesh` to `path` atomically in `format`.
pub fn write_mesh(mesh: &Mesh, format: MeshFormat, path: &Path) -> Result<(), String> {
    let bytes = gfxlab_core::io::encode_mesh(mesh, format);
    write_atomically(path, &bytes).map_err(|e| format!("could not write {}: {e}", path.display()))
}

/// Read a rule-set file (at most 1 MiB), refusing anything corrupt.
pub fn read_rules(path: &Path) -> Result<RuleSet, String> {
    RuleSet::read_file(path).map_err(|e| format!("cannot open {}: {e}", path.display()))
}

/// Write `rules` to `path` atomically.
pub fn save_rules(rules: &RuleSet, path: &Path) -> Result<String, String> {
    write_atomically(path, rules.to_json().as_bytes())
        .map_err(|e| format!("could not write {}: {e}", path.display()))?;
    Ok(format!("Saved the rules to {}.", path.display()))
}

/// Write to a temporary file beside `path`, then rename it into place, so a
/// crash mid-write never leaves half a file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path.file_name().ok_or_else(|| {
        std::io::Error::new(std::io::ErrorKind::InvalidInput, "the path names no file")
    })?;
    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(name);
    temp_name.push(format!(".{}.tmp", std::process::id()));
    let temp = dir.join(temp_name);
    let result = (|| {
        let mut file = std::fs::File::create(&temp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&temp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

/// The text of a link given on the command line: the contents of the file
/// it names if there is one (at most [`MAX_LINK_BYTES`]), otherwise itself.
pub fn read_link_text(arg: &str) -> Result<String, String> {
    let path = Path::new(arg.trim());
    if !path.is_file() {
        return Ok(arg.to_owned());
    }
    let size = std::fs::metadata(path).map_or(0, |m| m.len());
    if size > MAX_LINK_BYTES as u64 {
        return Err(format!(
            "{} is {size} bytes; a file holding a link is at most {MAX_LINK_BYTES}",
            path.display()
        ));
    }
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("gfxlab-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join("out.bin");
        write_atomically(&path, b"first").expect("write");
        write_atomically(&path, b"second").expect("write");
        assert_eq!(std::fs::read(&path).expect("read"), b"second");
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .expect("list")
            .filter_map(Result::ok)
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
        std::fs::remove_dir_all(&dir).expect("clean up");
    }
}
