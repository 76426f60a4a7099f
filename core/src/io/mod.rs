//! Reading meshes from glTF 2.0 (`.gltf`, `.glb`) and Wavefront OBJ files,
//! and writing binary glTF.
//!
//! Files are untrusted input: every size, offset and index is checked before
//! it is used, nothing is allocated for absurd counts, and no file other than
//! a glTF buffer lying inside the model's own folder is ever opened (never a
//! network address). Every failure is an [`ImportError`] whose message says,
//! in plain words, what is wrong with the file.

mod gltf;
mod obj;
pub mod pairing;

use std::path::Path;

use crate::mesh::{Mesh, MeshError};

pub use self::gltf::{write_glb, write_gltf};
pub use self::obj::write_obj;
pub use self::pairing::{Paired, pair_triangles};

/// Largest file (or external glTF buffer) that is read, in bytes (1 GiB).
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Largest magnitude of a vertex coordinate that import accepts (10¹⁸), in
/// OBJ files and in glTF files after the node transforms are applied.
///
/// Larger coordinates are finite `f32` numbers, but leave no room for the
/// arithmetic done on them: with every coordinate within ±10¹⁸ the
/// difference of two is at most 2·10¹⁸ and the squared distance between
/// two vertices at most 1.2·10³⁷, well below `f32::MAX` ≈ 3.4·10³⁸, so the
/// bounding box, edge lengths and normals stay finite. Near ±3·10³⁸ even
/// the bounding box's size overflows to infinity.
pub const MAX_COORDINATE: f32 = 1e18;

/// The mesh file formats gfxlab reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// glTF 2.0 JSON (`.gltf`), buffers embedded as `data:` URIs or in files
    /// next to it.
    Gltf,
    /// Binary glTF 2.0 (`.glb`).
    Glb,
    /// Wavefront OBJ (`.obj`).
    Obj,
}

impl MeshFormat {
    /// The format of a file: by its extension (`.gltf`, `.glb`, `.obj`,
    /// case-insensitive), otherwise by its content: the `glTF` magic means
    /// GLB, a leading `{` (after white space) means glTF JSON; otherwise
    /// `None`.
    pub fn detect(name: &str, bytes: &[u8]) -> Option<MeshFormat> {
        let extension = Path::new(name)
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("gltf") => return Some(MeshFormat::Gltf),
            Some("glb") => return Some(MeshFormat::Glb),
            Some("obj") => return Some(MeshFormat::Obj),
            _ => {}
        }
        if bytes.starts_with(b"glTF") {
            return Some(MeshFormat::Glb);
        }
        // A UTF-8 byte-order mark may come before the text.
        let text = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        match text.iter().find(|b| !b.is_ascii_whitespace()) {
            Some(b'{') => Some(MeshFormat::Gltf),
            _ => None,
        }
    }

    /// The usual file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            MeshFormat::Gltf => "gltf",
            MeshFormat::Glb => "glb",
            MeshFormat::Obj => "obj",
        }
    }
}

/// The bytes of `mesh` in `format` (GLB binary, glTF text with an embedded
/// buffer, or OBJ text); polygons survive in all three.
pub fn encode_mesh(mesh: &Mesh, format: MeshFormat) -> Vec<u8> {
    match format {
        MeshFormat::Glb => write_glb(mesh),
        MeshFormat::Gltf => write_gltf(mesh).into_bytes(),
        MeshFormat::Obj => write_obj(mesh).into_bytes(),
    }
}

/// A file could not be imported: which file, and why.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[error("cannot open {file}: {reason}")]
pub struct ImportError {
    /// The file name as it was given (for display).
    pub file: String,
    /// What is wrong.
    pub reason: ImportReason,
}

