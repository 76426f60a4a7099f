//! Peak memory of icosphere generation against the size of its output.
//!
//! `cargo run --release -p gfxlab-core --example peak_memory [LEVEL]` builds
//! the icosahedron split LEVEL times (default 8: 1,310,720 triangles) and
//! prints the growth of the process's peak resident set (`VmHWM`, Linux) while
//! generating, next to the bytes of the positions and triangles it returns.

use gfxlab_core::tessellation::{Base, SphereSpec, generate};

/// Peak resident set size in bytes, from /proc/self/status.
fn peak_rss() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

fn main() {
    let level: u32 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(8);
    let spec = SphereSpec::Split {
        base: Base::Icosahedron,
        level,
    };
    let Some(before) = peak_rss() else {
        eprintln!("peak_memory: /proc/self/status is not available here");
        std::process::exit(1);
    };
    let mesh = match generate(&spec, 1.0) {
        Ok(mesh) => mesh,
        Err(error) => {
            eprintln!("peak_memory: {error}");
            std::process::exit(2);
        }
    };
    let after = peak_rss().unwrap_or(before);
    let output = (mesh.positions.len() * 12 + mesh.triangles.len() * 12) as u64;
    let growth = after.saturating_sub(before);
    println!(
        "level {level}: {} triangles, output {:.1} MB, peak RSS growth {:.1} MB, ratio {:.2}",
        mesh.triangles.len(),
        output as f64 / 1e6,
        growth as f64 / 1e6,
        growth as f64 / output as f64
    );
}
