//! An independent, naive grounding: enumerate every parameter tuple of every
//! schema over the typed objects and evaluate conditions directly on the AST
//! in the delete relaxation (negated fluents hold; static predicates and
//! equality are exact; numeric conditions over static functions are exact,
//! others hold), until nothing new is reached. The grounder must find
//! exactly the same actions and facts.

use pddl::ast::*;
use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};

type Atom = (String, Vec<String>);

struct World {
    objs: Vec<(String, Vec<String>)>,
    parents: HashMap<String, Vec<String>>,
    fluent: HashSet<String>,
    init: HashSet<Atom>,
    values: HashMap<Atom, f64>,
    static_fn: HashSet<String>,
}

impl World {
    fn is_a(&self, t: &str, want: &str) -> bool {
        if t == want || want == "object" {
            return true;
        }
        self.parents
            .get(t)
            .is_some_and(|ps| ps.iter().any(|p| self.is_a(p, want)))
    }
    fn of_type(&self, ty: &Option<TypeRef>) -> Vec<String> {
        let wants: Vec<String> = match ty {
            None => vec!["object".into()],
            Some(TypeRef::Single(n)) => vec![n.as_str().into()],
            Some(TypeRef::Either(v, _)) => v.iter().map(|n| n.as_str().to_string()).collect(),
        };
        self.objs
            .iter()
            .filter(|(_, ts)| {
                wants
                    .iter()
                    .any(|w| w == "object" || ts.iter().any(|t| self.is_a(t, w)))
            })
            .map(|(o, _)| o.clone())
            .collect()
    }
}

fn term(t: &Term, s: &HashMap<String, String>) -> String {
    match t {
        Term::Var(n) => s.get(n.as_str()).cloned().unwrap_or_default(),
        Term::Const(n) => n.as_str().to_string(),
        Term::Function(_) => String::new(),
    }
}

fn atom(a: &pddl::ast::Atom, s: &HashMap<String, String>) -> Atom {
    (
        a.pred.as_str().to_string(),
        a.args.iter().map(|t| term(t, s)).collect(),
    )
}

/// `Some(Some(v))` a static value, `Some(None)` undefined, `None` depends on fluents.
fn num(e: &NumExpr, w: &World, s: &HashMap<String, String>) -> Option<Option<f64>> {
    match &e.kind {
        NumExprKind::Number(x) => Some(Some(*x)),
        NumExprKind::Fluent(f) => {
            if !w.static_fn.contains(f.func.as_str()) {
                return None;
            }
            let key = (
                f.func.as_str().to_string(),
                f.args.iter().map(|t| term(t, s)).collect(),
            );
            Some(w.values.get(&key).copied())
        }
        NumExprKind::Op(op, args) => {
            let mut vals = Vec::new();
            for a in args {
                match num(a, w, s)? {
                    Some(v) => vals.push(v),
                    None => return Some(None),
                }
            }
            let mut it = vals.into_iter();
            let mut acc = it.next()?;
            for v in it {
                acc = match op {
                    BinOp::Add => acc + v,
                    BinOp::Sub => acc - v,
                    BinOp::Mul => acc * v,
                    BinOp::Div => {
                        if v == 0.0 {
                            return Some(None);
                        }
                        acc / v
                    }
                };
            }
            Some(Some(acc))
        }
        NumExprKind::Neg(x) => num(x, w, s).map(|v| v.map(|x| -x)),
        _ => None,
    }
}

