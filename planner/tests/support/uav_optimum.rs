//! An exact reference solver for UAV search-and-tracking missions
//! (`domains/uav/domain.pddl`, as `tplan gen uav` writes them), for
//! measuring how close the planner gets to the optimum.
//!
//! The model, read from the problem's AST: the UAV is at one waypoint; it
//! flies between waypoints (`(distance a b)` seconds) and flies patterns
//! (`(timeFor p)` seconds from `beginAt` to `endAt`). A pattern's end must
//! fall while `(active p)` holds, and adds the value `(rewardOf p)` has at
//! that instant (set by timed initial fluents). Everything is sequential,
//! because every action deletes `(at ?from)` at its start. Times are in the
//! planner's ticks (1/1000 s) with its separation ε = 1 tick: an action
//! starts ε after the previous one ends, and a pattern's end is at least ε
//! away from every timed literal or fluent of that pattern (ending ε after a
//! reward step reads the new value).
//!
//! The search is a label-setting dynamic programme over (waypoint, ready
//! time): labels are taken in order of ready time, and a label is dropped
//! when an earlier one at the same waypoint already had at least its reward
//! (waiting is free, so earlier with more dominates). From a label, each
//! pattern is tried with every end time that can matter: the earliest end
//! in each interval where the pattern's window is open and its reward is
//! constant (later ends in the same interval only lose time). Flying to a
//! waypoint is only worth it to begin a pattern there (direct flights are
//! never slower than a detour, since flight times are rounded up), and
//! patterns worth nothing are never worth flying (a flight between the same
//! waypoints is as fast). An upper bound (remaining horizon filled at the
//! best reward per second of any pattern) prunes labels that cannot beat
//! the best reward found, so the result is the exact optimum of the model.

#![allow(dead_code)]

use pddl::ast::{InitElem, InitKind, Problem, Term, TypeRef};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

/// Ticks per second and the separation, as in `planner::schedule`.
pub const TICKS: i64 = 1000;
pub const EPS: i64 = 1;

/// A pattern of the mission.
#[derive(Clone, Debug)]
pub struct Pattern {
    pub name: String,
    /// The domain's action for it (`doSpiral`, ...).
    pub action: &'static str,
    pub entry: usize,
    pub exit: usize,
    /// Flight time in ticks.
    pub duration: i64,
    /// When its end may fall and what it then reads: `(first, last, value)`
    /// end ticks (inclusive), sorted, non-overlapping, positive values only.
    pub segments: Vec<(i64, i64, f64)>,
}

/// A UAV mission as the exact solver sees it.
#[derive(Clone, Debug)]
pub struct Mission {
    pub waypoints: Vec<String>,
    pub start: usize,
    /// Flight ticks between waypoints (`None`: no `distance` given).
    pub flight: Vec<Vec<Option<i64>>>,
    pub patterns: Vec<Pattern>,
}

/// One step of an optimal plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// `Some((from, start tick))` when a flight to the entry comes first.
    pub fly: Option<(usize, i64)>,
    pub pattern: usize,
    pub start: i64,
    pub value: f64,
}

/// The optimum and a plan reaching it.
#[derive(Clone, Debug)]
pub struct Optimum {
    pub reward: f64,
    pub steps: Vec<Step>,
    /// Labels expanded (a measure of the work).
    pub labels: u64,
}

fn ticks(seconds: f64) -> i64 {
    (seconds * TICKS as f64).round() as i64
}

fn const_name(t: &Term) -> Option<String> {
    match t {
        Term::Const(n) => Some(n.as_str().to_string()),
        _ => None,
    }
}

fn args(ts: &[Term]) -> Vec<String> {
    ts.iter().filter_map(const_name).collect()
}