/// Why a file could not be imported. The messages are meant for students and
/// follow "cannot open FILE: …".
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ImportReason {
    /// The file could not be read from disk.
    #[error("the file could not be read ({0})")]
    Io(String),
    /// The file has no bytes at all.
    #[error("the file is empty")]
    Empty,
    /// Neither the name nor the content tells which format it is.
    #[error("its format is not recognised; gfxlab opens .gltf, .glb and .obj files")]
    UnknownFormat,
    /// A `.glb` file that does not start with the `glTF` magic.
    #[error(
        "it is not a binary glTF file: a .glb file starts with the letters \"glTF\", \
         this one starts with {found:?}"
    )]
    NotGltf {
        /// The first (up to four) bytes, shown as text.
        found: String,
    },
    /// The file is shorter than its own header says.
    #[error("the file is cut short: it should have {expected} bytes but has only {actual}")]
    Truncated {
        /// Bytes the header announces.
        expected: u64,
        /// Bytes actually there.
        actual: u64,
    },
    /// The chunks of a `.glb` file are broken.
    #[error("the binary glTF structure is broken: {0}")]
    BadGlb(String),
    /// The JSON text cannot be parsed as glTF.
    #[error("its glTF JSON text is broken: {0}")]
    BadJson(String),
    /// The JSON parses but its parts do not fit together (e.g. a reference to
    /// an accessor that does not exist).
    #[error("the glTF content is inconsistent: {0}")]
    Invalid(String),
    /// More data than gfxlab is willing to load.
    #[error(
        "it is too large: {what} is {}, more than the limit of {limit}",
        crate::units::count(*count)
    )]
    TooLarge {
        /// What was counted.
        what: String,
        /// How many.
        count: u64,
        /// The limit.
        limit: u64,
    },
    /// A triangle primitive without the `POSITION` attribute.
    #[error("mesh {mesh}, primitive {primitive} has no vertex positions (no POSITION attribute)")]
    MissingPositions {
        /// glTF mesh index.
        mesh: usize,
        /// Primitive index within the mesh.
        primitive: usize,
    },
    /// Only points or lines, nothing with area.
    #[error("it contains only points or lines, no triangles")]
    NoTriangles,
    /// A glTF file without any mesh.
    #[error("it has no meshes")]
    NoMeshes,
    /// A glTF file whose scene places none of its meshes.
    #[error("its scene shows none of its meshes (no node of the scene refers to a mesh)")]
    EmptyScene,
    /// Vertices, or triangle primitives, but not a single face.
    #[error("it has no faces")]
    NoFaces,
    /// A triangle refers to a vertex that does not exist.
    #[error(
        "mesh {mesh}, primitive {primitive} refers to vertex {index}, but it has only \
         {vertex_count} vertices"
    )]
    IndexOutOfRange {
        /// glTF mesh index.
        mesh: usize,
        /// Primitive index within the mesh.
        primitive: usize,
        /// The offending index.
        index: u64,
        /// Number of vertices of the primitive.
        vertex_count: usize,
    },
    /// A vertex position is NaN or infinite.
    #[error(
        "vertex {vertex} of mesh {mesh}, primitive {primitive} has a coordinate that is not a \
         finite number (NaN or infinity)"
    )]
    NonFinite {
        /// glTF mesh index.
        mesh: usize,
        /// Primitive index within the mesh.
        primitive: usize,
        /// Vertex index within the primitive.
        vertex: usize,
    },
    /// A vertex position, after the node transforms, has a coordinate
    /// beyond [`MAX_COORDINATE`].
    #[error(
        "vertex {vertex} of mesh {mesh}, primitive {primitive} has the coordinate {value:e}, \
         beyond the limit of ±{MAX_COORDINATE:e}"
    )]
    CoordinateTooLarge {
        /// glTF mesh index.
        mesh: usize,
        /// Primitive index within the mesh.
        primitive: usize,
        /// Vertex index within the primitive.
        vertex: usize,
        /// The coordinate (after the node's transform).
        value: f32,
    },
    /// An accessor reaches past the end of its buffer view.
    #[error(
        "accessor {accessor} needs {needed} bytes of its buffer view, but the view has only \
         {available}"
    )]
    AccessorOutOfBounds {
        /// glTF accessor index.
        accessor: usize,
        /// Bytes the accessor needs (from the start of the view).
        needed: u64,
        /// Bytes the view has.
        available: u64,
    },
    /// A buffer view reaches past the end of its buffer.
    #[error(
        "buffer view {view} needs {needed} bytes of its buffer, but the buffer has only \
         {available}"
    )]
    BufferViewOutOfBounds {
        /// glTF buffer view index.
        view: usize,
        /// Bytes the view needs (from the start of the buffer).
        needed: u64,
        /// Bytes the buffer has.
        available: u64,
    },
    /// A buffer URI that points outside the model's folder, or to the network.
    #[error("the buffer address {uri:?} is refused: {why}")]
    UnsafeUri {
        /// The URI as written in the file.
        uri: String,
        /// Why it is refused.
        why: String,
    },
    /// A buffer's data cannot be found or is too short.
    #[error("buffer {buffer} is missing: {why}")]
    MissingBuffer {
        /// glTF buffer index.
        buffer: usize,
        /// What is wrong.
        why: String,
    },
    /// Valid glTF that uses a feature gfxlab does not read.
    #[error("it uses something gfxlab cannot read: {0}")]
    Unsupported(String),
    /// The geometry read does not make a valid mesh.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// The OBJ text is broken.
    #[error("the OBJ text is broken: {0}")]
    Obj(String),
}

