//! The `printready` command: with no subcommand it opens the app, otherwise it runs the CLI.

use clap::Parser;
use printready::cli::{Cli, Command};
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Check(args)) => printready::cli::check(&args),
        Some(Command::Export(args)) => printready::cli::export(&args),
        Some(Command::Fix(args)) => printready::cli::fix(&args),
        Some(Command::Simulate(args)) => printready::cli::simulate_models(&args),
        Some(Command::Doctor(args)) => printready::cli::doctor(&args),
        Some(Command::Report(args)) => printready::cli::report(&args),
        None => printready::cli::open_app(cli),
    }
}
