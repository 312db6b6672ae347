//! PDDL+ plan validation: processes change fluents while their precondition
//! holds, events fire as soon as theirs becomes true (found exactly on the
//! polynomial trajectories), cascades and VAL's event rules. The expected
//! verdicts and times were checked with VAL (`Validate -t 0.001 -v`).

use pddl::FileId;
use validator::{validate_plan, FailureKind, Options, PlanReport, ValidateError};

fn run(
    domain: &str,
    problem: &str,
    plan: &str,
    verbose: bool,
) -> Result<PlanReport, ValidateError> {
    let d = pddl::parse::parse_domain(domain, FileId(0)).expect("domain parses");
    let p = pddl::parse::parse_problem(problem, FileId(1)).expect("problem parses");
    let plans = pddl::parse::parse_plans(plan, FileId(2)).expect("plan parses");
    let opts = Options {
        verbose_trace: verbose,
        ..Options::default()
    };
    validate_plan(&d, &p, &plans[0], &opts)
}

fn check(domain: &str, problem: &str, plan: &str) -> PlanReport {
    run(domain, problem, plan, false).expect("the validator judges this plan")
}

/// A ball falls under gravity (a process) and bounces (an event) when it
/// reaches the floor; it can be caught while it is at least 5 high.
const BALL: &str = "(define (domain ball)
  (:requirements :typing :fluents :time :negative-preconditions)
  (:predicates (held) (dropped))
  (:functions (height) (velocity) (bounces))
  (:action drop :parameters () :precondition (held) :effect (and (not (held)) (dropped)))
  (:action catch :parameters ()
    :precondition (and (dropped) (>= (height) 5))
    :effect (and (held) (not (dropped)) (assign (velocity) 0)))
  (:process fall :parameters ()
    :precondition (dropped)
    :effect (and (increase (velocity) (* #t 9.8)) (decrease (height) (* #t (velocity)))))
  (:event bounce :parameters ()
    :precondition (and (dropped) (<= (height) 0) (> (velocity) 0))
    :effect (and (assign (velocity) (* -0.8 (velocity))) (increase (bounces) 1))))";

const BALL_P: &str = "(define (problem ball1) (:domain ball)
  (:init (held) (= (height) 10) (= (velocity) 0) (= (bounces) 0))
  (:goal (and (held) (>= (bounces) 1))))";

#[test]
fn falling_ball_bounces_and_is_caught_on_the_way_up() {
    let r = run(BALL, BALL_P, "0.5: (drop)\n3.0: (catch)\n", true).expect("judged");
    assert!(r.is_valid(), "{:?}", r.failure);
    // VAL: the bounce fires at 0.5 + sqrt(20/9.8) = 1.928571429.
    let bounce = r
        .trace
        .iter()
        .find(|h| h.events.iter().any(|e| e.contains("(bounce)")))
        .expect("the bounce event fired");
    assert!(
        (bounce.time - (0.5 + (20.0f64 / 9.8).sqrt())).abs() < 1e-9,
        "{}",
        bounce.time
    );
    assert_eq!(r.value, Some(2.0), "VAL's value: the plan's length");
}

#[test]
fn catching_after_the_ball_fell_again_fails_at_its_time() {
    // VAL: "(catch) has an unsatisfied precondition at time 4.5 (height = 2.16)".
    let r = check(BALL, BALL_P, "0.5: (drop)\n4.5: (catch)\n");
    let f = r.failure.expect("invalid");
    assert_eq!(f.kind, FailureKind::Precondition);
    assert_eq!(f.time, Some(4.5));
    assert_eq!(f.steps, vec![2]);
}

#[test]
fn the_bounce_must_fire_for_the_goal() {
    // Caught before it reached the floor: no bounce, so the goal fails (VAL agrees).
    let r = check(BALL, BALL_P, "0.5: (drop)\n1.0: (catch)\n");
    assert_eq!(r.failure.expect("invalid").kind, FailureKind::Goal);
    // Not caught at all.
    let r = check(BALL, BALL_P, "0.5: (drop)\n");
    assert_eq!(r.failure.expect("invalid").kind, FailureKind::Goal);
}

/// A tank filled by a pump (a process while the pump is on); it spills (an
/// event) when the level reaches the capacity, which makes the goal false.
const TANK: &str = "(define (domain tank)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (pumping) (clean) (full-enough) (reported))
  (:functions (level) (capacity) (flow))
  (:action pump-on :parameters () :precondition (not (pumping)) :effect (pumping))
  (:action pump-off :parameters () :precondition (pumping) :effect (not (pumping)))
  (:process fill :parameters ()
    :precondition (pumping)
    :effect (and (increase (flow) (* #t 1)) (increase (level) (* #t (flow)))))
  (:event spill :parameters ()
    :precondition (and (clean) (>= (level) (capacity)))
    :effect (and (not (clean)) (assign (level) (capacity)))))";

const TANK_P: &str = "(define (problem t1) (:domain tank)
  (:init (clean) (= (level) 0) (= (capacity) 50) (= (flow) 0))
  (:goal (and (clean) (>= (level) 40) (not (pumping)))))";

#[test]
fn pumping_long_enough_but_not_too_long_is_valid() {
    // level(τ) = τ²/2: 40 at 8.944, 50 at 10.
    let r = check(TANK, TANK_P, "0: (pump-on)\n9.5: (pump-off)\n");
    assert!(r.is_valid(), "{:?}", r.failure);
    let r = check(TANK, TANK_P, "0: (pump-on)\n8.5: (pump-off)\n");
    assert_eq!(r.failure.expect("too short").kind, FailureKind::Goal);
}

#[test]
fn an_event_that_spills_the_tank_makes_the_goal_false() {
    let r = run(TANK, TANK_P, "0: (pump-on)\n11: (pump-off)\n", true).expect("judged");
    let f = r.failure.clone().expect("the spill makes the plan invalid");
    assert_eq!(f.kind, FailureKind::Goal);
    let spill = r
        .trace
        .iter()
        .find(|h| h.events.iter().any(|e| e.contains("(spill)")))
        .expect("the spill fired");
    assert!((spill.time - 10.0).abs() < 1e-9, "spill at {}", spill.time);
}

#[test]
fn an_event_must_falsify_its_own_precondition() {
    let d = TANK.replace(
        "(and (not (clean)) (assign (level) (capacity)))",
        "(and (assign (level) (capacity)))",
    );
    let r = check(&d, TANK_P, "0: (pump-on)\n11: (pump-off)\n");
    let f = r.failure.expect("invalid");
    assert_eq!(f.kind, FailureKind::Event);
    assert!(f.message.contains("does not falsify"), "{}", f.message);
    assert!((f.time.expect("timed") - 10.0).abs() < 1e-9);
}

#[test]
fn an_event_enabled_in_the_initial_state_is_refused_as_val_does() {
    let p = TANK_P.replace("(= (level) 0)", "(= (level) 60)");
    let r = check(TANK, &p, "0: (pump-on)\n1: (pump-off)\n");
    let f = r.failure.expect("invalid");
    assert_eq!(f.kind, FailureKind::Event);
    assert!(f.message.contains("initial state"), "{}", f.message);
}

#[test]
fn a_discrete_event_cascade_fires_after_an_action() {
    // pump-off enables `settle`, whose effect enables `report`: a cascade of
    // single events at one time point. The PDDL+ semantics fires both; VAL
    // fires only `settle` here (see docs/semantics.md, "Where tplan and VAL
    // differ").
    let d = TANK.replace(
        "(:event spill",
        "(:event settle :parameters () :precondition (and (not (pumping)) (not (full-enough)) (>= (level) 1))
    :effect (full-enough))
  (:event report :parameters () :precondition (and (full-enough) (clean) (not (reported)))
    :effect (reported))
  (:event spill",
    );
    let p = TANK_P.replace("(not (pumping))", "(not (pumping)) (reported)");
    let r = check(&d, &p, "0: (pump-on)\n9.5: (pump-off)\n");
    assert!(r.is_valid(), "{:?}", r.failure);
}

#[test]
fn plans_name_actions_only() {
    let r = check(TANK, TANK_P, "0: (pump-on)\n5: (fill)\n");
    assert_eq!(r.failure.expect("invalid").kind, FailureKind::UnknownAction);
}

#[test]
fn a_process_active_in_the_initial_state_runs_before_the_first_action() {
    // A leak drains the tank from time 0; `check` needs at least 5 left.
    let d = "(define (domain leak) (:requirements :fluents :time)
      (:predicates (checked))
      (:functions (level))
      (:action check :parameters () :precondition (>= (level) 5) :effect (checked))
      (:process leak :parameters () :precondition (> (level) 0)
        :effect (decrease (level) (* #t 2))))";
    let p = "(define (problem l) (:domain leak) (:init (= (level) 10)) (:goal (checked)))";
    assert!(check(d, p, "2: (check)\n").is_valid());
    let f = check(d, p, "3: (check)\n")
        .failure
        .expect("level is 4 at 3");
    assert_eq!(f.kind, FailureKind::Precondition);
    assert_eq!(f.time, Some(3.0));
}

#[test]
fn a_ball_bouncing_to_rest_stops_at_the_limit_point_not_in_a_loop() {
    // Each bounce keeps 0.8 of the speed: infinitely many bounces before
    // 0.5 + 9·√(20/9.8) ≈ 13.357 s (Zeno). Close to that point the speed is
    // within the comparison tolerance of 0, so the bounce no longer
    // falsifies `(> (velocity) 0)` and the plan fails there, by VAL's rule,
    // instead of looping (a hard limit of 10,000 event happenings between
    // two plan happenings stands behind it).
    let p = BALL_P.replace("(and (held) (>= (bounces) 1))", "(>= (bounces) 1)");
    let d = BALL.replace(
        "(:action catch",
        "(:action look :parameters () :precondition (and) :effect (and))\n  (:action catch",
    );
    let r = check(&d, &p, "0.5: (drop)\n20: (look)\n");
    let f = r.failure.expect("invalid");
    assert_eq!(f.kind, FailureKind::Event);
    let t = f.time.expect("timed");
    assert!(t > 13.0 && t < 0.5 + 9.0 * (20.0f64 / 9.8).sqrt(), "{t}");
}

/// Unified Planning's `boiling_water` example, as UP's `PDDLWriter` writes it.
const BOILING: &str = "(define (domain boiling_water-domain)
 (:requirements :strips :negative-preconditions :numeric-fluents :continuous-effects :time)
 (:predicates 
             (boiler_on)
             (chimney_vent_open)
 )
 (:functions 
             (temperature)
             (water_level)
 )
 (:action turn_on_boiler
  :parameters ()
  :precondition (and (not (boiler_on)))
  :effect (and (boiler_on)))
 (:process water_heating
  :parameters ()
  :precondition (and (boiler_on) (<= (temperature) 100))
  :effect (and (increase (temperature) (* #t 1 ))))
 (:process water_boiling
  :parameters ()
  :precondition (and (boiler_on) (<= 100 (temperature)))
  :effect (and (decrease (water_level) (* #t 1 ))))
 (:event open_chimney_vent_auto
  :parameters ()
  :precondition (and (not (chimney_vent_open)) (<= 100 (temperature)))
  :effect (and (chimney_vent_open)))
 (:event turn_off_boiler_auto
  :parameters ()
  :precondition (and (<= (water_level) 0) (boiler_on))
  :effect (and (not (boiler_on))))
)";

const BOILING_P: &str = "(define (problem boiling_water-problem)
 (:domain boiling_water-domain)
 (:init
              (= (temperature) 20)
              (= (water_level) 10)
 )
 (:goal (and 
           (not (boiler_on))
           (chimney_vent_open)
           (<= (water_level) 2)
        )
 )
)";

#[test]
fn up_boiling_water_example_matches_val() {
    // VAL: the vent opens at 80, the boiler turns itself off at 90 and again
    // at 95 right after the plan turns it on: valid. Without the second step
    // the plan ends at 0, before anything boils: the goal fails.
    let r = run(
        BOILING,
        BOILING_P,
        "0: (turn_on_boiler)\n95: (turn_on_boiler)\n",
        true,
    )
    .expect("judged");
    assert!(r.is_valid(), "{:?}", r.failure);
    let times: Vec<f64> = r
        .trace
        .iter()
        .filter(|h| h.events.iter().any(|e| e.starts_with("event")))
        .map(|h| h.time)
        .collect();
    assert_eq!(times, vec![80.0, 90.0, 95.0]);
    let r = check(BOILING, BOILING_P, "0: (turn_on_boiler)\n");
    assert_eq!(r.failure.expect("invalid").kind, FailureKind::Goal);
}
