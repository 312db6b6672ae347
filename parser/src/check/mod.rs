//! Semantic checks over the AST: names and scopes, arity, argument types,
//! requirements, problem against domain, timed initial literals and fluents,
//! metrics, and plan files against domain and problem.
//!
//! Every finding is a [`Diagnostic`](crate::Diagnostic) with a stable code
//! (listed in [`codes::CODES`] and `docs/diagnostics.md`), a primary label at
//! the offending span, "declared here" labels where useful, and a help line.
//! All findings are reported at once; nothing here panics on any AST.
//!
//! - [`types`]: the resolved type hierarchy ([`types::TypeTable`]), reusable by later phases;
//! - [`summary`]: counts and requirement use, for `tplan check`.

pub mod codes;
mod dialect;
mod domain;
mod env;
mod plan;
mod problem;
mod reqs;
mod suggest;
pub mod summary;
pub mod types;
mod walk;
mod zero;

use crate::ast::{Domain, Plan, Problem, Requirement};
use crate::diagnostic::Diagnostics;
use crate::span::Span;

pub use suggest::did_you_mean;

/// Insertion-ordered map with a fast hasher: iteration (and so every
/// output) follows insertion order, never hash order.
pub type IndexMap<K, V> = indexmap::IndexMap<K, V, rustc_hash::FxBuildHasher>;
/// Insertion-ordered set with a fast hasher.
pub type IndexSet<K> = indexmap::IndexSet<K, rustc_hash::FxBuildHasher>;

/// The result of checking a domain or a problem: diagnostics, the
/// requirements the text uses (first use of each), and the type table.
#[derive(Clone, Debug)]
pub struct Analysis {
    pub diagnostics: Diagnostics,
    used: reqs::Used,
    env: env::Env,
}

impl Analysis {
    /// The requirements used, in [`Requirement::KNOWN`] order, each with its first use.
    pub fn requirements_used(&self) -> Vec<(Requirement, Span)> {
        self.used.sorted()
    }

    /// The type hierarchy and objects (constants; plus objects for a problem).
    pub fn types(&self) -> &types::TypeTable {
        &self.env.types
    }
}

/// Checks a domain on its own.
pub fn check_domain(d: &Domain) -> Diagnostics {
    domain::analyze(d).diagnostics
}

/// Checks a problem against its domain (without repeating the domain's own findings).
pub fn check_problem(d: &Domain, p: &Problem) -> Diagnostics {
    problem::analyze(d, p).diagnostics
}

/// Checks a plan against its domain and problem: actions, arity, objects,
/// argument types, durations. Step order is free (VAL sorts steps by time).
pub fn check_plan(d: &Domain, p: &Problem, plan: &Plan) -> Diagnostics {
    plan::check(d, p, plan)
}

/// [`check_domain`] with the requirement use and the type table.
pub fn analyze_domain(d: &Domain) -> Analysis {
    domain::analyze(d)
}

/// [`check_problem`] with the requirement use and the type table.
pub fn analyze_problem(d: &Domain, p: &Problem) -> Analysis {
    problem::analyze(d, p)
}

#[cfg(test)]
mod tests;
