//! Record and replay: `--record FILE` writes, each frame, the simulated head and each hand (its
//! pose, trigger, grip and stick) from whatever drives them (the headset, the simulator, or on a
//! flat screen the mouse); `--replay FILE` plays a recording back into the same components, frame for frame,
//! after the devices (so it wins over them). Both start at the first frame the model is open and
//! can be pointed at, so a replay meets the model where the recording did.
//!
//! The format: JSON lines. The first is `{"printready_recording": 1}`, each after it a frame:
//! `{"head": {"at": [x, y, z], "rotation": [x, y, z, w]} or null, "hands": [{"hand": "right",
//! "pose": {...}, "trigger": false, "grip": false, "stick": [x, y]}]}`, metres and the world's axes.

use super::controller::{Controller, ControllerSystems, Hand};
use super::mouse::MouseController;
use super::simulator::SimulatedHead;
use crate::model::load::Loading;
use crate::model::placement::ModelPlacement;
use bevy::prelude::*;
use serde::{Deserialize, Serialize};
use std::io::Write as _;
use std::path::Path;

pub fn plugin(app: &mut App) {
    app.add_systems(
        Update,
        (replay_frame.run_if(resource_exists::<Replay>), record_frame.run_if(resource_exists::<Recorder>))
            .chain()
            .in_set(ControllerSystems::Route),
    );
}

/// The recording format's version, the first line's `printready_recording`.
pub const VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
struct Header {
    printready_recording: u32,
}

#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub at: [f32; 3],
    pub rotation: [f32; 4],
}

impl Pose {
    fn of(transform: &Transform) -> Pose {
        Pose { at: transform.translation.to_array(), rotation: transform.rotation.to_array() }
    }

    fn transform(self) -> Transform {
        Transform::from_translation(Vec3::from_array(self.at))
            .with_rotation(Quat::from_array(self.rotation).normalize())
    }
}

#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum HandName {
    Left,
    Right,
}

impl From<Hand> for HandName {
    fn from(hand: Hand) -> HandName {
        match hand {
            Hand::Left => HandName::Left,
            Hand::Right => HandName::Right,
        }
    }
}

impl From<HandName> for Hand {
    fn from(hand: HandName) -> Hand {
        match hand {
            HandName::Left => Hand::Left,
            HandName::Right => Hand::Right,
        }
    }
}

#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
pub struct HandFrame {
    pub hand: HandName,
    pub pose: Pose,
    pub trigger: bool,
    pub grip: bool,
    pub stick: [f32; 2],
}

/// One frame of a recording.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct Frame {
    pub head: Option<Pose>,
    pub hands: Vec<HandFrame>,
}

/// Why a recording cannot be replayed: the line (from 1) and what is wrong with it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("line {line}: {why}")]
pub struct RecordingError {
    pub line: usize,
    pub why: String,
}

/// The frames of a recording, or the first line that is wrong.
pub fn read(text: &str) -> Result<Vec<Frame>, RecordingError> {
    let mut lines = text.lines().enumerate().map(|(i, line)| (i + 1, line));
    let wrong = |line: usize, why: String| RecordingError { line, why };
    let (_, first) = lines.next().ok_or_else(|| wrong(1, "empty: not a printready recording".into()))?;
    let header: Header =
        serde_json::from_str(first).map_err(|e| wrong(1, format!("not a printready recording ({e})")))?;
    if header.printready_recording != VERSION {
        return Err(wrong(1, format!("version {}, this printready reads {VERSION}", header.printready_recording)));
    }
    let frames = lines.filter(|(_, line)| !line.trim().is_empty()).map(|(n, line)| {
        let frame: Frame = serde_json::from_str(line).map_err(|e| wrong(n, e.to_string()))?;
        let finite = frame
            .head
            .iter()
            .chain(frame.hands.iter().map(|h| &h.pose))
            .all(|p| p.at.iter().chain(&p.rotation).all(|x| x.is_finite()))
            && frame.hands.iter().all(|h| h.stick.iter().all(|x| x.is_finite()));
        if finite { Ok(frame) } else { Err(wrong(n, "a number that is not finite".into())) }
    });
    frames.collect()
}

