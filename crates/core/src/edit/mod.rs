//! Changing the model: the corrections with their undoable history, and the fixes suggested from
//! the analyses.

pub mod corrections;
pub mod suggestions;
