//! A frame's shapes as SVG: the 2D diagrams (cross-section, plots, stencil
//! ring, eigenvalue plane, error chart) written as vectors from the very
//! shapes the screen draws, with their text as text.
//!
//! egui hands over each frame as [`egui::epaint::ClippedShape`]s before it
//! turns them into triangles; this module writes those shapes one to one
//! (lines, circles, paths, rectangles and text) instead, so a figure for a
//! slide or a handout needs no second drawing of each diagram.

use std::fmt::Write as _;

use egui::epaint::{
    self, ClippedShape, Color32, ColorMode, Galley, PathStroke, Pos2, Rect, Shape, Stroke,
    StrokeKind,
};

/// The SVG document of `shapes` on a canvas of `size` points (its user
/// units): shapes in paint order, each group clipped as on screen.
pub fn document(shapes: &[ClippedShape], size: egui::Vec2) -> String {
    let mut out = String::new();
    let canvas = Rect::from_min_size(Pos2::ZERO, size);
    let _ = writeln!(
        out,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#,
        w = num(size.x),
        h = num(size.y)
    );
    let mut writer = Writer {
        out,
        clips: 0,
        open_clip: None,
    };
    for clipped in shapes {
        writer.clip_to(clipped.clip_rect, canvas);
        writer.shape(&clipped.shape);
    }
    writer.close_clip();
    writer.out.push_str("</svg>\n");
    writer.out
}

struct Writer {
    out: String,
    /// Clip paths defined so far (their ids are `clip0`, `clip1`, …).
    clips: usize,
    /// The clip rectangle of the group that is open, if one is.
    open_clip: Option<Rect>,
}

impl Writer {
    /// Start a group clipped to `clip`, unless the open one is; a clip
    /// that holds the whole canvas needs no group.
    fn clip_to(&mut self, clip: Rect, canvas: Rect) {
        let clip = clip.intersect(canvas);
        let wanted = (!clip.contains_rect(canvas)).then_some(clip);
        if wanted == self.open_clip {
            return;
        }
        self.close_clip();
        if let Some(rect) = wanted {
            let id = self.clips;
            self.clips += 1;
            let _ = writeln!(
                self.out,
                r#"<clipPath id="clip{id}"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath><g clip-path="url(#clip{id})">"#,
                num(rect.min.x),
                num(rect.min.y),
                num(rect.width().max(0.0)),
                num(rect.height().max(0.0)),
            );
            self.open_clip = Some(rect);
        }
    }

    fn close_clip(&mut self) {
        if self.open_clip.take().is_some() {
            self.out.push_str("</g>\n");
        }
    }

    fn shape(&mut self, shape: &Shape) {
        match shape {
            Shape::Noop | Shape::Callback(_) => {}
            Shape::Vec(shapes) => shapes.iter().for_each(|s| self.shape(s)),
            Shape::Circle(c) => {
                let _ = writeln!(
                    self.out,
                    r#"<circle cx="{}" cy="{}" r="{}"{}/>"#,
                    num(c.center.x),
                    num(c.center.y),
                    num(c.radius),
                    paint(c.fill, c.stroke)
                );
            }
            Shape::Ellipse(e) => {
                let _ = writeln!(
                    self.out,
                    r#"<ellipse cx="{}" cy="{}" rx="{}" ry="{}"{}{}/>"#,
                    num(e.center.x),
                    num(e.center.y),
                    num(e.radius.x),
                    num(e.radius.y),
                    rotation(e.angle, e.center),
                    paint(e.fill, e.stroke)
                );
            }
            Shape::LineSegment { points, stroke } => {
                if visible_stroke(*stroke) {
                    let _ = writeln!(
                        self.out,
                        r#"<line x1="{}" y1="{}" x2="{}" y2="{}"{}/>"#,
                        num(points[0].x),
                        num(points[0].y),
                        num(points[1].x),
                        num(points[1].y),
                        paint(Color32::TRANSPARENT, *stroke)
                    );
                }
            }
            Shape::Path(path) => {
                let stroke = solid(&path.stroke, &path.points);
                let fill = if path.closed {
                    path.fill
                } else {
                    Color32::TRANSPARENT
                };
                self.polyline(&path.points, path.closed, fill, stroke);
            }
            Shape::Band(band) => {
                let mut points: Vec<Pos2> = band
                    .points
                    .iter()
                    .map(|p| Pos2::new(p.x, p.y.min))
                    .collect();
                points.extend(band.points.iter().rev().map(|p| Pos2::new(p.x, p.y.max)));
                self.polyline(&points, true, band.fill, band.stroke);
            }
            Shape::Rect(r) => self.rect(r),
            Shape::Text(text) => self.text(text),
            Shape::Mesh(mesh) => self.mesh(mesh),
            Shape::QuadraticBezier(b) => {
                self.bezier('Q', &b.points, b.closed, b.fill, &b.stroke);
            }
            Shape::CubicBezier(b) => {
                self.bezier('C', &b.points, b.closed, b.fill, &b.stroke);
            }
        }
    }

