//! `printready frames`: the timedemo. The app's own plugins, headless (rendering aside), are driven
//! through what a child's session does, and the main schedule's time of every frame is recorded:
//! per scenario the frames, the median, the 99th percentile and the worst frame, in milliseconds.
//! It judges nothing (exit 0 when it ran): the figures are for people and benchmarks.

use super::OK;
use crate::editing::history::Edit;
use crate::editing::tools::pedestal::PedestalHeight;
use crate::input::controller::Controller;
use crate::model::current::CurrentModel;
use crate::model::load::{LoadStatus, OpenModel};
use crate::model::placement::ModelPlacement;
use crate::steps::balance::simulation::{Simulate, Start};
use crate::steps::strength::cross_section::CrossSection;
use crate::view::background_work::BackgroundWork;
use bevy::prelude::*;
use clap::Args;
use printready_core::edit::corrections::Correction;
use printready_core::io::import::Format;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args, Debug)]
pub struct FramesArgs {
    /// One JSON document (`{"frames": ...}`, in the schema) instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also open every model in this folder (the corpus's bunny, a class's saves).
    #[arg(long, value_name = "DIR")]
    pub models: Option<PathBuf>,
    /// Run only the scenarios whose names contain this (repeatable).
    #[arg(long, value_name = "NAME")]
    pub scenario: Vec<String>,
}

/// One scenario's frames.
#[derive(Serialize, Debug, Clone, PartialEq)]
pub struct Timed {
    pub name: String,
    pub frames: usize,
    pub p50_ms: f64,
    pub p99_ms: f64,
    pub worst_ms: f64,
}

#[derive(Serialize)]
struct Frames {
    cores: usize,
    scenarios: Vec<Timed>,
}

/// The longest a scenario waits for the work it started, in frames of a headless app.
const MOST_FRAMES: usize = 100_000;

/// The app with the real plugins, timing each frame.
struct Timedemo {
    app: App,
    /// Where the generated models are written.
    folder: tempfile::TempDir,
}

impl Timedemo {
    fn new() -> Result<Self, String> {
        let folder = tempfile::tempdir().map_err(|e| e.to_string())?;
        let mut app = crate::headless_app(None);
        app.update();
        Ok(Timedemo { app, folder })
    }

    /// One frame's main-schedule time, in milliseconds.
    fn frame(&mut self) -> f64 {
        let started = Instant::now();
        self.app.update();
        started.elapsed().as_secs_f64() * 1e3
    }

    fn busy(&mut self) -> bool {
        self.app.world_mut().run_system_cached(|work: BackgroundWork| work.any()).unwrap_or(false)
    }

    /// Frames until the work in the background is done (two frames in a row find none).
    fn until_idle(&mut self, times: &mut Vec<f64>) {
        let mut idle = 0;
        for _ in 0..MOST_FRAMES {
            times.push(self.frame());
            idle = if self.busy() { 0 } else { idle + 1 };
            if idle == 2 {
                return;
            }
            // A frame of a 90 Hz headset, so the background work gets the time it would.
            std::thread::sleep(std::time::Duration::from_millis(11));
        }
    }

    fn open(&mut self, path: &Path, times: &mut Vec<f64>) -> Result<(), String> {
        self.app.world_mut().write_message(OpenModel(path.to_path_buf()));
        self.until_idle(times);
        match self.app.world().resource::<LoadStatus>() {
            LoadStatus::Failed { error, .. } => Err(format!("{}: {error}", path.display())),
            _ => Ok(()),
        }
    }

    /// A model of `boxes` separate cubes on a grid, twelve triangles each, written once.
    fn boxes(&self, boxes: usize) -> Result<PathBuf, String> {
        let path = self.folder.path().join(format!("boxes-{boxes}.obj"));
        if path.exists() {
            return Ok(path);
        }
        std::fs::write(&path, boxes_obj(boxes)).map_err(|e| e.to_string())?;
        Ok(path)
    }

