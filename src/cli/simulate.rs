//! `printready simulate MODEL...`: each model dropped on a floor in the same physics as the app's
//! balance test, and whether it falls over, over which edge and where it comes to rest.

use super::{ERROR, ModelOptions, OK, REJECTED, display};
use crate::steps::balance::simulation::{DroppedModel, Start, simulate};
use clap::Args;
use printready_core::PrintProfile;
use printready_core::io::import::load_path;
use printready_core::volume::solid::Solid;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The longest simulation asked for: a fall is over in a few seconds, and each second is 60 steps.
const MOST_SECONDS: f32 = 60.0;

#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[arg(required = true, value_name = "MODEL")]
    pub models: Vec<PathBuf>,
    /// Simulated seconds, at most 60.
    #[arg(long, default_value_t = 3.0, value_name = "S")]
    pub seconds: f32,
    /// Tilt each model over its tipping edge by a little less than its tipping angle first.
    #[arg(long)]
    pub nudge: bool,
    /// One JSON document for the whole run instead of a line per model.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub options: ModelOptions,
}

/// One model's simulation, as `simulate --json` writes it.
#[derive(Serialize, Debug)]
#[serde(untagged)]
enum Simulated {
    Done {
        file: String,
        fell: bool,
        final_tilt_deg: f32,
        /// The floor hull's edge it fell over; null when it stands.
        tip_edge_mm: Option<[[f64; 3]; 2]>,
        /// When it came to rest; null when it still moves at the end.
        rest_seconds: Option<f32>,
        /// The balance analysis's stability margin, for comparison: negative when it says it falls.
        margin_mm: f64,
    },
    Failed {
        file: String,
        error: String,
    },
}

fn simulate_one(path: &Path, args: &SimulateArgs, profile: &PrintProfile) -> Simulated {
    let file = display(path);
    let failed = |error: String| Simulated::Failed { file: file.clone(), error };
    let model = match load_path(path, &args.options.import()) {
        Ok(loaded) => loaded.model,
        Err(e) => return failed(format!("cannot be read: {e}")),
    };
    let balance = printready_core::analysis::balance::analyse(&model, &Solid::build(&model, profile), profile);
    let start = if args.nudge { Start::Nudged } else { Start::Upright };
    let outcome = DroppedModel::new(&model, &balance, profile).map(|drop| simulate(drop, start, args.seconds));
    match outcome {
        Some(o) => Simulated::Done {
            file: file.clone(),
            fell: o.fell,
            final_tilt_deg: o.final_tilt_deg,
            tip_edge_mm: o.tip_edge_mm,
            rest_seconds: o.rest_seconds,
            margin_mm: balance.margin_mm,
        },
        None => failed("has nothing to stand on: no solid to simulate".to_owned()),
    }
}

pub(super) fn run(args: &SimulateArgs) -> Result<u8, String> {
    let profile = args.options.profile()?;
    if !(args.seconds > 0.0 && args.seconds <= MOST_SECONDS) {
        return Err(format!("--seconds must be more than 0 and at most {MOST_SECONDS}, not {}", args.seconds));
    }
    let simulated: Vec<Simulated> = args.models.iter().map(|path| simulate_one(path, args, &profile)).collect();
    if args.json {
        let json = serde_json::json!({ "models": simulated });
        println!("{}", serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?);
    } else {
        for model in &simulated {
            println!("{}", simulated_line(model, args.seconds));
        }
    }
    let status = |m: &Simulated| match m {
        Simulated::Failed { .. } => ERROR,
        Simulated::Done { fell: true, .. } => REJECTED,
        Simulated::Done { .. } => OK,
    };
    Ok(simulated.iter().map(status).max().unwrap_or(OK))
}

/// One line for a person: did it fall, over which edge, and where it came to rest.
fn simulated_line(model: &Simulated, seconds: f32) -> String {
    match model {
        Simulated::Failed { file, error } => format!("{file}: {error}"),
        Simulated::Done { file, fell, final_tilt_deg, tip_edge_mm, rest_seconds, .. } => {
            let rest = rest_seconds
                .map_or_else(|| format!("still moving after {seconds} s"), |s| format!("at rest after {s:.2} s"));
            match (fell, tip_edge_mm) {
                (true, Some([a, b])) => format!(
                    "{file}: falls over the edge from ({:.1}, {:.1}, {:.1}) to ({:.1}, {:.1}, {:.1}) mm and lies tilted {final_tilt_deg:.1} degrees, {rest}",
                    a[0], a[1], a[2], b[0], b[1], b[2]
                ),
                _ => format!("{file}: stands, tilted {final_tilt_deg:.1} degrees, {rest}"),
            }
        }
    }
}
