//! The eye view: a small image ray-traced from E along D with the same core
//! intersection code, shaded by N·L and tinted by the case each pixel took.

use egui::{Color32, ColorImage, TextureHandle, TextureOptions};
use gfxlab_core::ray_sphere::{Case, EyeImage, Precision, RaySphereQuery, Solver, render_eye_view};
use glam::DVec3;

pub const WIDTH: u32 = 320;
pub const HEIGHT: u32 = 240;
/// Vertical field of view of the eye's pinhole camera.
pub const FOV_Y_DEGREES: f64 = 60.0;

/// Tint of each case (outside hits warm, inside hits cool).
pub fn case_color(case: Case) -> Color32 {
    match case {
        Case::Outside => Color32::from_rgb(255, 170, 70),
        Case::Inside => Color32::from_rgb(90, 160, 255),
        Case::Behind => Color32::from_rgb(70, 58, 84),
        Case::Miss => Color32::from_rgb(24, 26, 31),
    }
}

fn to_color_image(image: &EyeImage) -> ColorImage {
    let pixels = image
        .samples
        .iter()
        .map(|s| {
            let base = case_color(s.case);
            match s.case {
                Case::Outside | Case::Inside => {
                    let k = 0.15 + 0.85 * s.shade.clamp(0.0, 1.0);
                    Color32::from_rgb(
                        (f32::from(base.r()) * k) as u8,
                        (f32::from(base.g()) * k) as u8,
                        (f32::from(base.b()) * k) as u8,
                    )
                }
                Case::Behind | Case::Miss => base,
            }
        })
        .collect();
    ColorImage::new([image.width as usize, image.height as usize], pixels)
}

/// While a handle is being dragged the eye view is traced at a quarter of
/// its width and height (a sixteenth of the rays) and drawn smoothly over
/// the same area; the whole image follows once the drag ends. A phone's
/// processor keeps up with the drag this way.
pub const PREVIEW_DIVISOR: u32 = 4;

#[derive(Default)]
pub struct EyeView {
    /// The scene traced, and whether at the whole resolution.
    key: Option<(RaySphereQuery, Solver, Precision, bool)>,
    /// The pixels traced (for the shares of each case).
    traced: usize,
    texture: Option<TextureHandle>,
    counts: [usize; 4],
    error: Option<String>,
}

impl EyeView {
    /// The pixels traced for the image on screen.
    pub fn traced(&self) -> usize {
        self.traced
    }

    /// Re-render when the scene or solver changed, then show the image.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        query: &RaySphereQuery,
        solver: Solver,
        precision: Precision,
    ) {
        // A preview while anything is held down and the scene moves; the
        // whole image once it is let go (or when nothing moved).
        let held = ui.input(|i| i.pointer.any_down() || i.any_touches());
        let moving = self
            .key
            .is_some_and(|(q, s, p, _)| (q, s, p) != (*query, solver, precision));
        let previewing = self.key.is_some_and(|k| !k.3);
        let whole = !(held && (moving || previewing));
        let key = (*query, solver, precision, whole);
        if self.key != Some(key) {
            self.key = Some(key);
            // Light from above and slightly behind the eye.
            let light = DVec3::new(0.3, 1.0, 0.0) - query.direction.normalize_or_zero() * 0.6;
            let divisor = if whole { 1 } else { PREVIEW_DIVISOR };
            let filter = if whole {
                TextureOptions::NEAREST
            } else {
                TextureOptions::LINEAR
            };
            match render_eye_view(
                query,
                FOV_Y_DEGREES.to_radians(),
                WIDTH / divisor,
                HEIGHT / divisor,
                light,
                solver,
                precision,
            ) {
                Ok(image) => {
                    self.counts = [0; 4];
                    self.traced = image.samples.len();
                    for s in &image.samples {
                        let slot = match s.case {
                            Case::Outside => 0,
                            Case::Inside => 1,
                            Case::Behind => 2,
                            Case::Miss => 3,
                        };
                        if let Some(c) = self.counts.get_mut(slot) {
                            *c += 1;
                        }
                    }
                    let color_image = to_color_image(&image);
                    match &mut self.texture {
                        Some(texture) => texture.set(color_image, filter),
                        None => {
                            self.texture =
                                Some(ui.ctx().load_texture("eye view", color_image, filter));
                        }
                    }
                    self.error = None;
                }
                Err(error) => self.error = Some(error.to_string()),
            }
        }
        if let Some(error) = &self.error {
            ui.colored_label(Color32::from_rgb(230, 110, 110), error);
            return;
        }
        if let Some(texture) = &self.texture {
            // The frame's stroke lies outside the image: leave room for it,
            // or the panel widens by its width on every frame.
            let stroke = egui::Stroke::new(1.0, Color32::from_gray(90));
            let width = (ui.available_width() - 2.0 * stroke.width).min(WIDTH as f32);
            let size = egui::vec2(width, width * HEIGHT as f32 / WIDTH as f32);
            egui::Frame::new().stroke(stroke).show(ui, |ui| {
                ui.add(
                    egui::Image::new((texture.id(), size))
                        .alt_text("Eye view: the sphere as seen from E along D"),
                );
            });
        }
        let total = self.traced.max(1) as f32;
        if self.counts.get(3).copied() == Some(self.traced) {
            ui.label(egui::RichText::new("No pixel's ray meets the sphere: from E it looks smaller than a pixel, or it is out of view.").small());
        }
        ui.horizontal_wrapped(|ui| {
            for (i, (case, name)) in [
                (Case::Outside, "outside hit"),
                (Case::Inside, "inside hit"),
                (Case::Behind, "behind"),
                (Case::Miss, "miss"),
            ]
            .into_iter()
            .enumerate()
            {
                let share = self.counts.get(i).copied().unwrap_or(0) as f32 / total * 100.0;
                crate::widgets::swatch(ui, case_color(case));
                ui.label(format!("{name} {share:.0}%"));
            }
        });
    }
}
