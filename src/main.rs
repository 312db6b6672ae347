//! The `tplan` command line: flags in, library calls, exit code out.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod cmd;
mod exit;

#[derive(Parser)]
#[command(
    name = "tplan",
    version,
    about = "PDDL temporal planner, validator and search-and-tracking mission generator",
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// `tplan DOMAIN PROBLEM`: plan.
    #[command(flatten)]
    plan: cmd::plan::PlanArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Parse and check a domain, and optionally a problem and a plan.
    Check(cmd::check::CheckArgs),
    /// Validate plans against a domain and problem.
    Validate(cmd::validate::ValidateArgs),
    /// Ground a problem and report the ground task's size.
    Ground(cmd::ground::GroundArgs),
    /// Plan (the same as `tplan DOMAIN PROBLEM`).
    Plan(cmd::plan::PlanArgs),
    /// Generate a search-and-tracking mission (domain, problem, pictures).
    Gen(cmd::gen::GenArgs),
    /// Planning-competition campaign: planners x suites under limits, validated, scored.
    Bench(cmd::bench::BenchArgs),
    /// Simulate search-and-tracking missions: track, lose, plan, dispatch (docs/sim.md).
    Sim(cmd::sim::SimArgs),
}

fn main() -> ExitCode {
    restore_default_sigpipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Check(args)) => cmd::check::run(args),
        Some(Command::Validate(args)) => cmd::validate::run(args),
        Some(Command::Ground(args)) => cmd::ground::run(args),
        Some(Command::Plan(args)) => cmd::plan::run(args),
        Some(Command::Gen(args)) => cmd::gen::run(args),
        Some(Command::Bench(args)) => cmd::bench::run(args),
        Some(Command::Sim(args)) => cmd::sim::run(args),
        None => cmd::plan::run(cli.plan),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            exit::Code::InputError.into()
        }
    }
}

/// Rust ignores SIGPIPE, so a write to a closed pipe (`tplan validate -v ... |
/// head`) fails, and `println!` panics on the failure. A command-line tool
/// should end quietly as `cat` does: with the default action a closed stdout
/// ends the process by SIGPIPE (docs/exit-codes.md). Files written through
/// `pddl::output` are replaced whole, so none is left half-written.
fn restore_default_sigpipe() {
    // SAFETY: called first thing in `main`, before any thread exists; it sets
    // the disposition of one signal to its default, which has no handler.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
