//! `tplan bench` on fake planners (small shell scripts written here) and a tiny
//! temporal domain: limits on the process tree, garbage and invalid plans, scores,
//! resume and shards. Every plan is validated by the campaign itself.

use benchmarks::record::{RunRecord, Status};
use benchmarks::{CampaignOptions, Limits, PlannerSpec, Provenance, ReportInputs};
use cluster::Shard;
use std::path::{Path, PathBuf};

const DOMAIN: &str = "(define (domain work)
  (:requirements :durative-actions :typing)
  (:types thing)
  (:predicates (ready ?x - thing) (done ?x - thing))
  (:durative-action work
    :parameters (?x - thing)
    :duration (= ?duration 2)
    :condition (at start (ready ?x))
    :effect (at end (done ?x))))
";

fn problem(objects: &[&str]) -> String {
    let init: String = objects.iter().map(|o| format!("(ready {o}) ")).collect();
    let goal: String = objects.iter().map(|o| format!("(done {o}) ")).collect();
    format!(
        "(define (problem p) (:domain work) (:objects {} - thing)\n  (:init {init})\n  (:goal (and {goal}))\n  (:metric minimize (total-time)))\n",
        objects.join(" ")
    )
}

/// `root/NAME/` with `pairs.tsv`, `domain.pddl` and one problem per object list.
fn make_suite(root: &Path, folders: &[(&str, &[&[&str]])]) -> PathBuf {
    let suite = root.join("suite");
    for (name, problems) in folders {
        let dir = suite.join(name);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("domain.pddl"), DOMAIN).unwrap();
        let mut pairs = String::from("#problem\tdomain\n");
        for (i, objects) in problems.iter().enumerate() {
            let file = format!("p{:02}.pddl", i + 1);
            std::fs::write(dir.join(&file), problem(objects)).unwrap();
            pairs.push_str(&format!("{file}\tdomain.pddl\n"));
        }
        std::fs::write(dir.join("pairs.tsv"), pairs).unwrap();
    }
    suite
}

/// A fake planner: a shell script `NAME.sh` run as `sh NAME.sh {domain} {problem} {plan}`.
fn fake(root: &Path, name: &str, body: &str) -> PlannerSpec {
    let script = root.join(format!("{name}.sh"));
    std::fs::write(&script, body).unwrap();
    PlannerSpec::parse(&format!(
        "{name}=sh {} {{domain}} {{problem}}",
        script.display()
    ))
    .unwrap()
}

fn options(suite: &Path, planners: Vec<PlannerSpec>, out: &Path, time_s: f64) -> CampaignOptions {
    CampaignOptions {
        suites: vec![suite.to_path_buf()],
        planners,
        limits: Limits {
            time_s,
            memory_mb: Some(512),
        },
        jobs: 2,
        out: out.to_path_buf(),
        resume: false,
        validator: None,
        report: ReportInputs::default(),
        shard: None,
        tplan: PathBuf::from(env!("CARGO_BIN_EXE_tplan")),
        progress: false,
        provenance: Provenance::default(),
    }
}

fn only<'a>(records: &'a [RunRecord], planner: &str) -> Vec<&'a RunRecord> {
    records.iter().filter(|r| r.planner == planner).collect()
}

/// Prints one plan per object: both works at 0 (makespan 2), or one after the other
/// when `SEQUENTIAL` is set (makespan 4.001).
const PLAN_ALL: &str = r#"
objs=$(sed -n 's/.*(:objects \(.*\) - thing).*/\1/p' "$2")
t=0
echo "; Time ${TIME:-0.01}"
for o in $objs; do
  echo "$t: (work $o) [2.000]"
  if [ -n "$SEQUENTIAL" ]; then t=$(awk "BEGIN{print $t + 2.001}"); fi
done
"#;

