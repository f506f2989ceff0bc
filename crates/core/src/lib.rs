//! Pure geometry for printready: the model, its file formats, the print profile and the report.
//!
//! This crate never depends on Bevy, so it builds and tests in seconds. The app turns its results
//! into entities; the CLI prints them.
//!
//! ```
//! use printready_core::{import, profile::PrintProfile, report::ModelFacts};
//!
//! let obj = "o cube\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
//! let loaded = import::load_bytes(obj.as_bytes(), "tetra.obj", &import::ImportOptions::default()).unwrap();
//! let facts = ModelFacts::new(&loaded.model, &PrintProfile::default());
//! assert_eq!(facts.cleanup.triangles_read, 4);
//! assert!(facts.closed);
//! ```

pub mod axes;
pub mod balance;
pub mod bvh;
pub mod connectedness;
pub mod contact;
pub mod corrections;
pub mod export;
pub mod import;
pub mod library;
pub mod model;
mod numbers;
pub mod parallel;
pub mod profile;
pub mod report;
pub mod sections;
pub mod solid;
pub mod strength;
pub mod suggestions;
pub mod thesis_weakness;
pub mod thickness;
pub mod topology;
pub mod union;
mod union_find;
mod weld;

pub use model::Model;
pub use profile::PrintProfile;