impl ImportReason {
    /// [`ImportReason::NotGltf`] for a file that starts with `bytes`.
    fn not_gltf(bytes: &[u8]) -> ImportReason {
        let first: Vec<u8> = bytes.iter().take(4).copied().collect();
        ImportReason::NotGltf {
            found: String::from_utf8_lossy(&first).into_owned(),
        }
    }
}

/// A mesh read from a file, and what of the file was left out because the
/// app does not use it (a glTF file's animations, skins, cameras and
/// materials: "1 animation", "2 materials"), for a notice.
#[derive(Clone, Debug)]
pub struct Imported {
    pub mesh: Mesh,
    pub skipped: Vec<String>,
}

impl Imported {
    /// What was left out, in words ("left out what gfxlab does not use: 1
    /// animation, 2 materials"), or `None` when nothing was.
    pub fn skipped_note(&self, file: &str) -> Option<String> {
        (!self.skipped.is_empty()).then(|| {
            format!(
                "{file}: left out what gfxlab does not use: {}",
                self.skipped.join(", ")
            )
        })
    }
}

/// Reads and imports a mesh file from disk. The format comes from the
/// extension or, failing that, the content ([`MeshFormat::detect`]).
/// External glTF buffers are only read from inside the file's own folder.
pub fn load_mesh_file(path: &Path) -> Result<Mesh, ImportError> {
    load_mesh_file_noting(path).map(|imported| imported.mesh)
}

/// [`load_mesh_file`], also saying what of the file was left out.
pub fn load_mesh_file_noting(path: &Path) -> Result<Imported, ImportError> {
    let file = path.display().to_string();
    let error = |reason| ImportError {
        file: file.clone(),
        reason,
    };
    let bytes = read_limited(path).map_err(error)?;
    let base_dir = match path.parent() {
        Some(p) if p.as_os_str().is_empty() => Path::new("."),
        Some(p) => p,
        None => Path::new("."),
    };
    import(&file, &bytes, Some(base_dir)).map_err(error)
}

/// Imports a mesh from bytes (embedded assets, dropped files). `name` is used
/// in messages and for format detection. `base_dir` is the folder external
/// buffers of a `.gltf` are resolved in; with `None` every external buffer is
/// refused (embedded `data:` buffers and GLB binary chunks still work).
pub fn load_mesh_bytes(
    name: &str,
    bytes: &[u8],
    base_dir: Option<&Path>,
) -> Result<Mesh, ImportError> {
    load_mesh_bytes_noting(name, bytes, base_dir).map(|imported| imported.mesh)
}

/// [`load_mesh_bytes`], also saying what of the file was left out.
pub fn load_mesh_bytes_noting(
    name: &str,
    bytes: &[u8],
    base_dir: Option<&Path>,
) -> Result<Imported, ImportError> {
    import(name, bytes, base_dir).map_err(|reason| ImportError {
        file: name.to_owned(),
        reason,
    })
}

fn import(name: &str, bytes: &[u8], base_dir: Option<&Path>) -> Result<Imported, ImportReason> {
    if bytes.is_empty() {
        return Err(ImportReason::Empty);
    }
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ImportReason::TooLarge {
            what: "the file size in bytes".into(),
            count: bytes.len() as u64,
            limit: MAX_FILE_BYTES,
        });
    }
    let whole = |mesh| Imported {
        mesh,
        skipped: Vec::new(),
    };
    let gltf = |(mesh, skipped)| Imported { mesh, skipped };
    match MeshFormat::detect(name, bytes) {
        // A misnamed GLB is still read as GLB.
        Some(MeshFormat::Glb | MeshFormat::Gltf) if bytes.starts_with(b"glTF") => {
            gltf::import(bytes, true, base_dir).map(gltf)
        }
        Some(MeshFormat::Glb) => Err(ImportReason::not_gltf(bytes)),
        Some(MeshFormat::Gltf) => gltf::import(bytes, false, base_dir).map(gltf),
        Some(MeshFormat::Obj) => obj::import(bytes).map(whole),
        None => Err(ImportReason::UnknownFormat),
    }
}