    fn polyline(&mut self, points: &[Pos2], closed: bool, fill: Color32, stroke: Stroke) {
        if points.len() < 2 {
            return;
        }
        let list: Vec<String> = points
            .iter()
            .map(|p| format!("{},{}", num(p.x), num(p.y)))
            .collect();
        let _ = writeln!(
            self.out,
            r#"<{} points="{}"{}/>"#,
            if closed { "polygon" } else { "polyline" },
            list.join(" "),
            paint(fill, stroke)
        );
    }

    /// A Bézier curve: `points` start, control points and end, `command`
    /// SVG's letter for its degree (`Q` quadratic, `C` cubic).
    fn bezier(
        &mut self,
        command: char,
        points: &[Pos2],
        closed: bool,
        fill: Color32,
        stroke: &PathStroke,
    ) {
        let Some((start, rest)) = points.split_first() else {
            return;
        };
        let mut d = format!("M{} {} {command}", num(start.x), num(start.y));
        for p in rest {
            let _ = write!(d, "{} {} ", num(p.x), num(p.y));
        }
        let mut d = d.trim_end().to_owned();
        if closed {
            d.push_str(" Z");
        }
        let fill = if closed { fill } else { Color32::TRANSPARENT };
        let _ = writeln!(
            self.out,
            r#"<path d="{d}"{}/>"#,
            paint(fill, solid(stroke, points))
        );
    }

    fn rect(&mut self, r: &epaint::RectShape) {
        // The fill covers the rectangle; the stroke sits inside, on or
        // outside its edge as the shape says.
        let half = r.stroke.width * 0.5;
        let radius = f32::from(r.corner_radius.nw.max(r.corner_radius.ne))
            .max(f32::from(r.corner_radius.sw.max(r.corner_radius.se)));
        let centre = r.rect.center();
        let transform = rotation(r.angle, centre);
        if !invisible(r.fill) {
            let _ = writeln!(
                self.out,
                r#"<rect x="{}" y="{}" width="{}" height="{}"{}{}{}/>"#,
                num(r.rect.min.x),
                num(r.rect.min.y),
                num(r.rect.width().max(0.0)),
                num(r.rect.height().max(0.0)),
                corner(radius),
                transform,
                paint(r.fill, Stroke::NONE)
            );
        }
        if visible_stroke(r.stroke) {
            let edge = match r.stroke_kind {
                StrokeKind::Inside => r.rect.shrink(half),
                StrokeKind::Middle => r.rect,
                StrokeKind::Outside => r.rect.expand(half),
            };
            let _ = writeln!(
                self.out,
                r#"<rect x="{}" y="{}" width="{}" height="{}"{}{}{}/>"#,
                num(edge.min.x),
                num(edge.min.y),
                num(edge.width().max(0.0)),
                num(edge.height().max(0.0)),
                corner(radius),
                transform,
                paint(Color32::TRANSPARENT, r.stroke)
            );
        }
    }

    /// Text as text: one `<text>` a row and colour, at the glyphs' own
    /// baseline, stretched to the width it has on screen so that a viewer
    /// with another font keeps the layout.
    fn text(&mut self, shape: &epaint::TextShape) {
        let galley: &Galley = &shape.galley;
        let job = &galley.job;
        let Some(first_section) = job.sections.first() else {
            return;
        };
        // The section of each glyph: glyphs come in the order of the
        // text's characters, line breaks excepted.
        let mut chars = job.text.char_indices().filter(|&(_, c)| c != '\n');
        let mut in_step = true;
        let section_of = |byte: usize| {
            job.sections
                .iter()
                .find(|s| s.byte_range.contains(&epaint::text::ByteIndex(byte)))
                .unwrap_or(first_section)
        };
        let colour_of = |section: &epaint::text::LayoutSection| {
            let colour = shape.override_text_color.unwrap_or(
                if section.format.color == Color32::PLACEHOLDER {
                    shape.fallback_color
                } else {
                    section.format.color
                },
            );
            colour.gamma_multiply(shape.opacity_factor)
        };
        let transform = rotation(shape.angle, shape.pos);
        for placed in &galley.rows {
            let origin = shape.pos + placed.pos.to_vec2();
            // Runs of glyphs that share a section.
            let mut runs: Vec<(&epaint::text::LayoutSection, Vec<&epaint::text::Glyph>)> =
                Vec::new();
            for glyph in &placed.row.glyphs {
                let section = match chars.next() {
                    Some((byte, c)) if in_step && c == glyph.chr => section_of(byte),
                    _ => {
                        in_step = false;
                        first_section
                    }
                };
                match runs.last_mut() {
                    Some((s, glyphs)) if std::ptr::eq(*s, section) => glyphs.push(glyph),
                    _ => runs.push((section, vec![glyph])),
                }
            }
            for (section, glyphs) in runs {
                let text: String = glyphs.iter().map(|g| g.chr).collect();
                if text.trim().is_empty() {
                    continue;
                }
                let (Some(first), Some(last)) = (glyphs.first(), glyphs.last()) else {
                    continue;
                };
                let colour = colour_of(section);
                if invisible(colour) {
                    continue;
                }
                let font = &section.format.font_id;
                let family = match &font.family {
                    egui::FontFamily::Monospace => "Hack, 'DejaVu Sans Mono', monospace",
                    _ => "Ubuntu, 'DejaVu Sans', sans-serif",
                };
                let width = last.pos.x + last.advance_width - first.pos.x;
                let _ = writeln!(
                    self.out,
                    r#"<text x="{}" y="{}" font-family="{family}" font-size="{}" textLength="{}" lengthAdjust="spacingAndGlyphs" xml:space="preserve"{}{}>{}</text>"#,
                    num(origin.x + first.pos.x),
                    num(origin.y + first.pos.y),
                    num(font.size),
                    num(width.max(0.0)),
                    transform,
                    fill_only(colour),
                    escape(&text)
                );
            }
        }
    }

