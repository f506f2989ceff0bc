//! Every message and every sentence the app builds, in both languages: none of the Dutch ones has
//! an English word in it (a word of the English catalogue that no Dutch message uses, or one of
//! English's commonest words), so no English from the core or a hard-coded string reaches a Dutch
//! child.

use super::lang::{Language, Texts, catalogue};
use super::problems::{self, LoadError};
use super::summary;
use super::words::{self, Medium};
use printready_core::PrintProfile;
use printready_core::edit::corrections::CorrectionError;
use printready_core::edit::suggestions;
use printready_core::io::FileTrouble;
use printready_core::io::export::ExportError;
use printready_core::io::import::{
    AccessorUse, Element, Format, ImportError, ImportOptions, Problem, Warning, load_path,
};
use printready_core::report::ModelReport;
use printready_core::volume::union::UnionError;
use std::collections::BTreeSet;

/// Words that are the same in both languages, or names: never a sign of English.
const SHARED: &[&str] = &[
    "mm",
    "gb",
    "obj",
    "stl",
    "ply",
    "3mf",
    "gltf",
    "glb",
    "gl",
    "tf",
    "printready",
    "blocks",
    "check",
    "export",
    "object",
];
/// English's commonest words, which a Dutch sentence never has.
const ENGLISH: &[&str] = &["the", "and", "it", "to", "not", "with", "cannot", "has", "this", "there"];

/// The words of a text, but for what it quotes from a file ('abc', 'vertex_indices').
fn words_of(text: &str) -> impl Iterator<Item = String> + '_ {
    text.split('\'')
        .step_by(2)
        .flat_map(|unquoted| unquoted.split(|c: char| !c.is_alphanumeric()))
        .filter(|w| !w.is_empty())
        .map(str::to_lowercase)
}

/// Words only English says: those of the English catalogue that no Dutch message has.
fn english_only() -> BTreeSet<String> {
    let of = |language| -> BTreeSet<String> {
        every_message(&Texts::of(language), language).iter().flat_map(|m| words_of(m).collect::<Vec<_>>()).collect()
    };
    let dutch = of(Language::Nl);
    let mut only: BTreeSet<String> = of(Language::En).difference(&dutch).cloned().collect();
    only.extend(ENGLISH.iter().map(|w| (*w).to_owned()));
    only.retain(|w| !SHARED.contains(&w.as_str()) && !w.chars().all(|c| c.is_ascii_digit()));
    only
}

/// One example of every problem a file can have: `problem_number` below fails to compile when a
/// kind is added, and the test then fails until it has an example here.
fn every_import_problem() -> Vec<Problem> {
    let (element, text) = (Element::TextureCoordinate, "abc".to_owned());
    vec![
        Problem::CannotOpen(FileTrouble::NotFound),
        Problem::CannotRead(FileTrouble::Other("Input/output error (os error 5)".to_owned())),
        Problem::Folder,
        Problem::TooLarge { gigabytes: 2.1, limit_gb: 1 },
        Problem::UnknownType,
        Problem::Empty,
        Problem::NoTriangles,
        Problem::AllZeroArea,
        Problem::NotText(Format::Obj),
        Problem::Unreadable { format: Format::Ply, detail: "unexpected end of file".to_owned() },
        Problem::TooShort { bytes: 12 },
        Problem::Truncated { triangles: 10, needed: 584, bytes: 200 },
        Problem::WrongNumberCount { element, needed: 2, found: 1 },
        Problem::NotANumber { element: Element::Colour, text: text.clone() },
        Problem::NotFinite { element: Element::Vertex, text: "NaN".to_owned() },
        Problem::TooFewCorners { element: Element::Facet, found: 2 },
        Problem::NotAnIndex { text },
        Problem::BadReference { element: Element::Face, number: None, target: Element::Normal, index: 9, count: 3 },
        Problem::Missing { element: Element::Triangle, number: 4, what: "vertex_indices" },
        Problem::MissingObject { id: 7 },
        Problem::NestedTooDeep { limit: 16 },
        Problem::TooManyPlaced { limit: 100_000 },
        Problem::BufferMissing { buffer: 0, uri: Some("model.bin".to_owned()), trouble: Some(FileTrouble::NotFound) },
        Problem::BufferMissing { buffer: 1, uri: Some("model.bin".to_owned()), trouble: None },
        Problem::BufferMissing { buffer: 0, uri: None, trouble: None },
        Problem::BufferUnreadable { buffer: 0, why: "Invalid symbol 36, offset 4.".to_owned() },
        Problem::BufferTooShort { buffer: 0, needed: 648, found: 600 },
        Problem::AccessorOutOfRange { accessor: 2, end: 888, length: 648 },
        Problem::AccessorType { accessor: 0, purpose: AccessorUse::Positions },
        Problem::AccessorType { accessor: 1, purpose: AccessorUse::Indices },
        Problem::SparseAccessor { accessor: 0 },
    ]
}

