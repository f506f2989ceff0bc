//! The five steps a model goes through (import, connectedness, balance, strength, export), the one
//! the child is at, and the colours each step's analysis gives the model's triangles.

use crate::palette::Srgb;
use bevy::prelude::*;
use std::collections::HashMap;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Step>().init_resource::<StepColours>();
}

/// The step the app is at.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Step {
    #[default]
    Import,
    Connectedness,
    Balance,
    Strength,
    Export,
}

impl Step {
    pub const ALL: [Step; 5] = [Step::Import, Step::Connectedness, Step::Balance, Step::Strength, Step::Export];
    /// The steps that check the model, each with its analysis.
    pub const CHECKS: [Step; 3] = [Step::Connectedness, Step::Balance, Step::Strength];

    pub fn next(self) -> Option<Step> {
        Step::ALL.get(self as usize + 1).copied()
    }

    /// Its name's key in the language files.
    pub fn text_key(self) -> &'static str {
        match self {
            Step::Import => "step_import",
            Step::Connectedness => "step_connectedness",
            Step::Balance => "step_balance",
            Step::Strength => "step_strength",
            Step::Export => "step_export",
        }
    }

    /// The name `--step` takes.
    pub fn key(self) -> &'static str {
        match self {
            Step::Import => "import",
            Step::Connectedness => "connectedness",
            Step::Balance => "balance",
            Step::Strength => "strength",
            Step::Export => "export",
        }
    }
}

impl std::str::FromStr for Step {
    type Err = String;

    fn from_str(s: &str) -> Result<Step, String> {
        Step::ALL.into_iter().find(|step| step.key() == s).ok_or_else(|| {
            let keys: Vec<&str> = Step::ALL.iter().map(|step| step.key()).collect();
            format!("no step '{s}': one of {}", keys.join(", "))
        })
    }
}

/// The colours an analysis gives the model's triangles at its step, with the revision they are
/// for; at a step without them the model shows its own colours.
#[derive(Resource, Default)]
pub struct StepColours(pub HashMap<Step, (u64, Vec<Srgb>)>);
