//! The headset: one [`Controller`] per hand fed from OpenXR actions (the grip pose, trigger, grip
//! and thumbstick or touchpad; the bindings are in `third_party::openxr`), so the tools work in VR
//! unchanged, the play area the runtime reports (for the room's start size, `model::room`), and
//! [`HeadsetSession`]: whether the session was focused and how many frames were handed to the
//! runtime with a picture.

use super::controller::{Controller, ControllerSystems, Hand};
use crate::model::room::PlayArea;
use crate::third_party::openxr::PROFILES;
use bevy::prelude::*;
use bevy::render::{Render, RenderApp};
use bevy_mod_openxr::action_binding::{OxrSendActionBindings, OxrSuggestActionBinding};
use bevy_mod_openxr::action_set_attaching::OxrAttachActionSet;
use bevy_mod_openxr::action_set_syncing::{OxrActionSetSyncSet, OxrSyncActionSet};
use bevy_mod_openxr::init::should_run_frame_loop;
use bevy_mod_openxr::openxr_session_running;
use bevy_mod_openxr::poll_events::{OxrEventHandlerExt, OxrEventIn};
use bevy_mod_openxr::render::end_frame;
use bevy_mod_openxr::resources::OxrFrameState;
use bevy_mod_openxr::resources::OxrInstance;
use bevy_mod_openxr::session::OxrSession;
use bevy_mod_xr::session::{XrRenderSystems, XrSessionCreated, session_available};
use bevy_mod_xr::spaces::XrSpaceLocationFlags;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

pub fn plugin(app: &mut App) {
    let session = HeadsetSession::default();
    app.sub_app_mut(RenderApp).insert_resource(session.clone()).add_systems(
        Render,
        count_submitted_frame.after(end_frame).in_set(XrRenderSystems::PostRender).run_if(should_run_frame_loop),
    );
    app.insert_resource(session).add_oxr_event_handler(note_state);
    app.add_systems(Startup, create_actions.run_if(session_available))
        .add_systems(OxrSendActionBindings, suggest_bindings)
        .add_systems(XrSessionCreated, (attach_actions, spawn_hands, read_play_area))
        .add_systems(PreUpdate, sync_actions.before(OxrActionSetSyncSet).run_if(openxr_session_running))
        .add_systems(
            Update,
            read_buttons.run_if(openxr_session_running).in_set(ControllerSystems::Read).in_set(ReadHeadset),
        );
}

/// Where the headset's controllers are read, for what must come after (a test's stand-in hands).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ReadHeadset;

/// How the headset session goes, shared with the render world that hands the frames over.
#[derive(Resource, Clone, Default)]
pub struct HeadsetSession {
    focused: Arc<AtomicBool>,
    frames_submitted: Arc<AtomicU64>,
    states: Arc<Mutex<Vec<String>>>,
    gaps: Arc<Mutex<FrameGaps>>,
}

/// When the last frame was submitted, and the longest wait between two since the gaps were last
/// started afresh: how long the headset showed a stale picture.
#[derive(Default)]
struct FrameGaps {
    last: Option<Instant>,
    longest: Duration,
}

impl HeadsetSession {
    /// Whether the runtime has given the session the headset's input and display (FOCUSED).
    pub fn was_focused(&self) -> bool {
        self.focused.load(Ordering::Relaxed)
    }

    /// Frames ended with a picture for the headset.
    pub fn frames_submitted(&self) -> u64 {
        self.frames_submitted.load(Ordering::Relaxed)
    }

    /// The longest wait between two submitted frames since [`Self::restart_gaps`] (or the start).
    pub fn longest_gap(&self) -> Duration {
        self.gaps.lock().map(|g| g.longest).unwrap_or_default()
    }

    /// Forgets the gaps so far: [`Self::longest_gap`] measures from the next frame on.
    pub fn restart_gaps(&self) {
        if let Ok(mut gaps) = self.gaps.lock() {
            gaps.longest = Duration::ZERO;
        }
    }

    /// The session states the runtime has reported, in order.
    pub fn states(&self) -> Vec<String> {
        self.states.lock().map(|s| s.clone()).unwrap_or_default()
    }
}

fn note_state(event: OxrEventIn, session: Res<HeadsetSession>) {
    if let openxr::Event::SessionStateChanged(change) = *event {
        if change.state() == openxr::SessionState::FOCUSED {
            session.focused.store(true, Ordering::Relaxed);
        }
        if let Ok(mut states) = session.states.lock() {
            states.push(format!("{:?}", change.state()));
        }
    }
}

/// Counts the frames just ended with the picture's layers (the runtime asked for them), and the
/// wait since the one before; says so for the first and every 300th.
fn count_submitted_frame(session: Res<HeadsetSession>, frame: Res<OxrFrameState>) {
    if frame.should_render {
        if let Ok(mut gaps) = session.gaps.lock() {
            let now = Instant::now();
            if let Some(last) = gaps.last {
                gaps.longest = gaps.longest.max(now - last);
            }
            gaps.last = Some(now);
        }
        let n = session.frames_submitted.fetch_add(1, Ordering::Relaxed) + 1;
        if n == 1 || n.is_multiple_of(300) {
            info!("XR frames submitted: {n}");
        }
    }
}