/// Where the frames are written (`--record`).
#[derive(Resource)]
pub struct Recorder {
    file: std::io::BufWriter<std::fs::File>,
}

impl Recorder {
    /// A new recording at `path`, its header written.
    pub fn create(path: &Path) -> std::io::Result<Recorder> {
        let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
        writeln!(file, "{}", serde_json::json!({ "printready_recording": VERSION }))?;
        file.flush()?;
        Ok(Recorder { file })
    }
}

/// A recording being played back (`--replay`): its frames and the next to play.
#[derive(Resource, Debug)]
pub struct Replay {
    frames: Vec<Frame>,
    next: usize,
}

impl Replay {
    pub fn new(frames: Vec<Frame>) -> Replay {
        Replay { frames, next: 0 }
    }

    /// Every frame has been played.
    pub fn done(&self) -> bool {
        self.next >= self.frames.len()
    }
}

/// The model is open and can be pointed at: where recordings start.
fn model_ready(loading: &Loading, placement: Option<&ModelPlacement>) -> bool {
    !loading.busy() && placement.is_some_and(|p| p.surface.is_some())
}

fn record_frame(
    mut recorder: ResMut<Recorder>,
    (loading, placement): (Res<Loading>, Option<Res<ModelPlacement>>),
    head: Query<&Transform, With<SimulatedHead>>,
    hands: Query<(&Controller, &Transform, Has<MouseController>), Without<SimulatedHead>>,
    mut started: Local<bool>,
) {
    *started |= model_ready(&loading, placement.as_deref());
    if !*started {
        return;
    }
    // The headset's or the simulator's hands where there are any; the mouse's controller (the
    // window's, beside the headset) only on a flat screen, so a frame has one hand of each name.
    let devices = hands.iter().any(|(_, _, mouse)| !mouse);
    let mut hands: Vec<HandFrame> = hands
        .iter()
        .filter(|(_, _, mouse)| !(devices && *mouse))
        .map(|(c, at, _)| HandFrame {
            hand: c.hand.into(),
            pose: Pose::of(at),
            trigger: c.trigger,
            grip: c.grip,
            stick: c.stick.to_array(),
        })
        .collect();
    hands.sort_by_key(|h| h.hand == HandName::Right);
    let frame = Frame { head: head.single().ok().map(Pose::of), hands };
    let line = serde_json::to_string(&frame).unwrap_or_default();
    if let Err(e) = writeln!(recorder.file, "{line}").and_then(|()| recorder.file.flush()) {
        error!("the recording could not be written: {e}");
    }
}

fn replay_frame(
    mut commands: Commands,
    mut replay: ResMut<Replay>,
    (loading, placement): (Res<Loading>, Option<Res<ModelPlacement>>),
    mut head: Query<&mut Transform, With<SimulatedHead>>,
    mut hands: Query<(&mut Controller, &mut Transform, Has<MouseController>), Without<SimulatedHead>>,
    mut started: Local<bool>,
) {
    *started |= model_ready(&loading, placement.as_deref());
    if !*started || replay.done() {
        return;
    }
    let frame = replay.frames[replay.next].clone();
    replay.next += 1;
    if let (Some(pose), Ok(mut head)) = (frame.head, head.single_mut()) {
        *head = pose.transform();
    }
    // Into the headset's or the simulator's hands where there are any, as they were recorded.
    let devices = hands.iter().any(|(_, _, mouse)| !mouse);
    for played in frame.hands {
        let hand = played.hand.into();
        let controller =
            Controller { hand, trigger: played.trigger, grip: played.grip, stick: Vec2::from(played.stick) };
        match hands.iter_mut().find(|(c, _, mouse)| c.hand == hand && !(devices && *mouse)) {
            Some((mut c, mut at, _)) => {
                *c = controller;
                *at = played.pose.transform();
            }
            // A hand the app has no device for (the left, on a flat screen) is played by one of its own.
            None => {
                commands.spawn((controller, played.pose.transform()));
            }
        }
    }
}
