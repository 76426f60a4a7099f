//! The subdivision topic's controls panel and view bar.

use gfxlab_core::assets;
use gfxlab_core::subdivision::{
    Params, Preset, RuleSet, Scheme, TENSION_RANGE, rules::OMEGA_RANGE,
};

use super::{FULL_DRAW_UP_TO, SubdivisionTopic, stencil};
use crate::meshes::MeshSource;
use crate::state::subdivision::{Compare, MAX_LEVEL, View};
use crate::topic::TopicContext;
use crate::walkthrough::highlight;

/// A short description of a parameter set, for titles.
pub fn params_title(p: &Params) -> String {
    match p.scheme {
        Scheme::CatmullClark => "Catmull–Clark".to_owned(),
        Scheme::Interpolating => {
            let rules = if p.rules.is_preset() {
                p.rules.base.title().to_owned()
            } else {
                format!("custom (from {})", p.rules.base.title())
            };
            format!(
                "Interpolating, {rules}, w = {}",
                stencil::fraction(p.tension)
            )
        }
    }
}

pub fn view_bar_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    if topic.practice_scene.is_some() {
        ui.label(
            egui::RichText::new(
                "Practice: the question's points (close the panel, Ctrl+P, for the mesh)",
            )
            .strong(),
        );
        return;
    }
    if let Some(rules) = &topic.practice_rules {
        ui.label(
            egui::RichText::new(format!(
                "Practice: the exam's rule on a patch around a valence-{} vertex{}",
                rules.valence,
                if rules.student.is_some() {
                    "; B subdivides with your weights"
                } else {
                    ""
                }
            ))
            .strong(),
        );
    }
    // Wrapped, and the build's progress and Cancel first, so they stay in
    // sight however narrow the view is.
    ui.horizontal_wrapped(|ui| {
        if let Some((done, of)) = topic.progress() {
            ui.add(
                egui::ProgressBar::new(done as f32 / of.max(1) as f32)
                    .desired_width(120.0)
                    .text(format!("level {done} of {of}")),
            );
            if ui
                .button("Cancel")
                .on_hover_text("Stop building; the surface on screen stays")
                .clicked()
            {
                topic.cancel_job();
            }
        } else if let (Some(wanted), Some(shown)) = (topic.cancelled, &topic.built) {
            ui.colored_label(
                egui::Color32::from_rgb(230, 170, 90),
                format!(
                    "Building level {wanted} was cancelled: the view still shows level {}.",
                    shown.level
                ),
            );
        }
        let level = topic.state.level;
        if ui
            .add_enabled(level > 0, egui::Button::new("Coarser"))
            .on_hover_text("Down arrow")
            .clicked()
        {
            topic.state.level = level - 1;
        }
        if ui
            .add_enabled(level < MAX_LEVEL, egui::Button::new("Finer"))
            .on_hover_text("Up arrow")
            .clicked()
        {
            topic.state.level = level + 1;
        }
        match &topic.built {
            Some(b) => ui
                .label(format!("Level {} \u{b7} {} faces", b.level, b.faces))
                .on_hover_text(format!("{} vertices, {} edges", b.vertices, b.edges)),
            None => ui.label(format!("Level {level}")),
        };
        ui.separator();
        for view in View::ALL {
            ui.selectable_value(&mut topic.state.view, view, view.short_title());
        }
    });
}

pub fn controls_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
    ui.heading("Quad subdivision");
    ui.label(
        "Each step adds a point per edge and per face and keeps the old vertices. The 4-point \
         rule needs vertices beyond a vertex that do not exist when its valence is not 4; the \
         rule set says how to make them.",
    );
    ui.add_space(6.0);
    mesh_ui(topic, ui, cx);
    ui.separator();
    highlight::section(ui, highlight::SUBDIVISION_SCHEME, |ui| scheme_ui(topic, ui));
    ui.separator();
    highlight::section(ui, highlight::SUBDIVISION_RULES, |ui| rules_ui(topic, ui));
    ui.separator();
    let label = if topic.state.editor_open {
        "Close the stencil editor"
    } else {
        "Open the stencil editor"
    };
    if ui
        .button(label)
        .on_hover_text("Or click an extraordinary vertex in the view")
        .clicked()
    {
        topic.state.editor_open = !topic.state.editor_open;
    }
    ui.separator();
    view_ui(topic, ui);
}

