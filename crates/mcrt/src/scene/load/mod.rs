//! Reading scene files and meshes.
//!
//! - [`toml`](self::toml): the TOML scene format into a [`super::desc::SceneDesc`];
//! - [`obj`]: Wavefront OBJ meshes (through `tobj`).

pub mod obj;
pub mod toml;

pub use self::toml::Source;
