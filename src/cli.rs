//! The command line: `check`, `export`, `fix` and `simulate` run the same core and physics as the
//! app, so a teacher can check a whole class's folder at once.

use crate::balance_sim::{DroppedModel, Start, simulate};
use crate::doctor::Readiness;
use crate::lang::Language;
use crate::stepper::Step;
use crate::xr::{Display, XrChoice, choose, probe_runtime};
use clap::{Args, Parser, Subcommand};
use printready_core::Model;
use printready_core::PrintProfile;
use printready_core::axes::UpAxis;
use printready_core::export::{ExportFormat, Exported, export as export_shells, export_solid};
use printready_core::import::{ImportOptions, load_path};
use printready_core::library::blocks_save_folders;
use printready_core::report::{CheckReport, ModelReport};
use printready_core::solid::Solid;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Exit status: approved or done.
const OK: u8 = 0;
/// Exit status: a model was rejected.
const REJECTED: u8 = 1;
/// Exit status: an input could not be read, or another error.
const ERROR: u8 = 2;

#[derive(Parser, Debug)]
#[command(
    name = "printready",
    version,
    about = "Turn a Google Blocks model into a 3D print that comes out in one piece, stands up and survives a drop."
)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// A model to open in the app (the bundled sample when left out).
    pub model: Option<PathBuf>,
    /// Render the model, save one frame to this PNG file and exit.
    #[arg(long, value_name = "FILE.png")]
    pub screenshot: Option<PathBuf>,
    /// The step to open at: import, connectedness, balance, strength or export.
    #[arg(long, value_name = "STEP")]
    pub step: Option<Step>,
    /// Open at the balance step and let the model go as soon as it is weighed (for a screenshot,
    /// or a demonstration on an open day).
    #[arg(long, conflicts_with = "step")]
    pub simulate: bool,
    /// With --screenshot: the model alone in a small window, without the panels.
    #[arg(long, requires = "screenshot")]
    pub picture: bool,
    /// The folder of the class's models (Blocks' save folder, or the profile's `models_dir`, otherwise).
    #[arg(long, value_name = "DIR")]
    pub models: Option<PathBuf>,
    /// Print profile (TOML); the defaults are PLA on a 0.4 mm nozzle.
    #[arg(long, value_name = "FILE")]
    pub profile: Option<PathBuf>,
    /// The app's language (the system's by default, English where it is neither).
    #[arg(long, value_enum)]
    pub lang: Option<Language>,
    /// Keep to the flat screen even when a headset is there.
    #[arg(long, conflicts_with = "xr")]
    pub flat: bool,
    /// Run in the headset: no OpenXR runtime is an error (exit 2).
    #[arg(long)]
    pub xr: bool,
}

/// Opens the app as the command line asks: in the headset or on the flat screen, said once.
pub fn open_app(cli: Cli) -> ExitCode {
    let choice = match (cli.flat, cli.xr) {
        (true, _) => XrChoice::Flat,
        (_, true) => XrChoice::Required,
        _ => XrChoice::Auto,
    };
    let display = match choose(choice, probe_runtime) {
        Ok(display) => display,
        Err(message) => return exit_status(Err(message)),
    };
    if let Err(why) = crate::window_display() {
        return exit_status(Err(why));
    }
    eprintln!("{display}");
    let profile = match load_profile(cli.profile.as_deref()) {
        Ok(profile) => profile,
        Err(e) => return exit_status(Err(e)),
    };
    let model_folders = class_folders(cli.models, &profile);
    crate::run_app(crate::AppPlugin {
        model: cli.model.unwrap_or_else(crate::sample_model_path),
        screenshot: cli.screenshot,
        step: if cli.simulate { Step::Balance } else { cli.step.unwrap_or_default() },
        simulate: cli.simulate,
        picture: cli.picture,
        profile,
        model_folders,
        language: cli.lang.unwrap_or_else(Language::of_system),
        headset: matches!(display, Display::Headset { .. }),
    })
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Check models for printing and print what is wrong (exit 0 all approved, 1 rejected, 2 unreadable).
    Check(CheckArgs),
    /// Export a model for the slicer, scaled to its print size.
    Export(ExportArgs),
    /// Correct a model with the suggested fixes and export it (exit 0 approved, 1 still rejected).
    Fix(FixArgs),
    /// Drop models on a floor in the physics simulation and say which fall over (exit 0 all
    /// stand, 1 one falls, 2 unreadable).
    Simulate(SimulateArgs),
    /// Check this computer before a class: headset, graphics, Blocks' save folder, profile,
    /// language (exit 0 a headset session can run, 1 only the flat screen, 2 nothing can).
    Doctor(DoctorArgs),
    /// Check a class's folders and write one page for the teacher to open and print (exit 0 all
    /// ready, 1 some need attention, 2 a file could not be read).
    Report(ReportArgs),
}

