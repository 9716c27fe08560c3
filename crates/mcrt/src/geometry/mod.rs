//! Geometric primitives and the ray–primitive tests.
//!
//! - [`triangle`]: the watertight ray–triangle test (Woop, Benthin & Wald 2013);
//! - [`sphere`]: analytic spheres;
//! - [`planar`]: rectangles and disks (a parallelogram or ellipse in a plane, from `to_world`);
//! - [`mesh`]: triangle meshes (vertices, indices, optional normals and UVs, named attributes
//!   beside them) and the built-in cube;
//! - [`normals`]: vertex normals for meshes without them, angle-weighted as Mitsuba's;
//! - [`prim`]: the [`Prim`] enum over all kinds, which the BVH is built on;
//! - [`interaction`]: what a hit tells the integrator (point, normals, shape).

pub mod cylinder;
pub mod interaction;
pub mod mesh;
pub mod normals;
pub mod planar;
pub mod prim;
pub mod sphere;
pub mod triangle;

pub use cylinder::Cylinder;
pub use interaction::SurfaceInteraction;
pub use mesh::{Mesh, MeshAttribute, MeshAttributes, MeshShading};
pub use planar::{Planar, PlanarKind};
pub use prim::{Prim, PrimHit, Primitive, RayPre};
pub use sphere::Sphere;
pub use triangle::Triangle;
