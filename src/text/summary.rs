//! The command line's summaries: what `printready check` prints for a person, a few lines per
//! model from the report's figures, and what an export repaired. In the language `--lang` names,
//! with the sentences of [`super::words`] in their plain form (places in millimetres, where the app
//! points at colours).

use super::lang::{Texts, figure};
use super::problems;
use super::words::{self, Medium, OnModel};
use printready_core::PrintProfile;
use printready_core::edit::suggestions::Suggestion;
use printready_core::io::import::{ImportError, Loaded};
use printready_core::report::{ModelFacts, ModelReport};
use printready_core::volume::union::Repairs;

/// A few lines for a person: what the model is, what is wrong with it and the fixes suggested,
/// against the profile the report was made with.
pub fn model_report(
    t: &Texts,
    report: &ModelReport,
    loaded: &Result<Loaded, ImportError>,
    fixes: &[Suggestion],
    profile: &PrintProfile,
) -> String {
    let (Some(m), Ok(loaded)) = (&report.model, loaded) else {
        let why = loaded.as_ref().err().map(|e| problems::import_error(t, e)).unwrap_or_default();
        return t.fill("summary_unreadable", &[("file", report.file.as_str().into()), ("why", why.into())]) + "\n";
    };
    let verdict = t.get(if report.approved { "summary_ok" } else { "summary_rejected" });
    let [x, y, z] = m.size_mm.map(|mm| figure(mm, 1));
    let mut out = t.fill(
        "summary_model",
        &[
            ("file", report.file.as_str().into()),
            ("verdict", verdict.into()),
            ("triangles", m.cleanup.triangles_read.into()),
            ("vertices", m.vertices.into()),
            ("parts", m.parts.into()),
            ("x_mm", x),
            ("y_mm", y),
            ("z_mm", z),
        ],
    ) + "\n";
    let mut line = |label: &str, text: String| out += &format!("  {}: {text}\n", t.get(label));
    line("summary_surface", surface(t, m));
    for cleaned in clean_up(t, m) {
        line("summary_clean_up", cleaned);
    }
    if let Some(c) = &report.connectedness {
        line("summary_connectedness", words::connectedness(t, c, Medium::Plain));
    }
    if let Some(b) = &report.balance {
        let mut said = words::balance(t, b, Medium::Plain);
        if !b.approved && b.margin_mm > 0.0 {
            said += &format!(" {}", words::tilt_wanted(t, profile));
        }
        line("summary_balance", said);
    }
    if let Some(s) = &report.strength {
        line("summary_strength", words::strength(t, s, Medium::Plain));
    }
    let pieces = report.connectedness.as_ref().map_or(&[][..], |c| &c.group_list);
    let on = OnModel { model: &loaded.model, bounds: loaded.model.bounds(), profile, pieces };
    for fix in fixes {
        line("summary_suggestion", words::suggestion(t, fix, on));
    }
    for w in &loaded.warnings {
        line("summary_warning", problems::warning(t, w));
    }
    out
}

/// Whether the surface is closed.
fn surface(t: &Texts, m: &ModelFacts) -> String {
    if m.closed {
        t.get("surface_closed")
    } else {
        t.fill(
            "surface_open",
            &[("boundary_edges", m.boundary_edges.into()), ("nonmanifold_edges", m.nonmanifold_edges.into())],
        )
    }
}

/// What the clean-up on import did, a sentence per kind of triangle it took care of.
fn clean_up(t: &Texts, m: &ModelFacts) -> Vec<String> {
    let c = &m.cleanup;
    counted(
        t,
        &[
            ("cleaned_duplicates", "triangles", c.duplicate_triangles),
            ("cleaned_degenerate", "triangles", c.degenerate_triangles),
            ("cleaned_sheets", "triangles", c.sheet_triangles),
            ("cleaned_touching", "triangles", c.touching_face_triangles),
            ("cleaned_reoriented", "triangles", c.reoriented_triangles),
            ("cleaned_flipped", "shells", c.flipped_shells),
        ],
    )
}

/// One plain sentence per kind of repair an export made (the panel says them too).
pub fn repairs(t: &Texts, r: &Repairs) -> Vec<String> {
    counted(
        t,
        &[
            ("repaired_holes", "holes", r.holes_filled),
            ("repaired_gaps", "pairs", r.gaps_closed),
            ("repaired_specks", "specks", r.specks_left_out),
            ("repaired_hollows", "hollows", r.hollows_filled),
        ],
    )
}

