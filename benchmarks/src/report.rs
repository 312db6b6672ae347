//! Campaign results: the per-problem CSV and the per-group summary table.

use crate::list::ListRow;
use crate::run::{RunOutcome, RunStatus};
use crate::validate::Validation;
use std::fmt::Write as _;

/// One problem's result.
#[derive(Clone, Debug)]
pub struct ResultRow {
    pub row: ListRow,
    pub run: RunOutcome,
    pub validation: Option<Validation>,
}

impl ResultRow {
    /// Solved with a plan the validator accepts.
    pub fn solved_valid(&self) -> bool {
        self.run.status == RunStatus::Solved && self.validation.as_ref().is_some_and(|v| v.valid)
    }

    /// Our best plan against OPTIC's best, by the validator's value and
    /// VAL's (both solved, both values known); with the problem's metric
    /// direction, or fewer steps being better without `:metric`.
    pub fn versus_optic(&self) -> Option<Versus> {
        if !self.solved_valid() || self.row.optic_status != "solved" {
            return None;
        }
        let v = self.validation.as_ref()?;
        let ours = v.value?;
        let theirs = self.row.optic_best?;
        let tol = 1e-3 * theirs.abs().max(1.0);
        let gain = if v.maximize == Some(true) {
            ours - theirs
        } else {
            theirs - ours
        };
        Some(if gain > tol {
            Versus::Better
        } else if gain < -tol {
            Versus::Worse
        } else {
            Versus::Equal
        })
    }

    /// The problem has a `:metric` (as the validator read it).
    pub fn has_metric(&self) -> bool {
        self.validation
            .as_ref()
            .is_some_and(|v| v.maximize.is_some())
    }
}

/// How our best plan compares with OPTIC's (tolerance 0.1 %, VAL prints
/// values rounded).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Versus {
    Better,
    Equal,
    Worse,
}

impl Versus {
    pub fn as_str(self) -> &'static str {
        match self {
            Versus::Better => "better",
            Versus::Equal => "equal",
            Versus::Worse => "worse",
        }
    }
}

/// Coverage of one group.
#[derive(Clone, Debug, PartialEq)]
pub struct GroupSummary {
    pub group: String,
    pub problems: usize,
    pub optic_solved: usize,
    pub solved_valid: usize,
    pub invalid: usize,
    pub median_first_s: Option<f64>,
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The per-problem CSV.
pub fn write_csv(rows: &[ResultRow]) -> String {
    let mut out = String::from("folder,problem,status,exit,wall_s,valid,value,plans,first_plan_s,best_plan_s,optic_status,optic_first_s,optic_best,vs_optic,note\n");
    let opt = |x: Option<f64>| x.map(|x| format!("{x}")).unwrap_or_default();
    for r in rows {
        let v = r.validation.as_ref();
        let _ = writeln!(
            out,
            "{},{},{},{},{:.3},{},{},{},{},{},{},{},{},{},{}",
            csv_field(&r.row.folder),
            csv_field(&r.row.problem),
            r.run.status.as_str(),
            r.run.exit_code.map(|c| c.to_string()).unwrap_or_default(),
            r.run.wall_s,
            v.map(|v| v.valid.to_string()).unwrap_or_default(),
            v.and_then(|v| v.value)
                .map(|x| format!("{x}"))
                .unwrap_or_default(),
            r.run.times.plans,
            opt(r.run.times.first_s),
            opt(r.run.times.best_s),
            csv_field(&r.row.optic_status),
            r.row
                .optic_first_s
                .map(|x| format!("{x}"))
                .unwrap_or_default(),
            r.row.optic_best.map(|x| format!("{x}")).unwrap_or_default(),
            r.versus_optic().map(Versus::as_str).unwrap_or_default(),
            csv_field(v.and_then(|v| v.reason.as_deref()).unwrap_or(&r.run.note)),
        );
    }
    out
}

fn median(mut xs: Vec<f64>) -> Option<f64> {
    if xs.is_empty() {
        return None;
    }
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    Some(if n % 2 == 1 {
        xs[n / 2]
    } else {
        (xs[n / 2 - 1] + xs[n / 2]) / 2.0
    })
}

/// Per-group summaries in first-appearance order.
pub fn summarise(rows: &[ResultRow]) -> Vec<GroupSummary> {
    let mut groups: Vec<String> = Vec::new();
    for r in rows {
        if !groups.iter().any(|g| g == r.row.group()) {
            groups.push(r.row.group().to_string());
        }
    }
    groups
        .into_iter()
        .map(|g| {
            let in_group: Vec<&ResultRow> = rows.iter().filter(|r| r.row.group() == g).collect();
            GroupSummary {
                problems: in_group.len(),
                optic_solved: in_group
                    .iter()
                    .filter(|r| r.row.optic_status == "solved")
                    .count(),
                solved_valid: in_group.iter().filter(|r| r.solved_valid()).count(),
                invalid: in_group
                    .iter()
                    .filter(|r| r.run.status == RunStatus::Solved && !r.solved_valid())
                    .count(),
                median_first_s: median(
                    in_group
                        .iter()
                        .filter(|r| r.solved_valid())
                        .map(|r| r.run.first_plan_s())
                        .collect(),
                ),
                group: g,
            }
        })
        .collect()
}

/// The Markdown table: group, problems, OPTIC solved, tplan solved (valid),
/// invalid plans, median time to the first plan (search seconds from its `; time` header).
pub fn summary_markdown(rows: &[ResultRow]) -> String {
    let sums = summarise(rows);
    let mut out = String::from("| group | problems | OPTIC solved | tplan solved (valid) | tplan invalid plans | tplan median first-plan s |\n|---|---:|---:|---:|---:|---:|\n");
    let mut total = (0, 0, 0, 0);
    for s in &sums {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} |",
            s.group,
            s.problems,
            s.optic_solved,
            s.solved_valid,
            s.invalid,
            s.median_first_s
                .map(|m| format!("{m:.2}"))
                .unwrap_or_else(|| "-".into())
        );
        total.0 += s.problems;
        total.1 += s.optic_solved;
        total.2 += s.solved_valid;
        total.3 += s.invalid;
    }
    let all = median(
        rows.iter()
            .filter(|r| r.solved_valid())
            .map(|r| r.run.first_plan_s())
            .collect(),
    );
    let _ = writeln!(
        out,
        "| total | {} | {} | {} | {} | {} |",
        total.0,
        total.1,
        total.2,
        total.3,
        all.map(|m| format!("{m:.2}")).unwrap_or_else(|| "-".into())
    );
    out
}

