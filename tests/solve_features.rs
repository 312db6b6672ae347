//! End-to-end: `tplan DOMAIN PROBLEM` on every feature domain in
//! domains/tests/, each emitted plan validated by the `validator` library.
//! Feature tests run with `--first` (one plan); the anytime tests at the end
//! check that successive plans strictly improve and all validate.

use std::path::{Path, PathBuf};
use std::process::Command;

fn tests_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/tests")
}

/// A fresh scratch folder per call (tests run in parallel on the same features).
fn scratch(name: &str) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let dir = std::env::temp_dir().join(format!(
        "tplan-solve-features-{}-{name}-{n}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
    plan: Option<String>,
}

fn plan(feature: &str, extra: &[&str]) -> Run {
    plan_in(&tests_dir().join(feature), feature, extra)
}

/// Runs the planner on `dir`'s domain and problem with `extra` flags (a
/// 60 s limit unless `extra` sets one), writing `--output` to a scratch file.
fn plan_in(dir: &Path, name: &str, extra: &[&str]) -> Run {
    let out = scratch(name).join("plan.txt");
    let _ = std::fs::remove_file(&out);
    let limit: &[&str] = if extra.contains(&"--time-limit") {
        &[]
    } else {
        &["--time-limit", "60"]
    };
    let o = Command::new(env!("CARGO_BIN_EXE_tplan"))
        .arg(dir.join("domain.pddl"))
        .arg(dir.join("problem.pddl"))
        .args(limit)
        .arg("--output")
        .arg(&out)
        .args(extra)
        .output()
        .expect("run tplan");
    Run {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        plan: std::fs::read_to_string(&out).ok(),
    }
}

/// Validates `plan_text` (one plan) with the validator library; returns its value.
fn validate(feature: &str, plan_text: &str) -> Option<f64> {
    let values = validate_all(&tests_dir().join(feature), feature, plan_text);
    assert_eq!(values.len(), 1, "{feature}: expected one plan\n{plan_text}");
    values[0]
}

/// Validates every plan of `plan_text` (a multi-plan file) with the
/// validator library; returns their values in order.
fn validate_all(dir: &Path, feature: &str, plan_text: &str) -> Vec<Option<f64>> {
    let file = scratch(feature).join("validate.plan");
    std::fs::write(&file, plan_text).unwrap();
    let loaded = pddl::load::load(
        &dir.join("domain.pddl"),
        Some(&dir.join("problem.pddl")),
        &[file],
    )
    .unwrap_or_else(|e| {
        panic!(
            "{feature}: plan does not load: {}",
            pddl::render::render(&e.diagnostics, &e.sources)
        )
    });
    let problem = loaded.problem.as_ref().unwrap();
    loaded.plans[0]
        .1
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let report = validator::validate_plan(
                &loaded.domain,
                problem,
                p,
                &validator::Options::default(),
            )
            .unwrap_or_else(|e| panic!("{feature}: validator error: {e}"));
            assert!(
                report.is_valid(),
                "{feature}: invalid plan {} {:?}\n{plan_text}",
                i + 1,
                report.failure
            );
            report.value()
        })
        .collect()
}

/// Plans with `--first`, checks exit 0, validates stdout's plan and the
/// --output file (identical).
fn solve(feature: &str) -> (String, Option<f64>) {
    let r = plan(feature, &["--first"]);
    assert_eq!(r.code, 0, "{feature}: exit {}\n{}", r.code, r.stderr);
    let file = r.plan.expect("plan file written");
    assert_eq!(
        file.trim_end(),
        r.stdout.trim_end(),
        "{feature}: --output and stdout differ"
    );
    let value = validate(feature, &r.stdout);
    (r.stdout, value)
}

fn steps(plan: &str) -> Vec<(f64, String, Option<f64>)> {
    plan.lines()
        .filter(|l| !l.starts_with(';') && !l.trim().is_empty())
        .map(|l| {
            let (t, rest) = l.split_once(": ").unwrap();
            let (name, dur) = match rest.split_once("  [") {
                Some((n, d)) => (
                    n.to_string(),
                    Some(d.trim_end_matches(']').parse().unwrap()),
                ),
                None => (rest.to_string(), None),
            };
            (t.parse().unwrap(), name, dur)
        })
        .collect()
}

fn metric_line(plan: &str) -> Option<f64> {
    plan.lines()
        .find_map(|l| l.strip_prefix("; metric = "))
        .map(|v| v.parse().unwrap())
}