fn mesh_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
    let heading = ui.strong("Mesh");
    let current = topic.input.source.display_name();
    let mut chosen = None;
    egui::ComboBox::from_id_salt("subdivision mesh")
        .selected_text(current)
        .width(ui.available_width() - 8.0)
        .show_ui(ui, |ui| {
            for asset in assets::ASSETS {
                let selected = topic.input.source == MeshSource::Asset(asset.id.to_owned());
                if ui
                    .selectable_label(selected, asset.title)
                    .on_hover_text(asset.description)
                    .clicked()
                {
                    chosen = Some(asset.id);
                }
            }
        })
        .response
        .labelled_by(heading.id);
    if let Some(id) = chosen
        && let Err(message) = topic.open_source(&MeshSource::Asset(id.to_owned()))
    {
        cx.notices.error(message);
    }
    ui.horizontal(|ui| {
        let label = ui.label("File:");
        let field = ui
            .add(
                egui::TextEdit::singleline(&mut topic.path_text)
                    .hint_text("path to .glb, .gltf or .obj")
                    .desired_width(ui.available_width() - 60.0),
            )
            .labelled_by(label.id);
        let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if (ui.button("Open").clicked() || enter) && !topic.path_text.trim().is_empty() {
            let path = std::path::PathBuf::from(topic.path_text.trim());
            match topic.open_path(&path) {
                Ok(()) => topic.path_text.clear(),
                Err(message) => cx.notices.error(message),
            }
        }
    });
    let mesh = &topic.input.mesh;
    let ev = gfxlab_core::subdivision::PolyMesh::from_mesh(mesh)
        .map(|p| p.extraordinary_histogram())
        .ok();
    let ev_text = match &ev {
        Some(h) if h.is_empty() => "none (regular)".to_owned(),
        Some(h) => h
            .iter()
            .map(|(v, n)| format!("{n} \u{d7} v{v}"))
            .collect::<Vec<_>>()
            .join(", "),
        None => "\u{2014}".to_owned(),
    };
    crate::widgets::explained_grid(
        ui,
        "subdivision input",
        &[
            (
                "Faces",
                mesh.face_count().to_string(),
                "Faces of the mesh before any step",
            ),
            (
                "Vertices",
                mesh.vertex_count().to_string(),
                "Vertices of the mesh before any step",
            ),
            (
                "Extraordinary",
                ev_text,
                "Vertices whose valence (the edges that meet there) is not 4: \
                 \u{201c}8 \u{d7} v3\u{201d} is eight vertices of valence 3. The 4-point rule needs \
                 a vertex straight on beyond each, which the rule set makes up.",
            ),
        ],
    );
    if let Some((made, left)) = topic.input.paired {
        ui.label(format!(
            "The file holds triangles: {made} pairs were joined into quads, {left} triangles stayed unpaired."
        ));
    }
    if topic.built.as_ref().is_some_and(|b| b.split) {
        ui.label(
            "Not every face is a quad, so the mesh was first split linearly into quads \
             (face centres and edge midpoints).",
        );
    }
    if let Some(error) = &topic.build_error {
        ui.colored_label(ui.visuals().error_fg_color, error);
    }
}

/// What the tension is.
const TENSION: &str = "The 4-point rule's tension w: a new edge point is \
    \u{2212}w, \u{bd} + w, \u{bd} + w, \u{2212}w times the four points along the line; \
    w = 1/16 is the standard rule (exact for cubics), w = 0 gives straight lines.";

fn scheme_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    ui.strong("Scheme");
    let mut scheme = topic.state.params.scheme;
    ui.horizontal(|ui| {
        for s in Scheme::ALL {
            ui.radio_value(&mut scheme, s, s.title())
                .on_hover_text(match s {
                    Scheme::Interpolating => {
                        "Keeps every old vertex and adds a point on each edge (the 4-point \
                         rule) and in each face (its tensor product, 81/256, \u{2212}9/256, \
                         1/256): the surface passes through the mesh's vertices."
                    }
                    Scheme::CatmullClark => {
                        "Approximating: moves the old vertices too, so the smooth limit \
                         surface does not pass through the mesh's vertices."
                    }
                });
        }
    });
    if scheme != topic.state.params.scheme {
        topic.edit(|p| p.scheme = scheme);
    }
    let mut level = topic.state.level;
    let label = ui.label("Level");
    ui.add(egui::Slider::new(&mut level, 0..=MAX_LEVEL).text("steps"))
        .labelled_by(label.id);
    topic.state.level = level;
    if let Some(faces) = topic.planned_faces() {
        if faces > FULL_DRAW_UP_TO {
            ui.label(format!(
                "{faces} faces: above {FULL_DRAW_UP_TO} the view draws the surface smooth-shaded, without the wireframe."
            ));
        } else {
            ui.label(format!("{faces} faces at this level."));
        }
    }
    if topic.state.params.scheme == Scheme::Interpolating {
        let mut w = topic.state.params.tension;
        let label = ui.label("Tension w").on_hover_text(TENSION);
        let response = ui
            .add(
                egui::Slider::new(&mut w, TENSION_RANGE.0..=TENSION_RANGE.1)
                    .step_by(1.0 / 1024.0)
                    .max_decimals(5),
            )
            .labelled_by(label.id)
            .on_hover_text(TENSION);
        if response.changed() {
            let started = response.drag_started() || !response.dragged();
            topic.edit_continuing(started, |p| p.tension = w);
        }
        if crate::widgets::small_button(ui, "w = 1/16")
            .on_hover_text(
                "Back to the standard tension: weights \u{2212}1/16, 9/16, 9/16, \u{2212}1/16",
            )
            .clicked()
        {
            topic.edit(|p| p.tension = gfxlab_core::subdivision::DEFAULT_TENSION);
        }
    }
}

