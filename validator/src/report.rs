//! The result of validating one plan: a plain value that the text, JSON and
//! SVG printers read. Nothing here prints.

use pddl::Span;
use serde::Serialize;

/// VAL's three outcomes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// The plan executes and reaches the goal.
    Valid,
    /// The plan is not executable or misses the goal.
    Invalid,
    /// Execution hit an error (an undefined numeric value, a division by zero):
    /// VAL's "Error occurred in validation attempt".
    Error,
}

/// What went wrong, by kind (stable names in JSON).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailureKind {
    UnknownAction,
    WrongArity,
    UnknownObject,
    WrongType,
    MissingDuration,
    /// A step's condition is false when it happens (at start, at end, or instantaneous).
    Precondition,
    /// An `over all` condition is broken while the action runs.
    Invariant,
    /// The step's duration violates the action's duration constraint.
    Duration,
    /// Two steps in one happening interfere (no moving targets).
    Mutex,
    /// A numeric fluent without a value was read or updated.
    Undefined,
    DivisionByZero,
    /// The goal is false at the end of the plan.
    Goal,
    /// A PDDL3 trajectory constraint is violated.
    Constraint,
    /// A PDDL+ event broke one of VAL's rules (enabled in the initial state,
    /// fired twice at one time, did not falsify its own precondition).
    Event,
}

/// One step of the plan as the validator read it (numbers are 1-based, in file order).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepInfo {
    pub number: usize,
    pub time: f64,
    /// Ground action, `(fly uav origin s1s)`.
    pub action: String,
    /// `None` for an instantaneous action.
    pub duration: Option<f64>,
    #[serde(skip)]
    pub span: Span,
}

impl StepInfo {
    /// End time (the start for an instantaneous action).
    pub fn end(&self) -> f64 {
        self.time + self.duration.unwrap_or(0.0)
    }
}

/// A timed initial literal or fluent.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimedInfo {
    pub time: f64,
    /// `(active p)`, `(not (active p))`, `(= (rewardof s1) 0.9)`.
    pub text: String,
    /// `"til"` or `"tif"`.
    pub kind: &'static str,
}

/// The first failure found; execution stops there, as in VAL.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Failure {
    pub kind: FailureKind,
    /// Time of the happening where it failed (`None` for a plan-reading failure).
    pub time: Option<f64>,
    /// Step numbers involved (1-based).
    pub steps: Vec<usize>,
    /// One-line statement: `(at uav s1s) is false when step 4 starts`.
    pub message: String,
    /// The values involved and what last changed them.
    pub details: Vec<String>,
    /// How to repair the plan.
    pub advice: Vec<String>,
}

/// Violation count of a named preference.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PreferenceInfo {
    pub name: String,
    pub violations: f64,
}

/// One happening of the trace (`-v`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TraceHappening {
    pub time: f64,
    /// `step 3 start: (fly uav a b)`, `timed: (active p)`.
    pub events: Vec<String>,
    /// `+ (at uav b)`, `- (at uav a)`, `(fuel uav) := 3.5 (was 5)`.
    pub changes: Vec<String>,
}

/// The metric of the problem, as printed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MetricInfo {
    /// `"minimize"` or `"maximize"`.
    pub direction: &'static str,
    pub expr: String,
}

/// The validation report of one plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanReport {
    pub verdict: Verdict,
    /// VAL's "Final value" (valid plans only).
    pub value: Option<f64>,
    pub metric: Option<MetricInfo>,
    /// The tolerance ε used.
    pub tolerance: f64,
    /// End of the last step.
    pub makespan: f64,
    /// Number of happenings (distinct time points after ε/10 grouping, TILs included).
    pub happenings: usize,
    pub steps: Vec<StepInfo>,
    pub timed: Vec<TimedInfo>,
    pub failure: Option<Failure>,
    pub warnings: Vec<String>,
    pub preferences: Vec<PreferenceInfo>,
    /// Filled only with `Options::verbose_trace`.
    pub trace: Vec<TraceHappening>,
}

impl PlanReport {
    pub fn is_valid(&self) -> bool {
        self.verdict == Verdict::Valid
    }

    /// The final value of a valid plan.
    pub fn value(&self) -> Option<f64> {
        self.value
    }

    /// One line saying why the plan is not valid.
    pub fn failure_summary(&self) -> Option<String> {
        self.failure.as_ref().map(|f| match f.time {
            Some(t) => format!("at {t:.4}: {}", f.message),
            None => f.message.clone(),
        })
    }
}