/// Reads a UAV problem; `Err` names what does not fit the model.
pub fn read(problem: &Problem) -> Result<Mission, String> {
    let mut waypoints = Vec::new();
    let mut kinds: HashMap<String, &'static str> = HashMap::new();
    for t in &problem.objects {
        let ty = match &t.ty {
            Some(TypeRef::Single(n)) => n.as_str(),
            _ => return Err(format!("object {} has no single type", t.name.as_str())),
        };
        let name = t.name.as_str().to_string();
        let action = match ty {
            "waypoint" => {
                waypoints.push(name);
                continue;
            }
            "spiral" => "doSpiral",
            "smalllawnmower" => "doSmallLawnmower",
            "largelawnmower" => "doLargeLawnmower",
            "patrol" => "doPatrol",
            other => return Err(format!("unknown type {other}")),
        };
        kinds.insert(name, action);
    }
    let wp = |n: &str| {
        waypoints
            .iter()
            .position(|w| w == n)
            .ok_or_else(|| format!("unknown waypoint {n}"))
    };
    let mut start = None;
    let mut flight = vec![vec![None; waypoints.len()]; waypoints.len()];
    #[derive(Default)]
    struct Raw {
        entry: Option<usize>,
        exit: Option<usize>,
        duration: Option<i64>,
        reward0: f64,
        steps: Vec<(i64, f64)>,
        active0: bool,
        toggles: Vec<(i64, bool)>,
    }
    let mut raw: HashMap<String, Raw> = HashMap::new();
    for el in &problem.init {
        match &el.kind {
            InitKind::Atom(a) => {
                let xs = args(&a.args);
                match (a.pred.as_str(), xs.as_slice()) {
                    ("at", [w]) => start = Some(wp(w)?),
                    ("beginat", [w, p]) => raw.entry(p.clone()).or_default().entry = Some(wp(w)?),
                    ("endat", [w, p]) => raw.entry(p.clone()).or_default().exit = Some(wp(w)?),
                    ("active", [p]) => raw.entry(p.clone()).or_default().active0 = true,
                    (other, _) => return Err(format!("unexpected fact {other}")),
                }
            }
            InitKind::NumAssign(f, v) => {
                let xs = args(&f.args);
                match (f.func.as_str(), xs.as_slice()) {
                    ("reward", []) => {}
                    ("timefor", [p]) => {
                        raw.entry(p.clone()).or_default().duration = Some(ticks(*v))
                    }
                    ("rewardof", [p]) => raw.entry(p.clone()).or_default().reward0 = *v,
                    ("distance", [a, b]) => flight[wp(a)?][wp(b)?] = Some(ticks(*v)),
                    (other, _) => return Err(format!("unexpected function {other}")),
                }
            }
            InitKind::At(t, inner) => timed(&mut raw, ticks(*t), inner)?,
            _ => return Err("unexpected initial element".into()),
        }
    }
    fn timed(raw: &mut HashMap<String, Raw>, t: i64, el: &InitElem) -> Result<(), String> {
        match &el.kind {
            InitKind::Atom(a) if a.pred.as_str() == "active" => {
                let p = args(&a.args).pop().ok_or("active without pattern")?;
                raw.entry(p).or_default().toggles.push((t, true));
            }
            InitKind::NotAtom(a) if a.pred.as_str() == "active" => {
                let p = args(&a.args).pop().ok_or("active without pattern")?;
                raw.entry(p).or_default().toggles.push((t, false));
            }
            InitKind::NumAssign(f, v) if f.func.as_str() == "rewardof" => {
                let p = args(&f.args).pop().ok_or("rewardOf without pattern")?;
                raw.entry(p).or_default().steps.push((t, *v));
            }
            _ => return Err("unexpected timed initial element".into()),
        }
        Ok(())
    }
    let mut names: Vec<&String> = raw.keys().collect();
    names.sort();
    let mut patterns = Vec::new();
    for name in names {
        let r = &raw[name];
        let action = *kinds
            .get(name)
            .ok_or_else(|| format!("{name} is not a pattern"))?;
        let (Some(entry), Some(exit), Some(duration)) = (r.entry, r.exit, r.duration) else {
            return Err(format!("{name}: entry, exit or duration missing"));
        };
        patterns.push(Pattern {
            name: name.clone(),
            action,
            entry,
            exit,
            duration,
            segments: segments(r.reward0, &r.steps, r.active0, &r.toggles),
        });
    }
    Ok(Mission {
        waypoints,
        start: start.ok_or("no (at ...) in the initial state")?,
        flight,
        patterns,
    })
}

/// The end-time intervals with constant reward inside the window, keeping
/// ε away from every timed change of the pattern.
fn segments(
    reward0: f64,
    steps: &[(i64, f64)],
    active0: bool,
    toggles: &[(i64, bool)],
) -> Vec<(i64, i64, f64)> {
    let mut changes: Vec<i64> = steps.iter().map(|s| s.0).collect();
    changes.extend(toggles.iter().map(|t| t.0));
    changes.sort_unstable();
    changes.dedup();
    // Piecewise over the open intervals between consecutive changes.
    let mut bounds = vec![i64::MIN / 4];
    bounds.extend(&changes);
    bounds.push(i64::MAX / 4);
    let value_at = |t: i64| {
        let mut v = reward0;
        let mut sorted = steps.to_vec();
        sorted.sort_by_key(|s| s.0);
        for &(at, val) in &sorted {
            if at <= t {
                v = val;
            }
        }
        v
    };
    let active_at = |t: i64| {
        let mut a = active0;
        let mut sorted = toggles.to_vec();
        sorted.sort_by_key(|s| s.0);
        for &(at, on) in &sorted {
            if at <= t {
                a = on;
            }
        }
        a
    };
    let mut out = Vec::new();
    for w in bounds.windows(2) {
        let (lo, hi) = (w[0] + EPS, w[1] - EPS);
        if lo > hi || lo < 0 {
            continue;
        }
        let (v, on) = (value_at(lo), active_at(lo));
        if on && v > 0.0 {
            out.push((lo, hi, v));
        }
    }
    out
}

