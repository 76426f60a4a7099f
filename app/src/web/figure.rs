//! File > Export figure in the browser, as on the desktop: the window or the
//! view as PNG (the page's own frame, read back from the GPU once it is
//! drawn: eframe's screenshot of the next frame) and the topic's 2D
//! diagrams as SVG (egui's shapes of the diagram drawn alone, text as
//! text), each saved as a download.

use std::sync::{Arc, mpsc};

use crate::files::{Dialog, DialogPoll, Encoded, FileKind};
use crate::state::AppState;
use crate::state::link::Link;
use crate::topic::Diagram;

/// How many frames a diagram drawn alone may take to settle (the sphere's
/// chart measures every method first, a slice a frame in the browser).
const MAX_FRAMES: usize = 600;

/// What the figures need of the scene on screen.
pub struct Scene {
    pub link: Link,
    pub topic: &'static str,
    pub diagrams: &'static [Diagram],
    /// Where the topic's view was drawn, in points.
    pub view: egui::Rect,
}

/// A picture asked of the next frame.
struct Shot {
    /// The view alone (its rect in points), or the whole window.
    crop: Option<egui::Rect>,
    name: String,
    what: &'static str,
    image: mpsc::Receiver<Arc<egui::ColorImage>>,
}

/// The Export figure window and what it is saving.
#[derive(Default)]
pub struct PageFigures {
    pub open: bool,
    shot: Option<Shot>,
    saving: Option<Dialog<Result<String, String>>>,
}

impl PageFigures {
    /// Whether a figure is being made or saved.
    pub fn busy(&self) -> bool {
        self.shot.is_some() || self.saving.is_some()
    }

    /// The window, and the figures on their way; `done` gets each
    /// figure's notice (or why it failed).
    pub fn ui(
        &mut self,
        ctx: &egui::Context,
        scene: &Scene,
        done: &mut dyn FnMut(Result<String, String>),
    ) {
        self.poll(ctx, done);
        if !self.open {
            return;
        }
        let mut open = self.open;
        let mut asked = None;
        egui::Window::new("Export figure")
            .open(&mut open)
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .show(ctx, |ui| {
                ui.label("What is on screen now, saved as a download.");
                ui.add_enabled_ui(!self.busy(), |ui| {
                    if ui.button("The window (PNG)").clicked() {
                        asked = Some(Asked::Window);
                    }
                    if ui.button("The view (PNG)").clicked() {
                        asked = Some(Asked::View);
                    }
                    for diagram in scene.diagrams {
                        if ui
                            .button(format!("{} (SVG)", diagram.title))
                            .on_hover_text(
                                "Vectors, with the text as text: for a handout or a slide",
                            )
                            .clicked()
                        {
                            asked = Some(Asked::Diagram(diagram.id));
                        }
                    }
                });
                if self.busy() {
                    ui.horizontal(|ui| {
                        ui.spinner();
                        ui.label("Making the figure\u{2026}");
                    });
                }
            });
        self.open = open;
        match asked {
            Some(Asked::Window) => self.shoot(ctx, scene, None),
            Some(Asked::View) => self.shoot(ctx, scene, Some(scene.view)),
            Some(Asked::Diagram(id)) => {
                let link = scene.link.clone();
                let size = scene.view.size().max(egui::vec2(320.0, 240.0)).round();
                let name = format!("{}-{id}.svg", scene.topic);
                self.saving = Some(Dialog::save(
                    "Export figure",
                    &name,
                    FileKind::FigureSvg,
                    move |_| diagram_svg(&link, id, size),
                ));
            }
            None => {}
        }
    }

    /// Asks eframe for a picture of the next frame (drawn without this
    /// window: it closes first).
    fn shoot(&mut self, ctx: &egui::Context, scene: &Scene, crop: Option<egui::Rect>) {
        self.open = false;
        let (sender, image) = mpsc::channel();
        let repaint = ctx.clone();
        ctx.send_viewport_cmd(egui::ViewportCommand::Screenshot(
            egui::ScreenshotCallback::new(move |picture| {
                let _ = sender.send(picture);
                repaint.request_repaint();
            }),
        ));
        ctx.request_repaint();
        let (part, what) = if crop.is_some() {
            ("view", "the view")
        } else {
            ("window", "the window")
        };
        self.shot = Some(Shot {
            crop,
            name: format!("{}-{part}.png", scene.topic),
            what,
            image,
        });
    }

