//! Every suggested fix improves the verdict it was made for: a strut joins a piece (one group
//! fewer), a pedestal makes the model stand, a strut through the weakest place raises the lowest
//! safety factor, a strut up a slender member raises its buckling load, thickening leaves fewer
//! walls too thin (or the thinnest thicker): on the bundled test models and on the corpus (a
//! corpus test: skipped with a message where it is absent, but not under CI), each printing the
//! counts.

mod common;

use common::corpus_dir;
use printready_core::analysis::{balance, connectedness, strength};
use printready_core::edit::corrections::{Correction, History};
use printready_core::edit::suggestions::{Aim, Concern, suggest};
use printready_core::io::import::{ImportOptions, load_path};
use printready_core::volume::solid::Solid;
use printready_core::{Model, PrintProfile};
use std::path::{Path, PathBuf};

#[derive(Default, Debug)]
struct Tally {
    made: usize,
    improved: usize,
    failed: Vec<String>,
}

/// Applies the model's first suggestion, if any, and says whether it improved its verdict.
fn check(name: &str, model: &Model, profile: &PrintProfile, tally: &mut Tally) {
    let solid = Solid::build(model, profile);
    let c = connectedness::analyse(model, &solid, profile);
    let b = balance::analyse(model, &solid, profile);
    let s = strength::analyse(model, &solid, profile);
    let Some(first) = suggest(model, &c, &b, &s, profile).into_iter().next() else { return };
    let mut fixed = model.clone();
    History::default().apply(&mut fixed, first.correction.clone()).unwrap();
    let solid = Solid::build(&fixed, profile);
    let improved = match (first.concern, &first.correction) {
        (Concern::Strength, Correction::Thicken { .. }) => {
            let thin = |s: &strength::Strength| {
                (s.thin_regions.len(), -s.thin_regions.iter().map(|r| r.thickness_mm).fold(f64::INFINITY, f64::min))
            };
            thin(&strength::analyse(&fixed, &solid, profile)) < thin(&s)
        }
        (Concern::Strength, _) if matches!(first.aim, Aim::Stiffen { .. }) => {
            let buckling = |s: &strength::Strength| {
                s.finite_elements.as_ref().and_then(|f| f.buckling.as_ref()).map_or(f64::INFINITY, |b| b.load_factor)
            };
            buckling(&strength::analyse(&fixed, &solid, profile)) > buckling(&s)
        }
        (Concern::Strength, _) => {
            let after = strength::analyse(&fixed, &solid, profile).min_safety_factor.unwrap_or(f64::INFINITY);
            after > s.min_safety_factor.unwrap_or(f64::INFINITY)
        }
        (Concern::Balance, _) => balance::analyse(&fixed, &solid, profile).approved,
        (Concern::Connectedness, _) => connectedness::analyse(&fixed, &solid, profile).groups < c.groups,
    };
    tally.made += 1;
    if improved {
        tally.improved += 1;
    } else {
        tally.failed.push(format!("{name}: {}", first.reason));
    }
}

#[test]
fn every_suggestion_for_the_test_models_improves_its_verdict() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/models");
    let mut tally = Tally::default();
    let mut names: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    names.sort();
    for path in names.iter().filter(|p| p.extension().is_some_and(|e| e == "obj")) {
        let model = load_path(path, &ImportOptions::default()).unwrap().model;
        let profile = PrintProfile { target_size_mm: model.opened_extent, ..PrintProfile::default() };
        check(&path.display().to_string(), &model, &profile, &mut tally);
    }
    eprintln!("test models: {} of {} suggestions improved their verdict", tally.improved, tally.made);
    assert!(tally.made >= 5, "{tally:?}");
    assert!(tally.failed.is_empty(), "{:?}", tally.failed);
}

#[test]
fn suggestions_for_the_corpus_improve_their_verdicts() {
    let Some(dir) = corpus_dir() else { return };
    let expected: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("expected.json")).unwrap()).unwrap();
    let profile = PrintProfile::default();
    let mut tally = Tally::default();
    for (name, facts) in expected["models"].as_object().unwrap() {
        let up = facts["up"].as_str().unwrap().parse().unwrap();
        let model = load_path(&dir.join(name), &ImportOptions { up: Some(up) }).unwrap().model;
        check(name, &model, &profile, &mut tally);
    }
    eprintln!("corpus: {} of {} suggestions improved their verdict", tally.improved, tally.made);
    for f in &tally.failed {
        eprintln!("  not improved: {f}");
    }
    assert!(tally.failed.is_empty());
}
