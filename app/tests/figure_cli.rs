//! `gfxlab figure`: each topic's 2D diagrams as SVG that an SVG reader
//! accepts, holding the labels the diagram shows as text; as PNG at the
//! size and scale asked; and a diagram a topic does not have, or a file
//! name that says no format, refused with exit code 2 and a message.

mod common;

use common::{gfxlab, succeeds_quietly, temp_path};

fn run(args: &[&str], out: &std::path::Path) -> std::process::Output {
    gfxlab()
        .arg("figure")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("runs")
}

/// The SVG at `path`, checked by usvg (it must parse as a valid document
/// of the asked size), and the text of its `<text>` elements.
fn svg_texts(path: &std::path::Path, size: (f32, f32)) -> Vec<String> {
    let text = std::fs::read_to_string(path).expect("the SVG was written");
    let tree = usvg::Tree::from_str(
        &text,
        &usvg::Options::default(),
        &usvg::Resolvers::default(),
    )
    .unwrap_or_else(|e| panic!("{} is not valid SVG: {e}", path.display()));
    assert_eq!(
        (tree.size().width(), tree.size().height()),
        size,
        "{}",
        path.display()
    );
    assert!(
        tree.root().has_children(),
        "{}: nothing is drawn",
        path.display()
    );
    let document = roxmltree::Document::parse(&text).expect("XML");
    document
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or_default().trim().to_owned())
        .collect()
}

fn has_labels(texts: &[String], labels: &[&str], what: &str) {
    for label in labels {
        assert!(
            texts.iter().any(|t| t == label),
            "{what} lacks the label {label:?}; it has {texts:?}"
        );
    }
}

#[test]
fn the_ray_diagrams_are_vectors_with_their_labels_as_text() {
    let section = temp_path("section.svg");
    succeeds_quietly(&run(
        &[
            "--topic",
            "ray",
            "--diagram",
            "section",
            "--size",
            "600x400",
        ],
        &section,
    ));
    let texts = svg_texts(&section, (600.0, 400.0));
    // The default scene: E = (0, 0, −5), D = (0, 0, 1), r = 2 at the
    // origin: roots 3 and 7, the hit at t1 with N = P − C.
    has_labels(
        &texts,
        &[
            "E",
            "E + D",
            "C",
            "r",
            "t1 = 3",
            "t2 = 7",
            "N = P \u{2212} C",
        ],
        "the cross-section",
    );

    let plot = temp_path("plot.svg");
    succeeds_quietly(&run(&["--topic", "ray", "--diagram", "plot"], &plot));
    let texts = svg_texts(&plot, (640.0, 480.0));
    has_labels(
        &texts,
        &[
            "f(t) = a t\u{b2} + b t + c",
            "t1",
            "t2",
            "roots t1, t2",
            "t",
        ],
        "the f(t) plot",
    );
    // A miss has no roots to label.
    let miss = temp_path("plot-miss.svg");
    succeeds_quietly(&run(
        &["--topic", "ray", "--preset", "miss", "--diagram", "plot"],
        &miss,
    ));
    let texts = svg_texts(&miss, (640.0, 480.0));
    assert!(!texts.iter().any(|t| t == "t1"), "{texts:?}");
}

#[test]
fn the_sphere_chart_names_every_method_and_the_mesh_on_screen() {
    let chart = temp_path("chart.svg");
    succeeds_quietly(&run(
        &[
            "--topic",
            "sphere",
            "--method",
            "octahedron",
            "--level",
            "2",
            "--diagram",
            "chart",
        ],
        &chart,
    ));
    let texts = svg_texts(&chart, (640.0, 480.0));
    let methods: Vec<&str> = gfxlab_core::tessellation::Method::ALL
        .iter()
        .map(|m| m.id())
        .collect();
    has_labels(&texts, &methods, "the chart's legend");
    has_labels(
        &texts,
        &["log10 triangles", "log10 largest distance", "current mesh"],
        "the chart",
    );
    let title = texts.join(" ");
    assert!(
        title.contains("octahedron, level 2") && title.contains("(128 triangles)"),
        "{title}"
    );
}

#[test]
fn the_subdivision_diagrams_show_the_weights_and_the_eigenvalues() {
    let stencil = temp_path("stencil.svg");
    succeeds_quietly(&run(
        &[
            "--topic",
            "subdivision",
            "--asset",
            "cube",
            "--stencil",
            "5",
            "--diagram",
            "stencil",
        ],
        &stencil,
    ));
    let texts = svg_texts(&stencil, (640.0, 480.0));
    // A ring of five: p, q0…q4, r0…r4, each with its weight.
    for name in ["p", "q0", "q4", "r0", "r4"] {
        assert!(
            texts.iter().any(|t| t.starts_with(&format!("{name} = "))),
            "no weight label for {name}: {texts:?}"
        );
    }
    assert!(!texts.iter().any(|t| t.starts_with("q5 = ")), "{texts:?}");
    assert!(
        texts.iter().any(|t| t.contains("valence-5 vertex")),
        "{texts:?}"
    );

    let eigenvalues = temp_path("eigenvalues.svg");
    succeeds_quietly(&run(
        &[
            "--topic",
            "subdivision",
            "--stencil",
            "5",
            "--diagram",
            "eigenvalues",
            "--size",
            "500x500",
        ],
        &eigenvalues,
    ));
    let texts = svg_texts(&eigenvalues, (500.0, 500.0));
    has_labels(
        &texts,
        &["eigenvalues", "|z| = 1", "\u{3bb}1, \u{3bb}2"],
        "the eigenvalue plane",
    );
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("Eigenvalues of S at valence 5")),
        "{texts:?}"
    );
}

#[test]
fn a_png_figure_has_the_size_and_scale_asked_and_can_be_transparent() {
    let png = temp_path("stencil@2x.png");
    succeeds_quietly(&run(
        &[
            "--topic",
            "subdivision",
            "--diagram",
            "stencil",
            "--size",
            "320x240",
            "--scale",
            "2",
            "--transparent",
        ],
        &png,
    ));
    let image = image::open(&png).expect("a PNG").to_rgba8();
    assert_eq!(image.dimensions(), (640, 480));
    // The margin around the diagram is left clear; the diagram is not.
    assert_eq!(image.get_pixel(2, 2)[3], 0, "the corner is transparent");
    let centre = image.get_pixel(320, 260);
    assert_eq!(centre[3], 255, "the diagram's own background is drawn");
}

#[test]
fn a_diagram_the_topic_lacks_or_a_nameless_format_is_refused() {
    let out = temp_path("nothing.svg");
    for (args, says) in [
        (
            vec!["--topic", "ray", "--diagram", "chart"],
            "the ray topic has no diagram called \u{201c}chart\u{201d}; it has section, plot",
        ),
        (
            vec!["--topic", "viewer", "--diagram", "section"],
            "the viewer topic has no diagrams",
        ),
    ] {
        let output = run(&args, &out);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(says), "{stderr}");
        assert!(
            stderr.contains("sphere: chart; subdivision: stencil, eigenvalues"),
            "{stderr}"
        );
        assert!(!out.exists(), "nothing is written for {args:?}");
    }
    let output = run(
        &["--topic", "ray", "--diagram", "plot"],
        &temp_path("plot.jpg"),
    );
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("end it in .svg (vectors) or .png"));
}
