//! PDDL3 trajectory constraints, hard or as preferences, monitored over the
//! sequence of states: the initial state and the state after each happening
//! (the state's time is its happening's time).

use crate::eval::{Env, Eval, EvalError, Reads};
use crate::exec::{eval_stop, Exec, R};
use crate::fmt;
use crate::text::num;
use pddl::ast::{Con, ConKind, Gd};
use pddl::Symbol;
use rustc_hash::FxHashMap;

#[derive(Clone, Debug)]
enum Mon {
    AtEnd,
    Always {
        ok: bool,
    },
    Sometime {
        seen: bool,
    },
    Within {
        d: f64,
        seen: bool,
    },
    AtMostOnce {
        was: bool,
        count: u32,
    },
    SometimeAfter {
        pending: bool,
    },
    SometimeBefore {
        seen_b: bool,
        ok: bool,
    },
    AlwaysWithin {
        d: f64,
        deadline: Option<f64>,
        ok: bool,
    },
    HoldDuring {
        from: f64,
        to: f64,
        ok: bool,
    },
    HoldAfter {
        from: f64,
        ok: bool,
    },
}

/// One ground trajectory constraint.
#[derive(Clone, Debug)]
pub struct Instance<'a> {
    /// `Some(name)` for a preference (soft), `None` for a hard constraint.
    pub pref: Option<Symbol>,
    a: &'a Gd,
    b: Option<&'a Gd>,
    env: Env,
    mon: Mon,
    con: &'a ConKind,
    /// Cached truth of `a` and `b`, valid while `dirty` is false.
    cached: (bool, bool),
    dirty: bool,
    registered: Vec<(bool, u32)>,
    /// Time of the first state where the constraint became violated.
    first_bad: Option<f64>,
}

/// All constraints of a domain and problem.
#[derive(Clone, Debug, Default)]
pub struct Monitor<'a> {
    pub items: Vec<Instance<'a>>,
    /// `(is_fluent, id)` -> instances whose formulas read it.
    deps: FxHashMap<(bool, u32), Vec<usize>>,
    /// Re-evaluate everything every time (derived predicates hide their reads behind a cache).
    always: bool,
}

