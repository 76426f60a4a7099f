//! Files in and out, written once for every topic and command: saves go to a
//! temporary file beside the target and are renamed into place (a crash
//! mid-write never leaves half a file); meshes are written in the format
//! their name asks for; file dialogs (native ones on a worker thread, the
//! browser's as a task of the page) are followed by the work on the chosen
//! file, so the window keeps drawing.

use std::io::Write as _;
use std::path::Path;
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
    /// A figure as a picture (.png).
    FigurePng,
    /// A figure as vectors (.svg).
    FigureSvg,
}

impl FileKind {
    /// The dialog's filters.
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
            Self::FigurePng => &[("PNG picture (.png)", &["png"])],
            Self::FigureSvg => &[("SVG vectors (.svg)", &["svg"])],
        }
    }

    /// The endings the in-app dialog lists (all the filters' but "*").
    #[cfg(not(target_arch = "wasm32"))]
    fn endings(self) -> Vec<&'static str> {
        self.filters()
            .iter()
            .flat_map(|(_, endings)| endings.iter().copied())
            .filter(|e| *e != "*")
            .collect()
    }
}

/// A file the user chose to open: on the desktop its path (the work reads
/// it, so large files and glTF's side files are read where they are), in
/// the browser its name and the bytes the page was given.
#[derive(Debug)]
pub enum Chosen {
    #[cfg(not(target_arch = "wasm32"))]
    Path(std::path::PathBuf),
    #[cfg(target_arch = "wasm32")]
    Bytes { name: String, bytes: Vec<u8> },
}

impl Chosen {
    /// The name to show in messages.
    pub fn name(&self) -> String {
        match self {
            #[cfg(not(target_arch = "wasm32"))]
            Self::Path(path) => path.display().to_string(),
            #[cfg(target_arch = "wasm32")]
            Self::Bytes { name, .. } => name.clone(),
        }
    }

    /// Read it as a rule set (at most 1 MiB), refusing anything corrupt.
    pub fn read_rules(&self) -> Result<RuleSet, String> {
        match self {
            #[cfg(not(target_arch = "wasm32"))]
            Self::Path(path) => read_rules(path),
            #[cfg(target_arch = "wasm32")]
            Self::Bytes { name, bytes } => {
                RuleSet::from_bytes(bytes).map_err(|e| format!("cannot open {name}: {e}"))
            }
        }
    }
}

/// A file's contents made for saving, and what they are, for the notice
/// ("level 2 (96 quads)").
pub struct Encoded {
    pub bytes: Vec<u8>,
    pub what: String,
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
}

/// An open or save dialog, then the work on the chosen file, away from the
/// frame: on the desktop the native dialog and the work run on a worker
/// thread; in the browser rfd's dialog (the page's file picker; a saved file
/// is a download) runs as a task of the page, so the app keeps drawing.
pub struct Dialog<T> {
    receiver: mpsc::Receiver<Answer<T>>,
    #[cfg(target_arch = "wasm32")]
    card: page::Card,
    /// The in-app dialog, when the native one could not be shown.
    #[cfg(not(target_arch = "wasm32"))]
    builtin: Option<builtin::Builtin<T>>,
}

/// What a dialog's job sends back.
enum Answer<T> {
    /// The work on the chosen file is done.
    Done(T),
    /// The native dialog could not be shown (it answered at once, as rfd
    /// does without an xdg-desktop-portal); the in-app dialog is to ask,
    /// then this work runs on the path it gives.
    #[cfg(not(target_arch = "wasm32"))]
    Unshown(builtin::Ask, builtin::Work<T>),
}

impl<T: Send + 'static> Dialog<T> {
    /// What happened since the last frame; asks for another frame while waiting.
    pub fn poll(&mut self, ctx: &egui::Context) -> DialogPoll<T> {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(builtin) = &mut self.builtin {
            return match builtin.show(ctx) {
                builtin::Shown::Open => DialogPoll::Waiting,
                builtin::Shown::Closed => DialogPoll::Closed,
                builtin::Shown::Chosen(path, work) => {
                    self.builtin = None;
                    self.receiver = spawn_answer(move || Some(Answer::Done(work(path))));
                    ctx.request_repaint();
                    DialogPoll::Waiting
                }
            };
        }
        match self.receiver.try_recv() {
            #[cfg(not(target_arch = "wasm32"))]
            Ok(Answer::Unshown(ask, work)) => {
                self.builtin = Some(builtin::Builtin::new(ask, work));
                ctx.request_repaint();
                DialogPoll::Waiting
            }
            Ok(Answer::Done(result)) => {
                #[cfg(target_arch = "wasm32")]
                page::focus_the_app();
                DialogPoll::Done(result)
            }
            Err(mpsc::TryRecvError::Disconnected) => {
                #[cfg(target_arch = "wasm32")]
                page::focus_the_app();
                DialogPoll::Closed
            }
            #[cfg(target_arch = "wasm32")]
            Err(mpsc::TryRecvError::Empty) if self.card.cancelled() => {
                page::focus_the_app();
                DialogPoll::Closed
            }
            Err(mpsc::TryRecvError::Empty) => {
                ctx.request_repaint_after(std::time::Duration::from_millis(100));
                DialogPoll::Waiting
            }
        }
    }
}

