//! Mesh viewer: open glTF/GLB/OBJ files or the built-in meshes, look at them
//! with several shading modes, and read their statistics.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use egui::{Color32, RichText};
use gfxlab_core::{Mesh, MeshStats, assets};
use glam::Vec3;

use crate::meshes::{self, MeshSource};
use crate::state::AppState;
use crate::state::viewer::{DEFAULT_ASSET, ViewerOptions, ViewerState};
use crate::theme::ThemeChoice;
use crate::topic::{OpensMeshes, Topic, TopicContext};
use crate::viewport::{
    LineSet, MeshColors, PointSet, Scene, SceneMesh, Shading, Surface, Viewport, Wireframe,
    scene::next_mesh_key,
};

struct Loaded {
    source: MeshSource,
    mesh: Arc<Mesh>,
    stats: MeshStats,
    key: u64,
    /// Length of a face-normal line: a fraction of the mesh size.
    normal_length: f32,
}

impl Loaded {
    fn new(source: MeshSource, mesh: Mesh) -> Self {
        let stats = MeshStats::of(&mesh);
        let normal_length = stats.bounding_box.radius().max(1e-6) * 0.08;
        Self {
            source,
            mesh: Arc::new(mesh),
            stats,
            key: next_mesh_key(),
            normal_length,
        }
    }
}

pub struct MeshViewer {
    loaded: Loaded,
    pub options: ViewerOptions,
    pub viewport: Viewport,
    /// Text typed into the "open path" field.
    path_text: String,
}

fn default_loaded() -> Loaded {
    let mesh = assets::asset(DEFAULT_ASSET)
        .and_then(|a| a.load().ok())
        .unwrap_or_else(gfxlab_core::shapes::cube);
    Loaded::new(MeshSource::Asset(DEFAULT_ASSET.to_owned()), mesh)
}

impl MeshViewer {
    /// Restore a saved state. A source that no longer loads falls back to the
    /// default mesh, and the reason is returned for a notice.
    pub fn new(state: ViewerState) -> (Self, Option<String>) {
        let (loaded, problem) = match meshes::load_source(&state.source) {
            Ok(mesh) => (Loaded::new(state.source, mesh), None),
            Err(message) => (default_loaded(), Some(message)),
        };
        let camera_restored = state.camera.is_some() && problem.is_none();
        let mut viewport = Viewport::new(state.camera.unwrap_or_default());
        if !camera_restored {
            viewport.request_frame();
        }
        (
            Self {
                loaded,
                options: state.options,
                viewport,
                path_text: String::new(),
            },
            problem,
        )
    }

    pub fn state(&self) -> ViewerState {
        ViewerState {
            source: self.loaded.source.saved_or(DEFAULT_ASSET),
            options: self.options.clone(),
            camera: self.viewport.saved_camera(),
        }
    }

    pub fn mesh(&self) -> &Mesh {
        &self.loaded.mesh
    }

    pub fn stats(&self) -> &MeshStats {
        &self.loaded.stats
    }

    pub fn source(&self) -> &MeshSource {
        &self.loaded.source
    }

    /// Show a new mesh and frame it. The previous mesh is kept when this fails.
    pub fn set_mesh(&mut self, source: MeshSource, mesh: Mesh) {
        self.loaded = Loaded::new(source, mesh);
        self.viewport.request_frame();
    }

    pub fn open_asset(&mut self, id: &str) -> Result<(), String> {
        let source = MeshSource::Asset(id.to_owned());
        let mesh = meshes::load_source(&source)?;
        self.set_mesh(source, mesh);
        Ok(())
    }

    pub fn open_path(&mut self, path: &Path) -> Result<(), String> {
        let source = MeshSource::File(path.to_path_buf());
        let mesh = meshes::load_source(&source)?;
        self.set_mesh(source, mesh);
        Ok(())
    }

    pub fn open_bytes(&mut self, name: &str, bytes: &[u8]) -> Result<(), String> {
        let mesh = meshes::load_bytes(name, bytes)?;
        self.set_mesh(MeshSource::Dropped(name.to_owned()), mesh);
        Ok(())
    }

