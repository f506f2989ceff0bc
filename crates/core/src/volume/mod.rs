//! The model as a volume at print scale: the solid, sections through it, wall thickness and the
//! union of all shells as one closed surface.

pub mod coverage;
mod density;
pub mod runs;
pub mod sections;
pub mod solid;
pub mod thickness;
pub mod union;