/// Options every command that reads a model shares.
#[derive(Args, Debug, Clone)]
pub struct ModelOptions {
    /// Print profile (TOML); the defaults are PLA on a 0.4 mm nozzle.
    #[arg(long, value_name = "FILE")]
    pub profile: Option<PathBuf>,
    /// The file's up axis; OBJ files are read as Y up, STL, PLY and 3MF as Z up.
    #[arg(long, value_name = "y|z")]
    pub up: Option<UpAxis>,
    /// Longest side of the print in millimetres (the profile's target size otherwise).
    #[arg(long, value_name = "N")]
    pub size_mm: Option<f64>,
}

#[derive(Args, Debug)]
pub struct CheckArgs {
    #[arg(required = true, value_name = "MODEL")]
    pub models: Vec<PathBuf>,
    /// One JSON document for the whole run instead of the summaries.
    #[arg(long)]
    pub json: bool,
    /// List the suggested fixes for what is rejected.
    #[arg(long)]
    pub suggest: bool,
    #[command(flatten)]
    pub options: ModelOptions,
}

#[derive(Args, Debug)]
pub struct ExportArgs {
    #[arg(value_name = "MODEL")]
    pub model: PathBuf,
    /// Output file: .stl, .3mf or .obj (with its .mtl beside it).
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// ASCII STL instead of binary.
    #[arg(long)]
    pub ascii: bool,
    /// Export even when the checks reject the model.
    #[arg(long)]
    pub force: bool,
    /// Write the union of all shells as one closed surface, so the slicer has nothing to repair.
    #[arg(long)]
    pub solid: bool,
    #[command(flatten)]
    pub options: ModelOptions,
}

#[derive(Args, Debug)]
pub struct FixArgs {
    #[arg(value_name = "MODEL")]
    pub model: PathBuf,
    /// Apply suggestions until the model is approved or nothing more helps.
    #[arg(long, required = true)]
    pub auto: bool,
    /// Output file: .stl, .3mf or .obj.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// ASCII STL instead of binary.
    #[arg(long)]
    pub ascii: bool,
    /// Write the shells as modelled, overlapping, instead of their union as one closed surface.
    #[arg(long)]
    pub shells: bool,
    #[command(flatten)]
    pub options: ModelOptions,
}

#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[arg(required = true, value_name = "MODEL")]
    pub models: Vec<PathBuf>,
    /// Simulated seconds.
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

#[derive(Args, Debug)]
pub struct DoctorArgs {
    /// One JSON document instead of the plain words.
    #[arg(long)]
    pub json: bool,
    /// Also run a real headset session of this many frames and say what it reached.
    #[arg(long, value_name = "N")]
    pub xr_frames: Option<u64>,
    /// The folder of the class's models (Blocks' save folder otherwise).
    #[arg(long, value_name = "DIR")]
    pub models: Option<PathBuf>,
    /// Print profile (TOML); the defaults are PLA on a 0.4 mm nozzle.
    #[arg(long, value_name = "FILE")]
    pub profile: Option<PathBuf>,
    /// The app's language (the system's by default).
    #[arg(long, value_enum)]
    pub lang: Option<Language>,
}

