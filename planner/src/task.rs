//! The ground temporal task: what the grounder produces and the search reads.
//!
//! Facts and numeric variables are dense ids. A durative action is kept whole
//! (start and end snap parts, invariant, duration bounds, continuous effects);
//! an instantaneous action uses only its `start_*` fields. Timed initial
//! literals and fluents are a sorted [`Timeline`]. Static facts and static
//! numeric functions are folded away by the grounder, so every number that
//! does not change over the plan is a constant in a [`LinExpr`].

use indexmap::IndexMap;
pub use pddl::ast::{AssignOp, CompOp, Optimization};
pub use pddl::Symbol;
/// The list type of ground actions' parts: one pointer wide, an empty list
/// allocates nothing, and it derefs to a slice (`&cond.pos[..]`, `.iter()`).
/// Millions of actions with about twenty mostly empty lists each made a
/// `Vec` (three words) per list the largest part of a big task's memory
/// (benchmarks/results/grounder.md).
pub use thin_vec::{thin_vec, ThinVec};

mod compact;
pub use compact::{CompactList, Word32};
use std::sync::Arc;

/// A list of facts of a condition or effect (one word; one fact inline).
pub type FactList = CompactList<FactId>;

/// A ground atom (propositional fact).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FactId(pub u32);

/// A ground numeric fluent that some action or timed event changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct VarId(pub u32);

/// Index into [`Task::actions`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ActionId(pub u32);

impl FactId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl VarId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl ActionId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// `constant + duration * ?duration + Σ coef * var (+ nonlinear)`.
/// `duration` is non-zero only inside durative actions' effects and conditions.
/// The linear part is what the search and its heuristic read; `nonlinear`,
/// when present, is the rest of the value (a product or quotient of
/// non-constant parts), which the grounder keeps so that every corpus
/// instance grounds; the search refuses tasks that have one, by name.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct LinExpr {
    pub constant: f64,
    pub duration: f64,
    /// Sorted by variable, no duplicates, no zero coefficients.
    pub terms: Vec<(VarId, f64)>,
    /// The non-linear remainder, added to the linear part; `None` for a linear form.
    pub nonlinear: Option<Box<Expr>>,
}

/// A binary arithmetic operator of a non-linear [`Expr`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// A ground numeric expression tree, for what a linear form cannot say.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Const(f64),
    Var(VarId),
    /// `?duration` of the enclosing durative action.
    Duration,
    Neg(Box<Expr>),
    Bin(BinOp, Box<Expr>, Box<Expr>),
}

impl Expr {
    /// Value given variable values and the duration; `None` when a variable
    /// is undefined or a divisor is zero (VAL treats both as undefined).
    pub fn eval(&self, values: &[Option<f64>], duration: f64) -> Option<f64> {
        match self {
            Expr::Const(c) => Some(*c),
            Expr::Var(v) => values.get(v.index()).copied().flatten(),
            Expr::Duration => Some(duration),
            Expr::Neg(e) => e.eval(values, duration).map(|x| -x),
            Expr::Bin(op, a, b) => {
                let (a, b) = (a.eval(values, duration)?, b.eval(values, duration)?);
                match op {
                    BinOp::Add => Some(a + b),
                    BinOp::Sub => Some(a - b),
                    BinOp::Mul => Some(a * b),
                    BinOp::Div => (b != 0.0).then(|| a / b),
                }
            }
        }
    }

    /// Appends every variable the expression reads (with repeats).
    pub fn push_vars(&self, out: &mut Vec<VarId>) {
        match self {
            Expr::Var(v) => out.push(*v),
            Expr::Neg(x) => x.push_vars(out),
            Expr::Bin(_, a, b) => {
                a.push_vars(out);
                b.push_vars(out);
            }
            Expr::Const(_) | Expr::Duration => {}
        }
    }
}

impl LinExpr {
    /// The variables the expression reads: its linear terms, then its
    /// non-linear remainder's (with repeats).
    pub fn vars(&self) -> Vec<VarId> {
        let mut out: Vec<VarId> = self.terms.iter().map(|t| t.0).collect();
        if let Some(tree) = &self.nonlinear {
            tree.push_vars(&mut out);
        }
        out
    }

    pub fn constant(c: f64) -> LinExpr {
        LinExpr {
            constant: c,
            ..LinExpr::default()
        }
    }

