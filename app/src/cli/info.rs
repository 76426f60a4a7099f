//! `gfxlab info`: a mesh file's statistics.

use std::path::{Path, PathBuf};

use super::Failure;

#[derive(clap::Args, Debug)]
pub struct InfoArgs {
    /// The mesh file.
    pub file: PathBuf,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn info(args: &InfoArgs) -> Result<(), Failure> {
    let imported = gfxlab_core::load_mesh_file_noting(&args.file)
        .map_err(|e| Failure::input(e.to_string()))?;
    if let Some(note) = imported.skipped_note(&args.file.display().to_string()) {
        eprintln!("note: {note}");
    }
    let mesh = imported.mesh;
    let stats = gfxlab_core::MeshStats::of(&mesh);
    if args.json {
        let mut value = serde_json::to_value(&stats).map_err(|e| Failure::other(e.to_string()))?;
        if let Some(object) = value.as_object_mut() {
            object.insert("file".to_owned(), args.file.display().to_string().into());
        }
        let text =
            serde_json::to_string_pretty(&value).map_err(|e| Failure::other(e.to_string()))?;
        println!("{text}");
    } else {
        print!("{}", info_table(&args.file, &stats));
    }
    Ok(())
}

/// The human-readable `info` report.
pub fn info_table(file: &Path, s: &gfxlab_core::MeshStats) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let b = &s.bounding_box;
    let _ = writeln!(out, "file                  {}", file.display());
    let _ = writeln!(out, "vertices              {}", s.vertices);
    let _ = writeln!(out, "edges                 {}", s.edges);
    let _ = writeln!(out, "faces                 {}", s.faces);
    let _ = writeln!(out, "  triangles           {}", s.triangles);
    let _ = writeln!(out, "  quads               {}", s.quads);
    let _ = writeln!(out, "  n-gons              {}", s.ngons);
    let _ = writeln!(out, "boundary edges        {}", s.boundary_edges);
    let _ = writeln!(out, "non-manifold edges    {}", s.non_manifold_edges);
    let _ = writeln!(out, "isolated vertices     {}", s.isolated_vertices);
    let _ = writeln!(out, "euler characteristic  {}", s.euler_characteristic);
    let _ = writeln!(
        out,
        "bounding box          ({:.4}, {:.4}, {:.4}) .. ({:.4}, {:.4}, {:.4})",
        b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z
    );
    let _ = writeln!(out, "valence histogram");
    for (valence, count) in &s.valence_histogram {
        let _ = writeln!(out, "  {valence:>3}                 {count}");
    }
    out
}
