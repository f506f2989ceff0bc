//! Strength: section loads against beam theory, thin walls, and the thesis's baseline detector.

mod common;

use common::{blocks_obj, cuboid, load};
use printready_core::analysis::strength::{self, SectionLoad};
use printready_core::analysis::thesis_weakness;
use printready_core::elasticity;
use printready_core::io::import::{ImportOptions, Loaded, load_bytes, load_path};
use printready_core::report::ModelReport;
use printready_core::volume::solid::Solid;
use printready_core::{Model, PrintProfile};
use std::f64::consts::TAU;
use std::path::Path;

const G_PER_MM3: f64 = 1.24e-3;

fn asset(name: &str) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/models").join(name);
    load_path(&path, &ImportOptions::default()).unwrap().model
}

/// Prints at the model's own size, solid throughout (so its weight is its volume times the
/// density), with cells of 0.5 mm that put every face of the test models on a cell boundary.
fn solid_profile(model: &Model) -> PrintProfile {
    PrintProfile { target_size_mm: model.opened_extent, infill: 1.0, solid_cell_mm: 0.5, ..PrintProfile::default() }
}

fn loads(model: &Model, profile: &PrintProfile) -> Vec<SectionLoad> {
    let solid = Solid::build(model, profile);
    let mut loads = strength::section_loads(model, &solid, profile).loads;
    loads.sort_by(|a, b| a.safety_factor.total_cmp(&b.safety_factor));
    loads
}

fn weight_n(volume_mm3: f64, profile: &PrintProfile) -> f64 {
    volume_mm3 * G_PER_MM3 * 1e-3 * 9.81 * profile.drop_factor
}

/// The load on the arm's root: the cut along z at 40 mm looking toward the arm.
fn at_root(loads: &[SectionLoad]) -> &SectionLoad {
    loads.iter().find(|l| l.cut.axis == 2 && (l.cut.offset - 40.0).abs() < 1e-6 && l.cut.side.sign() > 0.0).unwrap()
}

fn close(actual: f64, expected: f64, tolerance: f64) -> bool {
    (actual - expected).abs() <= tolerance * expected.abs()
}

#[test]
fn a_square_cantilever_under_its_own_weight_meets_the_beam_formula_at_its_root() {
    let model = asset("cantilever.obj");
    let profile = solid_profile(&model);
    let loads = loads(&model, &profile);
    let root = at_root(&loads);
    // sigma = M c / I with M = W L / 2, c = 5, I = 10^4 / 12.
    let expected = weight_n(10.0 * 10.0 * 80.0, &profile) * 40.0 * 5.0 / (1e4 / 12.0);
    assert!(close(root.stress_mpa, expected, 0.02), "{} MPa at the root, beam formula {expected}", root.stress_mpa);
    assert!((loads[0].centroid_mm.z - 40.0).abs() < 1e-6, "the weakest section is at {:?}", loads[0].cut);
    assert!((root.area_mm2 - 100.0).abs() < 1e-9);
}

#[test]
fn a_loaded_square_cantilever_meets_the_beam_formula_at_its_root() {
    let model = asset("cantilever-loaded.obj");
    let profile = solid_profile(&model);
    let loads = loads(&model, &profile);
    let root = at_root(&loads);
    // The arm's weight at half its length and the 20 mm block's at 90 mm from the root.
    let moment = weight_n(8000.0, &profile) * 40.0 + weight_n(8000.0, &profile) * 90.0;
    let expected = moment * 5.0 / (1e4 / 12.0);
    assert!(close(root.stress_mpa, expected, 0.02), "{} MPa at the root, beam formula {expected}", root.stress_mpa);
    assert!((loads[0].centroid_mm.z - 40.0).abs() < 1e-6, "the weakest section is at {:?}", loads[0].cut);
}

