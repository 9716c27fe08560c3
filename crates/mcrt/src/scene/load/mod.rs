//! Reading scene files and meshes.
//!
//! - [`toml`](self::toml): the TOML scene format into a [`super::desc::SceneDesc`];
//! - [`xml`]: Mitsuba 3's XML scene format into the same description;
//! - [`obj`]: Wavefront OBJ meshes, counted and parsed in parallel pieces of whole lines;
//! - [`ply`]: Stanford PLY meshes, ASCII and binary, plain or gzip-compressed;
//! - [`serialized`]: Mitsuba's compressed binary meshes;
//! - [`budget`]: the memory a mesh of known counts takes, checked before it is allocated.

pub mod budget;
pub mod obj;
pub mod ply;
pub mod serialized;
pub mod toml;
pub mod xml;

pub use self::toml::Source;

use crate::error::Error;
use crate::scene::desc::SceneDesc;

impl Source {
    /// The scene description in the text: Mitsuba XML when the file is called `*.xml` or
    /// its text starts with `<`, TOML otherwise.
    pub fn parse_with(&self, xml: &xml::XmlOptions) -> Result<SceneDesc, Error> {
        if xml::is_xml(&self.name, &self.text) {
            return xml::parse(&self.text, &self.name, &self.dir, xml);
        }
        if let Some((name, _)) = xml.defines.first() {
            return Err(Error::Invalid(format!("-D {name}=…: {}: only Mitsuba XML scenes take parameters (`$name`)", self.name)));
        }
        self.parse()
    }
}