fn problem_number(problem: &Problem) -> usize {
    match problem {
        Problem::CannotOpen(_) => 0,
        Problem::CannotRead(_) => 1,
        Problem::Folder => 2,
        Problem::TooLarge { .. } => 3,
        Problem::UnknownType => 4,
        Problem::Empty => 5,
        Problem::NoTriangles => 6,
        Problem::AllZeroArea => 7,
        Problem::NotText(_) => 8,
        Problem::Unreadable { .. } => 9,
        Problem::TooShort { .. } => 10,
        Problem::Truncated { .. } => 11,
        Problem::WrongNumberCount { .. } => 12,
        Problem::NotANumber { .. } => 13,
        Problem::NotFinite { .. } => 14,
        Problem::TooFewCorners { .. } => 15,
        Problem::NotAnIndex { .. } => 16,
        Problem::BadReference { .. } => 17,
        Problem::Missing { .. } => 18,
        Problem::MissingObject { .. } => 19,
        Problem::NestedTooDeep { .. } => 20,
        Problem::TooManyPlaced { .. } => 21,
        Problem::BufferMissing { .. } => 22,
        Problem::BufferUnreadable { .. } => 23,
        Problem::BufferTooShort { .. } => 24,
        Problem::AccessorOutOfRange { .. } => 25,
        Problem::AccessorType { .. } => 26,
        Problem::SparseAccessor { .. } => 27,
    }
}

/// What goes wrong, said by the problems' builders.
fn problem_sentences(t: &Texts) -> Vec<String> {
    let mut said: Vec<String> = every_import_problem()
        .into_iter()
        .enumerate()
        .map(|(n, problem)| {
            let line = (n % 2 == 0).then_some(n + 1);
            problems::load_error(t, &LoadError::Import(ImportError { problem, line }))
        })
        .collect();
    said.push(problems::load_error(t, &LoadError::TooManyTriangles { triangles: 3_000_000, limit: 2_000_000 }));
    let refusals = [
        CorrectionError::NoSuchTriangle(3),
        CorrectionError::LastComponent,
        CorrectionError::NotPositive("pedestal height"),
        CorrectionError::Fraction(1.5),
        CorrectionError::ZeroLength,
    ];
    said.extend(refusals.iter().map(|e| problems::correction_error(t, e)));
    let troubles = [
        FileTrouble::NotFound,
        FileTrouble::NoPermission,
        FileTrouble::DiskFull,
        FileTrouble::Other("Read-only file system".to_owned()),
    ];
    let mut exports: Vec<ExportError> =
        troubles.into_iter().map(|trouble| ExportError::Io { path: "robot.stl".to_owned(), trouble }).collect();
    exports.extend([
        ExportError::Empty,
        ExportError::Usage("--ascii is only for .stl files".to_owned()),
        ExportError::Union(UnionError::Empty),
        ExportError::Union(UnionError::NothingLeft),
        ExportError::Union(UnionError::Engine("the boolean failed".to_owned())),
    ]);
    said.extend(exports.iter().map(|e| problems::export_error(t, e)));
    said.extend(every_warning().iter().map(|w| problems::warning(t, w)));
    said
}

/// One example of every warning a reader gives: `warning_number` fails to compile when a kind is
/// added, and the test then fails until it has an example here.
fn every_warning() -> Vec<Warning> {
    let file = || "robot.mtl".to_owned();
    let colour = ImportError {
        problem: Problem::WrongNumberCount { element: Element::Colour, needed: 3, found: 1 },
        line: Some(2),
    };
    vec![
        Warning::CommaDecimals,
        Warning::MaterialsNotLookedFor { file: file() },
        Warning::MaterialsUnread { file: file(), trouble: FileTrouble::NotFound },
        Warning::MaterialsNotAFile { file: file() },
        Warning::MaterialsTooLarge { file: file(), bytes: 20_000_000 },
        Warning::MaterialsBadLine { file: file(), error: Box::new(colour) },
        Warning::MaterialsBroken { file: file(), detail: "unexpected end".to_owned() },
    ]
}