/// A 40 mm cube with a 32-sided round arm of radius 5 along z, a corner at the top.
fn round_cantilever(with_block: bool) -> Model {
    let n = 32;
    let ring = |z: f64| -> Vec<[f64; 3]> {
        (0..n)
            .map(|k| (TAU * k as f64 / n as f64, z))
            .map(|(a, z)| [20.0 + 5.0 * a.cos(), 20.0 + 5.0 * a.sin(), z])
            .collect()
    };
    let (near, far) = (ring(40.0), ring(120.0));
    let mut arm: Vec<Vec<[f64; 3]>> =
        (0..n).map(|k| vec![near[k], near[(k + 1) % n], far[(k + 1) % n], far[k]]).collect();
    arm.push(near.iter().rev().copied().collect());
    arm.push(far.clone());
    let mut primitives = vec![cuboid([0.0; 3], [40.0; 3]), arm];
    if with_block {
        primitives.push(cuboid([10.0, 10.0, 120.0], [20.0; 3]));
    }
    load_bytes(blocks_obj(&primitives).as_bytes(), "round.obj", &ImportOptions::default()).unwrap().model
}

#[test]
fn a_round_cantilever_meets_the_beam_formula_at_its_root() {
    let (n, r) = (32.0, 5.0);
    // The regular polygon's own area and second moment of area.
    let area = n / 2.0 * r * r * (TAU / n).sin();
    let i = n * r.powi(4) / 24.0 * (2.0 + (TAU / n).cos()) * (TAU / n).sin();
    for with_block in [false, true] {
        let model = round_cantilever(with_block);
        let profile = solid_profile(&model);
        let loads = loads(&model, &profile);
        let root = at_root(&loads);
        assert!(close(root.area_mm2, area, 1e-9), "{} against {area}", root.area_mm2);
        // The solid's cells approximate the round arm's weight; the beam formula takes the
        // weight and lever the analysis found, and the weight must be the polygon's to 3%.
        let arm_g = area * 80.0 * G_PER_MM3;
        let expected_g = if with_block { arm_g + 8000.0 * G_PER_MM3 } else { arm_g };
        assert!(close(root.hanging_mass_g, expected_g, 0.03), "{} g against {expected_g}", root.hanging_mass_g);
        let lever = root.hanging_com_mm.z - 40.0;
        let expected = root.load_n * lever * r / i;
        assert!(close(root.stress_mpa, expected, 0.02), "{} MPa against {expected}", root.stress_mpa);
        assert!((loads[0].centroid_mm.z - 40.0).abs() < 1e-6, "the weakest section is at {:?}", loads[0].cut);
    }
}

#[test]
fn a_column_carries_the_weight_above_each_cut_over_its_area() {
    let (model, _) = load(&[cuboid([0.0; 3], [10.0, 60.0, 10.0])]);
    let profile = solid_profile(&model);
    let loads = loads(&model, &profile);
    let horizontal: Vec<&SectionLoad> = loads.iter().filter(|l| l.cut.axis == 1).collect();
    assert!(horizontal.len() > 10);
    for l in horizontal {
        let above = 60.0 - l.cut.offset;
        let expected = weight_n(100.0 * above, &profile) / 100.0;
        assert!(close(l.stress_mpa, expected, 1e-6), "at y = {}: {} against {expected}", l.cut.offset, l.stress_mpa);
    }
}

fn plate(thickness: f64) -> (Model, PrintProfile) {
    let (model, profile) = load(&[cuboid([0.0; 3], [40.0, thickness, 40.0])]);
    (model, profile)
}

#[test]
fn plates_are_measured_to_five_hundredths_and_only_the_thinnest_is_flagged() {
    for thickness in [0.4, 1.2, 2.0] {
        let (model, profile) = plate(thickness);
        let solid = Solid::build(&model, &profile);
        let report = strength::analyse(&model, &solid, &profile);
        let measured = report.min_thickness_mm.unwrap();
        assert!((measured - thickness).abs() <= 0.05, "{thickness} mm plate measured {measured}");
        assert_eq!(!report.thin_regions.is_empty(), thickness < 0.8, "{thickness} mm: {:?}", report.thin_regions);
        assert_eq!(report.approved, thickness >= 0.8);
    }
}

