//! `printready report FOLDER... -o report.html`: every model of a class checked (in parallel, with
//! a progress bar), written as one self-contained page a teacher opens in a browser and prints:
//! per model a picture in the colours of the step that fails (the app's own `--picture`
//! screenshot), the three verdicts and what to fix in a child's words, the suggested fixes, the
//! size and, where PrusaSlicer is installed, its print time and filament. The models that need the
//! child's attention come first; one that cannot be read gets a row that says why.

use super::{ERROR, LanguageArg, OK, ProfileArg, REJECTED, display};
use crate::steps::step::Step;
use crate::text::lang::{Language, Texts, figure};
use crate::text::problems;
use crate::text::words::{self, Medium};
use crate::view::screenshot::Shot;
use base64::Engine;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use printready_core::edit::suggestions::{Suggestion, suggest};
use printready_core::io::export::{ExportFormat, export_solid, write_atomically};
use printready_core::io::import::{ImportError, ImportOptions, load_path};
use printready_core::io::library::{Entry, Verdicts, find_models, remember_verdicts};
use printready_core::report::ModelReport;
use printready_core::{Model, PrintProfile, parallel};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[derive(Args, Debug)]
pub struct ReportArgs {
    /// The class's folders (their `.printready` autosave folders are left out).
    #[arg(required = true, value_name = "FOLDER")]
    pub folders: Vec<PathBuf>,
    /// The page to write.
    #[arg(short, long, value_name = "report.html")]
    pub output: PathBuf,
    /// Ask PrusaSlicer for the print time of at most this many models (all by default).
    #[arg(long, value_name = "N")]
    pub estimates: Option<usize>,
    #[command(flatten)]
    pub profile: ProfileArg,
    #[command(flatten)]
    pub language: LanguageArg,
}

pub(super) fn run(args: &ReportArgs) -> Result<u8, String> {
    let profile = args.profile.load()?;
    let language = args.language.language();
    let written =
        write_report(&args.folders, &args.output, &profile, args.profile.profile.as_deref(), language, args.estimates)?;
    let said = Texts::of(language).fill(
        "report_written",
        &[
            ("page", display(&args.output).into()),
            ("attention", written.rejected.into()),
            ("unreadable", written.unreadable.into()),
            ("ready", written.ready.into()),
        ],
    );
    println!("{said}");
    Ok(if written.unreadable > 0 {
        ERROR
    } else if written.rejected > 0 {
        REJECTED
    } else {
        OK
    })
}

/// The longest the app may take over one picture before the report goes on without the rest.
const PICTURE_TIMEOUT: Duration = Duration::from_secs(120);

/// One model, checked.
struct Row {
    entry: Entry,
    checked: Result<Checked, ImportError>,
    picture: Option<Vec<u8>>,
    /// PrusaSlicer's estimate, or why there is none; `None` when it was not asked.
    estimate: Option<Result<Estimate, String>>,
}

struct Checked {
    model: Model,
    report: ModelReport,
    suggestions: Vec<Suggestion>,
}

impl Checked {
    /// The first step that rejects the model: its picture shows that step's colours.
    fn failing_step(&self) -> Option<Step> {
        Step::CHECKS.into_iter().zip(verdicts(&self.report)).find(|(_, approved)| !approved).map(|(step, _)| step)
    }
}

impl Row {
    /// Unreadable first, then rejected with the most failing steps, then ready to print.
    fn attention(&self) -> (u8, usize) {
        match &self.checked {
            Err(_) => (0, 0),
            Ok(c) if !c.report.approved => (1, verdicts(&c.report).iter().filter(|v| **v).count()),
            Ok(_) => (2, 0),
        }
    }
}

/// Whether each of the three checks approves, in the order of [`Step::CHECKS`].
fn verdicts(r: &ModelReport) -> [bool; 3] {
    [
        r.connectedness.as_ref().is_some_and(|c| c.approved),
        r.balance.as_ref().is_some_and(|b| b.approved),
        r.strength.as_ref().is_some_and(|s| s.approved),
    ]
}

/// What PrusaSlicer says printing it takes.
struct Estimate {
    time: String,
    filament_m: f64,
    filament_g: f64,
}