    /// A mesh of coloured triangles (plot fills); textured meshes (images)
    /// are not diagrams' and are left out.
    fn mesh(&mut self, mesh: &epaint::Mesh) {
        if mesh.texture_id != egui::TextureId::default() {
            return;
        }
        for tri in mesh.indices.chunks_exact(3) {
            let corners: Option<Vec<&epaint::Vertex>> =
                tri.iter().map(|&i| mesh.vertices.get(i as usize)).collect();
            let Some(corners) = corners else { continue };
            let [r, g, b, a] = corners.iter().fold([0u32; 4], |sum, v| {
                let c = v.color.to_array();
                [
                    sum[0] + u32::from(c[0]),
                    sum[1] + u32::from(c[1]),
                    sum[2] + u32::from(c[2]),
                    sum[3] + u32::from(c[3]),
                ]
            });
            let mean = |x: u32| u8::try_from(x / 3).expect("a mean of three bytes is a byte");
            let colour = Color32::from_rgba_premultiplied(mean(r), mean(g), mean(b), mean(a));
            let points: Vec<Pos2> = corners.iter().map(|v| v.pos).collect();
            self.polyline(&points, true, colour, Stroke::NONE);
        }
    }
}

/// A path's stroke in one colour (a gradient is drawn in its middle colour).
fn solid(stroke: &PathStroke, points: &[Pos2]) -> Stroke {
    let colour = match &stroke.color {
        ColorMode::Solid(c) => *c,
        ColorMode::UV(f) => {
            let bounds = Rect::from_points(points);
            f(bounds, bounds.center())
        }
    };
    Stroke::new(stroke.width, colour)
}

fn invisible(colour: Color32) -> bool {
    colour.a() == 0
}

fn visible_stroke(stroke: Stroke) -> bool {
    stroke.width > 0.0 && !invisible(stroke.color)
}

