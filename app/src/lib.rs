//! gfxlab: the eframe app and its headless commands. Maths lives in
//! `gfxlab_core`; this crate owns presentation only.

pub mod app;
pub mod cli;
pub mod files;
pub mod headless;
pub mod history;
pub mod notices;
pub mod topic;
pub mod topics;
pub mod viewport;
pub mod widgets;
pub mod worker;

pub use app::{AppState, GfxApp, ThemeChoice};
