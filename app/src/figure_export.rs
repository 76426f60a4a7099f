//! File > Export figure…: the whole window, the 3D view or one of the
//! topic's 2D diagrams, for slides and homework. Pictures are PNG at 1×,
//! 2× or 4× (optionally on a transparent background); diagrams can also be
//! SVG, vectors with their text as text.
//!
//! A figure is drawn from the scene's link as `gfxlab screenshot --state`
//! and `gfxlab figure --state` draw it, by a second copy of the app on the
//! file dialog's worker thread, so the window keeps running meanwhile and
//! a figure is the same whichever way it was made.

use crate::files::{Dialog, DialogPoll, Encoded, FileKind};
use crate::headless::{self, Figure};
use crate::state::AppState;
use crate::state::link::Link;
use crate::topic::Diagram;

/// What the figure shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subject {
    /// Everything on screen: panels, view and all.
    Window,
    /// The topic's view alone: the central area, without the menu bar and
    /// the side panels.
    View,
    /// The 3D view alone, without its bar or the panels beside it.
    ThreeD,
    /// One 2D diagram of the topic, by its id.
    Diagram(&'static str),
}

/// The picture formats a figure is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Png,
    Svg,
}

/// The choices of the Export figure window and the export under way.
pub struct FigureExport {
    /// Whether the window is open.
    pub open: bool,
    pub subject: Subject,
    pub format: Format,
    /// Pixels a point of a PNG: 1, 2 or 4.
    pub scale: f32,
    pub transparent: bool,
    /// A diagram's size in points.
    pub diagram_size: [u32; 2],
    /// The save dialog, then the drawing and writing of the figure.
    saving: Option<Dialog<Result<String, String>>>,
}

impl Default for FigureExport {
    fn default() -> Self {
        Self {
            open: false,
            subject: Subject::Window,
            format: Format::Png,
            scale: 2.0,
            transparent: false,
            diagram_size: [640, 480],
            saving: None,
        }
    }
}

/// What the shell hands the window: the scene and how it is drawn now.
pub struct Scene<'a> {
    pub state: AppState,
    pub topic: &'static str,
    pub diagrams: &'static [Diagram],
    /// The window's size in points.
    pub window: egui::Vec2,
    /// Whether the topic has a 3D view.
    pub has_3d: bool,
    pub render_state: Option<&'a egui_wgpu::RenderState>,
}

impl FigureExport {
    /// Whether a figure is being drawn or written.
    pub fn busy(&self) -> bool {
        self.saving.is_some()
    }

    /// The window, and the export's progress; a finished export's message
    /// (or why it failed) goes to `notify`.
    pub fn ui(
        &mut self,
        ctx: &egui::Context,
        scene: &Scene<'_>,
        notify: &mut dyn FnMut(Result<String, String>),
    ) {
        if let Some(mut saving) = self.saving.take() {
            match saving.poll(ctx) {
                DialogPoll::Done(result) => notify(result),
                DialogPoll::Closed => {}
                DialogPoll::Waiting => self.saving = Some(saving),
            }
        }
        // A choice the topic on screen does not offer falls back to the window.
        let offered = match self.subject {
            Subject::Window | Subject::View => true,
            Subject::ThreeD => scene.has_3d,
            Subject::Diagram(id) => scene.diagrams.iter().any(|d| d.id == id),
        };
        if !offered {
            self.subject = Subject::Window;
        }
        if !matches!(self.subject, Subject::Diagram(_)) {
            self.format = Format::Png;
        }
        let mut open = self.open;
        egui::Window::new("Export figure")
            .open(&mut open)
            .resizable(false)
            .collapsible(false)
            .show(ctx, |ui| self.contents_ui(ui, scene));
        self.open = open;
    }

