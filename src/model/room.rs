//! The headset's room (the simulator's too): the table and its height, the floor, the build plate,
//! where the world panel hangs and how big it is, the lights, and the model's start size and place.
//! It is the Bevy scene file [`ROOM_SCENE`] in the assets folder, in the reflected scene format
//! Bevy 0.19 loads from disk (`.scn.ron`; its BSN is written in code only): each entity holds one
//! piece, a component of this module. The file is read again whenever it changes (Bevy's file
//! watcher), so the room can be edited and seen at once. A piece left out is as [`Room::default`];
//! a file that is missing, does not parse or asks for something impossible is not taken: the room
//! stays as it was (the defaults at the start) and [`RoomFile::problem`] says what was wrong.

use super::current::Profile;
use super::placement::Workspace;
use crate::schedule::AppSystems;
use bevy::asset::AssetLoadFailedEvent;
use bevy::prelude::*;
use bevy::reflect::{FromReflect, PartialReflect, TypePath};
use bevy::world_serialization::DynamicWorld;
use std::fmt::Display;

/// The room's scene file, in the assets folder.
pub const ROOM_SCENE: &str = "scenes/headset.scn.ron";

pub fn plugin(app: &mut App) {
    app.register_type::<Table>()
        .register_type::<Floor>()
        .register_type::<BuildPlate>()
        .register_type::<PanelPlace>()
        .register_type::<ModelStart>()
        .register_type::<RoomLight>()
        .register_type::<Ambient>()
        .register_type::<Room>()
        .register_type::<PlayArea>()
        .init_resource::<Room>()
        .init_resource::<PlayArea>()
        .add_systems(Startup, load_room_file)
        .add_systems(Update, (take_room_file, start_workspace).chain().in_set(AppSystems::Change));
}

/// The table: its top's height above the floor, its size (across, front to back) and where its
/// centre stands on the floor (x, z; the user stands at the origin, looking along -z).
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Component, Default)]
pub struct Table {
    pub height_m: f32,
    pub top_m: Vec2,
    pub centre_m: Vec2,
}

impl Default for Table {
    fn default() -> Self {
        Table { height_m: 0.75, top_m: Vec2::new(1.4, 1.1), centre_m: Vec2::new(0.0, -0.6) }
    }
}

/// The floor: a square around the user, its sides.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Component, Default)]
pub struct Floor {
    pub size_m: Vec2,
}

impl Default for Floor {
    fn default() -> Self {
        Floor { size_m: Vec2::splat(4.0) }
    }
}

/// The build plate the model stands on, its side at print size.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Component, Default)]
pub struct BuildPlate {
    pub side_m: f32,
}

impl Default for BuildPlate {
    /// 25 cm: larger than any print the target size allows by default.
    fn default() -> Self {
        BuildPlate { side_m: 0.25 }
    }
}

/// Where the world panel hangs (its centre), the point it is turned to face, and its size.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Component, Default)]
pub struct PanelPlace {
    pub centre_m: Vec3,
    pub facing_m: Vec3,
    pub size_m: Vec2,
}

impl Default for PanelPlace {
    /// Left of the table, turned to the eyes of a user standing at the origin; 36 by 28.8 cm.
    fn default() -> Self {
        PanelPlace {
            centre_m: Vec3::new(-0.42, 1.0, -0.42),
            facing_m: Vec3::new(0.0, 1.5, 0.0),
            size_m: Vec2::new(0.36, 0.288),
        }
    }
}

impl PanelPlace {
    /// The panel's place in the world, its front (+Z) towards [`Self::facing_m`].
    pub fn transform(&self) -> Transform {
        Transform::from_translation(self.centre_m).looking_to(self.centre_m - self.facing_m, Vec3::Y)
    }
}

/// The model's start: how many times print size, and where on the table (from the top's centre,
/// x and z). Smaller where the play area is small: see [`Room::start_scale`].
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Component, Default)]
pub struct ModelStart {
    pub scale: f32,
    pub on_table_m: Vec2,
}

impl Default for ModelStart {
    /// Four times print size, so a 10 cm print is 40 cm across, in the middle of the table.
    fn default() -> Self {
        ModelStart { scale: 4.0, on_table_m: Vec2::ZERO }
    }
}