#[test]
fn the_thin_post_is_flagged_at_the_post() {
    let model = asset("thin-post.obj");
    let profile = PrintProfile { target_size_mm: model.opened_extent, ..PrintProfile::default() };
    let solid = Solid::build(&model, &profile);
    let report = strength::analyse(&model, &solid, &profile);
    assert!(!report.approved);
    assert!(!report.thin_regions.is_empty());
    for spot in &report.thin_regions {
        let [x, y, z] = spot.position_mm;
        assert!((x - 30.0).abs() < 1.0 && (z - 30.0).abs() < 1.0 && (5.0..=65.0).contains(&y), "{spot:?}");
        assert!((spot.thickness_mm - 0.4).abs() <= 0.05, "{spot:?}");
    }
}

#[test]
fn the_thesis_detector_marks_a_sharp_spike() {
    // A 20 mm block with an upright blade on it whose edge is a spike of 15 degrees in every
    // horizontal cut: a triangular prism, base 10 wide, 38 long, 20 high.
    let corners = [[5.0, 5.0], [10.0, 43.0], [15.0, 5.0]]; // x, z: counterclockwise about +y
    let at = |c: [f64; 2], y: f64| [c[0], y, c[1]];
    let mut blade: Vec<Vec<[f64; 3]>> = (0..3)
        .map(|k| (corners[k], corners[(k + 1) % 3]))
        .map(|(p, q)| vec![at(p, 20.0), at(q, 20.0), at(q, 40.0), at(p, 40.0)])
        .collect();
    blade.push(corners.iter().map(|&c| at(c, 40.0)).collect());
    blade.push(corners.iter().rev().map(|&c| at(c, 20.0)).collect());
    let (model, _) = load(&[cuboid([0.0; 3], [20.0; 3]), blade]);
    let weakness = thesis_weakness::analyse(&model);
    let (edge, rest): (Vec<usize>, Vec<usize>) =
        (0..model.positions.len()).partition(|&v| model.positions[v].z == 43.0);
    let edge_min = edge.iter().map(|&v| weakness.vertex_weakness[v]).fold(f64::INFINITY, f64::min);
    let rest_max = rest.iter().map(|&v| weakness.vertex_weakness[v]).fold(0.0, f64::max);
    assert!(edge_min > 1.0 && edge_min > 10.0 * rest_max, "the blade's edge {edge_min}, elsewhere at most {rest_max}");
    let edge_max = edge.iter().map(|&v| weakness.vertex_weakness[v]).fold(0.0, f64::max);
    assert!((weakness.max_weakness - edge_max).abs() < 1e-6);
    // Far under the thesis's rejection threshold: one sharp edge does not reject a model.
    assert!(weakness.approved);
}

#[test]
fn the_thesis_detector_takes_a_thin_gap_for_a_thin_wall() {
    // One closed shell: a 100 x 40 x 40 block with a slot 0.3 wide and 30 deep down its middle,
    // the U-shaped profile (x, y) in five rectangles extruded 40 along z.
    let (xs, ys) = ([0.0, 49.85, 50.15, 100.0], [0.0, 10.0, 40.0]);
    let p = |i: usize, j: usize, z: f64| [xs[i], ys[j], z];
    let cells = [(0, 0), (1, 0), (2, 0), (0, 1), (2, 1)];
    let mut faces: Vec<Vec<[f64; 3]>> = Vec::new();
    for (i, j) in cells {
        faces.push(vec![p(i, j, 40.0), p(i + 1, j, 40.0), p(i + 1, j + 1, 40.0), p(i, j + 1, 40.0)]);
        faces.push(vec![p(i, j, 0.0), p(i, j + 1, 0.0), p(i + 1, j + 1, 0.0), p(i + 1, j, 0.0)]);
    }
    // The profile's outline, counterclockwise, each edge extruded outward.
    let outline = [(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2), (2, 2), (2, 1), (1, 1), (1, 2), (0, 2), (0, 1)];
    for k in 0..outline.len() {
        let ((i, j), (m, n)) = (outline[k], outline[(k + 1) % outline.len()]);
        faces.push(vec![p(i, j, 0.0), p(m, n, 0.0), p(m, n, 40.0), p(i, j, 40.0)]);
    }
    let (with_slot, profile) = load(&[faces]);
    assert!(with_slot.topology().closed);
    let (without, _) = load(&[cuboid([0.0; 3], [100.0, 40.0, 40.0])]);
    let slot = thesis_weakness::analyse(&with_slot);
    let plain = thesis_weakness::analyse(&without);
    // The baseline sees the slot's two walls 0.003 apart (normalised) as a thin place ...
    let on_slot = (0..with_slot.positions.len())
        .filter(|&v| (with_slot.positions[v].x - 50.0).abs() < 0.2 && with_slot.positions[v].y > 10.0)
        .map(|v| slot.vertex_weakness[v])
        .fold(0.0, f64::max);
    // (a point beside the corner of a finely cut face scores a little too, as the method does)
    assert!(on_slot > 1.0 && on_slot > 5.0 * plain.max_weakness, "slot {on_slot}, plain block {}", plain.max_weakness);
    // ... where the walls either side are 49.85 mm thick: the thickness field finds nothing thin.
    let solid = Solid::build(&with_slot, &profile);
    assert!(strength::analyse(&with_slot, &solid, &profile).thin_regions.is_empty());
}

