//! gfxlab: the eframe app and its headless commands. Maths lives in
//! `gfxlab_core`; this crate owns presentation only.

pub mod app;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
#[cfg(not(target_arch = "wasm32"))]
pub mod figure_export;
#[cfg(not(target_arch = "wasm32"))]
pub mod file_picker;
pub mod files;
#[cfg(not(target_arch = "wasm32"))]
pub mod headless;
pub mod history;
pub mod labels;
pub mod layout;
pub mod meshes;
pub mod notices;
pub mod practice;
pub mod self_check;
pub mod state;
pub mod svg;
pub mod theme;
pub mod topic;
pub mod topics;
pub mod viewport;
pub mod walkthrough;
#[cfg(target_arch = "wasm32")]
pub mod web;
pub mod widgets;
pub mod worker;

pub use app::{GfxApp, Tab};
pub use state::AppState;
pub use theme::ThemeChoice;