/// A light shining from a point towards another, as the sun does (every ray parallel).
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Component, Default)]
pub struct RoomLight {
    pub from_m: Vec3,
    pub towards_m: Vec3,
    pub illuminance_lux: f32,
    pub shadows: bool,
}

impl Default for RoomLight {
    /// From above, right and behind the user onto the table, casting the model's shadow on it.
    fn default() -> Self {
        RoomLight {
            from_m: Vec3::new(0.6, 2.5, 0.5),
            towards_m: Vec3::new(0.0, 0.75, -0.6),
            illuminance_lux: 3000.0,
            shadows: true,
        }
    }
}

/// The light from everywhere, so the model's sides away from the lights are not black.
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Component, Default)]
pub struct Ambient {
    pub brightness: f32,
}

impl Default for Ambient {
    fn default() -> Self {
        Ambient { brightness: 150.0 }
    }
}

/// The room now: the scene file's pieces, each left out as its default.
#[derive(Resource, Reflect, Clone, Debug, PartialEq)]
#[reflect(Resource)]
pub struct Room {
    pub table: Table,
    pub floor: Floor,
    pub plate: BuildPlate,
    pub panel: PanelPlace,
    pub model_start: ModelStart,
    pub lights: Vec<RoomLight>,
    pub ambient: Ambient,
}

impl Default for Room {
    fn default() -> Self {
        Room {
            table: Table::default(),
            floor: Floor::default(),
            plate: BuildPlate::default(),
            panel: PanelPlace::default(),
            model_start: ModelStart::default(),
            lights: vec![RoomLight::default()],
            ambient: Ambient::default(),
        }
    }
}

/// The most lights a room has: each directional light costs the headset a shadow pass.
const MOST_LIGHTS: usize = 4;
/// The most of the play area's shorter side the model takes at the start.
const PLAY_AREA_SHARE: f32 = 0.3;
/// The plate's thickness: the workspace's floor is this far above the table's top, so the plate
/// (a hair under the model) lies on the table.
const PLATE_THICKNESS_M: f32 = 0.002;

impl Room {
    /// The room in a scene: every entity's components, each a piece of the room, once each
    /// (lights up to [`MOST_LIGHTS`]); a `Name` is allowed, to say which piece is which.
    pub fn from_scene(scene: &DynamicWorld) -> Result<Room, String> {
        let mut pieces = Pieces::default();
        for entity in &scene.entities {
            for component in &entity.components {
                pieces.take(component.as_ref())?;
            }
        }
        let defaults = Room::default();
        let room = Room {
            table: pieces.table.unwrap_or(defaults.table),
            floor: pieces.floor.unwrap_or(defaults.floor),
            plate: pieces.plate.unwrap_or(defaults.plate),
            panel: pieces.panel.unwrap_or(defaults.panel),
            model_start: pieces.model_start.unwrap_or(defaults.model_start),
            lights: pieces.lights.unwrap_or(defaults.lights),
            ambient: pieces.ambient.unwrap_or(defaults.ambient),
        };
        room.check()?;
        Ok(room)
    }

    /// Whether every size and place is one a classroom can have.
    fn check(&self) -> Result<(), String> {
        let Room { table, floor, plate, panel, model_start, lights, ambient } = self;
        within("Table.height_m", table.height_m, 0.3, 1.5)?;
        within("Table.top_m", table.top_m.min_element(), 0.2, 3.0)?;
        within("Table.centre_m", table.centre_m.abs().max_element(), 0.0, 10.0)?;
        within("Floor.size_m", floor.size_m.min_element(), 1.0, 50.0)?;
        within("BuildPlate.side_m", plate.side_m, 0.05, 1.0)?;
        within("PanelPlace.size_m", panel.size_m.min_element(), 0.05, 3.0)?;
        within("PanelPlace.centre_m", panel.centre_m.abs().max_element(), 0.0, 10.0)?;
        if panel.centre_m.distance(panel.facing_m) < 0.05 || !panel.facing_m.is_finite() {
            return Err("PanelPlace.facing_m must be a point at least 5 cm from the panel's centre".to_owned());
        }
        within("ModelStart.scale", model_start.scale, 0.1, 20.0)?;
        within("ModelStart.on_table_m", model_start.on_table_m.abs().max_element(), 0.0, 10.0)?;
        for light in lights {
            within("RoomLight.illuminance_lux", light.illuminance_lux, 0.0, 200_000.0)?;
            if light.from_m.distance(light.towards_m) < 0.01 || !(light.from_m + light.towards_m).is_finite() {
                return Err("RoomLight.from_m and towards_m must be two points apart".to_owned());
            }
        }
        within("Ambient.brightness", ambient.brightness, 0.0, 10_000.0)
    }

