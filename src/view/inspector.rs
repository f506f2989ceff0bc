//! The simulator's world inspector (F1, or `--inspector` to start with it open): every entity
//! with a component of the app's (the controllers, the simulated head, the room's furniture, the
//! world panel, the model's view) with all their reflected components, the app's resources (the
//! workspace, the room, the hands picked) and the analyses' results, each number and switch
//! changeable live. bevy-inspector-egui is the ecosystem's inspector, but no release fits Bevy 0.19
//! with bevy_egui 0.42 (0.37 is built on bevy_egui 0.40, 0.38 on Bevy 0.20), so this is a small one
//! on Bevy's reflection, drawn in the window's own egui context.

use crate::input::desk::DeskTaken;
use crate::model::current::CurrentModel;
use crate::model::placement::ModelPlacement;
use crate::steps::balance::analysis::BalanceAnalysis;
use crate::steps::connectedness::ConnectednessAnalysis;
use crate::steps::strength::analysis::StrengthAnalysis;
use crate::text::lang::Texts;
use crate::text::words::{self, Medium};
use crate::view::camera::ViewCamera;
use bevy::ecs::component::ComponentId;
use bevy::ecs::resource::IsResource;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;
use bevy::reflect::{PartialReflect, ReflectMut, TypeRegistration, TypeRegistry};
use bevy_egui::{EguiContext, EguiSchedule, egui};

pub fn plugin(app: &mut App) {
    app.add_systems(Update, (give_the_window_an_egui_context, toggle_inspector))
        .add_systems(InspectorPass, show_inspector);
}

/// Where the inspector is drawn: the window's egui context (the primary one is the world panel's).
#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
struct InspectorPass;

/// The inspector is shown.
#[derive(Resource)]
pub struct InspectorOpen;

/// The app's types, the ones the inspector lists.
const APP_TYPES: &str = "printready::";

fn give_the_window_an_egui_context(
    cameras: Query<Entity, (With<ViewCamera>, Without<EguiContext>)>,
    mut commands: Commands,
) {
    for camera in &cameras {
        commands.entity(camera).insert((EguiContext::default(), EguiSchedule::new(InspectorPass)));
    }
}

fn toggle_inspector(keys: Option<Res<ButtonInput<KeyCode>>>, open: Option<Res<InspectorOpen>>, mut commands: Commands) {
    if keys.is_some_and(|keys| keys.just_pressed(KeyCode::F1)) {
        match open {
            Some(_) => commands.remove_resource::<InspectorOpen>(),
            None => commands.insert_resource(InspectorOpen),
        }
    }
}

/// The inspector, when open; whether it has the mouse or the keyboard, for the simulator.
fn show_inspector(world: &mut World) {
    let mut windows = world.query_filtered::<&mut EguiContext, With<ViewCamera>>();
    let Some(mut context) = windows.iter_mut(world).next() else { return };
    let context = context.get_mut().clone();
    if world.contains_resource::<InspectorOpen>() {
        draw_inspector(world, &context);
    }
    let taken = DeskTaken {
        pointer: context.is_pointer_over_egui() || context.egui_is_using_pointer(),
        keyboard: context.egui_wants_keyboard_input(),
    };
    world.resource_mut::<DeskTaken>().set_if_neq(taken);
}

fn draw_inspector(world: &mut World, context: &egui::Context) {
    let registry = world.resource::<AppTypeRegistry>().clone();
    let registry = registry.read();
    // At the right, under the simulator's legend, clear of the world panel on the left.
    let right = context.content_rect().right();
    egui::Window::new("Inspector").default_pos([right - 360.0, 230.0]).default_width(340.0).show(context, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| {
            let section = |name: &str| egui::CollapsingHeader::new(name).default_open(true);
            section("Analyses").show(ui, |ui| analyses(ui, world));
            section("Resources").show(ui, |ui| entities(ui, world, &registry, true));
            section("Entities").show(ui, |ui| entities(ui, world, &registry, false));
        });
    });
}

/// The analyses' results for the model shown, as the panel says them.
fn analyses(ui: &mut egui::Ui, world: &mut World) {
    let Some(revision) = world.get_resource::<CurrentModel>().map(CurrentModel::revision) else {
        ui.label("no model open");
        return;
    };
    let t = world.resource::<Texts>();
    let said = |done: Option<String>| done.unwrap_or_else(|| "working…".to_owned());
    let connectedness =
        world.resource::<ConnectednessAnalysis>().current(revision).map(|c| words::connectedness(t, c, Medium::Plain));
    let balance = world.resource::<BalanceAnalysis>().current(revision).map(|b| words::balance(t, b, Medium::Plain));
    let strength = world.resource::<StrengthAnalysis>().current(revision).map(|s| words::strength(t, s, Medium::Plain));
    ui.label(format!("revision {revision}"));
    ui.label(format!("Connectedness: {}", said(connectedness)));
    ui.label(format!("Balance: {}", said(balance)));
    ui.label(format!("Strength: {}", said(strength)));
    if let Some(placement) = world.get_resource::<ModelPlacement>() {
        ui.label(format!(
            "Placement: {:.4} m a model unit, at {:.3}",
            placement.scale, placement.transform.translation
        ));
    }
}

