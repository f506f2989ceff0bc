//! Meshes a model as the finite-element solve does, solves it, and writes the CalculiX decks of
//! the same mesh (`mesh.inp` for the stresses, `buckle.inp` for the buckling factor) and
//! printready's own results (`printready.json`) into a folder, for `benches/peer/calculix.py`.
//! The model prints at its own size in millimetres.
//!
//!     cargo run -p printready-core --example calculix_deck -- MODEL FOLDER [ELEMENT_MM] [CELL_MM]
//!
//! ELEMENT_MM (default 1) is the element's side, a whole number of solid cells of CELL_MM
//! (default 0.5).

use printready_core::PrintProfile;
use printready_core::elasticity::{self, calculix, mesh::VoxelMesh};
use printready_core::io::import::{ImportOptions, load_path};
use printready_core::volume::solid::Solid;
use std::path::PathBuf;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [model, folder, rest @ ..] = args.as_slice() else {
        return Err("usage: calculix_deck MODEL FOLDER [ELEMENT_MM] [CELL_MM]".to_owned());
    };
    let number = |n: usize, default: f64| -> Result<f64, String> {
        rest.get(n).map_or(Ok(default), |s| s.parse().map_err(|e| format!("{s}: {e}")))
    };
    let (element_mm, cell_mm) = (number(0, 1.0)?, number(1, 0.5)?);
    let loaded = load_path(&PathBuf::from(model), &ImportOptions::default()).map_err(|e| e.to_string())?;
    let profile =
        PrintProfile { target_size_mm: loaded.model.opened_extent, solid_cell_mm: cell_mm, ..PrintProfile::default() };
    let solid = Solid::build(&loaded.model, &profile);
    let cells_per_side = (element_mm / cell_mm).round().max(1.0) as usize;
    let result = elasticity::analyse_mesh(VoxelMesh::new(&solid, cells_per_side), &profile);
    let folder = PathBuf::from(folder);
    std::fs::create_dir_all(&folder).map_err(|e| e.to_string())?;
    for (name, step) in [("mesh.inp", calculix::Step::Stresses), ("buckle.inp", calculix::Step::Buckling)] {
        std::fs::write(folder.join(name), calculix::deck(&result.mesh, &profile, step)).map_err(|e| e.to_string())?;
    }
    let json = serde_json::to_string(&calculix::results(&result, &profile)).map_err(|e| e.to_string())?;
    std::fs::write(folder.join("printready.json"), json).map_err(|e| e.to_string())?;
    eprintln!(
        "{} elements of {} mm, {} iterations, residual {:.1e}, weakest quoted safety factor {:?}, buckles at {:?}",
        result.mesh.elements.len(),
        result.mesh.side_mm,
        result.solution.iterations,
        result.solution.relative_residual,
        result.min_safety_factor(),
        result.buckling.as_ref().map(|b| b.load_factor)
    );
    Ok(())
}
