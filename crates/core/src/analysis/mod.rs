//! The analyses, each a pure function of the model, its solid and the profile: connectedness,
//! balance, strength, and the thesis's weakness detector as a baseline.

pub mod balance;
pub mod connectedness;
pub mod strength;
pub mod thesis_weakness;
