//! The voxel mesh as a CalculiX input deck, to hold the solve against an independent solver on the
//! same mesh, elements (C3D8I), material, loads and supports (`benches/peer/calculix.py`).
//!
//! Each element's weight times the drop factor is a gravity load of its own on a material of unit
//! density, so elements of different print density need no material each. CalculiX prints the
//! stresses at every Gauss point to its `.dat` file, or, for the buckling step, the first buckling
//! factor of the same load.

use super::mesh::VoxelMesh;
use super::{Elasticity, body_force_n_mm3, material};
use crate::profile::PrintProfile;
use std::fmt::Write;

/// What the deck asks CalculiX for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// The static solve: displacements and Gauss-point stresses.
    Stresses,
    /// The first buckling factor of the load ([`super::buckling`]).
    Buckling,
}

/// The deck for `mesh` under the profile's material, weight and drop factor: millimetres, newtons
/// and megapascals, internal Y-up frame (the build plate is y = lowest).
pub fn deck(mesh: &VoxelMesh, profile: &PrintProfile, step: Step) -> String {
    let mut out = String::from("*HEADING\nprintready voxel mesh\n*NODE, NSET=NALL\n");
    for n in 0..mesh.nodes.len() {
        let p = mesh.position(n);
        let _ = writeln!(out, "{}, {:.9}, {:.9}, {:.9}", n + 1, p.x, p.y, p.z);
    }
    out.push_str("*ELEMENT, TYPE=C3D8I, ELSET=EALL\n");
    for (e, corners) in mesh.corners.iter().enumerate() {
        let nodes: Vec<String> = corners.iter().map(|n| (n + 1).to_string()).collect();
        let _ = writeln!(out, "{}, {}", e + 1, nodes.join(", "));
    }
    out.push_str("*NSET, NSET=FIXED\n");
    let fixed: Vec<String> = (0..mesh.nodes.len()).filter(|&n| mesh.fixed[n]).map(|n| (n + 1).to_string()).collect();
    for line in fixed.chunks(8) {
        let _ = writeln!(out, "{}", line.join(", "));
    }
    let m = material(profile);
    let _ = write!(
        out,
        "*BOUNDARY\nFIXED, 1, 3\n*MATERIAL, NAME=PLA\n*ELASTIC\n{}, {}\n*DENSITY\n1.\n\
         *SOLID SECTION, ELSET=EALL, MATERIAL=PLA\n*STEP\n{}\n*DLOAD\n",
        m.youngs_modulus_mpa,
        m.poisson_ratio,
        match step {
            Step::Stresses => "*STATIC, SOLVER=SPOOLES",
            // Several: asked for one, its Lanczos iteration can miss the lowest.
            Step::Buckling => "*BUCKLE, SOLVER=SPOOLES\n6",
        }
    );
    let per_mm3 = body_force_n_mm3(profile);
    for (e, density) in mesh.density.iter().enumerate() {
        let _ = writeln!(out, "{}, GRAV, {:.12e}, 0., -1., 0.", e + 1, per_mm3 * density);
    }
    if step == Step::Stresses {
        out.push_str("*NODE PRINT, NSET=NALL\nU\n*EL PRINT, ELSET=EALL\nS\n");
    }
    out.push_str("*END STEP\n");
    out
}

/// What printready found on the same mesh, as JSON for the comparison: the strengths, each
/// element's centre, Gauss-point stresses, safety factor and whether it is quoted, and each node's
/// displacement.
pub fn results(result: &Elasticity, profile: &PrintProfile) -> serde_json::Value {
    let mesh = &result.mesh;
    serde_json::json!({
        "element_mm": mesh.side_mm,
        "strength_in_plane_mpa": profile.strength_in_plane_mpa,
        "strength_between_layers_mpa": profile.strength_between_layers_mpa,
        "iterations": result.solution.iterations,
        "relative_residual": result.solution.relative_residual,
        "min_safety_factor": result.min_safety_factor(),
        "weakest_mm": result.weakest().map(|e| mesh.centre(e).to_array()),
        "buckling_load_factor": result.buckling.as_ref().map(|b| b.load_factor),
        "elements": (0..mesh.elements.len()).map(|e| serde_json::json!({
            "centre_mm": mesh.centre(e).to_array(),
            "stresses_mpa": result.stresses[e],
            "safety_factor": result.safety[e],
            "quoted": result.quoted[e],
        })).collect::<Vec<_>>(),
        "displacements_mm": result.solution.at_node.iter().map(|u| u.to_array()).collect::<Vec<_>>(),
    })
}
