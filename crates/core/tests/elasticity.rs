//! The finite-element solve: its mesh, beam theory on a cantilever, and where stresses are quoted.
//! (`benches/peer/calculix.py` holds it against CalculiX on the same meshes.)

mod common;

use common::{corpus_dir, cuboid, load};
use printready_core::analysis::balance;
use printready_core::elasticity::element::CORNERS;
use printready_core::elasticity::mesh::{MESHED_ENOUGH, VoxelMesh};
use printready_core::elasticity::{self, QUOTED_FROM_SINGULAR_MM, Tolerances, body_force_n_mm3};
use printready_core::io::import::{ImportOptions, load_path};
use printready_core::volume::solid::Solid;
use printready_core::{Model, PrintProfile};
use std::path::Path;

fn shape(name: &str) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/shapes").join(format!("{name}.obj"));
    load_path(&path, &ImportOptions::default()).unwrap().model
}

/// At the model's own size, solid throughout, cells of 0.5 mm on the shapes' faces.
fn solid_profile(model: &Model) -> PrintProfile {
    PrintProfile { target_size_mm: model.opened_extent, infill: 1.0, solid_cell_mm: 0.5, ..PrintProfile::default() }
}

#[test]
fn the_mesh_of_boxes_on_whole_millimetres_is_their_volume() {
    let model = shape("cantilever");
    let solid = Solid::build(&model, &solid_profile(&model));
    // A 10 x 30 x 10 post and a 10 x 10 x 40 arm.
    assert_eq!(VoxelMesh::new(&solid, 2).elements.len(), 7000);
    assert_eq!(VoxelMesh::new(&solid, 1).elements.len(), 56_000);
    let within = VoxelMesh::within(&solid, 10_000);
    assert_eq!((within.side_mm, within.elements.len()), (1.0, 7000), "the finest mesh within 10,000 elements");
}

/// A 10.1 mm cube at the default profile (walls, skins, infill): its 0.4 mm cells fill 25 a side,
/// five elements of 2 mm, and the last cells reach 0.1 mm short of its far faces. Each element
/// weighs its cells as balance does, a cell on a side by its share of the model, so the solve's load
/// is the weight balance finds times the drop factor (to the milligram balance gives). Weighed as
/// whole cells, the load came out 5.6 % light: its walls are in the cells on its sides.
#[test]
fn the_solve_loads_the_mesh_with_the_weight_that_balance_finds() {
    let (model, profile) = load(&[cuboid([0.; 3], [10.1; 3])]);
    let solid = Solid::build(&model, &profile);
    let mesh = VoxelMesh::new(&solid, 5);
    assert_eq!((mesh.elements.len(), mesh.cells_kept), (125, 1.0));
    let load: f64 = -elasticity::nodal_forces(&mesh, &profile).iter().map(|f| f.y).sum::<f64>();
    let weight = balance::analyse(&model, &solid, &profile).mass_g * 1e-3 * 9.81 * profile.drop_factor;
    let milligram = 1e-6 * 9.81 * profile.drop_factor;
    assert!((load - weight).abs() < milligram, "a load of {load} N on a print weighing {weight} N");
}

#[test]
fn a_piece_not_joined_to_the_plate_is_left_out_of_the_mesh() {
    let (model, profile) =
        load(&[cuboid([0.0, 0.0, 0.0], [10.0, 10.0, 10.0]), cuboid([20.0, 5.0, 0.0], [4.0, 4.0, 4.0])]);
    let profile = PrintProfile { solid_cell_mm: 0.5, ..profile };
    let mesh = VoxelMesh::new(&Solid::build(&model, &profile), 2);
    assert_eq!((mesh.elements.len(), mesh.loose_elements), (1000, 64));
    assert_eq!(mesh.fixed.iter().filter(|&&f| f).count(), 11 * 11, "the block's base is held");
}

