//! The balance test: the model dropped on a floor in Rapier at print scale (a 100 mm print
//! is 0.1 m, gravity 9.81 m/s²), so a child sees an unbalanced model fall over. The body is the
//! convex hull of the model as printed, its first layer flat (on a flat floor what a model stands
//! on is the convex hull of its contacts, so the hull tips exactly when and where the model does),
//! with the balance analysis's as-printed mass, centre of mass and inertia. Started from the
//! balance step; a replay drops it again, a nudge tilts a balanced model over its tipping edge by a
//! little less than its tipping angle, and closing puts the model back with no new analysis.
//! [`simulate`] runs the same physics without a window for `printready simulate`.

use super::analysis::BalanceAnalysis;
use crate::model::background::{AnalysisThreads, Background};
use crate::model::current::{CurrentModel, Profile};
use crate::model::mesh::ModelView;
use crate::model::placement::{ModelPlacement, Workspace, display_scale, on_the_floor};
use crate::schedule::AppSystems;
use crate::steps::step::Step;
use crate::third_party::rapier::{self, SUBSTEPS, step_seconds};
use bevy::ecs::system::SystemParam;
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy_rapier3d::prelude::{
    Collider, ColliderMassProperties, Friction, MassProperties, PhysicsSet, Restitution, RigidBody, TimestepMode,
    Velocity,
};
use printready_core::analysis::balance::Balance;
use printready_core::{Model, PrintProfile};

pub(super) fn plugin(app: &mut App) {
    app.add_plugins(physics)
        .add_message::<Simulate>()
        .init_resource::<Dropping>()
        .add_systems(
            Update,
            (drop_when_weighed.run_if(resource_exists::<DropWhenWeighed>), close_when_stale, run_requests, let_go)
                .chain()
                .in_set(AppSystems::Change),
        )
        .add_systems(Update, show_pose.run_if(resource_exists::<Fall>).in_set(AppSystems::Show));
}

/// Rapier and the measuring of the fall: what the app and `printready simulate` share.
pub fn physics(app: &mut App) {
    rapier::plugin(app);
    app.add_systems(PostUpdate, measure_fall.after(PhysicsSet::Writeback).run_if(resource_exists::<Fall>));
}

/// The simulated step `printready simulate` and the tests take: a sixtieth of a second.
pub const FIXED_STEP_S: f32 = 1.0 / 60.0;
/// Tilted further than this at the end, the model fell over: one that stands stays within a
/// degree, one that tips over its edge comes to rest on another part of itself, a few degrees
/// over at least (the loaded cantilever on its arm's end, 5.7 degrees).
const FELL_DEG: f32 = 2.0;
/// Slower than this (metres and radians a second), the model is still...
const STILL_M_S: f32 = 0.002;
const STILL_RAD_S: f32 = 0.05;
/// ...and still this long, it is at rest.
const REST_S: f32 = 0.25;
/// The balls at the foot's corners: a twentieth of a millimetre.
const FOOT_BALL_M: f32 = 0.00005;
/// PLA on a table.
const FRICTION: f32 = 0.5;

/// What the simulation drops: the model's hull at print size (metres, Y up, standing on the floor
/// at y = 0 as the model's placement puts it at the workspace's origin), its as-printed mass, centre
/// of mass and inertia, and the analysis's floor hull and tipping edge.
#[derive(Clone, Debug)]
pub struct DroppedModel {
    /// The convex hull of the model as printed.
    hull: Collider,
    mass_kg: f32,
    centre_of_mass: Vec3,
    /// About the centre of mass, kg m², the world's axes.
    inertia: Mat3,
    floor_hull: Vec<Vec3>,
    floor_hull_mm: Vec<[f64; 3]>,
    tip_edge: [Vec3; 2],
    tip_angle_deg: f32,
    /// From model units to the simulation's world.
    placed: Transform,
}

