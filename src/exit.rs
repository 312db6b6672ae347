//! Exit codes, documented in `docs/exit-codes.md` (keep the two in step).
//! Only the binary decides them; libraries return typed errors.

use std::process::ExitCode;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(dead_code)]
pub enum Code {
    /// Everything asked for succeeded (a plan found, every plan valid, input
    /// clean; warnings alone do not fail).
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

impl From<planner::pipeline::ExitKind> for Code {
    fn from(kind: planner::pipeline::ExitKind) -> Code {
        use planner::pipeline::ExitKind;
        match kind {
            ExitKind::Success => Code::Success,
            ExitKind::InputError => Code::InputError,
            ExitKind::Unsupported => Code::Unsupported,
            ExitKind::Unsolvable => Code::Unsolvable,
            ExitKind::NoPlanWithinLimits => Code::NoPlanWithinLimits,
        }
    }
}

impl From<Code> for ExitCode {
    fn from(code: Code) -> ExitCode {
        ExitCode::from(code as u8)
    }
}

#[cfg(test)]
mod tests {
    use super::Code;

    /// The numbers are a public interface (scripts test them): pin them.
    #[test]
    fn numbering_is_stable() {
        let all = [
            (Code::Success, 0),
            (Code::PlanInvalid, 1),
            (Code::Usage, 2),
            (Code::InputError, 3),
            (Code::Unsupported, 4),
            (Code::Unsolvable, 10),
            (Code::NoPlanWithinLimits, 11),
            (Code::Internal, 70),
        ];
        for (code, n) in all {
            assert_eq!(code as u8, n, "{code:?}");
        }
    }
}
