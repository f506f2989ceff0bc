//! Pure geometry for printready: the model, its file formats, the print profile and the report.
//!
//! Laid out by kind: `mesh` (the model, axes, welding, topology), `spatial` (BVH, contacts,
//! union-find), `volume` (the solid, sections, thickness, the union), `elasticity` (the
//! finite-element solve), `analysis` (connectedness, balance, strength and the thesis's baseline),
//! `edit` (corrections, suggestions) and `io`
//! (import, export, the class's model library). The analyses return figures; the words and
//! colours for them are the app's. This crate never depends on Bevy, so it builds and tests in
//! seconds.
//!
//! ```
//! use printready_core::io::import;
//! use printready_core::{profile::PrintProfile, report::ModelFacts};
//!
//! let obj = "o cube\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
//! let loaded = import::load_bytes(obj.as_bytes(), "tetra.obj", &import::ImportOptions::default()).unwrap();
//! let facts = ModelFacts::new(&loaded.model, &PrintProfile::default());
//! assert_eq!(facts.cleanup.triangles_read, 4);
//! assert!(facts.closed);
//! ```

pub mod analysis;
pub mod edit;
pub mod elasticity;
pub mod finite;
pub mod io;
pub mod mesh;
mod numbers;
pub mod parallel;
pub mod profile;
pub mod report;
pub mod spatial;
pub mod timing;
pub mod volume;

pub use mesh::model::Model;
pub use profile::PrintProfile;
