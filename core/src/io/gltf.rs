//! glTF 2.0 import (JSON and binary) and GLB export.
//!
//! The file is parsed into the `gltf` crate's JSON model only; buffers are
//! resolved here (GLB binary chunk, `data:` URIs, files inside the model's
//! folder) and every accessor is bounds-checked before it is read. The
//! crate's own validation and importer are not used: the validation indexes
//! arrays with unchecked indices (a bad file could crash the app) and refuses
//! files that merely lack the optional-in-practice `min`/`max`, and the
//! importer follows any URI.

use std::borrow::Cow;
use std::path::{Component, Path, PathBuf};

use ::gltf::json::{
    self, Root,
    accessor::{ComponentType, Type},
    mesh::{Mode, Semantic},
    validation::Checked,
};
use base64::Engine as _;
use glam::{Mat4, Quat, Vec3};
use serde::Serialize;

use super::{ImportReason, MAX_COORDINATE, MAX_FILE_BYTES, read_limited};
use crate::mesh::{MAX_ELEMENTS, Mesh};

/// Key in a primitive's `extras` listing the polygon sizes that the
/// triangles were fanned from.
const FACE_SIZES_KEY: &str = "gfxlab_face_sizes";
/// Deepest node hierarchy followed.
const MAX_NODE_DEPTH: usize = 256;
/// Most node visits while walking the scene (guards against node graphs
/// that share children over and over).
const MAX_NODE_VISITS: usize = 1_000_000;

// ---------------------------------------------------------------- import ---

/// Imports glTF JSON (`is_glb == false`) or binary glTF.
///
/// The scene's node tree is measured before anything is read from the
/// buffers: how many mesh instances it places and how many vertices and
/// face corners they add up to ([`scene_roots`], [`Totals`]), so a small
/// file whose nodes share children over and over is refused with the
/// figure it would need, before any vertex array is built.
pub(super) fn import(
    bytes: &[u8],
    is_glb: bool,
    base_dir: Option<&Path>,
) -> Result<Mesh, ImportReason> {
    let (json_bytes, bin) = if is_glb {
        parse_glb(bytes)?
    } else {
        (bytes, None)
    };
    let root = parse_root(json_bytes)?;
    check_root(&root)?;
    if root.meshes.is_empty() {
        return Err(ImportReason::NoMeshes);
    }
    let roots = scene_roots(&root)?;
    Totals::of_scene(&root, roots.as_deref())?.check()?;
    let instances = mesh_instances(&root, roots.as_deref())?;
    if instances.is_empty() {
        return Err(ImportReason::EmptyScene);
    }
    let mut buffers = Buffers::new(&root, bin, base_dir);
    let mut out = Builder::default();
    for (mesh_index, world) in instances {
        let mesh = root.meshes.get(mesh_index).ok_or_else(|| {
            ImportReason::Invalid(format!(
                "a node uses mesh {mesh_index}, which does not exist"
            ))
        })?;
        for (primitive_index, primitive) in mesh.primitives.iter().enumerate() {
            let at = Where {
                mesh: mesh_index,
                primitive: primitive_index,
            };
            add_primitive(&root, &mut buffers, primitive, at, world, &mut out)?;
        }
    }
    if out.sizes.is_empty() {
        return Err(if out.triangle_primitives > 0 {
            ImportReason::NoFaces
        } else {
            ImportReason::NoTriangles
        });
    }
    Ok(Mesh::from_flat(out.positions, &out.sizes, out.indices)?)
}

/// Splits a GLB file into its JSON chunk and optional binary chunk.
fn parse_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), ImportReason> {
    let u32_at = |bytes: &[u8], offset: usize| {
        bytes
            .get(offset..offset.checked_add(4)?)
            .and_then(|b| <[u8; 4]>::try_from(b).ok())
            .map(u32::from_le_bytes)
    };
    if !bytes.starts_with(b"glTF") {
        return Err(ImportReason::NotGltf {
            found: String::from_utf8_lossy(bytes.get(..4).unwrap_or(bytes)).into_owned(),
        });
    }
    let actual = bytes.len() as u64;
    let (Some(version), Some(length)) = (u32_at(bytes, 4), u32_at(bytes, 8)) else {
        return Err(ImportReason::Truncated {
            expected: 12,
            actual,
        });
    };
    if version != 2 {
        return Err(ImportReason::Unsupported(format!(
            "binary glTF version {version} (only version 2 is supported)"
        )));
    }
    if u64::from(length) > actual {
        return Err(ImportReason::Truncated {
            expected: u64::from(length),
            actual,
        });
    }
    let data = bytes.get(..length as usize).unwrap_or(bytes);
    let mut offset = 12usize;
    let mut json = None;
    let mut bin = None;
    let mut chunk = 0;
    while let (Some(chunk_len), Some(kind)) =
        (u32_at(data, offset), data.get(offset + 4..offset + 8))
    {
        let start = offset + 8;
        let end = start as u64 + u64::from(chunk_len);
        let Some(body) = data
            .get(start..end as usize)
            .filter(|_| end <= data.len() as u64)
        else {
            return Err(ImportReason::BadGlb(format!(
                "chunk {chunk} says it has {chunk_len} bytes, but only {} are left",
                data.len().saturating_sub(start)
            )));
        };
        match (chunk, kind) {
            (0, b"JSON") => json = Some(body),
            (0, _) => {
                return Err(ImportReason::BadGlb(
                    "the first chunk must be the JSON chunk".into(),
                ));
            }
            (_, b"BIN\0") if bin.is_none() => bin = Some(body),
            _ => {} // Unknown chunks are skipped, as the specification says.
        }
        offset = end as usize;
        chunk += 1;
    }
    match json {
        Some(json) => Ok((json, bin)),
        None => Err(ImportReason::BadGlb("it has no JSON chunk".into())),
    }
}

fn parse_root(json_bytes: &[u8]) -> Result<Root, ImportReason> {
    let text = json_bytes
        .strip_prefix(b"\xEF\xBB\xBF")
        .unwrap_or(json_bytes);
    // Some writers pad the JSON chunk with zero bytes instead of spaces.
    let end = text
        .iter()
        .rposition(|b| !(b.is_ascii_whitespace() || *b == 0))
        .map_or(0, |i| i + 1);
    let text = text.get(..end).unwrap_or(text);
    serde_json::from_slice::<Root>(text).map_err(|e| ImportReason::BadJson(e.to_string()))
}

fn check_root(root: &Root) -> Result<(), ImportReason> {
    let version = root.asset.version.as_str();
    if !(version == "2" || version.starts_with("2.")) {
        return Err(ImportReason::Unsupported(format!(
            "glTF version {version} (only version 2 is supported)"
        )));
    }
    for ext in &root.extensions_required {
        if matches!(
            ext.as_str(),
            "KHR_draco_mesh_compression" | "EXT_meshopt_compression" | "KHR_meshopt_compression"
        ) {
            return Err(ImportReason::Unsupported(format!(
                "compressed geometry (the glTF extension {ext})"
            )));
        }
    }
    Ok(())
}

// --------------------------------------------------------------- buffers ---

/// The buffers of a file, loaded when first needed.
struct Buffers<'a> {
    root: &'a Root,
    bin: Option<&'a [u8]>,
    base_dir: Option<&'a Path>,
    data: Vec<Option<Cow<'a, [u8]>>>,
}

impl<'a> Buffers<'a> {
    fn new(root: &'a Root, bin: Option<&'a [u8]>, base_dir: Option<&'a Path>) -> Self {
        Buffers {
            root,
            bin,
            base_dir,
            data: vec![None; root.buffers.len()],
        }
    }

    /// The bytes of buffer `index`, at least as many as it declares.
    fn get(&mut self, index: usize) -> Result<&[u8], ImportReason> {
        let missing = || ImportReason::Invalid(format!("buffer {index} does not exist"));
        let buffer = self.root.buffers.get(index).ok_or_else(missing)?;
        let slot = self.data.get_mut(index).ok_or_else(missing)?;
        if slot.is_none() {
            *slot = Some(load_buffer(index, buffer, self.bin, self.base_dir)?);
        }
        slot.as_deref().ok_or_else(missing)
    }
}

