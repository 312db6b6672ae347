//! Non-linear (polynomial) continuous change through the library: small
//! hand-built domains, planned (`planner::search`) with happening times
//! pinned and change solved exactly, every plan checked by the independent
//! validator (which integrates polynomial change itself).

use planner::search::{Outcome, SearchError};

mod support;
use support::continuous::{plan_outcome, solve_valid, step};

/// Free fall: `d = 4.9 t²` must stay at most 100 and end at least 90, so
/// the fall lasts between √(90/4.9) ≈ 4.286 and √(100/4.9) ≈ 4.518 s. The
/// end is placed at the latest time the invariant allows.
#[test]
fn a_quadratic_fall_ends_inside_the_window() {
    let domain = "
(define (domain fall)
  (:requirements :durative-actions :fluents :continuous-effects :duration-inequalities)
  (:predicates (landed))
  (:functions (d) (v))
  (:durative-action fall
    :parameters ()
    :duration (<= ?duration 10)
    :condition (and (over all (<= (d) 100)) (at end (>= (d) 90)))
    :effect (and (increase (v) (* #t 9.8)) (increase (d) (* #t (v))) (at end (landed)))))";
    let problem = "(define (problem p) (:domain fall)
      (:init (= (d) 0) (= (v) 0)) (:goal (landed)))";
    let plan = solve_valid(domain, problem);
    let (_, duration) = step(&plan, "fall");
    assert!(
        (90.0f64 / 4.9).sqrt() <= duration && duration <= (100.0f64 / 4.9).sqrt(),
        "{plan}"
    );
}

/// Torricelli's tank (the DiNo formulation): `sqrtvol` falls linearly, so
/// the tank's volume falls as a square and the generator it feeds gains
/// quadratically. The generator needs 5 more than it holds; the tank of 9
/// gives that only if the refuel runs long enough (and never while the
/// tank is empty or the generator full).
#[test]
fn a_torricelli_tank_refuels_a_running_generator() {
    let domain = "
(define (domain tank)
  (:requirements :fluents :durative-actions :duration-inequalities :negative-preconditions)
  (:predicates (ran) (refueling))
  (:functions (tank) (fuel) (flow) (sqrtvol) (rtime) (capacity))
  (:durative-action generate
    :parameters ()
    :duration (= ?duration 100)
    :condition (over all (> (fuel) 0))
    :effect (and (decrease (fuel) (* #t 1)) (at end (ran))))
  (:durative-action refuel
    :parameters ()
    :duration (<= ?duration (/ (sqrtvol) (flow)))
    :condition (and (at start (not (refueling))) (over all (< (fuel) (capacity)))
                    (over all (> (tank) 0)))
    :effect (and (at start (refueling)) (at start (assign (rtime) 0))
                 (increase (rtime) (* #t 1))
                 (decrease (tank) (* #t (* (* 2 (flow)) (- (sqrtvol) (* (flow) (rtime))))))
                 (increase (fuel) (* #t (* (* 2 (flow)) (- (sqrtvol) (* (flow) (rtime))))))
                 (at end (assign (sqrtvol) 0)))))";
    let problem = "(define (problem p) (:domain tank)
      (:init (= (fuel) 95) (= (capacity) 100) (= (tank) 9) (= (sqrtvol) 3) (= (flow) 0.1)
             (= (rtime) 0))
      (:goal (ran)))";
    let plan = solve_valid(domain, problem);
    let (gs, _) = step(&plan, "generate");
    let (rs, rd) = step(&plan, "refuel");
    // Delivered 0.6 d - 0.01 d² must exceed 5: d > 10.
    assert!(rs > gs && rd > 10.0 && rd <= 30.0, "{plan}");
}

/// A rate that reads `?duration` of a fixed-length action, and a cubic
/// rate (`0.1 p²` with `p` rising at 1, as in SMTPlan's generator): the
/// heater (once) adds `2 · 3 · 3 = 18`; the pump (once) adds `0.1 · 10³ / 3 ≈ 33.3`.
#[test]
fn rates_reading_duration_and_a_square_are_integrated_exactly() {
    let domain = "
(define (domain heat)
  (:requirements :fluents :durative-actions :continuous-effects)
  (:predicates (heated) (pumped) (dry) (cold))
  (:functions (temp) (level) (p))
  (:durative-action heat
    :parameters ()
    :duration (= ?duration 3)
    :condition (at start (cold))
    :effect (and (at start (not (cold))) (increase (temp) (* #t (* 2 ?duration))) (at end (heated))))
  (:durative-action pump
    :parameters ()
    :duration (= ?duration 10)
    :condition (at start (dry))
    :effect (and (at start (not (dry))) (increase (p) (* #t 1)) (increase (level) (* #t (* 0.1 (* (p) (p)))))
                 (at end (pumped)))))";
    let problem = "(define (problem p) (:domain heat)
      (:init (dry) (cold) (= (temp) 0) (= (level) 0) (= (p) 0))
      (:goal (and (heated) (pumped) (>= (temp) 18) (>= (level) 33.3))))";
    solve_valid(domain, problem);
    // 33.4 is more than the pump gives: no plan.
    let greedy = problem.replace("33.3", "33.4");
    assert!(!matches!(
        plan_outcome(domain, &greedy),
        Ok(Outcome::Solved(_))
    ));
}

/// `x = x0 - 2t + t²/2` over a fixed 4 s: back at `x0` at the end, lowest
/// (`x0 - 2`) mid-way. With `x0 = 1.5` the invariant `x >= 0` fails only
/// inside the interval, so there is no plan; with `x0 = 2.5` there is.
#[test]
fn an_invariant_broken_only_mid_interval_by_a_quadratic_is_caught() {
    let domain = "
(define (domain dip)
  (:requirements :fluents :durative-actions :continuous-effects)
  (:predicates (done))
  (:functions (x) (y))
  (:durative-action dip
    :parameters ()
    :duration (= ?duration 4)
    :condition (over all (>= (x) 0))
    :effect (and (increase (y) (* #t 1)) (increase (x) (* #t (- (y) 2))) (at end (done)))))";
    let problem = |x0: f64| {
        format!("(define (problem p) (:domain dip) (:init (= (x) {x0}) (= (y) 0)) (:goal (done)))")
    };
    solve_valid(domain, &problem(2.5));
    assert!(!matches!(
        plan_outcome(domain, &problem(1.5)),
        Ok(Outcome::Solved(_))
    ));
}

/// Change that is not polynomial is refused by name: a rate divided by a
/// changing value (rational, as the powered descent's thrust over a
/// falling mass).
#[test]
fn rational_continuous_change_is_refused_by_name() {
    let domain = "
(define (domain burn)
  (:requirements :fluents :durative-actions :continuous-effects)
  (:predicates (done))
  (:functions (v) (m))
  (:durative-action burn
    :parameters ()
    :duration (= ?duration 2)
    :effect (and (decrease (m) (* #t 1)) (increase (v) (* #t (/ 10 (m)))) (at end (done)))))";
    let problem = "(define (problem p) (:domain burn)
      (:init (= (v) 0) (= (m) 10)) (:goal (done)))";
    match plan_outcome(domain, problem) {
        Err(SearchError::Unsupported(what)) => assert!(what.contains("rational"), "{what}"),
        other => panic!("not refused: {other:?}"),
    }
}

/// A tank drained at a rate rising 0.04 per second is empty exactly at
/// 50 s (`50 - 0.02 t²`): the drain ends a tick before, not on the root,
/// where VAL's root finding sees `>= 0` fail by rounding.
#[test]
fn an_end_is_never_placed_on_a_condition_boundary() {
    let domain = "
(define (domain drain)
  (:requirements :fluents :durative-actions :continuous-effects :duration-inequalities)
  (:predicates (drained))
  (:functions (tank) (rate))
  (:durative-action drain
    :parameters ()
    :duration (<= ?duration 100)
    :condition (over all (>= (tank) 0))
    :effect (and (increase (rate) (* #t 0.04)) (decrease (tank) (* #t (rate)))
                 (at end (drained)))))";
    let problem = "(define (problem p) (:domain drain)
      (:init (= (tank) 50) (= (rate) 0)) (:goal (and (drained) (<= (tank) 0.01))))";
    let plan = solve_valid(domain, problem);
    let (_, duration) = step(&plan, "drain");
    assert!(duration < 50.0 && duration > 49.99, "{plan}");
}

/// A refuel pouring `0.02 t²` (rate rising 0.04 per second) into a
/// generator that starts full and drains 1 per second: started at once,
/// the generator's capacity stops it after 50 s with 50 of the 100 the
/// generator needs. It pours the whole tank only when started at least
/// about 29.3 s after the generator (and at most 87.5 s, or the generator
/// runs dry first): the start is placed late.
#[test]
fn a_refuel_starts_late_enough_to_pour_the_whole_tank() {
    let domain = "
(define (domain late)
  (:requirements :fluents :durative-actions :continuous-effects :duration-inequalities
                 :negative-preconditions)
  (:predicates (generating) (ran) (used))
  (:functions (fuel) (capacity) (tank) (rate))
  (:durative-action generate
    :parameters ()
    :duration (= ?duration 200)
    :condition (and (at start (not (generating))) (over all (>= (fuel) 0)))
    :effect (and (at start (generating)) (decrease (fuel) (* #t 1))
                 (at end (not (generating))) (at end (ran))))
  (:durative-action refuel
    :parameters ()
    :duration (<= ?duration 100)
    :condition (and (at start (generating)) (at start (not (used)))
                    (over all (<= (fuel) (capacity))) (over all (>= (tank) 0))
                    (at end (not (ran))))
    :effect (and (at start (used)) (at start (assign (rate) 0))
                 (increase (rate) (* #t 0.04))
                 (increase (fuel) (* #t (rate))) (decrease (tank) (* #t (rate))))))";
    let problem = "(define (problem p) (:domain late)
      (:init (= (fuel) 100) (= (capacity) 100) (= (tank) 100.1) (= (rate) 0))
      (:goal (ran)))";
    let plan = solve_valid(domain, problem);
    let (gs, _) = step(&plan, "generate");
    let (rs, rd) = step(&plan, "refuel");
    assert!(rs - gs >= 29.2 && rs - gs <= 87.5, "{plan}");
    // 0.02 d² ≥ 100 and ≤ 100.1.
    assert!((70.71..=70.75).contains(&rd), "{plan}");
}
