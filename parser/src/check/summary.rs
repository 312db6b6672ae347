//! What `tplan check` reports about clean input: requirements declared and
//! used, and the size of each part of the domain, problem and plans. A value
//! ([`Summary`]) with two printers: [`Summary::to_text`] and serde (JSON).

use super::{analyze_domain, analyze_problem};
use crate::ast::{Domain, GdKind, InitKind, NumExpr, NumExprKind, Optimization, Plan, Problem};
use serde::Serialize;

/// Requirement flags: declared (domain and problem), used (computed from the
/// text), and used but not declared.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct RequirementSummary {
    pub declared: Vec<String>,
    pub used: Vec<String>,
    pub missing: Vec<String>,
}

/// Sizes of a domain.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct DomainSummary {
    pub name: String,
    pub types: usize,
    pub constants: usize,
    pub predicates: usize,
    pub functions: usize,
    pub instant_actions: usize,
    pub durative_actions: usize,
    pub derived_predicates: usize,
    /// PDDL+ processes and events (left out of the JSON when there are none).
    #[serde(skip_serializing_if = "is_zero")]
    pub processes: usize,
    #[serde(skip_serializing_if = "is_zero")]
    pub events: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// Sizes of a problem.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct ProblemSummary {
    pub name: String,
    pub objects: usize,
    pub init_facts: usize,
    pub numeric_inits: usize,
    pub timed_initial_literals: usize,
    pub timed_initial_fluents: usize,
    /// Top-level conjuncts of the goal.
    pub goals: usize,
    /// The metric in force, e.g. `minimize (total-time)`.
    pub metric: Option<String>,
}

/// One plan of a plan file.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct PlanSummary {
    pub file: String,
    /// Index of the plan in its file, from 1.
    pub index: usize,
    pub steps: usize,
}

/// Everything `tplan check` prints for clean input.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Summary {
    pub requirements: RequirementSummary,
    pub domain: DomainSummary,
    pub problem: Option<ProblemSummary>,
    pub plans: Vec<PlanSummary>,
}

/// Computes the summary. `plans` pairs each plan file's display name with its plans.
pub fn summarize(
    domain: &Domain,
    problem: Option<&Problem>,
    plans: &[(String, &[Plan])],
) -> Summary {
    let mut declared: Vec<_> = domain.requirements.iter().map(|r| r.req).collect();
    if let Some(p) = problem {
        declared.extend(p.requirements.iter().map(|r| r.req));
    }
    declared.sort();
    declared.dedup();
    let mut used: Vec<_> = analyze_domain(domain)
        .requirements_used()
        .into_iter()
        .map(|(r, _)| r)
        .collect();
    if let Some(p) = problem {
        used.extend(
            analyze_problem(domain, p)
                .requirements_used()
                .into_iter()
                .map(|(r, _)| r),
        );
    }
    used.sort();
    used.dedup();
    let decl_refs: Vec<_> = domain
        .requirements
        .iter()
        .chain(problem.into_iter().flat_map(|p| p.requirements.iter()))
        .collect();
    let closure = super::reqs::closure(&decl_refs);
    let missing = used
        .iter()
        .filter(|r| **r != crate::ast::Requirement::Strips && !closure.contains(*r))
        .map(|r| r.keyword().to_string())
        .collect();
    let kw = |v: &[crate::ast::Requirement]| v.iter().map(|r| r.keyword().to_string()).collect();
    Summary {
        requirements: RequirementSummary {
            declared: kw(&declared),
            used: kw(&used),
            missing,
        },
        domain: DomainSummary {
            name: domain.name.to_string(),
            types: domain.types.len(),
            constants: domain.constants.len(),
            predicates: domain.predicates.len(),
            functions: domain.functions.len(),
            instant_actions: domain.actions.len(),
            durative_actions: domain.durative_actions.len(),
            derived_predicates: domain.derived.len(),
            processes: domain.processes.len(),
            events: domain.events.len(),
        },
        problem: problem.map(problem_summary),
        plans: plans
            .iter()
            .flat_map(|(file, ps)| {
                ps.iter().enumerate().map(move |(i, p)| PlanSummary {
                    file: file.clone(),
                    index: i + 1,
                    steps: p.steps.len(),
                })
            })
            .collect(),
    }
}