#[test]
fn a_strut_along_the_thin_post_makes_it_strong() {
    let model = asset("thin-post.obj");
    let profile = PrintProfile { target_size_mm: model.opened_extent, ..PrintProfile::default() };
    let fixed = printready_core::edit::suggestions::auto_fix(&model, &profile, 4);
    assert!(fixed.approved, "{:?}", fixed.done);
    // The strut stays inside the model's height: it still stands on its base.
    assert_eq!(fixed.model.bounds().0.y, model.bounds().0.y);
    assert_eq!(fixed.done.len(), 1, "{:?}", fixed.done);
    assert!(fixed.done[0].contains("would break in a drop"), "{:?}", fixed.done);
}

#[test]
fn the_thin_post_is_coloured_red_and_the_base_is_not() {
    let model = asset("thin-post.obj");
    let profile = PrintProfile { target_size_mm: model.opened_extent, ..PrintProfile::default() };
    let result = strength::analyse(&model, &Solid::build(&model, &profile), &profile);
    let factors = result.triangle_safety_factors(&model, 1.0);
    let of_part = |name: &str| -> Vec<Option<f64>> {
        model
            .triangles
            .iter()
            .zip(&factors)
            .filter(|(t, _)| model.parts[t.part as usize] == name)
            .map(|(_, f)| *f)
            .collect()
    };
    let post = of_part("post");
    assert!(post.iter().any(|f| f.is_some_and(|f| f < 1.0)), "{post:?}");
    let base = of_part("base");
    assert!(base.iter().all(|f| f.is_none_or(|f| f >= 1.0)), "{base:?}");
}

fn shape(name: &str) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/shapes").join(name);
    load_path(&path, &ImportOptions::default()).unwrap().model
}

#[test]
fn a_block_on_an_offset_block_holds_by_their_overlap_on_the_face_between_them() {
    // Five 10 mm blocks, each 4 mm further along x: the second stands on the first over
    // x = 4..10, an overlap of 6 x 10 mm, and carries the four blocks above, whose centre of mass
    // is at x = 15, 8 mm beyond the overlap's centre.
    let model = shape("tower.obj");
    let profile = solid_profile(&model);
    let loads = loads(&model, &profile);
    let joint = &loads[0];
    assert!(joint.cut.axis == 1 && (joint.cut.offset - 10.0).abs() < 1e-6, "the weakest section is {:?}", joint.cut);
    assert!(close(joint.area_mm2, 60.0, 1e-9), "{} mm2", joint.area_mm2);
    let weight = weight_n(4000.0, &profile);
    // N/A + M c / I over the 6 mm overlap: I = 10 * 6^3 / 12, c = 3.
    let expected = weight / 60.0 + weight * 8.0 * 3.0 / (10.0 * 216.0 / 12.0);
    assert!(close(joint.stress_mpa, expected, 0.02), "{} MPa, beam formula {expected}", joint.stress_mpa);
}