#[test]
fn limits_hold_on_sleeping_forking_and_allocating_planners() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = make_suite(tmp.path(), &[("d", &[&["a"]])]);
    let pid_file = tmp.path().join("orphan.pid");
    let sleeper = fake(tmp.path(), "sleeper", "sleep 30\n");
    // The shell exits at once; its background child would print a plan after 3 s.
    let forker = fake(
        tmp.path(),
        "forker",
        &format!(
            "(sleep 3; echo '0: (work a) [2]') &\necho $! > {}\nsleep 30\n",
            pid_file.display()
        ),
    );
    // Two processes of about 65 MB each: under the 100 MB limit one by one, over it together.
    let eater = fake(
        tmp.path(),
        "eater",
        "for i in 1 2; do awk 'BEGIN{s=\"x\"; while (length(s) < 60000000) s = s s; system(\"sleep 30\")}' & done\nwait\n",
    );
    // A busy background child its shell never reaps once the group is killed.
    let burner = fake(
        tmp.path(),
        "burner",
        "sh -c 'while :; do :; done' &\nsleep 30\n",
    );
    let out = tmp.path().join("out");
    let mut opts = options(&suite, vec![sleeper, forker, eater, burner], &out, 1.5);
    opts.limits.memory_mb = Some(100);
    opts.jobs = 1;
    let outcome = benchmarks::run_campaign(&opts).unwrap();
    let r = &outcome.records;
    assert_eq!(r.len(), 4);
    for rec in r {
        assert!(rec.wall_s < 6.0, "{} ran {} s", rec.planner, rec.wall_s);
        assert!(rec.plans.is_empty(), "{}", rec.planner);
    }
    assert_eq!(only(r, "sleeper")[0].status, Status::Timeout);
    assert_eq!(only(r, "forker")[0].status, Status::Timeout);
    // The forked child was killed with its group, before it could print.
    let orphan: i32 = std::fs::read_to_string(&pid_file)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(200));
    let state = std::fs::read_to_string(format!("/proc/{orphan}/stat")).unwrap_or_default();
    assert!(
        state.is_empty() || state.contains(") Z"),
        "orphan alive: {state}"
    );
    let burner = only(r, "burner")[0];
    assert_eq!(burner.status, Status::Timeout);
    assert!(burner.cpu_s > 0.01, "cpu {}", burner.cpu_s);
    let eater = only(r, "eater")[0];
    assert_eq!(eater.status, Status::Memout, "{eater:?}");
    assert!(eater.peak_mb > 100.0, "peak {}", eater.peak_mb);
}

#[test]
fn garbage_and_invalid_plans_are_reported() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = make_suite(tmp.path(), &[("d", &[&["a", "b"]])]);
    let garbage = fake(
        tmp.path(),
        "garbage",
        "printf '\\001\\377 (((( 12: hello\\n0.5: (fly nowhere) [1]\\n:::\\n'\nhead -c 300 /dev/urandom\nexit 3\n",
    );
    // Forgets object b: the goal is not reached.
    let forgetful = fake(tmp.path(), "forgetful", "echo '0.000: (work a) [2.000]'\n");
    let good = fake(tmp.path(), "good", PLAN_ALL);
    let out = tmp.path().join("out");
    let outcome =
        benchmarks::run_campaign(&options(&suite, vec![garbage, forgetful, good], &out, 5.0))
            .unwrap();
    let r = &outcome.records;
    let garbage = only(r, "garbage")[0];
    assert_eq!(garbage.status, Status::InvalidOnly);
    assert_eq!(garbage.invalid_plans, 1);
    assert_eq!(garbage.exit_code, Some(3));
    let forgetful = only(r, "forgetful")[0];
    assert_eq!(forgetful.status, Status::InvalidOnly);
    assert!(forgetful.note.contains("INVALID"), "{}", forgetful.note);
    assert_eq!(only(r, "good")[0].status, Status::Solved);
    assert_eq!(outcome.summary.invalid.len(), 2);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## ⚠ 2 INVALID PLANS"), "{report}");
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4);
    for figure in ["cactus", "coverage-over-time", "quality-over-time"] {
        for ext in ["svg", "png"] {
            let f = out.join(format!("{figure}.{ext}"));
            assert!(
                std::fs::metadata(&f).unwrap().len() > 1000,
                "{}",
                f.display()
            );
        }
    }
}