/// A slender cantilever: a 10 x 10 arm reaching 100 mm from the face (z = 10) of a 10 x 30 x 10
/// post, its axis at y = 25. Under its weight times the drop factor it bends as a beam: at a Gauss
/// point s from the root and y' above the axis, sigma_zz = M y' / I with M = w (100 - s)² / 2.
/// Away from the root and the free end (s from 20 to 60 mm, where the shear's correction to beam
/// theory is under half a percent) the solve agrees within 3 % at the points nearest the top and
/// bottom faces.
#[test]
fn a_cantilever_arm_meets_beam_theory_away_from_its_root() {
    let (model, profile) =
        load(&[cuboid([0.0, 0.0, 0.0], [10.0, 30.0, 10.0]), cuboid([0.0, 20.0, 10.0], [10.0, 10.0, 100.0])]);
    let profile = PrintProfile { infill: 1.0, solid_cell_mm: 0.5, ..profile };
    let result = elasticity::analyse_mesh(VoxelMesh::new(&Solid::build(&model, &profile), 2), &profile);
    assert!(result.converged(), "residual {}", result.solution.relative_residual);
    let mesh = &result.mesh;
    let w = body_force_n_mm3(&profile) * 100.0;
    let inertia = 1e4 / 12.0;
    let offset = mesh.side_mm / 2.0 / 3f64.sqrt();
    let mut compared = 0;
    for (e, stresses) in result.stresses.iter().enumerate() {
        for (p, stress) in stresses.iter().enumerate() {
            let at = mesh.centre(e) + glam::DVec3::from_array(CORNERS[p]) * offset;
            let (s, y) = (at.z - 10.0, at.y - 25.0);
            if !(20.0..=60.0).contains(&s) || y.abs() < 4.5 {
                continue;
            }
            let beam = w * (100.0 - s).powi(2) / 2.0 * y / inertia;
            assert!((stress[2] - beam).abs() <= 0.03 * beam.abs(), "{} MPa at {at}, beam theory {beam}", stress[2]);
            compared += 1;
        }
    }
    // 40 elements along, 10 across, top and bottom rows, four points each.
    assert_eq!(compared, 40 * 10 * 2 * 4);
}

/// A thin arm 2 mm deep, 2 or 10 mm wide (a beam, a wall), reaching 60 mm from the top of a
/// 10 x 30 x 10 post, its axis at y = 29: one element of 2 mm through its depth, or two of 1 mm.
/// The stress at the elements' corners on its top and bottom faces is the beam's there,
/// sigma_zz = M (±1) / I with M = w (60 - s)² / 2 at the element's middle s (an element bends at
/// one curvature along its length), within 3 % from s = 10 to 30 mm (nearer the free end the
/// shear's share of it grows); at the Gauss points of the one element deep it is 1/√3 of that,
/// which quoting them would miss.
#[test]
fn a_thin_arm_one_element_deep_carries_beam_theorys_stress_at_its_faces() {
    for width in [2.0, 10.0] {
        let arm = cuboid([5.0 - width / 2.0, 28.0, 10.0], [width, 2.0, 60.0]);
        let (model, profile) = load(&[cuboid([0.0, 0.0, 0.0], [10.0, 30.0, 10.0]), arm]);
        let profile = PrintProfile { infill: 1.0, solid_cell_mm: 0.5, ..profile };
        let solid = Solid::build(&model, &profile);
        let w = body_force_n_mm3(&profile) * width * 2.0;
        let inertia = width * 8.0 / 12.0;
        for cells in [4, 2] {
            let result = elasticity::analyse_mesh(VoxelMesh::new(&solid, cells), &profile);
            assert!(result.converged(), "residual {}", result.solution.relative_residual);
            let mesh = &result.mesh;
            let mut compared = 0;
            for e in 0..mesh.elements.len() {
                for (c, corner) in CORNERS.iter().enumerate() {
                    let at = mesh.centre(e) + glam::DVec3::from_array(*corner) * mesh.side_mm / 2.0;
                    let (s, y) = (mesh.centre(e).z - 10.0, at.y - 29.0);
                    if !(10.0..=30.0).contains(&s) || y.abs() < 0.99 {
                        continue;
                    }
                    let beam = w * (60.0 - s).powi(2) / 2.0 * y / inertia;
                    let stress = result.corner_stresses[e][c][2];
                    assert!((stress - beam).abs() <= 0.03 * beam.abs(), "{stress} MPa at {at}, beam theory {beam}");
                    if cells == 4 {
                        let gauss = result.stresses[e][c][2];
                        assert!(
                            (gauss - beam / 3f64.sqrt()).abs() <= 0.03 * beam.abs(),
                            "{gauss} MPa at a Gauss point"
                        );
                    }
                    compared += 1;
                }
            }
            // The elements whose middles are from 10 to 30 mm along, four corners on each face.
            let (along, across) = if cells == 4 { (10.0, width / 2.0) } else { (20.0, width) };
            assert_eq!(compared as f64, along * across * 2.0 * 4.0, "{width} mm wide, {cells} cells");
        }
    }
}