/// Reads a whole file, refusing files larger than [`MAX_FILE_BYTES`].
pub(crate) fn read_limited(path: &Path) -> Result<Vec<u8>, ImportReason> {
    use std::io::Read;
    let io = |e: std::io::Error| ImportReason::Io(e.to_string());
    let file = std::fs::File::open(path).map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    if len > MAX_FILE_BYTES {
        return Err(ImportReason::TooLarge {
            what: "the file size in bytes".into(),
            count: len,
            limit: MAX_FILE_BYTES,
        });
    }
    // The length only sizes the first allocation: where it does not fit in
    // `usize` (it is at most 1 GiB, so only on 16-bit targets), the vector
    // grows as it is read.
    let mut bytes = Vec::with_capacity(usize::try_from(len).unwrap_or(0));
    // `take` guards against a file that grows while it is read.
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ImportReason::TooLarge {
            what: "the file size in bytes".into(),
            count: bytes.len() as u64,
            limit: MAX_FILE_BYTES,
        });
    }
    Ok(bytes)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
pub(crate) mod tests {
    use super::*;
    use std::path::PathBuf;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// A fresh empty folder under the system temp folder, removed on drop.
    pub(crate) struct TempDir(pub PathBuf);

    impl TempDir {
        pub(crate) fn new() -> TempDir {
            static COUNTER: AtomicUsize = AtomicUsize::new(0);
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let dir =
                std::env::temp_dir().join(format!("gfxlab-core-test-{}-{n}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::create_dir_all(&dir).unwrap();
            TempDir(dir)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn detect_by_extension_then_content() {
        assert_eq!(MeshFormat::detect("a.GLTF", b""), Some(MeshFormat::Gltf));
        assert_eq!(MeshFormat::detect("dir/a.Glb", b"{"), Some(MeshFormat::Glb));
        assert_eq!(MeshFormat::detect("a.obj", b"glTF"), Some(MeshFormat::Obj));
        assert_eq!(
            MeshFormat::detect("dropped", b"glTF\x02\0\0\0"),
            Some(MeshFormat::Glb)
        );
        assert_eq!(
            MeshFormat::detect("x.bin", b"  \n{\"asset\":{}}"),
            Some(MeshFormat::Gltf)
        );
        assert_eq!(MeshFormat::detect("x.stl", b"solid cube"), None);
        assert_eq!(MeshFormat::detect("noext", b""), None);
    }

    #[test]
    fn empty_file() {
        let e = load_mesh_bytes("empty.obj", b"", None).unwrap_err();
        assert_eq!(e.reason, ImportReason::Empty);
        assert_eq!(e.file, "empty.obj");
        assert_eq!(e.to_string(), "cannot open empty.obj: the file is empty");
    }

    #[test]
    fn unknown_format() {
        let e = load_mesh_bytes("model.stl", b"solid x\nendsolid x\n", None).unwrap_err();
        assert_eq!(e.reason, ImportReason::UnknownFormat);
        assert_eq!(
            e.to_string(),
            "cannot open model.stl: its format is not recognised; gfxlab opens .gltf, .glb and \
             .obj files"
        );
    }

    #[test]
    fn load_file_from_disk_and_missing_file() {
        let dir = TempDir::new();
        let path = dir.0.join("cube.glb");
        std::fs::write(&path, write_glb(&crate::shapes::cube())).unwrap();
        let mesh = load_mesh_file(&path).unwrap();
        assert_eq!(mesh, crate::shapes::cube());
        let missing = dir.0.join("nope.glb");
        let e = load_mesh_file(&missing).unwrap_err();
        assert!(matches!(e.reason, ImportReason::Io(_)), "{e}");
        assert_eq!(e.file, missing.display().to_string());
    }
}
