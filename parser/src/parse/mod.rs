//! Text to AST. (Being written: this placeholder rejects every input.)

use crate::ast::{Domain, Plan, Problem};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::span::{FileId, Span};

fn not_yet(file: FileId) -> Diagnostics {
    Diagnostics(vec![Diagnostic::error("E0000", "the PDDL parser is not built yet")
        .at(Span::new(file, 0, 0), "here")])
}

/// Parses a domain file.
pub fn parse_domain(_text: &str, file: FileId) -> Result<Domain, Diagnostics> {
    Err(not_yet(file))
}

/// Parses a problem file.
pub fn parse_problem(_text: &str, file: FileId) -> Result<Problem, Diagnostics> {
    Err(not_yet(file))
}

/// Parses a plan file that may hold several plans.
pub fn parse_plans(_text: &str, file: FileId) -> Result<Vec<Plan>, Diagnostics> {
    Err(not_yet(file))
}
