//! One module per topic, and the one list that registers them.

pub mod ray;
pub mod sphere;
pub mod subdivision;
pub mod viewer;

use crate::notices::Notices;
use crate::state::AppState;
use crate::topic::Topic;

/// Every topic, restored from `state`, in the order of the topic list (and of
/// Ctrl+1 … Ctrl+9). Adding a topic means adding it here and its state to
/// [`AppState`]; the shell knows topics through this list only. A saved mesh
/// that no longer opens falls back to the default with a notice.
pub fn registry(state: AppState, notices: &mut Notices) -> Vec<Box<dyn Topic>> {
    let (viewer, problem) = viewer::MeshViewer::new(state.viewer);
    if let Some(problem) = problem {
        notices.error(format!(
            "The mesh from last time could not be reopened. {problem}"
        ));
    }
    let (subdivision, problem) = subdivision::SubdivisionTopic::new(state.subdivision);
    if let Some(problem) = problem {
        notices.error(format!(
            "The subdivision mesh from last time could not be reopened. {problem}"
        ));
    }
    vec![
        Box::new(viewer),
        Box::new(ray::RayTopic::new(&state.ray)),
        Box::new(sphere::SphereTopic::new(state.sphere)),
        Box::new(subdivision),
    ]
}
