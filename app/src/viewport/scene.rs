//! What a topic hands the viewport: plain data, no GPU types.
//!
//! A [`Scene`] is rebuilt by the topic every frame. Meshes carry a `key` that
//! changes whenever their content changes, so the renderer uploads vertex data
//! only when needed; lines, points and labels are small and go up every frame.

use std::sync::Arc;

use egui::Color32;
use gfxlab_core::{Aabb, Mesh};
use glam::Vec3;

/// Everything the viewport draws in one frame.
#[derive(Clone, Default)]
pub struct Scene {
    pub meshes: Vec<SceneMesh>,
    pub lines: Vec<LineSet>,
    pub points: Vec<PointSet>,
    pub labels: Vec<Label>,
    /// Labels drawn only where they fit, after [`Scene::labels`]: where one
    /// would cover another label or a marked point it is left out (its
    /// point should say the same on hover), so a busy mesh's labels never
    /// overlap. [`ViewportResponse::labels_left_out`] counts them.
    ///
    /// [`ViewportResponse::labels_left_out`]: crate::viewport::ViewportResponse::labels_left_out
    pub optional_labels: Vec<Label>,
}

impl Scene {
    /// The box around everything in the scene that has a position, if anything does.
    pub fn bounds(&self) -> Option<Aabb> {
        let mut all: Vec<Vec3> = Vec::new();
        for mesh in &self.meshes {
            let b = mesh.mesh.bounding_box();
            all.push(b.min);
            all.push(b.max);
        }
        for set in &self.lines {
            if set.framing == Framing::Include {
                all.extend(set.segments.iter().flatten().copied());
            }
        }
        for set in &self.points {
            if set.framing == Framing::Include {
                all.extend(set.points.iter().copied());
            }
        }
        Aabb::from_points(&all)
    }

    /// A ball around everything that counts for framing: the box's centre and
    /// the farthest point from it (tighter than the box's half-diagonal).
    pub fn bounding_sphere(&self) -> Option<(Vec3, f32)> {
        let centre = self.bounds()?.center();
        let mut radius = 0.0f32;
        let mut reach = |p: &Vec3| radius = radius.max(p.distance(centre));
        for mesh in &self.meshes {
            mesh.mesh.positions().iter().for_each(&mut reach);
        }
        for set in &self.lines {
            if set.framing == Framing::Include {
                set.segments.iter().flatten().for_each(&mut reach);
            }
        }
        for set in &self.points {
            if set.framing == Framing::Include {
                set.points.iter().for_each(&mut reach);
            }
        }
        Some((centre, radius))
    }

    /// True when every coordinate the GPU would see is a finite number.
    pub fn is_finite(&self) -> bool {
        self.meshes
            .iter()
            .all(|m| m.mesh.positions().iter().all(|p| p.is_finite()))
            && self
                .lines
                .iter()
                .all(|l| l.segments.iter().flatten().all(|p| p.is_finite()))
            && self
                .points
                .iter()
                .all(|s| s.points.iter().all(|p| p.is_finite()))
            && self.labels.iter().all(|l| l.position.is_finite())
    }
}

/// How a mesh's surface is shaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Shading {
    /// One normal per face: facets are visible.
    Flat,
    /// Area-weighted vertex normals interpolated across faces.
    Smooth,
}

impl Shading {
    pub const ALL: [Shading; 2] = [Shading::Flat, Shading::Smooth];

    /// The id used on the command line (`--shading`).
    pub fn id(self) -> &'static str {
        match self {
            Shading::Flat => "flat",
            Shading::Smooth => "smooth",
        }
    }
}

/// How the surface itself is drawn (independently of the wireframe overlay).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// Opaque, depth-written.
    Opaque,
    /// Blended over what is behind it with this opacity (0..1); no depth write.
    Translucent(f32),
    /// Not drawn: only the wireframe overlay (if any) shows.
    Hidden,
}

/// Colours of a mesh's surface (sRGB colours as egui uses them).
#[derive(Clone, Debug, PartialEq)]
pub enum MeshColors {
    Uniform(Color32),
    /// One colour per vertex, same length as the mesh's positions.
    PerVertex(Vec<Color32>),
    /// One colour per face, same length as the mesh's faces.
    PerFace(Vec<Color32>),
}

/// The wireframe overlay: polygon edges (fan diagonals of quads and n-gons are
/// not drawn) at a constant width in pixels, computed in the fragment shader.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wireframe {
    pub color: Color32,
    pub width_px: f32,
}

