//! The node tree of the scene that is shown.

use ::gltf::json::{
    self, Root,
    mesh::{Mode, Semantic},
    validation::Checked,
};
use glam::{Mat4, Quat, Vec3};

use crate::io::ImportReason;
use crate::mesh::MAX_ELEMENTS;

/// Deepest node hierarchy followed.
const MAX_NODE_DEPTH: usize = 256;
/// Most node visits while walking the scene (guards against node graphs
/// that share children over and over).
const MAX_NODE_VISITS: usize = 1_000_000;

/// The root nodes of the scene that is shown: the default scene's, else the
/// first scene's; a file without scenes uses its root nodes (nodes that are
/// nobody's child), and one without nodes `None`: every mesh, untransformed.
pub(super) fn scene_roots(root: &Root) -> Result<Option<Vec<usize>>, ImportReason> {
    let scene = match root.scene {
        Some(s) => Some(root.scenes.get(s.value()).ok_or_else(|| {
            ImportReason::Invalid(format!("the default scene {} does not exist", s.value()))
        })?),
        None => root.scenes.first(),
    };
    if let Some(scene) = scene {
        return Ok(Some(scene.nodes.iter().map(json::Index::value).collect()));
    }
    if root.nodes.is_empty() {
        return Ok(None);
    }
    let mut is_child = vec![false; root.nodes.len()];
    for child in root
        .nodes
        .iter()
        .filter_map(|n| n.children.as_ref())
        .flatten()
    {
        if let Some(flag) = is_child.get_mut(child.value()) {
            *flag = true;
        }
    }
    let roots: Vec<usize> = (0..root.nodes.len())
        .filter(|&i| !is_child.get(i).copied().unwrap_or(true))
        .collect();
    if roots.is_empty() {
        return Err(ImportReason::Invalid(
            "every node is the child of another node, so the node hierarchy has a loop".into(),
        ));
    }
    Ok(Some(roots))
}

/// What the node tree below a node (or a whole scene) adds up to, counted
/// with saturating arithmetic from the accessors' declared counts, without
/// reading any data.
#[derive(Clone, Copy, Default, Debug, PartialEq)]
pub(super) struct Totals {
    /// Nodes visited while walking the tree (a shared child once per parent).
    visits: u64,
    /// Meshes placed.
    instances: u64,
    /// Vertices those instances add (upper bound).
    vertices: u64,
    /// Face corners those instances add (upper bound: 3 per triangle).
    corners: u64,
}

impl Totals {
    fn add(self, other: Totals) -> Totals {
        Totals {
            visits: self.visits.saturating_add(other.visits),
            instances: self.instances.saturating_add(other.instances),
            vertices: self.vertices.saturating_add(other.vertices),
            corners: self.corners.saturating_add(other.corners),
        }
    }

    /// One instance of each mesh: its triangle primitives' vertex counts and
    /// at most three corners per triangle. Dangling references count 0 here
    /// and are reported when the mesh is read.
    fn of_meshes(root: &Root) -> Vec<Totals> {
        let count =
            |i: json::Index<json::Accessor>| root.accessors.get(i.value()).map_or(0, |a| a.count.0);
        root.meshes
            .iter()
            .map(|mesh| {
                let mut t = Totals {
                    instances: 1,
                    ..Totals::default()
                };
                for primitive in &mesh.primitives {
                    let Checked::Valid(mode) = primitive.mode else {
                        continue;
                    };
                    let vertices = primitive
                        .attributes
                        .get(&Checked::Valid(Semantic::Positions))
                        .map_or(0, |&i| count(i));
                    let n = primitive.indices.map_or(vertices, count);
                    let corners = match mode {
                        Mode::Triangles => n,
                        Mode::TriangleStrip | Mode::TriangleFan => {
                            n.saturating_sub(2).saturating_mul(3)
                        }
                        _ => continue, // Points and lines add nothing.
                    };
                    t.vertices = t.vertices.saturating_add(vertices);
                    t.corners = t.corners.saturating_add(corners);
                }
                t
            })
            .collect()
    }

