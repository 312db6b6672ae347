//! The last phase: drop what the ground reachability pass found dead,
//! simplify conditions with it, and renumber facts and variables densely in
//! sorted order (predicate or function declaration order, then argument
//! objects in declaration order), so ids never depend on hashing or on the
//! order of instantiation.

use super::constraints::settle_decided;
use super::instantiate::{to_condition, Inst};
use super::lifted::PredKind;
use super::refine::Refined;
use crate::task::*;

/// Everything instantiated, with provisional ids.
pub struct Provisional {
    pub actions: Vec<GroundAction>,
    /// (provisional action index, what its start / over all / end conditions mention).
    pub mentions: Vec<(usize, [Mentioned; 3])>,
    pub axioms: Vec<(usize, Axiom)>,
    pub init: Vec<FactId>,
    pub timeline: Timeline,
    pub goal: Condition,
    pub constraints: Vec<Constraint>,
    /// Soft constraints (preferences), settled like the hard ones except
    /// that one no plan satisfies stays, as `(at end false)`.
    pub preferences: Vec<Preference>,
    pub metric: Option<Metric>,
}

fn simplify_formula(f: Formula, r: &[bool]) -> Formula {
    let live = |x: FactId| r.get(x.index()).copied().unwrap_or(false);
    match f {
        Formula::Fact(x) if !live(x) => Formula::False,
        Formula::NotFact(x) if !live(x) => Formula::True,
        Formula::And(v) => Formula::and(v.into_iter().map(|g| simplify_formula(g, r)).collect()),
        Formula::Or(v) => Formula::or(v.into_iter().map(|g| simplify_formula(g, r)).collect()),
        f => f,
    }
}

/// `c` with literals on unreachable facts decided, in place; false when it
/// became false (then `c` is left unspecified).
fn simplify(c: &mut Condition, r: &[bool]) -> bool {
    let live = |x: &FactId| r.get(x.index()).copied().unwrap_or(false);
    if c.complex.is_empty() {
        if !c.pos.iter().all(live) {
            return false;
        }
        c.neg.retain(live);
        return true;
    }
    let c0 = std::mem::take(c);
    let mut parts: Vec<Formula> = Vec::new();
    parts.extend(c0.pos.into_iter().map(Formula::Fact));
    parts.extend(c0.neg.into_iter().map(Formula::NotFact));
    parts.extend(c0.num.into_iter().map(Formula::Num));
    parts.extend(c0.complex);
    match to_condition(simplify_formula(Formula::and(parts), r)) {
        Some(x) => {
            *c = x;
            true
        }
        None => false,
    }
}

fn prune_effects(e: &mut Effects, fired: &[bool], r: &[bool]) {
    let live = |x: &FactId| r.get(x.index()).copied().unwrap_or(false);
    e.del.retain(live);
    // Taking an empty vector allocates nothing: actions without conditional
    // effects (nearly all) pay only the sorts below.
    let ces = std::mem::take(&mut e.conditional);
    for (i, mut ce) in ces.into_iter().enumerate() {
        if !fired.get(i).copied().unwrap_or(false) {
            continue;
        }
        ce.del.retain(live);
        if !simplify(&mut ce.cond, r) {
            continue;
        }
        if ce.cond.is_empty() {
            e.add.extend(ce.add);
            e.del.extend(ce.del);
            e.num.extend(ce.num);
        } else if !(ce.add.is_empty() && ce.del.is_empty() && ce.num.is_empty()) {
            e.conditional.push(ce);
        }
    }
    e.add.sort_unstable();
    e.add.dedup();
    e.del.sort_unstable();
    e.del.dedup();
}

struct Map {
    facts: Vec<u32>,
    vars: Vec<u32>,
}

const NONE: u32 = u32::MAX;