/// Every entity with a component of the app's (`resources`: those holding a resource, which Bevy
/// keeps on entities of their own), with all its reflected components, changeable.
fn entities(ui: &mut egui::Ui, world: &mut World, registry: &TypeRegistry, resources: bool) {
    for (entity, name, ids) in listed(world, registry, resources) {
        ui.collapsing(format!("{name} ({entity})"), |ui| {
            for id in ids {
                let Some((registration, reflect)) = reflected(world, registry, id) else { continue };
                let path = registration.type_info().type_path_table();
                if resources && !path.path().starts_with(APP_TYPES) {
                    continue;
                }
                let Some(mut component) = reflect.reflect_mut(world.entity_mut(entity)) else { continue };
                ui.collapsing(path.short_path(), |ui| {
                    if edit(ui, component.bypass_change_detection().as_partial_reflect_mut()) {
                        component.set_changed();
                    }
                });
            }
        });
    }
}

/// The entities the inspector lists, by name (its `Name`, else its first component of the app's),
/// each with its components.
fn listed(world: &World, registry: &TypeRegistry, resources: bool) -> Vec<(Entity, String, Vec<ComponentId>)> {
    let mut shown = Vec::new();
    for entity in world.iter_entities().filter(|e| e.contains::<IsResource>() == resources) {
        let ids: Vec<ComponentId> = entity.archetype().components().to_vec();
        let ours = ids.iter().filter_map(|&id| reflected(world, registry, id)).find_map(|(registration, _)| {
            let path = registration.type_info().type_path_table();
            path.path().starts_with(APP_TYPES).then(|| path.short_path().to_owned())
        });
        if let Some(ours) = ours {
            let name = entity.get::<Name>().map_or(ours, |name| name.to_string());
            shown.push((entity.id(), name, ids));
        }
    }
    shown.sort_by(|a, b| a.1.cmp(&b.1));
    shown
}

/// A component's type and its reflection, if it is reflected.
fn reflected<'r>(
    world: &World,
    registry: &'r TypeRegistry,
    id: ComponentId,
) -> Option<(&'r TypeRegistration, &'r ReflectComponent)> {
    let registration = registry.get(world.components().get_info(id)?.type_id()?)?;
    registration.data::<ReflectComponent>().map(|reflect| (registration, reflect))
}

/// A widget for `value` and, within, one for each of its fields; whether it was changed.
fn edit(ui: &mut egui::Ui, value: &mut dyn PartialReflect) -> bool {
    macro_rules! number {
        ($($kind:ty),*) => {$(
            if let Some(number) = value.try_downcast_mut::<$kind>() {
                return ui.add(egui::DragValue::new(number).speed(0.01)).changed();
            }
        )*};
    }
    number!(f32, f64, i32, u32, u64, usize, u8, u16);
    if let Some(switch) = value.try_downcast_mut::<bool>() {
        return ui.checkbox(switch, "").changed();
    }
    if let Some(rotation) = value.try_downcast_mut::<Quat>() {
        return edit_rotation(ui, rotation);
    }
    let mut changed = false;
    match value.reflect_mut() {
        ReflectMut::Struct(fields) => {
            for index in 0..fields.field_len() {
                let name = fields.name_at(index).unwrap_or("?").to_owned();
                if let Some(field) = fields.field_at_mut(index) {
                    changed |= labelled(ui, &name, field);
                }
            }
        }
        ReflectMut::TupleStruct(fields) => {
            for index in 0..fields.field_len() {
                if let Some(field) = fields.field_mut(index) {
                    changed |= labelled(ui, &index.to_string(), field);
                }
            }
        }
        ReflectMut::Tuple(fields) => {
            for index in 0..fields.field_len() {
                if let Some(field) = fields.field_mut(index) {
                    changed |= labelled(ui, &index.to_string(), field);
                }
            }
        }
        ReflectMut::List(items) => {
            for index in 0..items.len() {
                if let Some(item) = items.get_mut(index) {
                    changed |= labelled(ui, &index.to_string(), item);
                }
            }
        }
        ReflectMut::Enum(choice) => {
            ui.label(choice.variant_name().to_owned());
            for index in 0..choice.field_len() {
                let name = choice.name_at(index).map_or_else(|| index.to_string(), str::to_owned);
                if let Some(field) = choice.field_at_mut(index) {
                    changed |= labelled(ui, &name, field);
                }
            }
        }
        _ => {
            ui.label(format!("{value:?}"));
        }
    }
    changed
}

