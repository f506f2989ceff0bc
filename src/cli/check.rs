//! `printready check MODEL...`: every analysis of each model, as a few lines for a person or one
//! JSON document (`--json`), with the suggested fixes (`--suggest`), and where the time went
//! (`--timings`, on stderr). A folder stands for every model the class library finds in it (a
//! Blocks save once, its auto-saves left out).

use super::{ERROR, LanguageArg, ModelOptions, OK, REJECTED, display};
use crate::text::lang::Texts;
use crate::text::summary;
use clap::Args;
use printready_core::io::import::load_path;
use printready_core::io::library::find_models;
use printready_core::report::{CheckReport, ModelReport};
use printready_core::timing;
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Model files, or folders: each model in a folder is checked.
    #[arg(required = true, value_name = "MODEL")]
    pub models: Vec<PathBuf>,
    /// One JSON document for the whole run instead of the summaries.
    #[arg(long)]
    pub json: bool,
    /// List the suggested fixes for what is rejected.
    #[arg(long)]
    pub suggest: bool,
    /// Print to stderr, per model, the time of each stage of the check and the peak memory.
    #[arg(long)]
    pub timings: bool,
    #[command(flatten)]
    pub options: ModelOptions,
    /// The summaries' language (the JSON document has none).
    #[command(flatten)]
    pub language: LanguageArg,
}

pub(super) fn run(args: &CheckArgs) -> Result<u8, String> {
    let profile = args.options.profile()?;
    let texts = Texts::of(args.language.language());
    let models = models_to_check(&args.models)?;
    // Each model's report, and its summary, said while the model is still at hand.
    let checked: Vec<(ModelReport, String)> = models
        .iter()
        .map(|path| {
            let check = || {
                let loaded = load_path(path, &args.options.import());
                let mut report = ModelReport::new(&display(path), &loaded, &profile);
                let fixes = match (args.suggest, &loaded) {
                    (true, Ok(loaded)) => report.add_suggestions(loaded, &profile),
                    _ => Vec::new(),
                };
                let said = if args.json {
                    String::new()
                } else {
                    summary::model_report(&texts, &report, &loaded, &fixes, &profile)
                };
                (report, said)
            };
            if !args.timings {
                return check();
            }
            reset_peak_memory();
            let start = Instant::now();
            let (checked, stages) = timing::recording(check);
            eprint!("{}", timings_table(&checked.0.file, start.elapsed(), &stages, peak_memory_mb()));
            checked
        })
        .collect();
    let status = checked
        .iter()
        .map(|(report, _)| report)
        .map(|r| match (&r.error, r.approved) {
            (Some(_), _) => ERROR,
            (None, false) => REJECTED,
            (None, true) => OK,
        })
        .max()
        .unwrap_or(OK);
    if args.json {
        let report = CheckReport { models: checked.into_iter().map(|(report, _)| report).collect() };
        let json = serde_json::to_string_pretty(&report).map_err(|e| format!("cannot write the report: {e}"))?;
        println!("{json}");
    } else {
        for (_, said) in &checked {
            print!("{said}");
        }
    }
    Ok(status)
}

/// The files to check: each model file as given, each folder's models as the library finds them.
fn models_to_check(given: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for path in given {
        if !path.is_dir() {
            files.push(path.clone());
            continue;
        }
        let found = find_models(std::slice::from_ref(path)).models;
        if found.is_empty() {
            return Err(format!("no models found in {}", display(path)));
        }
        files.extend(found.into_iter().map(|entry| entry.file));
    }
    Ok(files)
}

/// The stages of a check, in the order they start; the thesis's baseline and the thickness run
/// beside the solid and the analyses of it, the print density and then the finite elements and
/// buckling beside connectedness and then balance and the sections, balance beside the sections.
const STAGES: [&str; 13] = [
    "read",
    "weld and clean",
    "solid",
    "connectedness",
    "print density",
    "balance",
    "thickness",
    "sections",
    "section loads",
    "finite elements",
    "buckling",
    "thesis baseline",
    "suggestions",
];

/// A model's timings: the whole check, each stage (summed where it ran in several pieces), the
/// peak memory.
fn timings_table(file: &str, total: Duration, stages: &[(&str, Duration)], peak_mb: Option<f64>) -> String {
    let peak = peak_mb.map_or_else(|| "peak memory not known here".to_owned(), |mb| format!("peak memory {mb:.0} MB"));
    let mut table = format!("{file}: {:.3} s in all, {peak}\n", total.as_secs_f64());
    for name in STAGES {
        let times: Vec<Duration> = stages.iter().filter(|(stage, _)| *stage == name).map(|(_, t)| *t).collect();
        if !times.is_empty() {
            table += &format!("  {name:<16} {:>8.3} s\n", times.iter().sum::<Duration>().as_secs_f64());
        }
    }
    table
        + "  (the thesis baseline and thickness run while the solid is built and analysed; the print density,\n"
        + "  finite elements and buckling beside connectedness, balance and the sections)\n"
}

/// Starts the process's peak memory afresh, so the next reading is one model's (Linux).
fn reset_peak_memory() {
    // Writing 5 to clear_refs resets the peak resident size (Linux 4.0 on); elsewhere nothing.
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The process's peak resident memory since the last reset, in megabytes (Linux).
fn peak_memory_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|line| line.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_timings_table_sums_each_stage_in_the_order_they_run() {
        let ms = Duration::from_millis;
        let stages = [("solid", ms(20)), ("read", ms(5)), ("sections", ms(10)), ("sections", ms(15))];
        let table = timings_table("seesaw.obj", ms(60), &stages, Some(42.4));
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines[0], "seesaw.obj: 0.060 s in all, peak memory 42 MB");
        assert_eq!(lines[1], "  read                0.005 s");
        assert_eq!(lines[2], "  solid               0.020 s");
        assert_eq!(lines[3], "  sections            0.025 s");
        assert_eq!(lines.len(), 6, "a line a stage run, and the two of the footnote");
    }
}
