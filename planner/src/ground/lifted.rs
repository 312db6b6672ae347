//! The normalised, lifted form of a domain and problem: names resolved to ids,
//! variables to slots, conditions in negation normal form, effects flattened
//! into (quantified variables, condition, literals) groups.

use super::types::{DomId, ObjId};
use pddl::ast::{AssignOp, BinOp, CompOp, Name};
use pddl::Span;

/// Predicate id (declaration order).
pub type PredId = u32;
/// Function id (declaration order).
pub type FuncId = u32;
/// A variable slot of a schema (parameters first, then quantified variables).
pub type Slot = u16;

/// What a predicate is for the grounder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PredKind {
    /// No action effect and no timed literal touches it: folded into the
    /// instantiation, never a fact.
    Static,
    /// Changed by actions or timed literals.
    Fluent,
    /// Defined by `:derived` rules.
    Derived,
}

#[derive(Clone, Debug)]
pub struct PredInfo {
    pub name: Name,
    pub arity: usize,
    pub kind: PredKind,
}

#[derive(Clone, Debug)]
pub struct FuncInfo {
    pub name: Name,
    pub arity: usize,
    /// No action effect and no timed initial fluent changes it: a constant.
    pub is_static: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LTerm {
    Var(Slot),
    Obj(ObjId),
}

#[derive(Clone, Debug, PartialEq)]
pub struct LAtom {
    pub pred: PredId,
    pub args: Vec<LTerm>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LFluent {
    pub func: FuncId,
    pub args: Vec<LTerm>,
    pub span: Span,
}

/// A numeric expression with names resolved.
#[derive(Clone, Debug, PartialEq)]
pub enum LNum {
    Const(f64),
    Fluent(LFluent),
    Op(BinOp, Vec<LNum>),
    Neg(Box<LNum>),
    Duration,
    TotalTime,
}

/// A condition in negation normal form.
#[derive(Clone, Debug, PartialEq)]
pub enum LCond {
    True,
    False,
    Lit {
        atom: LAtom,
        pos: bool,
    },
    Eq {
        a: LTerm,
        b: LTerm,
        pos: bool,
    },
    Cmp {
        op: CompOp,
        lhs: LNum,
        rhs: LNum,
        span: Span,
    },
    And(Vec<LCond>),
    Or(Vec<LCond>),
    Forall(Vec<(Slot, DomId)>, Box<LCond>),
    Exists(Vec<(Slot, DomId)>, Box<LCond>),
}

impl LCond {
    /// Conjunction, flattening nested conjunctions and dropping `True`.
    pub fn and(parts: Vec<LCond>) -> LCond {
        let mut out = Vec::new();
        for p in parts {
            match p {
                LCond::True => {}
                LCond::And(v) => out.extend(v),
                p => out.push(p),
            }
        }
        match out.len() {
            0 => LCond::True,
            1 => out.pop().unwrap_or(LCond::True),
            _ => LCond::And(out),
        }
    }

    /// The positive atoms of the top-level conjunction (what reachability joins on).
    pub fn top_atoms(&self) -> Vec<&LAtom> {
        let mut out = Vec::new();
        let mut stack = vec![self];
        while let Some(c) = stack.pop() {
            match c {
                LCond::Lit { atom, pos: true } => out.push(atom),
                LCond::And(v) => stack.extend(v.iter().rev()),
                _ => {}
            }
        }
        out
    }