    fn contents_ui(&mut self, ui: &mut egui::Ui, scene: &Scene<'_>) {
        ui.strong("What");
        ui.radio_value(&mut self.subject, Subject::Window, "The whole window");
        ui.radio_value(
            &mut self.subject,
            Subject::View,
            "The topic's view alone (no menus or side panels)",
        );
        if scene.has_3d {
            ui.radio_value(&mut self.subject, Subject::ThreeD, "The 3D view alone");
        }
        for diagram in scene.diagrams {
            ui.radio_value(
                &mut self.subject,
                Subject::Diagram(diagram.id),
                diagram.title,
            );
        }
        ui.separator();
        let diagram = matches!(self.subject, Subject::Diagram(_));
        egui::Grid::new("figure options")
            .num_columns(2)
            .show(ui, |ui| {
                ui.label("Format");
                ui.horizontal(|ui| {
                    ui.radio_value(&mut self.format, Format::Png, "PNG (pixels)");
                    ui.add_enabled_ui(diagram, |ui| {
                        ui.radio_value(&mut self.format, Format::Svg, "SVG (vectors)")
                            .on_hover_text("Lines and text stay sharp at any size; text stays text")
                            .on_disabled_hover_text("Only the 2D diagrams can be vectors");
                    });
                });
                ui.end_row();
                if self.format == Format::Png {
                    ui.label("Scale");
                    ui.horizontal(|ui| {
                        for (scale, label) in [(1.0, "1\u{d7}"), (2.0, "2\u{d7}"), (4.0, "4\u{d7}")]
                        {
                            ui.radio_value(&mut self.scale, scale, label);
                        }
                    });
                    ui.end_row();
                }
                if diagram {
                    ui.label("Size");
                    ui.horizontal(|ui| {
                        let [w, h] = &mut self.diagram_size;
                        let width = ui.label("width");
                        ui.add(egui::DragValue::new(w).range(64..=4096))
                            .labelled_by(width.id);
                        let height = ui.label("height");
                        ui.add(egui::DragValue::new(h).range(64..=4096))
                            .labelled_by(height.id);
                        ui.label("points");
                    });
                    ui.end_row();
                }
                ui.label("Background");
                ui.checkbox(&mut self.transparent, "Transparent");
                ui.end_row();
            });
        let [w, h] = self.size(scene);
        let pixels = match self.format {
            Format::Png => {
                let [pw, ph] = self.figure(scene).pixels();
                format!("{pw} \u{d7} {ph} pixels")
            }
            Format::Svg => format!("{w} \u{d7} {h} points"),
        };
        ui.label(egui::RichText::new(format!("The figure: {pixels}.")).weak());
        ui.horizontal(|ui| {
            let ready = self.saving.is_none()
                && (self.format == Format::Svg || scene.render_state.is_some());
            if ui
                .add_enabled(ready, egui::Button::new("Export\u{2026}"))
                .on_disabled_hover_text(if self.saving.is_some() {
                    "A figure is being written"
                } else {
                    "Pictures need a graphics adapter; SVG diagrams do not"
                })
                .clicked()
            {
                self.start(scene);
            }
            if self.saving.is_some() {
                ui.spinner();
                ui.label("Drawing and writing the figure\u{2026}");
            }
        });
    }

    /// The figure's size in points.
    fn size(&self, scene: &Scene<'_>) -> [u32; 2] {
        match self.subject {
            Subject::Diagram(_) => self.diagram_size,
            Subject::Window | Subject::View | Subject::ThreeD => [
                scene.window.x.round().clamp(16.0, 8192.0) as u32,
                scene.window.y.round().clamp(16.0, 8192.0) as u32,
            ],
        }
    }

    fn figure(&self, scene: &Scene<'_>) -> Figure {
        // The largest scale that keeps the picture within 8192 pixels a side.
        let [w, h] = self.size(scene);
        let fits = 8192.0 / w.max(h) as f32;
        Figure {
            size: [w, h],
            scale: match self.format {
                Format::Png => self.scale.min(fits),
                Format::Svg => 1.0,
            },
            transparent: self.transparent,
        }
    }

    /// The file's name as offered in the save dialog.
    fn file_name(&self, scene: &Scene<'_>) -> String {
        let what = match self.subject {
            Subject::Window => "window",
            Subject::View => "view",
            Subject::ThreeD => "3d",
            Subject::Diagram(id) => id,
        };
        let ending = match self.format {
            Format::Png => "png",
            Format::Svg => "svg",
        };
        format!("{}-{what}.{ending}", scene.topic)
    }

