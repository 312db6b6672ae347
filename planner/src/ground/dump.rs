//! A human-readable listing of a ground [`Task`] (`tplan ground --dump`).

use crate::task::*;
use std::fmt::Write;

fn num(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x}")
    }
}

impl Task {
    fn fact_name(&self, f: FactId) -> &str {
        self.facts.get(f.index()).map_or("<?>", |x| x.name.as_str())
    }

    fn var_name(&self, v: VarId) -> &str {
        self.vars.get(v.index()).map_or("<?>", |x| x.name.as_str())
    }

    /// `2 + 3*?duration + 1.5*(fuel u)`.
    pub fn lin_to_string(&self, e: &LinExpr) -> String {
        let mut parts = Vec::new();
        if e.constant != 0.0 || (e.terms.is_empty() && e.duration == 0.0 && e.nonlinear.is_none()) {
            parts.push(num(e.constant));
        }
        if e.duration != 0.0 {
            parts.push(if e.duration == 1.0 {
                "?duration".into()
            } else {
                format!("{}*?duration", num(e.duration))
            });
        }
        for &(v, c) in &e.terms {
            parts.push(if c == 1.0 {
                self.var_name(v).to_string()
            } else {
                format!("{}*{}", num(c), self.var_name(v))
            });
        }
        if let Some(x) = &e.nonlinear {
            parts.push(self.expr_to_string(x));
        }
        parts.join(" + ")
    }

    /// A non-linear remainder in prefix form: `(* (speed a) (time a))`.
    pub fn expr_to_string(&self, e: &Expr) -> String {
        match e {
            Expr::Const(c) => num(*c),
            Expr::Var(v) => self.var_name(*v).to_string(),
            Expr::Duration => "?duration".into(),
            Expr::Neg(x) => format!("(- {})", self.expr_to_string(x)),
            Expr::Bin(op, a, b) => {
                let op = match op {
                    BinOp::Add => "+",
                    BinOp::Sub => "-",
                    BinOp::Mul => "*",
                    BinOp::Div => "/",
                };
                format!(
                    "({op} {} {})",
                    self.expr_to_string(a),
                    self.expr_to_string(b)
                )
            }
        }
    }

    /// A ground trajectory constraint in PDDL3 syntax.
    pub fn constraint_to_string(&self, c: &Constraint) -> String {
        let f = |x: &Formula| self.formula_to_string(x);
        match c {
            Constraint::AtEnd(a) => format!("(at end {})", f(a)),
            Constraint::Always(a) => format!("(always {})", f(a)),
            Constraint::Sometime(a) => format!("(sometime {})", f(a)),
            Constraint::Within(t, a) => format!("(within {} {})", num(*t), f(a)),
            Constraint::AtMostOnce(a) => format!("(at-most-once {})", f(a)),
            Constraint::SometimeAfter(a, b) => format!("(sometime-after {} {})", f(a), f(b)),
            Constraint::SometimeBefore(a, b) => format!("(sometime-before {} {})", f(a), f(b)),
            Constraint::AlwaysWithin(t, a, b) => {
                format!("(always-within {} {} {})", num(*t), f(a), f(b))
            }
            Constraint::HoldDuring(t0, t1, a) => {
                format!("(hold-during {} {} {})", num(*t0), num(*t1), f(a))
            }
            Constraint::HoldAfter(t, a) => format!("(hold-after {} {})", num(*t), f(a)),
        }
    }

    fn formula_to_string(&self, f: &Formula) -> String {
        match f {
            Formula::True => "true".into(),
            Formula::False => "false".into(),
            Formula::Fact(x) => self.fact_name(*x).into(),
            Formula::NotFact(x) => format!("(not {})", self.fact_name(*x)),
            Formula::Num(n) => format!("({} {} 0)", n.op.symbol(), self.lin_to_string(&n.expr)),
            Formula::And(v) => format!(
                "(and {})",
                v.iter()
                    .map(|g| self.formula_to_string(g))
                    .collect::<Vec<_>>()
                    .join(" ")
            ),
            Formula::Or(v) => format!(
                "(or {})",
                v.iter()
                    .map(|g| self.formula_to_string(g))
                    .collect::<Vec<_>>()
                    .join(" ")
            ),
        }
    }

    /// A condition as one line of literals.
    pub fn condition_to_string(&self, c: &Condition) -> String {
        let mut parts: Vec<String> = c
            .pos
            .iter()
            .map(|&f| self.fact_name(f).to_string())
            .collect();
        parts.extend(
            c.neg
                .iter()
                .map(|&f| format!("(not {})", self.fact_name(f))),
        );
        parts.extend(
            c.num
                .iter()
                .map(|n| format!("({} {} 0)", n.op.symbol(), self.lin_to_string(&n.expr))),
        );
        parts.extend(c.complex.iter().map(|f| self.formula_to_string(f)));
        if parts.is_empty() {
            "true".into()
        } else {
            parts.join(" ")
        }
    }