impl<'a> Monitor<'a> {
    /// Grounds the constraints (expanding `forall`).
    pub fn new(ex: &mut Exec<'a, '_>) -> R<Monitor<'a>> {
        let mut m = Monitor {
            always: !ex.w.derived.is_empty(),
            ..Monitor::default()
        };
        let cons: Vec<&'a Con> =
            ex.w.domain
                .constraints
                .iter()
                .chain(ex.w.problem.constraints.iter())
                .collect();
        for c in cons {
            m.add(ex, c, &mut Env::default(), None)?;
        }
        Ok(m)
    }

    fn add(
        &mut self,
        ex: &mut Exec<'a, '_>,
        c: &'a Con,
        env: &mut Env,
        pref: Option<Symbol>,
    ) -> R<()> {
        let (mon, a, b) = match &c.kind {
            ConKind::And(cs) => {
                for x in cs {
                    self.add(ex, x, env, pref)?;
                }
                return Ok(());
            }
            ConKind::Forall(vars, body) => {
                let objs: Vec<Vec<crate::world::ObjId>> =
                    vars.iter().map(|v| ex.w.objects_of(&v.ty)).collect();
                let mut idx = vec![0usize; vars.len()];
                if objs.iter().any(|o| o.is_empty()) {
                    return Ok(());
                }
                loop {
                    let n = env.vars.len();
                    for (k, v) in vars.iter().enumerate() {
                        env.vars.push((v.name.sym, objs[k][idx[k]]));
                    }
                    self.add(ex, body, env, pref)?;
                    env.vars.truncate(n);
                    let mut k = 0;
                    loop {
                        if k == idx.len() {
                            return Ok(());
                        }
                        idx[k] += 1;
                        if idx[k] < objs[k].len() {
                            break;
                        }
                        idx[k] = 0;
                        k += 1;
                    }
                }
            }
            ConKind::Preference(name, body) => {
                let n = name
                    .map(|n| n.sym)
                    .unwrap_or_else(|| Symbol::intern("anonymous"));
                return self.add(ex, body, env, Some(n));
            }
            ConKind::AtEnd(g) => (Mon::AtEnd, g, None),
            ConKind::Always(g) => (Mon::Always { ok: true }, g, None),
            ConKind::Sometime(g) => (Mon::Sometime { seen: false }, g, None),
            ConKind::Within(d, g) => (Mon::Within { d: *d, seen: false }, g, None),
            ConKind::AtMostOnce(g) => (
                Mon::AtMostOnce {
                    was: false,
                    count: 0,
                },
                g,
                None,
            ),
            ConKind::SometimeAfter(a, b) => (Mon::SometimeAfter { pending: false }, a, Some(b)),
            ConKind::SometimeBefore(a, b) => (
                Mon::SometimeBefore {
                    seen_b: false,
                    ok: true,
                },
                a,
                Some(b),
            ),
            ConKind::AlwaysWithin(d, a, b) => (
                Mon::AlwaysWithin {
                    d: *d,
                    deadline: None,
                    ok: true,
                },
                a,
                Some(b),
            ),
            ConKind::HoldDuring(t1, t2, g) => (
                Mon::HoldDuring {
                    from: *t1,
                    to: *t2,
                    ok: true,
                },
                g,
                None,
            ),
            ConKind::HoldAfter(t, g) => (Mon::HoldAfter { from: *t, ok: true }, g, None),
        };
        self.items.push(Instance {
            pref,
            a,
            b,
            env: env.clone(),
            mon,
            con: &c.kind,
            cached: (false, false),
            dirty: true,
            registered: Vec::new(),
            first_bad: None,
        });
        Ok(())
    }

    /// Observes the current state of `ex` at time `t`. Only instances that
    /// read something the last happening changed are re-evaluated.
    pub fn observe(&mut self, ex: &mut Exec<'a, '_>, t: f64) -> R<()> {
        for a in &ex.changed_atoms {
            if let Some(is) = self.deps.get(&(false, a.0)) {
                for &i in is {
                    if let Some(it) = self.items.get_mut(i) {
                        it.dirty = true;
                    }
                }
            }
        }
        for f in &ex.changed_fluents {
            if let Some(is) = self.deps.get(&(true, f.0)) {
                for &i in is {
                    if let Some(it) = self.items.get_mut(i) {
                        it.dirty = true;
                    }
                }
            }
        }
        for (idx, it) in self.items.iter_mut().enumerate() {
            if matches!(it.mon, Mon::AtEnd) {
                continue;
            }
            if it.dirty || self.always {
                let mut reads = Reads::default();
                let mut ev = Eval::new(&mut ex.w, &ex.state, &mut ex.cache, &ex.extra)
                    .with_reads(&mut reads);
                let va = ev.gd(it.a, &it.env).map_err(|e| stop(e, t))?;
                let vb = match it.b {
                    Some(b) => ev.gd(b, &it.env).map_err(|e| stop(e, t))?,
                    None => false,
                };
                it.cached = (va, vb);
                it.dirty = false;
                let keys = reads
                    .atoms
                    .iter()
                    .map(|a| (false, a.0))
                    .chain(reads.fluents.iter().map(|f| (true, f.0)));
                for k in keys {
                    if !it.registered.contains(&k) {
                        it.registered.push(k);
                        self.deps.entry(k).or_default().push(idx);
                    }
                }
            }
            let (va, vb) = it.cached;
            let before = violated_now(&it.mon);
            match &mut it.mon {
                Mon::AtEnd => {}
                Mon::Always { ok } => *ok &= va,
                Mon::Sometime { seen } => *seen |= va,
                Mon::Within { d, seen } => *seen |= va && t <= *d,
                Mon::AtMostOnce { was, count } => {
                    if va && !*was {
                        *count += 1;
                    }
                    *was = va;
                }
                Mon::SometimeAfter { pending } => {
                    if vb {
                        *pending = false;
                    } else if va {
                        *pending = true;
                    }
                }
                Mon::SometimeBefore { seen_b, ok } => {
                    if va && !*seen_b {
                        *ok = false;
                    }
                    *seen_b |= vb;
                }
                Mon::AlwaysWithin { d, deadline, ok } => {
                    // A response first seen after the deadline is too late,
                    // even in the first state past it (VAL and PDDL3 agree).
                    if let Some(dl) = *deadline {
                        if t > dl {
                            *ok = false;
                        }
                    }
                    if vb {
                        *deadline = None;
                    } else if va && deadline.is_none() {
                        *deadline = Some(t + *d);
                    }
                }
                Mon::HoldDuring { from, to, ok } => {
                    if t >= *from && t < *to {
                        *ok &= va;
                    }
                }
                Mon::HoldAfter { from, ok } => {
                    if t > *from {
                        *ok &= va;
                    }
                }
            }
            if !before && violated_now(&it.mon) && it.first_bad.is_none() {
                it.first_bad = Some(t);
            }
        }
        Ok(())
    }

    /// Final verdicts: `(preference name or None, satisfied, text if violated)` for every instance.
    pub fn finish(
        &mut self,
        ex: &mut Exec<'a, '_>,
        t: f64,
    ) -> R<Vec<(Option<Symbol>, bool, String)>> {
        let mut out = Vec::new();
        for it in &mut self.items {
            let ok = match &it.mon {
                Mon::AtEnd => {
                    let mut ev = Eval::new(&mut ex.w, &ex.state, &mut ex.cache, &ex.extra);
                    ev.gd(it.a, &it.env).map_err(|e| stop(e, t))?
                }
                Mon::Always { ok } => *ok,
                Mon::Sometime { seen } | Mon::Within { seen, .. } => *seen,
                Mon::AtMostOnce { count, .. } => *count <= 1,
                Mon::SometimeAfter { pending } => !*pending,
                Mon::SometimeBefore { ok, .. } => *ok,
                Mon::AlwaysWithin { deadline, ok, .. } => *ok && deadline.is_none(),
                Mon::HoldDuring { ok, .. } | Mon::HoldAfter { ok, .. } => *ok,
            };
            let text = if ok {
                String::new()
            } else {
                let d = describe(ex, it.con, it.a, it.b, &it.env);
                match it.first_bad {
                    Some(tb) => format!(
                        "{d}, first violated in the state at {}",
                        crate::text::time(tb)
                    ),
                    None => d,
                }
            };
            out.push((it.pref, ok, text));
        }
        Ok(out)
    }
}