impl DroppedModel {
    /// The model as the balance analysis weighed it, or `None` when it has nothing to stand on.
    /// Its hull grows with the model: the app works it out in the background.
    pub fn new(model: &Model, balance: &Balance, profile: &PrintProfile) -> Option<DroppedModel> {
        let placed = on_the_floor(model, model.bounds(), profile);
        let units_per_mm = 1.0 / (1000.0 * f64::from(display_scale(model, profile)));
        let world =
            |mm: [f64; 3]| placed.transform_point((model.up.to_internal(DVec3::from(mm)) * units_per_mm).as_vec3());
        let points = printed_points(model, placed, profile.floor_tolerance_mm as f32 / 1000.0);
        // The file's axes in the world's: a metre along each, from the origin.
        let origin = world([0.0; 3]);
        let axes = Mat3::from_cols_array_2d(&[0, 1, 2].map(|i| {
            let mut metre = [0.0; 3];
            metre[i] = 1000.0;
            (world(metre) - origin).normalize().to_array()
        }));
        let inertia_file =
            Mat3::from_cols_array_2d(&balance.inertia_print.map(|row| row.map(|x| x as f32))).transpose();
        let usable = balance.mass_g > 0.0 && points.len() >= 4 && balance.floor_hull_mm.len() >= 2;
        if !usable {
            return None;
        }
        Some(DroppedModel {
            hull: Collider::convex_hull(&points)?,
            mass_kg: (balance.mass_g / 1000.0) as f32,
            centre_of_mass: world(balance.com_print_mm),
            inertia: axes * inertia_file * axes.transpose(),
            floor_hull: balance.floor_hull_mm.iter().map(|p| world(*p)).collect(),
            floor_hull_mm: balance.floor_hull_mm.clone(),
            tip_edge: balance.tip_edge_mm.map(world),
            tip_angle_deg: balance.tip_angle_deg as f32,
            placed,
        })
    }

    /// Where the body starts: standing as modelled, or nudged over its tipping edge by a little
    /// less than its tipping angle (a model that already falls is not nudged).
    fn start(&self, start: Start) -> Transform {
        let nudge = match start {
            Start::Upright => 0.0,
            Start::Nudged => (self.tip_angle_deg - (self.tip_angle_deg / 4.0).min(2.0)).max(0.0),
        };
        let [a, b] = self.tip_edge;
        let Ok(axis) = Dir3::new(b - a) else { return Transform::IDENTITY };
        // Of the two ways about the edge, the one that lifts the centre of mass towards it.
        let turned = |sign: f32| {
            Transform::from_translation(a)
                * Transform::from_rotation(Quat::from_axis_angle(*axis, sign * nudge.to_radians()))
                * Transform::from_translation(-a)
        };
        let beyond = |t: Transform| {
            let com = t.transform_point(self.centre_of_mass) - a;
            (com - axis.dot(com) * *axis).with_y(0.0).length()
        };
        [turned(1.0), turned(-1.0)].into_iter().min_by(|p, q| beyond(*p).total_cmp(&beyond(*q))).unwrap()
    }

    /// The floor hull's edge (index of its first corner) a fall along `direction` goes over: the
    /// one facing most that way.
    fn edge_facing(&self, direction: Vec3) -> usize {
        let n = self.floor_hull.len();
        let middle = self.floor_hull.iter().sum::<Vec3>() / n as f32;
        let facing = |i: usize| {
            let (a, b) = (self.floor_hull[i], self.floor_hull[(i + 1) % n]);
            let along = (b - a).normalize_or_zero();
            let mut out = Vec3::new(-along.z, 0.0, along.x);
            if out.dot((a + b) / 2.0 - middle) < 0.0 {
                out = -out;
            }
            out.dot(direction.with_y(0.0).normalize_or_zero())
        };
        (0..n).max_by(|&i, &j| facing(i).total_cmp(&facing(j))).unwrap_or(0)
    }
}

