//! Every diagnostic code the loader and the checker emit, with a one-line
//! meaning. `docs/diagnostics.md` lists them all (a test keeps the two in step).
//!
//! Ranges: `E00xx` reading files, `E01xx` syntax (the parser), `E02xx` /
//! `W02xx` domain and problem semantics, `N02xx` notes on the accepted
//! departures from the grammar (dialects), `E03xx` / `W03xx` plan files.

/// A file cannot be read.
pub const READ_FAILED: &str = "E0001";
/// A file is not valid UTF-8.
pub const NOT_UTF8: &str = "E0002";
/// Plan files were given without a problem.
pub const PLAN_WITHOUT_PROBLEM: &str = "E0003";

pub const UNDECLARED_TYPE: &str = "E0201";
pub const UNDECLARED_PREDICATE: &str = "E0202";
pub const UNDECLARED_FUNCTION: &str = "E0203";
pub const UNDECLARED_OBJECT: &str = "E0204";
pub const UNBOUND_VARIABLE: &str = "E0205";
pub const WRONG_ARITY: &str = "E0206";
pub const TYPE_MISMATCH: &str = "E0207";
pub const DUPLICATE_DECLARATION: &str = "E0208";
pub const DUPLICATE_VARIABLE: &str = "E0209";
pub const PREDICATE_AS_FUNCTION: &str = "E0210";
pub const FUNCTION_AS_PREDICATE: &str = "E0211";
pub const DURATION_OUTSIDE_DURATIVE: &str = "E0212";
pub const CONTINUOUS_TIME_MISUSE: &str = "E0213";
pub const METRIC_ONLY_EXPRESSION: &str = "E0214";
pub const UNDECLARED_PREFERENCE: &str = "E0215";
pub const EFFECT_ON_DERIVED: &str = "E0216";
pub const TIF_ON_NON_FUNCTION: &str = "E0217";
pub const TIL_ON_NON_PREDICATE: &str = "E0218";
pub const NEGATIVE_TIMED_INIT: &str = "E0219";
pub const METRIC_UNDEFINED_FLUENT: &str = "E0220";
pub const OBJECT_FLUENT_MISUSE: &str = "E0221";
pub const TYPE_CYCLE: &str = "E0222";
pub const VARIABLE_NOT_ALLOWED: &str = "E0223";
pub const DERIVED_NOT_PREDICATE: &str = "E0224";
pub const PROCESS_EFFECT_NOT_CONTINUOUS: &str = "E0230";

pub const MISSING_REQUIREMENT: &str = "W0201";
pub const UNKNOWN_REQUIREMENT: &str = "W0202";
pub const DOMAIN_NAME_MISMATCH: &str = "W0203";
pub const DUPLICATE_METRIC: &str = "W0204";
pub const DUPLICATE_INIT_VALUE: &str = "W0205";
pub const OBJECT_REDECLARES_CONSTANT: &str = "W0206";
pub const NON_POSITIVE_DURATION_CONSTRAINT: &str = "W0207";
pub const DUPLICATE_OBJECT: &str = "W0208";
pub const INIT_UNDECLARED_PREDICATE: &str = "W0209";
pub const GOAL_UNDECLARED_PREDICATE: &str = "W0210";
pub const ZERO_DURATION: &str = "W0211";

pub const CONSTRAINT_LIST: &str = "N0230";
pub const TIMED_ASSIGN: &str = "N0231";

pub const PLAN_UNKNOWN_ACTION: &str = "E0301";
pub const PLAN_WRONG_ARITY: &str = "E0302";
pub const PLAN_UNKNOWN_OBJECT: &str = "E0303";
pub const PLAN_TYPE_MISMATCH: &str = "E0304";
pub const PLAN_MISSING_DURATION: &str = "E0305";
pub const PLAN_NEGATIVE_DURATION: &str = "E0306";
pub const PLAN_NEGATIVE_TIME: &str = "E0307";
pub const PLAN_MISSING_TIME: &str = "E0308";
pub const PLAN_DURATION_ON_INSTANT: &str = "W0301";
pub const PLAN_EMPTY: &str = "W0302";

