//! Finding the plans a planner produced.
//!
//! - Standard output (OPTIC, POPF, tplan): every maximal run of step lines
//!   (`TIME: (action args) [DURATION]`) is one plan; anything else (headers, progress
//!   noise) separates plans. A run equal to the previous one is not a new plan (OPTIC
//!   repeats its last plan after `;;;; Solution Found`). The time of a plan is the
//!   `; Time T` / `; time T s` header before it, else the wall time its last line was read.
//! - Plan files: the numbered files `PLAN_N.SOL`, `PLAN.N`, `PLAN_N` (LPG-td writes
//!   `PLAN_1.SOL`, `PLAN_2.SOL`, ...) in number order; without any, the file `PLAN`
//!   itself, read as standard output is. Time: a `; Time T` header, else the file's
//!   modification time.
//!
//! Step lines are normalised: LPG-td writes a stray `)` after the duration
//! (`[50.7300])`), which is removed.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// One plan a planner produced.
#[derive(Clone, Debug, PartialEq)]
pub struct FoundPlan {
    /// The plan's steps, one per line.
    pub text: String,
    /// Seconds since the planner's start.
    pub found_s: Option<f64>,
}

/// True for `TIME: (...)` lines, optionally followed by `[DURATION]`.
pub fn is_step_line(line: &str) -> bool {
    let line = line.trim();
    let Some((time, rest)) = line.split_once(':') else {
        return false;
    };
    time.trim().parse::<f64>().is_ok() && rest.trim_start().starts_with('(')
}

/// A step line with LPG-td's stray `)` after the duration removed.
pub fn normalise_step(line: &str) -> String {
    let line = line.trim();
    match line.strip_suffix(')') {
        Some(before) if before.trim_end().ends_with(']') => before.trim_end().to_string(),
        _ => line.to_string(),
    }
}

/// The time in a `; Time 0.04` (OPTIC, LPG) or `; time 0.010 s` (tplan) header.
fn header_time(line: &str) -> Option<f64> {
    let body = line.trim().strip_prefix(';')?.trim_start();
    let rest = body
        .strip_prefix("Time ")
        .or_else(|| body.strip_prefix("time "))?;
    rest.trim().trim_end_matches('s').trim().parse().ok()
}

/// The plans in timestamped output lines.
pub fn plans_from_lines(lines: &[(f64, String)]) -> Vec<FoundPlan> {
    let mut plans: Vec<FoundPlan> = Vec::new();
    let mut current: Vec<String> = Vec::new();
    let mut current_end = 0.0;
    let mut header: Option<f64> = None;
    let mut block_header: Option<f64> = None;
    let close = |current: &mut Vec<String>, found: Option<f64>, plans: &mut Vec<FoundPlan>| {
        if current.is_empty() {
            return;
        }
        let text = current.join("\n") + "\n";
        current.clear();
        if plans.last().map(|p| &p.text) != Some(&text) {
            plans.push(FoundPlan {
                text,
                found_s: found,
            });
        }
    };
    for (t, line) in lines {
        if is_step_line(line) {
            if current.is_empty() {
                block_header = header.take();
            }
            current.push(normalise_step(line));
            current_end = *t;
        } else {
            let found = block_header.or(Some(current_end));
            close(&mut current, found, &mut plans);
            if let Some(h) = header_time(line) {
                header = Some(h);
            }
        }
    }
    let found = block_header.or(Some(current_end));
    close(&mut current, found, &mut plans);
    plans
}

/// The plans in a text without timestamps (a plan file); `found_s` from headers only.
pub fn plans_from_text(text: &str) -> Vec<FoundPlan> {
    let lines: Vec<(f64, String)> = text.lines().map(|l| (f64::NAN, l.to_string())).collect();
    plans_from_lines(&lines)
        .into_iter()
        .map(|mut p| {
            p.found_s = p.found_s.filter(|t| t.is_finite());
            p
        })
        .collect()
}

/// The plan files a run left: numbered ones in order, else `plan` itself.
pub fn plan_files(plan: &Path) -> Vec<PathBuf> {
    let (Some(dir), Some(base)) = (plan.parent(), plan.file_name().and_then(|b| b.to_str())) else {
        return Vec::new();
    };
    let mut numbered: Vec<(u64, PathBuf)> = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let Some(rest) = name.strip_prefix(base) else {
            continue;
        };
        let rest = rest
            .strip_suffix(".SOL")
            .or_else(|| rest.strip_suffix(".sol"))
            .unwrap_or(rest);
        let Some(number) = rest
            .strip_prefix('_')
            .or_else(|| rest.strip_prefix('.'))
            .and_then(|n| n.parse::<u64>().ok())
        else {
            continue;
        };
        numbered.push((number, entry.path()));
    }
    numbered.sort();
    if numbered.is_empty() && plan.is_file() {
        return vec![plan.to_path_buf()];
    }
    numbered.into_iter().map(|(_, p)| p).collect()
}