impl Map {
    fn fact(&self, f: FactId) -> Option<FactId> {
        self.facts
            .get(f.index())
            .copied()
            .filter(|&x| x != NONE)
            .map(FactId)
    }
    fn facts(&self, v: &mut FactList) {
        let kept = self.remap_facts(v);
        v.truncate(kept);
        v.shrink_to_fit();
    }
    /// Renames the facts of `v` in place, drops the ones that are gone, sorts
    /// and deduplicates the rest at the front; returns how many there are.
    fn remap_facts(&self, v: &mut [FactId]) -> usize {
        let mut kept = 0;
        for i in 0..v.len() {
            if let Some(n) = self.fact(v[i]) {
                v[kept] = n;
                kept += 1;
            }
        }
        let live = &mut v[..kept];
        live.sort_unstable();
        let mut unique = 0;
        for i in 0..live.len() {
            if unique == 0 || live[i] != live[unique - 1] {
                live[unique] = live[i];
                unique += 1;
            }
        }
        unique
    }
    fn var(&self, v: VarId) -> VarId {
        VarId(self.vars.get(v.index()).copied().unwrap_or(NONE))
    }
    fn lin(&self, e: &mut LinExpr) {
        for t in &mut e.terms {
            t.0 = self.var(t.0);
        }
        e.terms.sort_by_key(|t| t.0);
        if let Some(x) = &mut e.nonlinear {
            self.expr(x);
        }
    }
    fn expr(&self, e: &mut Expr) {
        match e {
            Expr::Var(v) => *v = self.var(*v),
            Expr::Neg(x) => self.expr(x),
            Expr::Bin(_, a, b) => {
                self.expr(a);
                self.expr(b);
            }
            Expr::Const(_) | Expr::Duration => {}
        }
    }
    fn formula(&self, f: &mut Formula) {
        match f {
            Formula::Fact(x) => *f = self.fact(*x).map_or(Formula::False, Formula::Fact),
            Formula::NotFact(x) => *f = self.fact(*x).map_or(Formula::True, Formula::NotFact),
            Formula::Num(n) => self.lin(&mut n.expr),
            Formula::And(v) | Formula::Or(v) => v.iter_mut().for_each(|g| self.formula(g)),
            Formula::True | Formula::False => {}
        }
    }
    fn cond(&self, c: &mut Condition) {
        self.facts(&mut c.pos);
        self.facts(&mut c.neg);
        c.num.iter_mut().for_each(|n| self.lin(&mut n.expr));
        c.complex.iter_mut().for_each(|f| self.formula(f));
    }
    fn effects(&self, e: &mut Effects) {
        self.facts(&mut e.add);
        self.facts(&mut e.del);
        for n in &mut e.num {
            n.var = self.var(n.var);
            self.lin(&mut n.expr);
        }
        for ce in &mut e.conditional {
            self.cond(&mut ce.cond);
            self.facts(&mut ce.add);
            self.facts(&mut ce.del);
            for n in &mut ce.num {
                n.var = self.var(n.var);
                self.lin(&mut n.expr);
            }
        }
    }
}

fn mark_lin(e: &LinExpr, used: &mut [bool]) {
    for t in &e.terms {
        if let Some(u) = used.get_mut(t.0.index()) {
            *u = true;
        }
    }
    if let Some(x) = &e.nonlinear {
        mark_expr(x, used);
    }
}

fn mark_expr(e: &Expr, used: &mut [bool]) {
    match e {
        Expr::Var(v) => {
            if let Some(u) = used.get_mut(v.index()) {
                *u = true;
            }
        }
        Expr::Neg(x) => mark_expr(x, used),
        Expr::Bin(_, a, b) => {
            mark_expr(a, used);
            mark_expr(b, used);
        }
        Expr::Const(_) | Expr::Duration => {}
    }
}