    fn poll(&mut self, ctx: &egui::Context, done: &mut dyn FnMut(Result<String, String>)) {
        if let Some(shot) = &self.shot {
            match shot.image.try_recv() {
                Ok(picture) => {
                    let shot = self.shot.take().expect("matched just above");
                    let scale = ctx.pixels_per_point();
                    match png(&picture, shot.crop, scale) {
                        Ok(bytes) => {
                            let what = format!("{} ({} bytes of PNG)", shot.what, bytes.len());
                            self.saving = Some(Dialog::save(
                                "Export figure",
                                &shot.name,
                                FileKind::FigurePng,
                                move |_| Ok(Encoded { bytes, what }),
                            ));
                        }
                        Err(problem) => done(Err(problem)),
                    }
                }
                Err(mpsc::TryRecvError::Empty) => ctx.request_repaint(),
                Err(mpsc::TryRecvError::Disconnected) => {
                    self.shot = None;
                    done(Err(
                        "The browser gave no picture of the page; nothing was saved.".to_owned(),
                    ));
                }
            }
        }
        if let Some(saving) = &mut self.saving {
            match saving.poll(ctx) {
                DialogPoll::Waiting => {}
                DialogPoll::Done(result) => {
                    self.saving = None;
                    done(result);
                }
                DialogPoll::Closed => self.saving = None,
            }
        }
    }
}

/// What the window was asked for.
enum Asked {
    Window,
    View,
    Diagram(&'static str),
}

/// `picture` (the page's pixels, `scale` a point) as PNG, cut to `crop`
/// (points) when given.
fn png(
    picture: &egui::ColorImage,
    crop: Option<egui::Rect>,
    scale: f32,
) -> Result<Vec<u8>, String> {
    let [width, height] = picture.size;
    let whole =
        egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(width as f32, height as f32));
    let part = crop.map_or(whole, |rect| {
        egui::Rect::from_min_max(
            (rect.min.to_vec2() * scale).round().to_pos2(),
            (rect.max.to_vec2() * scale).round().to_pos2(),
        )
        .intersect(whole)
    });
    if !part.is_positive() {
        return Err("The view was not on the page, so there was nothing to save.".to_owned());
    }
    let (x0, y0) = (part.min.x as usize, part.min.y as usize);
    let (w, h) = (part.width() as usize, part.height() as usize);
    let mut rgba = Vec::with_capacity(w * h * 4);
    for y in y0..y0 + h {
        for pixel in &picture.pixels[y * width + x0..y * width + x0 + w] {
            rgba.extend_from_slice(&pixel.to_array());
        }
    }
    let mut bytes = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut bytes),
        &rgba,
        w as u32,
        h as u32,
        image::ExtendedColorType::Rgba8,
    )
    .map_err(|e| format!("The picture could not be encoded as PNG: {e}"))?;
    Ok(bytes)
}

/// The diagram `id` of the scene `link` opens, drawn alone at `size`
/// points, as SVG.
fn diagram_svg(link: &Link, id: &'static str, size: egui::Vec2) -> Result<Encoded, String> {
    let ctx = egui::Context::default();
    let mut app = crate::GfxApp::from_link(&ctx, None, &AppState::default(), link);
    let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, size);
    let mut shapes = Vec::new();
    let mut settled = 0;
    for frame in 0..MAX_FRAMES {
        let input = egui::RawInput {
            screen_rect: Some(screen),
            time: Some(frame as f64 / 60.0),
            ..Default::default()
        };
        let output = ctx.run_ui(input, |ui| {
            app.diagram_ui(ui, id, true);
        });
        shapes = output.shapes;
        settled = if app.busy().is_some() { 0 } else { settled + 1 };
        if settled >= 2 {
            break;
        }
    }
    if let Some(what) = app.busy() {
        return Err(format!(
            "The diagram is still being worked out ({what}); try again in a moment."
        ));
    }
    Ok(Encoded {
        bytes: crate::svg::document(&shapes, size).into_bytes(),
        what: format!("the {id} diagram as SVG"),
    })
}
