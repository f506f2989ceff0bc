//! `printready doctor`: before a class, says in plain words what is ready and what is not: the
//! OpenXR runtime and headset (and with `--xr-frames N` a real headset session of N frames), the
//! graphics adapter, the Blocks save folder, the print profile and the app's language.

use super::{ERROR, OK, REJECTED, SessionArgs};
use crate::input::controller::{Controller, Hand};
use crate::input::headset::HeadsetSession;
use crate::text::lang::Language;
use crate::third_party::openxr::{RuntimeFacts, inspect_runtime};
use bevy::prelude::*;
use bevy_mod_openxr::resources::OxrInstance;
use bevy_mod_openxr::session::OxrSession;
use bevy_mod_xr::spaces::XrSpaceLocationFlags;
use clap::Args;
use printready_core::PrintProfile;
use printready_core::io::library::find_models;
use serde::Serialize;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::SystemTime;

#[derive(Args, Debug)]
pub struct DoctorArgs {
    /// One JSON document instead of the plain words.
    #[arg(long)]
    pub json: bool,
    /// Also run a real headset session of this many frames and say what it reached.
    #[arg(long, value_name = "N")]
    pub xr_frames: Option<u64>,
    #[command(flatten)]
    pub session: SessionArgs,
}

pub(super) fn run(args: &DoctorArgs) -> Result<u8, String> {
    let session = &args.session;
    let profile = session.profile.load()?;
    let folders = session.class_folders(&profile);
    let file = session.profile.profile.clone();
    let checkup = examine(&profile, file, folders, session.language.language(), args.xr_frames);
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

/// What the doctor found.
#[derive(Clone, Debug, Serialize)]
pub struct Checkup {
    pub headset: HeadsetCheck,
    pub window: WindowCheck,
    pub graphics: Vec<Adapter>,
    pub blocks: BlocksCheck,
    pub profile: ProfileCheck,
    pub language: String,
    /// Where a session can run: "headset", "flat_screen" or "nowhere".
    pub ready: Readiness,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Readiness {
    Headset,
    FlatScreen,
    Nowhere,
}

#[derive(Clone, Debug, Serialize)]
pub struct HeadsetCheck {
    pub runtime: Option<RuntimeFacts>,
    /// Why there is no headset, when there is none.
    pub problem: Option<String>,
    /// With `--xr-frames`: what a real session reached.
    pub session: Option<SessionSeen>,
}

/// The display a window opened and drew on, or why none did.
#[derive(Clone, Debug, Serialize)]
pub struct WindowCheck {
    pub display: Option<String>,
    pub problem: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Adapter {
    pub name: String,
    pub backend: String,
    pub kind: String,
}

#[derive(Clone, Debug, Serialize)]
pub struct BlocksCheck {
    /// The folders models are looked for in (Blocks' save folders, or `--models`).
    pub folders: Vec<String>,
    pub models: usize,
    pub newest: Option<String>,
    pub newest_minutes_ago: Option<u64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct ProfileCheck {
    /// The profile's file; none for the defaults.
    pub file: Option<String>,
    pub target_size_mm: f64,
    pub nozzle_mm: f64,
    pub layer_height_mm: f64,
    pub infill: f64,
}

/// Looks at everything a session needs. `xr_frames`: run a headset session of that many frames.
pub fn examine(
    profile: &PrintProfile,
    profile_file: Option<PathBuf>,
    class_folders: Vec<PathBuf>,
    language: Language,
    xr_frames: Option<u64>,
) -> Checkup {
    let (runtime, problem) = match inspect_runtime() {
        Ok(facts) => (Some(facts), None),
        Err(why) => (None, Some(why)),
    };
    let display = super::window_check::window_opens();
    let session = xr_frames.filter(|_| runtime.is_some() && display.is_ok()).map(|frames| run_session(profile, frames));
    let graphics = graphics_adapters();
    let headset_runs = runtime.is_some()
        && session.as_ref().is_none_or(|s| s.frames_submitted > 0 && s.states.iter().any(|s| s == "FOCUSED"));
    let ready = match (headset_runs, !graphics.is_empty() && display.is_ok()) {
        (_, false) => Readiness::Nowhere,
        (true, true) => Readiness::Headset,
        (false, true) => Readiness::FlatScreen,
    };
    let models = find_models(&class_folders).models;
    let newest = models.first();
    Checkup {
        headset: HeadsetCheck { runtime, problem, session },
        window: WindowCheck { problem: display.as_ref().err().cloned(), display: display.ok() },
        graphics,
        blocks: BlocksCheck {
            folders: class_folders.iter().map(|f| f.display().to_string()).collect(),
            models: models.len(),
            newest: newest.map(|m| m.file.display().to_string()),
            newest_minutes_ago: newest
                .and_then(|m| SystemTime::now().duration_since(m.modified).ok())
                .map(|d| d.as_secs() / 60),
        },
        profile: ProfileCheck {
            file: profile_file.map(|f| f.display().to_string()),
            target_size_mm: profile.target_size_mm,
            nozzle_mm: profile.nozzle_mm,
            layer_height_mm: profile.layer_height_mm,
            infill: profile.infill,
        },
        language: format!("{language:?}").to_lowercase(),
        ready,
    }
}

/// The graphics adapters wgpu finds, as the app would choose among them.
fn graphics_adapters() -> Vec<Adapter> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapters = bevy::tasks::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
    adapters
        .iter()
        .map(|a| a.get_info())
        .map(|info| Adapter {
            name: info.name,
            backend: format!("{:?}", info.backend).to_lowercase(),
            kind: format!("{:?}", info.device_type).to_lowercase(),
        })
        .collect()
}

/// Runs the app in the headset with the bundled sample until `frames` frames are submitted.
fn run_session(profile: &PrintProfile, frames: u64) -> SessionSeen {
    let check = SessionCheck { frames, seen: Default::default() };
    let mut app = App::new();
    app.add_plugins(crate::AppPlugin {
        model: crate::sample_model_path(),
        screenshot: None,
        next_shots: Vec::new(),
        step: Default::default(),
        simulate: false,
        picture: false,
        profile: profile.clone(),
        class_folders: Vec::new(),
        models_window_open: false,
        language: Language::En,
        headset: true,
        simulator: false,
        inspector: false,
        demo: None,
        record: None,
        replay: None,
    })
    .insert_resource(check.clone())
    .add_systems(Update, check_session);
    app.run();
    check.seen.lock().ok().and_then(|mut seen| seen.take()).unwrap_or_default()
}

/// `doctor --xr-frames N`: run the headset session until N frames are submitted (or the wait is
/// over), then record what was seen and exit.
#[derive(Resource, Clone)]
pub struct SessionCheck {
    pub frames: u64,
    pub seen: Arc<Mutex<Option<SessionSeen>>>,
}

/// What a headset session of the doctor's reached.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SessionSeen {
    pub states: Vec<String>,
    pub frames_submitted: u64,
    pub controllers: Vec<ControllerSeen>,
}

/// A hand's controller: the profile the runtime bound to it and where it was, if tracked.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ControllerSeen {
    pub hand: String,
    pub profile: Option<String>,
    pub position_m: Option<[f32; 3]>,
}

/// Updates the doctor wait for a headset session: longer than Monado on lavapipe takes to start.
const SESSION_WAIT_UPDATES: u32 = 3000;

fn check_session(
    check: Res<SessionCheck>,
    session: Res<HeadsetSession>,
    instance: Option<Res<OxrInstance>>,
    oxr: Option<Res<OxrSession>>,
    hands: Query<(&Controller, &Transform, &XrSpaceLocationFlags)>,
    mut updates: Local<u32>,
    mut exit: MessageWriter<AppExit>,
) {
    *updates += 1;
    if session.frames_submitted() < check.frames && *updates < SESSION_WAIT_UPDATES {
        return;
    }
    let profile = |hand: Hand| -> Option<String> {
        let (instance, oxr) = (instance.as_ref()?, oxr.as_ref()?);
        let user =
            instance.string_to_path(if hand == Hand::Left { "/user/hand/left" } else { "/user/hand/right" }).ok()?;
        let bound = oxr.current_interaction_profile(user).ok()?;
        (bound != openxr::Path::NULL).then(|| instance.path_to_string(bound).ok()).flatten()
    };
    let controllers = hands
        .iter()
        .map(|(controller, at, flags)| ControllerSeen {
            hand: format!("{:?}", controller.hand).to_lowercase(),
            profile: profile(controller.hand),
            position_m: flags.position_tracked.then(|| at.translation.to_array()),
        })
        .collect();
    let seen = SessionSeen { states: session.states(), frames_submitted: session.frames_submitted(), controllers };
    if let Ok(mut slot) = check.seen.lock() {
        *slot = Some(seen);
    }
    exit.write(AppExit::Success);
}

impl HeadsetCheck {
    /// The runtime and its headset, or why there is none, and what a session reached.
    fn lines(&self) -> Vec<String> {
        let mut lines = Vec::new();
        match (&self.runtime, &self.problem) {
            (Some(r), _) => lines.push(format!(
                "Headset: {} reports \"{}\"; controllers bound: {}.",
                r.runtime,
                r.system,
                r.profiles
                    .iter()
                    .map(|p| p.trim_start_matches("/interaction_profiles/"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            (None, Some(why)) => lines.push(format!("Headset: none ({why}).")),
            (None, None) => {}
        }
        if let Some(s) = &self.session {
            let controllers: Vec<String> = s
                .controllers
                .iter()
                .map(|c| {
                    let profile =
                        c.profile.as_deref().unwrap_or("no profile").trim_start_matches("/interaction_profiles/");
                    match c.position_m {
                        Some([x, y, z]) => format!("{} controller ({profile}) at ({x:.2}, {y:.2}, {z:.2}) m", c.hand),
                        None => format!("{} controller ({profile}) not tracked", c.hand),
                    }
                })
                .collect();
            lines.push(format!(
                "Headset session: {}; {} frames submitted; {}.",
                s.states.join(", "),
                s.frames_submitted,
                if controllers.is_empty() { "no controllers".to_owned() } else { controllers.join("; ") }
            ));
        }
        lines
    }
}

impl Checkup {
    /// What was found, in plain words, a line each.
    pub fn lines(&self) -> Vec<String> {
        let mut lines = self.headset.lines();
        if let Some(display) = &self.window.display {
            lines.push(format!("Window: opens and draws on the {display}."));
        }
        if let Some(why) = &self.window.problem {
            lines.push(format!("Window: {why}."));
        }
        if self.graphics.is_empty() {
            lines.push("Graphics: no adapter found: the app cannot draw.".to_owned());
        }
        for a in &self.graphics {
            lines.push(format!("Graphics: {} through {} ({}).", a.name, a.backend, a.kind));
        }
        let b = &self.blocks;
        lines.push(match (&b.newest, b.folders.is_empty()) {
            (_, true) => "Models: no Blocks save folder found (under Documents, or give --models).".to_owned(),
            (None, false) => format!("Models: none yet in {}.", b.folders.join(", ")),
            (Some(newest), false) => format!(
                "Models: {} in {}; the newest is {newest} ({} minutes ago).",
                b.models,
                b.folders.join(", "),
                b.newest_minutes_ago.unwrap_or(0)
            ),
        });
        let p = &self.profile;
        lines.push(format!(
            "Print profile: {}: prints {:.0} mm long, {:.1} mm nozzle, {:.2} mm layers, {:.0}% infill.",
            p.file.as_deref().unwrap_or("the defaults (PLA)"),
            p.target_size_mm,
            p.nozzle_mm,
            p.layer_height_mm,
            p.infill * 100.0
        ));
        lines.push(format!("Language: {}.", self.language));
        lines.push(
            match self.ready {
                Readiness::Headset => "Ready: a headset session can run.",
                Readiness::FlatScreen => "Ready for the flat screen only.",
                Readiness::Nowhere => "Not ready: the app has nowhere to draw.",
            }
            .to_owned(),
        );
        lines
    }
}
