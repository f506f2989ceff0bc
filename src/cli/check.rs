//! `printready check MODEL...`: every analysis of each model, as a few lines for a person or one
//! JSON document (`--json`), with the suggested fixes (`--suggest`).

use super::{ERROR, ModelOptions, OK, REJECTED, display};
use crate::text::summary;
use clap::Args;
use printready_core::io::import::load_path;
use printready_core::report::{CheckReport, ModelReport};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CheckArgs {
    #[arg(required = true, value_name = "MODEL")]
    pub models: Vec<PathBuf>,
    /// One JSON document for the whole run instead of the summaries.
    #[arg(long)]
    pub json: bool,
    /// List the suggested fixes for what is rejected.
    #[arg(long)]
    pub suggest: bool,
    #[command(flatten)]
    pub options: ModelOptions,
}

pub(super) fn run(args: &CheckArgs) -> Result<u8, String> {
    let profile = args.options.profile()?;
    let reports: Vec<ModelReport> = args
        .models
        .iter()
        .map(|path| {
            let loaded = load_path(path, &args.options.import());
            let mut report = ModelReport::new(&display(path), &loaded, &profile);
            if let (true, Ok(loaded)) = (args.suggest, &loaded) {
                report.add_suggestions(loaded, &profile);
            }
            report
        })
        .collect();
    let status = reports
        .iter()
        .map(|r| match (&r.error, r.approved) {
            (Some(_), _) => ERROR,
            (None, false) => REJECTED,
            (None, true) => OK,
        })
        .max()
        .unwrap_or(OK);
    if args.json {
        let report = CheckReport { models: reports };
        let json = serde_json::to_string_pretty(&report).map_err(|e| format!("cannot write the report: {e}"))?;
        println!("{json}");
    } else {
        for report in &reports {
            print!("{}", summary::model_report(report, &profile));
        }
    }
    Ok(status)
}