fn rules_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    ui.strong("Extraordinary-vertex rules");
    let current = topic.state.params.rules.base;
    let custom = !topic.state.params.rules.is_preset();
    let mut picked = None;
    ui.horizontal_wrapped(|ui| {
        for preset in Preset::ALL {
            let selected = std::mem::discriminant(&current) == std::mem::discriminant(&preset);
            if ui
                .selectable_label(selected && !custom, preset.title())
                .clicked()
            {
                picked = Some(match (preset, current) {
                    (Preset::Kobbelt { .. }, Preset::Kobbelt { omega }) => {
                        Preset::Kobbelt { omega }
                    }
                    _ => preset,
                });
            }
        }
    });
    if let Some(base) = picked {
        topic.edit(|p| p.rules = RuleSet::preset(base));
    }
    if !topic.state.params.rules.is_preset() {
        ui.label(format!(
            "Custom: edited from {}. Valences without an entry use its formula.",
            topic.state.params.rules.base.title()
        ));
    }
    if let Preset::Kobbelt { omega } = topic.state.params.rules.base {
        let mut w = omega;
        let label = ui.label("Kobbelt's \u{3c9}");
        let response = ui
            .add(egui::Slider::new(&mut w, OMEGA_RANGE.0..=OMEGA_RANGE.1).max_decimals(3))
            .labelled_by(label.id)
            .on_hover_text(
                "Tension of Kobbelt's virtual point; 1 is standard. Rebuilds the table. In \
                 Kobbelt's paper \u{3c9} is also the 4-point tension (w = \u{3c9}/16); here \
                 the tension w above sets the edge and face rules, so the paper's scheme \
                 is \u{3c9} = 16w (the defaults, \u{3c9} = 1 and w = 1/16).",
            );
        if response.changed() {
            let started = response.drag_started() || !response.dragged();
            topic.edit_continuing(started, |p| {
                p.rules = RuleSet::preset(Preset::Kobbelt { omega: w });
            });
        }
    }
    ui.horizontal(|ui| {
        undo_redo_ui(topic, ui);
        if ui.button("Save rules\u{2026}").clicked() {
            topic.start_save_rules();
        }
        if ui.button("Load rules\u{2026}").clicked() {
            topic.start_load_rules();
        }
    });
    if let Some((v, sum)) = topic.state.params.rules.worst_sum()
        && (sum - 1.0).abs() > 1e-9
    {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            format!("The valence-{v} stencil sums to {sum:.4}, not 1."),
        );
    }
}

/// Undo and Redo buttons for the rule edits (the same as Ctrl+Z / Ctrl+Shift+Z).
pub fn undo_redo_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    if ui
        .add_enabled(topic.history.can_undo(), egui::Button::new("Undo"))
        .on_hover_text("Ctrl+Z")
        .clicked()
    {
        topic.undo();
    }
    if ui
        .add_enabled(topic.history.can_redo(), egui::Button::new("Redo"))
        .on_hover_text("Ctrl+Shift+Z")
        .clicked()
    {
        topic.redo();
    }
}

fn view_ui(topic: &mut SubdivisionTopic, ui: &mut egui::Ui) {
    ui.strong("View");
    for view in View::ALL {
        ui.radio_value(&mut topic.state.view, view, view.title());
    }
    if topic.state.view == View::Zebra {
        let label = ui.label("Stripes");
        ui.add(egui::Slider::new(&mut topic.state.stripes, 4.0..=40.0).step_by(1.0))
            .labelled_by(label.id);
    }
    ui.checkbox(
        &mut topic.state.wireframe,
        "Wireframe (shaded and normals views, up to 100,000 faces)",
    );
    ui.checkbox(&mut topic.state.control_net, "Control net (level 0)");
    ui.checkbox(
        &mut topic.state.mark_extraordinary,
        "Mark extraordinary vertices",
    )
    .on_hover_text("Click a marker in the view to edit its valence's stencil");
    let mut compare = topic.state.compare;
    let title = compare.map_or_else(|| "Off".to_owned(), Compare::title);
    let label = ui.label("Compare side by side with");
    egui::ComboBox::from_id_salt("subdivision compare")
        .selected_text(title)
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut compare, None, "Off");
            for choice in Compare::ALL {
                ui.selectable_value(&mut compare, Some(choice), choice.title());
            }
        })
        .response
        .labelled_by(label.id);
    topic.state.compare = compare;
    if ui.button("Export subdivided mesh\u{2026}").clicked() {
        topic.start_export();
    }
}