    /// Opens a model of `boxes` cubes for a scenario that works on one, and forgets the opening's
    /// frames: the opening scenarios time those.
    fn ready(&mut self, boxes: usize, times: &mut Vec<f64>) -> Result<(), String> {
        let path = self.boxes(boxes)?;
        self.open(&path, times)?;
        times.clear();
        Ok(())
    }

    fn set<R: Resource>(&mut self, value: R) {
        self.app.insert_resource(value);
    }

    /// A point on the model's surface, in the world: a corner of its `n`th triangle.
    fn on_model(&self, n: usize) -> Vec3 {
        let current = self.app.world().resource::<CurrentModel>();
        let model = current.model();
        let triangle = &model.triangles[n % model.triangles.len()];
        self.app.world().resource::<ModelPlacement>().to_world(model.positions[triangle.vertices[0] as usize])
    }
}

/// An OBJ of `boxes` separate unit cubes on a square grid, a cube's width apart: twelve triangles
/// each, as large a model as wanted.
pub fn boxes_obj(boxes: usize) -> String {
    let side = (boxes as f64).sqrt().ceil() as usize;
    let mut obj = String::new();
    for b in 0..boxes {
        let (x, z) = ((b % side) as f64 * 2.0, (b / side) as f64 * 2.0);
        for i in 0..8 {
            let _ = writeln!(obj, "v {} {} {}", x + (i & 1) as f64, ((i >> 1) & 1) as f64, z + ((i >> 2) & 1) as f64);
        }
        let base = b * 8 + 1;
        for [p, q, r, s] in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
            let _ = writeln!(obj, "f {} {} {} {}", base + p, base + q, base + r, base + s);
        }
    }
    obj
}

/// A scenario: it drives the app, pushing each frame's time.
type Run = fn(&mut Timedemo, &mut Vec<f64>) -> Result<(), String>;
type Scenario<'a> = &'a dyn Fn(&mut Timedemo, &mut Vec<f64>) -> Result<(), String>;

/// The scenarios, each from the state the one before left: the sizes of the models (the
/// seesaw, about 12,000, 70,000 and a million triangles), then the tools on the 12,000.
fn scenarios() -> Vec<(&'static str, Run)> {
    vec![
        ("open the seesaw", |demo, times| demo.open(&crate::sample_model_path(), times)),
        ("open 12,000 triangles", |demo, times| {
            let path = demo.boxes(1_000)?;
            demo.open(&path, times)
        }),
        ("open 70,000 triangles", |demo, times| {
            let path = demo.boxes(5_834)?;
            demo.open(&path, times)
        }),
        ("open a 1,000,000-triangle scene", |demo, times| {
            let path = demo.boxes(83_334)?;
            demo.open(&path, times)
        }),
        ("ten corrections and undos, analysed", |demo, times| {
            demo.ready(1_000, times)?;
            for n in 0..10 {
                let height = 0.5 + n as f64 * 0.1;
                demo.app.world_mut().write_message(Edit::Apply(Correction::AddPedestal { height }));
                times.extend((0..5).map(|_| demo.frame()));
                demo.app.world_mut().write_message(Edit::Undo);
                times.extend((0..5).map(|_| demo.frame()));
            }
            demo.until_idle(times);
            Ok(())
        }),
        ("drag the cross-section slider", |demo, times| {
            demo.ready(1_000, times)?;
            for n in 0..=60 {
                demo.set(CrossSection { shown: true, axis: 1, along: n as f32 / 60.0 });
                times.push(demo.frame());
            }
            demo.set(CrossSection::default());
            demo.until_idle(times);
            Ok(())
        }),
        ("drag the pedestal slider", |demo, times| {
            demo.ready(1_000, times)?;
            for n in 0..=60 {
                demo.set(PedestalHeight(n as f32 * 0.5));
                times.push(demo.frame());
            }
            demo.set(PedestalHeight(0.0));
            demo.until_idle(times);
            Ok(())
        }),
        ("draw a strut", |demo, times| {
            demo.ready(1_000, times)?;
            let (from, to) = (demo.on_model(0), demo.on_model(6_000));
            let controller = demo.app.world_mut().spawn(Controller::default()).id();
            for n in 0..=30 {
                let mut hand = demo.app.world_mut().entity_mut(controller);
                if let Some(mut at) = hand.get_mut::<Transform>() {
                    at.translation = from.lerp(to, n as f32 / 30.0);
                }
                if let Some(mut pressed) = hand.get_mut::<Controller>() {
                    pressed.trigger = n < 30;
                }
                times.push(demo.frame());
            }
            demo.app.world_mut().despawn(controller);
            demo.until_idle(times);
            Ok(())
        }),
        ("autosave a 70,000-triangle model", |demo, times| {
            demo.ready(5_834, times)?;
            demo.app.world_mut().write_message(Edit::Apply(Correction::AddPedestal { height: 0.5 }));
            demo.until_idle(times);
            Ok(())
        }),
        ("the balance test's fall", |demo, times| {
            demo.open(&crate::sample_model_path(), times)?;
            times.clear();
            demo.app.world_mut().write_message(Simulate::Start(Start::Nudged));
            times.extend((0..300).map(|_| demo.frame()));
            demo.app.world_mut().write_message(Simulate::Close);
            times.push(demo.frame());
            Ok(())
        }),
    ]
}