/// The formulas of a constraint, mutably.
pub(super) fn constraint_formulas(c: &mut Constraint) -> Vec<&mut Formula> {
    match c {
        Constraint::AtEnd(f)
        | Constraint::Always(f)
        | Constraint::Sometime(f)
        | Constraint::Within(_, f)
        | Constraint::AtMostOnce(f)
        | Constraint::HoldDuring(_, _, f)
        | Constraint::HoldAfter(_, f) => vec![f],
        Constraint::SometimeAfter(a, b)
        | Constraint::SometimeBefore(a, b)
        | Constraint::AlwaysWithin(_, a, b) => vec![a, b],
    }
}

fn mark_formula(f: &Formula, used: &mut [bool]) {
    match f {
        Formula::Num(n) => mark_lin(&n.expr, used),
        Formula::And(v) | Formula::Or(v) => v.iter().for_each(|g| mark_formula(g, used)),
        _ => {}
    }
}

fn mark_cond(c: &Condition, used: &mut [bool]) {
    c.num.iter().for_each(|n| mark_lin(&n.expr, used));
    c.complex.iter().for_each(|f| mark_formula(f, used));
}

/// Marks the variables an action reads or writes.
fn mark_action(a: &GroundAction, used: &mut [bool]) {
    for c in [&a.start_cond, &a.inv, &a.end_cond] {
        mark_cond(c, used);
    }
    mark_effects(&a.start_eff, used);
    mark_effects(&a.end_eff, used);
    a.duration
        .min
        .iter()
        .chain(&a.duration.max)
        .for_each(|e| mark_lin(e, used));
    for c in &a.continuous {
        if let Some(u) = used.get_mut(c.var.index()) {
            *u = true;
        }
        mark_lin(&c.rate, used);
    }
}

fn mark_effects(e: &Effects, used: &mut [bool]) {
    let num = |n: &NumEffect, used: &mut [bool]| {
        if let Some(u) = used.get_mut(n.var.index()) {
            *u = true;
        }
        mark_lin(&n.expr, used);
    };
    e.num.iter().for_each(|n| num(n, used));
    for ce in &e.conditional {
        mark_cond(&ce.cond, used);
        ce.num.iter().for_each(|n| num(n, used));
    }
}