/// The outcome of a report: how many models were unreadable, rejected and ready.
pub struct Written {
    pub unreadable: usize,
    pub rejected: usize,
    pub ready: usize,
}

/// Checks the models in `folders` and writes the page to `output`. `estimates`: at most this many
/// models get PrusaSlicer's estimate (slicing takes a while per model).
pub fn write_report(
    folders: &[PathBuf],
    output: &Path,
    profile: &PrintProfile,
    profile_file: Option<&Path>,
    language: Language,
    estimates: Option<usize>,
) -> Result<Written, String> {
    // The children's models: Blocks' own auto-saves are not theirs to print.
    let entries = find_models(folders).models;
    let files: Vec<PathBuf> = entries.iter().map(|e| e.file.clone()).collect();
    if files.is_empty() {
        return Err(format!("no models found in {}", list(folders)));
    }
    let texts = Texts::of(language);
    let progress = ProgressBar::new(files.len() as u64 * 2)
        .with_style(ProgressStyle::with_template("{msg:>10} [{bar:30}] {pos}/{len}").map_err(|e| e.to_string())?);
    progress.set_message("checking");
    // One model per core, each analysis on one thread: many small models spread best that way.
    let checked = parallel::map(&files, |path| {
        let done = parallel::with_threads(1, || check(path, profile));
        progress.inc(1);
        done
    });
    progress.set_message("pictures");
    let display = super::window_display().ok();
    let folder = tempfile::tempdir().map_err(|e| format!("a folder for the pictures: {e}"))?;
    // The readable models, each at the step that fails (its first view where none does).
    let shots: Vec<Option<Shot>> = files
        .iter()
        .zip(&checked)
        .enumerate()
        .map(|(n, (path, checked))| {
            let step = checked.as_ref().ok()?.failing_step().unwrap_or(Step::Import);
            Some(Shot { model: path.clone(), step, file: folder.path().join(format!("{n}.png")) })
        })
        .collect();
    let taken: Vec<Shot> = shots.iter().flatten().cloned().collect();
    if display.is_some() {
        take_pictures(&taken, language, profile_file, &progress);
    }
    let pictures: Vec<Option<Vec<u8>>> = shots
        .iter()
        .map(|shot| shot.as_ref().and_then(|shot| std::fs::read(&shot.file).ok()).filter(|png| !png.is_empty()))
        .collect();
    progress.finish_and_clear();
    let mut rows: Vec<Row> = entries
        .into_iter()
        .zip(checked)
        .zip(pictures)
        .map(|((entry, checked), picture)| Row { entry, checked, picture, estimate: None })
        .collect();
    rows.sort_by(|a, b| a.attention().cmp(&b.attention()).then_with(|| a.entry.name.cmp(&b.entry.name)));
    let slicer = which_slicer();
    if let Some(slicer) = &slicer {
        let readable = rows.iter_mut().filter_map(|r| r.checked.as_ref().ok().map(|c| (c, &mut r.estimate)));
        for (c, estimate) in readable.take(estimates.unwrap_or(usize::MAX)) {
            *estimate = Some(slice(slicer, &c.model, profile).and_then(|gcode| estimate_of(&gcode)));
        }
    }
    let notes = [
        display.is_none().then(|| texts.get("report_no_pictures")),
        slicer.is_none().then(|| texts.get("report_no_slicer")),
    ];
    let html = page(&rows, folders, profile, &texts, &notes.into_iter().flatten().collect::<Vec<_>>());
    write_atomically(output, |w| w.write_all(html.as_bytes())).map_err(|e| e.to_string())?;
    let count = |level: u8| rows.iter().filter(|r| r.attention().0 == level).count();
    Ok(Written { unreadable: count(0), rejected: count(1), ready: count(2) })
}

fn list(folders: &[PathBuf]) -> String {
    folders.iter().map(|f| f.display().to_string()).collect::<Vec<_>>().join(", ")
}