impl<T: From<Result<String, String>> + Send + 'static> Dialog<T> {
    /// Ask where to save (suggesting `file_name`), make the file's bytes
    /// with `encode` (given the chosen name, whose ending picks a mesh
    /// format), and write them: atomically to the chosen path on the
    /// desktop, as a download in the browser. Done with the notice's text
    /// (or why it failed).
    pub fn save(
        title: &str,
        file_name: &str,
        kind: FileKind,
        encode: impl FnOnce(&str) -> Result<Encoded, String> + Send + 'static,
    ) -> Self {
        let dialog = dialog(title, kind).set_file_name(file_name);
        #[cfg(not(target_arch = "wasm32"))]
        return Self::spawn(save_job(
            dialog,
            builtin::Ask::Save {
                title: title.to_owned(),
                endings: kind.endings(),
                file_name: file_name.to_owned(),
            },
            encode,
            T::from,
        ));
        #[cfg(target_arch = "wasm32")]
        Self::spawn(|answered| save_job(dialog, file_name.to_owned(), encode, T::from, answered))
    }
}

/// The desktop's save: the dialog, then the bytes written to the path.
#[cfg(not(target_arch = "wasm32"))]
fn save_job<T: Send + 'static>(
    dialog: rfd::FileDialog,
    ask: builtin::Ask,
    encode: impl FnOnce(&str) -> Result<Encoded, String> + Send + 'static,
    done: impl FnOnce(Result<String, String>) -> T + Send + 'static,
) -> impl FnOnce() -> Option<Answer<T>> + Send + 'static {
    let work = move |path: std::path::PathBuf| {
        let write = || {
            let Encoded { bytes, what } = encode(&path.display().to_string())?;
            write_atomically(&path, &bytes)
                .map_err(|e| format!("could not write {}: {e}", path.display()))?;
            Ok(format!("Saved {what} to {}.", path.display()))
        };
        done(write())
    };
    move || builtin::native_then(ask, work, || dialog.save_file())
}

/// The browser's save: the bytes made first, then rfd's download card.
#[cfg(target_arch = "wasm32")]
async fn save_job<T>(
    dialog: rfd::AsyncFileDialog,
    name: String,
    encode: impl FnOnce(&str) -> Result<Encoded, String> + 'static,
    done: impl FnOnce(Result<String, String>) -> T + 'static,
    answered: std::rc::Rc<std::cell::Cell<bool>>,
) -> Option<T> {
    let handle = dialog.save_file().await?;
    let write = async {
        let Encoded { bytes, what } = encode(&name)?;
        // The card with the download link is on the page until this returns.
        let written = handle.write(&bytes).await;
        answered.set(true);
        written.map_err(|e| format!("could not save {name}: {e}"))?;
        Ok(format!("Saved {what} as {name} (a download)."))
    };
    Some(done(write.await))
}

#[cfg(not(target_arch = "wasm32"))]
fn dialog(title: &str, kind: FileKind) -> rfd::FileDialog {
    kind.filters().iter().fold(
        rfd::FileDialog::new().set_title(title),
        |dialog, (name, extensions)| dialog.add_filter(*name, extensions),
    )
}

#[cfg(target_arch = "wasm32")]
fn dialog(title: &str, kind: FileKind) -> rfd::AsyncFileDialog {
    kind.filters().iter().fold(
        rfd::AsyncFileDialog::new().set_title(title),
        |dialog, (name, extensions)| dialog.add_filter(*name, extensions),
    )
}

#[cfg(not(target_arch = "wasm32"))]
impl<T: Send + 'static> Dialog<T> {
    /// Ask for a file to open, then run `work` on it.
    pub fn open(
        title: &str,
        kind: FileKind,
        work: impl FnOnce(Chosen) -> T + Send + 'static,
    ) -> Self {
        let dialog = dialog(title, kind);
        let ask = builtin::Ask::Open {
            title: title.to_owned(),
            endings: kind.endings(),
        };
        Self::spawn(move || {
            builtin::native_then(
                ask,
                move |path| work(Chosen::Path(path)),
                || dialog.pick_file(),
            )
        })
    }

    /// Run `job` on a worker thread; `None` is a dialog closed unanswered.
    fn spawn(job: impl FnOnce() -> Option<Answer<T>> + Send + 'static) -> Self {
        Self {
            receiver: spawn_answer(job),
            builtin: None,
        }
    }
}

