//! Exit codes, documented in `docs/exit-codes.md`. Only the binary decides them.

use std::process::ExitCode;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(dead_code)]
pub enum Code {
    /// Everything asked for succeeded (a plan found, every plan valid, input clean).
    Success = 0,
    /// `validate`: at least one plan is invalid.
    PlanInvalid = 1,
    /// Bad command-line usage (clap's own code).
    Usage = 2,
    /// The input cannot be read, parsed or checked (file:line:col diagnostics on stderr).
    InputError = 3,
    /// The input uses a feature this command does not support (named on stderr).
    Unsupported = 4,
    /// The problem was proved unsolvable.
    Unsolvable = 10,
    /// No plan within the time or memory limit (not proved unsolvable).
    NoPlanWithinLimits = 11,
    /// A bug in tplan.
    Internal = 70,
}

impl From<Code> for ExitCode {
    fn from(code: Code) -> ExitCode {
        ExitCode::from(code as u8)
    }
}