fn holds(g: &Gd, pos: bool, w: &World, r: &HashSet<Atom>, s: &mut HashMap<String, String>) -> bool {
    match &g.kind {
        GdKind::And(v) => {
            if pos {
                v.iter().all(|x| holds(x, true, w, r, s))
            } else {
                v.iter().any(|x| holds(x, false, w, r, s))
            }
        }
        GdKind::Or(v) => {
            if pos {
                v.iter().any(|x| holds(x, true, w, r, s))
            } else {
                v.iter().all(|x| holds(x, false, w, r, s))
            }
        }
        GdKind::Not(x) => holds(x, !pos, w, r, s),
        GdKind::Imply(a, b) => {
            if pos {
                holds(a, false, w, r, s) || holds(b, true, w, r, s)
            } else {
                holds(a, true, w, r, s) && holds(b, false, w, r, s)
            }
        }
        GdKind::Exists(vars, body) | GdKind::Forall(vars, body) => {
            let any = matches!(g.kind, GdKind::Exists(..)) == pos;
            let mut tuples = vec![Vec::new()];
            for v in vars {
                let objs = w.of_type(&v.ty);
                tuples = tuples
                    .into_iter()
                    .flat_map(|t: Vec<String>| {
                        objs.iter().map(move |o| {
                            let mut t = t.clone();
                            t.push(o.clone());
                            t
                        })
                    })
                    .collect();
            }
            let saved = s.clone();
            let mut result = !any;
            for t in tuples {
                for (v, o) in vars.iter().zip(t) {
                    s.insert(v.name.as_str().to_string(), o);
                }
                let h = holds(body, pos, w, r, s);
                if any && h {
                    result = true;
                    break;
                }
                if !any && !h {
                    result = false;
                    break;
                }
            }
            *s = saved;
            result
        }
        GdKind::Atom(a) => {
            let at = atom(a, s);
            if w.fluent.contains(&at.0) {
                if pos {
                    r.contains(&at)
                } else {
                    true
                }
            } else {
                w.init.contains(&at) == pos
            }
        }
        GdKind::Equality(a, b) => (term(a, s) == term(b, s)) == pos,
        GdKind::Compare(op, a, b) => match (num(a, w, s), num(b, w, s)) {
            (Some(Some(x)), Some(Some(y))) => {
                let v = match op {
                    CompOp::Lt => x < y,
                    CompOp::Le => x <= y,
                    CompOp::Eq => (x - y).abs() < 1e-9,
                    CompOp::Ge => x >= y,
                    CompOp::Gt => x > y,
                };
                v == pos
            }
            (Some(None), _) | (_, Some(None)) => false,
            _ => true,
        },
        GdKind::Preference(..) => true,
    }
}

fn tuples(w: &World, params: &[Typed]) -> Vec<HashMap<String, String>> {
    let mut out = vec![HashMap::new()];
    for p in params {
        let objs = w.of_type(&p.ty);
        out = out
            .into_iter()
            .flat_map(|m: HashMap<String, String>| {
                objs.iter().map(move |o| {
                    let mut m = m.clone();
                    m.insert(p.name.as_str().to_string(), o.clone());
                    m
                })
            })
            .collect();
    }
    out
}

/// Adds of an effect whose conditions hold (relaxed).
fn adds(
    e: &Effect,
    w: &World,
    r: &HashSet<Atom>,
    s: &mut HashMap<String, String>,
    out: &mut Vec<Atom>,
) {
    match &e.kind {
        EffectKind::And(v) => v.iter().for_each(|x| adds(x, w, r, s, out)),
        EffectKind::Forall(vars, inner) => {
            for t in tuples(w, vars) {
                let mut s2 = s.clone();
                s2.extend(t);
                adds(inner, w, r, &mut s2, out);
            }
        }
        EffectKind::When(c, inner) if holds(c, true, w, r, s) => adds(inner, w, r, s, out),
        EffectKind::Add(a) => out.push(atom(a, s)),
        _ => {}
    }
}

fn dur_cond(
    c: &DurGd,
    when: u8,
    w: &World,
    r: &HashSet<Atom>,
    s: &mut HashMap<String, String>,
) -> bool {
    match &c.kind {
        DurGdKind::And(v) => v.iter().all(|x| dur_cond(x, when, w, r, s)),
        DurGdKind::At(TimeSpec::Start, g) => when != 0 || holds(g, true, w, r, s),
        DurGdKind::At(TimeSpec::End, g) => when != 2 || holds(g, true, w, r, s),
        DurGdKind::OverAll(g) => when != 1 || holds(g, true, w, r, s),
        _ => true,
    }
}

fn dur_adds(
    e: &DurEffect,
    start: bool,
    w: &World,
    r: &HashSet<Atom>,
    s: &mut HashMap<String, String>,
    out: &mut Vec<Atom>,
) {
    match &e.kind {
        DurEffectKind::And(v) => v.iter().for_each(|x| dur_adds(x, start, w, r, s, out)),
        DurEffectKind::At(t, eff) if (*t == TimeSpec::Start) == start => adds(eff, w, r, s, out),
        _ => {}
    }
}

