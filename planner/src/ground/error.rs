//! Errors of the grounder. Each names the element or feature it is about and,
//! where the source has one, carries its [`Span`] for rendering.

use pddl::Span;
use thiserror::Error;

/// Why grounding failed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum GroundError {
    /// The input uses a feature the grounder does not support.
    #[error("unsupported feature: {feature}")]
    Unsupported { feature: String, span: Span },
    /// A goal is unreachable even in the delete relaxation (TILs counted),
    /// or a PDDL3 constraint no plan can satisfy (`goal` then starts with
    /// `constraint` and says why).
    #[error("no relaxed solution: goal {goal} is unreachable")]
    Unsolvable { goal: String },
    /// A numeric expression the task cannot carry: `total-time` inside a
    /// product or quotient of non-constant parts (other non-linear
    /// expressions are kept as [`crate::task::LinExpr::nonlinear`]).
    #[error("non-linear numeric expression: {what}")]
    NonLinear { what: String, span: Span },
    /// Derived predicates that depend negatively on each other through a cycle.
    #[error("derived predicates cannot be stratified: {} depend negatively on each other", .preds.join(", "))]
    Unstratifiable { preds: Vec<String> },
    /// A name used but never declared.
    #[error("undefined {kind} `{name}`")]
    Undefined {
        kind: &'static str,
        name: String,
        span: Span,
    },
    /// Input the checker should have refused (wrong arity, misplaced construct).
    #[error("invalid input: {what}")]
    Invalid { what: String, span: Span },
    /// The deadline of [`super::GroundOptions`] passed.
    #[error("time limit reached while grounding ({phase})")]
    TimeLimit { phase: &'static str },
    /// The cancel token of [`super::GroundOptions`] was raised.
    #[error("interrupted while grounding ({phase})")]
    Interrupted { phase: &'static str },
    /// More ground elements than [`super::GroundOptions::max_ground_actions`] allows.
    #[error("task too large: more than {limit} ground {what}")]
    TooLarge { what: &'static str, limit: usize },
    /// The reachable ground actions would take more memory than
    /// [`super::GroundOptions::max_bytes`] allows (checked before they are built).
    #[error("task too large: {actions} reachable ground actions would need about {need_mib} MiB, more than the {limit_mib} MiB allowed")]
    MemoryLimit {
        actions: usize,
        need_mib: usize,
        limit_mib: usize,
    },
}

impl GroundError {
    /// Where in the source the error is, when known.
    pub fn span(&self) -> Option<Span> {
        match self {
            GroundError::Unsupported { span, .. }
            | GroundError::NonLinear { span, .. }
            | GroundError::Invalid { span, .. }
            | GroundError::Undefined { span, .. } => (!span.is_dummy()).then_some(*span),
            _ => None,
        }
    }

    pub(crate) fn unsupported(feature: impl Into<String>, span: Span) -> GroundError {
        GroundError::Unsupported {
            feature: feature.into(),
            span,
        }
    }
}
