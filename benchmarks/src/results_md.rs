//! Regenerating `benchmarks/RESULTS.md`: the generated blocks sit between markers
//! `<!-- generated:NAME:begin -->` and `<!-- generated:NAME:end -->` and are replaced;
//! everything outside them (sections other people write by hand) is kept. A block
//! not yet in the file goes before its first `## ` heading.

use crate::campaign::CampaignFile;
use crate::output::{read_campaign_file, write_atomic, write_outputs, ReportInputs, Summary};
use crate::record::read_jsonl;
use crate::BenchError;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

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

/// The criterion block: the figures of the last `benchmarks/criterion.sh` run, by part,
/// with the run's date, machine, versions and load, and the parts not measured yet.
pub fn criterion_block(
    figures: &[crate::criterion_figures::Figure],
    stamp: Option<&crate::criterion_figures::RunStamp>,
    command: &str,
    machine: &str,
) -> String {
    let mut out = String::from("## Criterion benches\n\n");
    let _ = write!(
        out,
        "Every `[[bench]]` target of the workspace (`cargo bench --workspace --bench '*'`: discovered, \
         not listed), wall clock (the `parse-cpu` group: the thread's CPU time), on {machine}"
    );
    match stamp {
        Some(s) => {
            let _ = write!(
                out,
                ", run {} ({}, {}; criterion `{}`; load average {} at the start, {})",
                s.date,
                if s.commit.is_empty() {
                    "commit unknown".to_string()
                } else {
                    format!("commit {}", s.commit)
                },
                s.rustc,
                s.criterion_args,
                s.load_start,
                if s.load_end.is_empty() {
                    "the run did not finish".to_string()
                } else {
                    format!("{} at the end", s.load_end)
                }
            );
        }
        None => out.push_str(" (no record of the run: every figure criterion holds)"),
    }
    let _ = writeln!(
        out,
        ". Regenerate: `{command}`. Benches that set their own measurement time or sample size in \
         code keep them. Throughput: bytes of PDDL for parse, steps for validation, chain length for \
         the STN, one state for heuristic and expansion.\n"
    );
    if figures.is_empty() {
        out.push_str("No criterion output was found.\n");
    } else {
        out.push_str(&crate::criterion_figures::markdown(figures));
    }
    let missing = crate::criterion_figures::missing_parts(figures);
    if !missing.is_empty() {
        out.push_str("\nNot measured by this run: ");
        let names: Vec<String> = missing
            .iter()
            .map(|p| format!("{} ({})", p.name, p.home))
            .collect();
        out.push_str(&names.join("; "));
        out.push_str(
            ". A bench is filed by its id (`benchmarks/src/criterion_figures.rs`, `PARTS`): a criterion \
             group named `lp` fills the LP solve row as soon as it exists.\n",
        );
    }
    out
}

/// `(absolute prefix, replacement)` pairs that make paths relative to the repository
/// `repo` or to `../shared` beside it (`../shared` first: it is not inside `repo`).
pub fn relative_prefixes(repo: &Path) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if let Ok(shared) = repo.join("../shared").canonicalize() {
        out.push((format!("{}/", shared.display()), "../shared/".to_string()));
    }
    if let Ok(root) = repo.canonicalize() {
        out.push((format!("{}/", root.display()), String::new()));
    }
    out
}

/// `text` with every prefix of `prefixes` replaced.
pub fn relativise(text: &str, prefixes: &[(String, String)]) -> String {
    let mut out = text.to_string();
    for (absolute, relative) in prefixes {
        out = out.replace(absolute.as_str(), relative);
    }
    out
}

/// What `results-md` is asked to do.
#[derive(Clone, Debug, Default)]
pub struct Regenerate {
    /// A `tplan bench` output folder (an existing campaign: nothing is run).
    pub campaign: Option<PathBuf>,
    /// Criterion's output folder (`target/criterion`).
    pub criterion: Option<PathBuf>,
    /// The file whose generated blocks are rewritten (`benchmarks/RESULTS.md`).
    pub results: PathBuf,
    /// Where the campaign's `runs.csv` is copied (`benchmarks/results/campaign.csv`).
    pub runs_csv: Option<PathBuf>,
    pub inputs: ReportInputs,
    /// The command shown as the way to regenerate the campaign block.
    pub command: String,
    /// Versions and load, shown beside the campaign's date.
    pub note: String,
    /// The command shown as the way to regenerate the criterion block.
    pub criterion_command: String,
    /// Absolute path prefixes to rewrite (see [`relative_prefixes`]).
    pub relative: Vec<(String, String)>,
}

/// Rewrites the generated blocks of `r.results` (through a temporary file and a
/// rename) from an existing campaign folder and criterion's output; the campaign's
/// report is rewritten with `r.inputs`, its `runs.csv` copied to `r.runs_csv`, both
/// with the paths made relative.
pub fn regenerate(r: &Regenerate) -> Result<(), BenchError> {
    let mut text =
        std::fs::read_to_string(&r.results).map_err(|e| BenchError::io(&r.results, e))?;
    if let Some(dir) = &r.campaign {
        let file = read_campaign_file(dir)?;
        let records = read_jsonl(&dir.join("runs.jsonl"))?;
        if records.is_empty() {
            return Err(BenchError::Usage(format!(
                "`{}` holds no run",
                dir.join("runs.jsonl").display()
            )));
        }
        let summary = write_outputs(dir, &records, &file, &r.inputs)?;
        let block = campaign_block(&summary, &file, &r.command, &r.note);
        text = replace_block(&text, "campaign", &relativise(&block, &r.relative));
        if let Some(csv) = &r.runs_csv {
            let runs = dir.join("runs.csv");
            let rows = std::fs::read_to_string(&runs).map_err(|e| BenchError::io(&runs, e))?;
            write_atomic(csv, relativise(&rows, &r.relative).as_bytes())?;
        }
    }
    if let Some(dir) = &r.criterion {
        let (figures, stamp) = crate::criterion_figures::read_last_run(dir);
        let block = criterion_block(
            &figures,
            stamp.as_ref(),
            &r.criterion_command,
            &crate::campaign::machine_description(),
        );
        text = replace_block(&text, "criterion", &relativise(&block, &r.relative));
    }
    write_atomic(&r.results, text.as_bytes())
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