    fn effects_lines(&self, e: &Effects, indent: &str, out: &mut String) {
        for &f in &e.del {
            let _ = writeln!(out, "{indent}del {}", self.fact_name(f));
        }
        for &f in &e.add {
            let _ = writeln!(out, "{indent}add {}", self.fact_name(f));
        }
        for n in &e.num {
            let _ = writeln!(
                out,
                "{indent}{} {} {}",
                n.op.keyword(),
                self.var_name(n.var),
                self.lin_to_string(&n.expr)
            );
        }
        for ce in &e.conditional {
            let _ = writeln!(out, "{indent}when {}:", self.condition_to_string(&ce.cond));
            let inner = Effects {
                add: ce.add.clone(),
                del: ce.del.clone(),
                num: ce.num.clone(),
                conditional: ThinVec::new(),
            };
            self.effects_lines(&inner, &format!("{indent}  "), out);
        }
    }

    /// The whole task as text: facts, variables, initial state, actions,
    /// timeline, axioms, goal and metric. Deterministic.
    pub fn dump(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "task {} / {}", self.domain_name, self.problem_name);
        let _ = writeln!(out, "facts {}", self.facts.len());
        for (i, f) in self.facts.iter().enumerate() {
            let _ = writeln!(
                out,
                "  f{i} {}{}",
                f.name,
                if f.derived { " [derived]" } else { "" }
            );
        }
        let _ = writeln!(out, "vars {}", self.vars.len());
        for (i, v) in self.vars.iter().enumerate() {
            let init = v.init.map_or("undefined".to_string(), num);
            let _ = writeln!(out, "  v{i} {} = {init}", v.name);
        }
        let _ = writeln!(
            out,
            "init {}",
            self.init
                .iter()
                .map(|&f| self.fact_name(f))
                .collect::<Vec<_>>()
                .join(" ")
        );
        let _ = writeln!(out, "actions {}", self.actions.len());
        for (i, a) in self.actions.iter().enumerate() {
            let _ = writeln!(
                out,
                "  a{i} {}{}",
                a.display_name(),
                if a.durative { " [durative]" } else { "" }
            );
            if a.durative {
                let bounds = |v: &[LinExpr]| {
                    v.iter()
                        .map(|e| self.lin_to_string(e))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                let _ = writeln!(
                    out,
                    "    duration min [{}] max [{}]",
                    bounds(&a.duration.min),
                    bounds(&a.duration.max)
                );
                let _ = writeln!(
                    out,
                    "    at start: {}",
                    self.condition_to_string(&a.start_cond)
                );
                let _ = writeln!(out, "    over all: {}", self.condition_to_string(&a.inv));
                let _ = writeln!(out, "    at end: {}", self.condition_to_string(&a.end_cond));
                let _ = writeln!(out, "    start effects:");
                self.effects_lines(&a.start_eff, "      ", &mut out);
                let _ = writeln!(out, "    end effects:");
                self.effects_lines(&a.end_eff, "      ", &mut out);
                for c in &a.continuous {
                    let _ = writeln!(
                        out,
                        "    continuous d{}/dt = {}",
                        self.var_name(c.var),
                        self.lin_to_string(&c.rate)
                    );
                }
            } else {
                let _ = writeln!(out, "    pre: {}", self.condition_to_string(&a.start_cond));
                let _ = writeln!(out, "    effects:");
                self.effects_lines(&a.start_eff, "      ", &mut out);
            }
        }
        let _ = writeln!(out, "timeline {}", self.timeline.len());
        for ev in &self.timeline {
            let _ = writeln!(out, "  at {}:", num(ev.time));
            self.effects_lines(&ev.effects, "    ", &mut out);
        }
        let _ = writeln!(out, "axiom strata {}", self.axiom_strata.len());
        for (s, axs) in self.axiom_strata.iter().enumerate() {
            for ax in axs {
                let _ = writeln!(
                    out,
                    "  [{s}] {} <- {}",
                    self.fact_name(ax.head),
                    self.condition_to_string(&ax.body)
                );
            }
        }
        let _ = writeln!(out, "goal {}", self.condition_to_string(&self.goal));
        if !self.constraints.is_empty() {
            let _ = writeln!(out, "constraints {}", self.constraints.len());
            for c in &self.constraints {
                let _ = writeln!(out, "  {}", self.constraint_to_string(c));
            }
        }
        if !self.preferences.is_empty() {
            let _ = writeln!(out, "preferences {}", self.preferences.len());
            for p in &self.preferences {
                let _ = writeln!(
                    out,
                    "  {} x{}: {}",
                    p.name,
                    num(p.weight),
                    self.constraint_to_string(&p.constraint)
                );
            }
        }
        match &self.metric {
            Some(m) => {
                let dir = match m.direction {
                    Optimization::Minimize => "minimize",
                    Optimization::Maximize => "maximize",
                };
                let _ = writeln!(
                    out,
                    "metric {dir} {}*total-time + {}",
                    num(m.total_time),
                    self.lin_to_string(&m.expr)
                );
            }
            None => {
                let _ = writeln!(out, "metric none");
            }
        }
        out
    }
}
