//! The house rule, kept by a test: the app's modules form layers, each using only those above it,
//! and no modules use each other in a circle. It reads every `crate::` and `super::` path in
//! `src/`, in `use` or written out, and fails naming both files of a use against the layers, or
//! the files of a cycle.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The layers, top first: a module may use its own layer's and those above. Within a layer, no
/// cycle. `crate` is `lib.rs`, which assembles the app from the layers above it.
const LAYERS: &[&[&str]] = &[
    &["third_party"],
    &["text", "palette", "schedule"],
    &["model"],
    &["input"],
    &["steps::step"],
    &["steps::connectedness", "steps::balance", "steps::strength", "steps::suggestions", "steps::export"],
    // `steps` itself gathers the steps' plugins, gate's included.
    &["steps::gate", "steps"],
    &["editing"],
    &["view"],
    &["crate"],
    &["cli"],
];

/// The layer a module is in: that of the longest prefix named in [`LAYERS`].
fn layer_of(module: &str) -> Option<usize> {
    let within = |prefix: &str| module == prefix || module.starts_with(&format!("{prefix}::"));
    LAYERS
        .iter()
        .enumerate()
        .flat_map(|(rank, names)| names.iter().map(move |name| (rank, *name)))
        .filter(|(_, name)| within(name))
        .max_by_key(|(_, name)| name.len())
        .map(|(rank, _)| rank)
}

/// Every module of the crate (`a::b` for `src/a/b.rs` or `src/a/b/mod.rs`; `crate` for `lib.rs`)
/// with its file and source.
fn modules(src: &Path) -> BTreeMap<String, (String, String)> {
    let mut found = BTreeMap::new();
    let mut folders = vec![src.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).unwrap().map(|e| e.unwrap().path()) {
            if entry.is_dir() {
                folders.push(entry);
                continue;
            }
            let relative = entry.strip_prefix(src).unwrap().with_extension("");
            let parts: Vec<String> = relative.iter().map(|p| p.to_string_lossy().into_owned()).collect();
            let module = match parts.as_slice() {
                [only] if only == "lib" => "crate".to_owned(),
                // The binary, and this test, whose strings name paths of their own.
                [only] if only == "main" || only == "layers" => continue,
                [folder @ .., last] if last == "mod" => folder.join("::"),
                all => all.join("::"),
            };
            let file = format!("src/{}", entry.strip_prefix(src).unwrap().display());
            found.insert(module, (file, std::fs::read_to_string(&entry).unwrap()));
        }
    }
    found
}

/// `a::{b, c::{d, e}}` as `a::b`, `a::c::d`, `a::c::e`.
fn expand(path: &str) -> Vec<String> {
    let path: String = path.chars().filter(|c| !c.is_whitespace()).collect();
    let Some(open) = path.find('{') else { return vec![path] };
    let (prefix, inner) = (&path[..open], &path[open + 1..path.len() - 1]);
    let (mut items, mut depth, mut start) = (Vec::new(), 0, 0);
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.push(&inner[start..]);
    items.into_iter().filter(|i| !i.is_empty()).flat_map(|i| expand(&format!("{prefix}{i}"))).collect()
}

