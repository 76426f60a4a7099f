//! Writes the built-in meshes into the workspace's `assets/` folder.
//!
//! ```text
//! cargo run -p gfxlab-core --example gen_assets
//! ```
//!
//! Run it after changing a generator in `gfxlab_core::shapes` or the GLB
//! writer, then rebuild: the files are embedded with `include_bytes!`.

use std::path::Path;

use gfxlab_core::assets::generate_all;
use gfxlab_core::io::write_glb;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    std::fs::create_dir_all(&dir)?;
    for (file, mesh) in generate_all() {
        let bytes = write_glb(&mesh);
        let path = dir.join(file);
        std::fs::write(&path, &bytes)?;
        println!(
            "{}: {} vertices, {} faces, {} bytes",
            path.display(),
            mesh.vertex_count(),
            mesh.face_count(),
            bytes.len()
        );
    }
    Ok(())
}
