//! Buffer data and accessors.
//!
//! A buffer comes from the GLB binary chunk, a `data:` URI, or a file inside
//! the model's own folder (never another place, see [`resolve_uri`]); it is
//! loaded when an accessor first needs it. Every accessor is checked to lie
//! inside its buffer view, and the view inside its buffer, before any of its
//! bytes is read.

use std::borrow::Cow;
use std::path::{Component, Path, PathBuf};

use ::gltf::json::{
    self, Root,
    accessor::{ComponentType, Type},
    validation::Checked,
};
use base64::Engine as _;
use glam::Vec3;

use crate::io::{ImportReason, MAX_FILE_BYTES, read_limited};
use crate::mesh::MAX_ELEMENTS;

/// The buffers of a file, loaded when first needed.
pub(super) struct Buffers<'a> {
    bin: Option<&'a [u8]>,
    base_dir: Option<&'a Path>,
    /// Every buffer of the file, with its bytes once they are loaded.
    all: Vec<(&'a json::Buffer, Option<Cow<'a, [u8]>>)>,
}

impl<'a> Buffers<'a> {
    pub(super) fn new(root: &'a Root, bin: Option<&'a [u8]>, base_dir: Option<&'a Path>) -> Self {
        Buffers {
            bin,
            base_dir,
            all: root.buffers.iter().map(|b| (b, None)).collect(),
        }
    }

