//! The PDDL abstract syntax tree: PDDL 1.2, 2.1 (levels 1-4), 2.2 (derived
//! predicates, timed initial literals), timed initial fluents, and the PDDL
//! 3.0/3.1 syntax (preferences, constraints, action costs, object fluents).
//!
//! Every node carries a [`Span`]. Names are case-insensitive: [`Name::sym`] is
//! the canonical lowercase symbol used for equality and hashing, and
//! [`Name::orig`] keeps the spelling of the source for display. Variables are
//! stored without their leading `?`.
//!
//! The tree is syntax, not meaning: it holds whatever the grammar admits,
//! including constructs a later phase refuses (for example a preference inside
//! an action precondition). `crate::check` resolves and checks names, arities
//! and types.

use crate::span::Span;
use crate::symbol::Symbol;
use std::fmt;
use std::hash::{Hash, Hasher};

/// A name as written: canonical lowercase symbol, original spelling, and position.
/// Two names are equal when their canonical symbols are, wherever they stand.
#[derive(Clone, Copy)]
pub struct Name {
    pub sym: Symbol,
    pub orig: Symbol,
    pub span: Span,
}

impl Name {
    pub fn new(text: &str, span: Span) -> Name {
        Name {
            sym: Symbol::intern_lower(text),
            orig: Symbol::intern(text),
            span,
        }
    }

    /// The canonical (lowercase) text.
    pub fn as_str(&self) -> &'static str {
        self.sym.as_str()
    }
}

impl PartialEq for Name {
    fn eq(&self, other: &Name) -> bool {
        self.sym == other.sym
    }
}

impl Eq for Name {}

impl Hash for Name {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.sym.hash(state)
    }
}

impl fmt::Debug for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.orig.as_str())
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.orig.as_str())
    }
}

/// `t` or `(either t1 t2 ...)`.
#[derive(Clone, Debug, PartialEq)]
pub enum TypeRef {
    Single(Name),
    Either(Vec<Name>, Span),
}

/// An entry of a typed list: `name - type`. `ty` is `None` when the source
/// gave no type (the entry is then of type `object`).
#[derive(Clone, Debug, PartialEq)]
pub struct Typed {
    pub name: Name,
    pub ty: Option<TypeRef>,
}

/// A requirement flag such as `:durative-actions`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Requirement {
    Strips,
    Typing,
    NegativePreconditions,
    DisjunctivePreconditions,
    Equality,
    ExistentialPreconditions,
    UniversalPreconditions,
    QuantifiedPreconditions,
    ConditionalEffects,
    Fluents,
    NumericFluents,
    ObjectFluents,
    Adl,
    DurativeActions,
    DurationInequalities,
    ContinuousEffects,
    DerivedPredicates,
    TimedInitialLiterals,
    Preferences,
    Constraints,
    ActionCosts,
    /// `:timed-initial-effects` (Unified Planning's flag for timed initial
    /// fluents): implies `:timed-initial-literals`.
    TimedInitialEffects,
    /// `:time` (PDDL+, Fox & Long 2006: processes and events).
    Time,
    /// Any flag this front end does not know, kept by name (the checker warns).
    Other(Symbol),
}

impl Requirement {
    /// Every requirement this crate knows, in declaration order.
    pub const KNOWN: [Requirement; 23] = [
        Requirement::Strips,
        Requirement::Typing,
        Requirement::NegativePreconditions,
        Requirement::DisjunctivePreconditions,
        Requirement::Equality,
        Requirement::ExistentialPreconditions,
        Requirement::UniversalPreconditions,
        Requirement::QuantifiedPreconditions,
        Requirement::ConditionalEffects,
        Requirement::Fluents,
        Requirement::NumericFluents,
        Requirement::ObjectFluents,
        Requirement::Adl,
        Requirement::DurativeActions,
        Requirement::DurationInequalities,
        Requirement::ContinuousEffects,
        Requirement::DerivedPredicates,
        Requirement::TimedInitialLiterals,
        Requirement::Preferences,
        Requirement::Constraints,
        Requirement::ActionCosts,
        Requirement::TimedInitialEffects,
        Requirement::Time,
    ];

