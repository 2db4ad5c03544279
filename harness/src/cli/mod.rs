//! The `railsim` command line: argument parsing and the commands. `main.rs`
//! only maps the result to an exit code.

mod active;
mod analyse;
mod bench;
mod demo;
mod info;
mod output;
mod progress;
mod run;
mod study;
mod study_track;
mod system;
mod track;

pub use run::live_warnings;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// A command's failure, with the exit code it maps to (1 run failure, 2 bad input).
#[derive(Debug)]
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl Failure {
    pub fn bad_input(message: impl Into<String>) -> Failure {
        Failure { code: 2, message: message.into() }
    }
    pub fn run(message: impl Into<String>) -> Failure {
        Failure { code: 1, message: message.into() }
    }
}

impl From<crate::session::RunError> for Failure {
    fn from(e: crate::session::RunError) -> Failure {
        Failure { code: e.exit_code(), message: e.to_string() }
    }
}

impl From<crate::fmi::ImportError> for Failure {
    fn from(e: crate::fmi::ImportError) -> Failure {
        Failure::bad_input(e.to_string())
    }
}

/// Headless FMI 2.0 Co-Simulation runs of the two-axle vehicle FMU (or any FMI 2.0 CS FMU).
#[derive(Debug, Parser)]
#[command(name = "railsim", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The FMU to use when none is given: `$RAILSIM_FMU`, else the project's build output.
pub fn default_fmu() -> PathBuf {
    std::env::var_os("RAILSIM_FMU").map(PathBuf::from).unwrap_or_else(|| PathBuf::from("target/fmu/TwoAxleRailVehicle.fmu"))
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run scenarios (JSON): CSV, units JSON, summary.json and plots per scenario.
    Run(run::Args),
    /// Write a synthesised lateral irregularity record (CSV: distance [m], lateral [m]).
    Track(track::Args),
    /// List an FMU's variables with causality, type, unit, start and description.
    Info(info::Args),
    /// Measure speed side by side: harness through the FMU, the bare model loop, fmpy.
    Bench(bench::Args),
    /// The README's main job: J5 on track110 and steady Tγ in the paper's curve.
    Demo(demo::Args),
    /// Minimise J5 over each layout's free parameters (the paper's Tables 2-3).
    Optimise(study::OptimiseArgs),
    /// Sweeps: J5 against speed, or the comfort/wear trade-off against Kx.
    #[command(subcommand)]
    Sweep(study::SweepCommand),
    /// Everything for both stand-in tracks: report.md, CSV/JSON data, figures.
    Reproduce(study::ReproduceArgs),
    /// Run an SSP 1.0 system of FMUs (Jacobi or Gauss-Seidel, fixed step).
    System(system::Args),
    /// Studies of the shipped systems: `railsim study active` (passive vs skyhook, the train).
    #[command(subcommand)]
    Study(active::StudyCommand),
    /// Linear analysis of a vehicle: modes, stability boundaries, root locus, frequency responses, A B C D.
    Analyse(analyse::Args),
}

pub fn execute(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Run(a) => run::execute(a),
        Command::Track(a) => track::execute(a),
        Command::Info(a) => info::execute(a),
        Command::Bench(a) => bench::execute(a),
        Command::Demo(a) => demo::execute(a),
        Command::Optimise(a) => study::optimise(a),
        Command::Sweep(c) => study::sweep(c),
        Command::Reproduce(a) => study::reproduce(a),
        Command::System(a) => system::execute(a),
        Command::Study(a) => active::execute(a),
        Command::Analyse(a) => analyse::execute(a),
    }
}