fn load_buffer<'a>(
    index: usize,
    buffer: &json::Buffer,
    bin: Option<&'a [u8]>,
    base_dir: Option<&Path>,
) -> Result<Cow<'a, [u8]>, ImportReason> {
    let declared = buffer.byte_length.0;
    if declared > MAX_FILE_BYTES {
        return Err(ImportReason::TooLarge {
            what: format!("the size of buffer {index} in bytes"),
            count: declared,
            limit: MAX_FILE_BYTES,
        });
    }
    let data = match &buffer.uri {
        None if index == 0 => Cow::Borrowed(bin.ok_or_else(|| ImportReason::MissingBuffer {
            buffer: index,
            why: "it has no address (uri) and the file has no binary chunk".into(),
        })?),
        None => {
            return Err(ImportReason::MissingBuffer {
                buffer: index,
                why: "it has no address (uri); only the first buffer of a .glb file may leave \
                      it out"
                    .into(),
            });
        }
        Some(uri)
            if uri
                .get(..5)
                .is_some_and(|s| s.eq_ignore_ascii_case("data:")) =>
        {
            Cow::Owned(decode_data_uri(index, uri)?)
        }
        Some(uri) => {
            let path = resolve_uri(index, uri, base_dir)?;
            Cow::Owned(
                read_limited(&path).map_err(|e| ImportReason::MissingBuffer {
                    buffer: index,
                    why: format!("the file {uri:?} cannot be read: {e}"),
                })?,
            )
        }
    };
    if (data.len() as u64) < declared {
        return Err(ImportReason::MissingBuffer {
            buffer: index,
            why: format!(
                "it should have {declared} bytes, but only {} are there",
                data.len()
            ),
        });
    }
    Ok(data)
}

/// Decodes `data:[<media type>][;base64],<data>`.
fn decode_data_uri(index: usize, uri: &str) -> Result<Vec<u8>, ImportReason> {
    let rest = uri.get(5..).unwrap_or("");
    let Some((header, payload)) = rest.split_once(',') else {
        return Err(ImportReason::Invalid(format!(
            "buffer {index} has an embedded data address without a comma"
        )));
    };
    let mut params = header.split(';');
    let media = params.next().unwrap_or("").trim().to_ascii_lowercase();
    let base64 = params.any(|p| p.trim().eq_ignore_ascii_case("base64"));
    if !matches!(
        media.as_str(),
        "" | "application/octet-stream" | "application/gltf-buffer"
    ) {
        return Err(ImportReason::Unsupported(format!(
            "buffer {index} is embedded as {media:?} instead of binary data"
        )));
    }
    if !base64 {
        return Err(ImportReason::Unsupported(format!(
            "buffer {index} is embedded without base64 encoding"
        )));
    }
    let engine = base64::engine::GeneralPurpose::new(
        &base64::alphabet::STANDARD,
        base64::engine::GeneralPurposeConfig::new()
            .with_decode_padding_mode(base64::engine::DecodePaddingMode::Indifferent),
    );
    engine.decode(payload.trim()).map_err(|e| {
        ImportReason::Invalid(format!(
            "buffer {index} has broken embedded (base64) data: {e}"
        ))
    })
}

/// Percent-decodes a URI; `None` for a broken escape or non-UTF-8 result.
fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while let Some(&b) = bytes.get(i) {
        if b == b'%' {
            let hex = bytes.get(i + 1..i + 3)?;
            let hex = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Turns a relative buffer URI into a path inside `base_dir`, refusing
/// anything else: schemes (`http:`, `file:`), drive letters, absolute paths,
/// `..` leading out of the folder, and links pointing out of it.
fn resolve_uri(index: usize, uri: &str, base_dir: Option<&Path>) -> Result<PathBuf, ImportReason> {
    let refuse = |why: &str| ImportReason::UnsafeUri {
        uri: uri.to_owned(),
        why: why.to_owned(),
    };
    let decoded = percent_decode(uri).ok_or_else(|| refuse("it contains a broken %-escape"))?;
    if decoded.is_empty() {
        return Err(refuse("it is empty"));
    }
    if decoded.contains('\0') {
        return Err(refuse("it contains a zero byte"));
    }
    if decoded.contains(':') {
        return Err(refuse(
            "it names another place (a web address, a drive or a scheme like file:); only \
             files in the model's own folder are read",
        ));
    }
    if decoded.starts_with('/') || decoded.starts_with('\\') {
        return Err(refuse(
            "it is an absolute path; only files in the model's own folder are read",
        ));
    }
    let mut depth = 0usize;
    for part in decoded.split(['/', '\\']) {
        match part {
            "" | "." => {}
            ".." => {
                depth = depth
                    .checked_sub(1)
                    .ok_or_else(|| refuse("it leads out of the model's folder"))?;
            }
            _ => depth += 1,
        }
    }
    let relative = Path::new(&decoded);
    if relative
        .components()
        .any(|c| matches!(c, Component::RootDir | Component::Prefix(_)))
    {
        return Err(refuse(
            "it is an absolute path; only files in the model's own folder are read",
        ));
    }
    let Some(base_dir) = base_dir else {
        return Err(refuse(
            "the model was not opened from a folder, so no file next to it can be read",
        ));
    };
    let missing = |e: std::io::Error| ImportReason::MissingBuffer {
        buffer: index,
        why: format!("the file {decoded:?} next to the model cannot be found ({e})"),
    };
    let base = base_dir.canonicalize().map_err(missing)?;
    let path = base.join(relative).canonicalize().map_err(missing)?;
    if !path.starts_with(&base) {
        return Err(refuse(
            "it leads out of the model's folder (through a link)",
        ));
    }
    if !path.is_file() {
        return Err(ImportReason::MissingBuffer {
            buffer: index,
            why: format!("{decoded:?} is not a file"),
        });
    }
    Ok(path)
}

// ------------------------------------------------------------- accessors ---

/// The bytes of an accessor, checked to hold all its elements.
struct Elements<'b> {
    bytes: &'b [u8],
    stride: usize,
    size: usize,
    count: usize,
}

impl Elements<'_> {
    fn get(&self, k: usize) -> Option<&[u8]> {
        let start = k.checked_mul(self.stride)?;
        self.bytes.get(start..start.checked_add(self.size)?)
    }
}

fn component_name(c: ComponentType) -> &'static str {
    match c {
        ComponentType::I8 => "8-bit signed integers",
        ComponentType::U8 => "8-bit unsigned integers",
        ComponentType::I16 => "16-bit signed integers",
        ComponentType::U16 => "16-bit unsigned integers",
        ComponentType::U32 => "32-bit unsigned integers",
        ComponentType::F32 => "32-bit floats",
    }
}

/// Looks up accessor `index` and checks that it lies inside its buffer view
/// and the view inside its buffer, before touching any data.
fn accessor_elements<'b>(
    root: &Root,
    buffers: &'b mut Buffers<'_>,
    index: usize,
) -> Result<(ComponentType, Type, Elements<'b>), ImportReason> {
    let accessor = root.accessors.get(index).ok_or_else(|| {
        ImportReason::Invalid(format!("accessor {index} is used but does not exist"))
    })?;
    let count = accessor.count.0;
    if count > MAX_ELEMENTS as u64 {
        return Err(ImportReason::TooLarge {
            what: format!("the element count of accessor {index}"),
            count,
            limit: MAX_ELEMENTS as u64,
        });
    }
    if accessor.sparse.is_some() {
        return Err(ImportReason::Unsupported(format!(
            "accessor {index} is sparse (it stores only the values that differ); sparse \
             accessors are not supported"
        )));
    }
    let (Checked::Valid(component), Checked::Valid(dims)) =
        (&accessor.component_type, &accessor.type_)
    else {
        return Err(ImportReason::Invalid(format!(
            "accessor {index} has an unknown component type or element type"
        )));
    };
    let (component, dims) = (component.0, *dims);
    let Some(view_index) = accessor.buffer_view.map(|v| v.value()) else {
        return Err(ImportReason::Unsupported(format!(
            "accessor {index} has no buffer view (all its values would be zero)"
        )));
    };
    let view = root.buffer_views.get(view_index).ok_or_else(|| {
        ImportReason::Invalid(format!(
            "accessor {index} uses buffer view {view_index}, which does not exist"
        ))
    })?;
    let buffer_index = view.buffer.value();
    let buffer_len = root
        .buffers
        .get(buffer_index)
        .ok_or_else(|| {
            ImportReason::Invalid(format!(
                "buffer view {view_index} uses buffer {buffer_index}, which does not exist"
            ))
        })?
        .byte_length
        .0;
    let view_offset = view.byte_offset.map_or(0, |o| o.0);
    let view_len = view.byte_length.0;
    let view_end = view_offset.saturating_add(view_len);
    if view_end > buffer_len {
        return Err(ImportReason::BufferViewOutOfBounds {
            view: view_index,
            needed: view_end,
            available: buffer_len,
        });
    }
    let size = component.size() * dims.multiplicity();
    let stride = view.byte_stride.map_or(size, |s| s.0).max(1);
    let offset = accessor.byte_offset.map_or(0, |o| o.0);
    let needed = match count.checked_sub(1) {
        None => offset,
        Some(last) => (stride as u64)
            .saturating_mul(last)
            .saturating_add(offset)
            .saturating_add(size as u64),
    };
    if needed > view_len {
        return Err(ImportReason::AccessorOutOfBounds {
            accessor: index,
            needed,
            available: view_len,
        });
    }
    let data = buffers.get(buffer_index)?;
    // In range: needed <= view_len and view_end <= buffer_len <= data.len().
    let start = view_offset.saturating_add(offset);
    let end = view_offset.saturating_add(needed);
    let bytes = usize::try_from(start)
        .ok()
        .zip(usize::try_from(end).ok())
        .and_then(|(s, e)| data.get(s..e))
        .ok_or(ImportReason::AccessorOutOfBounds {
            accessor: index,
            needed,
            available: view_len,
        })?;
    Ok((
        component,
        dims,
        Elements {
            bytes,
            stride,
            size,
            count: count as usize,
        },
    ))
}

