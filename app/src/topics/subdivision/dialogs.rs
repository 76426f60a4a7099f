//! The subdivision topic's files: exporting the surface, saving and
//! loading rule sets, each through a file dialog and a worker.

use std::path::Path;

use gfxlab_core::Mesh;
use gfxlab_core::subdivision::{self, Params, RuleSet};

use super::SubdivisionTopic;
use crate::files::{self, Dialog, DialogPoll, FileKind};
use crate::notices::plain;

/// What the work after a file dialog gives back.
pub(super) enum FileResult {
    /// A file was written (or not): the message for a notice.
    Written(Result<String, String>),
    /// A rule set was read (or not) from the named file.
    Rules(String, Result<RuleSet, String>),
}

impl From<Result<String, String>> for FileResult {
    fn from(written: Result<String, String>) -> Self {
        Self::Written(written)
    }
}

/// Subdivide and write the result to `path` in the format its name asks for.
/// Level `level` of `mesh` under `params`, in the format `name` asks for.
pub fn encode_level(
    mesh: &Mesh,
    params: &Params,
    level: u32,
    name: &str,
) -> Result<files::Encoded, String> {
    let format = files::format_for_name(name)?;
    let result = subdivision::subdivide(mesh, params, level).map_err(|e| plain(&e))?;
    Ok(files::Encoded {
        bytes: gfxlab_core::io::encode_mesh(&result.mesh, format),
        what: format!("level {level} ({} quads)", result.mesh.face_count()),
    })
}

impl SubdivisionTopic {
    /// Ask where to save the shown surface, then write it (GLB, glTF or OBJ by
    /// the name's ending) on a worker thread.
    pub fn start_export(&mut self) {
        if self.dialogs.is_some() {
            return;
        }
        let (mesh, params, level) = (self.input.mesh.clone(), self.params(), self.state.level);
        let name = format!(
            "{}-{}-level{level}.glb",
            self.input
                .source
                .display_name()
                .replace(' ', "-")
                .to_lowercase(),
            params.scheme.id()
        );
        self.dialogs = Some(Dialog::save(
            "Export the subdivided mesh",
            &name,
            FileKind::MeshExport,
            move |name| encode_level(&mesh, &params, level, name),
        ));
    }

    /// Ask where to save the rule set, then write it.
    pub fn start_save_rules(&mut self) {
        if self.dialogs.is_some() {
            return;
        }
        let rules = self.state.params.rules.clone();
        self.dialogs = Some(Dialog::save(
            "Save the extraordinary-vertex rules",
            &format!("{}-rules.json", rules.id()),
            FileKind::Rules,
            move |_| Ok(files::encode_rules(&rules)),
        ));
    }

    /// Ask for a rule-set file, read it, and use it.
    pub fn start_load_rules(&mut self) {
        if self.dialogs.is_some() {
            return;
        }
        self.dialogs = Some(Dialog::open(
            "Load extraordinary-vertex rules",
            FileKind::Rules,
            |chosen| FileResult::Rules(chosen.name(), chosen.read_rules()),
        ));
    }

    /// Load a rule set from `path`; a bad file changes nothing.
    pub fn load_rules(&mut self, path: &Path) -> Result<String, String> {
        let rules = files::read_rules(path)?;
        Ok(self.use_rules(&path.display().to_string(), rules))
    }

    fn use_rules(&mut self, name: &str, rules: RuleSet) -> String {
        self.edit(|p| p.rules = rules);
        format!("Loaded the rules from {name}.")
    }

    pub(super) fn poll_dialogs(
        &mut self,
        ctx: &egui::Context,
        notices: &mut crate::notices::Notices,
    ) {
        let Some(mut dialog) = self.dialogs.take() else {
            return;
        };
        let message = match dialog.poll(ctx) {
            DialogPoll::Waiting => {
                self.dialogs = Some(dialog);
                return;
            }
            DialogPoll::Closed => return,
            DialogPoll::Done(FileResult::Written(message)) => message,
            DialogPoll::Done(FileResult::Rules(name, rules)) => {
                rules.map(|rules| self.use_rules(&name, rules))
            }
        };
        notices.report(message);
    }
}