/// What the surface's colour shows: ordinary lighting, or one of the views
/// used to judge how smooth a surface (a subdivision limit, a patch) is.
///
/// Every material works with [`Shading::Flat`] and [`Shading::Smooth`] (with
/// flat shading the normal is constant per face, so the smoothness views show
/// the facets), and the wireframe overlay is drawn on top of any of them.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Material {
    /// Diffuse and specular lighting of the mesh's colours.
    #[default]
    Lit,
    /// Reflection lines: the surface mirrors a fixed world-space environment
    /// of parallel line lights (long tubes along the world X axis, at
    /// infinity all around it), seen as near-white and near-black stripes:
    /// `stripes` bands across half a turn of the reflected view direction
    /// around X. A whole number of stripes closes up seamlessly; where the
    /// reflected direction points along ±X the stripes meet in a point.
    ///
    /// The stripes depend on the normal, and their spacing on how fast it
    /// turns, so they show continuity one order above lit shading: a kink
    /// in the stripes shows a tangent-plane (G1) break; a jump in stripe
    /// width where the stripes still meet shows a curvature (G2) break. On a
    /// curvature-continuous surface the stripes bend and widen gradually.
    Zebra { stripes: f32 },
    /// Colour by an estimate of the curvature magnitude, from blue (flat)
    /// through green and yellow to red at `scale × curvature = 1`, lightly
    /// shaded so the shape still reads.
    ///
    /// This is an estimate, not the principal curvatures: per pixel it is
    /// the screen-space rate of change of the interpolated unit normal over
    /// that of the position, `|fwidth(n)| / |fwidth(p)|` (in 1/world units),
    /// so it mixes the curvatures along the two screen directions and, on a
    /// polygon mesh, is piecewise constant-ish per triangle. It is exact for
    /// a sphere with smooth normals (1/radius); flat-shaded facets read 0.
    Curvature { scale: f32 },
    /// The world-space unit normal as a colour, `0.5·n + 0.5` per channel
    /// (shown as those values, like a normal map): +X red, +Y green, +Z blue.
    Normals,
}

/// A mesh to draw.
#[derive(Clone)]
pub struct SceneMesh {
    /// Changes whenever `mesh`, `shading` or `colors` change (not for
    /// `surface`, `wireframe` or `material`, which cost no upload).
    pub key: u64,
    pub mesh: Arc<Mesh>,
    pub shading: Shading,
    pub colors: MeshColors,
    pub surface: Surface,
    pub wireframe: Option<Wireframe>,
    pub material: Material,
}

/// Whether geometry hides behind surfaces or is drawn on top of everything.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Depth {
    Tested,
    OnTop,
}

/// Whether an element counts when the camera frames the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Framing {
    Include,
    Ignore,
}

/// Solid or dashed lines; lengths in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LineStyle {
    Solid,
    Dashed { dash_px: f32, gap_px: f32 },
}

/// Line segments of one colour, width and style.
#[derive(Clone, Debug)]
pub struct LineSet {
    pub segments: Vec<[Vec3; 2]>,
    pub color: Color32,
    pub width_px: f32,
    pub style: LineStyle,
    pub depth: Depth,
    pub framing: Framing,
}

impl LineSet {
    pub fn new(segments: Vec<[Vec3; 2]>, color: Color32, width_px: f32) -> Self {
        Self {
            segments,
            color,
            width_px,
            style: LineStyle::Solid,
            depth: Depth::Tested,
            framing: Framing::Ignore,
        }
    }

    #[must_use]
    pub fn dashed(mut self, dash_px: f32, gap_px: f32) -> Self {
        self.style = LineStyle::Dashed { dash_px, gap_px };
        self
    }

    #[must_use]
    pub fn on_top(mut self) -> Self {
        self.depth = Depth::OnTop;
        self
    }
}

/// Round points (handles, hits, vertices) of one colour and radius.
#[derive(Clone, Debug)]
pub struct PointSet {
    pub points: Vec<Vec3>,
    pub color: Color32,
    pub radius_px: f32,
    pub depth: Depth,
    pub framing: Framing,
}

impl PointSet {
    pub fn new(points: Vec<Vec3>, color: Color32, radius_px: f32) -> Self {
        Self {
            points,
            color,
            radius_px,
            depth: Depth::Tested,
            framing: Framing::Ignore,
        }
    }

    #[must_use]
    pub fn on_top(mut self) -> Self {
        self.depth = Depth::OnTop;
        self
    }
}

/// Text anchored at a point in 3D, drawn by egui over the image.
#[derive(Clone, Debug)]
pub struct Label {
    pub position: Vec3,
    pub text: String,
    pub color: Color32,
}

/// A fresh value for [`SceneMesh::key`]; call it whenever mesh content changes.
pub fn next_mesh_key() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}
