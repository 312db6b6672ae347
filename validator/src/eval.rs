//! Evaluation of conditions and numeric expressions over the AST, in one
//! state, under variable bindings. Grounding is done here on the fly: every
//! atom and fluent is looked up by its structured key.

use crate::state::State;
use crate::tol;
use crate::world::{AtomId, FluentId, ObjId, World};
use pddl::ast::{BinOp, CompOp, FluentTerm, Gd, GdKind, NumExpr, NumExprKind, Term, Typed};
use pddl::Symbol;
use rustc_hash::{FxHashMap, FxHashSet};

/// Maximum nesting of formulas and derived-predicate calls.
pub const MAX_DEPTH: u32 = 2000;

/// Variable bindings plus the special values `?duration` and `#t`.
#[derive(Clone, Debug, Default)]
pub struct Env {
    pub vars: Vec<(Symbol, ObjId)>,
    pub duration: Option<f64>,
    pub ct: Option<f64>,
}

impl Env {
    pub fn get(&self, s: Symbol) -> Option<ObjId> {
        self.vars
            .iter()
            .rev()
            .find(|(v, _)| *v == s)
            .map(|(_, o)| *o)
    }
}

/// Why an evaluation could not produce a value.
#[derive(Clone, Debug, PartialEq)]
pub enum EvalError {
    /// A numeric fluent without a value was read (VAL: "attempt to access undefined expression").
    Undefined(String),
    /// Division by zero.
    DivZero(String),
    Input(String),
    Unsupported(String),
}

/// Atoms and fluents a condition or effect reads (for the mutex check).
#[derive(Clone, Debug, Default)]
pub struct Reads {
    pub atoms: Vec<AtomId>,
    pub fluents: Vec<FluentId>,
}

/// Values outside the state that expressions may read.
#[derive(Clone, Debug, Default)]
pub struct Extra {
    pub total_time: Option<f64>,
    pub violations: FxHashMap<Symbol, f64>,
    /// Treat `<` / `>` as `<=` / `>=` (end points of an open interval under continuous change).
    pub relax_strict: bool,
    /// Slack of numeric comparisons in conditions (VAL's tolerance).
    pub cmp_tol: f64,
}

/// Per-state memo of derived atoms.
#[derive(Clone, Debug, Default)]
pub struct DerivedCache {
    values: FxHashMap<AtomId, bool>,
    in_progress: FxHashSet<AtomId>,
    cycle_hits: u64,
}

impl DerivedCache {
    pub fn clear(&mut self) {
        self.values.clear();
        self.in_progress.clear();
    }
}

/// An evaluator over one state.
pub struct Eval<'c, 'a> {
    pub w: &'c mut World<'a>,
    pub state: &'c State,
    pub cache: &'c mut DerivedCache,
    pub reads: Option<&'c mut Reads>,
    pub extra: &'c Extra,
    depth: u32,
    /// See [`Eval::with_mutex_reads`].
    mention_reads: bool,
}

impl<'c, 'a> Eval<'c, 'a> {
    /// The bindings of a derived-predicate rule for `args`, when the rule's
    /// parameters take them (same arity, every object of its parameter's type).
    pub(crate) fn rule_env(&self, r: &pddl::ast::DerivedPredicate, args: &[ObjId]) -> Option<Env> {
        let fits = r.params.len() == args.len()
            && r.params
                .iter()
                .zip(args)
                .all(|(p, &o)| self.w.has_type(o, &p.ty));
        fits.then(|| Env {
            vars: r
                .params
                .iter()
                .map(|p| p.name.sym)
                .zip(args.iter().copied())
                .collect(),
            duration: None,
            ct: None,
        })
    }

    pub fn new(
        w: &'c mut World<'a>,
        state: &'c State,
        cache: &'c mut DerivedCache,
        extra: &'c Extra,
    ) -> Eval<'c, 'a> {
        Eval {
            w,
            state,
            cache,
            reads: None,
            extra,
            depth: 0,
            mention_reads: false,
        }
    }