#[test]
fn envelope_contains_the_flight() {
    let (plan, _) = solve("envelope");
    let s = steps(&plan);
    let op = s.iter().find(|x| x.1 == "(operate)").expect("operate");
    let (start, end) = (op.0, op.0 + op.2.unwrap());
    assert!(op.2.unwrap() <= 20.0 + 1e-9);
    for x in s.iter().filter(|x| x.1 != "(operate)") {
        assert!(
            x.0 > start && x.0 + x.2.unwrap_or(0.0) < end,
            "{x:?} outside operate\n{plan}"
        );
    }
    assert!(s.iter().any(|x| x.1 == "(land)"));
}

#[test]
fn til_deadline_is_met() {
    let (plan, _) = solve("til-deadline");
    for x in steps(&plan).iter().filter(|x| x.1.starts_with("(deliver")) {
        assert!(x.0 + x.2.unwrap() < 6.0, "{plan}");
    }
}

#[test]
fn til_window_holds_the_observation() {
    let (plan, _) = solve("til-window");
    let obs = steps(&plan)
        .into_iter()
        .find(|x| x.1 == "(observe)")
        .unwrap();
    assert!(obs.0 > 10.0 && obs.0 + obs.2.unwrap() < 16.0, "{plan}");
}

#[test]
fn tif_reward_needs_a_well_timed_end() {
    // Only an end inside (10, 20] earns 5; post-processing extends the first
    // plan with every search that still fits there: four, back to back.
    let (plan, value) = solve("tif-reward");
    assert_eq!(value, Some(20.0), "{plan}");
    assert_eq!(metric_line(&plan), Some(20.0));
    let searches = steps(&plan);
    assert_eq!(searches.len(), 4, "{plan}");
    for x in &searches {
        let end = x.0 + x.2.unwrap();
        assert!(end > 10.0 && end < 20.0, "{plan}");
    }
}

#[test]
fn battery_is_recharged() {
    let (plan, _) = solve("battery");
    assert!(
        steps(&plan).iter().any(|x| x.1.starts_with("(recharge")),
        "{plan}"
    );
}

#[test]
fn duration_inequalities_stretch_to_the_gate() {
    let (plan, _) = solve("duration-inequalities");
    let s = steps(&plan);
    let wait = s.iter().find(|x| x.1 == "(wait)").unwrap();
    assert!(wait.0 + wait.2.unwrap() > 30.0, "{plan}");
    assert!(s.iter().filter(|x| x.1 == "(drill)").count() >= 1);
}

#[test]
fn conditional_effects() {
    solve("conditional-effects");
}

#[test]
fn derived_predicates() {
    let (plan, _) = solve("derived-predicates");
    assert!(
        steps(&plan).iter().any(|x| x.1.starts_with("(power n0 n3")),
        "{plan}"
    );
}

#[test]
fn negative_preconditions() {
    let (plan, _) = solve("negative-preconditions");
    assert!(!plan.contains("office"), "{plan}");
}

#[test]
fn disjunctive_preconditions() {
    solve("disjunctive-preconditions");
}

#[test]
fn quantifiers() {
    let (plan, _) = solve("quantifiers");
    assert!(
        steps(&plan)
            .iter()
            .filter(|x| x.1.starts_with("(pack"))
            .count()
            >= 3
    );
}

/// Atoms read only inside quantified implications, disjunctions and
/// conditional-effect conditions still interfere (VAL's mutex rule): the
/// plan validates, so no deleter runs at the same time as a reader. Before
/// the interference check counted them, `(use nut)` started at 0 with
/// `(assemble box)` and `(inspect box)`.
#[test]
fn adl_conditions_interfere_through_every_atom_they_mention() {
    let (plan, _) = solve("adl-interference");
    let steps = steps(&plan);
    let use_nut = steps.iter().find(|x| x.1 == "(use nut)").expect("uses nut");
    assert!(use_nut.0 > 0.0, "{plan}");
}

/// `(:metric minimize (total-cost))` without `(= (total-cost) 0)`: VAL
/// increases a fluent without a value from 0, so the problem is planned and
/// the plan is worth its summed tolls (2, by the cheap road).
#[test]
fn metric_counter_without_initial_value_starts_at_zero() {
    let r = plan("metric-uninitialised", &["--time-limit", "20"]);
    assert_eq!(r.code, 0, "exit {}\n{}", r.code, r.stderr);
    let values = validate_all(
        &tests_dir().join("metric-uninitialised"),
        "metric-uninitialised",
        &r.stdout,
    );
    assert_eq!(values.last().copied().flatten(), Some(2.0), "{}", r.stdout);
}

#[test]
fn reward_goal_is_achieved_not_assumed() {
    let (plan, value) = solve("reward-goal");
    assert!(plan.contains("(collect)"), "{plan}");
    assert!(value.is_some_and(|v| v > 0.0));
}

#[test]
fn uav_mission_earns_rewards() {
    let (plan, value) = solve("uav-mission");
    assert!(value.is_some_and(|v| v > 1.0), "{plan}");
}

