//! Scene files and whole studies of lampyr, above the engine ([`lampyr`]).
//!
//! - [`scene_file`]: the TOML scene file (`docs/scene.md`): parsed, checked with errors that name
//!   the file, line and key, and built into a [`scene_file::SceneSetup`] of meshes, sources and
//!   receivers.
//! - [`sweep`]: design studies, many variants of a scene run locally (or, from Python, on a
//!   cluster), and the table of their results.
//! - [`study`]: the main job on a scene: the lamp's self-interception, intensity distribution and
//!   photometric distance, the illuminance on every receiver (with interreflection where the scene
//!   asks for it), and the report and files that carry them.
//!
//! The engine cannot import this crate, so scene files and studies stay above everything they
//! use (`docs/architecture.md`).

// A library does not print: the command line and the Python package present what it returns.
#![cfg_attr(not(test), deny(clippy::print_stdout, clippy::print_stderr, clippy::dbg_macro))]

pub mod scene_file;
pub mod study;
pub mod sweep;
