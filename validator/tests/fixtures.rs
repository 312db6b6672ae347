//! Data-driven fixtures: every `domains/validator-tests/fixtures/*.plan`
//! names its domain and problem in its first comment lines; the snapshot
//! holds the rendered report (verdict, explanation, advice). A plan whose
//! description starts with `valid` must be valid, every other must not be.

use pddl::SourceMap;
use std::path::{Path, PathBuf};
use validator::{validate_plan, Options};

fn root() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../domains/validator-tests"
    ))
}

fn header(text: &str, key: &str) -> Option<String> {
    text.lines().take(5).find_map(|l| {
        l.trim()
            .strip_prefix(';')?
            .trim()
            .strip_prefix(key)
            .map(|s| s.trim().to_string())
    })
}

/// Validates one fixture and renders its report as the snapshot text.
fn render_fixture(root: &Path, plan_path: &Path) -> (String, bool) {
    let plan_text = std::fs::read_to_string(plan_path).expect("read plan");
    let dom = header(&plan_text, "domain:").expect("fixture names its domain");
    let prob = header(&plan_text, "problem:").expect("fixture names its problem");
    let description = plan_text
        .lines()
        .nth(2)
        .unwrap_or_default()
        .trim_start_matches(';')
        .trim()
        .to_string();
    let mut sources = SourceMap::new();
    let dt = std::fs::read_to_string(root.join(&dom)).expect("read domain");
    let pt = std::fs::read_to_string(root.join(&prob)).expect("read problem");
    let did = sources.add(dom.clone(), dt.clone());
    let pid = sources.add(prob.clone(), pt.clone());
    let name = format!(
        "fixtures/{}",
        plan_path
            .file_name()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
    );
    let lid = sources.add(name.clone(), plan_text.clone());
    let domain = pddl::parse::parse_domain(&dt, did).unwrap_or_else(|d| panic!("{dom}: {d}"));
    let problem = pddl::parse::parse_problem(&pt, pid).unwrap_or_else(|d| panic!("{prob}: {d}"));
    let plans = pddl::parse::parse_plans(&plan_text, lid).unwrap_or_else(|d| panic!("{name}: {d}"));
    let plan = plans.first().expect("one plan");
    let report = validate_plan(&domain, &problem, plan, &Options::default())
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let mut out = format!("{description}\n\n");
    out.push_str(&validator::text::render(&report, &name, Some(&sources)));
    (out, report.is_valid())
}

#[test]
fn validator_fixtures() {
    let root = root();
    let mut files: Vec<PathBuf> = std::fs::read_dir(root.join("fixtures"))
        .expect("fixtures folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "plan"))
        .collect();
    files.sort();
    let mut invalid = 0;
    let mut wrong = Vec::new();
    for f in &files {
        let (text, valid) = render_fixture(&root, f);
        invalid += usize::from(!valid);
        if valid != text.starts_with("valid") {
            wrong.push(text.clone());
        }
        let stem = f
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("fixture")
            .to_string();
        insta::assert_snapshot!(stem, text);
    }
    assert!(
        wrong.is_empty(),
        "fixtures with the wrong verdict:\n{}",
        wrong.join("\n----\n")
    );
    assert!(invalid >= 30, "only {invalid} invalid fixtures");
}
