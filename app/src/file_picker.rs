//! The in-app file dialog, for where the native one cannot be shown (on
//! Linux without an xdg-desktop-portal the native dialog answers at once
//! with nothing). Written here because the kept egui file dialogs either
//! are not built on this egui yet or draw emoji the app's fonts do not have.
//!
//! A folder field with Up, the folder's subfolders and the files the dialog
//! is for (by their endings), a file name field, and Open or Save and
//! Cancel. Enter in a field does what its button does; a double click opens
//! a folder or chooses a file.

use std::path::{Path, PathBuf};

/// Open an existing file, or name one to save.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Open,
    Save,
}

/// What the dialog did this frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Still on screen.
    Open,
    /// Closed without a file.
    Cancelled,
    /// The file chosen (to open: an existing file; to save: in an existing
    /// folder).
    Chosen(PathBuf),
}

/// One row of the folder's list.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Entry {
    name: String,
    folder: bool,
}

pub struct FilePicker {
    mode: Mode,
    title: String,
    /// Endings (without the dot, lower case) of the files listed; empty: all.
    endings: Vec<String>,
    folder: PathBuf,
    folder_text: String,
    name: String,
    entries: Vec<Entry>,
    /// Why the folder could not be listed or the name not used.
    problem: Option<String>,
    /// A save over an existing file waits for a second Save.
    replace: Option<PathBuf>,
}

impl FilePicker {
    /// A dialog titled `title` in `folder`, listing the files whose names
    /// end in one of `endings` (and all folders).
    pub fn new(mode: Mode, title: &str, endings: &[&str], folder: PathBuf, name: &str) -> Self {
        let mut picker = Self {
            mode,
            title: title.to_owned(),
            endings: endings.iter().map(|e| e.to_lowercase()).collect(),
            folder: PathBuf::new(),
            folder_text: String::new(),
            name: name.to_owned(),
            entries: Vec::new(),
            problem: None,
            replace: None,
        };
        picker.go_to(folder);
        picker
    }

    /// The folder listed now.
    pub fn folder(&self) -> &Path {
        &self.folder
    }

    fn go_to(&mut self, folder: PathBuf) {
        match list(&folder, &self.endings) {
            Ok(entries) => {
                self.folder_text = folder.display().to_string();
                self.folder = folder;
                self.entries = entries;
                self.problem = None;
            }
            Err(e) => {
                self.problem = Some(format!("{} cannot be listed: {e}", folder.display()));
                self.folder_text = self.folder.display().to_string();
            }
        }
    }

    /// The path the name field stands for: itself when absolute, else in
    /// the folder listed.
    fn target(&self) -> Option<PathBuf> {
        let name = self.name.trim();
        (!name.is_empty()).then(|| self.folder.join(name))
    }

    /// Open or save with the name given, if it can be: a folder's name
    /// goes into the folder instead.
    fn choose(&mut self) -> Option<PathBuf> {
        let target = self.target()?;
        if target.is_dir() {
            self.name.clear();
            self.go_to(target);
            return None;
        }
        match self.mode {
            Mode::Open if target.is_file() => Some(target),
            Mode::Open => {
                self.problem = Some(format!("There is no file {}.", target.display()));
                None
            }
            Mode::Save
                if target
                    .parent()
                    .is_some_and(|p| !p.as_os_str().is_empty() && !p.is_dir()) =>
            {
                self.problem = Some(format!(
                    "There is no folder {}.",
                    target
                        .parent()
                        .map_or_else(String::new, |p| p.display().to_string())
                ));
                None
            }
            Mode::Save if target.exists() && self.replace.as_ref() != Some(&target) => {
                self.problem = Some(format!(
                    "{} exists: Save again to replace it.",
                    target.display()
                ));
                self.replace = Some(target);
                None
            }
            Mode::Save => Some(target),
        }
    }

