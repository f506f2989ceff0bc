//! `printready fix MODEL --auto -o OUT`: the suggested fixes applied until the model is approved
//! or nothing more helps, then exported.

use super::{ModelOptions, OK, REJECTED, display};
use crate::text::lang::{Language, Texts};
use clap::Args;
use printready_core::io::export::ExportFormat;
use printready_core::io::import::load_path;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct FixArgs {
    #[arg(value_name = "MODEL")]
    pub model: PathBuf,
    /// Apply suggestions until the model is approved or nothing more helps.
    #[arg(long, required = true)]
    pub auto: bool,
    /// Output file: .stl, .3mf or .obj.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// ASCII STL instead of binary.
    #[arg(long)]
    pub ascii: bool,
    /// Write the shells as modelled, overlapping, instead of their union as one closed surface.
    #[arg(long)]
    pub shells: bool,
    #[command(flatten)]
    pub options: ModelOptions,
}

/// Corrections `fix --auto` makes at most: each joins a piece or raises the model once.
const MAX_FIXES: usize = 16;

pub(super) fn run(args: &FixArgs) -> Result<u8, String> {
    let profile = args.options.profile()?;
    let format = ExportFormat::for_path(&args.output, args.ascii).map_err(|e| e.to_string())?;
    let file = display(&args.model);
    let loaded = load_path(&args.model, &args.options.import()).map_err(|e| format!("{file}: cannot be read: {e}"))?;
    let fixed = printready_core::edit::suggestions::auto_fix(&loaded.model, &profile, MAX_FIXES);
    for (k, reason) in fixed.done.iter().enumerate() {
        println!("{}. {reason}", k + 1);
    }
    if fixed.done.is_empty() {
        println!("nothing to correct");
    }
    // Fix says its steps in the core's words, English, and so what the export repaired too.
    let done =
        super::export::write(&Texts::of(Language::En), &fixed.model, &args.output, format, &profile, !args.shells)?;
    let verdict = if fixed.approved { "approved" } else { "still rejected: nothing more helps" };
    println!("{file}: {verdict}; wrote {} ({} triangles)", display(&done.files[0]), done.triangles);
    Ok(if fixed.approved { OK } else { REJECTED })
}
