//! A generated "chain" domain for property tests and benches: step k needs
//! `(done n_k)`, which step k-1 adds at its end; so every step is supported
//! by the end of the one before it.

/// The domain text.
pub const DOMAIN: &str = "(define (domain chain)
  (:requirements :typing :durative-actions :numeric-fluents :duration-inequalities)
  (:types node)
  (:predicates (done ?n - node) (next ?a ?b - node))
  (:functions (walked))
  (:durative-action step
    :parameters (?a ?b - node)
    :duration (and (>= ?duration 0.01) (<= ?duration 100))
    :condition (and (at start (done ?a)) (at start (next ?a ?b)) (over all (done ?a)))
    :effect (and (at end (done ?b)) (at end (increase (walked) 1)))))";

/// A problem with nodes `n0 .. nN`.
pub fn problem(n: usize) -> String {
    let mut s = String::from("(define (problem chain-p) (:domain chain) (:objects");
    for i in 0..=n {
        s.push_str(&format!(" n{i}"));
    }
    s.push_str(" - node) (:init (done n0) (= (walked) 0)");
    for i in 0..n {
        s.push_str(&format!(" (next n{i} n{})", i + 1));
    }
    s.push_str(&format!(
        ") (:goal (and (done n{n}))) (:metric minimize (total-time)))"
    ));
    s
}

/// A plan: step k starts at `starts[k]` and lasts `durations[k]`.
pub fn plan(starts: &[f64], durations: &[f64]) -> String {
    let mut s = String::new();
    for (k, (t, d)) in starts.iter().zip(durations).enumerate() {
        s.push_str(&format!("{t:.4}: (step n{k} n{})  [{d:.4}]\n", k + 1));
    }
    s
}

/// Start times of the valid plan: each step starts `gap` after the previous ends.
pub fn valid_starts(durations: &[f64], gap: f64) -> Vec<f64> {
    let mut t = 0.0;
    let mut out = Vec::with_capacity(durations.len());
    for d in durations {
        out.push(t);
        t += d + gap;
    }
    out
}
