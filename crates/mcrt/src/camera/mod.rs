//! Cameras: map a position on the film to a primary ray.

mod pinhole;

pub use pinhole::{FovAxis, Pinhole};