fn read_positions(
    root: &Root,
    buffers: &mut Buffers<'_>,
    index: usize,
) -> Result<Vec<Vec3>, ImportReason> {
    let (component, dims, elements) = accessor_elements(root, buffers, index)?;
    if component != ComponentType::F32 || dims != Type::Vec3 {
        return Err(ImportReason::Unsupported(format!(
            "the positions (accessor {index}) are stored as {} × {}; only 3 × 32-bit floats \
             are supported",
            dims.multiplicity(),
            component_name(component)
        )));
    }
    (0..elements.count)
        .map(|k| {
            let b = elements.get(k).unwrap_or(&[]);
            let f = |i: usize| {
                b.get(i..i + 4)
                    .and_then(|x| <[u8; 4]>::try_from(x).ok())
                    .map(f32::from_le_bytes)
            };
            match (f(0), f(4), f(8)) {
                (Some(x), Some(y), Some(z)) => Ok(Vec3::new(x, y, z)),
                _ => Err(ImportReason::AccessorOutOfBounds {
                    accessor: index,
                    needed: (k * elements.stride + elements.size) as u64,
                    available: elements.bytes.len() as u64,
                }),
            }
        })
        .collect()
}

fn read_indices(
    root: &Root,
    buffers: &mut Buffers<'_>,
    index: usize,
) -> Result<Vec<u32>, ImportReason> {
    let (component, dims, elements) = accessor_elements(root, buffers, index)?;
    let read: fn(&[u8]) -> Option<u32> = match (component, dims) {
        (ComponentType::U8, Type::Scalar) => |b| b.first().copied().map(u32::from),
        (ComponentType::U16, Type::Scalar) => |b| {
            b.get(..2)
                .and_then(|x| <[u8; 2]>::try_from(x).ok())
                .map(|x| u32::from(u16::from_le_bytes(x)))
        },
        (ComponentType::U32, Type::Scalar) => |b| {
            b.get(..4)
                .and_then(|x| <[u8; 4]>::try_from(x).ok())
                .map(u32::from_le_bytes)
        },
        _ => {
            return Err(ImportReason::Invalid(format!(
                "the indices (accessor {index}) are stored as {} × {}, but must be single \
                 unsigned integers",
                dims.multiplicity(),
                component_name(component)
            )));
        }
    };
    (0..elements.count)
        .map(|k| {
            elements
                .get(k)
                .and_then(read)
                .ok_or_else(|| ImportReason::AccessorOutOfBounds {
                    accessor: index,
                    needed: (k * elements.stride + elements.size) as u64,
                    available: elements.bytes.len() as u64,
                })
        })
        .collect()
}

// ----------------------------------------------------------------- scene ---

/// The root nodes of the scene that is shown: the default scene's, else the
/// first scene's; a file without scenes uses its root nodes (nodes that are
/// nobody's child), and one without nodes `None`: every mesh, untransformed.
fn scene_roots(root: &Root) -> Result<Option<Vec<usize>>, ImportReason> {
    let scene = match root.scene {
        Some(s) => Some(root.scenes.get(s.value()).ok_or_else(|| {
            ImportReason::Invalid(format!("the default scene {} does not exist", s.value()))
        })?),
        None => root.scenes.first(),
    };
    if let Some(scene) = scene {
        return Ok(Some(scene.nodes.iter().map(json::Index::value).collect()));
    }
    if root.nodes.is_empty() {
        return Ok(None);
    }
    let mut is_child = vec![false; root.nodes.len()];
    for child in root
        .nodes
        .iter()
        .filter_map(|n| n.children.as_ref())
        .flatten()
    {
        if let Some(flag) = is_child.get_mut(child.value()) {
            *flag = true;
        }
    }
    let roots: Vec<usize> = (0..root.nodes.len())
        .filter(|&i| !is_child.get(i).copied().unwrap_or(true))
        .collect();
    if roots.is_empty() {
        return Err(ImportReason::Invalid(
            "every node is the child of another node, so the node hierarchy has a loop".into(),
        ));
    }
    Ok(Some(roots))
}

/// What the node tree below a node (or a whole scene) adds up to, counted
/// with saturating arithmetic from the accessors' declared counts, without
/// reading any data.
#[derive(Clone, Copy, Default, Debug, PartialEq)]
struct Totals {
    /// Nodes visited while walking the tree (a shared child once per parent).
    visits: u64,
    /// Meshes placed.
    instances: u64,
    /// Vertices those instances add (upper bound).
    vertices: u64,
    /// Face corners those instances add (upper bound: 3 per triangle).
    corners: u64,
}

impl Totals {
    fn add(self, other: Totals) -> Totals {
        Totals {
            visits: self.visits.saturating_add(other.visits),
            instances: self.instances.saturating_add(other.instances),
            vertices: self.vertices.saturating_add(other.vertices),
            corners: self.corners.saturating_add(other.corners),
        }
    }

    /// One instance of each mesh: its triangle primitives' vertex counts and
    /// at most three corners per triangle. Dangling references count 0 here
    /// and are reported when the mesh is read.
    fn of_meshes(root: &Root) -> Vec<Totals> {
        let count =
            |i: json::Index<json::Accessor>| root.accessors.get(i.value()).map_or(0, |a| a.count.0);
        root.meshes
            .iter()
            .map(|mesh| {
                let mut t = Totals {
                    instances: 1,
                    ..Totals::default()
                };
                for primitive in &mesh.primitives {
                    let Checked::Valid(mode) = primitive.mode else {
                        continue;
                    };
                    let vertices = primitive
                        .attributes
                        .get(&Checked::Valid(Semantic::Positions))
                        .map_or(0, |&i| count(i));
                    let n = primitive.indices.map_or(vertices, count);
                    let corners = match mode {
                        Mode::Triangles => n,
                        Mode::TriangleStrip | Mode::TriangleFan => {
                            n.saturating_sub(2).saturating_mul(3)
                        }
                        _ => continue, // Points and lines add nothing.
                    };
                    t.vertices = t.vertices.saturating_add(vertices);
                    t.corners = t.corners.saturating_add(corners);
                }
                t
            })
            .collect()
    }

    /// The totals of the scene with root nodes `roots` (`None`: every mesh
    /// once). Refuses node loops and hierarchies deeper than
    /// [`MAX_NODE_DEPTH`]. Each node's totals are computed once and reused
    /// for every parent that shares it, so this is linear in the number of
    /// nodes and child references however often the tree repeats itself.
    fn of_scene(root: &Root, roots: Option<&[usize]>) -> Result<Totals, ImportReason> {
        let meshes = Totals::of_meshes(root);
        let Some(roots) = roots else {
            return Ok(meshes.into_iter().fold(Totals::default(), Totals::add));
        };
        let mut count = NodeCount {
            root,
            meshes: &meshes,
            memo: vec![NodeState::Unseen; root.nodes.len()],
        };
        let mut total = Totals::default();
        for &node in roots {
            total = total.add(count.node(node, 0)?);
        }
        Ok(total)
    }

    /// Refuses a scene that needs more than the limits, naming the figure:
    /// vertices, face corners, then node visits.
    fn check(&self) -> Result<(), ImportReason> {
        let instances = self.instances;
        for (what, count) in [("vertices", self.vertices), ("face corners", self.corners)] {
            if count > MAX_ELEMENTS as u64 {
                return Err(ImportReason::TooLarge {
                    what: format!(
                        "the number of {what} of the {} mesh instances its nodes place",
                        crate::units::count(instances)
                    ),
                    count,
                    limit: MAX_ELEMENTS as u64,
                });
            }
        }
        if self.visits > MAX_NODE_VISITS as u64 {
            return Err(ImportReason::TooLarge {
                what: "the number of node visits in the scene".into(),
                count: self.visits,
                limit: MAX_NODE_VISITS as u64,
            });
        }
        Ok(())
    }
}

#[derive(Clone, Copy)]
enum NodeState {
    Unseen,
    /// On the path from the root being counted: meeting it again is a loop.
    Open,
    Done(Totals),
}

/// Memoised [`Totals`] of each node's subtree.
struct NodeCount<'a> {
    root: &'a Root,
    meshes: &'a [Totals],
    memo: Vec<NodeState>,
}