/// Plan quality against OPTIC, per group: on problems both solved, how
/// often our best plan is better, equal or worse than OPTIC's best; problems
/// with a `:metric` and without (where both values are plan lengths, which
/// neither planner optimises: tplan improves makespan there) apart.
pub fn quality_markdown(rows: &[ResultRow]) -> String {
    let mut groups: Vec<&str> = Vec::new();
    for r in rows {
        if !groups.contains(&r.row.group()) {
            groups.push(r.row.group());
        }
    }
    let mut out = String::from("| group | both solved, :metric | better | equal | worse | both solved, no :metric (steps) | better | equal | worse | median plans per solved problem |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let count = |rs: &[&ResultRow], metric: bool| -> [usize; 4] {
        let mut c = [0usize; 4];
        for r in rs.iter().filter(|r| r.has_metric() == metric) {
            if let Some(v) = r.versus_optic() {
                c[0] += 1;
                c[match v {
                    Versus::Better => 1,
                    Versus::Equal => 2,
                    Versus::Worse => 3,
                }] += 1;
            }
        }
        c
    };
    let line = |name: &str, rs: &[&ResultRow]| -> String {
        let m = count(rs, true);
        let n = count(rs, false);
        let plans = median(
            rs.iter()
                .filter(|r| r.solved_valid())
                .map(|r| r.run.times.plans as f64)
                .collect(),
        );
        format!(
            "| {name} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            m[0],
            m[1],
            m[2],
            m[3],
            n[0],
            n[1],
            n[2],
            n[3],
            plans.map(|p| format!("{p}")).unwrap_or_else(|| "-".into())
        )
    };
    for g in &groups {
        let rs: Vec<&ResultRow> = rows.iter().filter(|r| r.row.group() == *g).collect();
        out.push_str(&line(g, &rs));
    }
    let all: Vec<&ResultRow> = rows.iter().collect();
    out.push_str(&line("total", &all));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(group: &str, optic: &str, status: RunStatus, valid: Option<bool>, t: f64) -> ResultRow {
        ResultRow {
            row: ListRow {
                folder: format!("{group}/d"),
                problem: "p.pddl".into(),
                optic_status: optic.into(),
                optic_first_s: None,
                optic_best: None,
            },
            run: RunOutcome {
                status,
                exit_code: Some(0),
                wall_s: t,
                plan: None,
                note: "a, \"b\"".into(),
                times: Default::default(),
            },
            validation: valid.map(|v| Validation {
                valid: v,
                value: None,
                reason: None,
                maximize: None,
            }),
        }
    }

    #[test]
    fn summary_counts_only_valid_plans() {
        let rows = vec![
            row("g", "solved", RunStatus::Solved, Some(true), 1.0),
            row("g", "solved", RunStatus::Solved, Some(false), 2.0),
            row("g", "timeout-no-plan", RunStatus::NoPlan, None, 10.0),
            row("h", "solved", RunStatus::Solved, Some(true), 3.0),
        ];
        let s = summarise(&rows);
        assert_eq!(s[0].problems, 3);
        assert_eq!(s[0].optic_solved, 2);
        assert_eq!(s[0].solved_valid, 1);
        assert_eq!(s[0].invalid, 1);
        assert_eq!(s[0].median_first_s, Some(1.0));
        let md = summary_markdown(&rows);
        assert!(md.contains("| total | 4 | 3 | 2 | 1 | 2.00 |"), "{md}");
        assert!(write_csv(&rows).contains("\"a, \"\"b\"\"\""));
    }

    #[test]
    fn quality_follows_the_metric_direction() {
        let mut r = row("g", "solved", RunStatus::Solved, Some(true), 1.0);
        r.row.optic_best = Some(10.0);
        let with = |r: &ResultRow, value: f64, maximize: Option<bool>| {
            let mut r = r.clone();
            r.validation = Some(Validation {
                valid: true,
                value: Some(value),
                reason: None,
                maximize,
            });
            r.versus_optic()
        };
        assert_eq!(with(&r, 8.0, Some(false)), Some(Versus::Better));
        assert_eq!(with(&r, 8.0, Some(true)), Some(Versus::Worse));
        assert_eq!(with(&r, 10.004, Some(true)), Some(Versus::Equal));
        assert_eq!(with(&r, 12.0, None), Some(Versus::Worse));
        let mut better = r.clone();
        better.validation = Some(Validation {
            valid: true,
            value: Some(8.0),
            reason: None,
            maximize: Some(false),
        });
        better.run.times.plans = 3;
        let md = quality_markdown(&[better]);
        assert!(
            md.contains("| total | 1 | 1 | 0 | 0 | 0 | 0 | 0 | 0 | 3 |"),
            "{md}"
        );
        r.row.optic_status = "timeout-no-plan".into();
        assert_eq!(with(&r, 8.0, Some(false)), None);
    }
}
