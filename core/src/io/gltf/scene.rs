//! The node tree of the scene that is shown, walked once.
//!
//! [`Scene::walk`] follows the tree from the scene's root nodes and checks
//! every node it reaches: that it exists, is not its own ancestor, lies at
//! most [`MAX_NODE_DEPTH`] levels deep, has a finite transform and refers to
//! a mesh that exists. On the way it adds up what the tree places
//! ([`Totals`]) from the accessors' declared counts, without reading any
//! data. A node shared by several parents is checked once and its subtree
//! kept once (reference-counted), so the walk is linear in the number of
//! nodes and child references however often the tree repeats itself.
//!
//! Only [`Scene::instances`] expands the checked tree into one entry per
//! placed mesh, and it refuses first a scene whose totals are beyond the
//! limits, with the figure it would need ([`Totals::check`]): a small file
//! whose nodes share children over and over is refused before any vertex
//! array is built. The expansion itself cannot fail.

use std::rc::Rc;

use ::gltf::json::{
    self, Root,
    mesh::{Mode, Semantic},
    validation::Checked,
};
use glam::{DQuat, Mat4, Quat, Vec3};

use crate::io::ImportReason;
use crate::mesh::MAX_ELEMENTS;

/// Deepest node hierarchy followed.
const MAX_NODE_DEPTH: usize = 256;
/// Most node visits while walking the scene (guards against node graphs
/// that share children over and over).
const MAX_NODE_VISITS: usize = 1_000_000;

/// The scene that is shown, checked: the trees below its root nodes and
/// what they add up to.
pub(super) struct Scene<'a> {
    roots: Vec<Rc<Subtree<'a>>>,
    totals: Totals,
}

/// One mesh placed by the scene.
pub(super) struct Instance<'a> {
    /// Its index in the file's meshes.
    pub(super) index: usize,
    pub(super) mesh: &'a json::Mesh,
    /// The transform from the mesh to the scene.
    pub(super) world: Mat4,
}

/// A checked node and everything below it.
struct Subtree<'a> {
    /// The node's own transform.
    local: Mat4,
    /// The mesh the node places, with its index.
    mesh: Option<(usize, &'a json::Mesh)>,
    children: Vec<Rc<Subtree<'a>>>,
    /// Levels below this node (0 when it has no children).
    height: usize,
    /// What the node and everything below it add up to.
    totals: Totals,
}

impl<'a> Scene<'a> {
    /// Walks the scene that is shown: the default scene, else the first
    /// scene; a file without scenes shows its root nodes (nodes that are
    /// nobody's child), and one without nodes every mesh once,
    /// untransformed. Refuses the first broken node it meets (see the
    /// module documentation).
    pub(super) fn walk(root: &'a Root) -> Result<Scene<'a>, ImportReason> {
        let meshes: Vec<(&json::Mesh, Totals)> = root
            .meshes
            .iter()
            .map(|mesh| (mesh, Totals::of_mesh(root, mesh)))
            .collect();
        let Some(roots) = scene_roots(root)? else {
            // Every mesh as a root of its own; no node is visited.
            let roots = meshes
                .into_iter()
                .enumerate()
                .map(|(index, (mesh, totals))| {
                    Rc::new(Subtree {
                        local: Mat4::IDENTITY,
                        mesh: Some((index, mesh)),
                        children: Vec::new(),
                        height: 0,
                        totals,
                    })
                })
                .collect();
            return Ok(Scene::new(roots));
        };
        let mut walk = Walk {
            meshes,
            nodes: root.nodes.iter().map(|n| (n, NodeState::Unseen)).collect(),
        };
        let roots = roots
            .into_iter()
            .map(|node| walk.node(node, 0))
            .collect::<Result<_, _>>()?;
        Ok(Scene::new(roots))
    }

    fn new(roots: Vec<Rc<Subtree<'a>>>) -> Scene<'a> {
        let totals = roots
            .iter()
            .fold(Totals::default(), |sum, tree| sum.add(tree.totals));
        Scene { roots, totals }
    }

    /// Every mesh the scene places, with its world transform, in the order
    /// of the walk (a node's mesh before its children's). Refuses a scene
    /// beyond the limits ([`Totals::check`]) before expanding anything.
    pub(super) fn instances(&self) -> Result<Vec<Instance<'a>>, ImportReason> {
        self.totals.check()?;
        let mut out = Vec::new();
        for tree in &self.roots {
            tree.place(Mat4::IDENTITY, &mut out);
        }
        Ok(out)
    }
}

impl<'a> Subtree<'a> {
    fn place(&self, parent: Mat4, out: &mut Vec<Instance<'a>>) {
        let world = parent * self.local;
        if let Some((index, mesh)) = self.mesh {
            out.push(Instance { index, mesh, world });
        }
        for child in &self.children {
            child.place(world, out);
        }
    }
}

/// The root nodes of the scene that is shown (see [`Scene::walk`]); `None`
/// for a file without scenes and nodes.
fn scene_roots(root: &Root) -> Result<Option<Vec<usize>>, ImportReason> {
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
        // A child that does not exist is reported when the walk meets it.
        if let Some(flag) = is_child.get_mut(child.value()) {
            *flag = true;
        }
    }
    let roots: Vec<usize> = is_child
        .iter()
        .enumerate()
        .filter_map(|(i, &child)| (!child).then_some(i))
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
struct Totals {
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

