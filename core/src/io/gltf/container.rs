//! The GLB container and the glTF JSON text: the `glTF` magic, version 2,
//! chunk lengths that fit the file, then the JSON model, its glTF version
//! and the extensions it requires.

use ::gltf::json::Root;

use crate::io::ImportReason;

/// Splits a GLB file into its JSON chunk and optional binary chunk.
pub(super) fn parse_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), ImportReason> {
    let u32_at = |bytes: &[u8], offset: usize| {
        bytes
            .get(offset..offset.checked_add(4)?)
            .and_then(|b| <[u8; 4]>::try_from(b).ok())
            .map(u32::from_le_bytes)
    };
    if !bytes.starts_with(b"glTF") {
        return Err(ImportReason::not_gltf(bytes));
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
    let data = usize::try_from(length)
        .ok()
        .and_then(|length| bytes.get(..length))
        .ok_or(ImportReason::Truncated {
            expected: u64::from(length),
            actual,
        })?;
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

/// The parts of a glTF file the app does not use, left out before the
/// model is read, so that none of them can make a file fail: top-level
/// lists, and the fields of nodes, meshes and primitives that point into
/// them.
const UNUSED: [&str; 7] = [
    "animations",
    "skins",
    "cameras",
    "materials",
    "textures",
    "images",
    "samplers",
];
const UNUSED_NODE_FIELDS: [&str; 3] = ["camera", "skin", "weights"];
const UNUSED_PRIMITIVE_FIELDS: [&str; 2] = ["material", "targets"];

/// Parses the JSON text into the `gltf` crate's model, after an optional
/// UTF-8 byte-order mark and without trailing white space or zero bytes
/// (some writers pad the JSON chunk with zeros instead of spaces). What the
/// app does not use ([`UNUSED`]: animations, skins, cameras, materials and
/// their textures) is left out first, so a malformed animation or a field
/// the specification makes optional there never fails a file; the second
/// value says what was left out ("1 animation", "2 materials").
pub(super) fn parse_root(json_bytes: &[u8]) -> Result<(Root, Vec<String>), ImportReason> {
    let mut text = json_bytes
        .strip_prefix(b"\xEF\xBB\xBF")
        .unwrap_or(json_bytes);
    while let [rest @ .., last] = text
        && (last.is_ascii_whitespace() || *last == 0)
    {
        text = rest;
    }
    let bad = |e: serde_json::Error| ImportReason::BadJson(e.to_string());
    let mut value: serde_json::Value = serde_json::from_slice(text).map_err(bad)?;
    let mut skipped = Vec::new();
    if let Some(object) = value.as_object_mut() {
        for key in UNUSED {
            let Some(part) = object.remove(key) else {
                continue;
            };
            let count = part.as_array().map_or(1, Vec::len);
            if count > 0 {
                // "animations" → "1 animation", "2 animations".
                let one = key.strip_suffix('s').unwrap_or(key);
                skipped.push(format!("{count} {}", if count == 1 { one } else { key }));
            }
        }
        let strip = |list: Option<&mut serde_json::Value>, fields: &[&str]| {
            for item in list.and_then(|l| l.as_array_mut()).into_iter().flatten() {
                if let Some(item) = item.as_object_mut() {
                    for field in fields {
                        item.remove(*field);
                    }
                }
            }
        };
        strip(object.get_mut("nodes"), &UNUSED_NODE_FIELDS);
        for mesh in object
            .get_mut("meshes")
            .and_then(|m| m.as_array_mut())
            .into_iter()
            .flatten()
        {
            if let Some(mesh) = mesh.as_object_mut() {
                mesh.remove("weights");
                strip(mesh.get_mut("primitives"), &UNUSED_PRIMITIVE_FIELDS);
            }
        }
    }
    // Read from text again, not from the value: the text's reader refuses
    // numbers beyond f32 (a part of a transform that is not finite), the
    // value's would make them infinite.
    let text = serde_json::to_vec(&value).map_err(bad)?;
    let root = serde_json::from_slice::<Root>(&text).map_err(bad)?;
    Ok((root, skipped))
}

/// Refuses glTF versions other than 2 and required extensions that
/// compress the geometry.
pub(super) fn check_root(root: &Root) -> Result<(), ImportReason> {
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

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use std::borrow::Cow;

    use super::super::tests::{Foreign, b64, reason};
    use crate::io::{ImportReason, load_mesh_bytes, write_glb};
    use crate::shapes;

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
    fn short_files_show_what_they_start_with() {
        for (bytes, found) in [
            (&b"gl"[..], "gl"),
            (b"GLTF\x02\0\0\0", "GLTF"),
            (b"\xffglTF", "\u{fffd}glT"),
        ] {
            let e = load_mesh_bytes("short.glb", bytes, None).unwrap_err();
            assert_eq!(
                e.reason,
                ImportReason::NotGltf {
                    found: found.into()
                }
            );
        }
        assert_eq!(
            super::parse_glb(b"glT").unwrap_err(),
            ImportReason::NotGltf {
                found: "glT".into()
            }
        );
    }

    #[test]
    fn json_may_have_a_byte_order_mark_and_zero_padding() {
        let json = Foreign::default().json();
        let m = load_mesh_bytes("plain.gltf", json.as_bytes(), None).unwrap();
        let mut padded = b"\xEF\xBB\xBF".to_vec();
        padded.extend_from_slice(json.as_bytes());
        padded.extend_from_slice(b" \n\0\0\0");
        assert_eq!(load_mesh_bytes("padded.gltf", &padded, None).unwrap(), m);
        // Zeros inside the text are not padding.
        let mut inside = json.into_bytes();
        inside.insert(1, 0);
        assert!(matches!(
            reason(load_mesh_bytes("inside.gltf", &inside, None)),
            ImportReason::BadJson(_)
        ));
    }
}