#[test]
fn scores_match_a_hand_checked_example() {
    let tmp = tempfile::tempdir().unwrap();
    // p01: a and b; p02: c.
    let suite = make_suite(tmp.path(), &[("d", &[&["a", "b"], &["c"]])]);
    // fast: both works at once (makespan 2) on p01, found at 3 s; nothing on p02.
    let fast = fake(
        tmp.path(),
        "fast",
        &format!("grep -q '(:objects a b' \"$2\" || exit 0\nTIME=3.0\n{PLAN_ALL}"),
    );
    // slow: one after the other (p01 makespan 4.001, p02 makespan 2), found at 0.01 s.
    let slow = fake(tmp.path(), "slow", &format!("SEQUENTIAL=1\n{PLAN_ALL}"));
    let out = tmp.path().join("out");
    let outcome = benchmarks::run_campaign(&options(&suite, vec![fast, slow], &out, 9.0)).unwrap();
    let board = &outcome.summary.board;
    let fast = &board.total["fast"];
    let slow = &board.total["slow"];
    assert_eq!(fast.coverage, 1.0);
    assert_eq!(slow.coverage, 2.0);
    // Quality: fast 2/2 on p01; slow 2/4.001 on p01 and 2/2 on p02.
    assert!((fast.quality - 1.0).abs() < 1e-9, "{}", fast.quality);
    assert!(
        (slow.quality - (2.0 / 4.001 + 1.0)).abs() < 1e-9,
        "{}",
        slow.quality
    );
    // Agile: a first plan at 3 s of 9: 1 - ln 3 / ln 9 = 0.5; within 1 s: 1.
    assert!((fast.agile - 0.5).abs() < 1e-9, "{}", fast.agile);
    assert!((slow.agile - 2.0).abs() < 1e-9, "{}", slow.agile);
    // Anytime curves: fast's one plan at 3 s; slow's two at 0.01 s.
    let summary = &outcome.summary;
    let fast_curves = benchmarks::score::curves(&summary.rows, &summary.best, "fast");
    assert_eq!(fast_curves.coverage, vec![(3.0, 1.0)]);
    assert_eq!(fast_curves.quality, vec![(3.0, 1.0)]);
    assert_eq!(fast_curves.first_plan_times, vec![3.0]);
    let slow_curves = benchmarks::score::curves(&summary.rows, &summary.best, "slow");
    assert_eq!(slow_curves.coverage, vec![(0.01, 1.0), (0.01, 2.0)]);
    let (t, q) = *slow_curves.quality.last().unwrap();
    assert!(
        t == 0.01 && (q - (2.0 / 4.001 + 1.0)).abs() < 1e-9,
        "{t} {q}"
    );
    let p01 = outcome
        .records
        .iter()
        .find(|r| r.planner == "slow" && r.problem == "p01.pddl")
        .unwrap();
    assert!((p01.best_value.unwrap() - 4.001).abs() < 1e-9);
    // With a reference that knows a better p02 (makespan 1): slow's p02 scores 1/2.
    let reference = tmp.path().join("best.csv");
    std::fs::write(
        &reference,
        "folder,problem,direction,best_val_value\nsuite/d,p02.pddl,minimize,1\n",
    )
    .unwrap();
    let merged = benchmarks::merge(
        std::slice::from_ref(&out),
        &tmp.path().join("again"),
        &ReportInputs {
            references: vec![reference],
            baselines: Vec::new(),
        },
    )
    .unwrap();
    let slow = &merged.board.total["slow"];
    assert!(
        (slow.quality - (2.0 / 4.001 + 0.5)).abs() < 1e-9,
        "{}",
        slow.quality
    );
}

/// Totals and rows without the times (which differ from run to run).
fn fingerprint(summary: &benchmarks::Summary) -> Vec<String> {
    let mut rows: Vec<String> = summary
        .rows
        .iter()
        .map(|r| {
            format!(
                "{} {} {:?} {} {} {:?}",
                r.planner,
                r.instance(),
                r.status,
                r.plans.len(),
                r.valid_plans,
                r.best_value
            )
        })
        .collect();
    for p in &summary.board.planners {
        let t = &summary.board.total[p];
        rows.push(format!(
            "{p} {} {:.6} {:.6}",
            t.coverage, t.quality, t.agile
        ));
    }
    rows
}