    /// One instance of `mesh`: its triangle primitives' vertex counts and
    /// at most three corners per triangle. A dangling accessor, a missing
    /// `POSITION` attribute or an unknown mode count nothing here; they are
    /// reported when the mesh is read.
    fn of_mesh(root: &Root, mesh: &json::Mesh) -> Totals {
        let count =
            |i: json::Index<json::Accessor>| root.accessors.get(i.value()).map_or(0, |a| a.count.0);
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
                Mode::TriangleStrip | Mode::TriangleFan => n.saturating_sub(2).saturating_mul(3),
                _ => continue, // Points and lines add nothing.
            };
            t.vertices = t.vertices.saturating_add(vertices);
            t.corners = t.corners.saturating_add(corners);
        }
        t
    }

    /// Refuses a scene that needs more than the limits, naming the figure:
    /// vertices, face corners, then node visits.
    fn check(&self) -> Result<(), ImportReason> {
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

enum NodeState<'a> {
    Unseen,
    /// On the path from the root being walked: meeting it again is a loop.
    Open,
    Done(Rc<Subtree<'a>>),
}

/// The walk of [`Scene::walk`]: every node with its state, and every mesh
/// with its [`Totals`].
struct Walk<'a> {
    meshes: Vec<(&'a json::Mesh, Totals)>,
    nodes: Vec<(&'a json::Node, NodeState<'a>)>,
}

impl<'a> Walk<'a> {
    /// The checked subtree of node `index`, reached `depth` levels below a
    /// root.
    fn node(&mut self, index: usize, depth: usize) -> Result<Rc<Subtree<'a>>, ImportReason> {
        let too_deep = || {
            ImportReason::Unsupported(format!(
                "a node hierarchy deeper than {MAX_NODE_DEPTH} levels"
            ))
        };
        if depth > MAX_NODE_DEPTH {
            return Err(too_deep());
        }
        let (node, state) = self.nodes.get_mut(index).ok_or_else(|| {
            ImportReason::Invalid(format!("node {index} is used but does not exist"))
        })?;
        let node: &'a json::Node = node;
        match state {
            // Checked below another parent; here its levels start deeper.
            NodeState::Done(tree) if depth + tree.height > MAX_NODE_DEPTH => {
                return Err(too_deep());
            }
            NodeState::Done(tree) => return Ok(Rc::clone(tree)),
            NodeState::Open => {
                return Err(ImportReason::Invalid(format!(
                    "node {index} is its own ancestor (the node hierarchy has a loop)"
                )));
            }
            NodeState::Unseen => *state = NodeState::Open,
        }
        let local = local_transform(index, node)?;
        let mut totals = Totals {
            visits: 1,
            ..Totals::default()
        };
        let mesh = match node.mesh {
            None => None,
            Some(mesh) => {
                let mesh_index = mesh.value();
                let &(mesh, mesh_totals) = self.meshes.get(mesh_index).ok_or_else(|| {
                    ImportReason::Invalid(format!(
                        "a node uses mesh {mesh_index}, which does not exist"
                    ))
                })?;
                totals = totals.add(mesh_totals);
                Some((mesh_index, mesh))
            }
        };
        let mut children = Vec::with_capacity(node.children.as_ref().map_or(0, Vec::len));
        let mut height = 0;
        for child in node.children.iter().flatten() {
            let tree = self.node(child.value(), depth + 1)?;
            height = height.max(tree.height + 1);
            totals = totals.add(tree.totals);
            children.push(tree);
        }
        let tree = Rc::new(Subtree {
            local,
            mesh,
            children,
            height,
            totals,
        });
        self.set_done(index, &tree);
        Ok(tree)
    }

    #[expect(
        clippy::expect_used,
        reason = "`node` looked the index up before walking the node's children"
    )]
    fn set_done(&mut self, index: usize, tree: &Rc<Subtree<'a>>) {
        let (_, state) = self
            .nodes
            .get_mut(index)
            .expect("the node was found before its children were walked");
        *state = NodeState::Done(Rc::clone(tree));
    }
}