    /// The flag as written in PDDL, with its leading colon.
    pub fn keyword(self) -> &'static str {
        match self {
            Requirement::Strips => ":strips",
            Requirement::Typing => ":typing",
            Requirement::NegativePreconditions => ":negative-preconditions",
            Requirement::DisjunctivePreconditions => ":disjunctive-preconditions",
            Requirement::Equality => ":equality",
            Requirement::ExistentialPreconditions => ":existential-preconditions",
            Requirement::UniversalPreconditions => ":universal-preconditions",
            Requirement::QuantifiedPreconditions => ":quantified-preconditions",
            Requirement::ConditionalEffects => ":conditional-effects",
            Requirement::Fluents => ":fluents",
            Requirement::NumericFluents => ":numeric-fluents",
            Requirement::ObjectFluents => ":object-fluents",
            Requirement::Adl => ":adl",
            Requirement::DurativeActions => ":durative-actions",
            Requirement::DurationInequalities => ":duration-inequalities",
            Requirement::ContinuousEffects => ":continuous-effects",
            Requirement::DerivedPredicates => ":derived-predicates",
            Requirement::TimedInitialLiterals => ":timed-initial-literals",
            Requirement::Preferences => ":preferences",
            Requirement::Constraints => ":constraints",
            Requirement::ActionCosts => ":action-costs",
            Requirement::TimedInitialEffects => ":timed-initial-effects",
            Requirement::Time => ":time",
            Requirement::Other(s) => s.as_str(),
        }
    }

    /// Parses a flag (case-insensitive, with its colon); unknown flags become `Other`.
    pub fn from_keyword(text: &str) -> Requirement {
        let lower = text.to_ascii_lowercase();
        Requirement::KNOWN
            .iter()
            .copied()
            .find(|r| r.keyword() == lower)
            .unwrap_or_else(|| Requirement::Other(Symbol::intern(&lower)))
    }

    /// The flags this one implies (`:adl` implies `:strips`, `:typing`, ...),
    /// not including itself.
    pub fn implied(self) -> &'static [Requirement] {
        use Requirement::*;
        match self {
            Adl => &[
                Strips,
                Typing,
                NegativePreconditions,
                DisjunctivePreconditions,
                Equality,
                ExistentialPreconditions,
                UniversalPreconditions,
                QuantifiedPreconditions,
                ConditionalEffects,
            ],
            QuantifiedPreconditions => &[ExistentialPreconditions, UniversalPreconditions],
            Fluents => &[NumericFluents, ObjectFluents],
            TimedInitialLiterals => &[DurativeActions],
            TimedInitialEffects => &[TimedInitialLiterals, DurativeActions],
            Time => &[ContinuousEffects, NumericFluents],
            _ => &[],
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct RequirementDecl {
    pub req: Requirement,
    pub span: Span,
}

/// A term: a variable (`?x`, stored as `x`), an object or constant name, or
/// (PDDL 3.1 object fluents) a function application. The rare function
/// case is boxed so a term stays small (24 bytes): argument lists are the
/// bulk of a large problem's tree.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    Var(Name),
    Const(Name),
    Function(Box<FluentTerm>),
}

impl Term {
    pub fn span(&self) -> Span {
        match self {
            Term::Var(n) | Term::Const(n) => n.span,
            Term::Function(f) => f.span,
        }
    }
}

/// The arguments of an atom or fluent. Up to two are stored inline (no heap
/// allocation): a large problem is mostly atoms and fluents of one or two
/// arguments, and one allocation per element was a fifth of the parse. Reads
/// as a slice (`&args[..]`, `args.iter()`, `args.len()`); build one with
/// `collect()`, `Args::new()`, `Args::from_vec` or `smallvec::smallvec!`.
pub type Args = smallvec::SmallVec<[Term; 2]>;

/// A predicate applied to terms: `(at ?uav s1s)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Atom {
    pub pred: Name,
    pub args: Args,
    pub span: Span,
}