    pub fn var(v: VarId) -> LinExpr {
        LinExpr {
            terms: vec![(v, 1.0)],
            ..LinExpr::default()
        }
    }

    /// True when the value depends on neither variables nor `?duration`.
    pub fn is_constant(&self) -> bool {
        self.terms.is_empty() && self.duration == 0.0 && self.nonlinear.is_none()
    }

    /// True when there is no non-linear remainder.
    pub fn is_linear(&self) -> bool {
        self.nonlinear.is_none()
    }

    /// Value given variable values and the action's duration (0 outside
    /// durative actions). `None` when a variable it reads is undefined.
    pub fn eval(&self, values: &[Option<f64>], duration: f64) -> Option<f64> {
        let mut sum = self.constant + self.duration * duration;
        for &(v, c) in &self.terms {
            sum += c * values.get(v.index()).copied().flatten()?;
        }
        if let Some(e) = &self.nonlinear {
            sum += e.eval(values, duration)?;
        }
        Some(sum)
    }
}

/// `expr op 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct NumCond {
    pub expr: LinExpr,
    pub op: CompOp,
}

/// A ground condition in negation normal form, for what a conjunction of
/// literals and numeric comparisons cannot say (disjunctions left after
/// quantifier expansion, e.g. from `imply`).
#[derive(Clone, Debug, PartialEq)]
pub enum Formula {
    True,
    False,
    Fact(FactId),
    NotFact(FactId),
    Num(NumCond),
    And(Vec<Formula>),
    Or(Vec<Formula>),
}

impl Formula {
    /// The conjunction of `parts`, flattened, with `True` parts dropped and
    /// `False` absorbing.
    pub fn and(parts: Vec<Formula>) -> Formula {
        let mut out = Vec::with_capacity(parts.len());
        for p in parts {
            match p {
                Formula::True => {}
                Formula::False => return Formula::False,
                Formula::And(v) => out.extend(v),
                p => out.push(p),
            }
        }
        match out.len() {
            0 => Formula::True,
            1 => out.pop().unwrap_or(Formula::True),
            _ => Formula::And(out),
        }
    }

    /// The disjunction of `parts`, flattened, with `False` parts dropped and
    /// `True` absorbing.
    pub fn or(parts: Vec<Formula>) -> Formula {
        let mut out = Vec::with_capacity(parts.len());
        for p in parts {
            match p {
                Formula::False => {}
                Formula::True => return Formula::True,
                Formula::Or(v) => out.extend(v),
                p => out.push(p),
            }
        }
        match out.len() {
            0 => Formula::False,
            1 => out.pop().unwrap_or(Formula::False),
            _ => Formula::Or(out),
        }
    }
}

/// A conjunction: every positive fact, no negative fact, every numeric
/// condition, and every complex formula must hold.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Condition {
    pub pos: FactList,
    pub neg: FactList,
    pub num: ThinVec<NumCond>,
    pub complex: ThinVec<Formula>,
}

impl Condition {
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty() && self.neg.is_empty() && self.num.is_empty() && self.complex.is_empty()
    }

    /// Frees the spare capacity of every list (the grounder's last step).
    pub fn shrink_to_fit(&mut self) {
        self.pos.shrink_to_fit();
        self.neg.shrink_to_fit();
        self.num.shrink_to_fit();
        self.complex.shrink_to_fit();
    }
}

/// `var op= expr` (`Assign`, `Increase`, `Decrease`, `ScaleUp`, `ScaleDown`),
/// `expr` read in the state before the happening.
#[derive(Clone, Debug, PartialEq)]
pub struct NumEffect {
    pub var: VarId,
    pub op: AssignOp,
    pub expr: LinExpr,
}

/// Effects applied only where `cond` holds in the state before the happening.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ConditionalEffect {
    pub cond: Condition,
    pub add: FactList,
    pub del: FactList,
    pub num: ThinVec<NumEffect>,
}

/// The effects of one snap action or timed event. Deletes are applied before
/// adds (a fact both deleted and added ends true), as in PDDL 2.1.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Effects {
    pub add: FactList,
    pub del: FactList,
    pub num: ThinVec<NumEffect>,
    pub conditional: ThinVec<ConditionalEffect>,
}

