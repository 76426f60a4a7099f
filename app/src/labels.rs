//! Text labels that do not collide: each label is put where it was asked
//! for when that place is free, otherwise at the nearest free place around
//! its point, with a leader line back to the point.
//!
//! Labels are placed in the order they come (the first keeps its place),
//! each avoiding the labels placed before it and the obstacles given (the
//! handles a user drags, the points a label names), and staying inside the
//! view.

use egui::{Color32, Painter, Pos2, Rect, Stroke, Vec2, vec2};

/// The gap kept between a label and anything else.
const GAP: f32 = 2.0;
/// How far from its point a moved label may go, in steps.
const RINGS: [f32; 5] = [10.0, 20.0, 34.0, 50.0, 70.0];
/// Directions tried around the point, starting up and to the right.
const DIRECTIONS: [Vec2; 8] = [
    vec2(1.0, -1.0),
    vec2(1.0, 0.0),
    vec2(0.0, -1.0),
    vec2(-1.0, -1.0),
    vec2(-1.0, 0.0),
    vec2(1.0, 1.0),
    vec2(0.0, 1.0),
    vec2(-1.0, 1.0),
];

/// Where a label went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placed {
    pub rect: Rect,
    /// From the label's point to the label, when it had to move.
    pub leader: Option<[Pos2; 2]>,
}

/// The labels of one view placed so far, and what they must not cover.
#[derive(Clone, Debug)]
pub struct Layout {
    bounds: Rect,
    taken: Vec<Rect>,
}

impl Layout {
    /// Labels inside `bounds`, clear of `obstacles`.
    pub fn new(bounds: Rect, obstacles: impl IntoIterator<Item = Rect>) -> Self {
        Self {
            bounds,
            taken: obstacles.into_iter().collect(),
        }
    }

    /// A round obstacle (a handle or a marked point) as its box.
    pub fn dot(centre: Pos2, radius: f32) -> Rect {
        Rect::from_center_size(centre, Vec2::splat(2.0 * radius))
    }

    /// Marks `rect` as covered (e.g. a label drawn without placement).
    pub fn cover(&mut self, rect: Rect) {
        self.taken.push(rect);
    }

    /// How much of `rect` (grown by the gap) is covered or outside the view.
    fn clash(&self, rect: Rect) -> f32 {
        let grown = rect.expand(GAP);
        let outside = grown.area() - grown.intersect(self.bounds).area().max(0.0);
        self.taken
            .iter()
            .map(|t| {
                let i = grown.intersect(*t);
                if i.is_positive() { i.area() } else { 0.0 }
            })
            .sum::<f32>()
            + outside
    }

    /// Places a label of `size` for `point`, where it is wanted at
    /// `wanted` (its box as drawn without placement). The first free place
    /// wins: `wanted`, then around `point` at growing distances; when
    /// nothing around is free, the place that covers least.
    pub fn place(&mut self, point: Pos2, wanted: Rect) -> Placed {
        let size = wanted.size();
        let mut best = (self.clash(wanted), wanted);
        if best.0 > 0.0 {
            'search: for ring in RINGS {
                for dir in DIRECTIONS {
                    let rect = around(point, size, dir, ring);
                    let clash = self.clash(rect);
                    if clash < best.0 {
                        best = (clash, rect);
                        if clash <= 0.0 {
                            break 'search;
                        }
                    }
                }
            }
        }
        let rect = best.1;
        self.taken.push(rect);
        let leader = (rect != wanted && !rect.expand(4.0).contains(point))
            .then(|| [point, nearest_on(rect, point)]);
        Placed { rect, leader }
    }
}

impl Layout {
    /// Places a label of `size` for `point` only where nothing is covered:
    /// `wanted`, then around `point` at the first ring's distance (close
    /// enough to read as its point's, with no leader); `None` when no such
    /// place is free.
    pub fn place_if_free(&mut self, point: Pos2, wanted: Rect) -> Option<Placed> {
        let size = wanted.size();
        let free = std::iter::once(wanted)
            .chain(DIRECTIONS.iter().map(|dir| around(point, size, *dir, GAP)))
            .find(|rect| self.clash(*rect) <= 0.0)?;
        self.taken.push(free);
        Some(Placed {
            rect: free,
            leader: None,
        })
    }
}

/// A box of `size` whose side (or corner) nearest `point` is `distance`
/// away from it in direction `dir`.
fn around(point: Pos2, size: Vec2, dir: Vec2, distance: f32) -> Rect {
    let centre = point + dir.normalized() * distance + dir * size * 0.5;
    Rect::from_center_size(centre, size)
}