/// The plans in the run's plan files; `start` dates the files without a time header.
pub fn plans_from_files(plan: &Path, start: SystemTime) -> Vec<FoundPlan> {
    let mut out: Vec<FoundPlan> = Vec::new();
    for file in plan_files(plan) {
        let Ok(bytes) = std::fs::read(&file) else {
            continue;
        };
        let modified = std::fs::metadata(&file)
            .and_then(|m| m.modified())
            .ok()
            .and_then(|m| m.duration_since(start).ok())
            .map(|d| d.as_secs_f64());
        for mut p in plans_from_text(&String::from_utf8_lossy(&bytes)) {
            p.found_s = p.found_s.or(modified);
            if out.last().map(|q| &q.text) != Some(&p.text) {
                out.push(p);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn timed(text: &str) -> Vec<(f64, String)> {
        text.lines()
            .enumerate()
            .map(|(i, l)| (i as f64, l.to_string()))
            .collect()
    }

    #[test]
    fn optic_output_with_noise_and_repeat() {
        let out = "Initial heuristic = 12\nb (11 | 0.001)b (10 | 2.0)\n\
                   ; Plan found with metric 21.004\n; States evaluated so far: 30\n; Time 0.04\n\
                   0.000: (drive t a b)  [10.000]\n10.001: (load t c)  [1.000]\n\n\
                   b (9 | 3.0)\n; Plan found with metric 12.003\n; Time 0.52\n\
                   0.000: (fly p a b)  [11.000]\n\n;;;; Solution Found\n; Time 0.60\n\
                   0.000: (fly p a b)  [11.000]\n";
        let plans = plans_from_lines(&timed(out));
        assert_eq!(plans.len(), 2);
        assert_eq!(
            plans[0].text,
            "0.000: (drive t a b)  [10.000]\n10.001: (load t c)  [1.000]\n"
        );
        assert_eq!(plans[0].found_s, Some(0.04));
        assert_eq!(plans[1].found_s, Some(0.52));
    }

    #[test]
    fn timestamps_without_headers_and_garbage() {
        let plans = plans_from_lines(&timed("noise\n1.5: (a x)\n2: (b)\nmore noise\n"));
        assert_eq!(plans.len(), 1);
        assert_eq!(plans[0].found_s, Some(2.0));
        assert!(plans_from_lines(&timed("12: not a step\n(a)\n:( \n")).is_empty());
    }

    #[test]
    fn lpg_numbered_files_and_stray_paren() {
        let tmp = tempfile::tempdir().unwrap();
        let plan = tmp.path().join("plan");
        let sol = "; Version LPG-td-1.4\n; Time 0.25\n\n\n0.0002:   (DRIVE T A B) [10.0000])\n10.0005:   (LOAD H C T A) [3.0000])\n";
        std::fs::write(tmp.path().join("plan_2.SOL"), sol.replace("0.25", "1.50")).unwrap();
        std::fs::write(tmp.path().join("plan_1.SOL"), sol).unwrap();
        std::fs::write(tmp.path().join("plan_10.SOL"), "; Time 3\n0: (X)\n").unwrap();
        std::fs::write(&plan, sol).unwrap();
        std::fs::write(tmp.path().join("plan_x.SOL"), "0: (Y)\n").unwrap();
        let files = plan_files(&plan);
        let names: Vec<_> = files
            .iter()
            .map(|f| f.file_name().unwrap().to_str().unwrap().to_string())
            .collect();
        assert_eq!(names, ["plan_1.SOL", "plan_2.SOL", "plan_10.SOL"]);
        let plans = plans_from_files(&plan, SystemTime::UNIX_EPOCH);
        // plan_2 repeats plan_1's steps: not a new plan.
        assert_eq!(plans.len(), 2);
        assert_eq!(
            plans[0].text,
            "0.0002:   (DRIVE T A B) [10.0000]\n10.0005:   (LOAD H C T A) [3.0000]\n"
        );
        assert_eq!(plans[0].found_s, Some(0.25));
        assert_eq!(plans[1].found_s, Some(3.0));
        std::fs::remove_file(tmp.path().join("plan_1.SOL")).unwrap();
        std::fs::remove_file(tmp.path().join("plan_2.SOL")).unwrap();
        std::fs::remove_file(tmp.path().join("plan_10.SOL")).unwrap();
        assert_eq!(plan_files(&plan), vec![plan.clone()]);
    }
}