/// The model's corners at print size as printed: what lies within the floor tolerance of the
/// plate is the print's first layer, printed flat, so those corners, and where edges cross out of
/// the tolerance, lie on the floor. The hull's base is then the balance analysis's floor hull.
fn printed_points(model: &Model, placed: Transform, tolerance_m: f32) -> Vec<Vec3> {
    let at = |v: u32| placed.transform_point(model.positions[v as usize].as_vec3());
    let mut points: Vec<Vec3> = (0..model.positions.len() as u32).map(at).collect();
    for t in &model.triangles {
        for (a, b) in [(0, 1), (1, 2), (2, 0)].map(|(i, j)| (at(t.vertices[i]), at(t.vertices[j]))) {
            let (low, high) = if a.y < b.y { (a, b) } else { (b, a) };
            if low.y < tolerance_m && high.y > tolerance_m {
                points.push(low.lerp(high, (tolerance_m - low.y) / (high.y - low.y)));
            }
        }
    }
    for p in &mut points {
        if p.y <= tolerance_m {
            p.y = 0.0;
        }
    }
    points
}

/// How the model starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    Upright,
    Nudged,
}

/// What the panel asks of the simulation.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Simulate {
    /// Drop the current model (again: a replay), as it stands or nudged.
    Start(Start),
    /// Put the model back.
    Close,
}

/// A simulation under way: the body, the floor, and how the fall goes so far.
#[derive(Resource, Debug)]
pub struct Fall {
    pub drop: DroppedModel,
    pub start: Start,
    /// The model revision dropped.
    pub revision: u64,
    body: Entity,
    floor: Entity,
    pub elapsed_s: f32,
    /// How far it leaned at the start (a nudge), and leans now, in degrees.
    pub start_tilt_deg: f32,
    pub tilt_deg: f32,
    pub pose: Transform,
    still_since: Option<f32>,
}

impl Fall {
    /// Spawns the floor and the body and starts the clock.
    pub fn spawn(commands: &mut Commands, drop: DroppedModel, start: Start, revision: u64) -> Fall {
        // Rapier keeps at most four corners of a face in a contact, so a round foot (36 corners)
        // would stand on a part of itself only: a small ball at each corner of the floor hull
        // gives the contact all of them. The hull does the rest (tipping over, lying down).
        let hull = drop.hull.clone();
        let corners =
            drop.floor_hull.iter().map(|c| (*c + Vec3::Y * FOOT_BALL_M, Quat::IDENTITY, Collider::ball(FOOT_BALL_M)));
        let collider = Collider::compound(std::iter::once((Vec3::ZERO, Quat::IDENTITY, hull)).chain(corners).collect());
        let mass = MassProperties::from_rapier(bevy_rapier3d::rapier::dynamics::MassProperties::with_inertia_matrix(
            drop.centre_of_mass,
            drop.mass_kg,
            drop.inertia,
        ));
        let pose = drop.start(start);
        let floor = commands
            .spawn((
                RigidBody::Fixed,
                Collider::cuboid(5.0, 0.05, 5.0),
                Friction::coefficient(FRICTION),
                Transform::from_xyz(0.0, -0.05, 0.0),
            ))
            .id();
        let body = commands
            .spawn((
                RigidBody::Dynamic,
                collider,
                ColliderMassProperties::MassProperties(mass),
                Friction::coefficient(FRICTION),
                Restitution::coefficient(0.0),
                Velocity::zero(),
                pose,
            ))
            .id();
        let start_tilt_deg = tilt_deg(pose);
        Fall {
            drop,
            start,
            revision,
            body,
            floor,
            elapsed_s: 0.0,
            start_tilt_deg,
            tilt_deg: start_tilt_deg,
            pose,
            still_since: None,
        }
    }

    fn despawn(&self, commands: &mut Commands) {
        commands.entity(self.body).despawn();
        commands.entity(self.floor).despawn();
    }

    /// The model is tilted so far that it has fallen over.
    pub fn fell(&self) -> bool {
        self.tilt_deg > FELL_DEG
    }