#[test]
fn unsolvable_problems_exit_10() {
    for feature in ["unsolvable", "unsolvable-deadline"] {
        let r = plan(feature, &[]);
        assert_eq!(r.code, 10, "{feature}: {}", r.stderr);
        assert!(r.stderr.contains("unsolvable"), "{}", r.stderr);
        assert!(r.stdout.is_empty() && r.plan.is_none());
    }
}

/// Linear continuous change is planned now (issue 13; the folder keeps
/// its old name): the plan validates.
#[test]
fn linear_continuous_effects_are_planned() {
    let (plan, _) = solve("continuous-unsupported");
    assert!(plan.contains("(fill)"), "{plan}");
}

#[test]
fn missing_file_is_an_input_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_tplan"))
        .args(["/nonexistent/domain.pddl", "/nonexistent/problem.pddl"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(3));
}

#[test]
fn json_output_and_determinism() {
    let a = plan("uav-mission", &["--json", "--first"]);
    assert_eq!(a.code, 0, "{}", a.stderr);
    let v: serde_json::Value = serde_json::from_str(&a.stdout).unwrap();
    assert_eq!(v["status"], "solved");
    assert_eq!(v["stop"], "first");
    assert!(v["plan"]["steps"].as_array().is_some_and(|s| !s.is_empty()));
    assert_eq!(v["plans"].as_array().map(Vec::len), Some(1));
    assert!(v["stats"]["expanded"].as_u64().is_some());
    let b = plan("uav-mission", &["--json", "--first"]);
    assert_eq!(
        strip_times(a.plan.as_deref()),
        strip_times(b.plan.as_deref()),
        "two runs differ"
    );
    validate("uav-mission", a.plan.as_deref().unwrap());
}

/// A plan file without its `; time` lines (the only run-dependent part).
fn strip_times(plan: Option<&str>) -> Option<String> {
    plan.map(|p| {
        p.lines()
            .filter(|l| !l.starts_with("; time "))
            .collect::<Vec<_>>()
            .join("\n")
    })
}

#[test]
fn verbose_reports_phases() {
    let r = plan("til-window", &["-v", "--first"]);
    assert_eq!(r.code, 0);
    assert!(
        r.stderr.contains("ground") && r.stderr.contains("search") && r.stderr.contains("expanded"),
        "{}",
        r.stderr
    );
    validate("til-window", &r.stdout);
}

#[test]
fn zero_duration_actions() {
    let (plan, _) = solve("zero-duration");
    let s = steps(&plan);
    assert!(
        s.iter().any(|x| x.1 == "(produce)" && x.2 == Some(0.0)),
        "{plan}"
    );
    assert!(s.iter().any(|x| x.1 == "(assemble)"), "{plan}");
}

/// The plans of a multi-plan output, each as its own text.
fn split_plans(text: &str) -> Vec<String> {
    let mut plans: Vec<String> = Vec::new();
    for line in text.lines() {
        if line.starts_with("; plan ") {
            plans.push(String::new());
        }
        if let Some(p) = plans.last_mut() {
            p.push_str(line);
            p.push('\n');
        }
    }
    plans
}

fn makespan_line(plan: &str) -> f64 {
    plan.lines()
        .find_map(|l| l.strip_prefix("; makespan = "))
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no makespan line\n{plan}"))
}

