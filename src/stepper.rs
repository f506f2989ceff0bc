//! The stepper plugin: the five steps a model goes through (import, connectedness, balance,
//! strength, export). The panel shows the current step's figures and corrections; the next step
//! opens only when the current one approves the model, and export needs every step approved unless
//! the teacher exports anyway.

use crate::balance::BalanceAnalysis;
use crate::connectedness::ConnectednessAnalysis;
use crate::model::{AppSystems, CurrentModel, LoadStatus, ModelOpened, ModelView, own_colours};
use crate::strength::StrengthAnalysis;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use std::collections::HashMap;
use std::path::PathBuf;

pub fn plugin(app: &mut App) {
    app.init_resource::<Step>()
        .init_resource::<StepColours>()
        .add_message::<GoTo>()
        .add_systems(Update, (start_over, go_to_step).chain().in_set(AppSystems::Change))
        .add_systems(Update, paint_model.in_set(AppSystems::Show));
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
/// for (sRGB); at a step without them the model shows its own colours.
#[derive(Resource, Default)]
pub struct StepColours(pub HashMap<Step, (u64, Vec<[f32; 3]>)>);

/// Paints the shown model in its step's colours, or its own; `shown` remembers what the view has,
/// so the mesh is only rewritten when that changes.
fn paint_model(
    current: Option<Res<CurrentModel>>,
    step: Res<Step>,
    colours: Res<StepColours>,
    views: Query<(Entity, &Mesh3d), With<ModelView>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut shown: Local<Option<(Entity, Step, u64, bool)>>,
) {
    let Some(current) = current else { return };
    let painted = colours.0.get(&step).filter(|(revision, _)| *revision == current.revision);
    for (view, mesh) in &views {
        let key = Some((view, *step, current.revision, painted.is_some()));
        if *shown == key {
            continue;
        }
        let per_triangle: Vec<[f32; 4]> = match painted {
            Some((_, colours)) => {
                colours.iter().map(|&[r, g, b]| Color::srgb(r, g, b).to_linear().to_f32_array()).collect()
            }
            None => own_colours(&current.model),
        };
        if let Some(mut mesh) = meshes.get_mut(&mesh.0) {
            let corners: Vec<[f32; 4]> = per_triangle.iter().flat_map(|c| [*c; 3]).collect();
            mesh.insert_attribute(Mesh::ATTRIBUTE_COLOR, corners);
            *shown = key;
        }
    }
}

/// Asks to go to a step: granted when every step before it approves the current model.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct GoTo(pub Step);

/// Whether each step approves the current model: `None` while it is still being analysed.
#[derive(SystemParam)]
pub struct Verdicts<'w> {
    current: Option<Res<'w, CurrentModel>>,
    status: Res<'w, LoadStatus>,
    connectedness: Res<'w, ConnectednessAnalysis>,
    balance: Res<'w, BalanceAnalysis>,
    strength: Res<'w, StrengthAnalysis>,
}

impl Verdicts<'_> {
    pub fn of(&self, step: Step) -> Option<bool> {
        let current = self.current.as_ref()?;
        let revision = current.revision;
        match step {
            Step::Import => Some(matches!(*self.status, LoadStatus::Loaded { .. })),
            Step::Connectedness => self.connectedness.current(revision).map(|c| c.approved),
            Step::Balance => self.balance.current(revision).map(|b| b.approved),
            Step::Strength => self.strength.current(revision).map(|s| s.approved),
            Step::Export => Some(true),
        }
    }

    /// Every step before `step` approves the model.
    pub fn open(&self, step: Step) -> bool {
        Step::ALL.iter().take_while(|s| **s < step).all(|s| self.of(*s) == Some(true))
    }
}

/// Another model starts at the import; the same file opened again (saved anew) keeps its step.
fn start_over(mut opened: MessageReader<ModelOpened>, mut step: ResMut<Step>, mut last: Local<Option<PathBuf>>) {
    for ModelOpened { path, .. } in opened.read() {
        if last.as_ref().is_some_and(|l| l != path) {
            *step = Step::Import;
        }
        *last = Some(path.clone());
    }
}

fn go_to_step(mut requests: MessageReader<GoTo>, mut step: ResMut<Step>, verdicts: Verdicts) {
    for GoTo(wanted) in requests.read() {
        // Going back is always allowed; going on only past approved steps.
        if *wanted <= *step || verdicts.open(*wanted) {
            *step = *wanted;
        }
    }
}