/// Runs `job` on a worker thread and hands over its answer, if any.
#[cfg(not(target_arch = "wasm32"))]
fn spawn_answer<T: Send + 'static>(
    job: impl FnOnce() -> Option<Answer<T>> + Send + 'static,
) -> mpsc::Receiver<Answer<T>> {
    let (sender, receiver) = mpsc::channel();
    std::thread::spawn(move || {
        if let Some(answer) = job() {
            // The receiver is gone when the topic was dropped; nothing to do then.
            let _ = sender.send(answer);
        }
    });
    receiver
}

/// The in-app file dialog ([`crate::file_picker`]), for when the native one cannot be
/// shown: on Linux without an xdg-desktop-portal rfd answers at once with
/// nothing, so a dialog that answered faster than anyone could press Cancel
/// was never on screen. `GFXLAB_FILE_DIALOG=builtin` (or [`prefer_builtin`])
/// always uses it.
#[cfg(not(target_arch = "wasm32"))]
pub mod builtin {
    use std::path::PathBuf;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    use super::Answer;
    use crate::file_picker::{FilePicker, Mode, Outcome};

    /// A native dialog that answers sooner than this was not shown.
    pub const UNSHOWN_WITHIN: Duration = Duration::from_millis(250);

    /// The work on the chosen path.
    pub type Work<T> = Box<dyn FnOnce(PathBuf) -> T + Send>;

    static PREFERRED: AtomicBool = AtomicBool::new(false);

    /// Always use the in-app dialog (`true`), or the native one first.
    pub fn prefer_builtin(yes: bool) {
        PREFERRED.store(yes, Ordering::Relaxed);
    }

    fn preferred() -> bool {
        PREFERRED.load(Ordering::Relaxed)
            || std::env::var("GFXLAB_FILE_DIALOG").is_ok_and(|v| v.trim() == "builtin")
    }

    /// What the in-app dialog asks for: its title, the endings of the
    /// files it lists, and for a save the name it suggests.
    #[derive(Clone, Debug)]
    pub enum Ask {
        Open {
            title: String,
            endings: Vec<&'static str>,
        },
        Save {
            title: String,
            endings: Vec<&'static str>,
            file_name: String,
        },
    }

    /// On the job's thread: the native dialog (unless the in-app one is
    /// preferred), then the work on its path; the in-app dialog's turn when
    /// the native one was not shown; nothing when it was cancelled.
    pub(super) fn native_then<T: Send + 'static>(
        ask: Ask,
        work: impl FnOnce(PathBuf) -> T + Send + 'static,
        native: impl FnOnce() -> Option<PathBuf>,
    ) -> Option<Answer<T>> {
        if !preferred() {
            let asked = Instant::now();
            if let Some(path) = native() {
                return Some(Answer::Done(work(path)));
            }
            if asked.elapsed() >= UNSHOWN_WITHIN {
                // Shown, and cancelled.
                return None;
            }
        }
        Some(Answer::Unshown(ask, Box::new(work)))
    }

    /// The in-app dialog on screen, and the work waiting for its path.
    pub struct Builtin<T> {
        picker: FilePicker,
        work: Option<Work<T>>,
    }

    /// What the in-app dialog did this frame.
    pub enum Shown<T> {
        Open,
        Closed,
        Chosen(PathBuf, Work<T>),
    }

    impl<T> Builtin<T> {
        pub fn new(ask: Ask, work: Work<T>) -> Self {
            let start = std::env::current_dir().unwrap_or_default();
            let picker = match ask {
                Ask::Open { title, endings } => {
                    FilePicker::new(Mode::Open, &title, &endings, start, "")
                }
                Ask::Save {
                    title,
                    endings,
                    file_name,
                } => FilePicker::new(Mode::Save, &title, &endings, start, &file_name),
            };
            Self {
                picker,
                work: Some(work),
            }
        }

        pub fn show(&mut self, ctx: &egui::Context) -> Shown<T> {
            match self.picker.show(ctx) {
                Outcome::Open => Shown::Open,
                Outcome::Cancelled => Shown::Closed,
                Outcome::Chosen(path) => match self.work.take() {
                    Some(work) => Shown::Chosen(path, work),
                    None => Shown::Closed,
                },
            }
        }
    }
}