/// Builds the final task; returns it with the number of provisional actions dropped.
pub fn finish(
    mut p: Provisional,
    refined: &Refined,
    inst: &Inst<'_>,
    strata: &[usize],
    domain_name: String,
    problem_name: String,
    deadline: &super::Deadline,
) -> Result<Task, super::GroundError> {
    deadline.check("finish")?;
    let r = &refined.reached;
    // Dead actions and effects dropped in place (no second action vector);
    // the variables the kept ones use are marked on the way.
    let mut used = vec![false; inst.vars.len()];
    let mut actions = std::mem::take(&mut p.actions);
    let (mut i, mut late) = (0usize, None);
    // Provisional indices of the kept actions, when mentions need renumbering.
    let track = !p.mentions.is_empty();
    let mut kept: Vec<usize> = Vec::new();
    actions.retain_mut(|a| {
        let k = i;
        i += 1;
        if late.is_some() {
            return false;
        }
        if k % 4096 == 4095 {
            if let Err(e) = deadline.check("finish") {
                late = Some(e);
                return false;
            }
        }
        if !refined.alive(k)
            || !simplify(&mut a.start_cond, r)
            || !simplify(&mut a.inv, r)
            || !simplify(&mut a.end_cond, r)
        {
            return false;
        }
        prune_effects(&mut a.start_eff, refined.start_ce(k), r);
        prune_effects(&mut a.end_eff, refined.end_ce(k), r);
        mark_action(a, &mut used);
        if track {
            kept.push(k);
        }
        true
    });
    if let Some(e) = late {
        // Up to millions of actions: freed off this thread, so that the
        // limit is reported at once.
        crate::dispose::in_background((actions, p));
        return Err(e);
    }
    if actions.len() < actions.capacity() / 4 * 3 {
        actions.shrink_to_fit();
    }
    let mut axioms = std::mem::take(&mut p.axioms);
    let mut k = 0usize;
    axioms.retain_mut(|(_, ax)| {
        k += 1;
        refined.axiom(k - 1) && simplify(&mut ax.body, r)
    });
    for ev in &mut p.timeline {
        ev.effects
            .del
            .retain(|f| r.get(f.index()).copied().unwrap_or(false));
    }
    let mut goal = std::mem::take(&mut p.goal);
    if !simplify(&mut goal, r) {
        goal = Condition::default();
    }
    // Constraints: literals on facts no happening can make true are decided
    // (sound in every state, since `r` over-approximates what can hold);
    // then settled: dropped when every plan satisfies it, `Unsolvable`
    // naming it when none can.
    let mut constraints = Vec::with_capacity(p.constraints.len());
    for before in std::mem::take(&mut p.constraints) {
        let mut after = before.clone();
        for f in constraint_formulas(&mut after) {
            *f = simplify_formula(std::mem::replace(f, Formula::True), r);
        }
        let fact = |f: FactId| provisional_name(&inst.facts.keys, f.index(), true, inst);
        let var = |v: VarId| provisional_name(&inst.vars.keys, v.index(), false, inst);
        if let Some(c) = settle_decided(&before, after, &fact, &var)? {
            constraints.push(c);
        }
    }
    p.constraints = constraints;
    let mut preferences = Vec::with_capacity(p.preferences.len());
    for mut pref in std::mem::take(&mut p.preferences) {
        for f in constraint_formulas(&mut pref.constraint) {
            *f = simplify_formula(std::mem::replace(f, Formula::True), r);
        }
        match super::constraints::settle(pref.constraint.clone()) {
            Ok(Some(c)) => pref.constraint = c,
            Ok(None) => continue,
            Err(_) => pref.constraint = Constraint::AtEnd(Formula::False),
        }
        preferences.push(pref);
    }
    p.preferences = preferences;

    // Renumber facts: reached ones, sorted by key.
    let mut fact_ids: Vec<u32> = (0..inst.facts.len() as u32)
        .filter(|&f| r.get(f as usize).copied().unwrap_or(false))
        .collect();
    fact_ids.sort_by(|&a, &b| inst.facts.keys[a as usize].cmp(&inst.facts.keys[b as usize]));
    let mut map = Map {
        facts: vec![NONE; inst.facts.len()],
        vars: vec![NONE; inst.vars.len()],
    };
    for (new, &old) in fact_ids.iter().enumerate() {
        map.facts[old as usize] = new as u32;
    }
    // Variables: those the final task reads or writes.
    // (actions marked `used` while they were pruned)
    p.timeline
        .iter()
        .for_each(|ev| mark_effects(&ev.effects, &mut used));
    axioms
        .iter()
        .for_each(|(_, ax)| mark_cond(&ax.body, &mut used));
    mark_cond(&goal, &mut used);
    for c in p
        .constraints
        .iter_mut()
        .chain(p.preferences.iter_mut().map(|pr| &mut pr.constraint))
    {
        constraint_formulas(c)
            .into_iter()
            .for_each(|f| mark_formula(f, &mut used));
    }
    if let Some(m) = &p.metric {
        mark_lin(&m.expr, &mut used);
    }
    let mut var_ids: Vec<u32> = (0..inst.vars.len() as u32)
        .filter(|&v| used[v as usize])
        .collect();
    var_ids.sort_by(|&a, &b| inst.vars.keys[a as usize].cmp(&inst.vars.keys[b as usize]));
    for (new, &old) in var_ids.iter().enumerate() {
        map.vars[old as usize] = new as u32;
    }

    let mut task = Task {
        domain_name,
        problem_name,
        ..Task::default()
    };
    let mut stopped = None;
    for (k, a) in actions.iter_mut().enumerate() {
        if k % 4096 == 4095 {
            if let Err(e) = deadline.check("finish") {
                stopped = Some(e);
                break;
            }
        }
        map.cond(&mut a.start_cond);
        map.cond(&mut a.inv);
        map.cond(&mut a.end_cond);
        map.effects(&mut a.start_eff);
        map.effects(&mut a.end_eff);
        // Only bounds that read variables are written: the others stay
        // shared with every action that has the same constant bound.
        let reads = |e: &LinExpr| !e.terms.is_empty() || e.nonlinear.is_some();
        if a.duration.min.iter().any(reads) {
            a.duration.min.iter_mut().for_each(|e| map.lin(e));
        }
        if a.duration.max.iter().any(reads) {
            a.duration.max.iter_mut().for_each(|e| map.lin(e));
        }
        for c in &mut a.continuous {
            c.var = map.var(c.var);
            map.lin(&mut c.rate);
        }
        a.shrink_to_fit();
    }
    if let Some(e) = stopped {
        crate::dispose::in_background(actions);
        return Err(e);
    }
    task.actions = actions;
    for (old, m) in std::mem::take(&mut p.mentions) {
        let Ok(new) = kept.binary_search(&old) else {
            continue;
        };
        let [mut start, mut inv, mut end] = m;
        for part in [&mut start, &mut inv, &mut end] {
            let var = |v: VarId| Some(map.var(v)).filter(|x| x.0 != NONE);
            super::instantiate::retain_ids(part, |f| map.fact(f), var);
        }
        task.mentions.push(ActionMentions {
            action: ActionId(new as u32),
            start,
            inv,
            end,
        });
    }
    for ev in &mut p.timeline {
        map.effects(&mut ev.effects);
    }
    task.timeline = p.timeline;
    let n_strata = axioms
        .iter()
        .map(|(pred, _)| strata.get(*pred).copied().unwrap_or(0) + 1)
        .max()
        .unwrap_or(0);
    task.axiom_strata = vec![Vec::new(); n_strata];
    for (pred, mut ax) in axioms {
        map.cond(&mut ax.body);
        let Some(head) = map.fact(ax.head) else {
            continue;
        };
        ax.head = head;
        let s = strata.get(pred).copied().unwrap_or(0);
        if let Some(st) = task.axiom_strata.get_mut(s) {
            st.push(ax);
        }
    }
    task.axiom_strata.retain(|s| !s.is_empty());
    map.cond(&mut goal);
    task.goal = goal;
    for mut c in std::mem::take(&mut p.constraints) {
        constraint_formulas(&mut c)
            .into_iter()
            .for_each(|f| map.formula(f));
        task.constraints.push(c);
    }
    for mut pref in std::mem::take(&mut p.preferences) {
        constraint_formulas(&mut pref.constraint)
            .into_iter()
            .for_each(|f| map.formula(f));
        task.preferences.push(pref);
    }
    let mut init = p.init;
    let kept = map.remap_facts(&mut init);
    init.truncate(kept);
    task.init = init;
    if let Some(mut m) = p.metric {
        map.lin(&mut m.expr);
        task.metric = Some(m);
    }
    let l = inst.l;
    let u = inst.u;
    for (new, &old) in fact_ids.iter().enumerate() {
        let key = &inst.facts.keys[old as usize];
        let pred = key.first().copied().unwrap_or(0) as usize;
        let info = l.preds.get(pred);
        let head = info.map_or("?", |i| i.name.orig.as_str());
        let args = key.get(1..).unwrap_or(&[]);
        task.facts.push(Fact {
            name: render(head, args, u),
            derived: info.is_some_and(|i| i.kind == PredKind::Derived),
        });
        task.fact_index.insert(
            GroundKey {
                head: info.map_or_else(|| Symbol::intern("?"), |i| i.name.sym),
                args: args.iter().map(|&o| u.sym(o)).collect(),
            },
            FactId(new as u32),
        );
    }
    for (new, &old) in var_ids.iter().enumerate() {
        let key = &inst.vars.keys[old as usize];
        let func = key.first().copied().unwrap_or(0) as usize;
        let info = l.funcs.get(func);
        let head = info.map_or("?", |i| i.name.orig.as_str());
        let args = key.get(1..).unwrap_or(&[]);
        task.vars.push(NumVar {
            name: render(head, args, u),
            init: inst.var_init.get(key).copied(),
        });
        task.var_index.insert(
            GroundKey {
                head: info.map_or_else(|| Symbol::intern("?"), |i| i.name.sym),
                args: args.iter().map(|&o| u.sym(o)).collect(),
            },
            VarId(new as u32),
        );
    }
    super::metric_init::metric_counters_start_at_zero(&mut task);
    Ok(task)
}