/// A field: its name beside a value of one number, above an indented one of several.
fn labelled(ui: &mut egui::Ui, name: &str, value: &mut dyn PartialReflect) -> bool {
    let simple = matches!(value.reflect_mut(), ReflectMut::Opaque(_));
    if simple {
        ui.horizontal(|ui| {
            ui.label(name);
            edit(ui, value)
        })
        .inner
    } else {
        ui.label(name);
        ui.indent(name, |ui| edit(ui, value)).inner
    }
}

/// A rotation as turns about y, x and z in degrees, the way a person thinks of one.
fn edit_rotation(ui: &mut egui::Ui, rotation: &mut Quat) -> bool {
    let (y, x, z) = rotation.to_euler(EulerRot::YXZ);
    let mut degrees = [y, x, z].map(f32::to_degrees);
    let changed = ui
        .horizontal(|ui| {
            let mut changed = false;
            for (name, angle) in ["yaw", "pitch", "roll"].iter().zip(&mut degrees) {
                ui.label(*name);
                changed |= ui.add(egui::DragValue::new(angle).speed(0.5).suffix("°")).changed();
            }
            changed
        })
        .inner;
    if changed {
        let [y, x, z] = degrees.map(f32::to_radians);
        *rotation = Quat::from_euler(EulerRot::YXZ, y, x, z);
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One frame of egui with `events`, `edit` on `value` at the top left; whether it changed it,
    /// and where its widget starts.
    fn frame(context: &egui::Context, events: Vec<egui::Event>, value: &mut dyn PartialReflect) -> (bool, egui::Pos2) {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(400.0, 300.0))),
            events,
            ..default()
        };
        let (mut changed, mut at) = (false, egui::Pos2::ZERO);
        let mut output = context.run_ui(input, |ui| {
            at = ui.cursor().min;
            changed = edit(ui, value);
        });
        // No renderer takes the font textures.
        output.textures_delta.clear();
        (changed, at)
    }

    fn button(pos: egui::Pos2, pressed: bool) -> egui::Event {
        egui::Event::PointerButton { pos, button: egui::PointerButton::Primary, pressed, modifiers: default() }
    }

    #[test]
    fn the_inspector_lists_the_hands_the_head_the_room_and_the_apps_resources() {
        let mut app = crate::headless_app(None);
        app.add_plugins((crate::input::simulator::plugin, crate::model::room::plugin, crate::view::room::plugin));
        app.update();
        app.update();
        let registry = app.world().resource::<AppTypeRegistry>().clone();
        let names = |resources| -> Vec<String> {
            listed(app.world(), &registry.read(), resources).into_iter().map(|(_, name, _)| name).collect()
        };
        let entities = names(false);
        for name in ["head", "left hand", "right hand", "table", "floor", "light"] {
            assert!(entities.iter().any(|n| n == name), "{name} in {entities:?}");
        }
        let resources = names(true);
        for name in ["Workspace", "Room", "Steered", "PlayArea"] {
            assert!(resources.iter().any(|n| n == name), "{name} in {resources:?}");
        }
    }

    #[test]
    fn a_switch_clicked_in_the_inspector_is_changed() {
        let context = egui::Context::default();
        let mut switch = false;
        let (_, at) = frame(&context, vec![], &mut switch);
        let on = at + egui::vec2(8.0, 8.0);
        frame(&context, vec![egui::Event::PointerMoved(on), button(on, true)], &mut switch);
        let (changed, _) = frame(&context, vec![button(on, false)], &mut switch);
        assert!(changed && switch);
    }

    #[test]
    fn a_number_dragged_in_the_inspector_is_changed() {
        let context = egui::Context::default();
        let mut number = 1.0_f32;
        let (_, at) = frame(&context, vec![], &mut number);
        let on = at + egui::vec2(10.0, 8.0);
        frame(&context, vec![egui::Event::PointerMoved(on), button(on, true)], &mut number);
        let dragged = on + egui::vec2(50.0, 0.0);
        let (changed, _) = frame(&context, vec![egui::Event::PointerMoved(dragged)], &mut number);
        frame(&context, vec![button(dragged, false)], &mut number);
        // Fifty points right at the inspector's 0.01 a point.
        assert!(changed && (number - 1.5).abs() < 1e-4, "{number}");
    }
}
