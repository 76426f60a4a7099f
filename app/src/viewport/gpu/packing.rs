//! Packing a scene for the GPU: each mesh's vertices (one per triangle
//! corner, or shared with an index buffer above
//! [`super::EXPANDED_UP_TO`]), its uniforms, the cache key of its buffers,
//! and the line and point instances, in the layouts of [`super`]'s
//! pipelines.

use egui::Color32;
use gfxlab_core::Mesh;
use glam::Vec3;

use super::{
    EXPANDED_UP_TO, LineInstance, MeshParams, MeshVertex, PointInstance, SharedVertex, linear_rgba,
};
use crate::viewport::scene::{
    Depth, LineStyle, Material, MeshColors, Scene, SceneMesh, Shading, Surface,
};

/// The uniforms of `scene_mesh`, drawn from shared vertices when `shared`,
/// its wireframe `scale` pixels a point wide.
pub(super) fn mesh_params(scene_mesh: &SceneMesh, shared: bool, scale: f32) -> MeshParams {
    let (opacity, visible) = match scene_mesh.surface {
        Surface::Opaque => (1.0, 1.0),
        Surface::Translucent(alpha) => (alpha.clamp(0.0, 1.0), 1.0),
        Surface::Hidden => (0.0, 0.0),
    };
    let (wire_color, width) = match scene_mesh.wireframe {
        Some(wire) => (
            linear_rgba(wire.color),
            (wire.width_px * scale).clamp(0.0, 32.0),
        ),
        None => ([0.0; 4], 0.0),
    };
    let base_color = match &scene_mesh.colors {
        MeshColors::Uniform(c) => linear_rgba(*c),
        // The shared path has one colour: per-vertex and per-face colours
        // fall back to grey there (the topics say so beside the view).
        MeshColors::PerVertex(_) | MeshColors::PerFace(_) => linear_rgba(Color32::GRAY),
    };
    MeshParams {
        // No barycentrics on the shared path, so no wireframe either.
        wire_color: if shared { [0.0; 4] } else { wire_color },
        params: [width, opacity, visible, 0.0],
        material: material_params(scene_mesh.material),
        base_color,
    }
}

/// A large mesh as the shared path draws it: each vertex once, with its
/// smooth normal, and three indices a triangle.
pub(super) struct SharedMesh {
    pub(super) vertices: Vec<SharedVertex>,
    pub(super) indices: Vec<u32>,
}

impl SharedMesh {
    /// Whether `mesh` is drawn from shared vertices (above [`EXPANDED_UP_TO`]).
    fn applies(mesh: &Mesh) -> bool {
        triangle_count(mesh) > EXPANDED_UP_TO
    }

    /// The shared form of `mesh`, when it is that large.
    pub(super) fn of(mesh: &Mesh) -> Option<SharedMesh> {
        if !Self::applies(mesh) {
            return None;
        }
        let normals = mesh.vertex_normals();
        let vertices = mesh
            .positions()
            .iter()
            .zip(normals.iter().chain(std::iter::repeat(&Vec3::ZERO)))
            .map(|(p, n)| SharedVertex {
                position: p.to_array(),
                normal: n.to_array(),
            })
            .collect();
        let indices = mesh
            .fan_triangles()
            .iter()
            .flat_map(|t| t.corners)
            .collect();
        Some(SharedMesh { vertices, indices })
    }

    /// Bytes on the GPU.
    fn bytes(&self) -> usize {
        self.vertices.len() * size_of::<SharedVertex>() + self.indices.len() * size_of::<u32>()
    }
}

/// Triangles of `mesh`'s fan triangulation (an n-gon makes n − 2).
pub(super) fn triangle_count(mesh: &Mesh) -> usize {
    mesh.face_sizes()
        .map(|n| (n as usize).saturating_sub(2))
        .sum()
}

/// GPU bytes a mesh takes in the viewport, and on which path (for the
/// benchmarks and the topics' notes): `(bytes, shared)`.
pub fn gpu_bytes(mesh: &Mesh) -> (usize, bool) {
    match SharedMesh::of(mesh) {
        Some(shared) => (shared.bytes(), true),
        None => (triangle_count(mesh) * 3 * size_of::<MeshVertex>(), false),
    }
}

/// Most zebra stripes across half a turn (more only alias).
pub(super) const MAX_STRIPES: f32 = 256.0;

/// The material as the shader reads it: `[kind, parameter, 0, 0]`, kind 0
/// lit, 1 zebra, 2 curvature, 3 normals. Parameters are kept finite and in
/// range (stripes 1..=256, curvature scale ≥ 0) so a bad value cannot turn
/// the image into NaN.
pub(super) fn material_params(material: Material) -> [f32; 4] {
    let finite_or = |x: f32, fallback: f32| if x.is_finite() { x } else { fallback };
    match material {
        Material::Lit => [0.0; 4],
        Material::Zebra { stripes } => [
            1.0,
            finite_or(stripes, 8.0).clamp(1.0, MAX_STRIPES),
            0.0,
            0.0,
        ],
        Material::Curvature { scale } => [2.0, finite_or(scale, 1.0).clamp(0.0, 1e6), 0.0, 0.0],
        Material::Normals => [3.0, 0.0, 0.0, 0.0],
    }
}