    /// When the model came to rest, in simulated seconds, if it has.
    pub fn rest_seconds(&self) -> Option<f32> {
        self.still_since.filter(|since| self.elapsed_s - since >= REST_S)
    }

    /// The floor hull's edge it fell over (file axes, millimetres), if it fell.
    pub fn tip_edge_mm(&self) -> Option<[[f64; 3]; 2]> {
        self.fell().then(|| {
            let moved = self.pose.transform_point(self.drop.centre_of_mass) - self.drop.centre_of_mass;
            let i = self.drop.edge_facing(moved);
            let hull = &self.drop.floor_hull_mm;
            [hull[i], hull[(i + 1) % hull.len()]]
        })
    }
}

/// How far a pose leans from upright, in degrees.
fn tilt_deg(pose: Transform) -> f32 {
    (pose.rotation * Vec3::Y).angle_between(Vec3::Y).to_degrees()
}

fn measure_fall(
    mut fall: ResMut<Fall>,
    bodies: Query<(&Transform, &Velocity)>,
    mode: Res<TimestepMode>,
    time: Res<Time>,
) {
    let Ok((pose, velocity)) = bodies.get(fall.body) else { return };
    fall.elapsed_s += step_seconds(&mode, &time);
    fall.pose = *pose;
    fall.tilt_deg = tilt_deg(*pose);
    let still = velocity.linear.length() < STILL_M_S && velocity.angular.length() < STILL_RAD_S;
    fall.still_since = if still { Some(fall.still_since.unwrap_or(fall.elapsed_s)) } else { None };
}

/// The outcome of a simulation without a window.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub fell: bool,
    pub final_tilt_deg: f32,
    pub tip_edge_mm: Option<[[f64; 3]; 2]>,
    pub rest_seconds: Option<f32>,
    pub pose: Transform,
}

/// Drops the model for `seconds` of simulated time in fixed steps, with no window: the same
/// physics as the app, the same result every time.
pub fn simulate(drop: DroppedModel, start: Start, seconds: f32) -> Outcome {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, TransformPlugin, physics))
        .insert_resource(TimestepMode::Fixed { dt: FIXED_STEP_S, substeps: SUBSTEPS });
    app.finish();
    app.cleanup();
    app.update();
    let world = app.world_mut();
    let fall = Fall::spawn(&mut world.commands(), drop, start, 0);
    world.flush();
    world.insert_resource(fall);
    for _ in 0..(seconds / FIXED_STEP_S).round() as u32 {
        app.update();
    }
    let fall = app.world().resource::<Fall>();
    Outcome {
        fell: fall.fell(),
        final_tilt_deg: fall.tilt_deg,
        tip_edge_mm: fall.tip_edge_mm(),
        rest_seconds: fall.rest_seconds(),
        pose: fall.pose,
    }
}

/// Asks for the model to be dropped once the balance analysis has weighed it (`--simulate`).
#[derive(Resource)]
pub struct DropWhenWeighed;

/// The current model and what the balance analysis found of it.
#[derive(SystemParam)]
struct Weighed<'w> {
    current: Option<Res<'w, CurrentModel>>,
    analysis: Res<'w, BalanceAnalysis>,
    profile: Res<'w, Profile>,
}

impl Weighed<'_> {
    fn balance(&self) -> Option<(&CurrentModel, &Balance)> {
        let current = self.current.as_deref()?;
        Some((current, self.analysis.current(current.revision())?))
    }
}

fn drop_when_weighed(mut commands: Commands, weighed: Weighed, mut requests: MessageWriter<Simulate>) {
    if weighed.balance().is_some() {
        requests.write(Simulate::Start(Start::Upright));
        commands.remove_resource::<DropWhenWeighed>();
    }
}