impl NodeCount<'_> {
    fn node(&mut self, index: usize, depth: usize) -> Result<Totals, ImportReason> {
        if depth > MAX_NODE_DEPTH {
            return Err(ImportReason::Unsupported(format!(
                "a node hierarchy deeper than {MAX_NODE_DEPTH} levels"
            )));
        }
        let missing = || ImportReason::Invalid(format!("node {index} is used but does not exist"));
        let node = self.root.nodes.get(index).ok_or_else(missing)?;
        let slot = self.memo.get_mut(index).ok_or_else(missing)?;
        match *slot {
            NodeState::Done(totals) => return Ok(totals),
            NodeState::Open => {
                return Err(ImportReason::Invalid(format!(
                    "node {index} is its own ancestor (the node hierarchy has a loop)"
                )));
            }
            NodeState::Unseen => *slot = NodeState::Open,
        }
        let mut totals = Totals {
            visits: 1,
            ..Totals::default()
        };
        if let Some(mesh) = node.mesh {
            // A dangling mesh reference is reported when the mesh is read.
            let mesh = self.meshes.get(mesh.value()).copied().unwrap_or(Totals {
                instances: 1,
                ..Totals::default()
            });
            totals = totals.add(mesh);
        }
        for child in node.children.iter().flatten() {
            totals = totals.add(self.node(child.value(), depth + 1)?);
        }
        if let Some(slot) = self.memo.get_mut(index) {
            *slot = NodeState::Done(totals);
        }
        Ok(totals)
    }
}

/// Every mesh placed in the scene with root nodes `roots` (see
/// [`scene_roots`]), with its node's world transform. Call it only after
/// [`Totals::check`]: the list has one entry per instance.
fn mesh_instances(
    root: &Root,
    roots: Option<&[usize]>,
) -> Result<Vec<(usize, Mat4)>, ImportReason> {
    let Some(roots) = roots else {
        return Ok((0..root.meshes.len())
            .map(|m| (m, Mat4::IDENTITY))
            .collect());
    };
    let mut walk = Walk {
        root,
        on_path: vec![false; root.nodes.len()],
        visits: 0,
        out: Vec::new(),
    };
    for &node in roots {
        walk.visit(node, Mat4::IDENTITY, 0)?;
    }
    Ok(walk.out)
}

struct Walk<'a> {
    root: &'a Root,
    on_path: Vec<bool>,
    visits: usize,
    out: Vec<(usize, Mat4)>,
}

impl Walk<'_> {
    fn visit(&mut self, index: usize, parent: Mat4, depth: usize) -> Result<(), ImportReason> {
        if depth > MAX_NODE_DEPTH {
            return Err(ImportReason::Unsupported(format!(
                "a node hierarchy deeper than {MAX_NODE_DEPTH} levels"
            )));
        }
        self.visits += 1;
        if self.visits > MAX_NODE_VISITS {
            return Err(ImportReason::TooLarge {
                what: "the number of node visits in the scene".into(),
                count: self.visits as u64,
                limit: MAX_NODE_VISITS as u64,
            });
        }
        let node = self.root.nodes.get(index).ok_or_else(|| {
            ImportReason::Invalid(format!("node {index} is used but does not exist"))
        })?;
        match self.on_path.get_mut(index) {
            Some(flag) if !*flag => *flag = true,
            _ => {
                return Err(ImportReason::Invalid(format!(
                    "node {index} is its own ancestor (the node hierarchy has a loop)"
                )));
            }
        }
        let world = parent * local_transform(index, node)?;
        if let Some(mesh) = node.mesh {
            self.out.push((mesh.value(), world));
        }
        for child in node.children.iter().flatten() {
            self.visit(child.value(), world, depth + 1)?;
        }
        if let Some(flag) = self.on_path.get_mut(index) {
            *flag = false;
        }
        Ok(())
    }
}

fn local_transform(index: usize, node: &json::Node) -> Result<Mat4, ImportReason> {
    let m = if let Some(m) = node.matrix {
        Mat4::from_cols_array(&m)
    } else {
        let t = Vec3::from(node.translation.unwrap_or([0.0; 3]));
        let s = Vec3::from(node.scale.unwrap_or([1.0; 3]));
        let q = Quat::from_array(node.rotation.as_ref().map_or([0.0, 0.0, 0.0, 1.0], |r| r.0));
        let q = if q.is_finite() && q.length_squared() > 0.0 {
            q.normalize()
        } else {
            Quat::IDENTITY
        };
        Mat4::from_scale_rotation_translation(s, q, t)
    };
    if m.is_finite() {
        Ok(m)
    } else {
        Err(ImportReason::Invalid(format!(
            "node {index} has a transform with numbers that are not finite"
        )))
    }
}

// ------------------------------------------------------------ primitives ---

#[derive(Clone, Copy)]
struct Where {
    mesh: usize,
    primitive: usize,
}

/// The merged mesh being built.
#[derive(Default)]
struct Builder {
    positions: Vec<Vec3>,
    sizes: Vec<u32>,
    indices: Vec<u32>,
    /// Primitives drawn as triangles, strips or fans that were read.
    triangle_primitives: usize,
}

fn add_primitive(
    root: &Root,
    buffers: &mut Buffers<'_>,
    primitive: &json::mesh::Primitive,
    at: Where,
    world: Mat4,
    out: &mut Builder,
) -> Result<(), ImportReason> {
    let Checked::Valid(mode) = primitive.mode else {
        return Err(ImportReason::Invalid(format!(
            "mesh {}, primitive {} has an unknown drawing mode",
            at.mesh, at.primitive
        )));
    };
    if !matches!(
        mode,
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
    ) {
        return Ok(()); // Points and lines have no faces.
    }
    out.triangle_primitives += 1;
    let positions_index = primitive
        .attributes
        .get(&Checked::Valid(Semantic::Positions))
        .ok_or(ImportReason::MissingPositions {
            mesh: at.mesh,
            primitive: at.primitive,
        })?
        .value();
    let local = read_positions(root, buffers, positions_index)?;
    let non_finite = |vertex| ImportReason::NonFinite {
        mesh: at.mesh,
        primitive: at.primitive,
        vertex,
    };
    if let Some(vertex) = local.iter().position(|p| !p.is_finite()) {
        return Err(non_finite(vertex));
    }
    let corners = match primitive.indices {
        Some(i) => read_indices(root, buffers, i.value())?,
        None => (0..local.len() as u32).collect(),
    };
    if let Some(&index) = corners.iter().find(|&&i| i as usize >= local.len()) {
        return Err(ImportReason::IndexOutOfRange {
            mesh: at.mesh,
            primitive: at.primitive,
            index: u64::from(index),
            vertex_count: local.len(),
        });
    }
    let triangles = assemble_triangles(mode, &corners, at)?;
    let (sizes, indices) = match mode {
        Mode::Triangles => rebuild_polygons(&primitive.extras, &triangles),
        _ => None,
    }
    .unwrap_or_else(|| (vec![3; triangles.len()], triangles.concat()));

    let total_positions = out.positions.len() + local.len();
    let total_corners = out.indices.len() + indices.len();
    for (what, count) in [
        ("the number of vertices", total_positions),
        ("the number of face corners", total_corners),
    ] {
        if count > MAX_ELEMENTS {
            return Err(ImportReason::TooLarge {
                what: what.into(),
                count: count as u64,
                limit: MAX_ELEMENTS as u64,
            });
        }
    }
    let base = out.positions.len() as u32;
    for (vertex, p) in local.into_iter().enumerate() {
        let q = world.transform_point3(p);
        if !q.is_finite() {
            return Err(non_finite(vertex));
        }
        if let Some(&value) = q.to_array().iter().find(|c| c.abs() > MAX_COORDINATE) {
            return Err(ImportReason::CoordinateTooLarge {
                mesh: at.mesh,
                primitive: at.primitive,
                vertex,
                value,
            });
        }
        out.positions.push(q);
    }
    // A mirroring transform turns counter-clockwise faces clockwise; reverse
    // them so the front stays the front (as the glTF specification asks).
    let mirror = world.determinant() < 0.0;
    let mut start = 0usize;
    for &n in &sizes {
        let face = indices.get(start..start + n as usize).unwrap_or(&[]);
        start += n as usize;
        if let Some((&first, rest)) = face.split_first() {
            out.indices.push(base + first);
            if mirror {
                out.indices.extend(rest.iter().rev().map(|&i| base + i));
            } else {
                out.indices.extend(rest.iter().map(|&i| base + i));
            }
        }
        out.sizes.push(n);
    }
    Ok(())
}