fn problem_summary(p: &Problem) -> ProblemSummary {
    let mut s = ProblemSummary {
        name: p.name.to_string(),
        objects: p.objects.len(),
        ..ProblemSummary::default()
    };
    for e in &p.init {
        match &e.kind {
            InitKind::Atom(_) | InitKind::NotAtom(_) => s.init_facts += 1,
            InitKind::NumAssign(..) | InitKind::ObjAssign(..) => s.numeric_inits += 1,
            InitKind::At(_, inner) => match inner.kind {
                InitKind::NumAssign(..) | InitKind::ObjAssign(..) => s.timed_initial_fluents += 1,
                _ => s.timed_initial_literals += 1,
            },
        }
    }
    s.goals = match p.goal.as_ref().map(|g| &g.kind) {
        None => 0,
        Some(GdKind::And(v)) => v.len(),
        Some(_) => 1,
    };
    s.metric = p.metric().map(|m| {
        let dir = match m.direction {
            Optimization::Minimize => "minimize",
            Optimization::Maximize => "maximize",
        };
        format!("{dir} {}", show_expr(&m.expr))
    });
    s
}

/// A numeric expression in PDDL syntax (for the metric line).
fn show_expr(e: &NumExpr) -> String {
    match &e.kind {
        NumExprKind::Number(v) => format!("{v}"),
        NumExprKind::Fluent(f) => {
            let mut s = format!("({}", f.func);
            for a in &f.args {
                match a {
                    crate::ast::Term::Var(n) => s.push_str(&format!(" ?{n}")),
                    crate::ast::Term::Const(n) => s.push_str(&format!(" {n}")),
                    crate::ast::Term::Function(g) => s.push_str(&format!(" ({} ...)", g.func)),
                }
            }
            s.push(')');
            s
        }
        NumExprKind::Op(op, v) => {
            let parts: Vec<String> = v.iter().map(show_expr).collect();
            format!("({} {})", op.symbol(), parts.join(" "))
        }
        NumExprKind::Neg(x) => format!("(- {})", show_expr(x)),
        NumExprKind::Duration => "?duration".to_string(),
        NumExprKind::ContinuousTime => "#t".to_string(),
        NumExprKind::TotalTime => "(total-time)".to_string(),
        NumExprKind::IsViolated(n) => format!("(is-violated {n})"),
    }
}

impl Summary {
    /// The text printer: one `key: value` line per item, stable for tools to grep.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        let list = |v: &[String]| {
            if v.is_empty() {
                "(none)".to_string()
            } else {
                v.join(" ")
            }
        };
        let d = &self.domain;
        out.push_str(&format!("domain: {}\n", d.name));
        out.push_str(&format!(
            "  requirements declared: {}\n",
            list(&self.requirements.declared)
        ));
        out.push_str(&format!(
            "  requirements used: {}\n",
            list(&self.requirements.used)
        ));
        if !self.requirements.missing.is_empty() {
            out.push_str(&format!(
                "  requirements missing: {}\n",
                list(&self.requirements.missing)
            ));
        }
        out.push_str(&format!("  types: {}\n", d.types));
        out.push_str(&format!("  constants: {}\n", d.constants));
        out.push_str(&format!("  predicates: {}\n", d.predicates));
        out.push_str(&format!("  functions: {}\n", d.functions));
        out.push_str(&format!(
            "  actions: {} ({} instantaneous, {} durative)\n",
            d.instant_actions + d.durative_actions,
            d.instant_actions,
            d.durative_actions
        ));
        out.push_str(&format!("  derived predicates: {}\n", d.derived_predicates));
        if d.processes + d.events > 0 {
            out.push_str(&format!(
                "  PDDL+ processes: {}, events: {}\n",
                d.processes, d.events
            ));
        }
        if let Some(p) = &self.problem {
            out.push_str(&format!("problem: {}\n", p.name));
            out.push_str(&format!("  objects: {}\n", p.objects));
            out.push_str(&format!("  init facts: {}\n", p.init_facts));
            out.push_str(&format!("  numeric inits: {}\n", p.numeric_inits));
            out.push_str(&format!(
                "  timed initial literals: {}\n",
                p.timed_initial_literals
            ));
            out.push_str(&format!(
                "  timed initial fluents: {}\n",
                p.timed_initial_fluents
            ));
            out.push_str(&format!("  goals: {}\n", p.goals));
            out.push_str(&format!(
                "  metric: {}\n",
                p.metric.as_deref().unwrap_or("(none)")
            ));
        }
        for p in &self.plans {
            out.push_str(&format!(
                "plan: {} #{}: {} steps\n",
                p.file, p.index, p.steps
            ));
        }
        out
    }
}
