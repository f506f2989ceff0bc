//! The model and what it is made of: indexed triangles, the file's up axis, welding on import and
//! the edges' topology.

pub mod axes;
pub mod model;
pub mod topology;
pub(crate) mod weld;
