//! One module per topic.

pub mod ray;
pub mod sphere;
pub mod subdivision;
pub mod viewer;