fn duration_ok(d: &DurationConstraint, w: &World, s: &HashMap<String, String>) -> bool {
    match &d.kind {
        DurationKind::And(v) => v.iter().all(|x| duration_ok(x, w, s)),
        DurationKind::Simple(_, e) => !matches!(num(e, w, s), Some(None)),
        _ => true,
    }
}

/// The alive actions and reached fluent atoms, by brute force.
fn brute(d: &Domain, p: &Problem) -> (BTreeSet<String>, BTreeSet<String>) {
    let mut parents: HashMap<String, Vec<String>> = HashMap::new();
    for t in &d.types {
        let ps = match &t.ty {
            None => vec!["object".to_string()],
            Some(TypeRef::Single(n)) => vec![n.as_str().to_string()],
            Some(TypeRef::Either(v, _)) => v.iter().map(|n| n.as_str().to_string()).collect(),
        };
        parents
            .entry(t.name.as_str().to_string())
            .or_default()
            .extend(ps);
    }
    let mut objs: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for o in d.constants.iter().chain(&p.objects) {
        let ts = match &o.ty {
            None => vec!["object".to_string()],
            Some(TypeRef::Single(n)) => vec![n.as_str().to_string()],
            Some(TypeRef::Either(v, _)) => v.iter().map(|n| n.as_str().to_string()).collect(),
        };
        objs.entry(o.name.as_str().to_string())
            .or_default()
            .extend(ts);
    }
    let mut fluent = HashSet::new();
    let mut changed_fn = HashSet::new();
    fn scan(e: &Effect, f: &mut HashSet<String>, n: &mut HashSet<String>) {
        match &e.kind {
            EffectKind::And(v) => v.iter().for_each(|x| scan(x, f, n)),
            EffectKind::Forall(_, x) | EffectKind::When(_, x) => scan(x, f, n),
            EffectKind::Add(a) | EffectKind::Del(a) => {
                f.insert(a.pred.as_str().to_string());
            }
            EffectKind::Assign(_, t, _) => {
                n.insert(t.func.as_str().to_string());
            }
            _ => {}
        }
    }
    fn dscan(e: &DurEffect, f: &mut HashSet<String>, n: &mut HashSet<String>) {
        match &e.kind {
            DurEffectKind::And(v) => v.iter().for_each(|x| dscan(x, f, n)),
            DurEffectKind::At(_, x) => scan(x, f, n),
            DurEffectKind::Forall(_, x) | DurEffectKind::When(_, x) => dscan(x, f, n),
            DurEffectKind::Continuous(_, t, _) => {
                n.insert(t.func.as_str().to_string());
            }
        }
    }
    for a in &d.actions {
        if let Some(e) = &a.effect {
            scan(e, &mut fluent, &mut changed_fn);
        }
    }
    for a in &d.durative_actions {
        if let Some(e) = &a.effect {
            dscan(e, &mut fluent, &mut changed_fn);
        }
    }
    let mut init = HashSet::new();
    let mut values = HashMap::new();
    let mut reached: HashSet<Atom> = HashSet::new();
    for e in &p.init {
        match &e.kind {
            InitKind::Atom(a) => {
                init.insert(atom(a, &HashMap::new()));
            }
            InitKind::NumAssign(f, v) => {
                values.insert(
                    (
                        f.func.as_str().to_string(),
                        f.args.iter().map(|t| term(t, &HashMap::new())).collect(),
                    ),
                    *v,
                );
            }
            InitKind::At(_, inner) => match &inner.kind {
                InitKind::Atom(a) => {
                    fluent.insert(a.pred.as_str().to_string());
                    reached.insert(atom(a, &HashMap::new()));
                }
                InitKind::NotAtom(a) => {
                    fluent.insert(a.pred.as_str().to_string());
                }
                InitKind::NumAssign(f, _) => {
                    changed_fn.insert(f.func.as_str().to_string());
                }
                _ => {}
            },
            _ => {}
        }
    }
    let static_fn = d
        .functions
        .iter()
        .map(|f| f.name.as_str().to_string())
        .filter(|f| !changed_fn.contains(f))
        .collect();
    let w = World {
        objs: objs.into_iter().collect(),
        parents,
        fluent,
        init,
        values,
        static_fn,
    };
    reached.extend(w.init.iter().filter(|a| w.fluent.contains(&a.0)).cloned());
    let mut alive = BTreeSet::new();
    loop {
        let before = (reached.len(), alive.len());
        for a in &d.actions {
            for mut s in tuples(&w, &a.params) {
                let ok = a
                    .precondition
                    .as_ref()
                    .is_none_or(|g| holds(g, true, &w, &reached, &mut s));
                if ok {
                    let mut out = Vec::new();
                    if let Some(e) = &a.effect {
                        adds(e, &w, &reached, &mut s, &mut out);
                    }
                    reached.extend(out);
                    let args: Vec<String> = a
                        .params
                        .iter()
                        .map(|t| s[t.name.as_str()].clone())
                        .collect();
                    alive.insert(format!("({} {})", a.name.as_str(), args.join(" ")));
                }
            }
        }
        for a in &d.durative_actions {
            for mut s in tuples(&w, &a.params) {
                if !duration_ok(&a.duration, &w, &s) {
                    continue;
                }
                let c = |when, s: &mut HashMap<String, String>, r: &HashSet<Atom>| {
                    a.condition
                        .as_ref()
                        .is_none_or(|g| dur_cond(g, when, &w, r, s))
                };
                if !c(0, &mut s, &reached) {
                    continue;
                }
                let mut out = Vec::new();
                if let Some(e) = &a.effect {
                    dur_adds(e, true, &w, &reached, &mut s, &mut out);
                }
                reached.extend(out);
                if c(1, &mut s, &reached) && c(2, &mut s, &reached) {
                    let mut out = Vec::new();
                    if let Some(e) = &a.effect {
                        dur_adds(e, false, &w, &reached, &mut s, &mut out);
                    }
                    reached.extend(out);
                    let args: Vec<String> = a
                        .params
                        .iter()
                        .map(|t| s[t.name.as_str()].clone())
                        .collect();
                    alive.insert(format!("({} {})", a.name.as_str(), args.join(" ")));
                }
            }
        }
        if (reached.len(), alive.len()) == before {
            break;
        }
    }
    let facts = reached
        .iter()
        .map(|(p, args)| format!("({p} {})", args.join(" ")))
        .collect();
    (alive, facts)
}

