//! The JSON report of `check` (its schema is `schema/report.schema.json`) and its human summary.

use crate::analysis::balance::{self, Balance};
use crate::analysis::connectedness::{self, Connectedness};
use crate::analysis::strength::{self, Strength};
use crate::edit::corrections::Correction;
use crate::edit::suggestions::{self, Suggestion};
use crate::elasticity;
use crate::io::import::{ImportError, Loaded};
use crate::mesh::model::{Cleanup, Model};
use crate::parallel;
use crate::profile::PrintProfile;
use crate::timing::stage;
use crate::volume::solid::Solid;
use serde::Serialize;

/// Facts about the model as read and cleaned.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelFacts {
    /// What the clean-up on import found: triangles as read, duplicates, sheets and so on.
    #[serde(flatten)]
    pub cleanup: Cleanup,
    /// After welding, only those a triangle uses.
    pub vertices: usize,
    pub parts: usize,
    /// Model units, the file's own axes.
    pub bounds_min: [f64; 3],
    pub bounds_max: [f64; 3],
    /// Print size at the profile's target size, the file's own axes.
    pub size_mm: [f64; 3],
    pub closed: bool,
    pub boundary_edges: usize,
    pub nonmanifold_edges: usize,
}

impl ModelFacts {
    /// The first of its figures that is not a finite number, by its path in the report.
    pub fn first_non_finite(&self) -> Option<(String, f64)> {
        crate::finite::first_non_finite(self)
    }

    pub fn new(model: &Model, profile: &PrintProfile) -> Self {
        let topology = model.topology();
        let (lo, hi) = model.file_bounds();
        let scale = model.print_scale(profile.target_size_mm);
        ModelFacts {
            cleanup: model.cleanup,
            vertices: model.positions.len(),
            parts: model.parts.len(),
            bounds_min: lo.to_array(),
            bounds_max: hi.to_array(),
            size_mm: ((hi - lo) * scale).to_array(),
            closed: topology.closed,
            boundary_edges: topology.boundary_edges,
            nonmanifold_edges: topology.nonmanifold_edges,
        }
    }
}

/// Why a file could not be checked.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ErrorInfo {
    pub message: String,
    pub line: Option<usize>,
}

/// One model's entry in the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelReport {
    pub file: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelFacts>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub connectedness: Option<Connectedness>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub balance: Option<Balance>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub strength: Option<Strength>,
    /// With `check --suggest`: the suggested fixes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub suggestions: Option<Vec<SuggestionReport>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<ErrorInfo>,
    pub warnings: Vec<String>,
    /// Every analysis approves.
    pub approved: bool,
}

impl ModelReport {
    pub fn new(file: &str, loaded: &Result<Loaded, ImportError>, profile: &PrintProfile) -> Self {
        match loaded {
            Ok(loaded) => {
                let model = &loaded.model;
                // What needs no solid is measured while the solid is built and analysed; the
                // strength analysis's parts time themselves.
                let ((facts, surface), ((connectedness, balance, cuts), elasticity)) = parallel::join(
                    || (ModelFacts::new(model, profile), strength::SurfaceMeasures::measure(model, profile)),
                    || {
                        let solid = stage("solid", || Solid::build(model, profile));
                        // The print density, which balance, the loads and the finite elements weigh
                        // the cells by, and then the finite elements, while the pieces are found;
                        // then balance and the loads, which share nothing.
                        let (analysed, solved) = parallel::join(
                            || {
                                let connectedness =
                                    stage("connectedness", || connectedness::analyse(model, &solid, profile));
                                // Waits for the density (untimed) if it is still being worked out.
                                solid.print_density();
                                let (balance, cuts) = parallel::join(
                                    || stage("balance", || balance::analyse(model, &solid, profile)),
                                    || strength::section_loads(model, &solid, profile),
                                );
                                (connectedness, balance, cuts)
                            },
                            || {
                                stage("print density", || solid.print_density().len());
                                elasticity::analyse(&solid, profile)
                            },
                        );
                        // The cuts came in beside the solve: a region they found held up from
                        // both sides may need smaller elements.
                        let solved =
                            strength::solved_again_for_held(solved, &analysed.2.held_both_ways, &solid, profile);
                        (analysed, solved)
                    },
                );
                let strength = strength::from_parts(model, profile, surface, cuts, elasticity);
                ModelReport {
                    file: file.to_owned(),
                    model: Some(facts),
                    approved: connectedness.approved && balance.approved && strength.approved,
                    suggestions: None,
                    connectedness: Some(connectedness),
                    balance: Some(balance),
                    strength: Some(strength),
                    error: None,
                    warnings: loaded.warnings.iter().map(ToString::to_string).collect(),
                }
            }
            Err(e) => ModelReport {
                file: file.to_owned(),
                model: None,
                connectedness: None,
                balance: None,
                strength: None,
                suggestions: None,
                error: Some(ErrorInfo { message: e.problem.to_string(), line: e.line }),
                warnings: Vec::new(),
                approved: false,
            },
        }
    }

    /// The first figure of the report that is not a finite number, by its path (every number the
    /// report writes is walked): every figure should be one, whatever the model (the property
    /// tests and the fuzz targets check it).
    pub fn first_non_finite(&self) -> Option<(String, f64)> {
        crate::finite::first_non_finite(self)
    }

    /// Adds the suggested fixes for what the analyses rejected, and gives them (to be said in
    /// words).
    pub fn add_suggestions(&mut self, loaded: &Loaded, profile: &PrintProfile) -> Vec<Suggestion> {
        let (Some(c), Some(b), Some(s)) = (&self.connectedness, &self.balance, &self.strength) else {
            return Vec::new();
        };
        let model = &loaded.model;
        let scale = model.print_scale(profile.target_size_mm);
        let fixes = stage("suggestions", || suggestions::suggest(model, c, b, s, profile));
        self.suggestions = Some(fixes.iter().filter_map(|s| SuggestionReport::new(s, model, scale)).collect());
        fixes
    }
}

/// A suggested fix in the report: its kind, why, and its parameters in millimetres at print
/// scale in the file's axes.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SuggestionReport {
    Strut { reason: String, from_mm: [f64; 3], to_mm: [f64; 3], radius_mm: f64 },
    Pedestal { reason: String, height_mm: f64 },
    FlattenGround { reason: String, fraction: f64 },
    Thicken { reason: String, centre_mm: [f64; 3], radius_mm: f64, amount_mm: f64 },
}

impl SuggestionReport {
    /// The report of a suggested correction (deleting a component is never suggested).
    fn new(s: &Suggestion, model: &Model, scale: f64) -> Option<Self> {
        let mm = |p: glam::DVec3| crate::numbers::round_point(model.up.to_file(p * scale).to_array());
        let reason = s.reason.clone();
        match s.correction {
            Correction::AddStrut { from, to, radius } => {
                Some(SuggestionReport::Strut { reason, from_mm: mm(from), to_mm: mm(to), radius_mm: radius * scale })
            }
            Correction::AddPedestal { height } => {
                Some(SuggestionReport::Pedestal { reason, height_mm: height * scale })
            }
            Correction::FlattenGround { fraction } => Some(SuggestionReport::FlattenGround { reason, fraction }),
            Correction::Thicken { centre, radius, amount } => Some(SuggestionReport::Thicken {
                reason,
                centre_mm: mm(centre),
                radius_mm: radius * scale,
                amount_mm: amount * scale,
            }),
            Correction::DeleteComponent { .. } => None,
        }
    }
}

/// The whole `check --json` document.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CheckReport {
    pub models: Vec<ModelReport>,
}