/// The cantilever shape's arm leaves the post's face (z = 10) flush with its top: its root's
/// lower edge (y = 20) is re-entrant, its upper (y = 30) is not. Near the root, from 4 mm under
/// the arm to its top, an element is quoted exactly when its corners are all 1.5 mm or more from
/// the lower edge, and the weakest quoted place is at the root.
#[test]
fn stresses_are_quoted_away_from_the_re_entrant_root() {
    let model = shape("cantilever");
    let profile = solid_profile(&model);
    let result = elasticity::analyse_mesh(VoxelMesh::new(&Solid::build(&model, &profile), 2), &profile);
    let mesh = &result.mesh;
    let mut unquoted = 0;
    for e in 0..mesh.elements.len() {
        let centre = mesh.centre(e);
        if centre.y < 16.0 || (centre.z - 10.0).abs() > 4.0 {
            continue;
        }
        let far = CORNERS.iter().all(|corner| {
            let at = centre + glam::DVec3::from_array(*corner) * mesh.side_mm / 2.0;
            glam::DVec2::new(at.y - 20.0, at.z - 10.0).length() >= QUOTED_FROM_SINGULAR_MM
        });
        assert_eq!(result.quoted[e], far, "{centre}");
        unquoted += usize::from(!far);
    }
    assert!(unquoted > 0);
    let at = mesh.centre(result.weakest().unwrap());
    assert!((at.z - 10.0).abs() < 3.0, "weakest at {at}");
}

/// The bunny at the default profile: its coarsest multigrid level has a vanishing pivot, which
/// once made the whole solve not a number.
#[test]
fn the_bunny_is_solved_at_every_budget() {
    let Some(corpus) = corpus_dir() else { return };
    let path = corpus.join("alecjacobson__common-3d-test-models/data/stanford-bunny.obj");
    let model = load_path(&path, &ImportOptions::default()).unwrap().model;
    for max_elements in [5_000, 40_000] {
        let profile = PrintProfile { max_elements, ..PrintProfile::default() };
        let result = elasticity::analyse(&Solid::build(&model, &profile), &profile).unwrap();
        assert!(result.converged(), "{max_elements}: residual {}", result.solution.relative_residual);
        assert!(result.min_safety_factor().is_some_and(f64::is_finite), "{max_elements}");
    }
}

/// A 4 x 4 post 100 mm tall, printed solid, under its own weight times the drop factor: a
/// uniform column fixed at its foot buckles when its weight reaches 7.837 E I / L² (Greenhill
/// 1881), about 20 times the drop load here. The solve's first mode within 2 %.
#[test]
fn a_post_under_its_own_weight_buckles_at_greenhills_load() {
    let (model, profile) = load(&[cuboid([0.0, 0.0, 0.0], [4.0, 100.0, 4.0])]);
    let profile = PrintProfile { infill: 1.0, solid_cell_mm: 0.5, ..profile };
    let result = elasticity::analyse_mesh(VoxelMesh::new(&Solid::build(&model, &profile), 2), &profile);
    let buckling = result.buckling.expect("the post is compressed");
    assert!(buckling.converged);
    let (inertia, length) = (4f64.powi(4) / 12.0, 100.0);
    let weight = body_force_n_mm3(&profile) * 16.0 * length;
    let greenhill = 7.837 * profile.youngs_modulus_mpa * inertia / length.powi(2) / weight;
    assert!((buckling.load_factor / greenhill - 1.0).abs() < 0.02, "{} against {greenhill}", buckling.load_factor);
    assert!(result.mesh.centre(buckling.element).y < 10.0, "it bends most at the foot");
}