#[test]
fn a_bridges_deck_is_left_to_the_finite_elements_as_held_from_both_sides() {
    let model = shape("bridge.obj");
    let profile = PrintProfile { target_size_mm: model.opened_extent, ..PrintProfile::default() };
    let solid = Solid::build(&model, &profile);
    let first_look = strength::first_look(&model, &solid, &profile);
    let held = first_look.held_both_ways.as_ref().expect("the deck is held from both legs");
    assert!(held.sections > 0 && !held.judged_by_finite_elements, "{held:?}");
    // The deck spans x = 10..60 above the legs, 30 to 35 mm up; its cuts across x are 5 x 10 mm.
    let deck = held.narrowest.iter().find(|s| s.axis == "x").expect("a cut across the deck");
    assert!((10.0..=60.0).contains(&deck.offset_mm) && deck.position_mm[1] > 30.0, "{deck:?}");
    assert!(close(deck.area_mm2, 50.0, 0.02), "{deck:?}");
    let solved = strength::analyse(&model, &solid, &profile);
    assert!(solved.held_both_ways.as_ref().is_some_and(|h| h.judged_by_finite_elements));
}

/// bridge.obj's legs (10 x 30 x 10, 50 mm apart) under a 10 mm wide deck `deck_mm` thick, printed
/// at its own size, the solid at the default profile's cells.
fn bridge_with_deck(deck_mm: f64) -> (Loaded, PrintProfile, Solid) {
    let obj = blocks_obj(&[
        cuboid([0.0, 0.0, 0.0], [10.0, 30.0, 10.0]),
        cuboid([60.0, 0.0, 0.0], [10.0, 30.0, 10.0]),
        cuboid([0.0, 30.0, 0.0], [70.0, deck_mm, 10.0]),
    ]);
    let loaded = load_bytes(obj.as_bytes(), "bridge.obj", &ImportOptions::default()).unwrap();
    let profile = PrintProfile { target_size_mm: loaded.model.opened_extent, ..PrintProfile::default() };
    let solid = Solid::build(&loaded.model, &profile);
    (loaded, profile, solid)
}

#[test]
fn a_deck_thinner_than_two_elements_of_the_budgets_mesh_is_solved_on_elements_half_its_thickness() {
    let (loaded, profile, solid) = bridge_with_deck(2.0);
    let model = &loaded.model;
    let at_budget = elasticity::analyse(&solid, &profile).unwrap();
    assert!(at_budget.mesh.side_mm > 1.0, "the budget's {} mm elements already draw the deck", at_budget.mesh.side_mm);
    let solved = strength::analyse(model, &solid, &profile);
    let elements = solved.finite_elements.as_ref().unwrap();
    assert!(elements.element_mm <= 1.0 && elements.elements <= 2 * profile.max_elements, "{elements:?}");
    let held = solved.held_both_ways.as_ref().unwrap();
    assert!(held.judged_by_finite_elements && held.too_thin_for_the_elements.is_empty(), "{held:?}");
    // The check solves at the budget beside the cuts, then again on the finer mesh: the same.
    let checked = ModelReport::new("bridge.obj", &Ok(loaded.clone()), &profile);
    assert_eq!(checked.strength.unwrap().finite_elements.as_ref(), Some(elements));
}

#[test]
fn a_deck_too_thin_for_two_elements_within_twice_the_budget_is_said_to_be_unchecked() {
    let (loaded, profile, solid) = bridge_with_deck(1.2);
    let solved = strength::analyse(&loaded.model, &solid, &profile);
    let elements = solved.finite_elements.as_ref().unwrap();
    // Two elements through 1.2 mm take the solid's own 0.4 mm cells: 27 times the budget mesh's elements.
    let at_budget = elasticity::analyse(&solid, &profile).unwrap().mesh.side_mm;
    assert!((elements.element_mm - at_budget).abs() < 1e-6, "{elements:?}, the budget's {at_budget} mm");
    let held = solved.held_both_ways.as_ref().unwrap();
    assert!(held.judged_by_finite_elements, "{held:?}");
    let deck = held.too_thin_for_the_elements.first().expect("the deck is listed as too thin");
    assert!(deck.axis == "x" && (10.0..=60.0).contains(&deck.offset_mm), "{deck:?}");
    assert!((deck.thickness_mm - 1.2).abs() < 1e-3 && (deck.position_mm[1] - 30.6).abs() < 1e-3, "{deck:?}");
}

