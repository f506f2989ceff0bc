//! The command line's summaries: what `printready check` prints for a person, a few lines per
//! model from the report's figures, and what an export repaired. English, as the CLI's output
//! is today; the app's and the report's sentences are in [`super::words`].

use printready_core::PrintProfile;
use printready_core::analysis::balance::Balance;
use printready_core::analysis::connectedness::{Connectedness, WeakJointKind};
use printready_core::analysis::strength::Strength;
use printready_core::report::{ModelFacts, ModelReport};
use printready_core::volume::union::Repairs;

/// A few lines for a person: what the model is and what is wrong with it, against the profile
/// the report was made with.
pub fn model_report(report: &ModelReport, profile: &PrintProfile) -> String {
    let Some(m) = &report.model else {
        let e = report.error.as_ref().map_or_else(String::new, |e| match e.line {
            Some(l) => format!("line {l}: {}", e.message),
            None => e.message.clone(),
        });
        return format!("{}: cannot be read: {e}\n", report.file);
    };
    let verdict = if report.approved { "ok" } else { "rejected" };
    let [x, y, z] = m.size_mm;
    let mut out = format!(
        "{}: {verdict}, {} triangles, {} vertices, {} parts, {x:.1} x {y:.1} x {z:.1} mm\n",
        report.file, m.cleanup.triangles_read, m.vertices, m.parts
    );
    out += &surface(m);
    if let Some(c) = &report.connectedness {
        out += &format!("  connectedness: {}\n", connectedness(c));
    }
    if let Some(b) = &report.balance {
        out += &format!("  balance: {}\n", balance(b, profile.min_tip_angle_deg));
    }
    if let Some(s) = &report.strength {
        out += &format!("  strength: {}\n", strength(s));
    }
    for s in report.suggestions.iter().flatten() {
        out += &format!("  suggestion: {}\n", s.reason());
    }
    for w in &report.warnings {
        out += &format!("  warning: {w}\n");
    }
    out
}

/// Whether the surface is closed, and what the clean-up on import did.
fn surface(m: &ModelFacts) -> String {
    let mut out = if m.closed {
        "  surface: closed\n".to_owned()
    } else {
        format!(
            "  surface: not closed ({} boundary edges, {} non-manifold edges)\n",
            m.boundary_edges, m.nonmanifold_edges
        )
    };
    let c = &m.cleanup;
    let cleaned = [
        (c.duplicate_triangles, "duplicate triangles ignored"),
        (c.degenerate_triangles, "triangles whose corners weld together ignored"),
        (c.sheet_triangles, "triangles in zero-thickness sheets left out of the solid"),
        (c.touching_face_triangles, "triangles where parts touch face to face, inside the solid"),
        (c.reoriented_triangles, "triangles turned to match their neighbours"),
        (c.flipped_shells, "inside-out shells turned outward"),
    ];
    for (count, what) in cleaned.iter().filter(|(c, _)| *c > 0) {
        out += &format!("  clean-up: {count} {what}\n");
    }
    out
}

fn point(p: [f64; 3]) -> String {
    format!("({:.1}, {:.1}, {:.1})", p[0], p[1], p[2])
}

fn at(p: [f64; 3]) -> String {
    format!("{} mm", point(p))
}

/// One line: what is wrong and where, or that it is one piece.
pub fn connectedness(c: &Connectedness) -> String {
    if c.approved {
        return "one piece, standing on the build plate".to_owned();
    }
    if c.groups == 0 {
        return "nothing to print: every part is thinner than the printer can form".to_owned();
    }
    if c.groups > 1 {
        let loose = c.groups - 1;
        let floating = if c.floating_groups > 0 {
            format!(", {} floating above the build plate", c.floating_groups)
        } else {
            String::new()
        };
        let first = c.group_list.get(1).map(|g| format!(", the first at {}", at(g.centroid_mm))).unwrap_or_default();
        let joint = c
            .weak_joints
            .first()
            .map(|j| format!("; they meet only at {} {}", kind_word(j.kind), at(j.position_mm)))
            .unwrap_or_default();
        return format!("prints as {} pieces: {loose} apart from the main one{floating}{first}{joint}", c.groups);
    }
    let j = &c.weak_joints[0];
    format!("one piece, but held together only by {} at {}", kind_word(j.kind), at(j.position_mm))
}

fn kind_word(kind: WeakJointKind) -> &'static str {
    match kind {
        WeakJointKind::Edge => "an edge",
        WeakJointKind::Point => "a point",
        WeakJointKind::Neck => "a thin neck",
    }
}

/// One line: does it stand, and by how much.
pub fn balance(b: &Balance, min_tip_angle_deg: f64) -> String {
    let [p, q] = b.tip_edge_mm;
    let edge = format!("the edge from {} to {}", point(p), at(q));
    if b.approved {
        format!("stands: it must tilt {:.1} degrees over {edge} to fall", b.tip_angle_deg)
    } else if b.margin_mm <= 0.0 {
        format!("falls over {edge}: its centre of mass is {:.1} mm outside what it stands on", -b.margin_mm)
    } else {
        format!(
            "falls at a touch: a tilt of {:.1} degrees over {edge} tips it (at least {min_tip_angle_deg} wanted)",
            b.tip_angle_deg
        )
    }
}