    fn scene(&self, theme: ThemeChoice) -> Scene {
        let dark = theme == ThemeChoice::Dark;
        let surface_color = if dark {
            Color32::from_rgb(176, 184, 196)
        } else {
            Color32::from_rgb(150, 164, 186)
        };
        let wire_color = if dark {
            Color32::from_rgb(20, 22, 28)
        } else {
            Color32::from_rgb(40, 44, 56)
        };
        let mut scene = Scene::default();
        scene.meshes.push(SceneMesh {
            key: self.loaded.key,
            mesh: Arc::clone(&self.loaded.mesh),
            shading: self.options.shading,
            colors: MeshColors::Uniform(surface_color),
            surface: Surface::Opaque,
            wireframe: self.options.wireframe.then_some(Wireframe {
                color: wire_color,
                width_px: 1.25,
            }),
            material: crate::viewport::Material::Lit,
        });
        if self.options.vertex_points {
            scene.points.push(PointSet::new(
                self.loaded.mesh.positions().to_vec(),
                Color32::from_rgb(255, 196, 60),
                3.5,
            ));
        }
        if self.options.face_normals {
            scene.lines.push(LineSet::new(
                face_normal_segments(&self.loaded.mesh, self.loaded.normal_length),
                Color32::from_rgb(80, 200, 255),
                1.5,
            ));
        }
        if self.options.ground_grid {
            scene
                .lines
                .push(ground_grid(&self.loaded.stats.bounding_box, dark));
        }
        scene
    }

    fn mesh_section_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
        let name = ui.label(RichText::new(self.loaded.source.display_name()).strong());
        if let MeshSource::File(path) = &self.loaded.source {
            name.on_hover_text(path.display().to_string());
        }
        ui.add_space(4.0);
        ui.label("Built-in meshes:");
        let mut open = None;
        for asset in assets::ASSETS {
            let selected = self.loaded.source == MeshSource::Asset(asset.id.to_owned());
            if ui
                .selectable_label(selected, asset.title)
                .on_hover_text(asset.description)
                .clicked()
            {
                open = Some(asset.id);
            }
        }
        if let Some(Err(message)) = open.map(|id| self.open_asset(id)) {
            cx.notices.error(message);
        }
        ui.add_space(4.0);
        ui.horizontal(|ui| {
            let edit = ui.add(
                egui::TextEdit::singleline(&mut self.path_text)
                    .hint_text("path/to/mesh.glb")
                    .desired_width(ui.available_width() - 60.0),
            );
            let enter = edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if (ui.button("Open").clicked() || enter) && !self.path_text.trim().is_empty() {
                let path = PathBuf::from(self.path_text.trim());
                match self.open_path(&path) {
                    Ok(()) => self.path_text.clear(),
                    Err(message) => cx.notices.error(message),
                }
            }
        });
        ui.label(
            RichText::new("Or use Open\u{2026} in the File menu (Ctrl+O), or drop a .glb, .gltf or .obj file on the window.")
                .small()
                .weak(),
        );
    }

    fn display_section_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.label("Shading:");
            ui.radio_value(&mut self.options.shading, Shading::Flat, "Flat");
            ui.radio_value(&mut self.options.shading, Shading::Smooth, "Smooth");
        });
        ui.checkbox(&mut self.options.wireframe, "Wireframe overlay");
        ui.checkbox(&mut self.options.vertex_points, "Vertex points");
        ui.checkbox(&mut self.options.face_normals, "Face normals");
        ui.checkbox(&mut self.options.ground_grid, "Ground grid");
    }

    fn stats_section_ui(&self, ui: &mut egui::Ui) {
        let s = &self.loaded.stats;
        let b = &s.bounding_box;
        let mut rows = vec![
            ("Vertices (V)", s.vertices.to_string()),
            ("Edges (E)", s.edges.to_string()),
            ("Faces (F)", s.faces.to_string()),
            ("  triangles", s.triangles.to_string()),
            ("  quads", s.quads.to_string()),
            ("  n-gons (5+ sides)", s.ngons.to_string()),
            ("Boundary edges", s.boundary_edges.to_string()),
        ];
        if s.non_manifold_edges > 0 {
            rows.push(("Non-manifold edges", s.non_manifold_edges.to_string()));
        }
        if s.isolated_vertices > 0 {
            rows.push(("Isolated vertices", s.isolated_vertices.to_string()));
        }
        rows.extend([
            (
                "Euler characteristic V\u{2212}E+F",
                s.euler_characteristic.to_string(),
            ),
            ("Bounding box min", format_vec(b.min)),
            ("Bounding box max", format_vec(b.max)),
            ("Size", format_vec(b.size())),
        ]);
        crate::widgets::value_grid(ui, "mesh statistics", &rows);
        ui.add_space(6.0);
        ui.label("Valence (edges at a vertex) and how many vertices have it:");
        let max = s
            .valence_histogram
            .values()
            .copied()
            .max()
            .unwrap_or(1)
            .max(1);
        egui::Grid::new("valence histogram")
            .num_columns(3)
            .show(ui, |ui| {
                for (valence, count) in &s.valence_histogram {
                    ui.label(RichText::new(valence.to_string()).monospace());
                    let fraction = *count as f32 / max as f32;
                    let (rect, _) =
                        ui.allocate_exact_size(egui::vec2(120.0, 12.0), egui::Sense::hover());
                    let mut bar = rect;
                    bar.set_width((rect.width() * fraction).max(1.0));
                    let color = if *valence == 4 {
                        Color32::from_rgb(110, 160, 230)
                    } else {
                        Color32::from_rgb(235, 150, 60)
                    };
                    ui.painter().rect_filled(bar, 2.0, color);
                    ui.label(RichText::new(count.to_string()).monospace());
                    ui.end_row();
                }
            });
    }
}