    fn start(&mut self, scene: &Scene<'_>) {
        let link = Link {
            state: scene.state.clone(),
            frame: false,
        };
        let figure = self.figure(scene);
        let subject = self.subject;
        let format = self.format;
        let render_state = scene.render_state.map(own_renderer);
        let kind = match format {
            Format::Png => FileKind::FigurePng,
            Format::Svg => FileKind::FigureSvg,
        };
        self.saving = Some(Dialog::save(
            "Export figure",
            &self.file_name(scene),
            kind,
            move |_name| draw(&link, subject, format, figure, render_state.as_ref()),
        ));
    }
}

/// The same GPU with a renderer of its own: the figure's copy of the app
/// has its own fonts and views, which must not replace the window's.
fn own_renderer(shared: &egui_wgpu::RenderState) -> egui_wgpu::RenderState {
    let renderer = egui_wgpu::Renderer::new(
        &shared.device,
        shared.target_format,
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    egui_wgpu::RenderState {
        renderer: std::sync::Arc::new(egui::mutex::RwLock::new(renderer)),
        ..shared.clone()
    }
}

/// How long a figure waits for the scene's background work.
const WAIT: std::time::Duration = std::time::Duration::from_mins(2);

/// Draws the figure of `link` and encodes it.
fn draw(
    link: &Link,
    subject: Subject,
    format: Format,
    figure: Figure,
    render_state: Option<&egui_wgpu::RenderState>,
) -> Result<Encoded, String> {
    let ctx = egui::Context::default();
    let mut app = crate::GfxApp::from_link(&ctx, render_state.cloned(), &AppState::default(), link);
    let what = match subject {
        Subject::Window => "the window".to_owned(),
        Subject::View => "the view".to_owned(),
        Subject::ThreeD => "the 3D view".to_owned(),
        Subject::Diagram(id) => format!("the {id} diagram"),
    };
    if format == Format::Svg {
        let Subject::Diagram(id) = subject else {
            return Err("only the 2D diagrams can be written as SVG".to_owned());
        };
        let output = headless::diagram_output(&mut app, &ctx, render_state, id, figure, WAIT)
            .map_err(|e| e.to_string())?;
        let size = egui::vec2(figure.size[0] as f32, figure.size[1] as f32);
        return Ok(Encoded {
            bytes: crate::svg::document(&output.shapes, size).into_bytes(),
            what: format!("{what} as SVG"),
        });
    }
    let render_state =
        render_state.ok_or("pictures need a graphics adapter, and none was found")?;
    let image = match subject {
        Subject::Window => headless::render_figure(&mut app, &ctx, render_state, figure, WAIT),
        Subject::View => headless::render_figure(&mut app, &ctx, render_state, figure, WAIT)
            .and_then(|image| {
                headless::crop(&image, app.view_rect(), figure.scale).ok_or_else(|| {
                    headless::HeadlessError::Render("the view was not drawn".to_owned())
                })
            }),
        Subject::ThreeD => headless::render_figure(&mut app, &ctx, render_state, figure, WAIT)
            .and_then(|image| {
                let rect = app.viewport_rect(&ctx).ok_or_else(|| {
                    headless::HeadlessError::Render(
                        "the 3D view is not on screen in this scene (choose View: 3D or Both)"
                            .to_owned(),
                    )
                })?;
                headless::crop(&image, rect, figure.scale).ok_or_else(|| {
                    headless::HeadlessError::Render("the 3D view was not drawn".to_owned())
                })
            }),
        Subject::Diagram(id) => {
            headless::render_diagram(&mut app, &ctx, render_state, id, figure, WAIT)
        }
    }
    .map_err(|e| e.to_string())?;
    let png = headless::encode_png(&image)?;
    let [w, h] = figure.pixels();
    Ok(Encoded {
        bytes: png,
        what: format!("{what} ({w} \u{d7} {h} pixels)"),
    })
}
