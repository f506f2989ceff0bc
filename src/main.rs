//! The `printready` command: with no subcommand it opens the app, otherwise it runs the CLI.

use clap::Parser;
use printready::cli::Cli;
use std::process::ExitCode;

fn main() -> ExitCode {
    Cli::parse().run()
}
