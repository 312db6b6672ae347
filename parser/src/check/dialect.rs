//! Notes on the departures from the PDDL grammar the parser accepts
//! ([`crate::ast::Dialect`]): what common writers (Unified Planning's
//! `PDDLWriter`, ...) emit, read in the standard way. A note never changes
//! the exit code; it says how the text was read.

use super::codes;
use crate::ast::{Dialect, DialectKind};
use crate::diagnostic::{Diagnostic, Diagnostics, Severity};

/// One note per recorded departure.
pub fn notes(dialects: &[Dialect], diags: &mut Diagnostics) {
    for d in dialects {
        let note = match d.kind {
            DialectKind::ConstraintList => Diagnostic::warning(
                codes::CONSTRAINT_LIST,
                "several constraints in one `:constraints` section are read as their conjunction",
            )
            .at(d.span, "read as `(and ...)` of these")
            .note("PDDL 3 has one constraint per section; Unified Planning's writer lists several")
            .help("wrap them in `(and ...)` to be standard"),
            DialectKind::TimedAssign => Diagnostic::warning(
                codes::TIMED_ASSIGN,
                "a timed initial effect `(at t (assign (f) v))` is read as `(at t (= (f) v))`",
            )
            .at(d.span, "read as a timed initial fluent")
            .note("the PDDL 2.2 grammar writes timed initial fluents with `=`; Unified Planning writes `assign` (`:timed-initial-effects`)")
            .help("write `(= (f) v)` to be standard"),
        };
        diags.push(Diagnostic {
            severity: Severity::Note,
            ..note
        });
    }
}
