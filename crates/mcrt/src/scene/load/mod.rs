//! Reading scene files and meshes.
//!
//! - [`toml`](self::toml): the TOML scene format into a [`super::desc::SceneDesc`];
//! - [`obj`]: Wavefront OBJ meshes (through `tobj`);
//! - [`ply`]: Stanford PLY meshes, ASCII and binary, plain or gzip-compressed;
//! - [`serialized`]: Mitsuba's compressed binary meshes;
//! - [`budget`]: the memory a mesh of known counts takes, checked before it is allocated.

pub mod budget;
pub mod obj;
pub mod ply;
pub mod serialized;
pub mod toml;

pub use self::toml::Source;
