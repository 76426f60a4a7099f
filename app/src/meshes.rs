//! Where a topic's mesh comes from and how it is read: built-in assets,
//! files on disk and dropped bytes, with import errors in the app's words.
//! Shared by the topics that show meshes and by the command line.

use std::path::{Path, PathBuf};

use gfxlab_core::{Mesh, assets};

/// Where the current mesh came from.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum MeshSource {
    Asset(String),
    File(PathBuf),
    /// Dropped without a path (bytes only); cannot be reopened on restart.
    Dropped(String),
}

impl MeshSource {
    pub fn display_name(&self) -> String {
        match self {
            Self::Asset(id) => assets::asset(id).map_or_else(|| id.clone(), |a| a.title.to_owned()),
            Self::File(path) => path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            ),
            Self::Dropped(name) => name.clone(),
        }
    }

    /// The source to save for next time: a dropped file without a path
    /// cannot come back, so `fallback` (the topic's default asset) is saved.
    #[must_use]
    pub fn saved_or(&self, fallback: &str) -> MeshSource {
        match self {
            Self::Dropped(_) => Self::Asset(fallback.to_owned()),
            other => other.clone(),
        }
    }

    /// True when the mesh is, or was read from, an OBJ file (whose polygons
    /// are kept as they are).
    fn is_obj(&self) -> bool {
        match self {
            Self::File(p) => p.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")),
            Self::Dropped(name) => name.to_ascii_lowercase().ends_with(".obj"),
            Self::Asset(_) => true,
        }
    }
}

/// An import error in the words shown in the app: the file by its name (the
/// full path is in the Mesh panel's tooltip), then the reason.
pub fn import_message(error: &gfxlab_core::ImportError) -> String {
    format!(
        "cannot open {}: {}",
        file_name(Path::new(&error.file)),
        error.reason
    )
}

/// A file by its name, as messages in the app name it (the whole path when
/// it has no name).
fn file_name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Read the mesh a source names.
pub fn load_source(source: &MeshSource) -> Result<Mesh, String> {
    load_source_noting(source).map(|(mesh, _)| mesh)
}

/// Read the mesh a source names, and say what of the file was left out
/// because gfxlab does not use it (a glTF file's animations, materials…),
/// for a notice.
pub fn load_source_noting(source: &MeshSource) -> Result<(Mesh, Option<String>), String> {
    match source {
        MeshSource::Asset(id) => {
            let asset = assets::asset(id)
                .ok_or_else(|| format!("There is no built-in mesh called \u{201c}{id}\u{201d}."))?;
            asset
                .load()
                .map(|m| (m, None))
                .map_err(|e| import_message(&e))
        }
        MeshSource::File(path) => {
            let imported =
                gfxlab_core::load_mesh_file_noting(path).map_err(|e| import_message(&e))?;
            let note = imported.skipped_note(&file_name(path));
            Ok((imported.mesh, note))
        }
        MeshSource::Dropped(name) => Err(format!(
            "{name} was dropped without a path and cannot be reopened."
        )),
    }
}

/// Read a dropped file's bytes (its name gives the format), and say what of
/// it was left out.
pub fn load_bytes_noting(name: &str, bytes: &[u8]) -> Result<(Mesh, Option<String>), String> {
    let imported =
        gfxlab_core::load_mesh_bytes_noting(name, bytes, None).map_err(|e| import_message(&e))?;
    let note = imported.skipped_note(name);
    Ok((imported.mesh, note))
}

/// Read a dropped file's bytes (its name gives the format).
pub fn load_bytes(name: &str, bytes: &[u8]) -> Result<Mesh, String> {
    load_bytes_noting(name, bytes).map(|(mesh, _)| mesh)
}

/// A mesh made ready for quad subdivision, and what was done to it on the way in.
pub struct Input {
    pub source: MeshSource,
    pub mesh: Mesh,
    /// Triangles paired back into quads (glTF from other tools): quads made
    /// and triangles left over.
    pub paired: Option<(usize, usize)>,
    /// What of the file was left out because gfxlab does not use it.
    pub skipped: Option<String>,
}

/// Load a mesh for subdivision: OBJ keeps its polygons; glTF triangles (from
/// other tools; gfxlab's own files keep their quads) are paired into quads.
pub fn load_input(source: &MeshSource) -> Result<Input, String> {
    let (mesh, skipped) = load_source_noting(source)?;
    Ok(Input {
        skipped,
        ..quad_input(source.clone(), mesh)
    })
}

/// Pair a loaded mesh's triangles into quads unless it is an OBJ or has no triangles.
pub fn quad_input(source: MeshSource, mesh: Mesh) -> Input {
    if source.is_obj() || mesh.faces().all(|f| f.len() != 3) {
        return Input {
            source,
            mesh,
            paired: None,
            skipped: None,
        };
    }
    let paired = gfxlab_core::io::pair_triangles(&mesh);
    Input {
        source,
        mesh: paired.mesh,
        paired: Some((paired.quads_made, paired.unpaired_triangles)),
        skipped: None,
    }
}