/// Checks one model; its verdicts are kept beside it for the app's Models window.
fn check(path: &Path, profile: &PrintProfile) -> Result<Checked, ImportError> {
    let loaded = load_path(path, &ImportOptions::default());
    let report = ModelReport::new(&path.display().to_string(), &loaded, profile);
    let loaded = loaded?;
    let [one_piece, stands, strong] = verdicts(&report);
    // A class folder the report may not write to keeps no verdicts: the report is the same.
    let _ = remember_verdicts(path, Verdicts { one_piece, stands, strong });
    let suggestions = match (&report.connectedness, &report.balance, &report.strength) {
        (Some(c), Some(b), Some(s)) if !report.approved => suggest(&loaded.model, c, b, s, profile),
        _ => Vec::new(),
    };
    Ok(Checked { model: loaded.model, report, suggestions })
}

/// The app's own pictures (`--pictures`) of the models at their steps, all in one launch: each
/// saved to its shot's file; the app is stopped once it takes longer than [`PICTURE_TIMEOUT`]
/// over one of them.
fn take_pictures(shots: &[Shot], language: Language, profile_file: Option<&Path>, progress: &ProgressBar) {
    let Ok(mut list) = tempfile::NamedTempFile::new() else { return };
    let lines: String = shots.iter().map(Shot::line).collect();
    if shots.is_empty() || list.write_all(lines.as_bytes()).is_err() {
        return;
    }
    let Ok(exe) = std::env::current_exe() else { return };
    let mut command = Command::new(exe);
    command
        .args(["--flat", "--lang", language.key(), "--pictures"])
        .arg(list.path())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    if let Some(file) = profile_file {
        command.arg("--profile").arg(file);
    }
    let Ok(mut child) = command.spawn() else { return };
    let started = progress.position();
    let (mut saved, mut last_saved) = (0, Instant::now());
    loop {
        match child.try_wait() {
            Ok(None) if last_saved.elapsed() < PICTURE_TIMEOUT => std::thread::sleep(Duration::from_millis(100)),
            Ok(None) | Err(_) => {
                let _ = child.kill();
                let _ = child.wait();
                return;
            }
            Ok(Some(_)) => return,
        }
        let now = shots.iter().filter(|shot| shot.file.exists()).count();
        if now > saved {
            (saved, last_saved) = (now, Instant::now());
            progress.set_position(started + saved as u64);
        }
    }
}

fn which_slicer() -> Option<PathBuf> {
    let found = Command::new("prusa-slicer").arg("--help").stdout(Stdio::null()).stderr(Stdio::null()).status();
    found.is_ok().then(|| PathBuf::from("prusa-slicer"))
}

/// PrusaSlicer's option for each setting of the profile it has a setting for, so the print time
/// and filament are for the print the analyses checked.
fn slicer_options(profile: &PrintProfile) -> Vec<String> {
    [
        ("nozzle-diameter", profile.nozzle_mm.to_string()),
        ("extrusion-width", profile.line_width_mm.to_string()),
        ("layer-height", profile.layer_height_mm.to_string()),
        ("perimeters", profile.perimeters.to_string()),
        ("top-solid-layers", profile.top_bottom_layers.to_string()),
        ("bottom-solid-layers", profile.top_bottom_layers.to_string()),
        ("fill-density", format!("{}%", profile.infill * 100.0)),
        ("filament-density", profile.density_g_cm3.to_string()),
    ]
    .into_iter()
    .map(|(option, value)| format!("--{option}={value}"))
    .collect()
}

/// The G-code PrusaSlicer makes of the model's solid at print size, or why it made none.
fn slice(slicer: &Path, model: &Model, profile: &PrintProfile) -> Result<String, String> {
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let (stl, gcode) = (dir.path().join("print.stl"), dir.path().join("print.gcode"));
    export_solid(model, &stl, ExportFormat::StlBinary, profile).map_err(|e| e.to_string())?;
    let sliced = Command::new(slicer)
        .args(slicer_options(profile))
        .args(["--export-gcode", "--output"])
        .arg(&gcode)
        .arg(&stl)
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("PrusaSlicer does not start: {e}"))?;
    if !sliced.status.success() {
        let said = String::from_utf8_lossy(&sliced.stderr);
        let why = said.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("no reason given");
        return Err(format!("PrusaSlicer could not slice it: {}", why.trim()));
    }
    std::fs::read_to_string(&gcode).map_err(|e| format!("PrusaSlicer wrote no G-code: {e}"))
}