#[test]
fn resume_and_shards_give_the_totals_of_one_run() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = make_suite(
        tmp.path(),
        &[
            ("d1", &[&["a"], &["a", "b"], &["a", "b", "c"]]),
            ("d2", &[&["x", "y"], &["z"]]),
        ],
    );
    let planners = vec![
        fake(tmp.path(), "par", PLAN_ALL),
        fake(tmp.path(), "seq", &format!("SEQUENTIAL=1\n{PLAN_ALL}")),
    ];
    let one = tmp.path().join("one");
    let full = benchmarks::run_campaign(&options(&suite, planners.clone(), &one, 5.0)).unwrap();
    assert_eq!(full.ran, 10);
    let expected = fingerprint(&full.summary);

    // Resume after an interruption: the last record lost, the one before cut short.
    let jsonl = one.join("runs.jsonl");
    let text = std::fs::read_to_string(&jsonl).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let kept = lines[..lines.len() - 2].join("\n") + "\n" + &lines[lines.len() - 2][..20];
    std::fs::write(&jsonl, kept).unwrap();
    assert!(benchmarks::run_campaign(&options(&suite, planners.clone(), &one, 5.0)).is_err());
    let mut again = options(&suite, planners.clone(), &one, 5.0);
    again.resume = true;
    let resumed = benchmarks::run_campaign(&again).unwrap();
    assert_eq!((resumed.ran, resumed.resumed), (2, 8));
    assert_eq!(fingerprint(&resumed.summary), expected);

    // Three shards, merged.
    let mut dirs = Vec::new();
    let mut ran = 0;
    for i in 1..=3 {
        let dir = tmp.path().join(format!("shard-{i}"));
        let mut opts = options(&suite, planners.clone(), &dir, 5.0);
        opts.shard = Some(format!("{i}/3").parse::<Shard>().unwrap());
        ran += benchmarks::run_campaign(&opts).unwrap().ran;
        dirs.push(dir);
    }
    assert_eq!(ran, 10);
    let merged =
        benchmarks::merge(&dirs, &tmp.path().join("merged"), &ReportInputs::default()).unwrap();
    assert_eq!(fingerprint(&merged), expected);
    // A folder twice is refused.
    assert!(benchmarks::merge(
        &[dirs[0].clone(), dirs[0].clone()],
        &tmp.path().join("twice"),
        &ReportInputs::default()
    )
    .is_err());
}

#[test]
fn builtin_tplan_runs_as_a_child_of_the_cli() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = make_suite(tmp.path(), &[("d", &[&["a", "b"]])]);
    let out = tmp.path().join("out");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_tplan"))
        .args([
            "bench",
            suite.to_str().unwrap(),
            "--planner",
            "tplan",
            "--planner",
            "tplan-first",
        ])
        .args([
            "--time-limit",
            "5",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let records = benchmarks::record::read_jsonl(&out.join("runs.jsonl")).unwrap();
    assert_eq!(records.len(), 2);
    for r in &records {
        assert_eq!(r.status, Status::Solved, "{r:?}");
        assert_eq!(r.invalid_plans, 0);
        assert_eq!(r.best_value, Some(2.0), "{r:?}");
    }
    let stdout = String::from_utf8_lossy(&status.stdout);
    assert!(stdout.contains("| tplan | 1 | 1 |"), "{stdout}");
}

/// LPG-td's interface (`-o DOMAIN -f PROBLEM -n N -out PLAN`) and output: numbered
/// files `PLAN_1.SOL`, `PLAN_2.SOL`, ..., upper-case steps with a stray `)` after the
/// duration. The first plan is sequential (makespan 4.001), the second parallel (2).
const FAKE_LPG: &str = r#"
while [ $# -gt 0 ]; do
  case "$1" in -o) d=$2; shift ;; -f) p=$2; shift ;; -out) out=$2; shift ;; esac
  shift
done
[ -n "$d" ] && [ -n "$p" ] && [ -n "$out" ] || exit 2
printf '; Version LPG-td-1.4\n; Time 0.05\n\n0.0000:   (WORK A) [2.0000])\n2.0010:   (WORK B) [2.0000])\n' > "${out}_1.SOL"
printf '; Version LPG-td-1.4\n; Time 0.20\n\n0.0000:   (WORK A) [2.0000])\n0.0000:   (WORK B) [2.0000])\n' > "${out}_2.SOL"
"#;