    /// The totals of the scene with root nodes `roots` (`None`: every mesh
    /// once). Refuses node loops and hierarchies deeper than
    /// [`MAX_NODE_DEPTH`]. Each node's totals are computed once and reused
    /// for every parent that shares it, so this is linear in the number of
    /// nodes and child references however often the tree repeats itself.
    pub(super) fn of_scene(root: &Root, roots: Option<&[usize]>) -> Result<Totals, ImportReason> {
        let meshes = Totals::of_meshes(root);
        let Some(roots) = roots else {
            return Ok(meshes.into_iter().fold(Totals::default(), Totals::add));
        };
        let mut count = NodeCount {
            root,
            meshes: &meshes,
            memo: vec![NodeState::Unseen; root.nodes.len()],
        };
        let mut total = Totals::default();
        for &node in roots {
            total = total.add(count.node(node, 0)?);
        }
        Ok(total)
    }

    /// Refuses a scene that needs more than the limits, naming the figure:
    /// vertices, face corners, then node visits.
    pub(super) fn check(&self) -> Result<(), ImportReason> {
        let instances = self.instances;
        for (what, count) in [("vertices", self.vertices), ("face corners", self.corners)] {
            if count > MAX_ELEMENTS as u64 {
                return Err(ImportReason::TooLarge {
                    what: format!(
                        "the number of {what} of the {} mesh instances its nodes place",
                        crate::units::count(instances)
                    ),
                    count,
                    limit: MAX_ELEMENTS as u64,
                });
            }
        }
        if self.visits > MAX_NODE_VISITS as u64 {
            return Err(ImportReason::TooLarge {
                what: "the number of node visits in the scene".into(),
                count: self.visits,
                limit: MAX_NODE_VISITS as u64,
            });
        }
        Ok(())
    }
}

#[derive(Clone, Copy)]
enum NodeState {
    Unseen,
    /// On the path from the root being counted: meeting it again is a loop.
    Open,
    Done(Totals),
}

/// Memoised [`Totals`] of each node's subtree.
struct NodeCount<'a> {
    root: &'a Root,
    meshes: &'a [Totals],
    memo: Vec<NodeState>,
}

impl NodeCount<'_> {
    fn node(&mut self, index: usize, depth: usize) -> Result<Totals, ImportReason> {
        if depth > MAX_NODE_DEPTH {
            return Err(ImportReason::Unsupported(format!(
                "a node hierarchy deeper than {MAX_NODE_DEPTH} levels"
            )));
        }
        let missing = || ImportReason::Invalid(format!("node {index} is used but does not exist"));
        let node = self.root.nodes.get(index).ok_or_else(missing)?;
        let slot = self.memo.get_mut(index).ok_or_else(missing)?;
        match *slot {
            NodeState::Done(totals) => return Ok(totals),
            NodeState::Open => {
                return Err(ImportReason::Invalid(format!(
                    "node {index} is its own ancestor (the node hierarchy has a loop)"
                )));
            }
            NodeState::Unseen => *slot = NodeState::Open,
        }
        let mut totals = Totals {
            visits: 1,
            ..Totals::default()
        };
        if let Some(mesh) = node.mesh {
            // A dangling mesh reference is reported when the mesh is read.
            let mesh = self.meshes.get(mesh.value()).copied().unwrap_or(Totals {
                instances: 1,
                ..Totals::default()
            });
            totals = totals.add(mesh);
        }
        for child in node.children.iter().flatten() {
            totals = totals.add(self.node(child.value(), depth + 1)?);
        }
        if let Some(slot) = self.memo.get_mut(index) {
            *slot = NodeState::Done(totals);
        }
        Ok(totals)
    }
}

/// Every mesh placed in the scene with root nodes `roots` (see
/// [`scene_roots`]), with its node's world transform. Call it only after
/// [`Totals::check`]: the list has one entry per instance.
pub(super) fn mesh_instances(
    root: &Root,
    roots: Option<&[usize]>,
) -> Result<Vec<(usize, Mat4)>, ImportReason> {
    let Some(roots) = roots else {
        return Ok((0..root.meshes.len())
            .map(|m| (m, Mat4::IDENTITY))
            .collect());
    };
    let mut walk = Walk {
        root,
        on_path: vec![false; root.nodes.len()],
        visits: 0,
        out: Vec::new(),
    };
    for &node in roots {
        walk.visit(node, Mat4::IDENTITY, 0)?;
    }
    Ok(walk.out)
}

