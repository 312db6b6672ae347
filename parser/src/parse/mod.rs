//! Text to AST: domains, problems and plan files.
//!
//! # Design
//! Two layers, both hand-written: a byte-class tokenizer (module `lexer`, the hot
//! loop; comments and whitespace never reach the parser) and a
//! recursive-descent parser over its tokens with one token of lookahead
//! (more when needed, by scanning a copy of the lexer state, which is a
//! single offset). There is no intermediate s-expression tree: parsing goes
//! straight to the typed AST, which halves allocation on large problem files.
//! nom was considered for number lexing, but PDDL numbers are a 30-line
//! scanner plus `str::parse::<f64>`, so no dependency is needed.
//!
//! Nesting is bounded by [`MAX_DEPTH`]: deeper input gets an error, never a
//! stack overflow. At most [`MAX_ERRORS`] diagnostics are reported.
//!
//! # Recovery
//! An error inside a section (`(:action ...)`, `(:init ...)`, ...) is
//! reported and the parser skips to the `)` that closes that section, then
//! goes on with the next one, so several independent mistakes are reported
//! in one run. An error that leaves the structure unknown (end of file
//! inside a list, nesting too deep) stops the parse.
//!
//! # Error codes (syntax)
//! | code | meaning |
//! |---|---|
//! | `E0101` | a character that PDDL does not allow outside comments (non-ASCII, quote, comma, brace, control character) |
//! | `E0102` | unterminated list: the file ends inside a list (the label shows where it was opened) |
//! | `E0103` | something other than the expected token: "expected `)` to close `(:action` opened at 3:1, found `(`", "name expected, found `)`" |
//! | `E0104` | a number was expected or a word looks like a malformed number (`1.2.3`, `1e`) |
//! | `E0105` | unknown keyword: a section (`(:foo`), an action key (`:effects`), a constraint operator (`sometimes`); with a did-you-mean when one is close |
//! | `E0106` | a section or action key given twice |
//! | `E0107` | wrong number of operands of an arithmetic operator (`(- a b c)`, `(* a)`, `(/ a)`) |
//! | `E0108` | lists nested deeper than [`MAX_DEPTH`] (512) |
//! | `E0109` | text after the end of the `(define ...)` form, or an empty input |
//! | `E0110` | a construct used where the grammar does not allow it (a `?variable` as a number, a number as an argument, an object variable compared with a number). `#t`, `?duration` and `total-time` outside their places are syntax-valid and left to `crate::check` |
//! | `E0111` | plan file: a line that is not a plan step (`time: (action args) [duration]`) |
//! | `E0112` | the file is a domain where a problem was expected, or the reverse |

mod cursor;
mod domain;
mod effect;
mod expr;
mod lexer;
pub mod plan;
mod problem;
pub mod strip;
#[cfg(test)]
mod tests;

use crate::ast::{Domain, Plan, Problem};
use crate::diagnostic::Diagnostics;
use crate::span::FileId;
use cursor::Parser;

/// The deepest nesting of lists accepted.
pub const MAX_DEPTH: usize = 512;

/// The most diagnostics one parse reports.
pub const MAX_ERRORS: usize = 50;

/// Stable codes of the syntax diagnostics (see the table in the module docs).
pub mod codes {
    pub const BAD_CHAR: &str = "E0101";
    pub const UNTERMINATED: &str = "E0102";
    pub const EXPECTED: &str = "E0103";
    pub const NUMBER: &str = "E0104";
    pub const UNKNOWN_KEYWORD: &str = "E0105";
    pub const DUPLICATE: &str = "E0106";
    pub const ARITY: &str = "E0107";
    pub const TOO_DEEP: &str = "E0108";
    pub const TRAILING: &str = "E0109";
    pub const MISPLACED: &str = "E0110";
    pub const PLAN_LINE: &str = "E0111";
    pub const WRONG_KIND: &str = "E0112";
}

fn finish<T>(p: Parser<'_>, result: Option<T>) -> Result<T, Diagnostics> {
    match result {
        Some(v) if p.diags.is_empty() => Ok(v),
        _ => Err(Diagnostics(p.diags)),
    }
}

/// Parses a domain file. On failure every error found is returned (at least one).
pub fn parse_domain(text: &str, file: FileId) -> Result<Domain, Diagnostics> {
    let mut p = Parser::new(text, file);
    let d = domain::domain(&mut p);
    finish(p, d)
}

/// Parses a problem file. On failure every error found is returned (at least one).
pub fn parse_problem(text: &str, file: FileId) -> Result<Problem, Diagnostics> {
    let mut p = Parser::new(text, file);
    let d = problem::problem(&mut p);
    finish(p, d)
}

/// Parses a plan file that may hold several plans; see [`plan`] for the format
/// and for the rule that separates plans.
pub fn parse_plans(text: &str, file: FileId) -> Result<Vec<Plan>, Diagnostics> {
    plan::parse_plans(text, file)
}