impl Effects {
    pub fn is_empty(&self) -> bool {
        self.add.is_empty()
            && self.del.is_empty()
            && self.num.is_empty()
            && self.conditional.is_empty()
    }

    /// Frees the spare capacity of every list (the grounder's last step).
    pub fn shrink_to_fit(&mut self) {
        self.add.shrink_to_fit();
        self.del.shrink_to_fit();
        self.num.shrink_to_fit();
        for c in &mut self.conditional {
            c.cond.shrink_to_fit();
            c.add.shrink_to_fit();
            c.del.shrink_to_fit();
            c.num.shrink_to_fit();
        }
        self.conditional.shrink_to_fit();
    }
}

/// `d(var)/dt = rate` while the action runs (decrease is a negated rate).
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuousEffect {
    pub var: VarId,
    pub rate: LinExpr,
}

/// Bounds on `?duration`, read in the state where the action starts:
/// `duration >= e` for every `e` in `min`, `<= e` for every `e` in `max`
/// (an equality puts the same expression in both; `<` and `>` are read as
/// `<=` and `>=`, as VAL reads them).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct DurationBounds {
    pub min: SharedList<LinExpr>,
    pub max: SharedList<LinExpr>,
}

/// A list shared between its clones: the duration bounds of a ground
/// action. Millions of actions have a handful of distinct constant
/// durations; the grounder builds each of those once and every action that
/// has it points to the same block (two words, no heap block of its own;
/// `min` and `max` of an equality share one too). Derefs to a slice, as
/// [`CompactList`] does; writing through it (`DerefMut`, `push`) copies a
/// shared block first, so a clone never sees another's change.
pub struct SharedList<T>(Option<Arc<[T]>>);

impl<T> SharedList<T> {
    pub const fn new() -> Self {
        SharedList(None)
    }

    /// The list of `items`, sharing their block.
    pub fn shared(items: Arc<[T]>) -> Self {
        if items.is_empty() {
            SharedList(None)
        } else {
            SharedList(Some(items))
        }
    }

    /// True when both lists point to the same block (or both are empty).
    pub fn shares_with(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        }
    }

    /// Kept for the grounder's last pass: a shared list has no spare capacity.
    pub fn shrink_to_fit(&mut self) {}
}

impl<T: Clone> SharedList<T> {
    pub fn push(&mut self, item: T) {
        let mut items: Vec<T> = self.0.take().map_or_else(Vec::new, |b| b.to_vec());
        items.push(item);
        self.0 = Some(items.into());
    }
}

impl<T> Clone for SharedList<T> {
    fn clone(&self) -> Self {
        SharedList(self.0.clone())
    }
}

impl<T> Default for SharedList<T> {
    fn default() -> Self {
        SharedList::new()
    }
}

impl<T> std::ops::Deref for SharedList<T> {
    type Target = [T];
    fn deref(&self) -> &[T] {
        self.0.as_deref().unwrap_or(&[])
    }
}

impl<T: Clone> std::ops::DerefMut for SharedList<T> {
    fn deref_mut(&mut self) -> &mut [T] {
        match &mut self.0 {
            Some(items) => Arc::make_mut(items),
            None => &mut [],
        }
    }
}

impl<T: std::fmt::Debug> std::fmt::Debug for SharedList<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl<T: PartialEq> PartialEq for SharedList<T> {
    fn eq(&self, other: &Self) -> bool {
        **self == **other
    }
}

impl<T> From<Vec<T>> for SharedList<T> {
    fn from(items: Vec<T>) -> Self {
        SharedList::shared(items.into())
    }
}

impl<T> FromIterator<T> for SharedList<T> {
    fn from_iter<I: IntoIterator<Item = T>>(iter: I) -> Self {
        iter.into_iter().collect::<Vec<T>>().into()
    }
}

