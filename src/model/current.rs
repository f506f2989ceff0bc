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

    /// Its bounds in the file's axes (as [`Model::file_bounds`]).
    pub fn file_bounds(&self) -> (DVec3, DVec3) {
        self.model.up.to_file_box(self.bounds)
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

/// A model about to become the current one, with its bounds worked out where it is made: the
/// load's and the edits' tasks make it in the background, so no frame goes over a million
/// triangles for them (restoring an autosave makes it in the frame, once).
#[derive(Clone, Debug)]
pub struct NextModel {
    model: Arc<Model>,
    bounds: (DVec3, DVec3),
}

impl NextModel {
    pub fn new(model: Model) -> Self {
        let bounds = model.bounds();
        NextModel { model: Arc::new(model), bounds }
    }

    pub fn model(&self) -> &Model {
        &self.model
    }

    pub fn bounds(&self) -> (DVec3, DVec3) {
        self.bounds
    }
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
    pub fn replace(&mut self, next: NextModel, path: PathBuf) {
        let revision = self.current.as_ref().map_or(0, |c| c.revision) + 1;
        let replaced =
            CurrentModel { model: next.model, bounds: next.bounds, revision, path, solid: SharedSolid::default() };
        match self.current.as_deref_mut() {
            Some(current) => *current = replaced,
            None => self.commands.insert_resource(replaced),
        }
        self.changed.write(ModelChanged { revision });
    }

    /// A new version of the current model (corrected, undone, restored) takes its place; false
    /// when there is no model.
    pub fn change(&mut self, next: NextModel) -> bool {
        let Some(path) = self.current.as_ref().map(|c| c.path.clone()) else { return false };
        self.replace(next, path);
        true
    }
}