    pub fn with_reads(mut self, reads: &'c mut Reads) -> Eval<'c, 'a> {
        self.reads = Some(reads);
        self
    }

    /// Records reads for the no-moving-targets check: a condition that holds
    /// reads everything it mentions, whatever its shape; one that fails reads
    /// nothing (as VAL marks a conditional effect's condition only when the
    /// effect fires; a failed precondition ends the plan anyway).
    pub fn with_mutex_reads(mut self, reads: &'c mut Reads) -> Eval<'c, 'a> {
        self.reads = Some(reads);
        self.mention_reads = true;
        self
    }

    /// Whether more nesting is allowed (explanations of derived predicates stop there).
    pub fn depth_left(&self) -> bool {
        self.depth < MAX_DEPTH / 2
    }

    /// Resolves a term to an object.
    pub fn term(&self, t: &Term, env: &Env) -> Result<ObjId, EvalError> {
        match t {
            Term::Var(n) => env
                .get(n.sym)
                .ok_or_else(|| EvalError::Input(format!("unbound variable ?{n}"))),
            Term::Const(n) => self
                .w
                .object(n.sym)
                .ok_or_else(|| EvalError::Input(format!("unknown object `{n}`"))),
            Term::Function(f) => Err(EvalError::Unsupported(format!(
                "object fluents (term ({} ...))",
                f.func
            ))),
        }
    }

