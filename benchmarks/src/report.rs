//! `report.md`: invalid plans first (loudly), then the scores per planner, per domain,
//! the statuses, and the figures.

use crate::campaign::CampaignFile;
use crate::output::{ReportInputs, Summary};
use crate::record::Status;
use crate::score::Totals;
use std::fmt::Write as _;

fn f2(x: f64) -> String {
    format!("{x:.2}")
}

/// The totals table: one row per planner.
pub fn totals_table(summary: &Summary) -> String {
    let mut out = String::from(
        "| planner | instances | coverage | quality | agile | plans | invalid plans | timeout | memout | crash | unsupported | other |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for p in &summary.board.planners {
        let Some(t) = summary.board.total.get(p) else {
            continue;
        };
        let count = |s: Status| t.statuses.get(&s).copied().unwrap_or(0);
        let listed = [
            Status::Solved,
            Status::Timeout,
            Status::Memout,
            Status::Crash,
            Status::Unsupported,
        ];
        let other: usize = t
            .statuses
            .iter()
            .filter(|(s, _)| !listed.contains(s))
            .map(|(_, n)| n)
            .sum();
        let recorded = summary.rows.iter().any(|r| &r.planner == p && r.recorded);
        let _ = writeln!(
            out,
            "| {}{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            p,
            if recorded { " (recorded)" } else { "" },
            t.instances,
            t.coverage,
            f2(t.quality),
            f2(t.agile),
            t.plans,
            if t.invalid_plans > 0 {
                format!("**{}**", t.invalid_plans)
            } else {
                "0".into()
            },
            count(Status::Timeout),
            count(Status::Memout),
            count(Status::Crash),
            count(Status::Unsupported),
            other
        );
    }
    out
}

/// Coverage / quality / agile per domain, one column group per planner.
pub fn domain_table(summary: &Summary) -> String {
    let board = &summary.board;
    let mut out = String::from("| domain | instances |");
    let mut rule = String::from("|---|---:|");
    for p in &board.planners {
        let _ = write!(out, " {p} coverage | {p} quality | {p} agile |");
        rule.push_str("---:|---:|---:|");
    }
    out.push('\n');
    out.push_str(&rule);
    out.push('\n');
    let empty = Totals::default();
    for d in &board.domains {
        let instances = board
            .planners
            .iter()
            .filter_map(|p| board.per_domain.get(&(p.clone(), d.clone())))
            .map(|t| t.instances)
            .max()
            .unwrap_or(0);
        let _ = write!(out, "| {d} | {instances} |");
        for p in &board.planners {
            let t = board
                .per_domain
                .get(&(p.clone(), d.clone()))
                .unwrap_or(&empty);
            let voided = if t.invalid_plans > 0 { " ⚠" } else { "" };
            let _ = write!(
                out,
                " {}{voided} | {} | {} |",
                t.coverage,
                f2(t.quality),
                f2(t.agile)
            );
        }
        out.push('\n');
    }
    let _ = write!(out, "| **total** | |");
    for p in &board.planners {
        let t = board.total.get(p).unwrap_or(&empty);
        let _ = write!(
            out,
            " **{}** | **{}** | **{}** |",
            t.coverage,
            f2(t.quality),
            f2(t.agile)
        );
    }
    out.push('\n');
    out
}

/// Coverage per group (the first component of the domain folder).
pub fn group_table(summary: &Summary) -> String {
    let board = &summary.board;
    let mut groups: Vec<String> = Vec::new();
    for d in &board.domains {
        let g = d.split('/').next().unwrap_or(d).to_string();
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    let mut out = String::from("| group | instances |");
    let mut rule = String::from("|---|---:|");
    for p in &board.planners {
        let _ = write!(out, " {p} coverage | {p} quality | {p} invalid |");
        rule.push_str("---:|---:|---:|");
    }
    out.push('\n');
    out.push_str(&rule);
    out.push('\n');
    for g in &groups {
        let in_group = |d: &String| d.split('/').next() == Some(g.as_str());
        let mut instances = 0;
        let mut cells = String::new();
        for p in &board.planners {
            let mut t = Totals::default();
            for d in board.domains.iter().filter(|d| in_group(d)) {
                if let Some(x) = board.per_domain.get(&(p.clone(), d.clone())) {
                    t.instances += x.instances;
                    t.coverage += x.coverage;
                    t.quality += x.quality;
                    t.invalid_plans += x.invalid_plans;
                }
            }
            instances = instances.max(t.instances);
            let _ = write!(
                cells,
                " {} | {} | {} |",
                t.coverage,
                f2(t.quality),
                t.invalid_plans
            );
        }
        let _ = writeln!(out, "| {g} | {instances} |{cells}");
    }
    out
}

/// The whole report.
pub fn markdown(summary: &Summary, file: &CampaignFile, inputs: &ReportInputs) -> String {
    let mut out = String::from("# Campaign report\n\n");
    let p = &file.provenance;
    let _ = writeln!(
        out,
        "- date: {}\n- machine: {}\n- tplan: {}\n- command: `{}`\n- limits: {} s wall, {} per run (process tree)\n- planners: {}\n",
        p.date,
        p.machine,
        p.tplan_version,
        p.command,
        file.time_limit_s,
        file.memory_limit_mb
            .map(|m| format!("{m} MB"))
            .unwrap_or_else(|| "no memory limit".into()),
        summary.board.planners.join(", ")
    );
    if summary.invalid.is_empty() {
        out.push_str("**No invalid plan**: every plan of every run was validated.\n\n");
    } else {
        let _ = writeln!(
            out,
            "## ⚠ {} INVALID PLANS\n\nIn the IPC an invalid plan voids the planner's score on its domain \
             (marked ⚠ in the domain table; the scores below count only valid plans).\n\n\
             | planner | instance | plan | reason |\n|---|---|---:|---|",
            summary.invalid.len()
        );
        for i in &summary.invalid {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} |",
                i.planner,
                i.instance,
                i.plan,
                i.reason.replace('|', "\\|")
            );
        }
        out.push('\n');
    }
    out.push_str(
        "## Scores\n\nCoverage: instances with a valid plan. Quality: IPC score of the best valid plan \
         (best known / ours to minimise, ours / best known to maximise). Agile: 1 for a first plan within 1 s, \
         else 1 - log t / log limit.\n\n",
    );
    out.push_str(&totals_table(summary));
    let refs: Vec<String> = inputs
        .references
        .iter()
        .map(|r| format!("`{}`", r.display()))
        .collect();
    let _ = writeln!(
        out,
        "\nBest known values: the planners above{}; {} instances have one.\n",
        if refs.is_empty() {
            String::new()
        } else {
            format!(" and {}", refs.join(", "))
        },
        summary.best.values.len()
    );
    out.push_str("## Per group\n\n");
    out.push_str(&group_table(summary));
    out.push_str("\n## Per domain\n\n");
    out.push_str(&domain_table(summary));
    out.push_str("\n## Figures\n\n");
    for (name, what) in [
        ("cactus", "time to the first valid plan, instances sorted"),
        (
            "coverage-over-time",
            "instances with a valid plan by time t",
        ),
        (
            "quality-over-time",
            "summed quality of the best valid plan found by time t (anytime)",
        ),
    ] {
        let _ = writeln!(
            out,
            "- {what}: [{name}.svg]({name}.svg), [{name}.png]({name}.png)"
        );
    }
    for e in &summary.plot_errors {
        let _ = writeln!(out, "- a figure could not be drawn: {e}");
    }
    out.push_str("\nPer-run rows: `runs.csv`, `runs.jsonl` (every plan with its verdicts).\n");
    out
}
