//! The SaT missions shipped in `domains/` (the UAV and both quadcopter
//! variants) ground with every duration a number per ground action, and
//! every pattern's reward a piecewise-constant function of time: a variable
//! that only the timeline (its TIFs) assigns, always to constants, and that
//! the pattern's end effect adds to `(reward)`.

use planner::ground::{ground, GroundOptions};
use planner::task::{AssignOp, LinExpr, Task, VarId};

fn task(dir: &str) -> Task {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../domains");
    let read = |f: &str| std::fs::read_to_string(root.join(dir).join(f)).expect("mission file");
    let d = pddl::parse::parse_domain(&read("domain.pddl"), pddl::FileId(0)).expect("domain");
    let p = pddl::parse::parse_problem(&read("problem.pddl"), pddl::FileId(1)).expect("problem");
    ground(&d, &p, &GroundOptions::default())
        .expect("the mission grounds")
        .task
}

/// Variables some action effect (not the timeline) writes.
fn written_by_actions(t: &Task) -> Vec<VarId> {
    let mut out: Vec<VarId> = t
        .actions
        .iter()
        .flat_map(|a| a.start_eff.num.iter().chain(&a.end_eff.num))
        .map(|n| n.var)
        .collect();
    out.sort();
    out.dedup();
    out
}

fn check_mission(dir: &str) {
    let t = task(dir);
    assert!(!t.actions.is_empty(), "{dir}: no actions");
    for a in &t.actions {
        assert!(a.durative, "{dir}: {}", a.display_name());
        // Bounded: an equality, or (the quadcopter's `operate` envelope) an upper bound.
        assert!(
            !(a.duration.min.is_empty() && a.duration.max.is_empty()),
            "{dir}: {}",
            a.display_name()
        );
        assert!(
            a.duration
                .min
                .iter()
                .chain(&a.duration.max)
                .all(LinExpr::is_constant),
            "{dir}: duration of {} is not a number",
            a.display_name()
        );
    }
    // Static functions (distances, pattern durations) are gone from the task.
    for v in &t.vars {
        let n = v.name.to_ascii_lowercase();
        assert!(
            !n.starts_with("(timefor") && !n.starts_with("(distance"),
            "{dir}: {n} should be folded"
        );
    }
    let reward = t.var_id("reward", &[]).expect("(reward) is a variable");
    let written = written_by_actions(&t);
    let mut patterns = 0;
    for a in t.actions.iter().filter(|a| a.schema.as_str() != "fly") {
        let Some(inc) = a.end_eff.num.iter().find(|n| n.var == reward) else {
            continue;
        };
        patterns += 1;
        assert_eq!(inc.op, AssignOp::Increase);
        let [(v, c)] = inc.expr.terms.as_slice() else {
            panic!("{dir}: {} adds {:?}", a.display_name(), inc.expr);
        };
        assert_eq!(*c, 1.0);
        assert!(inc.expr.constant == 0.0 && inc.expr.is_linear());
        let name = &t.vars[v.index()].name;
        assert!(name.to_ascii_lowercase().starts_with("(rewardof"), "{name}");
        assert!(
            !written.contains(v),
            "{dir}: {name} is written by an action, not only by TIFs"
        );
        // Its timed values are constants.
        let timed: Vec<f64> = t
            .timeline
            .iter()
            .flat_map(|ev| ev.effects.num.iter())
            .filter(|n| n.var == *v)
            .map(|n| {
                assert_eq!(n.op, AssignOp::Assign);
                assert!(n.expr.is_constant(), "{dir}: {name} set to {:?}", n.expr);
                n.expr.constant
            })
            .collect();
        assert!(!timed.is_empty(), "{dir}: {name} has no TIF");
    }
    assert!(patterns > 0, "{dir}: no pattern action adds to (reward)");
}

#[test]
fn uav_mission_folds_durations_and_rewards() {
    check_mission("uav");
}

#[test]
fn quadcopter_operate_mission_folds_durations_and_rewards() {
    check_mission("quadcopter/operate");
}

#[test]
fn quadcopter_recharge_mission_folds_durations_and_rewards() {
    check_mission("quadcopter/recharge");
}