struct Walk<'a> {
    root: &'a Root,
    on_path: Vec<bool>,
    visits: usize,
    out: Vec<(usize, Mat4)>,
}

impl Walk<'_> {
    fn visit(&mut self, index: usize, parent: Mat4, depth: usize) -> Result<(), ImportReason> {
        if depth > MAX_NODE_DEPTH {
            return Err(ImportReason::Unsupported(format!(
                "a node hierarchy deeper than {MAX_NODE_DEPTH} levels"
            )));
        }
        self.visits += 1;
        if self.visits > MAX_NODE_VISITS {
            return Err(ImportReason::TooLarge {
                what: "the number of node visits in the scene".into(),
                count: self.visits as u64,
                limit: MAX_NODE_VISITS as u64,
            });
        }
        let node = self.root.nodes.get(index).ok_or_else(|| {
            ImportReason::Invalid(format!("node {index} is used but does not exist"))
        })?;
        match self.on_path.get_mut(index) {
            Some(flag) if !*flag => *flag = true,
            _ => {
                return Err(ImportReason::Invalid(format!(
                    "node {index} is its own ancestor (the node hierarchy has a loop)"
                )));
            }
        }
        let world = parent * local_transform(index, node)?;
        if let Some(mesh) = node.mesh {
            self.out.push((mesh.value(), world));
        }
        for child in node.children.iter().flatten() {
            self.visit(child.value(), world, depth + 1)?;
        }
        if let Some(flag) = self.on_path.get_mut(index) {
            *flag = false;
        }
        Ok(())
    }
}

