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

#[derive(Default)]
pub struct EyeView {
    key: Option<(RaySphereQuery, Solver, Precision)>,
    texture: Option<TextureHandle>,
    counts: [usize; 4],
    error: Option<String>,
}

impl EyeView {
    /// Re-render when the scene or solver changed, then show the image.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        query: &RaySphereQuery,
        solver: Solver,
        precision: Precision,
    ) {
        let key = (*query, solver, precision);
        if self.key != Some(key) {
            self.key = Some(key);
            // Light from above and slightly behind the eye.
            let light = DVec3::new(0.3, 1.0, 0.0) - query.direction.normalize_or_zero() * 0.6;
            match render_eye_view(
                query,
                FOV_Y_DEGREES.to_radians(),
                WIDTH,
                HEIGHT,
                light,
                solver,
                precision,
            ) {
                Ok(image) => {
                    self.counts = [0; 4];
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
                        Some(texture) => texture.set(color_image, TextureOptions::NEAREST),
                        None => {
                            self.texture = Some(ui.ctx().load_texture(
                                "eye view",
                                color_image,
                                TextureOptions::NEAREST,
                            ));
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
        let total = (WIDTH * HEIGHT) as f32;
        if self.counts.get(3).copied() == Some((WIDTH * HEIGHT) as usize) {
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