/// The point of `rect` nearest `p`.
fn nearest_on(rect: Rect, p: Pos2) -> Pos2 {
    Pos2::new(
        p.x.clamp(rect.left(), rect.right()),
        p.y.clamp(rect.top(), rect.bottom()),
    )
}

/// Lays out `text` as a label would be drawn at `pos` with `align`: its
/// galley and box.
pub fn measure(
    painter: &Painter,
    text: impl Into<String>,
    font: egui::FontId,
    color: Color32,
    pos: Pos2,
    align: egui::Align2,
) -> (std::sync::Arc<egui::Galley>, Rect) {
    let galley = painter.layout_no_wrap(text.into(), font, color);
    let rect = align.anchor_size(pos, galley.size());
    (galley, rect)
}

/// Draws a placed label: its leader line (in the label's colour, faint)
/// and its text.
pub fn draw(
    painter: &Painter,
    placed: Placed,
    galley: std::sync::Arc<egui::Galley>,
    color: Color32,
) {
    if let Some(leader) = placed.leader {
        painter.line_segment(leader, Stroke::new(1.0, color.gamma_multiply(0.7)));
    }
    painter.galley(placed.rect.min, galley, color);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view() -> Rect {
        Rect::from_min_size(Pos2::ZERO, vec2(400.0, 300.0))
    }

    #[test]
    fn a_free_label_stays_where_it_was_wanted() {
        let mut layout = Layout::new(view(), []);
        let wanted = Rect::from_min_size(Pos2::new(110.0, 90.0), vec2(30.0, 14.0));
        let placed = layout.place(Pos2::new(100.0, 100.0), wanted);
        assert_eq!(
            placed,
            Placed {
                rect: wanted,
                leader: None
            }
        );
    }

    #[test]
    fn labels_at_one_point_never_overlap_each_other_or_a_handle() {
        let point = Pos2::new(200.0, 150.0);
        let handle = Layout::dot(point, 7.0);
        let mut layout = Layout::new(view(), [handle]);
        let wanted = Rect::from_min_size(point + vec2(10.0, -24.0), vec2(44.0, 14.0));
        let placed: Vec<Placed> = (0..5).map(|_| layout.place(point, wanted)).collect();
        assert_eq!(placed[0].rect, wanted, "the first keeps its place");
        for (i, a) in placed.iter().enumerate() {
            assert!(!a.rect.intersects(handle), "label {i} covers the handle");
            for b in &placed[i + 1..] {
                assert!(!a.rect.intersects(b.rect), "{a:?} and {b:?} overlap");
            }
            assert!(view().contains_rect(a.rect));
        }
        assert!(
            placed[1..]
                .iter()
                .all(|p| p.leader.is_some_and(|[from, _]| from == point))
        );
    }

    /// A busy mesh's labels (sixty points in a small cluster): each placed
    /// only where it is free, so none overlaps another, a marked point or
    /// the view's edge; the ones that would are left out.
    #[test]
    fn labels_placed_only_where_free_never_overlap_and_the_rest_are_left_out() {
        let points: Vec<Pos2> = (0..60)
            .map(|i| {
                let (x, y) = ((i % 10) as f32, (i / 10) as f32);
                Pos2::new(150.0 + x * 9.0 + y * 3.0, 120.0 + y * 8.0 + x * 1.5)
            })
            .collect();
        let dots: Vec<Rect> = points.iter().map(|p| Layout::dot(*p, 1.5)).collect();
        let mut layout = Layout::new(view(), dots.clone());
        let mut placed = Vec::new();
        for p in &points {
            let wanted = Rect::from_min_size(*p + vec2(6.0, -20.0), vec2(12.0, 16.0));
            if let Some(label) = layout.place_if_free(*p, wanted) {
                assert!(label.leader.is_none(), "a thinned label stays by its point");
                placed.push(label.rect);
            }
        }
        assert!(
            placed.len() >= 5 && placed.len() < points.len(),
            "{} placed",
            placed.len()
        );
        for (i, a) in placed.iter().enumerate() {
            assert!(view().contains_rect(*a));
            assert!(
                dots.iter().all(|d| !a.intersects(*d)),
                "label {i} covers a point"
            );
            for b in &placed[i + 1..] {
                assert!(
                    !a.expand(GAP - 0.01).intersects(*b),
                    "{a:?} and {b:?} overlap"
                );
            }
        }
    }

    #[test]
    fn a_label_pushed_against_the_edge_moves_inside() {
        let mut layout = Layout::new(view(), []);
        let point = Pos2::new(395.0, 150.0);
        let wanted = Rect::from_min_size(point + vec2(6.0, -20.0), vec2(40.0, 14.0));
        let placed = layout.place(point, wanted);
        assert!(view().contains_rect(placed.rect), "{:?}", placed.rect);
    }
}
