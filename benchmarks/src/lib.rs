//! Campaign runner: plan a list of benchmark problems with the release
//! `tplan` binary under limits, validate every plan with the `validator`
//! library (independent of the planner), and tabulate coverage per group
//! next to OPTIC's column from the oracle baseline.

pub mod list;
pub mod report;
pub mod run;
pub mod validate;

pub use list::{read_list, ListRow};
pub use report::{quality_markdown, summary_markdown, write_csv, GroupSummary, Versus};
pub use run::{run_tplan, PlanTimes, RunOutcome, RunStatus};
pub use validate::{validate_plan_file, Validation};

use std::path::PathBuf;

/// The benchmark corpus: `$TPLAN_CORPUS`, else `../shared/benchmarks` beside the repository.
pub fn corpus_dir() -> PathBuf {
    pddl::corpus::benchmarks_dir()
}
