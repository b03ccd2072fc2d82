//! `deformseg`: the command line over the deformseg library.
//!
//! Flags are parsed (clap) into validated library parameters; the library does the work and
//! this binary only prints.

mod args;
mod atomic_write;
mod canvas;
mod convert;
mod demo;
mod evaluate;
mod fit_theta;
mod heatmap;
mod info;
mod npz;
mod progress;
mod report;
mod segment;
mod segment_many;
mod table;
mod theta_plot;
mod usage;

use clap::Parser;

fn main() -> std::process::ExitCode {
    restore_default_sigpipe();
    let cli = args::Cli::parse();
    let outcome = match cli.command {
        args::Command::Segment(args) => segment::run(&args),
        args::Command::Info(args) => info::run(&args),
        args::Command::Convert(args) => convert::run(&args),
        args::Command::Demo(args) => demo::run(&args),
        args::Command::Evaluate(args) => evaluate::run(&args),
        args::Command::FitTheta(args) => fit_theta::run(&args),
        args::Command::SegmentMany(args) => segment_many::run(&args),
    };
    match outcome {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("deformseg: error: {error:#}");
            std::process::ExitCode::from(usage::exit_status(&error))
        }
    }
}

/// Rust ignores SIGPIPE, so printing into a closed pipe (`deformseg … | head`) would panic;
/// the default action ends the process quietly, as command-line tools do.
fn restore_default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