/// The table shape's 2 x 2 leg, 60 mm tall, under a 40 x 4 x 40 top, printed solid: Euler's
/// column fixed at its foot, free at its head, its load (the top's weight times the drop factor,
/// and the leg's own as 0.315 of it at the head, Greenhill's share) acting through the top's
/// centre 2 mm above the leg (k L with cot(k L) = 2 k), buckles at about a quarter of the drop
/// load. The solve's first mode within 3 %, and the strength verdict
/// rejects the print for it.
#[test]
fn a_slender_table_leg_buckles_at_eulers_load_and_the_print_is_rejected() {
    let model = shape("table");
    let profile = solid_profile(&model);
    let solid = Solid::build(&model, &profile);
    let result = elasticity::analyse_mesh(VoxelMesh::new(&solid, 2), &profile);
    let buckling = result.buckling.as_ref().expect("the leg is compressed");
    assert!(buckling.converged);
    let (inertia, length, above) = (16.0 / 12.0, 60.0, 2.0);
    // cot(z) = z above / length, by Newton's method from pi / 2.
    let mut z = std::f64::consts::FRAC_PI_2;
    for _ in 0..20 {
        let f = z.cos() - above / length * z * z.sin();
        let df = -z.sin() - above / length * (z.sin() + z * z.cos());
        z -= f / df;
    }
    let euler = profile.youngs_modulus_mpa * inertia * (z / length).powi(2);
    let load = body_force_n_mm3(&profile) * (40.0 * 4.0 * 40.0 + 0.315 * 2.0 * 2.0 * length);
    assert!(
        (buckling.load_factor / (euler / load) - 1.0).abs() < 0.03,
        "{} against {}",
        buckling.load_factor,
        euler / load
    );

    let strength = printready_core::analysis::strength::analyse(&model, &solid, &profile);
    assert!(!strength.approved);
    match strength.deciding {
        Some(printready_core::analysis::strength::Deciding::Buckling(b)) => assert!(b.load_factor < 0.3, "{b:?}"),
        other => panic!("decided by {other:?}"),
    }
}

/// The table at its own size on the default profile's 0.4 mm cells: within 10,000 elements the
/// mesh (1.2 mm) holds 86 % of the solid, its 2 mm leg thinned, and the solve could not judge; the
/// coarsest finer mesh that holds 90 % (0.8 mm) is within twice the budget, so it is taken.
#[test]
fn a_slender_leg_the_budget_would_lose_gets_finer_elements_within_twice_the_budget() {
    let model = shape("table");
    let profile = PrintProfile { target_size_mm: model.opened_extent, ..PrintProfile::default() };
    let solid = Solid::build(&model, &profile);
    let within_budget = VoxelMesh::new(&solid, 3);
    assert!(within_budget.elements.len() <= 10_000 && within_budget.cells_kept < MESHED_ENOUGH);
    let mesh = VoxelMesh::within(&solid, 10_000);
    assert_eq!(mesh.cells_per_side, 2);
    assert!(mesh.elements.len() <= 20_000 && mesh.cells_kept >= MESHED_ENOUGH, "{}", mesh.cells_kept);
}

/// A sheet 100 mm wide and tall and 0.8 mm thick standing on its edge, printed solid, on the
/// default profile's 0.4 mm cells: within 10,000 elements the mesh (1.2 mm) holds nearly all of
/// it but draws it an element thick, half as thick again, and so 3.4 times as stiff in bending
/// (it buckled at 3.0 times the drop load); the coarsest finer mesh that draws it as it is
/// (0.8 mm) is within twice the budget, so it is taken. A sheet fixed at its foot buckles under
/// its own weight as Greenhill's column does, between the beam's 7.837 E I / L² and the plate's,
/// 1 / (1 - ν²) of it, here 0.80 to 0.91 times the drop load: the drop would buckle it, and the
/// print is rejected for it.
#[test]
fn a_thin_sheet_the_budget_would_draw_thicker_gets_finer_elements_and_buckles_at_greenhills_load() {
    let (width, height, thickness) = (100.0, 100.0, 0.8);
    let (model, profile) = load(&[cuboid([0.0, 0.0, 0.0], [width, height, thickness])]);
    let profile = PrintProfile { infill: 1.0, ..profile };
    let solid = Solid::build(&model, &profile);
    let within_budget = VoxelMesh::new(&solid, 3);
    assert!(within_budget.elements.len() <= 10_000 && within_budget.cells_drawn > 1.0 / MESHED_ENOUGH);
    let mesh = VoxelMesh::within(&solid, 10_000);
    assert_eq!(mesh.cells_per_side, 2);
    assert!(mesh.stands_for_the_solid(), "{} held, {} drawn", mesh.cells_kept, mesh.cells_drawn);

    let result = elasticity::analyse_mesh(mesh, &profile);
    let buckling = result.buckling.as_ref().expect("the sheet is compressed");
    assert!(buckling.converged);
    let weight = body_force_n_mm3(&profile) * width * height * thickness;
    let beam = 7.837 * profile.youngs_modulus_mpa * width * thickness.powi(3) / 12.0 / height.powi(2) / weight;
    let plate = beam / (1.0 - profile.poisson_ratio.powi(2));
    assert!(
        (0.95 * beam..1.05 * plate).contains(&buckling.load_factor),
        "{} against {beam} to {plate}",
        buckling.load_factor
    );

    let strength = printready_core::analysis::strength::analyse(&model, &solid, &profile);
    assert!(!strength.approved);
    match strength.deciding {
        Some(printready_core::analysis::strength::Deciding::Buckling(b)) => assert!(b.load_factor < 1.0, "{b:?}"),
        other => panic!("decided by {other:?}"),
    }
}