/// One hand's actions.
struct HandActions {
    hand: Hand,
    pose: openxr::Action<openxr::Posef>,
    trigger: openxr::Action<f32>,
    grip: openxr::Action<f32>,
    stick: openxr::Action<openxr::Vector2f>,
}

#[derive(Resource)]
struct XrActions {
    set: openxr::ActionSet,
    hands: [HandActions; 2],
}

/// A controller fed by OpenXR, and which hand's actions feed it.
#[derive(Component)]
struct XrHand(usize);

fn create_actions(instance: Res<OxrInstance>, mut commands: Commands) {
    let created = (|| -> openxr::Result<XrActions> {
        let set = instance.create_action_set("printready", "printready tools", 0)?;
        let hand = |hand: Hand, side: &str| -> openxr::Result<HandActions> {
            Ok(HandActions {
                hand,
                pose: set.create_action(&format!("{side}_pose"), &format!("{side} hand"), &[])?,
                trigger: set.create_action(&format!("{side}_trigger"), &format!("{side} trigger"), &[])?,
                grip: set.create_action(&format!("{side}_grip"), &format!("{side} grip"), &[])?,
                stick: set.create_action(&format!("{side}_stick"), &format!("{side} stick"), &[])?,
            })
        };
        Ok(XrActions { hands: [hand(Hand::Left, "left")?, hand(Hand::Right, "right")?], set: set.clone() })
    })();
    match created {
        Ok(actions) => commands.insert_resource(actions),
        Err(e) => error!("the controllers cannot be read: {e}"),
    }
}

fn suggest_bindings(actions: Option<Res<XrActions>>, mut bindings: MessageWriter<OxrSuggestActionBinding>) {
    let Some(actions) = actions else { return };
    for (profile, inputs) in PROFILES {
        for hand in &actions.hands {
            let side = if hand.hand == Hand::Left { "left" } else { "right" };
            let raw = [hand.pose.as_raw(), hand.trigger.as_raw(), hand.grip.as_raw(), hand.stick.as_raw()];
            for (action, input) in raw.into_iter().zip(inputs) {
                if let Some(input) = input {
                    bindings.write(OxrSuggestActionBinding {
                        action,
                        interaction_profile: profile.into(),
                        bindings: vec![format!("/user/hand/{side}/input/{input}").into()],
                    });
                }
            }
        }
    }
}

fn attach_actions(actions: Option<Res<XrActions>>, mut attach: MessageWriter<OxrAttachActionSet>) {
    if let Some(actions) = actions {
        attach.write(OxrAttachActionSet(actions.set.clone()));
    }
}

fn sync_actions(actions: Option<Res<XrActions>>, mut sync: MessageWriter<OxrSyncActionSet>) {
    if let Some(actions) = actions {
        sync.write(OxrSyncActionSet(actions.set.clone()));
    }
}

/// The play area the runtime reports (the stage's bounds), which the model's start size fits.
fn read_play_area(session: Res<OxrSession>, mut play_area: ResMut<PlayArea>) {
    let bounds = session.reference_space_bounds_rect(openxr::ReferenceSpaceType::STAGE).ok().flatten();
    play_area.0 = bounds.map(|b| Vec2::new(b.width, b.height));
    match play_area.0 {
        Some(area) => info!("the play area is {:.1} by {:.1} m", area.x, area.y),
        None => info!("the runtime gives no play area"),
    }
}

/// A controller entity per hand, its transform following the hand's grip pose.
fn spawn_hands(actions: Option<Res<XrActions>>, session: Res<OxrSession>, mut commands: Commands) {
    let Some(actions) = actions else { return };
    for (index, hand) in actions.hands.iter().enumerate() {
        match session.create_action_space(&hand.pose, openxr::Path::NULL, Isometry3d::IDENTITY) {
            Ok(space) => {
                let name = if hand.hand == Hand::Left { "left hand" } else { "right hand" };
                commands.spawn((Name::new(name), Controller { hand: hand.hand, ..default() }, XrHand(index), space));
            }
            Err(e) => error!("the {:?} controller cannot be followed: {e}", hand.hand),
        }
    }
}

/// The buttons and stick of each hand into its controller; says once when each hand is tracked.
fn read_buttons(
    actions: Option<Res<XrActions>>,
    session: Res<OxrSession>,
    mut controllers: Query<(&XrHand, &mut Controller, &Transform, &XrSpaceLocationFlags)>,
    mut tracked: Local<[bool; 2]>,
) {
    let Some(actions) = actions else { return };
    for (XrHand(index), mut controller, transform, flags) in &mut controllers {
        if !tracked[*index] && flags.position_tracked {
            tracked[*index] = true;
            info!("the {:?} controller is tracked, at {:.2?}", controller.hand, transform.translation);
        }
        let hand = &actions.hands[*index];
        let value =
            |action: &openxr::Action<f32>| action.state(&session, openxr::Path::NULL).map_or(0.0, |s| s.current_state);
        controller.trigger = value(&hand.trigger) > 0.5;
        controller.grip = value(&hand.grip) > 0.5;
        controller.stick = hand
            .stick
            .state(&session, openxr::Path::NULL)
            .map_or(Vec2::ZERO, |s| Vec2::new(s.current_state.x, s.current_state.y));
    }
}
