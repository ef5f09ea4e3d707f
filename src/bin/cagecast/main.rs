//! The `cagecast` command line: build cages, retarget embedded geometry, measure fits, and a
//! demo on the bundled characters.

mod cage_command;
mod demo;
mod envelope_input;
mod inputs;
mod measure_command;
mod output_files;
mod progress_display;
mod render;
mod repair_outcome;
mod retarget_command;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "cagecast",
    version,
    about = "Skeleton-driven deformation cages and mean value coordinate retargeting"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build the cage of one character.
    Cage(cage_command::CageArgs),
    /// Map a template's skin and embedded geometry into a target character.
    Retarget(retarget_command::RetargetArgs),
    /// Metro-style surface distances between two meshes.
    Measure(measure_command::MeasureArgs),
    /// Cages, retargeted muscles and fit figures for the bundled sample characters.
    Demo(demo::DemoArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Cage(args) => cage_command::run(&args),
        Command::Retarget(args) => retarget_command::run(&args),
        Command::Measure(args) => measure_command::run(&args).map_err(Into::into),
        Command::Demo(args) => demo::run(&args).map_err(Into::into),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(inputs::Failure { status, message }) => {
            eprintln!("cagecast: error: {message}");
            ExitCode::from(status)
        }
    }
}