/// The paths a module's source names in the crate, in its `use` items and written out in its
/// code, with `super::` made absolute. Comments, attributes and tests are left out.
fn paths_used(module: &str, source: &str) -> Vec<String> {
    let code = source.split("#[cfg(test)]").next().unwrap_or(source);
    let is_code = |l: &&str| !l.trim_start().starts_with("//") && !l.trim_start().starts_with("#[");
    let code: String = code.lines().filter(is_code).collect::<Vec<_>>().join("\n");
    let parent = module.rsplit_once("::").map_or("", |(p, _)| p);
    let mut used = Vec::new();
    for statement in code.split(';') {
        let statement = statement.trim();
        let Some(at) = statement.find("use ") else { continue };
        if !statement[..at].split_whitespace().all(|w| w == "pub" || w.starts_with("pub(")) {
            continue;
        }
        for path in expand(&statement[at + 4..]) {
            if let Some(rest) = path.strip_prefix("super::") {
                used.push(if parent.is_empty() { rest.to_owned() } else { format!("{parent}::{rest}") });
            } else if let Some(rest) = path.strip_prefix("crate::") {
                used.push(rest.to_owned());
            }
        }
    }
    // Paths written out in the code, outside `use`.
    for prefix in ["crate::", "super::"] {
        for (at, _) in code.match_indices(prefix) {
            let before = &code[..at];
            if before.ends_with(|c: char| c.is_alphanumeric() || c == '_' || c == ':')
                || before.trim_end().ends_with("use")
            {
                continue;
            }
            let path: String = code[at + prefix.len()..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            let path = path.trim_end_matches(':');
            used.push(match (prefix, parent) {
                ("super::", "") | ("crate::", _) => path.to_owned(),
                _ => format!("{parent}::{path}"),
            });
        }
    }
    used
}

/// The module a path names: its longest prefix that is a module, or the crate's root.
fn module_named<T>(path: &str, modules: &BTreeMap<String, T>) -> String {
    let parts: Vec<&str> = path.split("::").collect();
    (1..=parts.len())
        .rev()
        .map(|n| parts[..n].join("::"))
        .find(|m| modules.contains_key(m))
        .unwrap_or_else(|| "crate".to_owned())
}

/// Each module and the modules it uses (itself and its own children left out).
fn uses(modules: &BTreeMap<String, (String, String)>) -> BTreeMap<String, BTreeSet<String>> {
    modules
        .iter()
        .map(|(module, (_, source))| {
            let used = paths_used(module, source)
                .iter()
                .map(|p| module_named(p, modules))
                .filter(|m| m != module && !m.starts_with(&format!("{module}::")))
                .collect();
            (module.clone(), used)
        })
        .collect()
}

/// Every use against the layers: the module, and the one it uses that is in a layer below it (or
/// itself alone when it is in no layer).
fn against_the_layers(uses: &BTreeMap<String, BTreeSet<String>>) -> Vec<(String, String)> {
    let mut wrong = Vec::new();
    for (module, used) in uses {
        let Some(rank) = layer_of(module) else {
            wrong.push((module.clone(), module.clone()));
            continue;
        };
        for other in used.iter().filter(|other| layer_of(other).is_some_and(|r| r > rank)) {
            wrong.push((module.clone(), other.clone()));
        }
    }
    wrong
}

/// A cycle of modules using each other, if there is one.
fn a_cycle(uses: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        m: &str,
        uses: &BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(at) = path.iter().position(|p| p == m) {
            return Some(path[at..].iter().cloned().chain([m.to_owned()]).collect());
        }
        if !done.insert(m.to_owned()) {
            return None;
        }
        path.push(m.to_owned());
        let found = uses.get(m).into_iter().flatten().find_map(|next| visit(next, uses, path, done));
        path.pop();
        found
    }
    let mut done = BTreeSet::new();
    uses.keys().find_map(|m| visit(m, uses, &mut Vec::new(), &mut done))
}

/// The crate's modules, and the file of each for the messages.
fn the_crate() -> (BTreeMap<String, BTreeSet<String>>, impl Fn(&str) -> String) {
    let modules = modules(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    let uses = uses(&modules);
    (uses, move |m: &str| modules.get(m).map_or_else(|| m.to_owned(), |(file, _)| file.clone()))
}

#[test]
fn each_module_uses_only_its_layer_and_those_above() {
    let (uses, file) = the_crate();
    let wrong: Vec<String> = against_the_layers(&uses)
        .into_iter()
        .map(|(module, other)| match module == other {
            true => format!("{} is in no layer of LAYERS", file(&module)),
            false => format!("{} uses {}, a layer below it", file(&module), file(&other)),
        })
        .collect();
    assert!(wrong.is_empty(), "against the layers:\n{}", wrong.join("\n"));
}

#[test]
fn no_modules_use_each_other_in_a_circle() {
    let (uses, file) = the_crate();
    if let Some(cycle) = a_cycle(&uses) {
        let files: Vec<String> = cycle.iter().map(|m| file(m)).collect();
        panic!("a cycle: {}", files.join(" uses "));
    }
}

#[test]
fn the_reader_finds_uses_of_every_kind() {
    assert_eq!(expand("a::{b, c::{d, e}}"), ["a::b", "a::c::d", "a::c::e"]);
    let source = "use super::x::Y;\nuse crate::{model::current::A, steps::step::Step};\n#[allow(unused)]\npub(crate) use crate::view::V;\nfn f() { crate::run_app(); super::grab::go(); }\n";
    assert_eq!(
        paths_used("view::paint", source),
        ["view::x::Y", "model::current::A", "steps::step::Step", "view::V", "run_app", "view::grab::go"]
    );
    // A reversed import is caught, naming both modules.
    let uses = BTreeMap::from([("model::load".to_owned(), BTreeSet::from(["view::camera".to_owned()]))]);
    assert_eq!(against_the_layers(&uses), [("model::load".to_owned(), "view::camera".to_owned())]);
    let circle = BTreeMap::from([
        ("steps::balance::a".to_owned(), BTreeSet::from(["steps::balance::b".to_owned()])),
        ("steps::balance::b".to_owned(), BTreeSet::from(["steps::balance::a".to_owned()])),
    ]);
    assert_eq!(a_cycle(&circle).map(|c| c.len()), Some(3));
}

#[test]
fn the_analyses_of_a_revision_share_one_solid_only_the_current_model_builds() {
    // The command line checks files, not the app's revisions; tests build what they check.
    let modules = modules(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    let building: Vec<&str> = modules
        .iter()
        .filter(|(module, (_, source))| {
            let code = source.split("#[cfg(test)]").next().unwrap_or(source);
            !module.starts_with("cli") && code.contains("Solid::build")
        })
        .map(|(_, (file, _))| file.as_str())
        .collect();
    assert_eq!(building, ["src/model/current.rs"], "a solid built apart from the revision's shared one");
}
