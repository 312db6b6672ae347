//! The no-moving-targets rule: events of one happening must not interfere.
//!
//! Two different events of a happening are mutex when one changes (adds,
//! deletes, updates) something the other reads (condition, `when` condition,
//! right-hand side), when one adds what the other deletes, or when both update
//! a fluent and not both updates are additive (`increase`/`decrease` commute).

use crate::effects::EffBuf;
use crate::eval::Reads;
use crate::exec::{step_numbers, Exec, Stop, R};
use crate::happening::{Event, EventKind};
use crate::report::{Failure, FailureKind};
use crate::text::{num, time};
use pddl::ast::AssignOp;
use rustc_hash::FxHashMap;

fn additive(op: AssignOp) -> bool {
    matches!(op, AssignOp::Increase | AssignOp::Decrease)
}

/// Checks a happening; the first interference found is the failure.
pub fn check(
    ex: &Exec<'_, '_>,
    events: &[Event],
    bufs: &[EffBuf],
    reads: &[Reads],
    t: f64,
) -> R<()> {
    // atom -> events reading it
    let mut atom_readers: FxHashMap<u32, Vec<usize>> = FxHashMap::default();
    let mut fluent_readers: FxHashMap<u32, Vec<usize>> = FxHashMap::default();
    for (k, r) in reads.iter().enumerate() {
        for a in &r.atoms {
            let v = atom_readers.entry(a.0).or_default();
            if v.last() != Some(&k) {
                v.push(k);
            }
        }
        for f in &r.fluents {
            let v = fluent_readers.entry(f.0).or_default();
            if v.last() != Some(&k) {
                v.push(k);
            }
        }
    }
    // atom -> (event, is_add) writers
    let mut atom_writers: FxHashMap<u32, Vec<(usize, bool)>> = FxHashMap::default();
    let mut fluent_writers: FxHashMap<u32, Vec<(usize, AssignOp)>> = FxHashMap::default();
    for (k, b) in bufs.iter().enumerate() {
        for a in &b.adds {
            atom_writers.entry(a.0).or_default().push((k, true));
        }
        for a in &b.dels {
            atom_writers.entry(a.0).or_default().push((k, false));
        }
        for u in &b.nums {
            fluent_writers
                .entry(u.fluent.0)
                .or_default()
                .push((k, u.op));
        }
    }
    let mut keys: Vec<&u32> = atom_writers.keys().collect();
    keys.sort();
    for a in keys {
        let ws = &atom_writers[a];
        let text = ex.w.atom_text(crate::world::AtomId(*a));
        for &(k, add) in ws {
            if let Some(rs) = atom_readers.get(a) {
                if let Some(&r) = rs.iter().find(|&&r| r != k) {
                    let verb = if add { "adds" } else { "deletes" };
                    return Err(fail(
                        ex,
                        events,
                        k,
                        r,
                        t,
                        format!(
                            "{} {verb} {text}, which {} reads",
                            ex.event_text(&events[k]),
                            ex.event_text(&events[r])
                        ),
                    ));
                }
            }
            if let Some(&(k2, _)) = ws.iter().find(|&&(k2, add2)| k2 != k && add2 != add) {
                return Err(fail(
                    ex,
                    events,
                    k,
                    k2,
                    t,
                    format!(
                        "{} {} {text} and {} {} it",
                        ex.event_text(&events[k]),
                        if add { "adds" } else { "deletes" },
                        ex.event_text(&events[k2]),
                        if add { "deletes" } else { "adds" }
                    ),
                ));
            }
        }
    }
    let mut keys: Vec<&u32> = fluent_writers.keys().collect();
    keys.sort();
    for f in keys {
        let ws = &fluent_writers[f];
        let text = ex.w.fluent_text(crate::world::FluentId(*f));
        for &(k, op) in ws {
            if let Some(rs) = fluent_readers.get(f) {
                if let Some(&r) = rs.iter().find(|&&r| r != k) {
                    return Err(fail(
                        ex,
                        events,
                        k,
                        r,
                        t,
                        format!(
                            "{} updates {text} ({}), which {} reads",
                            ex.event_text(&events[k]),
                            op.keyword(),
                            ex.event_text(&events[r])
                        ),
                    ));
                }
            }
            if let Some(&(k2, op2)) = ws
                .iter()
                .find(|&&(k2, op2)| k2 != k && !(additive(op) && additive(op2)))
            {
                return Err(fail(
                    ex,
                    events,
                    k,
                    k2,
                    t,
                    format!(
                        "{} ({}) and {} ({}) both update {text}",
                        ex.event_text(&events[k]),
                        op.keyword(),
                        ex.event_text(&events[k2]),
                        op2.keyword()
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn fail(ex: &Exec<'_, '_>, events: &[Event], a: usize, b: usize, t: f64, why: String) -> Stop {
    let (ea, eb) = (events[a], events[b]);
    let tol = ex.opts.tolerance;
    let gap = (ea.time - eb.time).abs();
    let mut details = vec![why];
    details.push(format!(
        "{} is at {} and {} at {}: with tolerance {} events within {} of each other form one happening",
        ex.event_text(&ea),
        time(ea.time),
        ex.event_text(&eb),
        time(eb.time),
        num(tol),
        num(tol / 10.0)
    ));
    let mut advice = Vec::new();
    let (first, second) = if ea.time <= eb.time {
        (ea, eb)
    } else {
        (eb, ea)
    };
    if second.kind != EventKind::Timed {
        let what = match second.kind {
            EventKind::End => format!("end step {} (change its duration)", second.index + 1),
            _ => format!("move step {}", second.index + 1),
        };
        advice.push(format!(
            "separate them: {what} to {} or later ({} after the other)",
            time(first.time + tol),
            num(tol)
        ));
    }
    if gap > 0.0 {
        advice.push(format!(
            "they are {} apart: a tolerance below {} would make them separate happenings",
            num(gap),
            num(gap * 10.0)
        ));
    }
    Stop::Fail(Box::new(Failure {
        kind: FailureKind::Mutex,
        time: Some(t),
        steps: step_numbers(&[ea, eb]),
        message: format!(
            "mutex violation at {}: {} and {} interfere",
            time(t),
            ex.event_text(&ea),
            ex.event_text(&eb)
        ),
        details,
        advice,
    }))
}
