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
    if plans(&cli) {
        huge_heap::reexec_once();
    } else {
        huge_heap::restore_environment();
    }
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

/// The commands that run the planner under a time limit (where the exit's
/// teardown of a large heap counts against the limit).
fn plans(cli: &Cli) -> bool {
    matches!(cli.command, None | Some(Command::Plan(_)))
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

/// The planner's heap on transparent huge pages (docs/exit-codes.md, "Time
/// limit and exit"; measured in benchmarks/results/overrun.md).
///
/// When the time limit stops a search that holds hundreds of megabytes, the
/// kernel's teardown of the address space at exit (one page-table entry and
/// one page-cache release per 4 KiB page) takes 0.1-0.2 s and pushes the wall
/// time past the limit. With glibc's `glibc.malloc.hugetlb=1` tunable its
/// malloc asks for transparent huge pages for the heap (`madvise`), 512 times
/// fewer pages to tear down. Tunables are read when the process starts, so
/// a planning run started without it re-executes itself once with it set:
/// the same program (`/proc/self/exe`), the same arguments, the same process
/// id, open files, signal dispositions and mask (plain `execv`), hence the
/// same exit codes, stdin/stdout and signal handling. A marker variable keeps
/// it from looping and holds the caller's `GLIBC_TUNABLES`, which the
/// re-executed process puts back, so programs it starts see the caller's
/// environment. `TPLAN_HUGE_HEAP=0` turns it off; a `GLIBC_TUNABLES` that
/// already sets `glibc.malloc.hugetlb` is left as it is.
mod huge_heap {
    use std::ffi::{CString, OsStr, OsString};
    use std::os::unix::ffi::{OsStrExt, OsStringExt};

    pub const TUNABLES: &str = "GLIBC_TUNABLES";
    pub const SETTING: &str = "glibc.malloc.hugetlb=1";
    /// Set in the re-executed process: `-` when the caller had no
    /// `GLIBC_TUNABLES`, else `=` followed by the caller's value.
    pub const MARKER: &str = "TPLAN_HUGE_HEAP_REEXEC";
    /// `0` turns the re-execution off.
    pub const SWITCH: &str = "TPLAN_HUGE_HEAP";

    /// What to do at start-up, given the three variables.
    #[derive(Debug, PartialEq, Eq)]
    pub enum Plan {
        /// Re-execute with these `GLIBC_TUNABLES` and marker values.
        Reexec {
            tunables: OsString,
            marker: OsString,
        },
        /// Already re-executed: put the caller's `GLIBC_TUNABLES` back
        /// (`None`: it had none) and drop the marker.
        Restore { tunables: Option<OsString> },
        /// Nothing to do.
        Keep,
    }

    pub fn plan(tunables: Option<&OsStr>, marker: Option<&OsStr>, switch: Option<&OsStr>) -> Plan {
        if let Some(m) = marker {
            let m = m.as_bytes();
            let tunables = match m.first() {
                Some(b'=') => Some(OsStr::from_bytes(&m[1..]).to_os_string()),
                _ => None,
            };
            return Plan::Restore { tunables };
        }
        if switch.is_some_and(|s| s.as_bytes() == b"0") || !cfg!(target_env = "gnu") {
            return Plan::Keep;
        }
        let caller = tunables.map(OsStr::as_bytes).unwrap_or_default();
        let already = caller
            .split(|&b| b == b':')
            .any(|t| t.starts_with(b"glibc.malloc.hugetlb="));
        if already {
            return Plan::Keep;
        }
        let mut new = caller.to_vec();
        if !new.is_empty() {
            new.push(b':');
        }
        new.extend_from_slice(SETTING.as_bytes());
        let mut marker = Vec::new();
        match tunables {
            Some(t) => {
                marker.push(b'=');
                marker.extend_from_slice(t.as_bytes());
            }
            None => marker.push(b'-'),
        }
        Plan::Reexec {
            tunables: OsString::from_vec(new),
            marker: OsString::from_vec(marker),
        }
    }

    fn current() -> Plan {
        plan(
            std::env::var_os(TUNABLES).as_deref(),
            std::env::var_os(MARKER).as_deref(),
            std::env::var_os(SWITCH).as_deref(),
        )
    }

    /// In a re-executed process, gives the caller's environment back.
    pub fn restore_environment() {
        if let Plan::Restore { tunables } = current() {
            restore(tunables);
        }
    }

    fn restore(tunables: Option<OsString>) {
        // Called from `main` before any thread exists.
        match tunables {
            Some(t) => std::env::set_var(TUNABLES, t),
            None => std::env::remove_var(TUNABLES),
        }
        std::env::remove_var(MARKER);
    }

    /// Re-executes the process with the tunable set, once; returns when it
    /// already was (after restoring the caller's environment), when it is
    /// not wanted, or when `execv` fails (the run goes on without it).
    pub fn reexec_once() {
        let (tunables, marker) = match current() {
            Plan::Reexec { tunables, marker } => (tunables, marker),
            Plan::Restore { tunables } => return restore(tunables),
            Plan::Keep => return,
        };
        let Ok(args) = std::env::args_os()
            .map(|a| CString::new(a.into_vec()))
            .collect::<Result<Vec<CString>, _>>()
        else {
            return;
        };
        let before = std::env::var_os(TUNABLES);
        std::env::set_var(TUNABLES, &tunables);
        std::env::set_var(MARKER, &marker);
        let mut argv: Vec<*const libc::c_char> = args.iter().map(|a| a.as_ptr()).collect();
        argv.push(std::ptr::null());
        // SAFETY: `argv` is a null-terminated array of pointers to
        // NUL-terminated strings that outlive the call; `execv` only returns
        // on failure, and then nothing was changed but the environment.
        unsafe {
            libc::execv(c"/proc/self/exe".as_ptr(), argv.as_ptr());
        }
        restore(before);
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        fn os(s: &str) -> OsString {
            OsString::from(s)
        }

        #[test]
        #[cfg(target_env = "gnu")]
        fn a_first_start_reexecutes_with_the_tunable_added() {
            assert_eq!(
                plan(None, None, None),
                Plan::Reexec {
                    tunables: os(SETTING),
                    marker: os("-")
                }
            );
            assert_eq!(
                plan(Some(&os("glibc.malloc.arena_max=2")), None, Some(&os("1"))),
                Plan::Reexec {
                    tunables: os("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1"),
                    marker: os("=glibc.malloc.arena_max=2")
                }
            );
            assert_eq!(
                plan(Some(&os("")), None, None),
                Plan::Reexec {
                    tunables: os(SETTING),
                    marker: os("=")
                }
            );
        }

        #[test]
        fn the_marker_stops_a_second_reexecution_and_restores_the_callers_value() {
            assert_eq!(
                plan(None, Some(&os("-")), None),
                Plan::Restore { tunables: None }
            );
            assert_eq!(
                plan(Some(&os(SETTING)), Some(&os("=a=1")), None),
                Plan::Restore {
                    tunables: Some(os("a=1"))
                }
            );
            assert_eq!(
                plan(Some(&os(SETTING)), Some(&os("=")), None),
                Plan::Restore {
                    tunables: Some(os(""))
                }
            );
        }

        #[test]
        fn the_switch_or_a_callers_own_hugetlb_setting_keeps_the_process() {
            assert_eq!(plan(None, None, Some(&os("0"))), Plan::Keep);
            assert_eq!(
                plan(Some(&os("glibc.malloc.hugetlb=0")), None, None),
                Plan::Keep
            );
            assert_eq!(
                plan(Some(&os("x=1:glibc.malloc.hugetlb=2")), None, None),
                Plan::Keep
            );
        }
    }
}
