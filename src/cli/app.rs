//! Opening the app as the command line asks: in the headset or on the flat screen, said once,
//! and only where a window can open.

use super::Cli;
use crate::steps::step::Step;
use crate::third_party::openxr::probe_runtime;
use crate::view::screenshot::Shot;
use std::fmt;

/// Runs the app until its window closes; an error when it has nowhere to run.
pub(super) fn open(cli: Cli) -> Result<u8, String> {
    let choice = match (cli.flat || cli.simulator || cli.demo.is_some() || cli.pictures.is_some(), cli.xr) {
        (true, _) => XrChoice::Flat,
        (_, true) => XrChoice::Required,
        _ => XrChoice::Auto,
    };
    let demo = cli.demo.as_deref().map(crate::view::demo::demo_models).transpose()?;
    let replay = match &cli.replay {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            Some(crate::input::recording::read(&text).map_err(|e| format!("{}: {e}", path.display()))?)
        }
        None => None,
    };
    if let Some(path) = &cli.record {
        // Said now, not in a log line once the window is open.
        crate::input::recording::Recorder::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let mut shots = match &cli.pictures {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            Shot::list(&text).map_err(|e| format!("{}: {e}", path.display()))?
        }
        None => Vec::new(),
    };
    let first_shot = (!shots.is_empty()).then(|| shots.remove(0));
    let display = choose(choice, probe_runtime)?;
    window_display()?;
    eprintln!("{display}");
    let profile = cli.session.profile.load()?;
    let class_folders = cli.session.class_folders(&profile);
    let models_window_open = cli.picks_a_model();
    Ok(crate::run_app(crate::AppPlugin {
        model: match (&demo, &first_shot) {
            (Some(models), _) => models[0].clone(),
            (_, Some(shot)) => shot.model.clone(),
            _ => cli.model.unwrap_or_else(crate::sample_model_path),
        },
        screenshot: first_shot.as_ref().map(|shot| shot.file.clone()).or(cli.screenshot),
        next_shots: shots,
        step: match (&first_shot, cli.simulate) {
            (Some(shot), _) => shot.step,
            (_, true) => Step::Balance,
            _ => cli.step.unwrap_or_default(),
        },
        simulate: cli.simulate,
        picture: cli.picture || first_shot.is_some(),
        profile,
        class_folders,
        models_window_open,
        language: cli.session.language.language(),
        headset: matches!(display, Display::Headset { .. }),
        simulator: cli.simulator,
        inspector: cli.inspector,
        demo,
        record: cli.record,
        replay,
    }))
}

impl Cli {
    /// Started without a model to open (nor a demo's, nor pictures to take): the one to check is
    /// still to be picked, so the Models window opens at the start.
    fn picks_a_model(&self) -> bool {
        self.model.is_none() && self.demo.is_none() && self.pictures.is_none()
    }
}

/// The display the app's window opens on, or why there is none (winit would panic without one).
pub fn window_display() -> Result<String, String> {
    if !cfg!(target_os = "linux") {
        return Ok("the desktop".to_owned());
    }
    let named = |key: &str| std::env::var(key).ok().filter(|v| !v.is_empty());
    match (named("WAYLAND_DISPLAY"), named("DISPLAY")) {
        (Some(wayland), _) => Ok(format!("Wayland display {wayland}")),
        (None, Some(x)) => Ok(format!("X display {x}")),
        (None, None) => Err("no display to open a window on: neither DISPLAY nor WAYLAND_DISPLAY is set".to_owned()),
    }
}

/// What the command line asks for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum XrChoice {
    /// A headset if there is one.
    #[default]
    Auto,
    /// The flat screen (`--flat`).
    Flat,
    /// A headset or an error (`--xr`).
    Required,
}

/// Where the app runs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Display {
    /// In a headset, through this OpenXR runtime.
    Headset { runtime: String },
    /// On the flat screen, and why.
    FlatScreen { because: String },
}

impl fmt::Display for Display {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Display::Headset { runtime } => write!(f, "printready: in the headset, through {runtime}"),
            Display::FlatScreen { because } => write!(f, "printready: on the flat screen ({because})"),
        }
    }
}

/// Where to run, given the choice and what `probe` says of the OpenXR runtime (its name, or why
/// there is none). An error only when `--xr` asked for a runtime that is not there.
pub fn choose(choice: XrChoice, probe: impl FnOnce() -> Result<String, String>) -> Result<Display, String> {
    match choice {
        XrChoice::Flat => Ok(Display::FlatScreen { because: "--flat".to_owned() }),
        XrChoice::Auto => Ok(match probe() {
            Ok(runtime) => Display::Headset { runtime },
            Err(why) => Display::FlatScreen { because: why },
        }),
        XrChoice::Required => probe()
            .map(|runtime| Display::Headset { runtime })
            .map_err(|why| format!("--xr needs an OpenXR runtime and a headset: {why}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[test]
    fn the_models_window_opens_at_the_start_only_when_no_model_was_given() {
        let picks = |args: &[&str]| Cli::try_parse_from(args).unwrap().picks_a_model();
        assert!(picks(&["printready"]));
        assert!(picks(&["printready", "--models", "class", "--lang", "nl"]));
        assert!(!picks(&["printready", "robot.obj"]));
        assert!(!picks(&["printready", "--demo", "assets/models"]));
        assert!(!picks(&["printready", "--pictures", "list.txt"]));
    }

    #[test]
    fn the_choice_and_the_runtime_decide_where_it_runs() {
        let none = || Err("no OpenXR loader".to_owned());
        let monado = || Ok("Monado 25.0".to_owned());
        assert_eq!(choose(XrChoice::Auto, monado), Ok(Display::Headset { runtime: "Monado 25.0".to_owned() }));
        assert_eq!(choose(XrChoice::Auto, none), Ok(Display::FlatScreen { because: "no OpenXR loader".to_owned() }));
        assert_eq!(choose(XrChoice::Flat, monado), Ok(Display::FlatScreen { because: "--flat".to_owned() }));
        assert_eq!(
            choose(XrChoice::Required, none),
            Err("--xr needs an OpenXR runtime and a headset: no OpenXR loader".to_owned())
        );
    }
}