fn warning_number(warning: &Warning) -> usize {
    match warning {
        Warning::CommaDecimals => 0,
        Warning::MaterialsNotLookedFor { .. } => 1,
        Warning::MaterialsUnread { .. } => 2,
        Warning::MaterialsNotAFile { .. } => 3,
        Warning::MaterialsTooLarge { .. } => 4,
        Warning::MaterialsBadLine { .. } => 5,
        Warning::MaterialsBroken { .. } => 6,
    }
}

/// What the analyses of every bundled model say, their fixes (what each does and why) and their
/// pieces, and the verdicts no bundled model reaches, made from them: in each language of `texts`
/// (the models analysed once for all).
fn analysis_sentences(texts: &[Texts]) -> Vec<Vec<String>> {
    let profile = PrintProfile::default();
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models");
    let mut said = vec![Vec::new(); texts.len()];
    let mut paths: Vec<_> = std::fs::read_dir(&folder).unwrap().map(|e| e.unwrap().path()).collect();
    paths.retain(|p| p.extension().is_some_and(|e| e == "obj"));
    paths.sort();
    for path in paths {
        let loaded = load_path(&path, &ImportOptions::default());
        let report = ModelReport::new("model", &loaded, &profile);
        let model = &loaded.as_ref().unwrap().model;
        let (Some(c), Some(b), Some(s)) = (&report.connectedness, &report.balance, &report.strength) else {
            panic!("{} is analysed", path.display())
        };
        let on = words::OnModel { model, bounds: model.bounds(), profile: &profile, pieces: &c.group_list };
        let fixes = suggestions::suggest(model, c, b, s, &profile);
        let mut strong = s.clone();
        strong.thin_regions.clear();
        strong.deciding = None;
        for (t, said) in texts.iter().zip(&mut said) {
            for medium in [Medium::Coloured, Medium::Plain] {
                said.extend([
                    words::connectedness(t, c, medium),
                    words::balance(t, b, medium),
                    words::strength(t, s, medium),
                ]);
            }
            said.push(words::tilt_wanted(t, &profile));
            said.push(summary::model_report(t, &report, &loaded, &fixes, &profile));
            for fix in &fixes {
                said.push(words::suggestion(t, fix, on));
                said.push(words::suggestion_why(t, fix, on));
            }
            said.extend((0..c.group_list.len()).map(|p| words::piece(t, on, p)));
            said.push(words::strength(t, &strong, Medium::Coloured));
        }
    }
    said
}

/// Every message of `language`, each variable filled with 3.
fn every_message(t: &Texts, language: Language) -> Vec<String> {
    catalogue::messages(language)
        .into_iter()
        .map(|(key, names)| t.fill(&key, &names.iter().map(|n| (n.as_str(), 3usize.into())).collect::<Vec<_>>()))
        .collect()
}

#[test]
fn every_import_problem_and_warning_has_an_example() {
    let numbers: BTreeSet<usize> = every_import_problem().iter().map(problem_number).collect();
    assert_eq!(numbers, (0..28).collect());
    let numbers: BTreeSet<usize> = every_warning().iter().map(warning_number).collect();
    assert_eq!(numbers, (0..7).collect());
}

#[test]
fn no_dutch_message_or_sentence_has_an_english_word_and_every_one_is_filled() {
    let texts = [Texts::of(Language::En), Texts::of(Language::Nl)];
    let mut analysed = analysis_sentences(&texts).into_iter();
    let mut sentences: Vec<Vec<String>> = texts.iter().map(problem_sentences).collect();
    for said in &mut sentences {
        said.extend(analysed.next().unwrap());
    }
    for (language, said) in [Language::En, Language::Nl].iter().zip(&sentences) {
        for s in said {
            assert!(!s.contains('{') && !s.contains('}') && !s.trim().is_empty(), "{language:?}: \"{s}\"");
        }
    }
    let english_only = english_only();
    let dutch = every_message(&texts[1], Language::Nl).into_iter().chain(sentences[1].iter().cloned());
    let leaks: Vec<String> = dutch
        .filter_map(|s| {
            let found: Vec<String> = words_of(&s).filter(|w| english_only.contains(w)).collect();
            (!found.is_empty()).then(|| format!("{found:?} in \"{s}\""))
        })
        .collect();
    assert!(leaks.is_empty(), "English in the Dutch app:\n{}", leaks.join("\n"));
    // The check can fail: the same problems said in English are full of such words.
    let english_problems = problem_sentences(&texts[0]);
    assert!(english_problems.iter().all(|s| words_of(s).any(|w| english_only.contains(&w))), "{english_problems:?}");
}