/// `(head a b)` of a provisional fact (`fact`) or variable id.
fn provisional_name(keys: &[Box<[u32]>], id: usize, fact: bool, inst: &Inst<'_>) -> String {
    let Some(key) = keys.get(id) else {
        return "?".into();
    };
    let head = key.first().copied().unwrap_or(0) as usize;
    let head = if fact {
        inst.l.preds.get(head).map(|p| p.name.orig.as_str())
    } else {
        inst.l.funcs.get(head).map(|f| f.name.orig.as_str())
    };
    render(head.unwrap_or("?"), key.get(1..).unwrap_or(&[]), inst.u)
}

/// `(head a b)`.
pub fn render(head: &str, args: &[u32], u: &super::types::Universe) -> String {
    let mut s = String::with_capacity(2 + head.len() + args.len() * 8);
    s.push('(');
    s.push_str(head);
    for &a in args {
        s.push(' ');
        s.push_str(u.name(a));
    }
    s.push(')');
    s
}

#[cfg(test)]
mod tests {
    use crate::ground::{ground, GroundError, GroundOptions};
    use crate::task::Constraint;

    /// `broken` is fluent and lifted-reachable (the lifted fixpoint ignores
    /// `haunt`'s disjunction), but no ground action sequence reaches it.
    const DOMAIN: &str = "(define (domain lamp)
        (:requirements :strips :disjunctive-preconditions :constraints)
        (:predicates (on) (off) (broken) (wired) (ghost))
        (:action switch :parameters () :precondition (and (off) (wired))
                 :effect (and (on) (not (off))))
        (:action haunt :parameters () :precondition (or (broken) (and (broken) (on)))
                 :effect (ghost))
        (:action smash :parameters () :precondition (ghost) :effect (broken)))";

    fn with(cons: &str) -> Result<Vec<Constraint>, GroundError> {
        let p = format!(
            "(define (problem p) (:domain lamp) (:init (off) (wired)) (:goal (on))
              (:constraints {cons}))"
        );
        let d = pddl::parse::parse_domain(DOMAIN, pddl::FileId(0)).expect("domain parses");
        let p = pddl::parse::parse_problem(&p, pddl::FileId(1)).expect("problem parses");
        ground(&d, &p, &GroundOptions::default()).map(|g| g.task.constraints)
    }

    #[test]
    fn constraints_decided_by_reachability_are_settled() {
        // `broken` is unreachable: `always (not (broken))` holds in every
        // plan and is dropped; `sometime (broken)` holds in none and is named.
        assert_eq!(with("(always (not (broken)))"), Ok(Vec::new()));
        match with("(sometime (broken))") {
            Err(GroundError::Unsolvable { goal }) => {
                assert!(goal.contains("(sometime (broken))"), "{goal}")
            }
            other => panic!("expected unsolvable, got {other:?}"),
        }
        // A constraint reachability cannot decide stays, remapped.
        let kept = with("(sometime (on))").expect("grounds");
        assert_eq!(kept.len(), 1);
        assert!(matches!(kept[0], Constraint::Sometime(_)));
    }
}