fn stop(e: EvalError, t: f64) -> crate::exec::Stop {
    eval_stop(e, Some(t), vec![], "checking a trajectory constraint")
}

fn describe(ex: &Exec<'_, '_>, k: &ConKind, a: &Gd, b: Option<&Gd>, env: &Env) -> String {
    let ga = fmt::gd(&ex.w, a, env);
    let gb = b.map(|b| fmt::gd(&ex.w, b, env)).unwrap_or_default();
    match k {
        ConKind::AtEnd(_) => format!("(at end {ga})"),
        ConKind::Always(_) => format!("(always {ga})"),
        ConKind::Sometime(_) => format!("(sometime {ga})"),
        ConKind::Within(d, _) => format!("(within {} {ga})", num(*d)),
        ConKind::AtMostOnce(_) => format!("(at-most-once {ga})"),
        ConKind::SometimeAfter(_, _) => format!("(sometime-after {ga} {gb})"),
        ConKind::SometimeBefore(_, _) => format!("(sometime-before {ga} {gb})"),
        ConKind::AlwaysWithin(d, _, _) => format!("(always-within {} {ga} {gb})", num(*d)),
        ConKind::HoldDuring(t1, t2, _) => format!("(hold-during {} {} {ga})", num(*t1), num(*t2)),
        ConKind::HoldAfter(t, _) => format!("(hold-after {} {ga})", num(*t)),
        _ => ga,
    }
}

/// Whether a monitor is already irrecoverably violated.
fn violated_now(m: &Mon) -> bool {
    match m {
        Mon::Always { ok }
        | Mon::SometimeBefore { ok, .. }
        | Mon::HoldDuring { ok, .. }
        | Mon::HoldAfter { ok, .. } => !*ok,
        Mon::AlwaysWithin { ok, .. } => !*ok,
        Mon::AtMostOnce { count, .. } => *count > 1,
        _ => false,
    }
}