#[test]
fn lpg_style_plan_files_are_collected_and_checked_by_an_external_validator() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = make_suite(tmp.path(), &[("d", &[&["a", "b"]])]);
    let script = tmp.path().join("lpg.sh");
    std::fs::write(&script, FAKE_LPG).unwrap();
    let lpg = PlannerSpec::parse(&format!(
        "lpg=sh {} -o {{domain}} -f {{problem}} -n 1000 -out {{plan}}",
        script.display()
    ))
    .unwrap();
    assert!(lpg.writes_plan_files());
    // A VAL stand-in (domain, problem and plan appended) that rejects the sequential plan.
    let val = tmp.path().join("val.sh");
    std::fs::write(
        &val,
        "if grep -q '^2.0010' \"$3\"; then echo 'Plan failed to execute'; else echo 'Plan valid'; echo 'Final value: 2'; fi\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    let mut opts = options(&suite, vec![lpg], &out, 5.0);
    opts.validator = Some(format!("sh {}", val.display()));
    let outcome = benchmarks::run_campaign(&opts).unwrap();
    let run = &outcome.records[0];
    assert_eq!(run.plans.len(), 2, "{run:?}");
    assert_eq!(run.plans[0].found_s, Some(0.05));
    assert_eq!(run.plans[1].found_s, Some(0.2));
    // The built-in validator accepts both (the stray parenthesis is gone) ...
    assert!(run.plans.iter().all(|p| p.builtin.valid == Some(true)));
    // ... the external one rejects the first: one invalid plan, reported.
    assert!(run.plans[0].is_invalid() && !run.plans[1].is_invalid());
    assert_eq!((run.valid_plans, run.invalid_plans), (1, 1));
    assert_eq!(run.status, Status::Solved);
    assert_eq!(run.best_value, Some(2.0));
    assert_eq!(outcome.summary.invalid.len(), 1);
    assert!(
        outcome.summary.invalid[0].reason.contains("Plan failed"),
        "{:?}",
        outcome.summary.invalid[0]
    );
    let found = std::fs::read_to_string(out.join(&run.plans[1].file)).unwrap();
    assert_eq!(
        found,
        "0.0000:   (WORK A) [2.0000]\n0.0000:   (WORK B) [2.0000]\n"
    );
}

#[test]
fn interrupting_a_campaign_kills_the_running_planners_and_keeps_finished_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = make_suite(tmp.path(), &[("d", &[&["a"], &["b"]])]);
    let pid_file = tmp.path().join("sleeper.pid");
    let script = tmp.path().join("sleeper.sh");
    // p01 is solved at once; p02 sleeps (its pid written first) until it is killed.
    std::fs::write(
        &script,
        format!(
            "if grep -q '(:objects a' \"$2\"; then echo '0: (work a) [2]'; exit 0; fi\necho $$ > {}\nexec sleep 60\n",
            pid_file.display()
        ),
    )
    .unwrap();
    let out = tmp.path().join("out");
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_tplan"))
        .args(["bench", suite.to_str().unwrap(), "--planner"])
        .arg(format!(
            "sleeper=sh {} {{domain}} {{problem}}",
            script.display()
        ))
        .args(["--time-limit", "50", "--quiet", "--out"])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while !pid_file.is_file()
        || std::fs::read_to_string(&pid_file)
            .unwrap()
            .trim()
            .is_empty()
    {
        assert!(
            started.elapsed().as_secs() < 30,
            "the sleeper never started"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let sleeper: i32 = std::fs::read_to_string(&pid_file)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    let term = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(term.success());
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(128 + 15), "{output:?}");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("interrupted by signal"), "{stderr}");
    std::thread::sleep(std::time::Duration::from_millis(200));
    let state = std::fs::read_to_string(format!("/proc/{sleeper}/stat")).unwrap_or_default();
    assert!(
        state.is_empty() || state.contains(") Z"),
        "sleeper alive: {state}"
    );
    // The finished run is kept, the interrupted one is not: --resume redoes only it.
    let records = benchmarks::record::read_jsonl(&out.join("runs.jsonl")).unwrap();
    assert_eq!(records.len(), 1, "{records:?}");
    assert_eq!(records[0].problem, "p01.pddl");
}