/// The message of each (message, its count's variable, count) whose count is not 0.
fn counted(t: &Texts, counts: &[(&str, &str, usize)]) -> Vec<String> {
    counts
        .iter()
        .filter(|(_, _, count)| *count > 0)
        .map(|(key, name, count)| t.fill(key, &[(name, (*count).into())]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::text::lang::Language;
    use printready_core::analysis::connectedness::Connectedness;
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

    fn said(c: &Connectedness) -> String {
        words::connectedness(&Texts::of(Language::En), c, Medium::Plain)
    }

    #[test]
    fn a_floating_piece_is_said_to_float_and_where_it_is() {
        let c = connectedness_of(&[([0.; 3], [20.; 3]), ([0., 25., 0.], [20.; 3])]);
        assert_eq!(
            said(&c),
            "It prints as 2 pieces: one comes loose from the main one, at (10.0, 34.8, 10.0) mm. \
             One of them floats in the air."
        );
        let dutch = words::connectedness(&Texts::of(Language::Nl), &c, Medium::Plain);
        assert_eq!(
            dutch,
            "Het wordt geprint als 2 stukken: één zit los van het hoofddeel, op (10,0; 34,8; 10,0) mm. \
             Daarvan zweeft er één in de lucht."
        );
    }

    #[test]
    fn towers_sharing_an_edge_meet_only_at_an_edge() {
        let c = connectedness_of(&[([0.; 3], [30., 60., 30.]), ([30., 0., 30.], [30., 60., 30.])]);
        assert!(said(&c).ends_with("They meet only at an edge, at (30.0, 30.0, 30.0) mm."), "{}", said(&c));
    }

    #[test]
    fn a_sheet_too_thin_to_print_is_nothing_to_print() {
        let c = connectedness_of(&[([0.; 3], [60., 0.2, 60.])]);
        assert!(said(&c).starts_with("There is nothing to print"), "{}", said(&c));
    }

    #[test]
    fn two_towers_print_as_two_pieces() {
        let c = connectedness_of(&[([0.; 3], [20., 50., 20.]), ([40., 0., 0.], [20., 50., 20.])]);
        assert!(said(&c).starts_with("It prints as 2 pieces: one comes loose"), "{}", said(&c));
    }

    #[test]
    fn the_clean_up_says_which_triangles_it_ignored_in_the_singular_for_one() {
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 1 1 2\n";
        let loaded = load_bytes(obj.as_bytes(), "tetra.obj", &ImportOptions::default());
        let profile = PrintProfile::default();
        let report = ModelReport::new("tetra.obj", &loaded, &profile);
        let said = |language| model_report(&Texts::of(language), &report, &loaded, &[], &profile);
        let english = said(Language::En);
        assert!(english.starts_with("tetra.obj: rejected, 5 triangles, 4 vertices, 1 part, "), "{english}");
        assert!(english.contains("\n  clean-up: 1 triangle whose corners weld together ignored\n"), "{english}");
        let dutch = said(Language::Nl);
        assert!(dutch.starts_with("tetra.obj: afgekeurd, 5 driehoeken, 4 hoekpunten, 1 deel, "), "{dutch}");
        assert!(dutch.contains("\n  opgeruimd: 1 driehoek waarvan de hoeken samenvallen genegeerd\n"), "{dutch}");
    }

    #[test]
    fn a_file_that_cannot_be_read_says_why_in_the_language() {
        let loaded = load_bytes(b"", "empty.obj", &ImportOptions::default());
        let profile = PrintProfile::default();
        let report = ModelReport::new("empty.obj", &loaded, &profile);
        let said = model_report(&Texts::of(Language::Nl), &report, &loaded, &[], &profile);
        assert_eq!(said, "empty.obj: kan niet gelezen worden: het bestand is leeg\n");
    }

    #[test]
    fn each_repair_is_said_once_with_its_count() {
        let r = Repairs { holes_filled: 1, gaps_closed: 0, specks_left_out: 3, hollows_filled: 0 };
        let en = Texts::of(Language::En);
        assert_eq!(repairs(&en, &r), vec!["closed 1 hole in the surface", "left out 3 specks too small to print"]);
        let nl = Texts::of(Language::Nl);
        assert_eq!(
            repairs(&nl, &r),
            vec!["1 gat in het oppervlak gedicht", "3 kruimels te klein om te printen weggelaten"]
        );
    }
}
