//! Regenerating `benchmarks/RESULTS.md`: the generated blocks sit between markers
//! `<!-- generated:NAME:begin -->` and `<!-- generated:NAME:end -->` and are replaced;
//! everything outside them (sections other people write by hand) is kept. A block
//! not yet in the file goes before its first `## ` heading.

use crate::campaign::CampaignFile;
use crate::output::Summary;
use std::fmt::Write as _;

fn markers(name: &str) -> (String, String) {
    (
        format!(
            "<!-- generated:{name}:begin (tplan bench; edit the generator, not this block) -->"
        ),
        format!("<!-- generated:{name}:end -->"),
    )
}

/// `text` with block `name` replaced by `body` (or inserted).
pub fn replace_block(text: &str, name: &str, body: &str) -> String {
    let (begin, end) = markers(name);
    let begin_prefix = format!("<!-- generated:{name}:begin");
    let block = format!("{begin}\n{}\n{end}", body.trim_end());
    if let Some(start) = text.find(&begin_prefix) {
        if let Some(stop) = text[start..].find(&end) {
            let stop = start + stop + end.len();
            return format!("{}{}{}", &text[..start], block, &text[stop..]);
        }
    }
    match text.find("\n## ") {
        Some(i) => format!("{}{block}\n\n{}", &text[..i + 1], &text[i + 1..]),
        None => format!("{}\n\n{block}\n", text.trim_end()),
    }
}

/// The campaign block: provenance, totals, groups, invalid plans.
pub fn campaign_block(summary: &Summary, file: &CampaignFile, command: &str, note: &str) -> String {
    let mut out = String::from("## Planner campaign on the oracle sample\n\n");
    let p = &file.provenance;
    let _ = writeln!(
        out,
        "Generated {} on {} ({}; {}). {} s wall and {} per run on the whole process tree, \
         every plan validated by the built-in validator{}. Regenerate: `{command}`.\n",
        p.date,
        p.machine,
        p.tplan_version,
        note,
        file.time_limit_s,
        file.memory_limit_mb
            .map(|m| format!("{m} MB"))
            .unwrap_or_else(|| "no memory limit".into()),
        if summary
            .rows
            .iter()
            .any(|r| r.plans.iter().any(|pl| pl.external.is_some()))
        {
            " and by VAL (`-t 0.001`)"
        } else {
            ""
        },
    );
    out.push_str(
        "Rows marked (recorded) are the oracle's recorded runs (`../shared/oracle/*-baseline.csv`, same 10 s \
         limit, another day and load), not run here. Quality: IPC score against the best known value \
         (all planners here and `../shared/oracle/best-known.csv`).\n\n",
    );
    out.push_str(&crate::report::totals_table(summary));
    out.push_str(&invalid_summary(summary));
    out.push_str("\nPer group:\n\n");
    out.push_str(&crate::report::group_table(summary));
    out.push_str(
        "\nPer-run rows: [results/campaign.csv](results/campaign.csv). Per-domain scores, figures and every \
         plan: the campaign's output folder (`report.md`, `*.svg`, `runs.jsonl`).\n",
    );
    out
}

/// Invalid plans per planner (which validator rejected them) and per domain and reason.
pub fn invalid_summary(summary: &Summary) -> String {
    let mut out = String::new();
    if summary.invalid.is_empty() {
        out.push_str("\nNo invalid plan.\n");
        return out;
    }
    out.push_str(
        "\nInvalid plans of the live runs (recorded baselines: their own count above):\n\n\
         | planner | plans | invalid | rejected by VAL only | rejected by the built-in validator |\n|---|---:|---:|---:|---:|\n",
    );
    let mut groups: Vec<(String, String, String, usize)> = Vec::new();
    for p in &summary.board.planners {
        let plans: Vec<_> = summary
            .rows
            .iter()
            .filter(|r| &r.planner == p && !r.recorded)
            .flat_map(|r| r.plans.iter().map(move |pl| (r, pl)))
            .collect();
        if plans.is_empty() {
            continue;
        }
        let invalid = plans.iter().filter(|(_, pl)| pl.is_invalid()).count();
        let val_only = plans
            .iter()
            .filter(|(_, pl)| pl.builtin.valid == Some(true) && pl.is_invalid())
            .count();
        let builtin = plans
            .iter()
            .filter(|(_, pl)| pl.builtin.valid == Some(false))
            .count();
        let _ = writeln!(
            out,
            "| {p} | {} | {invalid} | {val_only} | {builtin} |",
            plans.len()
        );
        for (r, pl) in plans.iter().filter(|(_, pl)| pl.is_invalid()) {
            let reason = pl.reason();
            let reason: String = reason.chars().take(90).collect();
            match groups
                .iter_mut()
                .find(|g| g.0 == *p && g.1 == r.folder && g.2 == reason)
            {
                Some(g) => g.3 += 1,
                None => groups.push((p.clone(), r.folder.clone(), reason, 1)),
            }
        }
    }
    out.push_str("\nBy domain and reason:\n\n");
    for (planner, folder, reason, n) in &groups {
        let _ = writeln!(
            out,
            "- {planner} `{folder}`: {n} plan{} — {}",
            if *n == 1 { "" } else { "s" },
            reason.replace('|', "\\|")
        );
    }
    out
}

/// The criterion block.
pub fn criterion_block(
    figures: &[crate::criterion_figures::Figure],
    command: &str,
    date: &str,
    machine: &str,
) -> String {
    let mut out = String::from("## Criterion benches\n\n");
    let _ = writeln!(
        out,
        "Every crate's `benches/`, wall clock, collected {date} on {machine}. Regenerate: `{command}`.\n"
    );
    if figures.is_empty() {
        out.push_str("No criterion output was found.\n");
    } else {
        out.push_str(&crate::criterion_figures::markdown(figures));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_are_replaced_and_hand_sections_kept() {
        let text = "# Results\n\nintro\n\n## Parser\n\nhand-written\n";
        let once = replace_block(text, "campaign", "## Campaign\n\nv1\n");
        assert!(once.contains("intro\n\n<!-- generated:campaign:begin"));
        assert!(once.contains("## Parser\n\nhand-written"));
        let twice = replace_block(&once, "campaign", "## Campaign\n\nv2\n");
        assert!(twice.contains("v2") && !twice.contains("v1"));
        assert_eq!(twice.matches("generated:campaign:begin").count(), 1);
        assert!(twice.ends_with("## Parser\n\nhand-written\n"));
    }
}