/// A sheet 100 mm square and 1.2 mm (three cells) thick with a 24 mm cube on it, printed solid:
/// within 1,400 elements the mesh (2.8 mm) loses the sheet, half of the solid, and no finer mesh
/// within twice the budget draws the sheet as thin as it is (the 1.2 mm one that does has 14,489
/// elements), so the solve takes the coarsest finer mesh that holds enough (2.4 mm): a sheet drawn
/// too thick is judged, where a sheet left out would not be.
#[test]
fn where_no_mesh_within_twice_the_budget_stands_for_the_solid_the_coarsest_that_holds_enough_is_taken() {
    let (model, profile) =
        load(&[cuboid([0.0, 0.0, 0.0], [100.0, 100.0, 1.2]), cuboid([0.0, 0.0, 0.0], [24.0, 24.0, 24.0])]);
    let profile = PrintProfile { infill: 1.0, ..profile };
    let solid = Solid::build(&model, &profile);
    let budget = 1_400;
    let within_budget = VoxelMesh::new(&solid, 7);
    assert!(within_budget.elements.len() <= budget && !within_budget.holds_enough(), "{}", within_budget.cells_kept);
    let drawn_as_it_is = VoxelMesh::new(&solid, 3);
    assert!(drawn_as_it_is.stands_for_the_solid() && drawn_as_it_is.elements.len() > 2 * budget);

    let mesh = VoxelMesh::within(&solid, budget);
    assert_eq!(mesh.cells_per_side, 6);
    assert!(
        mesh.holds_enough() && !mesh.stands_for_the_solid(),
        "{} held, {} drawn",
        mesh.cells_kept,
        mesh.cells_drawn
    );
}

/// The check's tolerances (the solve's residual 1e-4 of the load, the buckling search's 1e-2,
/// chosen on the corpus) against tighter ones (1e-6 and 1e-3), on the playground shape that
/// converges slowest (the plate) and the two whose buckling the peer script judges (the table and
/// the post): the weakest place's safety factor within 2e-5, the place one as weak in the tighter
/// solve (the plate's mirror elements tie), the judged buckling factors within 0.15 %. (The
/// plate's first mode, at the singular edges under it, which no mesh settles, moves 0.7 %: 653.5
/// against 649.0.)
#[test]
fn the_checks_tolerances_give_the_weakest_place_and_buckling_factor_that_tighter_ones_give() {
    for (name, buckling_judged) in [("plate", false), ("table", true), ("post", true)] {
        let model = shape(name);
        let profile = solid_profile(&model);
        let mesh = VoxelMesh::new(&Solid::build(&model, &profile), 2);
        let check = elasticity::analyse_mesh(mesh.clone(), &profile);
        let tight = elasticity::analyse_mesh_to(mesh, &profile, Tolerances { solve: 1e-6, buckling: 1e-3 });
        assert!(check.converged() && tight.solution.iterations > check.solution.iterations, "{name}");
        let (ours, tighter) = (check.min_safety_factor().unwrap(), tight.min_safety_factor().unwrap());
        assert!((ours - tighter).abs() <= 2e-5 * tighter, "{name}: safety {ours} against {tighter}");
        let there = tight.safety[check.weakest().unwrap()];
        assert!((there - tighter).abs() <= 2e-5 * tighter, "{name}: {there} at the weakest place, not {tighter}");
        let (ours, tighter) = (check.buckling.unwrap().load_factor, tight.buckling.unwrap().load_factor);
        assert!(
            !buckling_judged || (ours - tighter).abs() <= 1.5e-3 * tighter,
            "{name}: buckling {ours} against {tighter}"
        );
    }
}
