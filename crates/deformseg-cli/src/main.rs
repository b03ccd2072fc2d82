//! `deformseg`: the command line over the deformseg library.
//!
//! Flags are parsed (clap) into validated library parameters; the library does the work and
//! this binary only prints.

mod args;
mod atomic_write;
mod demo;
mod segment;
mod table;

use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = args::Cli::parse();
    let outcome = match cli.command {
        args::Command::Segment(args) => segment::run(&args),
        args::Command::Demo(args) => demo::run(&args),
    };
    match outcome {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("deformseg: error: {error:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