impl<'a, T> IntoIterator for &'a SharedList<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl<'a, T: Clone> IntoIterator for &'a mut SharedList<T> {
    type Item = &'a mut T;
    type IntoIter = std::slice::IterMut<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter_mut()
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct GroundAction {
    /// Schema name as written in the domain (interned exactly, not lowercased).
    pub schema: Symbol,
    /// Argument object names as written in the problem/domain (interned exactly).
    pub args: CompactList<Symbol>,
    pub durative: bool,
    /// Precondition (instantaneous) or `at start` condition (durative).
    pub start_cond: Condition,
    /// Effects (instantaneous) or `at start` effects (durative).
    pub start_eff: Effects,
    /// `over all` condition (durative only).
    pub inv: Condition,
    /// `at end` condition (durative only).
    pub end_cond: Condition,
    /// `at end` effects (durative only).
    pub end_eff: Effects,
    pub duration: DurationBounds,
    pub continuous: ThinVec<ContinuousEffect>,
}

impl GroundAction {
    /// Frees the spare capacity of every list (the grounder's last step:
    /// lists grown by pushing keep up to four times what they hold).
    pub fn shrink_to_fit(&mut self) {
        self.args.shrink_to_fit();
        self.start_cond.shrink_to_fit();
        self.start_eff.shrink_to_fit();
        self.inv.shrink_to_fit();
        self.end_cond.shrink_to_fit();
        self.end_eff.shrink_to_fit();
        self.duration.min.shrink_to_fit();
        self.duration.max.shrink_to_fit();
        self.continuous.shrink_to_fit();
    }

    /// `(schema arg1 arg2)`, the form a plan file uses.
    pub fn display_name(&self) -> String {
        let mut out = format!("({}", self.schema.as_str());
        for a in &self.args {
            out.push(' ');
            out.push_str(a.as_str());
        }
        out.push(')');
        out
    }
}

/// Facts and numeric variables that part of an action mentions as written in
/// the domain, including the ones grounding simplified away (every instance of
/// a quantifier, every disjunct, the consequent of an implication whose
/// antecedent is statically false). PDDL 2.1's no-moving-targets rule, as VAL
/// checks it, treats all of them as read, so the interference check must too.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Mentioned {
    /// Sorted, deduplicated.
    pub facts: Vec<FactId>,
    /// Sorted, deduplicated.
    pub vars: Vec<VarId>,
}

/// What one action's conditions mention beyond its ground conditions
/// (conditional-effect conditions count with the snap action they belong to).
#[derive(Clone, Debug, PartialEq)]
pub struct ActionMentions {
    pub action: ActionId,
    /// `at start` condition (or precondition) and `at start` effect conditions.
    pub start: Mentioned,
    /// `over all` condition.
    pub inv: Mentioned,
    /// `at end` condition and `at end` effect conditions.
    pub end: Mentioned,
}

/// What happens at one instant of the timeline (all TILs and TIFs of that time).
#[derive(Clone, Debug, PartialEq)]
pub struct TimedEvent {
    pub time: f64,
    pub effects: Effects,
}

/// Timed initial literals and fluents, one event per distinct time, sorted by time.
pub type Timeline = Vec<TimedEvent>;

/// A derived-predicate rule: `head` holds when `body` does.
#[derive(Clone, Debug, PartialEq)]
pub struct Axiom {
    pub head: FactId,
    pub body: Condition,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Fact {
    /// `(pred arg1 arg2)`.
    pub name: String,
    /// Set by axioms only, never by actions or timed events.
    pub derived: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct NumVar {
    /// `(func arg1 arg2)`.
    pub name: String,
    /// Initial value; `None` when `:init` does not define it.
    pub init: Option<f64>,
}

/// `direction (total_time * total-time + expr)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    pub direction: Optimization,
    pub total_time: f64,
    pub expr: LinExpr,
}

/// A PDDL3 state-trajectory constraint (hard, from `:constraints` of the
/// domain or problem), ground: quantifiers expanded into one constraint per
/// instance, conjunctions split. Times are absolute, in plan time units.
#[derive(Clone, Debug, PartialEq)]
pub enum Constraint {
    /// Holds in the final state.
    AtEnd(Formula),
    /// Holds in every state of the plan.
    Always(Formula),
    /// Holds in some state.
    Sometime(Formula),
    /// Holds in some state no later than the time.
    Within(f64, Formula),
    /// Becomes true at most once (holds over at most one interval).
    AtMostOnce(Formula),
    /// Whenever the first holds, the second holds then or later.
    SometimeAfter(Formula, Formula),
    /// Whenever the first holds, the second held strictly earlier.
    SometimeBefore(Formula, Formula),
    /// Whenever the first holds, the second holds within the time after.
    AlwaysWithin(f64, Formula, Formula),
    /// Holds throughout the interval from the first time to the second.
    HoldDuring(f64, f64, Formula),
    /// Holds in every state strictly after the time.
    HoldAfter(f64, Formula),
}

/// One ground instance of a PDDL3 preference (constraint or goal
/// preference; precondition preferences are counters in the task's
/// numeric variables instead).
#[derive(Clone, Debug, PartialEq)]
pub struct Preference {
    /// The preference's name, as written.
    pub name: String,
    /// What one violation adds to the metric expression (its coefficient of
    /// `(is-violated name)`, before the metric's direction).
    pub weight: f64,
    pub constraint: Constraint,
}

/// A soft condition on the final state: when it is false, `weight` is added
/// to the metric expression.
#[derive(Clone, Debug, PartialEq)]
pub struct SoftGoal {
    /// The preference it comes from.
    pub name: String,
    pub weight: f64,
    pub holds: Formula,
}

/// A ground atom or ground numeric fluent as a structured key: the predicate
/// (or function) and its argument objects, canonical (lowercase) symbols.
/// Never a concatenated string, so `(p o aob)` and `(p oa ob)` stay apart.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroundKey {
    pub head: Symbol,
    pub args: Vec<Symbol>,
}