    /// Draws the dialog; what the user did.
    pub fn show(&mut self, ctx: &egui::Context) -> Outcome {
        let mut outcome = Outcome::Open;
        let mut open = true;
        let action = match self.mode {
            Mode::Open => "Open",
            Mode::Save => "Save",
        };
        egui::Window::new(self.title.clone())
            .id(egui::Id::unique("gfxlab file picker"))
            .collapsible(false)
            .default_size([560.0, 380.0])
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .open(&mut open)
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    if ui
                        .button("Up")
                        .on_hover_text("The folder that holds this one")
                        .clicked()
                        && let Some(parent) = self.folder.parent().map(Path::to_path_buf)
                    {
                        self.go_to(parent);
                    }
                    let label = ui.label("Folder");
                    let field = ui
                        .add(
                            egui::TextEdit::singleline(&mut self.folder_text)
                                .desired_width(f32::INFINITY),
                        )
                        .labelled_by(label.id);
                    if field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                        self.go_to(PathBuf::from(self.folder_text.trim()));
                    }
                });
                ui.separator();
                let mut picked = None;
                egui::ScrollArea::vertical()
                    .max_height(ui.available_height() - 70.0)
                    .auto_shrink([false, false])
                    .show(ui, |ui| {
                        if self.entries.is_empty() {
                            ui.weak(if self.endings.is_empty() {
                                "This folder is empty.".to_owned()
                            } else {
                                format!(
                                    "No folders here, and no files ending in .{}.",
                                    self.endings.join(", .")
                                )
                            });
                        }
                        for entry in &self.entries {
                            let text = if entry.folder {
                                format!("{}/", entry.name)
                            } else {
                                entry.name.clone()
                            };
                            let row =
                                ui.selectable_label(!entry.folder && self.name == entry.name, text);
                            if row.clicked() {
                                picked = Some((entry.clone(), false));
                            }
                            if row.double_clicked() {
                                picked = Some((entry.clone(), true));
                            }
                        }
                    });
                if let Some((entry, twice)) = picked {
                    if entry.folder && twice {
                        let folder = self.folder.join(&entry.name);
                        self.go_to(folder);
                    } else if !entry.folder {
                        self.name = entry.name;
                        self.replace = None;
                        if twice && let Some(path) = self.choose() {
                            outcome = Outcome::Chosen(path);
                        }
                    }
                }
                ui.separator();
                ui.horizontal(|ui| {
                    let label = ui.label("File name");
                    let field = ui
                        .add(egui::TextEdit::singleline(&mut self.name).desired_width(300.0))
                        .labelled_by(label.id);
                    if field.changed() {
                        self.replace = None;
                    }
                    let entered =
                        field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                    let pressed = ui
                        .add_enabled(self.target().is_some(), egui::Button::new(action))
                        .clicked();
                    if (entered || pressed)
                        && let Some(path) = self.choose()
                    {
                        outcome = Outcome::Chosen(path);
                    }
                    if ui.button("Cancel").clicked() {
                        outcome = Outcome::Cancelled;
                    }
                });
                if let Some(problem) = &self.problem {
                    ui.colored_label(ui.visuals().warn_fg_color, problem);
                }
            });
        if !open {
            outcome = Outcome::Cancelled;
        }
        outcome
    }
}

/// The subfolders of `folder` and its files with one of `endings`, folders
/// first, each in name order (hidden ones left out).
fn list(folder: &Path, endings: &[String]) -> std::io::Result<Vec<Entry>> {
    let mut entries: Vec<Entry> = std::fs::read_dir(folder)?
        .filter_map(Result::ok)
        .filter_map(|item| {
            let name = item.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') {
                return None;
            }
            let folder = item.path().is_dir();
            let wanted = folder
                || endings.is_empty()
                || Path::new(&name)
                    .extension()
                    .is_some_and(|e| endings.contains(&e.to_string_lossy().to_lowercase()));
            wanted.then_some(Entry { name, folder })
        })
        .collect();
    entries.sort_by(|a, b| {
        b.folder
            .cmp(&a.folder)
            .then_with(|| a.name.to_lowercase().cmp(&b.name.to_lowercase()))
    });
    Ok(entries)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("gfxlab-picker-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("meshes")).expect("temp folder");
        for file in ["b.obj", "A.glb", "notes.txt", ".hidden.obj"] {
            std::fs::write(dir.join(file), b"x").expect("temp file");
        }
        dir
    }

    #[test]
    fn folders_then_the_wanted_files_in_name_order() {
        let dir = folder("list");
        let entries = list(&dir, &["glb".to_owned(), "obj".to_owned()]).expect("listed");
        let names: Vec<(&str, bool)> = entries
            .iter()
            .map(|e| (e.name.as_str(), e.folder))
            .collect();
        assert_eq!(
            names,
            [("meshes", true), ("A.glb", false), ("b.obj", false)]
        );
    }

    #[test]
    fn open_wants_an_existing_file_and_save_asks_before_replacing() {
        let dir = folder("choose");
        let mut open = FilePicker::new(Mode::Open, "Open", &["obj"], dir.clone(), "missing.obj");
        assert_eq!(open.choose(), None);
        assert!(
            open.problem
                .as_deref()
                .is_some_and(|p| p.starts_with("There is no file"))
        );
        open.name = "b.obj".to_owned();
        assert_eq!(open.choose(), Some(dir.join("b.obj")));
        // A folder's name opens the folder.
        open.name = "meshes".to_owned();
        assert_eq!(open.choose(), None);
        assert_eq!(open.folder(), dir.join("meshes"));

        let mut save = FilePicker::new(Mode::Save, "Save", &["obj"], dir.clone(), "b.obj");
        assert_eq!(save.choose(), None, "the first Save over a file asks");
        assert_eq!(
            save.choose(),
            Some(dir.join("b.obj")),
            "the second replaces it"
        );
        save.name = "new.obj".to_owned();
        assert_eq!(save.choose(), Some(dir.join("new.obj")));
        save.name = "no-such-folder/new.obj".to_owned();
        assert_eq!(save.choose(), None);
    }

    #[test]
    fn a_folder_that_cannot_be_listed_says_so_and_keeps_the_last() {
        let dir = folder("missing");
        let mut picker = FilePicker::new(Mode::Open, "Open", &[], dir.clone(), "");
        picker.go_to(dir.join("nowhere"));
        assert_eq!(picker.folder(), dir);
        assert!(
            picker
                .problem
                .as_deref()
                .is_some_and(|p| p.contains("cannot be listed"))
        );
    }
}
