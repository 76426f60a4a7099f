//! One module per topic.

pub mod viewer;