#[test]
fn results_md_is_regenerated_from_an_existing_campaign_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let suite = make_suite(tmp.path(), &[("d", &[&["a", "b"], &["c"]])]);
    // Names its problem on stderr (an absolute path, as planners' errors do).
    let noisy = fake(
        tmp.path(),
        "noisy",
        &format!("echo \"reading $2\" >&2\n{PLAN_ALL}"),
    );
    let out = tmp.path().join("campaign");
    benchmarks::run_campaign(&options(&suite, vec![noisy], &out, 5.0)).unwrap();
    // Criterion's output: one figure of the recorded run, one older.
    let criterion = tmp.path().join("criterion");
    let figure = |group: &str, function: &str| {
        let new = criterion.join(group).join(function).join("new");
        std::fs::create_dir_all(&new).unwrap();
        std::fs::write(
            new.join("benchmark.json"),
            format!(r#"{{"full_id":"{group}/{function}","throughput":{{"Elements":1000}}}}"#),
        )
        .unwrap();
        std::fs::write(
            new.join("estimates.json"),
            r#"{"mean":{"point_estimate":2000000.0,"confidence_interval":{"lower_bound":1900000.0,"upper_bound":2100000.0}}}"#,
        )
        .unwrap();
    };
    figure("stale", "gone");
    // The run starts over a second later (the stamp has whole seconds).
    std::thread::sleep(std::time::Duration::from_millis(1100));
    let since = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_secs();
    // File times come from the kernel's coarse clock, a few ms behind the
    // wall clock: wait so the figure's time is surely not before `since`.
    std::thread::sleep(std::time::Duration::from_millis(30));
    figure("validate-chain", "1000");
    std::fs::write(
        criterion.join(benchmarks::criterion_figures::STAMP),
        format!("started={since}\ndate=2026-12-17 16:00 UTC\ncommit=abc1234\nrustc=rustc 1.95.0\ncriterion_args=--warm-up-time 1\nload_start=1.0 1.0 1.0\nload_end=2.0 2.0 2.0\n"),
    )
    .unwrap();
    let results = tmp.path().join("RESULTS.md");
    std::fs::write(
        &results,
        "# Results\n\nintro\n\n<!-- generated:campaign:begin (tplan bench; edit the generator, not this block) -->\nOLD CAMPAIGN\n<!-- generated:campaign:end -->\n\n## Parser\n\nhand-written\n\n<!-- generated:criterion:begin (tplan bench; edit the generator, not this block) -->\nOLD CRITERION\n<!-- generated:criterion:end -->\n",
    )
    .unwrap();
    let runs_csv = tmp.path().join("campaign.csv");
    benchmarks::results_md::regenerate(&benchmarks::results_md::Regenerate {
        campaign: Some(out.clone()),
        criterion: Some(criterion),
        results: results.clone(),
        runs_csv: Some(runs_csv.clone()),
        command: "benchmarks/regenerate-results.sh".into(),
        note: "commit abc1234, 2 runs at a time".into(),
        criterion_command: "benchmarks/criterion.sh".into(),
        relative: benchmarks::results_md::relative_prefixes(tmp.path()),
        ..Default::default()
    })
    .unwrap();
    let text = std::fs::read_to_string(&results).unwrap();
    assert!(
        !text.contains("OLD CAMPAIGN") && !text.contains("OLD CRITERION"),
        "{text}"
    );
    assert!(
        text.contains("intro\n\n<!-- generated:campaign:begin"),
        "{text}"
    );
    assert!(text.contains("## Parser\n\nhand-written\n"), "{text}");
    assert!(text.contains("| noisy | 2 | 2 | 2.00 |"), "{text}");
    assert!(text.contains("commit abc1234, 2 runs at a time"), "{text}");
    assert!(
        text.contains("| validation | validate-chain/1000 | 2.000 ms |"),
        "{text}"
    );
    assert!(text.contains("500.0 k elements/s"), "{text}");
    assert!(!text.contains("stale/gone"), "{text}");
    assert!(
        text.contains("load average 1.0 1.0 1.0 at the start, 2.0 2.0 2.0 at the end"),
        "{text}"
    );
    assert!(text.contains("Not measured by this run: parse"), "{text}");
    assert!(text.contains("LP solve"), "{text}");
    // The copied rows name the problem relative to the repository (here: tmp).
    let csv = std::fs::read_to_string(&runs_csv).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert!(csv.contains("reading suite/d/p01.pddl"), "{csv}");
    let tmp_path = tmp.path().canonicalize().unwrap();
    assert!(!csv.contains(tmp_path.to_str().unwrap()), "{csv}");
    assert!(!text.contains(tmp_path.to_str().unwrap()), "{text}");
}
