//! The problem list: rows of an oracle baseline CSV
//! (`folder,problem,plans,first_plan_s,best_val_value,best_plan_time_s,status`).

use anyhow::{bail, Context};
use std::path::{Path, PathBuf};

/// One problem to run, with OPTIC's result for it.
#[derive(Clone, Debug, PartialEq)]
pub struct ListRow {
    /// `group/domain-folder`.
    pub folder: String,
    /// Problem file name inside the folder.
    pub problem: String,
    /// OPTIC's status (`solved`, `timeout-no-plan`, ...).
    pub optic_status: String,
    /// OPTIC's time to first plan (s), when it solved the problem.
    pub optic_first_s: Option<f64>,
    /// VAL's value of OPTIC's best valid plan.
    pub optic_best: Option<f64>,
}

impl ListRow {
    /// The group (first path component of the folder).
    pub fn group(&self) -> &str {
        self.folder.split('/').next().unwrap_or(&self.folder)
    }
}

/// Reads the list (header line first).
pub fn read_list(path: &Path) -> anyhow::Result<Vec<ListRow>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read `{}`", path.display()))?;
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let cols: Vec<&str> = line.split(',').collect();
        if cols.len() < 7 {
            bail!(
                "{}:{}: expected 7 columns, found {}",
                path.display(),
                i + 1,
                cols.len()
            );
        }
        rows.push(ListRow {
            folder: cols[0].to_string(),
            problem: cols[1].to_string(),
            optic_first_s: cols[3].parse().ok(),
            optic_best: cols[4].parse().ok(),
            optic_status: cols[6].trim().to_string(),
        });
    }
    Ok(rows)
}

/// The domain file of `problem` in `folder`, from the folder's `pairs.tsv`.
pub fn domain_of(folder: &Path, problem: &str) -> anyhow::Result<PathBuf> {
    let pairs = folder.join("pairs.tsv");
    let text = std::fs::read_to_string(&pairs)
        .with_context(|| format!("cannot read `{}`", pairs.display()))?;
    for line in text.lines().skip(1) {
        let mut it = line.split('\t');
        if let (Some(p), Some(d)) = (it.next(), it.next()) {
            if p.trim() == problem {
                return Ok(folder.join(d.trim()));
            }
        }
    }
    bail!("`{problem}` is not listed in `{}`", pairs.display())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_rows_and_groups() {
        let dir = std::env::temp_dir().join(format!("tplan-bench-list-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("l.csv");
        std::fs::write(
            &f,
            "folder,problem,plans,first_plan_s,best_val_value,best_plan_time_s,status\n\
             g1/d,p01.pddl,1,0.5,10,0.5,solved\ng2/e,p04.pddl,0,,,,timeout-no-plan\n",
        )
        .unwrap();
        let rows = read_list(&f).unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].group(), "g1");
        assert_eq!(rows[0].optic_first_s, Some(0.5));
        assert_eq!(rows[1].optic_first_s, None);
        assert_eq!(rows[1].optic_status, "timeout-no-plan");
        std::fs::write(
            dir.join("pairs.tsv"),
            "#problem\tdomain\np01.pddl\tdomain.pddl\n",
        )
        .unwrap();
        assert_eq!(
            domain_of(&dir, "p01.pddl").unwrap(),
            dir.join("domain.pddl")
        );
        assert!(domain_of(&dir, "p02.pddl").is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
