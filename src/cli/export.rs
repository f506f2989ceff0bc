//! `printready export MODEL -o OUT`: the model for the slicer at its print size, as its shells or
//! (`--solid`) as one closed surface; a rejected model only with `--force`.

use super::{LanguageArg, ModelOptions, OK, REJECTED, display};
use crate::text::lang::{Texts, figure};
use crate::text::{problems, summary};
use clap::Args;
use printready_core::io::export::{ExportFormat, Exported, export as export_shells, export_solid};
use printready_core::io::import::load_path;
use printready_core::report::ModelReport;
use printready_core::{Model, PrintProfile};
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct ExportArgs {
    #[arg(value_name = "MODEL")]
    pub model: PathBuf,
    /// Output file: .stl, .3mf or .obj (with its .mtl beside it).
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// ASCII STL instead of binary.
    #[arg(long)]
    pub ascii: bool,
    /// Export even when the checks reject the model.
    #[arg(long)]
    pub force: bool,
    /// Write the union of all shells as one closed surface, so the slicer has nothing to repair.
    #[arg(long)]
    pub solid: bool,
    #[command(flatten)]
    pub options: ModelOptions,
    #[command(flatten)]
    pub language: LanguageArg,
}

pub(super) fn run(args: &ExportArgs) -> Result<u8, String> {
    let profile = args.options.profile()?;
    let t = Texts::of(args.language.language());
    let format = ExportFormat::for_path(&args.output, args.ascii).map_err(|e| e.to_string())?;
    let file = display(&args.model);
    let loaded = load_path(&args.model, &args.options.import());
    let report = ModelReport::new(&file, &loaded, &profile);
    if !report.approved && !args.force {
        print!("{}", summary::model_report(&t, &report, &loaded, &[], &profile));
        eprintln!("printready: {}", t.get("export_rejected"));
        return Ok(REJECTED);
    }
    let loaded = loaded.map_err(|e| {
        t.fill("summary_unreadable", &[("file", file.into()), ("why", problems::import_error(&t, &e).into())])
    })?;
    let done = write(&t, &loaded.model, &args.output, format, &profile, args.solid)?;
    let names: Vec<String> = done.files.iter().map(|p| display(p)).collect();
    println!(
        "{}",
        t.fill(
            "export_wrote",
            &[
                ("files", names.join(", ").into()),
                ("triangles", done.triangles.into()),
                ("x_mm", figure(done.size_mm.x, 1)),
                ("y_mm", figure(done.size_mm.y, 1)),
                ("z_mm", figure(done.size_mm.z, 1)),
            ]
        )
    );
    Ok(OK)
}

/// Exports `model` at the profile's size, as one solid or as its shells, saying what was repaired.
pub(super) fn write(
    t: &Texts,
    model: &Model,
    path: &Path,
    format: ExportFormat,
    profile: &PrintProfile,
    solid: bool,
) -> Result<Exported, String> {
    let done = if solid {
        export_solid(model, path, format, profile)
    } else {
        export_shells(model, path, format, profile.target_size_mm)
    }
    .map_err(|e| e.to_string())?;
    for sentence in summary::repairs(t, &done.repairs) {
        println!("{sentence}");
    }
    Ok(done)
}