#[cfg(target_arch = "wasm32")]
impl<T: 'static> Dialog<T> {
    /// Ask for a file to open (the page's file picker), read it, then run
    /// `work` on it.
    pub fn open(title: &str, kind: FileKind, work: impl FnOnce(Chosen) -> T + 'static) -> Self {
        let dialog = dialog(title, kind);
        Self::spawn(|answered| async move {
            let handle = dialog.pick_file().await;
            answered.set(true);
            let handle = handle?;
            let name = handle.file_name();
            let bytes = handle.read().await;
            Some(work(Chosen::Bytes { name, bytes }))
        })
    }

    /// Run the job as a task of the page; `None` is a dialog closed
    /// unanswered. The job sets its flag once the dialog's card answered.
    fn spawn<F: std::future::Future<Output = Option<T>> + 'static>(
        job: impl FnOnce(std::rc::Rc<std::cell::Cell<bool>>) -> F,
    ) -> Self {
        let (sender, receiver) = mpsc::channel();
        let card = page::Card::default();
        let job = job(std::rc::Rc::clone(&card.answered));
        wasm_bindgen_futures::spawn_local(async move {
            if let Some(result) = job.await {
                let _ = sender.send(Answer::Done(result));
            }
        });
        Self { receiver, card }
    }
}

/// The card rfd (0.15) puts on the page for a dialog. Its Cancel button only
/// takes the card off the page: the dialog's future never answers. So a
/// dialog whose card is gone before it answered was cancelled, once the card
/// was seen or has had time to come up (a Cancel faster than the app's next
/// look at the page is still seen as one).
#[cfg(target_arch = "wasm32")]
mod page {
    use std::cell::Cell;
    use std::rc::Rc;

    /// The id rfd gives the card's overlay.
    const OVERLAY_ID: &str = "rfd-overlay";

    /// How long rfd may take to put its card on the page: it does so when
    /// the dialog's task first runs, within a frame of the dialog opening.
    const COMES_UP_WITHIN: std::time::Duration = std::time::Duration::from_millis(300);

    pub struct Card {
        /// Set by the dialog's task once the card answered (OK, a file, a
        /// download).
        pub answered: Rc<Cell<bool>>,
        /// The card has been on the page.
        seen: Cell<bool>,
        /// When the dialog was opened.
        opened: web_time::Instant,
    }

    impl Default for Card {
        fn default() -> Self {
            Self {
                answered: Rc::default(),
                seen: Cell::new(false),
                opened: web_time::Instant::now(),
            }
        }
    }

    /// The card took the keyboard: give it back to the app's canvas, so
    /// that its shortcuts work again without a click.
    pub fn focus_the_app() {
        use wasm_bindgen::JsCast as _;
        if let Some(canvas) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id(crate::web::CANVAS_ID))
            .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
        {
            let _ = canvas.focus();
        }
    }

    impl Card {
        pub fn cancelled(&self) -> bool {
            let on_page = web_sys::window()
                .and_then(|w| w.document())
                .and_then(|d| d.get_element_by_id(OVERLAY_ID))
                .is_some();
            if on_page {
                self.seen.set(true);
            }
            let had_time = self.seen.get() || self.opened.elapsed() >= COMES_UP_WITHIN;
            had_time && !on_page && !self.answered.get()
        }
    }
}

/// The mesh format `path`'s name asks for, or why there is none.
pub fn mesh_format(path: &Path) -> Result<MeshFormat, String> {
    format_for_name(&path.display().to_string())
}

/// The mesh format a file name asks for, or why there is none.
pub fn format_for_name(name: &str) -> Result<MeshFormat, String> {
    MeshFormat::detect(name, &[])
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

/// A rule set as the file [`read_rules`] reads.
pub fn encode_rules(rules: &RuleSet) -> Encoded {
    Encoded {
        bytes: rules.to_json().into_bytes(),
        what: "the rules".to_owned(),
    }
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
    /// A native dialog that answers at once was never shown: the in-app
    /// dialog asks instead; one that took a person's time to cancel was
    /// cancelled; a path is worked on.
    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn an_instant_answer_from_the_native_dialog_hands_over_to_the_in_app_one() {
        use super::builtin::{Ask, UNSHOWN_WITHIN, native_then};
        let ask = || Ask::Open {
            title: "Open".to_owned(),
            endings: vec!["obj"],
        };
        let work = |path: std::path::PathBuf| path.display().to_string();
        match native_then(ask(), work, || None) {
            Some(super::Answer::Unshown(Ask::Open { title, .. }, work)) => {
                assert_eq!(title, "Open");
                assert_eq!(work("a.obj".into()), "a.obj");
            }
            _ => panic!("an instant None hands over to the in-app dialog"),
        }
        let cancelled = native_then(ask(), work, || {
            std::thread::sleep(UNSHOWN_WITHIN + std::time::Duration::from_millis(50));
            None
        });
        assert!(cancelled.is_none(), "a slow None is a Cancel");
        match native_then(ask(), work, || Some("b.obj".into())) {
            Some(super::Answer::Done(done)) => assert_eq!(done, "b.obj"),
            _ => panic!("a chosen path is worked on"),
        }
    }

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