    /// The model's scale at the start: [`ModelStart::scale`], or less so the model's longest side
    /// (`print_m` at print size) takes at most [`PLAY_AREA_SHARE`] of the play area's shorter side.
    pub fn start_scale(&self, print_m: f32, play_area: PlayArea) -> f32 {
        let fits = play_area.0.map_or(f32::INFINITY, |area| PLAY_AREA_SHARE * area.min_element() / print_m.max(1e-3));
        self.model_start.scale.min(fits)
    }

    /// Where the workspace starts: on the table, where [`ModelStart`] says, at [`Self::start_scale`].
    pub fn start_workspace(&self, print_m: f32, play_area: PlayArea) -> Workspace {
        let on = self.table.centre_m + self.model_start.on_table_m;
        let place = Vec3::new(on.x, self.table.height_m + PLATE_THICKNESS_M, on.y);
        Workspace(Transform::from_translation(place).with_scale(Vec3::splat(self.start_scale(print_m, play_area))))
    }
}

fn within(name: &str, value: f32, least: f32, most: f32) -> Result<(), String> {
    if (least..=most).contains(&value) {
        Ok(())
    } else {
        Err(format!("{name} must be between {least} and {most}, not {value}"))
    }
}

/// The pieces a scene has given so far.
#[derive(Default)]
struct Pieces {
    table: Option<Table>,
    floor: Option<Floor>,
    plate: Option<BuildPlate>,
    panel: Option<PanelPlace>,
    model_start: Option<ModelStart>,
    lights: Option<Vec<RoomLight>>,
    ambient: Option<Ambient>,
}

impl Pieces {
    fn take(&mut self, component: &dyn PartialReflect) -> Result<(), String> {
        let type_path = component.get_represented_type_info().map_or("?", |info| info.type_path());
        if type_path == Name::type_path() {
            return Ok(());
        }
        if let Some(light) = piece::<RoomLight>(component)? {
            let lights = self.lights.get_or_insert_with(Vec::new);
            lights.push(light);
            return if lights.len() > MOST_LIGHTS {
                Err(format!("a room has at most {MOST_LIGHTS} RoomLights"))
            } else {
                Ok(())
            };
        }
        once(&mut self.table, piece(component)?)?;
        once(&mut self.floor, piece(component)?)?;
        once(&mut self.plate, piece(component)?)?;
        once(&mut self.panel, piece(component)?)?;
        once(&mut self.model_start, piece(component)?)?;
        once(&mut self.ambient, piece(component)?)?;
        let known = [
            Table::type_path(),
            Floor::type_path(),
            BuildPlate::type_path(),
            PanelPlace::type_path(),
            ModelStart::type_path(),
            RoomLight::type_path(),
            Ambient::type_path(),
        ];
        if known.contains(&type_path) {
            Ok(())
        } else {
            let names: Vec<&str> = known.iter().map(|path| path.rsplit("::").next().unwrap_or(path)).collect();
            Err(format!("{type_path} is not a piece of the room (those are {})", names.join(", ")))
        }
    }
}

/// The component as `T`, if it is one.
fn piece<T: FromReflect + TypePath>(component: &dyn PartialReflect) -> Result<Option<T>, String> {
    if component.get_represented_type_info().map(|info| info.type_path()) != Some(T::type_path()) {
        return Ok(None);
    }
    T::from_reflect(component).map(Some).ok_or_else(|| format!("{} lacks a field", T::short_type_path()))
}

/// Keeps `found` in `slot`, unless the slot has one already: a room has one of each.
fn once<T: TypePath>(slot: &mut Option<T>, found: Option<T>) -> Result<(), String> {
    match (slot.is_some(), found) {
        (true, Some(_)) => Err(format!("a room has one {}", T::short_type_path())),
        (false, Some(found)) => {
            *slot = Some(found);
            Ok(())
        }
        (_, None) => Ok(()),
    }
}

/// The scene file, and what was wrong with it when it was last read, if anything.
#[derive(Resource)]
pub struct RoomFile {
    handle: Handle<DynamicWorld>,
    pub problem: Option<String>,
    /// The room has been read from the file at least once.
    pub read: bool,
}