/// `fill` and `stroke` attributes (none for a transparent part).
fn paint(fill: Color32, stroke: Stroke) -> String {
    let mut attrs = if invisible(fill) {
        r#" fill="none""#.to_owned()
    } else {
        fill_only(fill)
    };
    if visible_stroke(stroke) {
        let (rgb, alpha) = colour(stroke.color);
        let _ = write!(
            attrs,
            r#" stroke="{rgb}" stroke-width="{}""#,
            num(stroke.width)
        );
        if alpha < 1.0 {
            let _ = write!(attrs, r#" stroke-opacity="{}""#, num(alpha));
        }
    }
    attrs
}

fn fill_only(fill: Color32) -> String {
    let (rgb, alpha) = colour(fill);
    if alpha < 1.0 {
        format!(r#" fill="{rgb}" fill-opacity="{}""#, num(alpha))
    } else {
        format!(r#" fill="{rgb}""#)
    }
}

/// `#rrggbb` and the opacity of a premultiplied colour.
fn colour(c: Color32) -> (String, f32) {
    let [r, g, b, a] = c.to_srgba_unmultiplied();
    (format!("#{r:02x}{g:02x}{b:02x}"), f32::from(a) / 255.0)
}

fn corner(radius: f32) -> String {
    if radius > 0.0 {
        format!(r#" rx="{}""#, num(radius))
    } else {
        String::new()
    }
}

/// A rotation by `angle` radians about `centre` (none for 0).
fn rotation(angle: f32, centre: Pos2) -> String {
    if angle == 0.0 {
        String::new()
    } else {
        format!(
            r#" transform="rotate({} {} {})""#,
            num(angle.to_degrees()),
            num(centre.x),
            num(centre.y)
        )
    }
}

/// A coordinate to two decimals, without trailing zeros.
fn num(x: f32) -> String {
    if !x.is_finite() {
        return "0".to_owned();
    }
    let text = format!("{x:.2}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".to_owned()
    } else {
        text.to_owned()
    }
}

/// `text` with `&`, `<`, `>` and `"` as entities, for XML and HTML text and
/// attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shapes_of(draw: impl FnOnce(&egui::Painter)) -> Vec<ClippedShape> {
        let ctx = egui::Context::default();
        let input = egui::RawInput {
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, egui::vec2(200.0, 100.0))),
            ..Default::default()
        };
        let mut draw = Some(draw);
        let mut output = ctx.run_ui(input, |ui| {
            if let Some(draw) = draw.take() {
                draw(ui.painter());
            }
        });
        output.textures_delta.clear();
        output.shapes
    }

    #[test]
    fn shapes_become_their_svg_elements_and_text_stays_text() {
        let shapes = shapes_of(|painter| {
            painter.line_segment(
                [Pos2::new(10.0, 10.0), Pos2::new(190.0, 90.0)],
                Stroke::new(2.0, Color32::RED),
            );
            painter.circle_filled(Pos2::new(50.0, 50.0), 5.0, Color32::from_rgb(0, 0, 255));
            painter.text(
                Pos2::new(100.0, 50.0),
                egui::Align2::CENTER_CENTER,
                "E + D <t1>",
                egui::FontId::proportional(14.0),
                Color32::WHITE,
            );
        });
        let svg = document(&shapes, egui::vec2(200.0, 100.0));
        assert!(svg.contains(r##"<line x1="10" y1="10" x2="190" y2="90" fill="none" stroke="#ff0000" stroke-width="2"/>"##), "{svg}");
        assert!(
            svg.contains(r##"<circle cx="50" cy="50" r="5" fill="#0000ff"/>"##),
            "{svg}"
        );
        assert!(
            svg.contains(r##"fill="#ffffff">E + D &lt;t1&gt;</text>"##),
            "{svg}"
        );
        assert!(svg.contains(r#"font-size="14""#), "{svg}");
        assert!(svg.starts_with("<?xml"), "{svg}");
        assert!(svg.trim_end().ends_with("</svg>"), "{svg}");
    }

    #[test]
    fn a_clipped_shape_is_grouped_under_its_clip() {
        let shapes = shapes_of(|painter| {
            let clipped = painter.with_clip_rect(Rect::from_min_size(
                Pos2::new(20.0, 20.0),
                egui::vec2(40.0, 30.0),
            ));
            clipped.circle_filled(Pos2::new(30.0, 30.0), 20.0, Color32::GREEN);
        });
        let svg = document(&shapes, egui::vec2(200.0, 100.0));
        assert!(
            svg.contains(r#"<clipPath id="clip0"><rect x="20" y="20" width="40" height="30"/></clipPath><g clip-path="url(#clip0)">"#),
            "{svg}"
        );
        assert!(svg.contains("</g>"), "{svg}");
    }

    #[test]
    fn bezier_curves_are_paths_of_their_degree() {
        let stroke = PathStroke::new(1.0, Color32::WHITE);
        let shapes = shapes_of(|painter| {
            painter.add(epaint::QuadraticBezierShape::from_points_stroke(
                [Pos2::ZERO, Pos2::new(10.0, 0.0), Pos2::new(10.0, 10.0)],
                false,
                Color32::TRANSPARENT,
                stroke.clone(),
            ));
            painter.add(epaint::CubicBezierShape::from_points_stroke(
                [
                    Pos2::ZERO,
                    Pos2::new(5.0, 0.0),
                    Pos2::new(10.0, 5.0),
                    Pos2::new(10.0, 10.0),
                ],
                true,
                Color32::RED,
                stroke,
            ));
        });
        let svg = document(&shapes, egui::vec2(200.0, 100.0));
        assert!(
            svg.contains(r##"<path d="M0 0 Q10 0 10 10" fill="none" stroke="#ffffff""##),
            "{svg}"
        );
        assert!(
            svg.contains(r##"<path d="M0 0 C5 0 10 5 10 10 Z" fill="#ff0000""##),
            "{svg}"
        );
    }

    #[test]
    fn numbers_are_short_and_never_nan() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(1.256), "1.26");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(f32::NAN), "0");
        assert_eq!(
            colour(Color32::from_rgba_unmultiplied(255, 0, 0, 128)).0,
            "#ff0000"
        );
    }
}
