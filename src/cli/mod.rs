//! The command line: with no command it opens the app; `check`, `export`, `fix`, `simulate`,
//! `doctor`, `report` and `frames` run the same core and physics as the app, one file each, so a teacher
//! can check a whole class's folder at once. What several commands take is declared once here.

mod app;
mod check;
mod doctor;
mod export;
mod fix;
pub mod frames;
pub mod report;
mod simulate;
mod window_check;

use crate::steps::step::Step;
use crate::text::lang::Language;
use clap::{Args, Parser, Subcommand};
use printready_core::PrintProfile;
use printready_core::io::import::ImportOptions;
use printready_core::io::library::blocks_save_folders;
use printready_core::mesh::axes::UpAxis;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

pub use app::{Display, XrChoice, choose, window_display};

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
    /// The class report's pictures in one launch, as --picture takes one: each line of LIST a
    /// step, the picture's PNG file and a model, tab-separated.
    #[arg(long, value_name = "LIST", conflicts_with_all = ["model", "screenshot", "step", "simulate", "simulator", "xr", "record", "replay"])]
    pub pictures: Option<PathBuf>,
    #[command(flatten)]
    pub session: SessionArgs,
    /// Keep to the flat screen even when a headset is there.
    #[arg(long, conflicts_with = "xr")]
    pub flat: bool,
    /// Run in the headset: no OpenXR runtime is an error (exit 2).
    #[arg(long)]
    pub xr: bool,
    /// Playtest the headset's scene on the desktop: a simulated head and two hands driven by the
    /// keyboard and the mouse (the keys are shown in the window).
    #[arg(long, conflicts_with_all = ["xr", "picture"])]
    pub simulator: bool,
    /// With --simulator: start with the world inspector open (F1 opens and closes it).
    #[arg(long, requires = "simulator")]
    pub inspector: bool,
    /// Write the head and hands of every frame to this file (a recording, JSON lines).
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    /// Play a recording back into the hands, frame for frame, once the model is open.
    #[arg(long, value_name = "FILE", conflicts_with = "record")]
    pub replay: Option<PathBuf>,
    /// The open day's demo on the flat screen: the models in FOLDER one after another, each step
    /// shown and the balance test let go; a visitor's input takes over, a minute without any
    /// starts it again.
    #[arg(long, value_name = "FOLDER", conflicts_with_all = ["model", "simulator", "xr", "step", "simulate", "picture", "pictures", "record", "replay"])]
    pub demo: Option<PathBuf>,
    /// Open a small window, draw a few frames and exit: how the doctor knows a window opens.
    #[arg(long, hide = true)]
    pub window_check: bool,
}

impl Cli {
    /// Runs the command, or opens the app when none is given.
    pub fn run(self) -> ExitCode {
        if self.window_check {
            return ExitCode::from(window_check::open_one_window());
        }
        match self.command {
            Some(Command::Check(args)) => exit_status(check::run(&args)),
            Some(Command::Export(args)) => exit_status(export::run(&args)),
            Some(Command::Fix(args)) => exit_status(fix::run(&args)),
            Some(Command::Simulate(args)) => exit_status(simulate::run(&args)),
            Some(Command::Doctor(args)) => exit_status(doctor::run(&args)),
            Some(Command::Report(args)) => exit_status(report::run(&args)),
            Some(Command::Frames(args)) => exit_status(frames::run(&args)),
            None => exit_status(app::open(self)),
        }
    }
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Check models for printing and print what is wrong (exit 0 all approved, 1 rejected, 2 unreadable).
    Check(check::CheckArgs),
    /// Export a model for the slicer, scaled to its print size.
    Export(export::ExportArgs),
    /// Correct a model with the suggested fixes and export it (exit 0 approved, 1 still rejected).
    Fix(fix::FixArgs),
    /// Drop models on a floor in the physics simulation and say which fall over (exit 0 all
    /// stand, 1 one falls, 2 unreadable).
    Simulate(simulate::SimulateArgs),
    /// Check this computer before a class: headset, graphics, Blocks' save folder, profile,
    /// language (exit 0 a headset session can run, 1 only the flat screen, 2 nothing can).
    Doctor(doctor::DoctorArgs),
    /// Check a class's folders and write one page for the teacher to open and print (exit 0 all
    /// ready, 1 some need attention, 2 a file could not be read).
    Report(report::ReportArgs),
    /// Time every frame of the app through a child's session, headless (opening models of a few
    /// sizes, corrections, the sliders, a strut, the fall): p50, p99 and the worst frame.
    Frames(frames::FramesArgs),
}

/// `--profile`, for every command that needs one.
#[derive(Args, Debug, Clone, Default)]
pub struct ProfileArg {
    /// Print profile (TOML); the defaults are PLA on a 0.4 mm nozzle.
    #[arg(long, value_name = "FILE")]
    pub profile: Option<PathBuf>,
}

impl ProfileArg {
    /// The profile in that file, or the defaults (PLA on a 0.4 mm nozzle).
    fn load(&self) -> Result<PrintProfile, String> {
        self.profile
            .as_deref()
            .map_or_else(|| Ok(PrintProfile::default()), |path| PrintProfile::load(path).map_err(|e| e.to_string()))
    }
}

/// `--lang`, for the app, the doctor and the report.
#[derive(Args, Debug, Clone, Default)]
pub struct LanguageArg {
    /// The language, en or nl (the system's by default, English where it is neither).
    #[arg(long, value_enum)]
    pub lang: Option<Language>,
}

impl LanguageArg {
    fn language(&self) -> Language {
        self.lang.unwrap_or_else(Language::of_system)
    }
}

/// What a class's session takes, for the app and the doctor: its models, profile and language.
#[derive(Args, Debug, Clone, Default)]
pub struct SessionArgs {
    /// The class folder (Blocks' save folder, or the profile's `models_dir`, otherwise).
    #[arg(long = "models", value_name = "DIR")]
    pub class_folder: Option<PathBuf>,
    #[command(flatten)]
    pub profile: ProfileArg,
    #[command(flatten)]
    pub language: LanguageArg,
}

impl SessionArgs {
    /// The class folders: the one given, the profile's `models_dir`, or Blocks' save folders.
    fn class_folders(&self, profile: &PrintProfile) -> Vec<PathBuf> {
        match self.class_folder.clone().or_else(|| profile.models_dir.clone()) {
            Some(dir) => vec![dir],
            None => blocks_save_folders(),
        }
    }
}

/// Options every command that reads a model shares.
#[derive(Args, Debug, Clone)]
pub struct ModelOptions {
    #[command(flatten)]
    pub profile: ProfileArg,
    /// The file's up axis; OBJ and glTF files are read as Y up, STL, PLY and 3MF as Z up.
    #[arg(long, value_name = "y|z")]
    pub up: Option<UpAxis>,
    /// Longest side of the print in millimetres (the profile's target size otherwise).
    #[arg(long, value_name = "N")]
    pub size_mm: Option<f64>,
}

impl ModelOptions {
    /// The profile in force, with `--size-mm` applied.
    fn profile(&self) -> Result<PrintProfile, String> {
        let mut profile = self.profile.load()?;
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

fn display(path: &Path) -> String {
    path.display().to_string()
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