impl GroundKey {
    /// Builds a key from names (lowercased, as PDDL names are case-insensitive).
    pub fn new(head: &str, args: &[&str]) -> GroundKey {
        GroundKey {
            head: Symbol::intern_lower(head),
            args: args.iter().map(|a| Symbol::intern_lower(a)).collect(),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Default)]
pub struct Task {
    pub domain_name: String,
    pub problem_name: String,
    pub facts: Vec<Fact>,
    pub vars: Vec<NumVar>,
    /// Facts true initially (sorted).
    pub init: Vec<FactId>,
    pub actions: Vec<GroundAction>,
    pub timeline: Timeline,
    /// Axioms grouped by stratum; a stratum reads only lower strata negatively.
    pub axiom_strata: Vec<Vec<Axiom>>,
    pub goal: Condition,
    /// PDDL3 hard trajectory constraints (empty for PDDL 2.2 tasks).
    pub constraints: Vec<Constraint>,
    /// PDDL3 preferences over trajectory constraints (goal preferences are
    /// `at end` ones), ground: never pruning, each violated instance costs
    /// its weight in the metric. Compiled into [`Task::soft_goals`] by
    /// [`crate::constraints::compile`].
    pub preferences: Vec<Preference>,
    /// Conditions read in the final state: each one false adds its weight to
    /// the metric (compiled preferences).
    pub soft_goals: Vec<SoftGoal>,
    /// Compiled preferences judged on the plan's replayed trajectory at the
    /// goal (`always-within`; see [`crate::constraints::trajectory`]).
    pub trajectory_preferences: Vec<Preference>,
    pub metric: Option<Metric>,
    /// Per action whose conditions have disjunctions or quantifiers, what they
    /// mention as written (sorted by action; empty for hand-built tasks).
    pub mentions: Vec<ActionMentions>,
    /// The ground atom of every fact (`fact_index[k]` is the fact with id `k`).
    pub fact_index: IndexMap<GroundKey, FactId>,
    /// The ground fluent of every numeric variable, in id order.
    pub var_index: IndexMap<GroundKey, VarId>,
}

impl Task {
    /// The fact of a ground atom, if the task has it (`task.fact_id("at", &["uav", "s1"])`).
    pub fn fact_id(&self, pred: &str, args: &[&str]) -> Option<FactId> {
        self.fact_index.get(&GroundKey::new(pred, args)).copied()
    }

    /// True when some expression of an action, the goal or the metric has a
    /// non-linear remainder (see [`LinExpr::nonlinear`]).
    pub fn has_nonlinear(&self) -> bool {
        self.actions.iter().any(action_has_nonlinear) || self.rest_has_nonlinear()
    }

    /// [`Task::has_nonlinear`] without the actions: the goal, the timeline
    /// and the metric (a caller that watches a time limit walks the actions
    /// one by one with [`action_has_nonlinear`]).
    pub fn rest_has_nonlinear(&self) -> bool {
        nonlinear_cond(&self.goal)
            || self.timeline.iter().any(|t| nonlinear_effs(&t.effects))
            || self.metric.as_ref().is_some_and(|m| !m.expr.is_linear())
    }

