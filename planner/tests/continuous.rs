//! Continuous change and LP-chosen durations through the library: small
//! hand-built domains, planned (`planner::search`) and every plan checked by
//! the independent validator (which reads linear continuous change itself).

use planner::ground::{ground, GroundOptions};
use planner::search::{solve, SearchError, SearchOptions};

mod support;
use support::continuous::{parse, plan_outcome, solve_valid, step};

const BATTERY: &str = "
(define (domain battery)
  (:requirements :durative-actions :fluents :continuous-effects :duration-inequalities)
  (:predicates (at-a) (at-b))
  (:functions (battery))
  (:durative-action fly
    :parameters ()
    :duration (= ?duration 5)
    :condition (and (at start (at-a)) (over all (>= (battery) 0)))
    :effect (and (at start (not (at-a))) (at end (at-b))
                 (decrease (battery) (* #t 2))))
  (:durative-action recharge
    :parameters ()
    :duration (<= ?duration 20)
    :condition (and (at start (at-a)) (over all (at-a)) (over all (<= (battery) 12)))
    :effect (increase (battery) (* #t 1))))";

/// The battery starts at 7 and a flight drains 10: the plan must charge
/// at least 3 first, and the battery never goes below zero in flight.
#[test]
fn battery_never_goes_below_zero_in_flight() {
    let problem = "(define (problem p) (:domain battery)
      (:init (at-a) (= (battery) 7)) (:goal (at-b)))";
    let plan = solve_valid(BATTERY, problem);
    let (rs, rd) = step(&plan, "recharge");
    let (fs, _) = step(&plan, "fly");
    assert!(rd >= 3.0 - 1e-9 && fs >= rs + rd, "{plan}");
    // Enough charge already: no recharge.
    let full = "(define (problem p) (:domain battery)
      (:init (at-a) (= (battery) 11)) (:goal (at-b)))";
    let plan = solve_valid(BATTERY, full);
    assert!(!plan.contains("recharge"), "{plan}");
    // Exactly enough: the battery is empty at the landing (no rounding slack).
    let exact = "(define (problem p) (:domain battery)
      (:init (at-a) (= (battery) 10)) (:goal (at-b)))";
    let plan = solve_valid(BATTERY, exact);
    assert!(!plan.contains("recharge"), "{plan}");
}

const TANK: &str = "
(define (domain tank)
  (:requirements :durative-actions :fluents :continuous-effects :duration-inequalities)
  (:predicates (idle))
  (:functions (level) (pumped))
  (:durative-action pump
    :parameters ()
    :duration (and (>= ?duration 1) (<= ?duration 100))
    :condition (and (at start (idle)) (over all (<= (level) 40)))
    :effect (and (at start (not (idle))) (at end (idle))
                 (increase (level) (* #t 3))))
  (:durative-action bucket
    :parameters ()
    :duration (and (>= ?duration 1) (<= ?duration 10))
    :condition (at start (idle))
    :effect (and (at start (not (idle))) (at end (idle))
                 (at end (increase (pumped) (* 2 ?duration))))))";

/// The pump runs at rate 3 with the level capped at 40: the LP chooses a
/// duration between 10 (goal 30) and 13.333 (cap).
#[test]
fn tank_filled_by_a_pump_whose_duration_is_chosen() {
    let problem = "(define (problem p) (:domain tank)
      (:init (idle) (= (level) 0) (= (pumped) 0)) (:goal (>= (level) 30)))";
    let plan = solve_valid(TANK, problem);
    let (_, d) = step(&plan, "pump");
    assert!((10.0 - 1e-9..=13.334).contains(&d), "{plan}");
}

/// `?duration` read by an effect: the LP chooses 7.5 for one bucket,
/// instead of fixing the minimum (1) and needing eight buckets.
#[test]
fn duration_read_by_an_effect_is_chosen_by_the_lp() {
    let problem = "(define (problem p) (:domain tank)
      (:init (idle) (= (level) 0) (= (pumped) 0)) (:goal (>= (pumped) 15)))";
    let plan = solve_valid(TANK, problem);
    assert_eq!(plan.matches("(bucket").count(), 1, "{plan}");
    let (_, d) = step(&plan, "bucket");
    assert!((7.5 - 1e-9..=10.0).contains(&d), "{plan}");
}

/// The final LP optimises the metric, not the makespan: maximising the
/// level, the pump runs until the cap (13.333 at rate 3, level 40 less the
/// rounding); minimising the time, it stops as soon as the goal holds (10).
#[test]
fn the_final_lp_optimises_the_metric() {
    let problem = |metric: &str| {
        format!(
            "(define (problem p) (:domain tank)
      (:init (idle) (= (level) 0) (= (pumped) 0)) (:goal (>= (level) 30)) (:metric {metric}))"
        )
    };
    let plan = solve_valid(TANK, &problem("maximize (level)"));
    let (_, d) = step(&plan, "pump");
    assert!((13.33 - 1e-9..=13.334).contains(&d), "{plan}");
    let plan = solve_valid(TANK, &problem("minimize (total-time)"));
    let (_, d) = step(&plan, "pump");
    assert!((10.0 - 1e-9..=10.001).contains(&d), "{plan}");
    // A metric of the level and the time: each second of pumping gains 3
    // levels and costs 2, so the pump still runs to the cap.
    let plan = solve_valid(TANK, &problem("minimize (- (* 2 (total-time)) (level))"));
    let (_, d) = step(&plan, "pump");
    assert!((13.33 - 1e-9..=13.334).contains(&d), "{plan}");
}

/// An unbounded metric (maximise the time) is not optimised by the LP: the
/// schedule falls back to the shortest, and the plan is still found.
#[test]
fn an_unbounded_metric_falls_back_to_the_makespan() {
    let problem = "(define (problem p) (:domain tank)
      (:init (idle) (= (level) 0) (= (pumped) 0)) (:goal (>= (pumped) 4))
      (:metric maximize (total-time)))";
    let plan = solve_valid(TANK, problem);
    assert!(plan.contains("(bucket"), "{plan}");
}

const GENERATOR: &str = "
(define (domain generator)
  (:requirements :typing :durative-actions :fluents :continuous-effects)
  (:types tank)
  (:predicates (ran) (available ?t - tank))
  (:functions (fuel) (capacity))
  (:durative-action generate
    :parameters ()
    :duration (= ?duration 100)
    :condition (over all (>= (fuel) 0))
    :effect (and (decrease (fuel) (* #t 1)) (at end (ran))))
  (:durative-action refuel
    :parameters (?t - tank)
    :duration (= ?duration 10)
    :condition (and (at start (available ?t)) (over all (< (fuel) (capacity))))
    :effect (and (at start (not (available ?t))) (increase (fuel) (* #t 2)))))";

/// The generator needs 100 units over its run and has 40 in a tank of 50:
/// three refuels of 20, each only while the generator runs (before it
/// starts, the tank would overflow), leave it exactly empty at the end. The
/// relaxation sees the run's need at its end and the refuels' gains
/// during it, so the search goes straight to the plan.
#[test]
fn refuels_during_a_run_are_planned_from_the_relaxation() {
    let problem = "(define (problem p) (:domain generator)
      (:objects t1 t2 t3 t4 - tank)
      (:init (= (fuel) 40) (= (capacity) 50) (available t1) (available t2) (available t3) (available t4))
      (:goal (ran)))";
    let plan = solve_valid(GENERATOR, problem);
    assert!(plan.matches("(refuel").count() >= 3, "{plan}");
    // Most states are scheduled without an LP (the rows hold at the
    // earliest times or at the parent's schedule raised).
    let (d, p) = parse(GENERATOR, problem);
    let g = ground(&d, &p, &GroundOptions::default()).expect("grounds");
    let mut opts = SearchOptions::default();
    opts.limits.deadline = Some(std::time::Instant::now() + std::time::Duration::from_secs(60));
    let stats = solve(&g.task, &opts).expect("supported").stats;
    assert!(stats.lp_avoided > stats.lp_calls, "{stats:?}");
    let (gs, gd) = step(&plan, "generate");
    let (rs, _) = step(&plan, "refuel");
    assert!(rs > gs && rs < gs + gd, "{plan}");
}

const RATES: &str = "
(define (domain rates)
  (:requirements :durative-actions :fluents :continuous-effects)
  (:predicates (drained) (filled))
  (:functions (x))
  (:durative-action fill
    :parameters ()
    :duration (= ?duration 10)
    :condition (at start (not (filled)))
    :effect (and (at start (filled)) (increase (x) (* #t 2))))
  (:durative-action drain
    :parameters ()
    :duration (= ?duration 10)
    :condition (over all (>= (x) 0))
    :effect (and (decrease (x) (* #t 3)) (at end (drained)))))";

/// Draining alone takes x from 11 to -19: only with the fill running at
/// the same time (rates summing to -1) does x stay non-negative.
#[test]
fn two_concurrent_rates_on_one_variable_sum() {
    let problem = "(define (problem p) (:domain rates)
      (:init (= (x) 11)) (:goal (drained)))";
    let plan = solve_valid(RATES, problem);
    let (fs, fd) = step(&plan, "fill");
    let (ds, dd) = step(&plan, "drain");
    assert!(
        fs < ds + dd && ds < fs + fd,
        "the two must overlap:\n{plan}"
    );
    assert!(
        ds + dd - (fs + fd) < 0.5,
        "most of the drain under the fill:\n{plan}"
    );
}

const CYCLE: &str = "
(define (domain cycle)
  (:requirements :durative-actions :fluents :continuous-effects)
  (:predicates (cycled) (watched))
  (:functions (x))
  (:durative-action cycle
    :parameters ()
    :duration (= ?duration 10)
    :condition (at start (not (cycled)))
    :effect (and (increase (x) (* #t 2))
                 (at end (decrease (x) 20)) (at end (cycled))))
  (:durative-action watch
    :parameters ()
    :duration (= ?duration 12)
    :condition (over all (<= (x) 15))
    :effect (at end (watched))))";

/// x is 0 after every happening of the cycle, but reaches 20 inside it:
/// a watch (x <= 15 throughout) must not overlap the cycle.
#[test]
fn invariant_violated_only_mid_interval_is_avoided() {
    let problem = "(define (problem p) (:domain cycle)
      (:init (= (x) 0)) (:goal (and (cycled) (watched))))";
    let plan = solve_valid(CYCLE, problem);
    let (cs, cd) = step(&plan, "cycle");
    let (ws, wd) = step(&plan, "watch");
    assert!(
        ws >= cs + cd || cs >= ws + wd,
        "watch overlaps the cycle:\n{plan}"
    );
}

/// A rate that reads the variable it changes is exponential change (not
/// polynomial): refused by name. (Polynomial non-linear change is planned:
/// `tests/nonlinear.rs`.)
#[test]
fn exponential_continuous_change_is_refused_by_name() {
    let domain = "
(define (domain grow)
  (:requirements :durative-actions :fluents :continuous-effects)
  (:predicates (done))
  (:functions (x))
  (:durative-action grow
    :parameters ()
    :duration (= ?duration 1)
    :condition (over all (<= (x) 100))
    :effect (and (increase (x) (* #t (x))) (at end (done)))))";
    let problem = "(define (problem p) (:domain grow)
      (:init (= (x) 1)) (:goal (done)))";
    match plan_outcome(domain, problem) {
        Err(SearchError::Unsupported(what)) => {
            assert!(what.contains("exponential continuous change"), "{what}")
        }
        other => panic!("not refused: {other:?}"),
    }
}

/// icaps19-lin-lin-gen in small: a generator burning 1 per second for 100 s
/// starts with 0.09 more fuel than its capacity and needs all three tanks
/// of 10.01 (poured at 1.4 per second, so 7.15 s each, one after the other)
/// but 0.7 of them. With every refuel as short as the rows allow in the
/// search's schedules, the relaxation saw the fuel of refuels of one tick
/// and pruned every state as a dead end (exhausted); with long runs the
/// plan is found.
#[test]
fn finished_refuels_show_the_relaxation_what_they_could_give() {
    let domain = "
(define (domain gen)
  (:requirements :fluents :durative-actions :continuous-effects :duration-inequalities
                 :negative-preconditions)
  (:predicates (generating) (ran) (poured ?t))
  (:functions (fuel) (capacity) (tank ?t) (last) (num ?t))
  (:durative-action generate
    :parameters ()
    :duration (= ?duration 100)
    :condition (and (at start (not (generating))) (over all (>= (fuel) 0)))
    :effect (and (at start (generating)) (decrease (fuel) (* #t 1))
                 (at end (not (generating))) (at end (ran))))
  (:durative-action refuel
    :parameters (?t)
    :duration (<= ?duration 10)
    :condition (and (at start (= (last) (- (num ?t) 1))) (at end (not (ran)))
                    (over all (<= (fuel) (capacity))) (over all (>= (tank ?t) 0)))
    :effect (and (increase (fuel) (* #t 1.4)) (decrease (tank ?t) (* #t 1.4))
                 (at end (assign (last) (num ?t))))))";
    let problem = "(define (problem p) (:domain gen) (:objects t1 t2 t3)
      (:init (= (fuel) 70.67) (= (capacity) 70.58) (= (last) 0)
             (= (tank t1) 10.01) (= (tank t2) 10.01) (= (tank t3) 10.01)
             (= (num t1) 1) (= (num t2) 2) (= (num t3) 3))
      (:goal (ran)))";
    let plan = solve_valid(domain, problem);
    let total: f64 = ["t1", "t2", "t3"]
        .iter()
        .map(|t| step(&plan, &format!("refuel {t}")).1)
        .sum();
    // 70.67 + 1.4 Σd ≥ 100 and each d ≤ 7.15.
    assert!((20.9..=21.45).contains(&total), "{plan}");
}