/// Triangles of a `TRIANGLES`, `TRIANGLE_STRIP` or `TRIANGLE_FAN` primitive, all
/// counter-clockwise. Degenerate strip and fan triangles (which join strips)
/// are dropped.
fn assemble_triangles(
    mode: Mode,
    corners: &[u32],
    at: Where,
) -> Result<Vec<[u32; 3]>, ImportReason> {
    let degenerate = |[a, b, c]: [u32; 3]| a == b || b == c || a == c;
    Ok(match mode {
        Mode::Triangles => {
            if !corners.len().is_multiple_of(3) {
                return Err(ImportReason::Invalid(format!(
                    "mesh {}, primitive {} has {} corner indices, which is not a multiple of 3",
                    at.mesh,
                    at.primitive,
                    corners.len()
                )));
            }
            corners
                .chunks_exact(3)
                .filter_map(|c| <[u32; 3]>::try_from(c).ok())
                .collect()
        }
        Mode::TriangleStrip => corners
            .windows(3)
            .enumerate()
            .filter_map(|(i, w)| match *w {
                [a, b, c] if i % 2 == 0 => Some([a, b, c]),
                [a, b, c] => Some([a, c, b]),
                _ => None,
            })
            .filter(|t| !degenerate(*t))
            .collect(),
        Mode::TriangleFan => match corners.split_first() {
            Some((&first, rest)) => rest
                .windows(2)
                .filter_map(|w| match *w {
                    [b, c] => Some([first, b, c]),
                    _ => None,
                })
                .filter(|t| !degenerate(*t))
                .collect(),
            None => Vec::new(),
        },
        _ => Vec::new(),
    })
}

/// Rebuilds the polygons a gfxlab file was fanned from, using the face sizes
/// in the primitive's `extras`. `None` (keep the triangles) unless the sizes
/// fit the triangles exactly: `Σ (n − 2)` triangles, and each polygon's
/// triangles form a fan `(v₀, vᵢ, vᵢ₊₁)` around its first vertex.
fn rebuild_polygons(extras: &json::Extras, triangles: &[[u32; 3]]) -> Option<(Vec<u32>, Vec<u32>)> {
    let value: serde_json::Value = serde_json::from_str(extras.as_ref()?.get()).ok()?;
    let sizes = value.get(FACE_SIZES_KEY)?.as_array()?;
    let mut fan_count = 0u64;
    let mut parsed = Vec::with_capacity(sizes.len());
    for size in sizes {
        let n = u32::try_from(size.as_u64()?).ok().filter(|&n| n >= 3)?;
        fan_count += u64::from(n - 2);
        parsed.push(n);
    }
    if fan_count != triangles.len() as u64 {
        return None;
    }
    let mut indices = Vec::with_capacity(triangles.len() + 2 * parsed.len());
    let mut tris = triangles.iter();
    for &n in &parsed {
        let &[first, second, mut last] = tris.next()?;
        indices.extend([first, second, last]);
        for _ in 3..n {
            let &[a, b, c] = tris.next()?;
            if a != first || b != last {
                return None;
            }
            indices.push(c);
            last = c;
        }
    }
    Some((parsed, indices))
}

// ---------------------------------------------------------------- export ---

#[derive(Serialize)]
struct GlbRoot<'a> {
    asset: GlbAsset,
    scene: u32,
    scenes: [GlbScene; 1],
    nodes: [GlbNode; 1],
    meshes: [GlbMesh<'a>; 1],
    buffers: [GlbBuffer; 1],
    #[serde(rename = "bufferViews")]
    buffer_views: [GlbView; 2],
    accessors: [GlbAccessor; 2],
}

#[derive(Serialize)]
struct GlbAsset {
    version: &'static str,
    generator: &'static str,
}

#[derive(Serialize)]
struct GlbScene {
    nodes: [u32; 1],
}

#[derive(Serialize)]
struct GlbNode {
    mesh: u32,
}

#[derive(Serialize)]
struct GlbMesh<'a> {
    primitives: [GlbPrimitive<'a>; 1],
}

#[derive(Serialize)]
struct GlbPrimitive<'a> {
    attributes: GlbAttributes,
    indices: u32,
    mode: u32,
    extras: GlbExtras<'a>,
}

#[derive(Serialize)]
struct GlbAttributes {
    #[serde(rename = "POSITION")]
    position: u32,
}

#[derive(Serialize)]
struct GlbExtras<'a> {
    gfxlab_face_sizes: &'a [u32],
}

#[derive(Serialize)]
struct GlbBuffer {
    #[serde(rename = "byteLength")]
    byte_length: usize,
}

#[derive(Serialize)]
struct GlbView {
    buffer: u32,
    #[serde(rename = "byteOffset")]
    byte_offset: usize,
    #[serde(rename = "byteLength")]
    byte_length: usize,
    target: u32,
}