    /// The action with this display name (`(fly origin s1s)`), if any.
    pub fn action_named(&self, name: &str) -> Option<&GroundAction> {
        self.actions.iter().find(|a| a.display_name() == name)
    }

    /// The numeric variable of a ground fluent, if it is one (static functions are folded).
    pub fn var_id(&self, func: &str, args: &[&str]) -> Option<VarId> {
        self.var_index.get(&GroundKey::new(func, args)).copied()
    }

    pub fn init_values(&self) -> Vec<Option<f64>> {
        self.vars.iter().map(|v| v.init).collect()
    }
}

fn nonlinear_cond(c: &Condition) -> bool {
    c.num.iter().any(|n| !n.expr.is_linear()) || c.complex.iter().any(nonlinear_formula)
}

fn nonlinear_formula(f: &Formula) -> bool {
    match f {
        Formula::Num(n) => !n.expr.is_linear(),
        Formula::And(v) | Formula::Or(v) => v.iter().any(nonlinear_formula),
        _ => false,
    }
}

fn nonlinear_effs(e: &Effects) -> bool {
    e.num.iter().any(|n| !n.expr.is_linear())
        || e.conditional
            .iter()
            .any(|c| nonlinear_cond(&c.cond) || c.num.iter().any(|n| !n.expr.is_linear()))
}

/// True when some expression of the action (conditions, effects, duration
/// bounds, rates) has a non-linear remainder.
pub fn action_has_nonlinear(a: &GroundAction) -> bool {
    action_has_nonlinear_besides_rates(a) || a.continuous.iter().any(|c| !c.rate.is_linear())
}

/// [`action_has_nonlinear`] without the continuous rates (which the search
/// solves exactly as polynomials).
pub fn action_has_nonlinear_besides_rates(a: &GroundAction) -> bool {
    nonlinear_cond(&a.start_cond)
        || nonlinear_cond(&a.inv)
        || nonlinear_cond(&a.end_cond)
        || nonlinear_effs(&a.start_eff)
        || nonlinear_effs(&a.end_eff)
        || a.duration
            .min
            .iter()
            .chain(&a.duration.max)
            .any(|e| !e.is_linear())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shared_list_keeps_order_and_compares_as_a_slice() {
        let mut list = SharedList::new();
        assert!(list.is_empty());
        list.push(LinExpr::constant(1.0));
        assert_eq!(list.len(), 1);
        list.push(LinExpr::constant(2.0));
        list.push(LinExpr::constant(3.0));
        let values: Vec<f64> = list.iter().map(|e| e.constant).collect();
        assert_eq!(values, [1.0, 2.0, 3.0]);
        let same: SharedList<LinExpr> = vec![
            LinExpr::constant(1.0),
            LinExpr::constant(2.0),
            LinExpr::constant(3.0),
        ]
        .into();
        assert_eq!(list, same);
        for e in &mut list {
            e.constant *= 2.0;
        }
        assert_eq!(list[2].constant, 6.0);
        assert_ne!(list, same);
    }

    /// Clones share one block until one of them is written; the write
    /// copies it, so no other clone changes.
    #[test]
    fn writing_a_shared_list_leaves_its_clones_alone() {
        let bounds: Arc<[LinExpr]> = vec![LinExpr::constant(2.0)].into();
        let min = SharedList::shared(bounds.clone());
        let mut max = SharedList::shared(bounds);
        assert!(min.shares_with(&max));
        let copy = max.clone();
        max[0].constant = 5.0;
        assert!(!min.shares_with(&max));
        assert_eq!(
            (min[0].constant, copy[0].constant, max[0].constant),
            (2.0, 2.0, 5.0)
        );
        max.push(LinExpr::constant(7.0));
        assert_eq!(max.len(), 2);
        assert_eq!(copy.len(), 1);
    }

    /// The layout that lets the largest corpus tasks fit in memory
    /// (benchmarks/results/grounder.md): every list one word wide (one
    /// fact or argument inline), duration bounds two words each.
    #[test]
    fn a_ground_action_stays_small() {
        assert_eq!(std::mem::size_of::<Condition>(), 32);
        assert_eq!(std::mem::size_of::<Effects>(), 32);
        assert_eq!(std::mem::size_of::<DurationBounds>(), 32);
        assert!(std::mem::size_of::<GroundAction>() <= 216);
    }
}