/// The headset's play area (the stage's bounds, width and depth) once the runtime reports it.
#[derive(Resource, Reflect, Clone, Copy, Debug, Default, PartialEq)]
#[reflect(Resource)]
pub struct PlayArea(pub Option<Vec2>);

fn load_room_file(assets: Res<AssetServer>, mut commands: Commands) {
    commands.insert_resource(RoomFile { handle: assets.load(ROOM_SCENE), problem: None, read: false });
}

/// The room from the file each time it is loaded (at the start and after every change); a
/// problem with it is said and kept for the simulator's legend.
fn take_room_file(
    mut file: ResMut<RoomFile>,
    scenes: Res<Assets<DynamicWorld>>,
    mut loaded: MessageReader<AssetEvent<DynamicWorld>>,
    mut failed: MessageReader<AssetLoadFailedEvent<DynamicWorld>>,
    mut room: ResMut<Room>,
) {
    let id = file.handle.id();
    for failure in failed.read().filter(|f| f.id == id) {
        say(&mut file, &failure.error);
    }
    let changed = loaded.read().any(|e| e.is_loaded_with_dependencies(id) || e.is_modified(id));
    let Some(scene) = scenes.get(id).filter(|_| changed) else { return };
    match Room::from_scene(scene) {
        Ok(read) => {
            info!("{ROOM_SCENE}: the room is read");
            file.problem = None;
            file.read = true;
            room.set_if_neq(read);
        }
        Err(why) => say(&mut file, &why),
    }
}

fn say(file: &mut RoomFile, problem: &dyn Display) {
    let problem = format!("{ROOM_SCENE}: {problem}; the room stays as it was");
    error!("{problem}");
    file.problem = Some(problem);
}

/// Puts the workspace where the room starts it: at the start, when the table or the model's start
/// is changed in the file, and when the headset reports its play area. Otherwise it stays where
/// the user's grab left it.
fn start_workspace(
    room: Res<Room>,
    play_area: Res<PlayArea>,
    profile: Res<Profile>,
    mut workspace: ResMut<Workspace>,
    mut started: Local<Option<(Table, ModelStart, PlayArea)>>,
) {
    let now = (room.table, room.model_start, *play_area);
    if *started != Some(now) {
        *started = Some(now);
        *workspace = room.start_workspace(profile.0.target_size_mm as f32 / 1000.0, *play_area);
        info!("the model starts at {:.1} times print size", workspace.0.scale.x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_model_starts_at_four_times_print_size_unless_the_play_area_is_small() {
        let room = Room::default();
        assert_eq!(room.start_scale(0.1, PlayArea(None)), 4.0);
        assert_eq!(room.start_scale(0.1, PlayArea(Some(Vec2::new(3.0, 2.0)))), 4.0);
        // A 1 m by 1.5 m corner of a classroom: a 10 cm print starts 30 cm across, three times.
        assert!((room.start_scale(0.1, PlayArea(Some(Vec2::new(1.0, 1.5)))) - 3.0).abs() < 1e-6);
    }

    #[test]
    fn the_workspace_starts_on_the_table_where_the_model_start_says() {
        let mut room = Room::default();
        room.table.height_m = 0.9;
        room.model_start.on_table_m = Vec2::new(0.1, 0.05);
        let Workspace(start) = room.start_workspace(0.1, PlayArea(None));
        assert!(start.translation.abs_diff_eq(Vec3::new(0.1, 0.9 + PLATE_THICKNESS_M, -0.55), 1e-6));
        assert_eq!(start.scale, Vec3::splat(4.0));
    }

    #[test]
    fn an_impossible_room_is_refused_naming_the_field() {
        let mut room = Room::default();
        room.table.height_m = -1.0;
        assert_eq!(room.check().unwrap_err(), "Table.height_m must be between 0.3 and 1.5, not -1");
        room.table.height_m = 3.0;
        assert_eq!(room.check().unwrap_err(), "Table.height_m must be between 0.3 and 1.5, not 3");
        let mut room = Room::default();
        room.panel.facing_m = room.panel.centre_m;
        assert!(room.check().unwrap_err().starts_with("PanelPlace.facing_m"));
        let mut room = Room::default();
        room.model_start.scale = f32::NAN;
        assert!(room.check().unwrap_err().starts_with("ModelStart.scale"));
    }
}