#[derive(Clone, Debug)]
struct Label {
    at: usize,
    ready: i64,
    reward: f64,
    parent: Option<usize>,
    step: Option<Step>,
}

impl Mission {
    /// The largest end tick any pattern may have.
    fn horizon(&self) -> i64 {
        self.patterns
            .iter()
            .filter_map(|p| p.segments.last().map(|s| s.1))
            .max()
            .unwrap_or(0)
    }

    /// The best reward per tick any pattern offers (for the bound).
    fn best_rate(&self) -> f64 {
        self.patterns
            .iter()
            .flat_map(|p| p.segments.iter().map(move |s| s.2 / p.duration as f64))
            .fold(0.0, f64::max)
    }

    /// Solves to optimality; `max_labels` caps the work (`None` when hit).
    pub fn solve(&self, max_labels: u64) -> Option<Optimum> {
        let horizon = self.horizon();
        let rate = self.best_rate();
        // Upper bound on what can still be added from a ready time: every
        // tick left filled at the best rate, rounded up to whole patterns
        // is not needed for soundness.
        let bound = |ready: i64| rate * (horizon - ready).max(0) as f64;
        let mut labels: Vec<Label> = vec![Label {
            at: self.start,
            ready: 0,
            reward: 0.0,
            parent: None,
            step: None,
        }];
        let mut queue = BinaryHeap::new();
        // (ready, reward descending via ordered bits, id)
        let key = |l: &Label, id: usize| Reverse((l.ready, Reverse(ordered(l.reward)), id));
        queue.push(key(&labels[0], 0));
        let mut best_at = vec![f64::NEG_INFINITY; self.waypoints.len()];
        let mut best = (0.0f64, None::<usize>);
        let mut expanded = 0u64;
        while let Some(Reverse((_, _, id))) = queue.pop() {
            let label = labels[id].clone();
            if label.reward <= best_at[label.at] + 1e-12 {
                continue;
            }
            best_at[label.at] = label.reward;
            if label.reward > best.0 + 1e-12 {
                best = (label.reward, Some(id));
            }
            if label.reward + bound(label.ready) <= best.0 + 1e-12 {
                continue;
            }
            expanded += 1;
            if expanded > max_labels {
                return None;
            }
            for (pi, p) in self.patterns.iter().enumerate() {
                let (fly, begin) = if label.at == p.entry {
                    (None, label.ready)
                } else {
                    let Some(f) = self.flight[label.at][p.entry] else {
                        continue;
                    };
                    (Some((label.at, label.ready)), label.ready + f + EPS)
                };
                let earliest_end = begin + p.duration;
                for &(lo, hi, value) in &p.segments {
                    let end = earliest_end.max(lo);
                    if end > hi {
                        continue;
                    }
                    let next = Label {
                        at: p.exit,
                        ready: end + EPS,
                        reward: label.reward + value,
                        parent: Some(id),
                        step: Some(Step {
                            fly,
                            pattern: pi,
                            start: end - p.duration,
                            value,
                        }),
                    };
                    if next.reward <= best_at[next.at] + 1e-12 {
                        continue;
                    }
                    let nid = labels.len();
                    queue.push(key(&next, nid));
                    labels.push(next);
                }
            }
        }
        let mut steps = Vec::new();
        let mut cur = best.1;
        while let Some(i) = cur {
            if let Some(s) = &labels[i].step {
                steps.push(s.clone());
            }
            cur = labels[i].parent;
        }
        steps.reverse();
        Some(Optimum {
            reward: best.0,
            steps,
            labels: expanded,
        })
    }

    /// The plan of `steps` in IPC format (times in seconds, 3 decimals).
    pub fn plan_text(&self, steps: &[Step]) -> String {
        let secs = |t: i64| format!("{}.{:03}", t / TICKS, t % TICKS);
        let mut out = String::new();
        for s in steps {
            let p = &self.patterns[s.pattern];
            if let Some((from, at)) = s.fly {
                let f = self.flight[from][p.entry].unwrap_or(0);
                out.push_str(&format!(
                    "{}: (fly {} {}) [{}]\n",
                    secs(at),
                    self.waypoints[from],
                    self.waypoints[p.entry],
                    secs(f)
                ));
            }
            out.push_str(&format!(
                "{}: ({} {} {} {}) [{}]\n",
                secs(s.start),
                p.action,
                self.waypoints[p.entry],
                self.waypoints[p.exit],
                p.name,
                secs(p.duration)
            ));
        }
        out
    }
}

/// A total order on non-negative finite rewards as integers.
fn ordered(x: f64) -> u64 {
    x.max(0.0).to_bits()
}