/// Ends the simulation when the model it dropped is no longer the one shown, or the child has
/// left the balance step.
fn close_when_stale(
    mut commands: Commands,
    fall: Option<Res<Fall>>,
    step: Res<Step>,
    current: Option<Res<CurrentModel>>,
    mut requests: MessageWriter<Simulate>,
) {
    let Some(fall) = fall else { return };
    let stale = current.is_none_or(|c| c.revision() != fall.revision);
    if stale {
        // The model view is shown anew for the new revision: nothing to put back.
        fall.despawn(&mut commands);
        commands.remove_resource::<Fall>();
    } else if *step != Step::Balance {
        requests.write(Simulate::Close);
    }
}

/// The model being made ready to drop (its hull worked out) in the background, and how it starts.
pub type Dropping = Background<(Option<DroppedModel>, Start)>;

fn run_requests(
    mut commands: Commands,
    mut requests: MessageReader<Simulate>,
    (fall, mut dropping): (Option<Res<Fall>>, ResMut<Dropping>),
    (weighed, threads): (Weighed, Res<AnalysisThreads>),
    placement: Option<Res<ModelPlacement>>,
    mut views: Query<&mut Transform, With<ModelView>>,
) {
    let Some(request) = requests.read().last().copied() else { return };
    if let Some(fall) = &fall {
        fall.despawn(&mut commands);
        commands.remove_resource::<Fall>();
    }
    dropping.stop();
    match request {
        Simulate::Close => {
            if let Some(placement) = placement {
                for mut view in &mut views {
                    *view = placement.transform;
                }
            }
        }
        Simulate::Start(start) => {
            let Some((current, balance)) = weighed.balance() else { return };
            let (model, balance, profile) = (current.shared(), balance.clone(), weighed.profile.0.clone());
            dropping
                .start(current.revision(), *threads, move || (DroppedModel::new(&model, &balance, &profile), start));
        }
    }
}

/// Drops the model once it is ready, if it is still the current one.
fn let_go(mut commands: Commands, mut dropping: ResMut<Dropping>, current: Option<Res<CurrentModel>>) {
    let revision = current.map(|c| c.revision());
    if !dropping.finish(revision) {
        return;
    }
    match dropping.result.take() {
        Some((revision, (Some(drop), start))) => {
            let fall = Fall::spawn(&mut commands, drop, start, revision);
            commands.insert_resource(fall);
        }
        _ => warn!("the model has no hull to simulate"),
    }
}

