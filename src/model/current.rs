//! The model being worked on, its revision and the solid worked out from it. It has one owner:
//! [`ChangeModel`] is the only way it changes, and every change bumps the revision, drops the
//! solid of the old model and sends [`ModelChanged`], so no analysis keeps a stale result.

use super::source::SourceFile;
use bevy::ecs::system::SystemParam;
use bevy::math::DVec3;
use bevy::prelude::*;
use printready_core::volume::solid::Solid;
use printready_core::{Model, PrintProfile};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

pub(super) fn plugin(app: &mut App) {
    app.add_message::<ModelChanged>().add_message::<ModelOpened>().init_resource::<Profile>();
}

/// The print profile in force.
#[derive(Resource, Clone, Debug, Default)]
pub struct Profile(pub PrintProfile);

/// The model being worked on. `revision` increases with every change (across files too), so
/// analyses can drop results of a model that is no longer current.
#[derive(Resource, Clone, Debug)]
pub struct CurrentModel {
    /// Shared with the work in the background, so handing it over copies nothing.
    model: Arc<Model>,
    /// Its bounds, model units: worked out once a revision, not by each frame that needs them.
    bounds: (DVec3, DVec3),
    revision: u64,
    path: PathBuf,
    solid: SharedSolid,
}

impl CurrentModel {
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The model, for work in the background: shared, not copied.
    pub fn shared(&self) -> Arc<Model> {
        self.model.clone()
    }

    /// The model's axis-aligned bounds, model units, internal frame (as [`Model::bounds`]).
    pub fn bounds(&self) -> (DVec3, DVec3) {
        self.bounds
    }

    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The file it was opened from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The solid of this revision, built once by whichever analysis needs it first.
    pub fn solid(&self) -> &SharedSolid {
        &self.solid
    }
}

/// One solid per model revision, shared by the analyses running in the background: the first to
/// ask builds it, the others wait for it rather than build their own.
#[derive(Clone, Debug, Default)]
pub struct SharedSolid(Arc<OnceLock<Solid>>);

impl SharedSolid {
    pub fn get(&self, model: &Model, profile: &PrintProfile) -> &Solid {
        self.0.get_or_init(|| Solid::build(model, profile))
    }

    /// The solid, once an analysis has built it.
    pub fn built(&self) -> Option<&Solid> {
        self.0.get()
    }
}

/// Sent whenever [`CurrentModel`] changes.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelChanged {
    pub revision: u64,
}

/// Sent when a model file has been opened (before its [`ModelChanged`]): its history starts anew
/// and the view frames it.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct ModelOpened {
    pub path: PathBuf,
    /// Its size as shown, in metres.
    pub size: Vec3,
    /// The file as it was read.
    pub source: SourceFile,
}

/// The one way the current model changes.
#[derive(SystemParam)]
pub struct ChangeModel<'w, 's> {
    commands: Commands<'w, 's>,
    current: Option<ResMut<'w, CurrentModel>>,
    changed: MessageWriter<'w, ModelChanged>,
}

impl ChangeModel<'_, '_> {
    pub fn current(&self) -> Option<&CurrentModel> {
        self.current.as_deref()
    }

    /// A model read from `path` takes the current one's place.
    pub fn replace(&mut self, model: Model, path: PathBuf) {
        let revision = self.current.as_ref().map_or(0, |c| c.revision) + 1;
        let bounds = model.bounds();
        let replaced = CurrentModel { model: Arc::new(model), bounds, revision, path, solid: SharedSolid::default() };
        match self.current.as_deref_mut() {
            Some(current) => *current = replaced,
            None => self.commands.insert_resource(replaced),
        }
        self.changed.write(ModelChanged { revision });
    }

    /// Runs `edit` on the current model; when it says it changed the model, the change is made
    /// known. False when there is no model or nothing changed. (Work in the background that still
    /// holds the model keeps its own copy.)
    pub fn edit(&mut self, edit: impl FnOnce(&mut Model) -> bool) -> bool {
        let Some(current) = self.current.as_deref_mut() else { return false };
        if !edit(Arc::make_mut(&mut current.model)) {
            return false;
        }
        current.bounds = current.model.bounds();
        current.revision += 1;
        current.solid = SharedSolid::default();
        self.changed.write(ModelChanged { revision: current.revision });
        true
    }
}