    /// The bytes of buffer `index`, at least as many as it declares.
    fn get(&mut self, index: usize) -> Result<&[u8], ImportReason> {
        let (buffer, slot) = self
            .all
            .get_mut(index)
            .ok_or_else(|| ImportReason::Invalid(format!("buffer {index} does not exist")))?;
        let data = match slot.take() {
            Some(data) => data,
            None => load_buffer(index, buffer, self.bin, self.base_dir)?,
        };
        let data: &[u8] = slot.insert(data);
        Ok(data)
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
        Some(uri) => {
            if let Some(body) = data_uri_body(uri) {
                Cow::Owned(decode_data_uri(index, body)?)
            } else {
                let path = resolve_uri(index, uri, base_dir)?;
                Cow::Owned(
                    read_limited(&path).map_err(|e| ImportReason::MissingBuffer {
                        buffer: index,
                        why: format!("the file {uri:?} cannot be read: {e}"),
                    })?,
                )
            }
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

/// What follows `data:` (in any case) in a buffer address; `None` when it
/// is not a `data:` URI.
fn data_uri_body(uri: &str) -> Option<&str> {
    let (scheme, body) = uri.split_at_checked(5)?;
    scheme.eq_ignore_ascii_case("data:").then_some(body)
}

/// Decodes the `body` of `data:<body>`: `[<media type>][;base64],<data>`.
fn decode_data_uri(index: usize, body: &str) -> Result<Vec<u8>, ImportReason> {
    let Some((header, payload)) = body.split_once(',') else {
        return Err(ImportReason::Invalid(format!(
            "buffer {index} has an embedded data address without a comma"
        )));
    };
    let (media, params) = match header.split_once(';') {
        Some((media, params)) => (media, params),
        None => (header, ""),
    };
    let media = media.trim().to_ascii_lowercase();
    let base64 = params
        .split(';')
        .any(|p| p.trim().eq_ignore_ascii_case("base64"));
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
    /// The `size` bytes of element `k`.
    fn get(&self, k: usize) -> Option<&[u8]> {
        let start = k.checked_mul(self.stride)?;
        self.bytes.get(start..start.checked_add(self.size)?)
    }

    /// Every element of accessor `accessor`, decoded from its bytes.
    /// [`accessor_elements`] has checked that each element lies inside
    /// `bytes`; one that does not, or that `decode` finds too short, is
    /// reported as reaching past the accessor's data, never read as zeros.
    fn decode<T>(
        &self,
        accessor: usize,
        decode: impl Fn(&[u8]) -> Option<T>,
    ) -> Result<Vec<T>, ImportReason> {
        (0..self.count)
            .map(|k| {
                self.get(k)
                    .and_then(&decode)
                    .ok_or_else(|| ImportReason::AccessorOutOfBounds {
                        accessor,
                        needed: (k * self.stride + self.size) as u64,
                        available: self.bytes.len() as u64,
                    })
            })
            .collect()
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

pub(super) fn read_positions(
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
    elements.decode(index, |b| {
        let (x, b) = b.split_first_chunk::<4>()?;
        let (y, b) = b.split_first_chunk::<4>()?;
        let (z, _) = b.split_first_chunk::<4>()?;
        Some(Vec3::new(
            f32::from_le_bytes(*x),
            f32::from_le_bytes(*y),
            f32::from_le_bytes(*z),
        ))
    })
}

pub(super) fn read_indices(
    root: &Root,
    buffers: &mut Buffers<'_>,
    index: usize,
) -> Result<Vec<u32>, ImportReason> {
    let (component, dims, elements) = accessor_elements(root, buffers, index)?;
    let read: fn(&[u8]) -> Option<u32> = match (component, dims) {
        (ComponentType::U8, Type::Scalar) => |b| b.first().copied().map(u32::from),
        (ComponentType::U16, Type::Scalar) => {
            |b| b.first_chunk().map(|x| u32::from(u16::from_le_bytes(*x)))
        }
        (ComponentType::U32, Type::Scalar) => |b| b.first_chunk().map(|x| u32::from_le_bytes(*x)),
        _ => {
            return Err(ImportReason::Invalid(format!(
                "the indices (accessor {index}) are stored as {} × {}, but must be single \
                 unsigned integers",
                dims.multiplicity(),
                component_name(component)
            )));
        }
    };
    elements.decode(index, read)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use std::path::Path;

    use super::super::tests::{Foreign, b64, reason};
    use super::{data_uri_body, decode_data_uri};
    use crate::io::tests::TempDir;
    use crate::io::{ImportReason, load_mesh_bytes, load_mesh_file};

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
    fn data_uris() {
        assert_eq!(data_uri_body("DATA:,AAEC"), Some(",AAEC"));
        assert_eq!(data_uri_body("data:"), Some(""));
        for uri in ["data", "buf.bin", "dat\u{e9}x", "daté:"] {
            assert_eq!(data_uri_body(uri), None, "{uri}");
        }
        for body in [
            "application/octet-stream;base64,AAEC",
            "application/gltf-buffer;base64,AAEC",
            ";base64,AAEC",
            "APPLICATION/Octet-Stream; charset=x ;BASE64,AAEC",
            ";base64, AAE=",
            ";base64,AAE",
        ] {
            let expected: &[u8] = if body.ends_with("AAEC") {
                &[0, 1, 2]
            } else {
                &[0, 1]
            };
            assert_eq!(decode_data_uri(0, body).unwrap(), expected, "{body}");
        }
        assert_eq!(
            decode_data_uri(3, "application/octet-stream,AAEC"),
            Err(ImportReason::Unsupported(
                "buffer 3 is embedded without base64 encoding".into()
            ))
        );
        assert_eq!(
            decode_data_uri(3, ","),
            Err(ImportReason::Unsupported(
                "buffer 3 is embedded without base64 encoding".into()
            ))
        );
        assert_eq!(
            decode_data_uri(3, "text/plain;base64,AAEC"),
            Err(ImportReason::Unsupported(
                "buffer 3 is embedded as \"text/plain\" instead of binary data".into()
            ))
        );
        assert_eq!(
            decode_data_uri(3, "application/octet-stream;base64"),
            Err(ImportReason::Invalid(
                "buffer 3 has an embedded data address without a comma".into()
            ))
        );
        assert!(matches!(
            decode_data_uri(3, ";base64,A"),
            Err(ImportReason::Invalid(m)) if m.starts_with("buffer 3 has broken embedded (base64) data")
        ));
        // A whole file with the scheme and media type in capitals.
        let foreign = Foreign::default();
        let upper = Foreign {
            uri: Some(format!(
                "DATA:APPLICATION/OCTET-STREAM;BASE64,{}",
                b64(&foreign.buffer())
            )),
            ..Foreign::default()
        };
        assert_eq!(upper.load().unwrap(), foreign.load().unwrap());
    }

    #[test]
    fn overlapping_elements_are_read_where_the_stride_says() {
        // A stride of 4 bytes with 12-byte positions: element k starts at
        // byte 4k and overlaps the next two. Legal to read, if odd.
        let json = Foreign::default().json().replace(
            r#""byteOffset": 0, "byteLength": 60}"#,
            r#""byteOffset": 0, "byteLength": 60, "byteStride": 4}"#,
        );
        assert!(json.contains(r#""byteStride": 4"#));
        let m = load_mesh_bytes("stride.gltf", json.as_bytes(), None).unwrap();
        // Floats 0..15 of the default positions, three at a time from 0, 1, 2, …
        let floats = Foreign::default().positions;
        for (k, p) in m.positions().iter().enumerate() {
            assert_eq!(*p, glam::Vec3::from_slice(&floats[k..k + 3]));
        }
    }
}