/// The model where the body is, in the workspace.
fn show_pose(fall: Res<Fall>, workspace: Res<Workspace>, mut views: Query<&mut Transform, With<ModelView>>) {
    for mut view in &mut views {
        *view = workspace.0 * fall.pose * fall.drop.placed;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use printready_core::io::import::{ImportOptions, load_path};
    use printready_core::volume::solid::Solid;

    /// A bundled test model and the balance analysis's verdict on it.
    fn weighed(name: &str) -> (DroppedModel, Balance) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models").join(name);
        let model = load_path(&path, &ImportOptions::default()).unwrap().model;
        let profile = PrintProfile::default();
        let balance = printready_core::analysis::balance::analyse(&model, &Solid::build(&model, &profile), &profile);
        (DroppedModel::new(&model, &balance, &profile).expect("something to drop"), balance)
    }

    #[test]
    fn what_falls_in_the_analysis_falls_over_its_named_edge() {
        // The overhang's box reaches the floor first: turned about its foot's outer edge, the box's
        // far end (40 mm out, 20 mm up at file size) touches down at atan(20 / 40), and it rests
        // there as the print would. The tower lies down past 45 degrees.
        let overhang_rests_deg = (20.0f32 / 40.0).atan().to_degrees();
        for (name, lies_at_deg) in
            [("leaning-tower.obj", 45.0..=91.0), ("overhang.obj", overhang_rests_deg - 0.5..=overhang_rests_deg + 0.5)]
        {
            let (drop, balance) = weighed(name);
            let outcome = simulate(drop, Start::Upright, 3.0);
            assert!(balance.margin_mm < 0.0);
            assert!(outcome.fell && lies_at_deg.contains(&outcome.final_tilt_deg), "{name}: {outcome:?}");
            assert_eq!(outcome.tip_edge_mm.map(sorted), Some(sorted(balance.tip_edge_mm)), "{name}");
            assert!(outcome.rest_seconds.is_some(), "{name} comes to rest: {outcome:?}");
        }
    }

    #[test]
    fn what_stands_in_the_analysis_stays_within_a_degree() {
        for name in ["cube.obj", "slide.obj", "seesaw.obj"] {
            let (drop, balance) = weighed(name);
            let outcome = simulate(drop, Start::Upright, 3.0);
            assert!(balance.margin_mm > 0.0);
            assert!(!outcome.fell && outcome.final_tilt_deg < 1.0, "{name}: {outcome:?}");
            assert_eq!(outcome.tip_edge_mm, None);
        }
    }

    #[test]
    fn a_nudged_model_that_stands_rocks_back() {
        let (drop, balance) = weighed("seesaw.obj");
        let start = drop.start(Start::Nudged);
        let lean = tilt_deg(start);
        assert!((lean - (balance.tip_angle_deg as f32 - 2.0)).abs() < 0.01, "tilted {lean}");
        let outcome = simulate(drop, Start::Nudged, 3.0);
        assert!(outcome.final_tilt_deg < 1.0, "{outcome:?}");
    }

    #[test]
    fn the_same_drop_twice_ends_in_the_same_pose() {
        let (drop, _) = weighed("leaning-tower.obj");
        let first = simulate(drop.clone(), Start::Upright, 1.5);
        assert_eq!(first, simulate(drop, Start::Upright, 1.5));
    }

    /// Every corpus model the balance analysis finds a floor for falls in the simulation exactly
    /// when its stability margin is negative, but one: a 0.9 mm plate standing 100 mm tall on its
    /// edge with its centre of mass 0.4 mm inside (a tipping angle of 0.46 degrees). In exact
    /// arithmetic it stands; in Rapier the settling of the contact tips it, as a breath would tip
    /// the print. The analysis rejects it either way (under the 5-degree minimum).
    #[test]
    fn falls_exactly_when_the_analysis_margin_is_negative_on_the_corpus() {
        const KNIFE_EDGE: &str = "mikedh__trimesh/models/1002_tray_bottom.STL";
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/corpus");
        let Ok(expected) = std::fs::read_to_string(dir.join("expected.json")) else {
            assert!(std::env::var("CI").is_err(), "corpus missing at {} under CI", dir.display());
            return eprintln!("corpus absent at {}: the simulation's corpus test skipped", dir.display());
        };
        let expected: serde_json::Value = serde_json::from_str(&expected).unwrap();
        let profile = PrintProfile::default();
        let (mut agree, mut disagree) = (0, Vec::new());
        for (name, facts) in expected["models"].as_object().unwrap() {
            let up = facts["up"].as_str().unwrap().parse().unwrap();
            let Ok(loaded) = load_path(&dir.join(name), &ImportOptions { up: Some(up) }) else { continue };
            let model = loaded.model;
            let balance =
                printready_core::analysis::balance::analyse(&model, &Solid::build(&model, &profile), &profile);
            let Some(outcome) = DroppedModel::new(&model, &balance, &profile).map(|d| simulate(d, Start::Upright, 3.0))
            else {
                continue;
            };
            if outcome.fell == (balance.margin_mm < 0.0) {
                agree += 1;
            } else {
                disagree.push((name.clone(), balance.margin_mm, balance.tip_angle_deg, outcome.final_tilt_deg));
            }
        }
        eprintln!("the simulation agrees with the analysis on {agree} corpus models; not on {disagree:?}");
        assert!(agree >= 75, "most of the corpus is simulated: {agree}");
        assert!(disagree.iter().all(|(name, _, tip, _)| name == KNIFE_EDGE && *tip < 1.0), "{disagree:?}");
    }

    fn sorted(mut edge: [[f64; 3]; 2]) -> [[f64; 3]; 2] {
        edge.sort_by(|a, b| a.partial_cmp(b).unwrap());
        edge
    }
}
