//! glTF import: arbitrary bytes as a `.glb` and as a `.gltf` file. Import
//! must return a mesh that keeps every promise of `Mesh` and of the size
//! limits, or a typed error; never panic, hang or allocate without bound.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for name in ["fuzz.glb", "fuzz.gltf"] {
        // No folder: external buffers are refused, nothing is read from disk.
        if let Ok(mesh) = gfxlab_core::load_mesh_bytes(name, data, None) {
            gfxlab_fuzz::check_imported(&mesh);
        }
    }
});