fn format_vec(v: Vec3) -> String {
    format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z)
}

/// A short line from each face's centroid along its normal.
fn face_normal_segments(mesh: &Mesh, length: f32) -> Vec<[Vec3; 2]> {
    let normals = mesh.face_normals();
    let positions = mesh.positions();
    mesh.faces()
        .zip(normals)
        .filter_map(|(face, normal)| {
            if normal == Vec3::ZERO || face.is_empty() {
                return None;
            }
            let sum: Vec3 = face
                .iter()
                .filter_map(|&i| positions.get(i as usize))
                .copied()
                .sum();
            let centroid = sum / face.len() as f32;
            Some([centroid, centroid + normal * length])
        })
        .collect()
}

/// Grid lines on the plane under the mesh, sized to it.
fn ground_grid(bounds: &gfxlab_core::Aabb, dark: bool) -> LineSet {
    let extent = bounds.size().x.max(bounds.size().z).max(1e-3);
    let step = 10f32.powf((extent / 4.0).log10().floor());
    let half_lines = ((extent * 0.75) / step).ceil().clamp(1.0, 50.0) as i32;
    let centre = bounds.center();
    let origin = Vec3::new(
        (centre.x / step).round() * step,
        bounds.min.y,
        (centre.z / step).round() * step,
    );
    let reach = half_lines as f32 * step;
    let mut segments = Vec::new();
    for i in -half_lines..=half_lines {
        let o = i as f32 * step;
        segments.push([
            origin + Vec3::new(o, 0.0, -reach),
            origin + Vec3::new(o, 0.0, reach),
        ]);
        segments.push([
            origin + Vec3::new(-reach, 0.0, o),
            origin + Vec3::new(reach, 0.0, o),
        ]);
    }
    let color = if dark {
        Color32::from_rgb(58, 62, 72)
    } else {
        Color32::from_rgb(196, 198, 206)
    };
    LineSet::new(segments, color, 1.0)
}

impl Topic for MeshViewer {
    fn id(&self) -> &'static str {
        "viewer"
    }

    fn title(&self) -> &'static str {
        "Mesh viewer"
    }

    fn summary(&self) -> &'static str {
        "Open glTF and OBJ meshes; shading, wireframe and statistics."
    }

    fn save(&self, state: &mut AppState) {
        state.viewer = self.state();
    }

    fn meshes(&mut self) -> Option<&mut dyn OpensMeshes> {
        Some(self)
    }

    fn controls_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
        ui.heading("Mesh viewer");
        ui.label("Look at a polygon mesh and count what it is made of. For a closed surface without holes, V \u{2212} E + F = 2.");
        ui.separator();
        egui::CollapsingHeader::new("Mesh")
            .default_open(true)
            .show(ui, |ui| {
                self.mesh_section_ui(ui, cx);
            });
        egui::CollapsingHeader::new("Display")
            .default_open(true)
            .show(ui, |ui| {
                self.display_section_ui(ui);
            });
        egui::CollapsingHeader::new("Statistics")
            .default_open(true)
            .show(ui, |ui| {
                self.stats_section_ui(ui);
            });
        egui::CollapsingHeader::new("Camera").default_open(false).show(ui, |ui| {
            ui.label("Left-drag: rotate; Right/middle-drag or Shift+drag: pan; Wheel: zoom toward the cursor; Double-click or F: frame; R: reset");
            ui.horizontal(|ui| {
                if ui.button("Frame (F)").clicked() {
                    self.viewport.request_frame();
                }
                if ui.button("Reset (R)").clicked() {
                    self.viewport.request_reset();
                }
            });
        });
    }

    fn viewport_mut(&mut self) -> Option<&mut Viewport> {
        Some(&mut self.viewport)
    }

    fn central_ui(&mut self, ui: &mut egui::Ui, cx: &mut TopicContext<'_>) {
        let scene = self.scene(cx.theme);
        self.viewport.background = cx.theme.viewport_background();
        self.viewport.ui(ui, cx.render_state, &scene, &[]);
    }
}

impl OpensMeshes for MeshViewer {
    fn show_mesh(&mut self, source: MeshSource, mesh: Mesh) {
        self.set_mesh(source, mesh);
    }
}