#[test]
fn anytime_finds_cheaper_plans_until_optimal() {
    let r = plan("anytime-cost", &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let values = validate_all(&tests_dir().join("anytime-cost"), "anytime-cost", &r.stdout);
    let plans = split_plans(&r.stdout);
    assert_eq!(values.len(), plans.len());
    // The direct hop first, then the two cheaper routes, each strictly cheaper.
    assert_eq!(
        values,
        vec![Some(10.0), Some(5.0), Some(2.0)],
        "{}",
        r.stdout
    );
    for (p, v) in plans.iter().zip(&values) {
        assert_eq!(
            metric_line(p),
            *v,
            "printed metric differs from the validator's\n{p}"
        );
    }
    assert!(r.stderr.contains("optimal"), "{}", r.stderr);
    // -o holds the best plan.
    let file = r.plan.expect("plan file written");
    assert_eq!(file.trim_end(), plans[2].trim_end());
    assert_eq!(
        validate_all(&tests_dir().join("anytime-cost"), "anytime-cost", &file),
        vec![Some(2.0)]
    );
}

#[test]
fn first_stops_at_the_first_plan() {
    let r = plan("anytime-cost", &["--first"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(split_plans(&r.stdout).len(), 1, "{}", r.stdout);
    assert_eq!(validate("anytime-cost", &r.stdout), Some(10.0));
}

#[test]
fn without_a_metric_the_makespan_improves() {
    let r = plan("anytime-makespan", &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let plans = split_plans(&r.stdout);
    let values = validate_all(
        &tests_dir().join("anytime-makespan"),
        "anytime-makespan",
        &r.stdout,
    );
    assert_eq!(values.len(), plans.len());
    let spans: Vec<f64> = plans.iter().map(|p| makespan_line(p)).collect();
    assert_eq!(spans, vec![10.0, 3.001], "{}", r.stdout);
    for p in &plans {
        assert!(p.contains("; no :metric: plans improve by makespan"), "{p}");
        assert!(metric_line(p).is_none(), "{p}");
        let end = steps(p)
            .iter()
            .map(|x| x.0 + x.2.unwrap_or(0.0))
            .fold(0.0, f64::max);
        assert!((end - makespan_line(p)).abs() < 1e-9, "{p}");
    }
    let file = r.plan.expect("plan file written");
    assert_eq!(file.trim_end(), plans[1].trim_end());
}

#[test]
fn anytime_json_lists_every_plan() {
    let r = plan("anytime-cost", &["--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let plans = v["plans"].as_array().expect("plans");
    let metrics: Vec<f64> = plans
        .iter()
        .filter_map(|p| p["plan"]["metric"].as_f64())
        .collect();
    assert_eq!(metrics, vec![10.0, 5.0, 2.0]);
    assert_eq!(v["plan"], plans[2]["plan"]);
    assert_eq!(v["stop"], "optimal");
    assert_eq!(v["criterion"], "metric");
    let file = r.plan.expect("plan file written");
    assert_eq!(
        validate_all(&tests_dir().join("anytime-cost"), "anytime-cost", &file),
        vec![Some(2.0)]
    );
}

#[test]
fn generated_uav_mission_reward_improves() {
    let dir = scratch("gen-uav");
    let g = Command::new(env!("CARGO_BIN_EXE_tplan"))
        .args(["gen", "uav", "--seed", "1", "--out"])
        .arg(&dir)
        .output()
        .expect("run tplan gen");
    assert!(g.status.success(), "{}", String::from_utf8_lossy(&g.stderr));
    let r = plan_in(&dir, "gen-uav", &["--time-limit", "3"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let plans = split_plans(&r.stdout);
    assert!(plans.len() >= 2, "{}\n{}", r.stdout, r.stderr);
    let values = validate_all(&dir, "gen-uav", &r.stdout);
    assert_eq!(values.len(), plans.len());
    for (p, v) in plans.iter().zip(&values) {
        let printed = metric_line(p).expect("metric line");
        let v = v.expect("a value");
        assert!(
            (printed - v).abs() < 1e-3,
            "printed {printed}, validator {v}\n{p}"
        );
    }
    for w in values.windows(2) {
        assert!(w[1] > w[0], "reward does not increase: {values:?}");
    }
    // The first plan flies at least one pattern at its base reward (spiral2:
    // half of its 0.3592 peak, the paper's base/peak profile); post-processing
    // extends it with patterns that still fit, and later plans fly more.
    assert!(values[0].is_some_and(|v| v >= 0.1796 - 1e-6), "{values:?}");
    let file = r.plan.expect("plan file written");
    assert_eq!(
        file.trim_end(),
        plans.last().map(|p| p.trim_end()).unwrap_or("")
    );
}

/// `--output` naming a FIFO (or a device such as `/dev/null`) writes through
/// it: the atomic writer's rename would otherwise replace the FIFO with a
/// regular file (as root, `/dev/null` too, which once broke CI).
#[test]
fn output_to_a_fifo_writes_through_it_and_keeps_it() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch("fifo");
    let fifo = dir.join("plan.pipe");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("mkfifo is not available here; the FIFO case is not checked");
        return;
    }
    // `--first` writes one plan: one open, one write, one close. The reader
    // reports through a channel so a planner that never writes fails the test
    // instead of hanging it.
    let (sender, received) = std::sync::mpsc::channel();
    {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let _ =
                sender.send(std::fs::read(&fifo).map(|b| String::from_utf8_lossy(&b).into_owned()));
        });
    }
    let feature = "til-window";
    let d = tests_dir().join(feature);
    let out = Command::new(env!("CARGO_BIN_EXE_tplan"))
        .arg(d.join("domain.pddl"))
        .arg(d.join("problem.pddl"))
        .args(["--first", "--time-limit", "60", "--output"])
        .arg(&fifo)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let through = received
        .recv_timeout(std::time::Duration::from_secs(60))
        .expect("the planner wrote no plan into the FIFO")
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(through.trim_end(), stdout.trim_end());
    let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "the FIFO was replaced by a {kind:?}");
    validate(feature, &stdout);
    let _ = std::fs::remove_dir_all(&dir);
}
