//! The print profile: printer, slicer settings and material, loadable from TOML.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// How the model will be printed. Every field has a default (PLA on a 0.4 mm nozzle), so a TOML
/// file names only what differs; an unknown key is an error that names it.
///
/// ```
/// use printready_core::PrintProfile;
/// let p = PrintProfile::from_toml("target_size_mm = 150\ninfill = 0.15").unwrap();
/// assert_eq!(p.target_size_mm, 150.0);
/// assert_eq!(p.nozzle_mm, 0.4);
/// assert!(PrintProfile::from_toml("nozle_mm = 0.6").unwrap_err().to_string().contains("nozle_mm"));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PrintProfile {
    /// Longest side of the print, as the thesis printed.
    pub target_size_mm: f64,
    pub nozzle_mm: f64,
    pub line_width_mm: f64,
    pub layer_height_mm: f64,
    /// Wall loops.
    pub perimeters: u32,
    /// Solid layers at the top and at the bottom.
    pub top_bottom_layers: u32,
    /// Infill as a fraction of the inside, 0..1.
    pub infill: f64,
    /// PLA: 1.24 g/cm3 (NatureWorks Ingeo 3D850 technical data sheet).
    pub density_g_cm3: f64,
    /// Tensile strength along the printed lines. PLA printed flat, about 50 MPa (Song et al. 2017,
    /// "Measurements of the mechanical response of unidirectional 3D-printed PLA", Materials & Design).
    pub strength_in_plane_mpa: f64,
    /// Tensile strength across layers, the weak direction: about half the in-plane value for PLA
    /// in the same study, taken as 25 MPa.
    pub strength_between_layers_mpa: f64,
    /// A model is balanced when it must be tilted at least this much to fall.
    pub min_tip_angle_deg: f64,
    /// How many times its own weight each hanging part must carry: the peak deceleration, in g, of
    /// a drop from table height. Falling 750 mm the print reaches 3.8 m/s; on a hard floor it stops
    /// within the few millimetres its corner crushes and its parts flex, taken as 5 mm, so the
    /// deceleration is 750 / 5 = 150 times gravity. An estimate, not a measurement: lower it for
    /// prints that are only handled, raise it for a floor of stone.
    pub drop_factor: f64,
    /// Spacing of the planes the strength analysis cuts along each axis, before it refines
    /// around the weakest place.
    pub section_spacing_mm: f64,
    /// Points this close to the lowest point touch the build plate (about three layers).
    pub floor_tolerance_mm: f64,
    /// Cell of the solid at print scale: one nozzle width, the printer forms nothing finer.
    pub solid_cell_mm: f64,
    /// Cap on the solid's cells; a larger model gets coarser cells.
    pub max_solid_cells: u64,
    /// PLA's stiffness: about 3.5 GPa, and Poisson's ratio about 0.35 (typical of PLA data
    /// sheets). Under its own weight on a fixed base a model's stresses hardly depend on them.
    pub youngs_modulus_mpa: f64,
    pub poisson_ratio: f64,
    /// Budget of the finite-element solve's elements; a larger model gets coarser elements. Where
    /// the mesh within it would hold under 90 % of the solid (a slender leg lost between
    /// elements), up to twice as many.
    pub max_elements: usize,
    /// Where the app looks for the class's models, instead of Blocks' usual save folders.
    pub models_dir: Option<PathBuf>,
}

impl Default for PrintProfile {
    fn default() -> Self {
        Self {
            target_size_mm: 100.0,
            nozzle_mm: 0.4,
            line_width_mm: 0.45,
            layer_height_mm: 0.15,
            perimeters: 2,
            top_bottom_layers: 4,
            infill: 0.2,
            density_g_cm3: 1.24,
            strength_in_plane_mpa: 50.0,
            strength_between_layers_mpa: 25.0,
            min_tip_angle_deg: 5.0,
            drop_factor: 150.0,
            section_spacing_mm: 2.0,
            floor_tolerance_mm: 0.5,
            solid_cell_mm: 0.4,
            max_solid_cells: 16_000_000,
            youngs_modulus_mpa: 3500.0,
            poisson_ratio: 0.35,
            max_elements: 10_000,
            models_dir: None,
        }
    }
}

/// The most cells a profile may ask of the solid: 64 million took 2.5 GB in `check` (16 million,
/// the default, 0.67 GB), as much as a school laptop can spare.
const MAX_SOLID_CELLS: u64 = 64_000_000;
/// The fewest: a solid ten cells across. Fewer than 27 cannot be had at all (the grid keeps an
/// empty cell on each side), and the cell would grow without end.
const MIN_SOLID_CELLS: u64 = 1_000;

/// The fewest and most elements of the finite-element solve: a mesh too coarse to bend, and the
/// most it solves in minutes.
const MIN_ELEMENTS: usize = 100;
const MAX_ELEMENTS: usize = 2_000_000;

/// A profile that could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ProfileError {
    #[error("cannot read profile {path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("profile {path}: {message}")]
    Invalid { path: String, message: String },
}

impl PrintProfile {
    /// The thinnest wall or smallest piece that prints: two lines of the nozzle side by side.
    pub fn min_feature_mm(&self) -> f64 {
        2.0 * self.nozzle_mm
    }

    /// Parses a TOML profile and checks that its values make sense.
    pub fn from_toml(text: &str) -> Result<Self, String> {
        let profile: PrintProfile = toml::from_str(text).map_err(|e| e.to_string().trim_end().to_owned())?;
        profile.validate()?;
        Ok(profile)
    }