#[derive(Args, Debug)]
pub struct ReportArgs {
    /// The class's folders (their `.printready` autosave folders are left out).
    #[arg(required = true, value_name = "FOLDER")]
    pub folders: Vec<PathBuf>,
    /// The page to write.
    #[arg(short, long, value_name = "report.html")]
    pub output: PathBuf,
    /// Ask PrusaSlicer for the print time of at most this many models (all by default).
    #[arg(long, value_name = "N")]
    pub estimates: Option<usize>,
    /// Print profile (TOML); the defaults are PLA on a 0.4 mm nozzle.
    #[arg(long, value_name = "FILE")]
    pub profile: Option<PathBuf>,
    /// The page's language (the system's by default).
    #[arg(long, value_enum)]
    pub lang: Option<Language>,
}

/// Corrections `fix --auto` makes at most: each joins a piece or raises the model once.
const MAX_FIXES: usize = 16;

impl ModelOptions {
    /// The profile in force, with `--size-mm` applied.
    fn profile(&self) -> Result<PrintProfile, String> {
        let mut profile = load_profile(self.profile.as_deref())?;
        if let Some(size) = self.size_mm {
            profile.target_size_mm = size;
            profile.validate().map_err(|e| format!("--size-mm: {e}"))?;
        }
        Ok(profile)
    }

    fn import(&self) -> ImportOptions {
        ImportOptions { up: self.up }
    }
}

/// The profile in that file, or the defaults (PLA on a 0.4 mm nozzle).
fn load_profile(file: Option<&Path>) -> Result<PrintProfile, String> {
    file.map_or_else(|| Ok(PrintProfile::default()), |path| PrintProfile::load(path).map_err(|e| e.to_string()))
}

fn display(path: &Path) -> String {
    path.display().to_string()
}

pub fn check(args: &CheckArgs) -> ExitCode {
    let profile = match args.options.profile() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("printready: {e}");
            return ExitCode::from(ERROR);
        }
    };
    let reports: Vec<ModelReport> = args
        .models
        .iter()
        .map(|path| {
            let loaded = load_path(path, &args.options.import());
            let mut report = ModelReport::new(&display(path), &loaded, &profile);
            if let (true, Ok(loaded)) = (args.suggest, &loaded) {
                report.add_suggestions(loaded, &profile);
            }
            report
        })
        .collect();
    let status = reports
        .iter()
        .map(|r| match (&r.error, r.approved) {
            (Some(_), _) => ERROR,
            (None, false) => REJECTED,
            (None, true) => OK,
        })
        .max()
        .unwrap_or(OK);
    if args.json {
        let report = CheckReport { models: reports };
        match serde_json::to_string_pretty(&report) {
            Ok(json) => println!("{json}"),
            Err(e) => {
                eprintln!("printready: cannot write the report: {e}");
                return ExitCode::from(ERROR);
            }
        }
    } else {
        for report in &reports {
            print!("{}", report.summary(&profile));
        }
    }
    ExitCode::from(status)
}

pub fn fix(args: &FixArgs) -> ExitCode {
    exit_status(run_fix(args))
}

/// A command's status, or its error said on standard error with status 2.
fn exit_status(result: Result<u8, String>) -> ExitCode {
    match result {
        Ok(status) => ExitCode::from(status),
        Err(message) => {
            eprintln!("printready: {message}");
            ExitCode::from(ERROR)
        }
    }
}

fn run_fix(args: &FixArgs) -> Result<u8, String> {
    let profile = args.options.profile()?;
    let format = ExportFormat::for_path(&args.output, args.ascii).map_err(|e| e.to_string())?;
    let file = display(&args.model);
    let loaded = load_path(&args.model, &args.options.import()).map_err(|e| format!("{file}: cannot be read: {e}"))?;
    let fixed = printready_core::suggestions::auto_fix(&loaded.model, &profile, MAX_FIXES);
    for (k, reason) in fixed.done.iter().enumerate() {
        println!("{}. {reason}", k + 1);
    }
    if fixed.done.is_empty() {
        println!("nothing to correct");
    }
    let done = write(&fixed.model, &args.output, format, &profile, !args.shells)?;
    let verdict = if fixed.approved { "approved" } else { "still rejected: nothing more helps" };
    println!("{file}: {verdict}; wrote {} ({} triangles)", display(&done.files[0]), done.triangles);
    Ok(if fixed.approved { OK } else { REJECTED })
}