    /// Builds `[head, args...]` on the stack (heap only beyond 15 arguments) and passes it to `f`.
    fn with_key<T>(
        &mut self,
        head: Symbol,
        args: &[Term],
        env: &Env,
        f: impl FnOnce(&mut World<'a>, &[u32]) -> T,
    ) -> Result<T, EvalError> {
        let h = self.w.head(head);
        if args.len() < 16 {
            let mut buf = [0u32; 16];
            buf[0] = h;
            for (i, a) in args.iter().enumerate() {
                buf[i + 1] = self.term(a, env)?.0;
            }
            Ok(f(self.w, &buf[..=args.len()]))
        } else {
            let mut buf = Vec::with_capacity(args.len() + 1);
            buf.push(h);
            for a in args {
                buf.push(self.term(a, env)?.0);
            }
            Ok(f(self.w, &buf))
        }
    }

    /// The id of a ground atom (interned).
    pub fn atom_id(&mut self, pred: Symbol, args: &[Term], env: &Env) -> Result<AtomId, EvalError> {
        self.with_key(pred, args, env, |w, k| AtomId(w.atoms.intern(k)))
    }

    /// The id of a ground fluent (interned).
    pub fn fluent_id(&mut self, f: &FluentTerm, env: &Env) -> Result<FluentId, EvalError> {
        self.with_key(f.func.sym, &f.args, env, |w, k| {
            FluentId(w.fluents.intern(k))
        })
    }

    /// Truth of an atom, derived or basic.
    pub fn atom(&mut self, id: AtomId) -> Result<bool, EvalError> {
        if let Some(r) = self.reads.as_deref_mut() {
            r.atoms.push(id);
        }
        let key = self.w.atoms.key(id.0);
        let pred = key
            .first()
            .and_then(|&h| self.w.heads.get(h as usize))
            .copied();
        match pred {
            Some(p) if self.w.is_derived(p) => self.derived(id, p),
            _ => Ok(self.state.has(id)),
        }
    }

    fn derived(&mut self, id: AtomId, pred: Symbol) -> Result<bool, EvalError> {
        if let Some(&v) = self.cache.values.get(&id) {
            return Ok(v);
        }
        if self.cache.in_progress.contains(&id) {
            self.cache.cycle_hits += 1;
            return Ok(false);
        }
        if self.depth > MAX_DEPTH {
            return Err(EvalError::Unsupported(format!(
                "derived predicates nested deeper than {MAX_DEPTH}"
            )));
        }
        let args: Vec<ObjId> = self.w.atoms.key(id.0)[1..]
            .iter()
            .map(|&o| ObjId(o))
            .collect();
        let rules = self.w.derived.get(&pred).cloned().unwrap_or_default();
        self.cache.in_progress.insert(id);
        let hits_before = self.cache.cycle_hits;
        self.depth += 1;
        let mut result = Ok(false);
        for r in rules {
            let Some(env) = self.rule_env(r, &args) else {
                continue;
            };
            match self.gd(&r.body, &env) {
                Ok(true) => {
                    result = Ok(true);
                    break;
                }
                Ok(false) => {}
                Err(e) => {
                    result = Err(e);
                    break;
                }
            }
        }
        self.depth -= 1;
        self.cache.in_progress.remove(&id);
        if let Ok(v) = result {
            // A `false` reached through a cycle is only provisional.
            if v || self.cache.cycle_hits == hits_before {
                self.cache.values.insert(id, v);
            }
        }
        result
    }

    /// Truth of a goal description. Recorded reads are the atoms and fluents
    /// the evaluation looked at; with [`Eval::with_mutex_reads`], a true
    /// formula records every atom and fluent it mentions instead (see
    /// [`Eval::mentions`]) and a false one nothing.
    pub fn gd(&mut self, g: &Gd, env: &Env) -> Result<bool, EvalError> {
        if !self.mention_reads {
            return self.gd_checked(g, env);
        }
        let Some(reads) = self.reads.take() else {
            return self.gd_checked(g, env);
        };
        let value = self.gd_checked(g, env);
        self.reads = Some(reads);
        if let Ok(true) = value {
            let mut seen = FxHashSet::default();
            let mut found = Reads::default();
            self.mentions(g, env, &mut found, &mut seen)?;
            if let Some(r) = self.reads.as_deref_mut() {
                r.atoms.extend(found.atoms);
                r.fluents.extend(found.fluents);
            }
        }
        value
    }

    /// Every atom and fluent `g` mentions under `env`, whatever its shape:
    /// both sides of `or` and `imply`, negated parts, every instance of a
    /// quantifier, and, for a derived atom, the bodies of its rules (each
    /// derived atom expanded once, `seen`). This is the set VAL's
    /// no-moving-targets check marks as read (its `markOwnedPreconditions`).
    pub fn mentions(
        &mut self,
        g: &Gd,
        env: &Env,
        out: &mut Reads,
        seen: &mut FxHashSet<AtomId>,
    ) -> Result<(), EvalError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            self.depth -= 1;
            return Err(EvalError::Unsupported(format!(
                "conditions nested deeper than {MAX_DEPTH}"
            )));
        }
        let r = self.mentions_inner(g, env, out, seen);
        self.depth -= 1;
        r
    }

    fn mentions_inner(
        &mut self,
        g: &Gd,
        env: &Env,
        out: &mut Reads,
        seen: &mut FxHashSet<AtomId>,
    ) -> Result<(), EvalError> {
        match &g.kind {
            GdKind::And(gs) | GdKind::Or(gs) => {
                for x in gs {
                    self.mentions(x, env, out, seen)?;
                }
                Ok(())
            }
            GdKind::Not(x) | GdKind::Preference(_, x) => self.mentions(x, env, out, seen),
            GdKind::Imply(a, b) => {
                self.mentions(a, env, out, seen)?;
                self.mentions(b, env, out, seen)
            }
            GdKind::Exists(vars, body) | GdKind::Forall(vars, body) => {
                let mut e = env.clone();
                self.for_each_binding(vars, &mut e, &mut |ev, e| {
                    ev.mentions(body, e, out, seen)?;
                    Ok(true)
                })?;
                Ok(())
            }
            GdKind::Atom(a) => {
                let id = self.atom_id(a.pred.sym, &a.args, env)?;
                out.atoms.push(id);
                self.derived_mentions(id, out, seen)
            }
            GdKind::Equality(_, _) => Ok(()),
            GdKind::Compare(_, a, b) => {
                self.num_mentions(a, env, out)?;
                self.num_mentions(b, env, out)
            }
        }
    }

    /// The atoms and fluents the rules of a derived atom mention.
    fn derived_mentions(
        &mut self,
        id: AtomId,
        out: &mut Reads,
        seen: &mut FxHashSet<AtomId>,
    ) -> Result<(), EvalError> {
        let key = self.w.atoms.key(id.0);
        let Some(pred) = key
            .first()
            .and_then(|&h| self.w.heads.get(h as usize))
            .copied()
        else {
            return Ok(());
        };
        if !self.w.is_derived(pred) || !seen.insert(id) {
            return Ok(());
        }
        let args: Vec<ObjId> = key[1..].iter().map(|&o| ObjId(o)).collect();
        let rules = self.w.derived.get(&pred).cloned().unwrap_or_default();
        for r in rules {
            let Some(env) = self.rule_env(r, &args) else {
                continue;
            };
            self.mentions(&r.body, &env, out, seen)?;
        }
        Ok(())
    }

    /// The fluents a numeric expression mentions.
    pub fn num_mentions(
        &mut self,
        e: &NumExpr,
        env: &Env,
        out: &mut Reads,
    ) -> Result<(), EvalError> {
        match &e.kind {
            NumExprKind::Fluent(f) => {
                let id = self.fluent_id(f, env)?;
                out.fluents.push(id);
                Ok(())
            }
            NumExprKind::Op(_, args) => {
                for x in args {
                    self.num_mentions(x, env, out)?;
                }
                Ok(())
            }
            NumExprKind::Neg(x) => self.num_mentions(x, env, out),
            _ => Ok(()),
        }
    }

    fn gd_checked(&mut self, g: &Gd, env: &Env) -> Result<bool, EvalError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            self.depth -= 1;
            return Err(EvalError::Unsupported(format!(
                "conditions nested deeper than {MAX_DEPTH}"
            )));
        }
        let r = self.gd_inner(g, env);
        self.depth -= 1;
        r
    }

    fn gd_inner(&mut self, g: &Gd, env: &Env) -> Result<bool, EvalError> {
        match &g.kind {
            // Every conjunct is evaluated (no short cut), as VAL does: an
            // undefined value anywhere in a conjunction is an error even when
            // another conjunct is false.
            GdKind::And(gs) => {
                let mut all = true;
                for x in gs {
                    all &= self.gd(x, env)?;
                }
                Ok(all)
            }
            GdKind::Or(gs) => {
                for x in gs {
                    if self.gd(x, env)? {
                        return Ok(true);
                    }
                }
                Ok(false)
            }
            GdKind::Not(x) => Ok(!self.gd(x, env)?),
            GdKind::Imply(a, b) => Ok(!self.gd(a, env)? || self.gd(b, env)?),
            GdKind::Exists(vars, body) => self.quant(vars, body, env, true),
            GdKind::Forall(vars, body) => self.quant(vars, body, env, false),
            GdKind::Atom(a) => {
                let id = self.atom_id(a.pred.sym, &a.args, env)?;
                self.atom(id)
            }
            GdKind::Equality(a, b) => Ok(self.term(a, env)? == self.term(b, env)?),
            GdKind::Compare(op, a, b) => {
                let x = self.num(a, env)?;
                let y = self.num(b, env)?;
                Ok(compare(
                    *op,
                    x,
                    y,
                    self.extra.relax_strict,
                    self.extra.cmp_tol,
                ))
            }
            // Preferences are soft: they never make a condition false; their
            // violations are counted separately.
            GdKind::Preference(_, _) => Ok(true),
        }
    }

    /// `exists` (`any = true`) or `forall` over typed variables.
    fn quant(
        &mut self,
        vars: &[Typed],
        body: &Gd,
        env: &Env,
        any: bool,
    ) -> Result<bool, EvalError> {
        let mut e = env.clone();
        let mut found = !any;
        self.for_each_binding(vars, &mut e, &mut |ev, e| {
            let v = ev.gd(body, e)?;
            if v == any {
                found = any;
                return Ok(false);
            }
            Ok(true)
        })?;
        Ok(found)
    }

    /// Calls `f` for every binding of `vars` (pushed onto `env`); stops when `f` returns false.
    pub fn for_each_binding(
        &mut self,
        vars: &[Typed],
        env: &mut Env,
        f: &mut dyn FnMut(&mut Self, &mut Env) -> Result<bool, EvalError>,
    ) -> Result<bool, EvalError> {
        let Some((first, rest)) = vars.split_first() else {
            return f(self, env);
        };
        let objs = self.w.objects_of(&first.ty);
        for o in objs {
            env.vars.push((first.name.sym, o));
            let go_on = self.for_each_binding(rest, env, f);
            env.vars.pop();
            if !go_on? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Value of a numeric expression.
    pub fn num(&mut self, e: &NumExpr, env: &Env) -> Result<f64, EvalError> {
        match &e.kind {
            NumExprKind::Number(x) => Ok(*x),
            NumExprKind::Fluent(f) => {
                let id = self.fluent_id(f, env)?;
                if let Some(r) = self.reads.as_deref_mut() {
                    r.fluents.push(id);
                }
                self.state
                    .value(id)
                    .ok_or_else(|| EvalError::Undefined(self.w.fluent_text(id)))
            }
            NumExprKind::Op(op, args) => {
                let Some((first, rest)) = args.split_first() else {
                    return Err(EvalError::Input(format!(
                        "({}) without operands",
                        op.symbol()
                    )));
                };
                let mut acc = self.num(first, env)?;
                if rest.is_empty() && *op == BinOp::Sub {
                    return Ok(-acc);
                }
                for x in rest {
                    let v = self.num(x, env)?;
                    acc = match op {
                        BinOp::Add => acc + v,
                        BinOp::Sub => acc - v,
                        BinOp::Mul => acc * v,
                        BinOp::Div => {
                            if v == 0.0 {
                                return Err(EvalError::DivZero(format!("{acc} / 0")));
                            }
                            acc / v
                        }
                    };
                }
                Ok(acc)
            }
            NumExprKind::Neg(x) => Ok(-self.num(x, env)?),
            NumExprKind::Duration => env
                .duration
                .ok_or_else(|| EvalError::Input("?duration outside a durative action".into())),
            NumExprKind::ContinuousTime => env
                .ct
                .ok_or_else(|| EvalError::Input("#t outside a continuous effect".into())),
            NumExprKind::TotalTime => self
                .extra
                .total_time
                .ok_or_else(|| EvalError::Input("total-time outside the metric".into())),
            NumExprKind::IsViolated(n) => {
                Ok(self.extra.violations.get(&n.sym).copied().unwrap_or(0.0))
            }
        }
    }
}

/// A numeric comparison with rounding slack.
pub fn compare(op: CompOp, x: f64, y: f64, relax_strict: bool, slack: f64) -> bool {
    if slack > 0.0 {
        return match op {
            CompOp::Lt => x < y + slack,
            CompOp::Le => x <= y + slack,
            CompOp::Eq => (x - y).abs() < slack,
            CompOp::Ge => x >= y - slack,
            CompOp::Gt => x > y - slack,
        };
    }
    match op {
        CompOp::Lt if relax_strict => tol::le(x, y),
        CompOp::Gt if relax_strict => tol::ge(x, y),
        CompOp::Lt => tol::lt(x, y),
        CompOp::Le => tol::le(x, y),
        CompOp::Eq => tol::eq(x, y),
        CompOp::Ge => tol::ge(x, y),
        CompOp::Gt => tol::gt(x, y),
    }
}