fn compare(domain: &str, problem: &str) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../domains/ground-tests");
    let d = pddl::parse::parse_domain(
        &std::fs::read_to_string(dir.join(domain)).unwrap(),
        pddl::FileId(0),
    )
    .unwrap();
    let p = pddl::parse::parse_problem(
        &std::fs::read_to_string(dir.join(problem)).unwrap(),
        pddl::FileId(1),
    )
    .unwrap();
    let (actions, facts) = brute(&d, &p);
    let g = planner::ground::ground(&d, &p, &planner::ground::GroundOptions::default()).unwrap();
    let norm = |s: &str| s.to_ascii_lowercase().replace(" )", ")");
    let got_actions: BTreeSet<String> = g
        .task
        .actions
        .iter()
        .map(|a| norm(&a.display_name()))
        .collect();
    let want_actions: BTreeSet<String> = actions.iter().map(|a| norm(a)).collect();
    assert_eq!(got_actions, want_actions, "{domain}: actions differ");
    let got_facts: BTreeSet<String> = g.task.facts.iter().map(|f| norm(&f.name)).collect();
    let want_facts: BTreeSet<String> = facts.iter().map(|f| norm(f)).collect();
    assert_eq!(got_facts, want_facts, "{domain}: facts differ");
}

#[test]
fn trucks_lite_matches_brute_force() {
    compare("trucks-lite/domain.pddl", "trucks-lite/problem.pddl");
}

#[test]
fn uav_like_matches_brute_force() {
    compare("uav-like/domain.pddl", "uav-like/problem.pddl");
}

#[test]
fn adl_lite_matches_brute_force() {
    compare("adl-lite/domain.pddl", "adl-lite/problem.pddl");
}

#[test]
fn constraints_domain_matches_brute_force() {
    // Constraints add no action and keep no unreachable fact alive.
    compare("constraints/domain.pddl", "constraints/problem.pddl");
}

#[test]
fn nonlinear_domain_matches_brute_force() {
    compare("nonlinear/domain.pddl", "nonlinear/problem.pddl");
}