/// A function applied to terms: `(rewardof spiral1)`; zero-ary `(reward)` or a bare `reward`.
#[derive(Clone, Debug, PartialEq)]
pub struct FluentTerm {
    pub func: Name,
    pub args: Args,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

impl BinOp {
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct NumExpr {
    pub kind: NumExprKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum NumExprKind {
    Number(f64),
    Fluent(FluentTerm),
    /// `(op e1 e2 ...)`: `+` and `*` take two or more operands (PDDL 3.1
    /// allows n-ary), `-` and `/` exactly two.
    Op(BinOp, Vec<NumExpr>),
    /// Unary minus `(- e)`.
    Neg(Box<NumExpr>),
    /// `?duration` (in duration constraints, conditions and effects of durative actions).
    Duration,
    /// `#t` (in continuous effects).
    ContinuousTime,
    /// `total-time` / `(total-time)` (metrics only).
    TotalTime,
    /// `(is-violated pref)` (metrics only).
    IsViolated(Name),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CompOp {
    Lt,
    Le,
    Eq,
    Ge,
    Gt,
}

impl CompOp {
    pub fn symbol(self) -> &'static str {
        match self {
            CompOp::Lt => "<",
            CompOp::Le => "<=",
            CompOp::Eq => "=",
            CompOp::Ge => ">=",
            CompOp::Gt => ">",
        }
    }
}

/// A goal description (preconditions, goals, derived-predicate bodies, and the
/// conditions inside timed conditions).
#[derive(Clone, Debug, PartialEq)]
pub struct Gd {
    pub kind: GdKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum GdKind {
    /// `(and ...)`; `()` is an empty `And`.
    And(Vec<Gd>),
    Or(Vec<Gd>),
    Not(Box<Gd>),
    Imply(Box<Gd>, Box<Gd>),
    Exists(Vec<Typed>, Box<Gd>),
    Forall(Vec<Typed>, Box<Gd>),
    Atom(Atom),
    /// Object equality `(= t1 t2)` (`:equality`, or object fluents).
    Equality(Term, Term),
    /// Numeric comparison `(op e1 e2)`.
    Compare(CompOp, NumExpr, NumExpr),
    /// `(preference [name] gd)` (PDDL 3).
    Preference(Option<Name>, Box<Gd>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TimeSpec {
    Start,
    End,
}

/// The condition of a durative action.
#[derive(Clone, Debug, PartialEq)]
pub struct DurGd {
    pub kind: DurGdKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum DurGdKind {
    And(Vec<DurGd>),
    /// `(at start gd)` / `(at end gd)`.
    At(TimeSpec, Gd),
    /// `(over all gd)`.
    OverAll(Gd),
    Forall(Vec<Typed>, Box<DurGd>),
    Preference(Option<Name>, Box<DurGd>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AssignOp {
    Assign,
    Increase,
    Decrease,
    ScaleUp,
    ScaleDown,
}

impl AssignOp {
    pub fn keyword(self) -> &'static str {
        match self {
            AssignOp::Assign => "assign",
            AssignOp::Increase => "increase",
            AssignOp::Decrease => "decrease",
            AssignOp::ScaleUp => "scale-up",
            AssignOp::ScaleDown => "scale-down",
        }
    }
}

/// An effect of an instantaneous action, or inside `(at start ...)` / `(at end ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Effect {
    pub kind: EffectKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum EffectKind {
    And(Vec<Effect>),
    Forall(Vec<Typed>, Box<Effect>),
    When(Gd, Box<Effect>),
    Add(Atom),
    Del(Atom),
    /// Numeric update `(op (f args) expr)`.
    Assign(AssignOp, FluentTerm, NumExpr),
    /// Object-fluent assignment `(assign (f args) t)`; `None` is `undefined`.
    AssignObject(FluentTerm, Option<Term>),
}

/// The effect of a durative action.
#[derive(Clone, Debug, PartialEq)]
pub struct DurEffect {
    pub kind: DurEffectKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum DurEffectKind {
    And(Vec<DurEffect>),
    /// `(at start eff)` / `(at end eff)`.
    At(TimeSpec, Effect),
    Forall(Vec<Typed>, Box<DurEffect>),
    /// `(when dur-gd timed-effect)`.
    When(DurGd, Box<DurEffect>),
    /// Continuous change `(increase (f args) (* #t e))`; `rate` is the
    /// expression as written, containing [`NumExprKind::ContinuousTime`].
    Continuous(AssignOp, FluentTerm, NumExpr),
}

/// `:duration` of a durative action.
#[derive(Clone, Debug, PartialEq)]
pub struct DurationConstraint {
    pub kind: DurationKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum DurationKind {
    /// `()` : no constraint.
    None,
    And(Vec<DurationConstraint>),
    /// `(op ?duration expr)` with op among `<=`, `>=`, `=` (`<`, `>` kept if written).
    Simple(CompOp, NumExpr),
    /// `(at start|end (op ?duration expr))`.
    At(TimeSpec, Box<DurationConstraint>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Action {
    pub name: Name,
    pub params: Vec<Typed>,
    pub precondition: Option<Gd>,
    pub effect: Option<Effect>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct DurativeAction {
    pub name: Name,
    pub params: Vec<Typed>,
    pub duration: DurationConstraint,
    pub condition: Option<DurGd>,
    pub effect: Option<DurEffect>,
    pub span: Span,
}

/// `(:derived (p ?x - t) gd)`.
#[derive(Clone, Debug, PartialEq)]
pub struct DerivedPredicate {
    pub pred: Name,
    pub params: Vec<Typed>,
    pub body: Gd,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct PredicateDecl {
    pub name: Name,
    pub params: Vec<Typed>,
    pub span: Span,
}

/// What a function returns: a number (also `- number` or untyped), or an object type.
#[derive(Clone, Debug, PartialEq)]
pub enum FunctionType {
    /// No type was written (PDDL 2.1 style): numeric.
    Unspecified,
    Number,
    Object(TypeRef),
}

#[derive(Clone, Debug, PartialEq)]
pub struct FunctionDecl {
    pub name: Name,
    pub params: Vec<Typed>,
    pub ty: FunctionType,
    pub span: Span,
}

/// A PDDL 3 constraint (`:constraints` in domain or problem).
#[derive(Clone, Debug, PartialEq)]
pub struct Con {
    pub kind: ConKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ConKind {
    And(Vec<Con>),
    Forall(Vec<Typed>, Box<Con>),
    Preference(Option<Name>, Box<Con>),
    AtEnd(Gd),
    Always(Gd),
    Sometime(Gd),
    Within(f64, Gd),
    AtMostOnce(Gd),
    SometimeAfter(Gd, Gd),
    SometimeBefore(Gd, Gd),
    AlwaysWithin(f64, Gd, Gd),
    HoldDuring(f64, f64, Gd),
    HoldAfter(f64, Gd),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    pub name: Name,
    pub requirements: Vec<RequirementDecl>,
    /// `(:types a b - c ...)`: each declared type with its parent(s).
    pub types: Vec<Typed>,
    pub constants: Vec<Typed>,
    pub predicates: Vec<PredicateDecl>,
    pub functions: Vec<FunctionDecl>,
    pub constraints: Option<Con>,
    pub actions: Vec<Action>,
    pub durative_actions: Vec<DurativeAction>,
    pub derived: Vec<DerivedPredicate>,
    /// PDDL+ `(:process ...)` sections (Fox & Long 2006): while the
    /// precondition holds, the continuous effects (`(increase f (* #t e))`)
    /// act. Stored as an [`Action`]: same parts, different meaning.
    pub processes: Vec<Action>,
    /// PDDL+ `(:event ...)` sections: the effect happens as soon as the
    /// precondition holds. Stored as an [`Action`].
    pub events: Vec<Action>,
    /// Forms the parser accepted although the grammar does not have them
    /// (what common writers emit); the checker notes each one.
    pub dialects: Vec<Dialect>,
    pub span: Span,
}

/// A departure from the PDDL grammar that the parser accepts because common
/// writers (Unified Planning's `PDDLWriter`, ...) emit it. The tree holds the
/// standard reading; this records where and what, so the checker can say so.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dialect {
    pub kind: DialectKind,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DialectKind {
    /// `(:constraints c1 c2 ...)`: several constraints in one section, read
    /// as `(and c1 c2 ...)`.
    ConstraintList,
    /// `(at t (assign (f) v))` in `:init` (UP's `:timed-initial-effects`),
    /// read as the timed initial fluent `(at t (= (f) v))`.
    TimedAssign,
}

/// An element of `:init`.
#[derive(Clone, Debug, PartialEq)]
pub struct InitElem {
    pub kind: InitKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum InitKind {
    Atom(Atom),
    /// `(not (p ...))` (allowed, and meaningful inside a timed initial literal).
    NotAtom(Atom),
    /// `(= (f args) 3.5)`.
    NumAssign(FluentTerm, f64),
    /// `(= (f args) obj)` (object fluents).
    ObjAssign(FluentTerm, Name),
    /// `(at 253 elem)`: a timed initial literal (atom / negated atom) or a
    /// timed initial fluent (numeric or object assignment).
    At(f64, Box<InitElem>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Optimization {
    Minimize,
    Maximize,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    pub direction: Optimization,
    pub expr: NumExpr,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    pub name: Name,
    /// The `(:domain name)` the problem names.
    pub domain: Name,
    pub requirements: Vec<RequirementDecl>,
    pub objects: Vec<Typed>,
    pub init: Vec<InitElem>,
    pub goal: Option<Gd>,
    pub constraints: Option<Con>,
    /// Every `:metric` section in source order (a few IPC files have two;
    /// the checker warns and the last one counts).
    pub metrics: Vec<Metric>,
    /// `(:length (:serial n) (:parallel n))` (PDDL 1.2; kept, ignored).
    pub length: Option<(Option<u64>, Option<u64>, Span)>,
    /// Forms the parser accepted although the grammar does not have them;
    /// see [`Dialect`].
    pub dialects: Vec<Dialect>,
    pub span: Span,
}

impl Problem {
    /// The metric in force: the last `:metric` section.
    pub fn metric(&self) -> Option<&Metric> {
        self.metrics.last()
    }
}

/// One step of a plan file: `0.000: (fly origin s1s)  [12.000]`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanStep {
    /// Start time; `None` in a sequential plan written without times.
    pub time: Option<f64>,
    pub action: Name,
    pub args: Vec<Name>,
    /// `[d]`; `None` for an instantaneous action (or a sequential plan).
    pub duration: Option<f64>,
    pub span: Span,
}

/// A plan: its steps in file order.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Plan {
    pub steps: Vec<PlanStep>,
    pub span: Span,
}