/// `(code, meaning)` for every code above, in order.
pub const CODES: &[(&str, &str)] = &[
    (
        READ_FAILED,
        "a file cannot be read (missing, a directory, no permission)",
    ),
    (
        NOT_UTF8,
        "a file is not valid UTF-8 (binary data, another encoding)",
    ),
    (
        PLAN_WITHOUT_PROBLEM,
        "plan files were given without a problem file",
    ),
    (
        UNDECLARED_TYPE,
        "a type is used but not declared in `:types`",
    ),
    (
        UNDECLARED_PREDICATE,
        "a predicate is used but not declared in `:predicates`",
    ),
    (
        UNDECLARED_FUNCTION,
        "a function is used but not declared in `:functions`",
    ),
    (
        UNDECLARED_OBJECT,
        "a name is neither a domain constant nor a problem object",
    ),
    (
        UNBOUND_VARIABLE,
        "a variable `?x` is not a parameter or a quantified variable in scope",
    ),
    (
        WRONG_ARITY,
        "a predicate or function is applied to the wrong number of arguments",
    ),
    (
        TYPE_MISMATCH,
        "an argument's type does not fit the parameter's type",
    ),
    (
        DUPLICATE_DECLARATION,
        "a predicate, function or action is declared twice",
    ),
    (
        DUPLICATE_VARIABLE,
        "a parameter or quantified variable appears twice in one list",
    ),
    (
        PREDICATE_AS_FUNCTION,
        "a predicate is used where a numeric function is expected",
    ),
    (
        FUNCTION_AS_PREDICATE,
        "a function is used where a predicate (a fact) is expected",
    ),
    (
        DURATION_OUTSIDE_DURATIVE,
        "`?duration` is used outside a durative action",
    ),
    (
        CONTINUOUS_TIME_MISUSE,
        "`#t` is used outside a continuous effect",
    ),
    (
        METRIC_ONLY_EXPRESSION,
        "`total-time` or `is-violated` is used outside `:metric`",
    ),
    (
        UNDECLARED_PREFERENCE,
        "`is-violated` names a preference that no goal or constraint declares",
    ),
    (
        EFFECT_ON_DERIVED,
        "an action effect adds or deletes a derived predicate",
    ),
    (
        TIF_ON_NON_FUNCTION,
        "a timed initial fluent assigns something that is not a numeric function",
    ),
    (
        TIL_ON_NON_PREDICATE,
        "a timed initial literal names something that is not a predicate",
    ),
    (
        NEGATIVE_TIMED_INIT,
        "a timed initial literal or fluent happens at a negative time",
    ),
    (
        METRIC_UNDEFINED_FLUENT,
        "the metric reads a fluent that is never given a value",
    ),
    (
        OBJECT_FLUENT_MISUSE,
        "an object fluent is used as a number, or a numeric fluent as an object",
    ),
    (TYPE_CYCLE, "the type hierarchy has a cycle"),
    (
        VARIABLE_NOT_ALLOWED,
        "a variable appears where only objects may stand (init, metric)",
    ),
    (
        DERIVED_NOT_PREDICATE,
        "a `:derived` rule defines a name that is not a declared predicate",
    ),
    (
        PROCESS_EFFECT_NOT_CONTINUOUS,
        "a PDDL+ process has an effect that is not continuous change `(increase (f) (* #t e))`",
    ),
    (
        MISSING_REQUIREMENT,
        "a feature is used without its `:requirements` flag (VAL warns too)",
    ),
    (
        UNKNOWN_REQUIREMENT,
        "a `:requirements` flag tplan does not know (ignored)",
    ),
    (
        DOMAIN_NAME_MISMATCH,
        "the problem's `(:domain ...)` differs from the domain's name",
    ),
    (
        DUPLICATE_METRIC,
        "the problem has several `:metric` sections; the last one counts",
    ),
    (
        DUPLICATE_INIT_VALUE,
        "a fluent is given two values in `:init`; the last one counts",
    ),
    (
        OBJECT_REDECLARES_CONSTANT,
        "a problem object has the name of a domain constant",
    ),
    (
        NON_POSITIVE_DURATION_CONSTRAINT,
        "a duration constraint fixes a negative duration",
    ),
    (
        ZERO_DURATION,
        "a durative action's duration is fixed to 0: its start and end would coincide, so no plan can use it",
    ),
    (
        DUPLICATE_OBJECT,
        "an object or constant is declared twice; it has every type it was given",
    ),
    (
        GOAL_UNDECLARED_PREDICATE,
        "the problem's goal names an undeclared predicate: that goal can never hold",
    ),
    (
        INIT_UNDECLARED_PREDICATE,
        "an `:init` fact names an undeclared predicate; no action can read it, so it is ignored",
    ),
    (
        CONSTRAINT_LIST,
        "several constraints in one `:constraints` section, read as their conjunction (note)",
    ),
    (
        TIMED_ASSIGN,
        "a timed initial effect `(at t (assign (f) v))`, read as `(at t (= (f) v))` (note)",
    ),
    (
        PLAN_UNKNOWN_ACTION,
        "a plan step names an action the domain does not declare",
    ),
    (
        PLAN_WRONG_ARITY,
        "a plan step has the wrong number of arguments",
    ),
    (
        PLAN_UNKNOWN_OBJECT,
        "a plan step names an object the problem does not declare",
    ),
    (
        PLAN_TYPE_MISMATCH,
        "a plan step's argument does not fit the parameter's type",
    ),
    (
        PLAN_MISSING_DURATION,
        "a durative action's step has no `[duration]`",
    ),
    (PLAN_NEGATIVE_DURATION, "a plan step's duration is negative"),
    (PLAN_NEGATIVE_TIME, "a plan step starts at a negative time"),
    (
        PLAN_MISSING_TIME,
        "a durative action's step has no start time",
    ),
    (
        PLAN_DURATION_ON_INSTANT,
        "an instantaneous action's step has a `[duration]` (ignored)",
    ),
    (PLAN_EMPTY, "a plan file holds no steps"),
];