/// One line: its thin walls and the cut that breaks first in a drop, or how strong it is.
pub fn strength(s: &Strength) -> String {
    let mut problems = Vec::new();
    if let Some(thin) = s.thin_regions.first() {
        let places = match s.thin_regions.len() {
            1 => "1 place is".to_owned(),
            n => format!("{n} places are"),
        };
        problems.push(format!(
            "{places} too thin to print, the thinnest {:.2} mm near {}",
            s.thin_regions.iter().map(|t| t.thickness_mm).fold(f64::INFINITY, f64::min),
            at(thin.position_mm)
        ));
    }
    if let Some(weak) = s.weakest_sections.first().filter(|w| w.safety_factor < 1.0) {
        problems.push(format!(
            "would break in a drop at {} = {:.1} mm near {}, where it holds only {:.0}% of the load",
            weak.axis,
            weak.offset_mm,
            at(weak.position_mm),
            weak.safety_factor * 100.0
        ));
    }
    if !problems.is_empty() {
        return problems.join("; ");
    }
    match s.min_safety_factor {
        Some(f) => format!("strong: it survives a drop with a safety factor of {f:.1}"),
        None => "strong: no part of it hangs on another".to_owned(),
    }
}

/// One plain sentence per kind of repair an export made.
pub fn repairs(r: &Repairs) -> Vec<String> {
    let said = |n: usize, one: &str, many: &str| match n {
        0 => None,
        1 => Some(one.to_owned()),
        n => Some(many.replace("{n}", &n.to_string())),
    };
    [
        said(r.holes_filled, "closed 1 hole in the surface", "closed {n} holes in the surface"),
        said(r.gaps_closed, "joined 1 pair of pieces a hairline apart", "joined {n} pairs of pieces a hairline apart"),
        said(r.specks_left_out, "left out 1 speck too small to print", "left out {n} specks too small to print"),
        said(r.hollows_filled, "filled 1 hollow sealed inside", "filled {n} hollows sealed inside"),
    ]
    .into_iter()
    .flatten()
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use printready_core::io::import::{ImportOptions, load_bytes};
    use printready_core::volume::solid::Solid;

    /// An OBJ of boxes given as (corner, size), one part each, checked at 1 mm a unit.
    fn connectedness_of(boxes: &[([f64; 3], [f64; 3])]) -> Connectedness {
        let mut obj = String::new();
        for (i, (lo, size)) in boxes.iter().enumerate() {
            obj += &format!("o box{i}\n");
            for corner in 0..8 {
                let p: Vec<f64> = (0..3).map(|a| lo[a] + if corner >> a & 1 == 1 { size[a] } else { 0.0 }).collect();
                obj += &format!("v {} {} {}\n", p[0], p[1], p[2]);
            }
            let base = i * 8 + 1;
            for [a, b, c, d] in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
                obj += &format!("f {} {} {} {}\n", base + a, base + b, base + c, base + d);
            }
        }
        let model = load_bytes(obj.as_bytes(), "boxes.obj", &ImportOptions::default()).unwrap().model;
        let extent = model.opened_extent;
        let profile = PrintProfile { target_size_mm: extent, ..PrintProfile::default() };
        printready_core::analysis::connectedness::analyse(&model, &Solid::build(&model, &profile), &profile)
    }

    #[test]
    fn a_floating_piece_is_said_to_float() {
        let c = connectedness_of(&[([0.; 3], [20.; 3]), ([0., 25., 0.], [20.; 3])]);
        assert!(connectedness(&c).contains("1 floating above the build plate"), "{}", connectedness(&c));
    }

    #[test]
    fn towers_sharing_an_edge_meet_only_at_an_edge() {
        let c = connectedness_of(&[([0.; 3], [30., 60., 30.]), ([30., 0., 30.], [30., 60., 30.])]);
        assert!(connectedness(&c).contains("an edge"), "{}", connectedness(&c));
    }

    #[test]
    fn a_sheet_too_thin_to_print_is_nothing_to_print() {
        let c = connectedness_of(&[([0.; 3], [60., 0.2, 60.])]);
        assert!(connectedness(&c).starts_with("nothing to print"), "{}", connectedness(&c));
    }

    #[test]
    fn two_towers_print_as_two_pieces() {
        let c = connectedness_of(&[([0.; 3], [20., 50., 20.]), ([40., 0., 0.], [20., 50., 20.])]);
        assert!(connectedness(&c).starts_with("prints as 2 pieces"), "{}", connectedness(&c));
    }

    #[test]
    fn the_clean_up_says_which_triangles_it_ignored() {
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 1 1 2\n";
        let loaded = load_bytes(obj.as_bytes(), "tetra.obj", &ImportOptions::default());
        let profile = PrintProfile::default();
        let report = ModelReport::new("tetra.obj", &loaded, &profile);
        let said = model_report(&report, &profile);
        assert!(said.contains("clean-up: 1 triangles whose corners weld together ignored"), "{said}");
    }

    #[test]
    fn each_repair_is_said_once_with_its_count() {
        let r = Repairs { holes_filled: 1, gaps_closed: 0, specks_left_out: 3, hollows_filled: 0 };
        assert_eq!(repairs(&r), vec!["closed 1 hole in the surface", "left out 3 specks too small to print"]);
    }
}