/// What a cached vertex buffer was made from: the scene mesh's key, its
/// shading and, for a uniform colour, the colour itself — a topic keeps its
/// key when only the theme changes the surface's colour (Ctrl+T), and the
/// colour is baked into the vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) struct MeshKey {
    key: u64,
    shading: Shading,
    uniform: Option<[u8; 4]>,
}

impl MeshKey {
    pub(super) fn of(mesh: &SceneMesh) -> MeshKey {
        MeshKey {
            key: mesh.key,
            shading: mesh.shading,
            uniform: match &mesh.colors {
                MeshColors::Uniform(c) => Some(c.to_array()),
                MeshColors::PerVertex(_) | MeshColors::PerFace(_) => None,
            },
        }
    }
}

/// One vertex per triangle corner, so flat normals, per-face colours and the
/// barycentric wireframe all work without extra buffers.
pub(super) fn mesh_vertices(mesh: &Mesh, shading: Shading, colors: &MeshColors) -> Vec<MeshVertex> {
    let triangles = mesh.fan_triangles();
    let face_normals = mesh.face_normals();
    let vertex_normals = match shading {
        Shading::Smooth => mesh.vertex_normals(),
        Shading::Flat => Vec::new(),
    };
    let positions = mesh.positions();
    let fallback = linear_rgba(Color32::GRAY);
    let uniform = match colors {
        MeshColors::Uniform(c) => linear_rgba(*c),
        _ => fallback,
    };
    let mut out = Vec::with_capacity(triangles.len() * 3);
    for triangle in &triangles {
        let face = triangle.face as usize;
        let face_normal = face_normals.get(face).copied().unwrap_or(Vec3::ZERO);
        // Triangle edge k runs from corner k to corner k+1; the barycentric
        // coordinate that vanishes on it is that of corner k+2.
        let mut hide = [0.0f32; 3];
        for (k, h) in [(0usize, 2usize), (1, 0), (2, 1)] {
            if triangle.edge_mask & (1 << k) == 0 {
                hide[h] = 1.0;
            }
        }
        for (corner_index, &vertex) in triangle.corners.iter().enumerate() {
            let v = vertex as usize;
            let position = positions.get(v).copied().unwrap_or(Vec3::ZERO);
            let normal = match shading {
                Shading::Flat => face_normal,
                Shading::Smooth => vertex_normals.get(v).copied().unwrap_or(face_normal),
            };
            let color = match colors {
                MeshColors::Uniform(_) => uniform,
                MeshColors::PerVertex(list) => list.get(v).map_or(fallback, |c| linear_rgba(*c)),
                MeshColors::PerFace(list) => list.get(face).map_or(fallback, |c| linear_rgba(*c)),
            };
            let mut bary = [0.0f32; 3];
            bary[corner_index] = 1.0;
            out.push(MeshVertex {
                position: position.to_array(),
                normal: normal.to_array(),
                color,
                bary,
                hide,
            });
        }
    }
    out
}

pub(super) fn line_instances(
    scene: &Scene,
    scale: f32,
) -> (Vec<(Depth, std::ops::Range<u32>)>, Vec<u8>) {
    let mut instances: Vec<LineInstance> = Vec::new();
    let mut draws = Vec::new();
    for set in &scene.lines {
        let start = instances.len() as u32;
        let color = linear_rgba(set.color);
        let (dash, gap) = match set.style {
            LineStyle::Solid => (0.0, 0.0),
            LineStyle::Dashed { dash_px, gap_px } => {
                ((dash_px * scale).max(0.0), (gap_px * scale).max(0.0))
            }
        };
        for [a, b] in &set.segments {
            if !(a.is_finite() && b.is_finite()) {
                continue;
            }
            instances.push(LineInstance {
                p0: a.to_array(),
                p1: b.to_array(),
                color,
                params: [(set.width_px * scale).clamp(0.5, 64.0), dash, gap, 0.0],
            });
        }
        draws.push((set.depth, start..instances.len() as u32));
    }
    (draws, bytemuck::cast_slice(&instances).to_vec())
}

pub(super) fn point_instances(
    scene: &Scene,
    scale: f32,
) -> (Vec<(Depth, std::ops::Range<u32>)>, Vec<u8>) {
    let mut instances: Vec<PointInstance> = Vec::new();
    let mut draws = Vec::new();
    for set in &scene.points {
        let start = instances.len() as u32;
        let color = linear_rgba(set.color);
        for p in &set.points {
            if !p.is_finite() {
                continue;
            }
            instances.push(PointInstance {
                position: p.to_array(),
                color,
                params: [(set.radius_px * scale).clamp(1.0, 64.0), 0.0, 0.0, 0.0],
            });
        }
        draws.push((set.depth, start..instances.len() as u32));
    }
    (draws, bytemuck::cast_slice(&instances).to_vec())
}