/// The node's own transform: its `matrix`, or else its translation,
/// rotation and scale, each left out meaning the glTF default (no move, no
/// turn, scale 1). A rotation is a quaternion that should have length 1; it
/// is normalised (writers round it), and refused when it has length 0.
fn local_transform(index: usize, node: &json::Node) -> Result<Mat4, ImportReason> {
    let not_finite = || {
        ImportReason::Invalid(format!(
            "node {index} has a transform with numbers that are not finite"
        ))
    };
    let m = if let Some(m) = node.matrix {
        Mat4::from_cols_array(&m)
    } else {
        let t = Vec3::from(node.translation.unwrap_or([0.0; 3]));
        let s = Vec3::from(node.scale.unwrap_or([1.0; 3]));
        let q = match &node.rotation {
            None => Quat::IDENTITY,
            Some(r) => {
                // In f64 the length of any finite f32 quaternion is finite,
                // however large or small its parts.
                let q = DQuat::from_array(r.0.map(f64::from));
                let length = q.length();
                if !length.is_finite() {
                    return Err(not_finite());
                }
                if length == 0.0 {
                    return Err(ImportReason::Invalid(format!(
                        "node {index} has the rotation (0, 0, 0, 0), which is no rotation (a \
                         rotation is a quaternion of length 1)"
                    )));
                }
                (q / length).as_quat()
            }
        };
        Mat4::from_scale_rotation_translation(s, q, t)
    };
    if m.is_finite() {
        Ok(m)
    } else {
        Err(not_finite())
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

    /// The default test file with these nodes and scene roots.
    fn with_nodes(nodes: &[String], roots: &[usize]) -> String {
        let roots: Vec<String> = roots.iter().map(usize::to_string).collect();
        Foreign::default()
            .json()
            .replace(
                r#""nodes": [{"mesh": 0}]"#,
                &format!(r#""nodes": [{}]"#, nodes.join(", ")),
            )
            .replace(
                r#""nodes": [0]"#,
                &format!(r#""nodes": [{}]"#, roots.join(", ")),
            )
    }

    /// `len` nodes numbered from `first`, each the parent of the next; the
    /// last one is the parent of `last_child`, or places mesh 0.
    fn chain(first: usize, len: usize, last_child: Option<usize>) -> Vec<String> {
        (first..first + len)
            .map(|i| match (i + 1 < first + len, last_child) {
                (true, _) => format!(r#"{{"children": [{}]}}"#, i + 1),
                (false, Some(child)) => format!(r#"{{"children": [{child}]}}"#),
                (false, None) => r#"{"mesh": 0}"#.to_owned(),
            })
            .collect()
    }

    #[test]
    fn the_walk_measures_what_it_places() {
        // The default file: one node with the mesh of 5 vertices and 9
        // corners; a shared tree of 8 instances; a file without nodes.
        let no_nodes = Foreign::default()
            .json()
            .replace(r#""scene": 0,"#, "")
            .replace(r#""scenes": [{"nodes": [0]}],"#, "")
            .replace(r#""nodes": [{"mesh": 0}],"#, "");
        assert!(!no_nodes.contains("nodes"), "{no_nodes}");
        for (json, instances, visits) in [
            (Foreign::default().json(), 1, 1),
            (shared_tree(3), 8, 1 + 2 + 4 + 8),
            (no_nodes, 1, 0),
        ] {
            let root: Root = serde_json::from_str(&json).unwrap();
            let scene = Scene::walk(&root).unwrap();
            assert_eq!(
                scene.totals,
                Totals {
                    visits,
                    instances,
                    vertices: 5 * instances,
                    corners: 9 * instances,
                }
            );
            let placed = scene.instances().unwrap();
            assert_eq!(placed.len() as u64, instances);
            assert!(
                placed
                    .iter()
                    .all(|i| i.index == 0 && i.world == Mat4::IDENTITY)
            );
        }
    }

    #[test]
    fn instances_follow_the_walk_with_their_world_transforms() {
        // Root 0 moves up by 1 and places the mesh; its children 1 and 2
        // move by 2 and 3 along X, and 2 is also root 3's child.
        let nodes = [
            r#"{"mesh": 0, "translation": [0, 1, 0], "children": [1, 2]}"#,
            r#"{"mesh": 0, "translation": [2, 0, 0]}"#,
            r#"{"mesh": 0, "translation": [3, 0, 0]}"#,
            r#"{"children": [2], "translation": [0, 0, 5]}"#,
        ]
        .map(str::to_owned);
        let root: Root = serde_json::from_str(&with_nodes(&nodes, &[0, 3])).unwrap();
        let moves: Vec<Vec3> = Scene::walk(&root)
            .unwrap()
            .instances()
            .unwrap()
            .iter()
            .map(|i| i.world.transform_point3(Vec3::ZERO))
            .collect();
        assert_eq!(
            moves,
            [
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(2.0, 1.0, 0.0),
                Vec3::new(3.0, 1.0, 0.0),
                Vec3::new(3.0, 0.0, 5.0),
            ]
        );
    }

    #[test]
    fn depth_is_limited_on_every_path() {
        let too_deep = ImportReason::Unsupported(format!(
            "a node hierarchy deeper than {MAX_NODE_DEPTH} levels"
        ));
        let load = |nodes: &[String], roots: &[usize]| {
            load_mesh_bytes("deep.gltf", with_nodes(nodes, roots).as_bytes(), None)
        };
        // Levels 0 to 256 are followed, level 257 is not.
        let m = load(&chain(0, MAX_NODE_DEPTH + 1, None), &[0]).unwrap();
        assert_eq!(m.face_count(), 3);
        assert_eq!(
            reason(load(&chain(0, MAX_NODE_DEPTH + 2, None), &[0])),
            too_deep
        );
        // A chain of 200 nodes (0 to 199) is reached once from root 0 and
        // once through a second chain of `m` nodes: the shared chain's
        // levels count again below the second chain, whichever root comes
        // first.
        for (m, fits) in [(57, true), (58, false)] {
            let mut nodes = chain(0, 200, None);
            nodes.extend(chain(200, m, Some(0)));
            for roots in [[0, 200], [200, 0]] {
                let result = load(&nodes, &roots);
                if fits {
                    assert_eq!(result.unwrap().face_count(), 6, "{m} {roots:?}");
                } else {
                    assert_eq!(reason(result), too_deep, "{m} {roots:?}");
                }
            }
        }
    }

    #[test]
    fn rotations_are_normalised_and_broken_ones_refused() {
        let load = |node: &'static str| {
            Foreign {
                node,
                ..Foreign::default()
            }
            .load()
        };
        // Half a turn about Z, written with length 2: vertex 1 (1, 0, 0)
        // goes to (−1, 0, 0).
        let m = load(r#"{"mesh": 0, "rotation": [0, 0, 2, 0]}"#).unwrap();
        assert_vec_close(m.positions()[1], Vec3::NEG_X, 1e-6);
        // A quarter turn about X whose parts are finite but whose length is
        // not (in f32): vertex 3 (0, 1, 0) goes to (0, 0, 1), it is not
        // left where it was.
        let m = load(r#"{"mesh": 0, "rotation": [3e38, 0, 0, 3e38]}"#).unwrap();
        assert_vec_close(m.positions()[3], Vec3::Z, 1e-6);
        let e = load(r#"{"mesh": 0, "rotation": [0, 0, 0, 0]}"#).unwrap_err();
        assert_eq!(
            e.to_string(),
            "cannot open foreign.gltf: the glTF content is inconsistent: node 0 has the rotation \
             (0, 0, 0, 0), which is no rotation (a rotation is a quaternion of length 1)"
        );
        // Numbers beyond f32 do not even parse, so no transform read from
        // a file has a part that is not finite.
        for node in [
            r#"{"mesh": 0, "rotation": [1e39, 0, 0, 1]}"#,
            r#"{"mesh": 0, "translation": [0, 1e39, 0]}"#,
        ] {
            assert!(
                matches!(reason(load(node)), ImportReason::BadJson(m) if m.contains("out of range")),
                "{node}"
            );
        }
    }
}