    pub fn load(path: &Path) -> Result<Self, ProfileError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ProfileError::Io { path: name.clone(), source })?;
        Self::from_toml(&text).map_err(|message| ProfileError::Invalid { path: name, message })
    }

    /// Checks that every value lies in its range (a profile changed after loading, as by
    /// `--size-mm`, is checked again).
    pub fn validate(&self) -> Result<(), String> {
        // What printers and materials have, with room to spare. Beyond, the figures overflow or
        // the analyses do not end: a target of 1e308 mm has an infinite volume, a strength of
        // 1e-308 MPa a safety factor of 0/0; with a nozzle of 1e300 mm the erosion that finds
        // necks ran past a minute.
        let ranges = [
            ("target_size_mm", self.target_size_mm, (1.0, 2000.0)),
            ("nozzle_mm", self.nozzle_mm, (0.05, 5.0)),
            ("line_width_mm", self.line_width_mm, (0.05, 10.0)),
            ("layer_height_mm", self.layer_height_mm, (0.01, 5.0)),
            ("density_g_cm3", self.density_g_cm3, (0.01, 25.0)),
            ("strength_in_plane_mpa", self.strength_in_plane_mpa, (0.01, 10_000.0)),
            ("strength_between_layers_mpa", self.strength_between_layers_mpa, (0.01, 10_000.0)),
            ("solid_cell_mm", self.solid_cell_mm, (0.01, 100.0)),
            ("drop_factor", self.drop_factor, (0.01, 100_000.0)),
            ("section_spacing_mm", self.section_spacing_mm, (0.01, 1000.0)),
            ("floor_tolerance_mm", self.floor_tolerance_mm, (0.0, 100.0)),
            ("youngs_modulus_mpa", self.youngs_modulus_mpa, (1.0, 1e6)),
            // Beyond a half the material would not resist a change of volume.
            ("poisson_ratio", self.poisson_ratio, (0.0, 0.49)),
        ];
        for (name, value, (lo, hi)) in ranges {
            if !(lo..=hi).contains(&value) {
                return Err(format!("{name} must be from {lo} to {hi}, not {value}"));
            }
        }
        for (name, value) in [("perimeters", self.perimeters), ("top_bottom_layers", self.top_bottom_layers)] {
            if value > 1000 {
                return Err(format!("{name} must be from 0 to 1000, not {value}"));
            }
        }
        if !(0.0..=1.0).contains(&self.infill) {
            return Err(format!("infill is a fraction from 0 to 1, not {}", self.infill));
        }
        if !(0.0..90.0).contains(&self.min_tip_angle_deg) {
            return Err(format!("min_tip_angle_deg must be from 0 to 90, not {}", self.min_tip_angle_deg));
        }
        if !(MIN_SOLID_CELLS..=MAX_SOLID_CELLS).contains(&self.max_solid_cells) {
            return Err(format!(
                "max_solid_cells must be from {MIN_SOLID_CELLS} (ten cells across) to {MAX_SOLID_CELLS} (the analyses take about 40 bytes a cell), not {}",
                self.max_solid_cells
            ));
        }
        if !(MIN_ELEMENTS..=MAX_ELEMENTS).contains(&self.max_elements) {
            return Err(format!(
                "max_elements must be from {MIN_ELEMENTS} to {MAX_ELEMENTS}, not {}",
                self.max_elements
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_toml_is_the_default() {
        assert_eq!(PrintProfile::from_toml("").unwrap(), PrintProfile::default());
    }

    #[test]
    fn shipped_default_profile_matches_the_code() {
        let shipped = include_str!("../../../assets/profiles/pla-0.4mm.toml");
        assert_eq!(PrintProfile::from_toml(shipped).unwrap(), PrintProfile::default());
    }

    #[test]
    fn bad_values_are_named() {
        let err = PrintProfile::from_toml("infill = 1.5").unwrap_err();
        assert!(err.contains("infill"), "{err}");
        let err = PrintProfile::from_toml("target_size_mm = -3").unwrap_err();
        assert!(err.contains("target_size_mm must be from 1 to 2000, not -3"), "{err}");
        // Extremes whose figures overflowed (found by the profile fuzz target's checks).
        for extreme in [
            "target_size_mm = 1e308",
            "density_g_cm3 = 1e308",
            "strength_in_plane_mpa = 1e-308",
            "nozzle_mm = 1e300",
            "solid_cell_mm = 1e-300",
            "floor_tolerance_mm = nan",
        ] {
            let err = PrintProfile::from_toml(extreme).unwrap_err();
            assert!(err.starts_with(extreme.split(' ').next().unwrap()), "{extreme}: {err}");
        }
        let err = PrintProfile::from_toml("perimeters = \"two\"").unwrap_err();
        assert!(err.contains("perimeters") || err.contains("integer"), "{err}");
        // A cap the analyses could not allocate (an abort, not a panic, when memory runs out).
        let err = PrintProfile::from_toml("max_solid_cells = 1000000000000").unwrap_err();
        assert!(err.contains("max_solid_cells must be from 1000 (ten cells across) to 64000000"), "{err}");
        // Too few for a grid at all: the cell grew to infinity (a fuzzer's find).
        let err = PrintProfile::from_toml("max_solid_cells = 8").unwrap_err();
        assert!(err.starts_with("max_solid_cells must be from 1000"), "{err}");
    }
}