#[test]
fn a_cantilever_holds_nothing_from_both_sides() {
    let model = shape("cantilever.obj");
    let profile = PrintProfile { target_size_mm: model.opened_extent, ..PrintProfile::default() };
    let report = strength::first_look(&model, &Solid::build(&model, &profile), &profile);
    assert_eq!(report.held_both_ways, None);
}

#[test]
fn a_table_on_one_leg_loads_the_leg_straight_down_at_any_print_size() {
    // The leg is under the middle of the top. The cells' shares of the model, and walls measured
    // from the surface, keep the hanging piece's centre of mass over the leg's axis wherever the
    // grid's cells fall: printed solid to the last digits, with infill within 0.01 mm (cells
    // partly in the wall weigh at their centres), the leg bent by at most 3 % of its load. Measured
    // from the cells it was 0.05 mm off, and bent by 19 % at 100 mm.
    let model = shape("table.obj");
    for target_size_mm in [100.0, 137.0, 151.3] {
        for (infill, off_axis_mm, bending) in [(1.0, 1e-4, 1e-4), (0.15, 0.01, 0.03)] {
            let profile = PrintProfile { target_size_mm, infill, ..PrintProfile::default() };
            let loads = loads(&model, &profile);
            let leg_top = 60.0 * model.print_scale(target_size_mm);
            let leg: Vec<&SectionLoad> = loads
                .iter()
                .filter(|l| l.cut.axis == 1 && l.cut.offset > 1.0 && l.cut.offset < leg_top - 1.0)
                .collect();
            assert!(!leg.is_empty());
            for l in leg {
                let sideways = (l.hanging_com_mm - l.centroid_mm) * glam::DVec3::new(1.0, 0.0, 1.0);
                let at = format!("{target_size_mm} mm, infill {infill}, cut at {:.2} mm", l.cut.offset);
                assert!(sideways.length() < off_axis_mm, "{at}: the top hangs {sideways} off the leg");
                let axial = l.load_n / l.area_mm2;
                assert!(
                    close(l.stress_mpa, axial, bending),
                    "{at}: {} MPa against {axial} straight down",
                    l.stress_mpa
                );
            }
        }
    }
}

/// A shelf: a 100 x 100 plate 1.2 mm thick on a 10 mm block, a 32 mm cube on each corner. The
/// cubes take the element budget, so the plate gets elements of 2.4 mm and is drawn twice as
/// thick as it is, with a quarter of its bending stress at its faces: the solve finds it safe.
/// Its cuts through the plate are thinner than two elements, so the sections judge them, and the
/// weakest breaks: the model is coloured by them where they cut it.
#[test]
fn a_plate_thinner_than_two_elements_is_judged_by_its_sections() {
    let corner = |x: f64, z: f64| cuboid([x, 11.2, z], [32.0; 3]);
    let (model, profile) = load(&[
        cuboid([45.0, 0.0, 45.0], [10.0, 10.0, 10.0]),
        cuboid([0.0, 10.0, 0.0], [100.0, 1.2, 100.0]),
        corner(0.0, 0.0),
        corner(68.0, 0.0),
        corner(0.0, 68.0),
        corner(68.0, 68.0),
    ]);
    let report = strength::analyse(&model, &Solid::build(&model, &profile), &profile);
    let solved = report.finite_elements.as_ref().expect("the solve ran");
    assert!(solved.converged && (solved.element_mm - 2.4).abs() < 1e-9, "{solved:?}");
    assert!(solved.min_safety_factor.is_some_and(|f| f > 1.0), "{solved:?}");
    let Some(strength::Deciding::Sections(section)) = &report.deciding else { panic!("{:?}", report.deciding) };
    assert!(section.safety_factor < 1.0 && (10.0..=11.2).contains(&section.position_mm[1]), "{section:?}");
    assert!(!report.approved);
    let colours = report.triangle_safety_factors(&model, profile.target_size_mm / model.opened_extent);
    let lowest = colours.iter().flatten().copied().min_by(f64::total_cmp);
    assert_eq!(lowest, Some(report.loads[0].safety_factor), "the weakest cut colours what it cuts");
}