#[derive(Serialize)]
struct GlbAccessor {
    #[serde(rename = "bufferView")]
    buffer_view: u32,
    #[serde(rename = "componentType")]
    component_type: u32,
    count: usize,
    #[serde(rename = "type")]
    kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    min: Option<[f32; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    max: Option<[f32; 3]>,
}

/// Writes the mesh as binary glTF (GLB).
///
/// One node, one mesh, one TRIANGLES primitive: every n-gon becomes the fan
/// of `n − 2` triangles of [`Mesh::fan_triangles`], indices are 32-bit, and
/// the positions accessor carries `min`/`max` as the specification requires.
/// The primitive's `extras` hold `{"gfxlab_face_sizes": [4, 4, 3, …]}` so
/// that gfxlab gets the exact polygons back on import; other programs just
/// see triangles. No normals are written (viewers compute them).
///
/// The output is deterministic: the same mesh always gives the same bytes.
pub fn write_glb(mesh: &Mesh) -> Vec<u8> {
    let sizes: Vec<u32> = mesh.face_sizes().collect();
    let mut bin = Vec::new();
    for p in mesh.positions() {
        for c in p.to_array() {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let positions_len = bin.len();
    let mut corner_count = 0;
    for t in mesh.fan_triangles() {
        for i in t.corners {
            bin.extend_from_slice(&i.to_le_bytes());
        }
        corner_count += 3;
    }
    let bounds = mesh.bounding_box();
    let root = GlbRoot {
        asset: GlbAsset {
            version: "2.0",
            generator: "gfxlab",
        },
        scene: 0,
        scenes: [GlbScene { nodes: [0] }],
        nodes: [GlbNode { mesh: 0 }],
        meshes: [GlbMesh {
            primitives: [GlbPrimitive {
                attributes: GlbAttributes { position: 0 },
                indices: 1,
                mode: 4,
                extras: GlbExtras {
                    gfxlab_face_sizes: &sizes,
                },
            }],
        }],
        buffers: [GlbBuffer {
            byte_length: bin.len(),
        }],
        buffer_views: [
            GlbView {
                buffer: 0,
                byte_offset: 0,
                byte_length: positions_len,
                target: 34962, // ARRAY_BUFFER
            },
            GlbView {
                buffer: 0,
                byte_offset: positions_len,
                byte_length: bin.len() - positions_len,
                target: 34963, // ELEMENT_ARRAY_BUFFER
            },
        ],
        accessors: [
            GlbAccessor {
                buffer_view: 0,
                component_type: 5126, // FLOAT
                count: mesh.vertex_count(),
                kind: "VEC3",
                min: Some(bounds.min.to_array()),
                max: Some(bounds.max.to_array()),
            },
            GlbAccessor {
                buffer_view: 1,
                component_type: 5125, // UNSIGNED_INT
                count: corner_count,
                kind: "SCALAR",
                min: None,
                max: None,
            },
        ],
    };
    // Serialising plain structs of numbers and strings cannot fail.
    let mut json = serde_json::to_vec(&root).unwrap_or_default();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

/// Write a text glTF (`.gltf`) of the mesh: the same document as
/// [`write_glb`], with the binary buffer embedded as a base64 `data:` URI so
/// the file stands alone.
pub fn write_gltf(mesh: &Mesh) -> String {
    use base64::Engine as _;
    let glb = write_glb(mesh);
    let chunk = |offset: usize| -> Option<(&[u8], usize)> {
        let len = u32::from_le_bytes(glb.get(offset..offset + 4)?.try_into().ok()?) as usize;
        Some((glb.get(offset + 8..offset + 8 + len)?, offset + 8 + len))
    };
    let Some((json, next)) = chunk(12) else {
        return String::new();
    };
    let Some((bin, _)) = chunk(next) else {
        return String::new();
    };
    let Ok(mut root) = serde_json::from_slice::<serde_json::Value>(json) else {
        return String::new();
    };
    if let Some(buffer) = root
        .pointer_mut("/buffers/0")
        .and_then(|b| b.as_object_mut())
    {
        let encoded = base64::engine::general_purpose::STANDARD.encode(bin);
        buffer.insert(
            "uri".to_owned(),
            format!("data:application/octet-stream;base64,{encoded}").into(),
        );
    }
    serde_json::to_string_pretty(&root).unwrap_or_default()
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::io::tests::TempDir;
    use crate::io::{ImportError, load_mesh_bytes, load_mesh_file};
    use crate::mesh::tests::assert_vec_close;
    use crate::shapes;
    use crate::stats::MeshStats;

    fn reason(result: Result<Mesh, ImportError>) -> ImportReason {
        match result {
            Ok(m) => panic!(
                "expected an error, got a mesh with {} faces",
                m.face_count()
            ),
            Err(e) => e.reason,
        }
    }

    fn b64(bytes: &[u8]) -> String {
        base64::engine::general_purpose::STANDARD.encode(bytes)
    }

    fn f32s(values: &[f32]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    fn u16s(values: &[u16]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    /// A foreign glTF: a unit square as two u16-indexed triangles plus a
    /// third triangle, positions then indices in one `data:` buffer.
    struct Foreign {
        positions: Vec<f32>,
        indices: Vec<u16>,
        position_count: Option<usize>,
        mode: u32,
        uri: Option<String>,
        with_positions: bool,
        node: &'static str,
    }

    impl Default for Foreign {
        fn default() -> Self {
            Foreign {
                positions: vec![
                    0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 0.0,
                ],
                indices: vec![0, 1, 2, 0, 2, 3, 1, 4, 2],
                position_count: None,
                mode: 4,
                uri: None,
                with_positions: true,
                node: r#"{"mesh": 0}"#,
            }
        }
    }

    impl Foreign {
        fn buffer(&self) -> Vec<u8> {
            let mut data = f32s(&self.positions);
            data.extend(u16s(&self.indices));
            while !data.len().is_multiple_of(4) {
                data.push(0);
            }
            data
        }

        fn json(&self) -> String {
            let data = self.buffer();
            let pos_len = self.positions.len() * 4;
            let idx_len = self.indices.len() * 2;
            let uri = self
                .uri
                .clone()
                .unwrap_or_else(|| format!("data:application/octet-stream;base64,{}", b64(&data)));
            let uri = serde_json::to_string(&uri).unwrap();
            let count = self.position_count.unwrap_or(self.positions.len() / 3);
            let attributes = if self.with_positions {
                r#"{"POSITION": 0}"#
            } else {
                "{}"
            };
            format!(
                r#"{{
  "asset": {{"version": "2.0", "generator": "hand-written test"}},
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{node}],
  "meshes": [{{"primitives": [{{"attributes": {attributes}, "indices": 1, "mode": {mode}}}]}}],
  "buffers": [{{"byteLength": {len}, "uri": {uri}}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": {pos_len}}},
    {{"buffer": 0, "byteOffset": {pos_len}, "byteLength": {idx_len}}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": {count}, "type": "VEC3",
      "min": [0, 0, 0], "max": [2, 1, 0]}},
    {{"bufferView": 1, "componentType": 5123, "count": {icount}, "type": "SCALAR"}}
  ]
}}"#,
                node = self.node,
                mode = self.mode,
                len = data.len(),
                icount = self.indices.len(),
            )
        }

        fn load(&self) -> Result<Mesh, ImportError> {
            load_mesh_bytes("foreign.gltf", self.json().as_bytes(), None)
        }
    }

    #[test]
    fn round_trip_keeps_quads_exactly() {
        for mesh in [
            shapes::cube(),
            shapes::torus(6, 4, 1.0, 0.3).unwrap(),
            shapes::extraordinary_patch(5, 3).unwrap(),
            shapes::icosahedron_quads(),
        ] {
            let glb = write_glb(&mesh);
            let back = load_mesh_bytes("round.glb", &glb, None).unwrap();
            assert_eq!(back, mesh);
        }
        let cube = load_mesh_bytes("cube.glb", &write_glb(&shapes::cube()), None).unwrap();
        let s = MeshStats::of(&cube);
        assert_eq!((s.faces, s.quads, s.triangles), (6, 6, 0));
    }

    #[test]
    fn round_trip_mixed_polygons() {
        let mesh = Mesh::new(
            vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::Y,
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(2.5, 1.0, 0.0),
                Vec3::new(2.0, 2.0, 0.0),
            ],
            vec![vec![0, 1, 2, 3], vec![1, 4, 2], vec![4, 5, 6, 2, 1]],
        )
        .unwrap();
        let back = load_mesh_bytes("mixed.glb", &write_glb(&mesh), None).unwrap();
        assert_eq!(back, mesh);
    }

    #[test]
    fn written_glb_is_valid_for_the_gltf_crate() {
        // The gltf crate's own (strict) validation accepts our files.
        let glb = write_glb(&shapes::cube());
        let gltf = ::gltf::Gltf::from_slice(&glb).unwrap();
        let mesh = gltf.meshes().next().unwrap();
        let prim = mesh.primitives().next().unwrap();
        assert_eq!(prim.mode(), ::gltf::mesh::Mode::Triangles);
        assert_eq!(prim.indices().unwrap().count(), 36);
        let bb = prim.bounding_box();
        assert_eq!((bb.min, bb.max), ([-1.0; 3], [1.0; 3]));
        assert_eq!(glb.len() % 4, 0);
        assert_eq!(write_glb(&shapes::cube()), glb, "deterministic");
    }

    #[test]
    fn inconsistent_face_sizes_keep_triangles() {
        let mut glb = write_glb(&shapes::cube());
        // Replace the first face size 4 by 5 (same length, sum no longer fits).
        let key = b"\"gfxlab_face_sizes\":[4";
        let at = glb.windows(key.len()).position(|w| w == key).unwrap();
        glb[at + key.len() - 1] = b'5';
        let m = load_mesh_bytes("cube.glb", &glb, None).unwrap();
        assert_eq!(m.face_count(), 12);
        assert_eq!(MeshStats::of(&m).triangles, 12);
    }

    #[test]
    fn rebuild_checks_fans() {
        let extras = Some(
            serde_json::value::RawValue::from_string(r#"{"gfxlab_face_sizes":[4]}"#.into())
                .unwrap(),
        );
        assert_eq!(
            rebuild_polygons(&extras, &[[0, 1, 2], [0, 2, 3]]),
            Some((vec![4], vec![0, 1, 2, 3]))
        );
        // Not a fan around vertex 0.
        assert_eq!(rebuild_polygons(&extras, &[[0, 1, 2], [1, 2, 3]]), None);
        // Fan that skips a vertex.
        assert_eq!(rebuild_polygons(&extras, &[[0, 1, 2], [0, 3, 4]]), None);
        assert_eq!(rebuild_polygons(&extras, &[[0, 1, 2]]), None);
        assert_eq!(rebuild_polygons(&None, &[[0, 1, 2]]), None);
    }

    #[test]
    fn foreign_triangles_import() {
        let m = Foreign::default().load().unwrap();
        let s = MeshStats::of(&m);
        assert_eq!((s.vertices, s.faces, s.triangles, s.quads), (5, 3, 3, 0));
        assert_eq!((s.edges, s.boundary_edges), (7, 5));
        assert_eq!(m.face(2), Some(&[1, 4, 2][..]));
        assert_vec_close(m.face_normals()[0], Vec3::Z, 1e-6);
        // "mode" left out means TRIANGLES.
        let json = Foreign::default().json().replace(r#", "mode": 4"#, "");
        assert!(!json.contains("mode"));
        let same = load_mesh_bytes("foreign.gltf", json.as_bytes(), None).unwrap();
        assert_eq!(same, m);
    }

    #[test]
    fn node_transform_is_applied_and_mirror_keeps_front() {
        let moved = Foreign {
            node: r#"{"mesh": 0, "translation": [10, 0, 0], "scale": [2, 2, 2]}"#,
            ..Foreign::default()
        }
        .load()
        .unwrap();
        assert_eq!(moved.positions()[1], Vec3::new(12.0, 0.0, 0.0));
        let mirrored = Foreign {
            node: r#"{"mesh": 0, "scale": [1, 1, -1], "rotation": [1, 0, 0, 0]}"#,
            ..Foreign::default()
        }
        .load()
        .unwrap();
        // Mirroring Z then rotating 180° about X maps (x, y, z) to (x, −y, z),
        // a reflection that keeps the +Z normal; the triangles' winding is
        // reversed on import so their normals agree.
        let expected = Vec3::Z;
        assert_vec_close(mirrored.positions()[2], Vec3::new(1.0, -1.0, 0.0), 1e-6);
        assert_vec_close(mirrored.face_normals()[0], expected, 1e-6);
    }

    #[test]
    fn nested_nodes_and_instances() {
        let json = Foreign::default().json().replace(
            r#""nodes": [{"mesh": 0}]"#,
            r#""nodes": [{"children": [1, 2], "translation": [0, 5, 0]}, {"mesh": 0}, {"mesh": 0, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 3,0,0,1]}]"#,
        );
        let m = load_mesh_bytes("two.gltf", json.as_bytes(), None).unwrap();
        assert_eq!((m.vertex_count(), m.face_count()), (10, 6));
        assert_eq!(m.positions()[0], Vec3::new(0.0, 5.0, 0.0));
        assert_eq!(m.positions()[5], Vec3::new(3.0, 5.0, 0.0));
        let looped = Foreign::default().json().replace(
            r#""nodes": [{"mesh": 0}]"#,
            r#""nodes": [{"mesh": 0, "children": [1]}, {"children": [0]}]"#,
        );
        assert!(matches!(
            reason(load_mesh_bytes("loop.gltf", looped.as_bytes(), None)),
            ImportReason::Invalid(msg) if msg.contains("loop")
        ));
    }

    #[test]
    fn strips_and_fans() {
        let strip = Foreign {
            indices: vec![0, 1, 3, 2],
            mode: 5,
            ..Foreign::default()
        }
        .load()
        .unwrap();
        assert_eq!(strip.face_count(), 2);
        for n in strip.face_normals() {
            assert_vec_close(n, Vec3::Z, 1e-6);
        }
        let fan = Foreign {
            indices: vec![0, 1, 2, 3],
            mode: 6,
            ..Foreign::default()
        }
        .load()
        .unwrap();
        assert_eq!(fan.face_count(), 2);
        assert_eq!(fan.face(1), Some(&[0, 2, 3][..]));
    }

    #[test]
    fn wrong_magic() {
        let mut glb = write_glb(&shapes::cube());
        glb[..4].copy_from_slice(b"glTf");
        let e = load_mesh_bytes("cube.glb", &glb, None).unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::NotGltf {
                found: "glTf".into()
            }
        );
        assert!(
            e.to_string()
                .starts_with("cannot open cube.glb: it is not a binary glTF file")
        );
    }

    #[test]
    fn truncated_glb() {
        let glb = write_glb(&shapes::cube());
        let cut = &glb[..glb.len() / 2];
        assert_eq!(
            reason(load_mesh_bytes("cube.glb", cut, None)),
            ImportReason::Truncated {
                expected: glb.len() as u64,
                actual: cut.len() as u64
            }
        );
        assert_eq!(
            reason(load_mesh_bytes("cube.glb", &glb[..7], None)),
            ImportReason::Truncated {
                expected: 12,
                actual: 7
            }
        );
        // Header claims fewer bytes than the chunks need.
        let mut short = glb.clone();
        short[8..12].copy_from_slice(&40u32.to_le_bytes());
        assert!(matches!(
            reason(load_mesh_bytes("cube.glb", &short, None)),
            ImportReason::BadGlb(_)
        ));
        // A header length smaller than the header itself must not crash.
        let mut tiny = glb.clone();
        tiny[8..12].copy_from_slice(&3u32.to_le_bytes());
        assert!(matches!(
            reason(load_mesh_bytes("cube.glb", &tiny, None)),
            ImportReason::BadGlb(_)
        ));
        // No binary chunk.
        let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
        let mut no_bin = glb[..20 + json_len].to_vec();
        let len = no_bin.len() as u32;
        no_bin[8..12].copy_from_slice(&len.to_le_bytes());
        assert!(matches!(
            reason(load_mesh_bytes("cube.glb", &no_bin, None)),
            ImportReason::MissingBuffer { buffer: 0, .. }
        ));
    }

    #[test]
    fn broken_json() {
        for text in [
            &b"{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [ "[..],
            b"{}",
            b"{\"asset\": {\"version\": \"2.0\"}, \"accessors\": [{\"count\": -1}]}",
        ] {
            let e = reason(load_mesh_bytes("broken.gltf", text, None));
            assert!(matches!(e, ImportReason::BadJson(_)), "{e:?}");
        }
        let e = load_mesh_bytes("broken.gltf", b"{\"asset\": ", None).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("cannot open broken.gltf: its glTF JSON text is broken: "),
            "{e}"
        );
        assert!(matches!(
            reason(load_mesh_bytes(
                "v1.gltf",
                br#"{"asset": {"version": "1.0"}}"#,
                None
            )),
            ImportReason::Unsupported(_)
        ));
    }

    #[test]
    fn index_out_of_range() {
        let e = Foreign {
            indices: vec![0, 1, 7],
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::IndexOutOfRange {
                mesh: 0,
                primitive: 0,
                index: 7,
                vertex_count: 5
            }
        );
        assert_eq!(
            e.to_string(),
            "cannot open foreign.gltf: mesh 0, primitive 0 refers to vertex 7, but it has only 5 \
             vertices"
        );
    }

    #[test]
    fn nan_coordinate() {
        let mut positions = Foreign::default().positions;
        positions[7] = f32::NAN;
        let e = Foreign {
            positions,
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::NonFinite {
                mesh: 0,
                primitive: 0,
                vertex: 2
            }
        );
        assert!(
            e.to_string()
                .contains("not a finite number (NaN or infinity)")
        );
    }

    #[test]
    fn points_only() {
        for mode in [0, 1, 2, 3] {
            let e = Foreign {
                mode,
                ..Foreign::default()
            }
            .load()
            .unwrap_err();
            assert_eq!(e.reason, ImportReason::NoTriangles);
            assert_eq!(
                e.to_string(),
                "cannot open foreign.gltf: it contains only points or lines, no triangles"
            );
        }
    }

    /// A file whose nodes form a binary tree `depth` levels deep, every
    /// node using its child twice, with the default test mesh at the leaf:
    /// `2^depth` instances of 5 vertices and 9 corners.
    fn shared_tree(depth: usize) -> String {
        let mut nodes: Vec<String> = (1..=depth)
            .map(|i| format!(r#"{{"children": [{i}, {i}]}}"#))
            .collect();
        nodes.push(r#"{"mesh": 0}"#.into());
        Foreign::default().json().replace(
            r#""nodes": [{"mesh": 0}]"#,
            &format!(r#""nodes": [{}]"#, nodes.join(", ")),
        )
    }

    #[test]
    fn shared_children_are_counted_before_anything_is_built() {
        // Small enough: every instance is really there.
        let m = load_mesh_bytes("tree.gltf", shared_tree(3).as_bytes(), None).unwrap();
        assert_eq!((m.vertex_count(), m.face_count()), (8 * 5, 8 * 3));
        // 2^24 instances need 83,886,080 vertices: refused with that figure
        // from the accessors' counts, before any vertex is read.
        let e = load_mesh_bytes("tree.gltf", shared_tree(24).as_bytes(), None).unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::TooLarge {
                what: "the number of vertices of the 16777216 mesh instances its nodes place"
                    .into(),
                count: 5 << 24,
                limit: MAX_ELEMENTS as u64,
            }
        );
        assert!(
            e.to_string()
                .contains("is 83886080, more than the limit of 50000000"),
            "{e}"
        );
        // Deep enough that even the counts saturate: still a clean refusal.
        let e = load_mesh_bytes("tree.gltf", shared_tree(200).as_bytes(), None).unwrap_err();
        assert!(
            matches!(&e.reason, ImportReason::TooLarge { count, .. } if *count == u64::MAX),
            "{e}"
        );
        // The saturated figures read as floors, never as u64::MAX.
        assert!(
            e.to_string().ends_with(
                "the number of vertices of the more than 1.8 \u{d7} 10^19 mesh instances its \
                 nodes place is more than 1.8 \u{d7} 10^19, more than the limit of 50000000"
            ),
            "{e}"
        );
    }

    #[test]
    fn node_visits_are_limited_before_walking() {
        // Nodes without meshes: nothing to build, but 2^21 visits to walk.
        let mut nodes: Vec<String> = (1..=20)
            .map(|i| format!(r#"{{"children": [{i}, {i}]}}"#))
            .collect();
        nodes.push("{}".into());
        nodes.push(r#"{"mesh": 0}"#.into());
        let json = Foreign::default()
            .json()
            .replace(
                r#""nodes": [{"mesh": 0}]"#,
                &format!(r#""nodes": [{}]"#, nodes.join(", ")),
            )
            .replace(r#""nodes": [0]"#, r#""nodes": [0, 21]"#);
        let e = reason(load_mesh_bytes("visits.gltf", json.as_bytes(), None));
        assert_eq!(
            e,
            ImportReason::TooLarge {
                what: "the number of node visits in the scene".into(),
                count: (1 << 21) - 1 + 1,
                limit: MAX_NODE_VISITS as u64,
            }
        );
    }

    #[test]
    fn files_without_anything_to_show_say_so() {
        let none = br#"{"asset": {"version": "2.0"}}"#;
        let e = load_mesh_bytes("none.gltf", none, None).unwrap_err();
        assert_eq!(e.reason, ImportReason::NoMeshes);
        assert_eq!(e.to_string(), "cannot open none.gltf: it has no meshes");
        // Meshes, but the scene places none of them.
        let json = Foreign::default()
            .json()
            .replace(r#""nodes": [{"mesh": 0}]"#, r#""nodes": [{}]"#);
        assert_eq!(
            reason(load_mesh_bytes("e.gltf", json.as_bytes(), None)),
            ImportReason::EmptyScene
        );
        // A triangle primitive with no triangles.
        let json = Foreign::default().json().replace(
            r#""count": 9, "type": "SCALAR""#,
            r#""count": 0, "type": "SCALAR""#,
        );
        assert!(json.contains(r#""count": 0"#));
        assert_eq!(
            reason(load_mesh_bytes("f.gltf", json.as_bytes(), None)),
            ImportReason::NoFaces
        );
        // No scene, and every node is some node's child: a loop, not an
        // empty file.
        let json = Foreign::default()
            .json()
            .replace(r#""scene": 0,"#, "")
            .replace(r#""scenes": [{"nodes": [0]}],"#, "")
            .replace(
                r#""nodes": [{"mesh": 0}]"#,
                r#""nodes": [{"mesh": 0, "children": [1]}, {"children": [0]}]"#,
            );
        assert!(!json.contains("scene"));
        assert!(matches!(
            reason(load_mesh_bytes("l.gltf", json.as_bytes(), None)),
            ImportReason::Invalid(msg) if msg.contains("loop")
        ));
    }

    #[test]
    fn coordinates_beyond_the_bound_are_refused() {
        // Within the bound after the transform: fine.
        let m = Foreign {
            node: r#"{"mesh": 0, "scale": [5e17, 5e17, 5e17]}"#,
            ..Foreign::default()
        }
        .load()
        .unwrap();
        assert_eq!(m.bounding_box().size(), Vec3::new(1e18, 5e17, 0.0));
        // The node's scale takes vertex 4 (2, 0, 0) to 2e18.
        let e = Foreign {
            node: r#"{"mesh": 0, "scale": [1e18, 1e18, 1e18]}"#,
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::CoordinateTooLarge {
                mesh: 0,
                primitive: 0,
                vertex: 4,
                value: 2e18
            }
        );
        assert!(
            e.to_string()
                .ends_with("has the coordinate 2e18, beyond the limit of ±1e18"),
            "{e}"
        );
        // A finite coordinate near f32::MAX, whose box size would overflow.
        let mut positions = Foreign::default().positions;
        positions[3] = 3e38;
        positions[0] = -3e38;
        let e = Foreign {
            positions,
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert!(
            matches!(e.reason, ImportReason::CoordinateTooLarge { vertex: 0, .. }),
            "{e}"
        );
    }

    #[test]
    fn no_positions() {
        let e = Foreign {
            with_positions: false,
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::MissingPositions {
                mesh: 0,
                primitive: 0
            }
        );
    }

    #[test]
    fn accessor_count_larger_than_buffer() {
        let e = Foreign {
            position_count: Some(100),
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::AccessorOutOfBounds {
                accessor: 0,
                needed: 1200,
                available: 60
            }
        );
        // Absurd count: refused before allocating.
        let e = Foreign {
            position_count: Some(4_000_000_000),
            ..Foreign::default()
        }
        .load()
        .unwrap_err();
        assert!(matches!(e.reason, ImportReason::TooLarge { .. }), "{e}");
    }

    #[test]
    fn view_larger_than_buffer() {
        let json = Foreign::default().json().replace(
            r#""byteOffset": 0, "byteLength": 60"#,
            r#""byteOffset": 0, "byteLength": 6000"#,
        );
        assert!(matches!(
            reason(load_mesh_bytes("v.gltf", json.as_bytes(), None)),
            ImportReason::BufferViewOutOfBounds { view: 0, .. }
        ));
        // Declared buffer longer than its data.
        let json = Foreign::default()
            .json()
            .replace(r#""byteLength": 80, "uri""#, r#""byteLength": 800, "uri""#);
        assert!(matches!(
            reason(load_mesh_bytes("b.gltf", json.as_bytes(), None)),
            ImportReason::MissingBuffer { buffer: 0, .. }
        ));
    }

    #[test]
    fn sparse_and_dangling_references() {
        let json = Foreign::default().json().replace(
            r#""count": 5, "type": "VEC3","#,
            r#""count": 5, "type": "VEC3", "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 0}},"#,
        );
        assert!(matches!(
            reason(load_mesh_bytes("s.gltf", json.as_bytes(), None)),
            ImportReason::Unsupported(msg) if msg.contains("sparse")
        ));
        // Out-of-range references must give errors, not crashes.
        for (from, to) in [
            (r#"{"POSITION": 0}"#, r#"{"POSITION": 99}"#),
            (r#""indices": 1"#, r#""indices": 42"#),
            (r#""bufferView": 1,"#, r#""bufferView": 9,"#),
            (r#""scene": 0"#, r#""scene": 3"#),
            (r#""nodes": [0]"#, r#""nodes": [5]"#),
            (r#""nodes": [{"mesh": 0}]"#, r#""nodes": [{"mesh": 8}]"#),
        ] {
            let json = Foreign::default().json().replace(from, to);
            assert!(json.contains(to));
            assert!(
                matches!(
                    reason(load_mesh_bytes("d.gltf", json.as_bytes(), None)),
                    ImportReason::Invalid(_)
                ),
                "{to}"
            );
        }
    }

    fn refused(uri: &str, base: Option<&Path>) -> ImportReason {
        let foreign = Foreign {
            uri: Some(uri.to_owned()),
            ..Foreign::default()
        };
        reason(load_mesh_bytes(
            "model.gltf",
            foreign.json().as_bytes(),
            base,
        ))
    }

    #[test]
    fn unsafe_uris_are_refused() {
        let dir = TempDir::new();
        let model_dir = dir.0.join("model");
        std::fs::create_dir(&model_dir).unwrap();
        // The secret exists, so only the check can stop it being read.
        std::fs::write(dir.0.join("secret.bin"), Foreign::default().buffer()).unwrap();
        for uri in [
            "../secret.bin",
            "sub/../../secret.bin",
            "%2E%2E/secret.bin",
            "..%5Csecret.bin",
            "/etc/passwd",
            "\\\\server\\share\\x.bin",
            "http://x/y.bin",
            "file:///etc/passwd",
            "C:/Windows/win.ini",
            "%zz",
        ] {
            for base in [Some(model_dir.as_path()), None] {
                let r = refused(uri, base);
                assert!(
                    matches!(&r, ImportReason::UnsafeUri { uri: u, .. } if u == uri),
                    "{uri} with base {base:?}: {r:?}"
                );
            }
        }
        let e = refused("http://x/y.bin", None);
        assert!(
            e.to_string()
                .contains("only files in the model's own folder"),
            "{e}"
        );
    }

    #[cfg(unix)]
    #[test]
    fn symlink_out_of_folder_is_refused() {
        let dir = TempDir::new();
        let model_dir = dir.0.join("model");
        std::fs::create_dir(&model_dir).unwrap();
        std::fs::write(dir.0.join("secret.bin"), Foreign::default().buffer()).unwrap();
        std::os::unix::fs::symlink(dir.0.join("secret.bin"), model_dir.join("link.bin")).unwrap();
        assert!(matches!(
            refused("link.bin", Some(&model_dir)),
            ImportReason::UnsafeUri { .. }
        ));
    }

    #[test]
    fn external_buffer_next_to_the_file() {
        let dir = TempDir::new();
        let foreign = Foreign {
            uri: Some("data%20files/buf.bin".into()),
            ..Foreign::default()
        };
        std::fs::create_dir(dir.0.join("data files")).unwrap();
        std::fs::write(dir.0.join("data files").join("buf.bin"), foreign.buffer()).unwrap();
        let path = dir.0.join("model.gltf");
        std::fs::write(&path, foreign.json()).unwrap();
        let m = load_mesh_file(&path).unwrap();
        assert_eq!(m.face_count(), 3);
        // Same bytes without a folder: refused, not read.
        assert!(matches!(
            reason(load_mesh_bytes(
                "model.gltf",
                foreign.json().as_bytes(),
                None
            )),
            ImportReason::UnsafeUri { .. }
        ));
        // Missing file inside the folder.
        let missing = Foreign {
            uri: Some("nothere.bin".into()),
            ..Foreign::default()
        };
        assert!(matches!(
            reason(load_mesh_bytes(
                "model.gltf",
                missing.json().as_bytes(),
                Some(&dir.0)
            )),
            ImportReason::MissingBuffer { buffer: 0, .. }
        ));
    }

    #[test]
    fn glb_from_other_writers() {
        // The gltf crate's own GLB writer, JSON padded with spaces, a foreign
        // JSON referencing the binary chunk.
        let foreign = Foreign::default();
        let json = foreign.json().replace(
            &format!(
                r#""uri": "data:application/octet-stream;base64,{}""#,
                b64(&foreign.buffer())
            ),
            r#""name": "bin""#,
        );
        let glb = ::gltf::binary::Glb {
            header: ::gltf::binary::Header {
                magic: *b"glTF",
                version: 2,
                length: 0,
            },
            json: Cow::Owned(json.into_bytes()),
            bin: Some(Cow::Owned(foreign.buffer())),
        }
        .to_vec()
        .unwrap();
        let m = load_mesh_bytes("other.glb", &glb, None).unwrap();
        assert_eq!((m.vertex_count(), m.face_count()), (5, 3));
        // Misnamed: a GLB called .gltf still loads.
        assert_eq!(load_mesh_bytes("other.gltf", &glb, None).unwrap(), m);
    }

    #[test]
    fn text_gltf_round_trips_the_polygons() {
        let cube = shapes::cube();
        let text = write_gltf(&cube);
        assert!(text.contains("data:application/octet-stream;base64,"));
        let back = load_mesh_bytes("cube.gltf", text.as_bytes(), None).unwrap();
        assert_eq!(back, cube);
    }
}