fn local_transform(index: usize, node: &json::Node) -> Result<Mat4, ImportReason> {
    let m = if let Some(m) = node.matrix {
        Mat4::from_cols_array(&m)
    } else {
        let t = Vec3::from(node.translation.unwrap_or([0.0; 3]));
        let s = Vec3::from(node.scale.unwrap_or([1.0; 3]));
        let q = Quat::from_array(node.rotation.as_ref().map_or([0.0, 0.0, 0.0, 1.0], |r| r.0));
        let q = if q.is_finite() && q.length_squared() > 0.0 {
            q.normalize()
        } else {
            Quat::IDENTITY
        };
        Mat4::from_scale_rotation_translation(s, q, t)
    };
    if m.is_finite() {
        Ok(m)
    } else {
        Err(ImportReason::Invalid(format!(
            "node {index} has a transform with numbers that are not finite"
        )))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::super::tests::{Foreign, reason};
    use super::*;
    use crate::io::load_mesh_bytes;
    use crate::mesh::MAX_ELEMENTS;
    use crate::mesh::tests::assert_vec_close;

    #[test]
    fn node_transform_is_applied_and_mirror_keeps_front() {
        let moved = Foreign {
            node: r#"{"mesh": 0, "translation": [10, 0, 0], "scale": [2, 2, 2]}"#,
            ..Foreign::default()
        }
        .load()
        .unwrap();
        assert_eq!(moved.positions()[1], Vec3::new(12.0, 0.0, 0.0));
        let mirrored = Foreign {
            node: r#"{"mesh": 0, "scale": [1, 1, -1], "rotation": [1, 0, 0, 0]}"#,
            ..Foreign::default()
        }
        .load()
        .unwrap();
        // Mirroring Z then rotating 180° about X maps (x, y, z) to (x, −y, z),
        // a reflection that keeps the +Z normal; the triangles' winding is
        // reversed on import so their normals agree.
        let expected = Vec3::Z;
        assert_vec_close(mirrored.positions()[2], Vec3::new(1.0, -1.0, 0.0), 1e-6);
        assert_vec_close(mirrored.face_normals()[0], expected, 1e-6);
    }

    #[test]
    fn nested_nodes_and_instances() {
        let json = Foreign::default().json().replace(
            r#""nodes": [{"mesh": 0}]"#,
            r#""nodes": [{"children": [1, 2], "translation": [0, 5, 0]}, {"mesh": 0}, {"mesh": 0, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 3,0,0,1]}]"#,
        );
        let m = load_mesh_bytes("two.gltf", json.as_bytes(), None).unwrap();
        assert_eq!((m.vertex_count(), m.face_count()), (10, 6));
        assert_eq!(m.positions()[0], Vec3::new(0.0, 5.0, 0.0));
        assert_eq!(m.positions()[5], Vec3::new(3.0, 5.0, 0.0));
        let looped = Foreign::default().json().replace(
            r#""nodes": [{"mesh": 0}]"#,
            r#""nodes": [{"mesh": 0, "children": [1]}, {"children": [0]}]"#,
        );
        assert!(matches!(
            reason(load_mesh_bytes("loop.gltf", looped.as_bytes(), None)),
            ImportReason::Invalid(msg) if msg.contains("loop")
        ));
    }

    /// A file whose nodes form a binary tree `depth` levels deep, every
    /// node using its child twice, with the default test mesh at the leaf:
    /// `2^depth` instances of 5 vertices and 9 corners.
    fn shared_tree(depth: usize) -> String {
        let mut nodes: Vec<String> = (1..=depth)
            .map(|i| format!(r#"{{"children": [{i}, {i}]}}"#))
            .collect();
        nodes.push(r#"{"mesh": 0}"#.into());
        Foreign::default().json().replace(
            r#""nodes": [{"mesh": 0}]"#,
            &format!(r#""nodes": [{}]"#, nodes.join(", ")),
        )
    }

    #[test]
    fn shared_children_are_counted_before_anything_is_built() {
        // Small enough: every instance is really there.
        let m = load_mesh_bytes("tree.gltf", shared_tree(3).as_bytes(), None).unwrap();
        assert_eq!((m.vertex_count(), m.face_count()), (8 * 5, 8 * 3));
        // 2^24 instances need 83,886,080 vertices: refused with that figure
        // from the accessors' counts, before any vertex is read.
        let e = load_mesh_bytes("tree.gltf", shared_tree(24).as_bytes(), None).unwrap_err();
        assert_eq!(
            e.reason,
            ImportReason::TooLarge {
                what: "the number of vertices of the 16777216 mesh instances its nodes place"
                    .into(),
                count: 5 << 24,
                limit: MAX_ELEMENTS as u64,
            }
        );
        assert!(
            e.to_string()
                .contains("is 83886080, more than the limit of 50000000"),
            "{e}"
        );
        // Deep enough that even the counts saturate: still a clean refusal.
        let e = load_mesh_bytes("tree.gltf", shared_tree(200).as_bytes(), None).unwrap_err();
        assert!(
            matches!(&e.reason, ImportReason::TooLarge { count, .. } if *count == u64::MAX),
            "{e}"
        );
        // The saturated figures read as floors, never as u64::MAX.
        assert!(
            e.to_string().ends_with(
                "the number of vertices of the more than 1.8 \u{d7} 10^19 mesh instances its \
                 nodes place is more than 1.8 \u{d7} 10^19, more than the limit of 50000000"
            ),
            "{e}"
        );
    }

    #[test]
    fn node_visits_are_limited_before_walking() {
        // Nodes without meshes: nothing to build, but 2^21 visits to walk.
        let mut nodes: Vec<String> = (1..=20)
            .map(|i| format!(r#"{{"children": [{i}, {i}]}}"#))
            .collect();
        nodes.push("{}".into());
        nodes.push(r#"{"mesh": 0}"#.into());
        let json = Foreign::default()
            .json()
            .replace(
                r#""nodes": [{"mesh": 0}]"#,
                &format!(r#""nodes": [{}]"#, nodes.join(", ")),
            )
            .replace(r#""nodes": [0]"#, r#""nodes": [0, 21]"#);
        let e = reason(load_mesh_bytes("visits.gltf", json.as_bytes(), None));
        assert_eq!(
            e,
            ImportReason::TooLarge {
                what: "the number of node visits in the scene".into(),
                count: (1 << 21) - 1 + 1,
                limit: MAX_NODE_VISITS as u64,
            }
        );
    }
}