    /// The equalities of the top-level conjunction (filters of the join).
    pub fn top_equalities(&self) -> Vec<(LTerm, LTerm, bool)> {
        let mut out = Vec::new();
        let mut stack = vec![self];
        while let Some(c) = stack.pop() {
            match c {
                LCond::Eq { a, b, pos } => out.push((*a, *b, *pos)),
                LCond::And(v) => stack.extend(v.iter()),
                _ => {}
            }
        }
        out
    }
}

/// A numeric update `(op (f args) expr)`.
#[derive(Clone, Debug, PartialEq)]
pub struct LNumEffect {
    pub op: AssignOp,
    pub target: LFluent,
    pub expr: LNum,
}

/// One group of effects sharing quantified variables and a condition.
#[derive(Clone, Debug, PartialEq)]
pub struct LEffect {
    /// `forall` variables of this group.
    pub vars: Vec<(Slot, DomId)>,
    pub cond: LCond,
    pub adds: Vec<LAtom>,
    pub dels: Vec<LAtom>,
    pub nums: Vec<LNumEffect>,
}

impl LEffect {
    pub fn is_empty(&self) -> bool {
        self.adds.is_empty() && self.dels.is_empty() && self.nums.is_empty()
    }
}

/// A continuous effect: `target` changes at `rate` per time unit.
#[derive(Clone, Debug, PartialEq)]
pub struct LContinuous {
    pub vars: Vec<(Slot, DomId)>,
    pub target: LFluent,
    /// Already negated for `decrease`.
    pub rate: LNum,
}

/// A bound on `?duration`: `?duration op expr`.
#[derive(Clone, Debug, PartialEq)]
pub struct LDuration {
    pub op: CompOp,
    pub expr: LNum,
    pub span: Span,
}

/// An action schema (instantaneous or durative).
#[derive(Clone, Debug)]
pub struct Schema {
    pub name: Name,
    pub params: Vec<DomId>,
    /// Total variable slots (parameters first).
    pub n_slots: usize,
    pub durative: bool,
    pub start: LCond,
    pub inv: LCond,
    pub end: LCond,
    pub start_eff: Vec<LEffect>,
    pub end_eff: Vec<LEffect>,
    pub continuous: Vec<LContinuous>,
    pub duration: Vec<LDuration>,
    pub span: Span,
}

/// One clause of a derived predicate: `pred(head) <- body`, where the body's
/// top-level existential variables became extra slots (`vars` beyond the head).
#[derive(Clone, Debug)]
pub struct DerivedClause {
    pub pred: PredId,
    pub n_slots: usize,
    /// The slots the clause binds (head parameters and lifted existentials) with their domains.
    pub vars: Vec<(Slot, DomId)>,
    pub head: Vec<LTerm>,
    pub body: LCond,
}

/// A timed initial literal or fluent.
#[derive(Clone, Debug)]
pub enum LTimed {
    Add(f64, PredId, Vec<ObjId>),
    Del(f64, PredId, Vec<ObjId>),
    Assign(f64, FuncId, Vec<ObjId>, f64),
}

/// The whole normalised input.
#[derive(Debug)]
pub struct Lifted {
    pub preds: Vec<PredInfo>,
    pub funcs: Vec<FuncInfo>,
    pub schemas: Vec<Schema>,
    pub derived: Vec<DerivedClause>,
    pub init_atoms: Vec<(PredId, Vec<ObjId>)>,
    pub init_values: Vec<(FuncId, Vec<ObjId>, f64)>,
    pub timed: Vec<LTimed>,
    pub goal: LCond,
    /// Slots the goal's quantifiers use.
    pub goal_slots: usize,
    pub metric: Option<(pddl::ast::Optimization, LNum, Span)>,
    /// PDDL3 hard trajectory constraints of the domain and the problem.
    pub constraints: Vec<LConstraint>,
    /// Slots the constraints' quantifiers use (enclosing `forall`s and those inside conditions).
    pub constraint_slots: usize,
}

/// The operator of a PDDL3 trajectory constraint with its conditions
/// (times are absolute, as written).
#[derive(Clone, Debug, PartialEq)]
pub enum LConKind {
    AtEnd(LCond),
    Always(LCond),
    Sometime(LCond),
    Within(f64, LCond),
    AtMostOnce(LCond),
    SometimeAfter(LCond, LCond),
    SometimeBefore(LCond, LCond),
    AlwaysWithin(f64, LCond, LCond),
    HoldDuring(f64, f64, LCond),
    HoldAfter(f64, LCond),
}

/// One lifted trajectory constraint: one ground constraint per binding of
/// `vars` (the variables of enclosing `forall`s).
#[derive(Clone, Debug, PartialEq)]
pub struct LConstraint {
    pub vars: Vec<(Slot, DomId)>,
    pub kind: LConKind,
    /// The preference it is the body of (a soft constraint), or `None` (hard).
    pub pref: Option<pddl::Symbol>,
    pub span: Span,
}