/// Exports `model` at the profile's size, as one solid or as its shells, saying what was repaired.
fn write(
    model: &Model,
    path: &Path,
    format: ExportFormat,
    profile: &PrintProfile,
    solid: bool,
) -> Result<Exported, String> {
    let done = if solid {
        export_solid(model, path, format, profile)
    } else {
        export_shells(model, path, format, profile.target_size_mm)
    }
    .map_err(|e| e.to_string())?;
    for sentence in done.repairs.sentences() {
        println!("{sentence}");
    }
    Ok(done)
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
    let balance = printready_core::balance::analyse(&model, &Solid::build(&model, profile), profile);
    let start = if args.nudge { Start::Nudged } else { Start::Upright };
    let outcome = DroppedModel::new(&model, &balance, profile).and_then(|drop| simulate(drop, start, args.seconds));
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

pub fn simulate_models(args: &SimulateArgs) -> ExitCode {
    exit_status(run_simulate(args))
}

fn run_simulate(args: &SimulateArgs) -> Result<u8, String> {
    let profile = args.options.profile()?;
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        return Err(format!("--seconds must be a positive number, not {}", args.seconds));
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

pub fn doctor(args: &DoctorArgs) -> ExitCode {
    exit_status(run_doctor(args))
}

fn run_doctor(args: &DoctorArgs) -> Result<u8, String> {
    let profile = load_profile(args.profile.as_deref())?;
    let folders = class_folders(args.models.clone(), &profile);
    let language = args.lang.unwrap_or_else(Language::of_system);
    let checkup = crate::doctor::examine(&profile, args.profile.clone(), folders, language, args.xr_frames);
    if args.json {
        let json = serde_json::json!({ "doctor": checkup });
        println!("{}", serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?);
    } else {
        for line in checkup.lines() {
            println!("{line}");
        }
    }
    Ok(match checkup.ready {
        Readiness::Headset => OK,
        Readiness::FlatScreen => REJECTED,
        Readiness::Nowhere => ERROR,
    })
}

/// The class's folders: the one given, the profile's `models_dir`, or Blocks' save folders.
fn class_folders(given: Option<PathBuf>, profile: &PrintProfile) -> Vec<PathBuf> {
    match given.or_else(|| profile.models_dir.clone()) {
        Some(dir) => vec![dir],
        None => blocks_save_folders(),
    }
}

pub fn report(args: &ReportArgs) -> ExitCode {
    exit_status(run_report(args))
}

fn run_report(args: &ReportArgs) -> Result<u8, String> {
    let profile = load_profile(args.profile.as_deref())?;
    let language = args.lang.unwrap_or_else(Language::of_system);
    let written = crate::class_report::write_report(
        &args.folders,
        &args.output,
        &profile,
        args.profile.as_deref(),
        language,
        args.estimates,
    )?;
    println!(
        "wrote {}: {} need attention, {} could not be read, {} ready to print",
        display(&args.output),
        written.rejected,
        written.unreadable,
        written.ready
    );
    Ok(if written.unreadable > 0 {
        ERROR
    } else if written.rejected > 0 {
        REJECTED
    } else {
        OK
    })
}

pub fn export(args: &ExportArgs) -> ExitCode {
    exit_status(run_export(args))
}

fn run_export(args: &ExportArgs) -> Result<u8, String> {
    let profile = args.options.profile()?;
    let format = ExportFormat::for_path(&args.output, args.ascii).map_err(|e| e.to_string())?;
    let file = display(&args.model);
    let loaded = load_path(&args.model, &args.options.import());
    let report = ModelReport::new(&file, &loaded, &profile);
    let loaded = loaded.map_err(|e| format!("{file}: cannot be read: {e}"))?;
    if !report.approved && !args.force {
        print!("{}", report.summary(&profile));
        eprintln!("printready: not exported because the checks reject the model; --force exports it anyway");
        return Ok(REJECTED);
    }
    let done = write(&loaded.model, &args.output, format, &profile, args.solid)?;
    let names: Vec<String> = done.files.iter().map(|p| display(p)).collect();
    println!(
        "wrote {}: {} triangles, {:.1} x {:.1} x {:.1} mm",
        names.join(" and "),
        done.triangles,
        done.size_mm.x,
        done.size_mm.y,
        done.size_mm.z
    );
    Ok(OK)
}