/// The files in `folder` printready reads, by name.
fn model_files(folder: &Path) -> Vec<PathBuf> {
    let entries = std::fs::read_dir(folder).into_iter().flatten().flatten();
    let mut files: Vec<PathBuf> = entries.map(|e| e.path()).filter(|p| Format::from_path(p).is_some()).collect();
    files.sort();
    files
}

/// The median, the 99th percentile and the worst of `times`.
fn timed(name: &str, mut times: Vec<f64>) -> Timed {
    times.sort_by(f64::total_cmp);
    let at = |share: f64| times.get(((times.len() as f64 - 1.0) * share).round() as usize).copied().unwrap_or(0.0);
    let round = |ms: f64| (ms * 1000.0).round() / 1000.0;
    Timed {
        name: name.to_owned(),
        frames: times.len(),
        p50_ms: round(at(0.5)),
        p99_ms: round(at(0.99)),
        worst_ms: round(times.last().copied().unwrap_or(0.0)),
    }
}

pub fn run(args: &FramesArgs) -> Result<u8, String> {
    let wanted = |name: &str| args.scenario.is_empty() || args.scenario.iter().any(|s| name.contains(s.as_str()));
    let mut demo = Timedemo::new()?;
    let mut results = Vec::new();
    let mut run_one = |name: String, run: Scenario| {
        let mut times = Vec::new();
        match run(&mut demo, &mut times) {
            Ok(()) => results.push(timed(&name, times)),
            Err(e) => eprintln!("{name}: {e}"),
        }
    };
    for (name, run) in scenarios().into_iter().filter(|(name, _)| wanted(name)) {
        run_one(name.to_owned(), &run);
    }
    for path in args.models.as_deref().map(model_files).unwrap_or_default() {
        let name = format!("open {}", path.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned()));
        if wanted(&name) {
            run_one(name, &|demo: &mut Timedemo, times: &mut Vec<f64>| demo.open(&path, times));
        }
    }
    let cores = printready_core::parallel::cores();
    if args.json {
        let json = serde_json::json!({ "frames": Frames { cores, scenarios: results } });
        println!("{}", serde_json::to_string_pretty(&json).unwrap_or_default());
    } else {
        println!(
            "{:<40} {:>7} {:>9} {:>9} {:>9}   ({cores} cores)",
            "scenario", "frames", "p50 ms", "p99 ms", "worst ms"
        );
        for t in &results {
            println!("{:<40} {:>7} {:>9.2} {:>9.2} {:>9.2}", t.name, t.frames, t.p50_ms, t.p99_ms, t.worst_ms);
        }
    }
    Ok(OK)
}