/// What PrusaSlicer's G-code says printing it takes.
fn estimate_of(gcode: &str) -> Result<Estimate, String> {
    let value = |key: &str| gcode.lines().find_map(|l| l.strip_prefix(key)).map(str::trim);
    let number = |key: &str| value(key).and_then(|v| v.parse::<f64>().ok());
    let missing = |what: &str| format!("PrusaSlicer's G-code gives no {what}");
    Ok(Estimate {
        time: value("; estimated printing time (normal mode) =").ok_or_else(|| missing("print time"))?.to_owned(),
        filament_m: number("; filament used [mm] =").ok_or_else(|| missing("filament length"))? / 1000.0,
        filament_g: number("; filament used [g] =").ok_or_else(|| missing("filament weight"))?,
    })
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

const STYLE: &str = "
body { font-family: system-ui, sans-serif; margin: 2em; color: #222; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
p.summary { margin-top: 0; color: #555; }
table { border-collapse: collapse; width: 100%; }
th, td { border-bottom: 1px solid #ccc; padding: 0.5em; vertical-align: top; text-align: left; }
th { background: #f3f3f3; }
tr { break-inside: avoid; }
td.picture img { width: 240px; border-radius: 4px; display: block; }
td.name b { font-size: 1.1em; }
.folder, .small { color: #666; font-size: 0.85em; }
.yes { color: #1a7f37; font-weight: bold; }
.no { color: #c0392b; font-weight: bold; }
tr.unreadable td { background: #fdecea; }
ul { margin: 0; padding-left: 1.2em; }
@media print { body { margin: 1cm; } td.picture img { width: 180px; } }
";

fn page(rows: &[Row], folders: &[PathBuf], profile: &PrintProfile, t: &Texts, notes: &[String]) -> String {
    let count = |level: u8| rows.iter().filter(|r| r.attention().0 == level).count();
    let mut html = String::new();
    let _ = write!(
        html,
        "<!doctype html>\n<html lang=\"{}\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n<p class=\"summary\">{}</p>\n",
        t.get("language_code"),
        escape(&t.get("report_title")),
        escape(&t.get("report_title")),
        escape(&t.fill(
            "report_summary",
            &[
                ("models", rows.len().into()),
                ("folders", list(folders).into()),
                ("attention", count(1).into()),
                ("unreadable", count(0).into()),
                ("ready", count(2).into()),
                ("size_mm", figure(profile.target_size_mm, 0)),
            ]
        ))
    );
    for note in notes {
        let _ = writeln!(html, "<p class=\"small\">{}</p>", escape(note));
    }
    let headings = [
        "report_model",
        "report_picture",
        "step_connectedness",
        "step_balance",
        "step_strength",
        "report_todo",
        "report_size",
        "report_print",
    ];
    html += "<table>\n<thead><tr>";
    for key in headings {
        let _ = write!(html, "<th>{}</th>", escape(&t.get(key)));
    }
    html += "</tr></thead>\n<tbody>\n";
    for row in rows {
        html += &table_row(row, profile, t);
    }
    html += "</tbody>\n</table>\n</body>\n</html>\n";
    html
}

/// What the child is to do: nothing, or the suggested fixes, or that no fix was found.
fn what_to_do(checked: &Checked, profile: &PrintProfile, t: &Texts) -> String {
    if checked.report.approved {
        escape(&t.get("report_ready"))
    } else if checked.suggestions.is_empty() {
        escape(&t.get("report_no_fix"))
    } else {
        let pieces = checked.report.connectedness.as_ref().map_or(&[][..], |c| &c.group_list);
        let on = words::OnModel { model: &checked.model, bounds: checked.model.bounds(), profile, pieces };
        let items: String =
            checked.suggestions.iter().map(|s| format!("<li>{}</li>", escape(&words::suggestion(t, s, on)))).collect();
        format!("<ul>{items}</ul>")
    }
}

fn table_row(row: &Row, profile: &PrintProfile, t: &Texts) -> String {
    let name = &row.entry.name;
    let folder = row.entry.file.parent().map_or_else(String::new, |p| p.display().to_string());
    let name_cell =
        format!("<td class=\"name\"><b>{}</b><br><span class=\"folder\">{}</span></td>", escape(name), escape(&folder));
    let checked = match &row.checked {
        Ok(checked) => checked,
        Err(why) => {
            return format!(
                "<tr class=\"model unreadable\">{name_cell}<td colspan=\"7\">{}</td></tr>\n",
                escape(&t.fill("report_unreadable", &[("why", problems::import_error(t, why).into())]))
            );
        }
    };
    let r = &checked.report;
    let picture = row.picture.as_ref().map_or_else(String::new, |png| {
        format!(
            "<img alt=\"{}\" src=\"data:image/png;base64,{}\">",
            escape(name),
            base64::engine::general_purpose::STANDARD.encode(png)
        )
    });
    let verdict = |approved: bool, said: Option<String>| {
        let (class, mark) = if approved { ("yes", "✔") } else { ("no", "✖") };
        format!("<td><span class=\"{class}\">{mark}</span> {}</td>", escape(&said.unwrap_or_default()))
    };
    let [one_piece, stands, strong] = verdicts(r);
    let todo = what_to_do(checked, profile, t);
    let size = r.model.as_ref().map_or_else(String::new, |m| {
        let [x, y, z] = m.size_mm.map(|mm| figure(mm, 0));
        format!(
            "{}<br><span class=\"small\">{}</span>",
            escape(&t.fill("report_size_mm", &[("x_mm", x), ("y_mm", y), ("z_mm", z)])),
            escape(&t.fill("report_triangles", &[("triangles", checked.model.triangles.len().into())]))
        )
    });
    let estimate = match &row.estimate {
        Some(Ok(e)) => {
            let filament =
                t.fill("report_filament", &[("metres", figure(e.filament_m, 1)), ("grams", figure(e.filament_g, 0))]);
            format!("{}<br><span class=\"small\">{}</span>", escape(&e.time), escape(&filament))
        }
        Some(Err(why)) => format!("<span class=\"small\">{}</span>", escape(why)),
        None => String::new(),
    };
    format!(
        "<tr class=\"model\">{name_cell}<td class=\"picture\">{picture}</td>{}{}{}<td>{todo}</td><td>{size}</td><td>{estimate}</td></tr>\n",
        verdict(one_piece, r.connectedness.as_ref().map(|c| words::connectedness(t, c, Medium::Coloured))),
        verdict(stands, r.balance.as_ref().map(|b| words::balance(t, b, Medium::Coloured))),
        verdict(strong, r.strength.as_ref().map(|s| words::strength(t, s, Medium::Coloured))),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slicer_prints_with_the_profiles_settings_and_weighs_its_filament() {
        let Some(slicer) = which_slicer() else {
            assert!(std::env::var("CI").is_err(), "prusa-slicer missing under CI");
            return eprintln!("prusa-slicer not installed: the slicing check skipped");
        };
        let model = load_path(&crate::sample_model_path(), &ImportOptions::default()).unwrap().model;
        // Each away from PrusaSlicer's own default, and from our profile's.
        let profile = PrintProfile {
            nozzle_mm: 0.5,
            line_width_mm: 0.55,
            layer_height_mm: 0.25,
            perimeters: 4,
            top_bottom_layers: 5,
            infill: 0.35,
            density_g_cm3: 2.0,
            ..PrintProfile::default()
        };
        let gcode = slice(&slicer, &model, &profile).unwrap();
        for setting in [
            "; layer_height = 0.25",
            "; perimeters = 4",
            "; top_solid_layers = 5",
            "; bottom_solid_layers = 5",
            "; fill_density = 35%",
            "; nozzle_diameter = 0.5",
            "; extrusion_width = 0.55",
            "; filament_density = 2",
        ] {
            assert!(gcode.lines().any(|l| l == setting), "{setting} not in the G-code's settings");
        }
        let estimate = estimate_of(&gcode).unwrap();
        let cm3: f64 =
            gcode.lines().find_map(|l| l.strip_prefix("; filament used [cm3] =")).unwrap().trim().parse().unwrap();
        assert!((estimate.filament_g - 2.0 * cm3).abs() < 0.1, "{} g of {cm3} cm3", estimate.filament_g);
    }

    #[test]
    fn g_code_without_an_estimate_says_what_is_missing() {
        let missing = estimate_of("G1 X0\n").err().unwrap();
        assert_eq!(missing, "PrusaSlicer's G-code gives no print time");
    }
}
