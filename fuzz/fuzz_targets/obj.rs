//! OBJ import: arbitrary bytes as a `.obj` file. Import must return a mesh
//! that keeps every promise of `Mesh` and of the import bounds, or a typed
//! error; never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(mesh) = gfxlab_core::load_mesh_bytes("fuzz.obj", data, None) {
        gfxlab_fuzz::check_imported(&mesh);
    }
});
