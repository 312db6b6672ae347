//! `pddl`: the tplan front end.
//!
//! - [`ast`]: the syntax tree (PDDL 1.2 - 3.1 + timed initial fluents), spans on every node;
//! - [`parse`]: text to AST for domains, problems and plan files;
//! - [`check`]: name resolution, arity and type checks, requirement warnings;
//! - [`print`](mod@print): AST back to canonical PDDL (parse ∘ print is the identity on ASTs);
//! - [`render`]: diagnostics as rustc-style snippets;
//! - [`load`]: read files into a [`SourceMap`] and parse and check them in one call;
//! - [`output`]: result files written whole or not at all (every tool of the workspace writes through it).

pub mod ast;
pub mod check;
pub mod corpus;
pub mod diagnostic;
pub mod load;
pub mod output;
pub mod parse;
pub mod print;
pub mod render;
pub mod span;
pub mod symbol;

pub use diagnostic::{Diagnostic, Diagnostics, Label, Severity};
pub use span::{FileId, SourceFile, SourceMap, Span};
pub use symbol::Symbol;
