//! Deordering: the partial order a plan's causal structure needs, and the
//! linearisation of its earliest schedule.
//!
//! For every fact and numeric variable the happenings that touch it, in
//! plan order, form *blocks* of writers that may happen in any order among
//! themselves: consecutive steps setting a fact the same way, or
//! consecutive additive updates (`increase`/`decrease`) of a variable with
//! no reader in between. A writer whose effect is conditional, or a
//! non-additive numeric update, is a block of its own. Blocks stay in plan
//! order (every writer of a block ε before every writer of the next, via a
//! boundary node). A condition `f` (or `not f`) is supported by the first
//! writer of the block it follows when that block sets `f` so (or by the
//! initial state), and must come ε before the next block; any other read
//! (a numeric condition, a complex formula, a value an effect reads) comes
//! after every writer of the block it follows, before the next one, and
//! ends the block. Durations keep their lengths and timed events their
//! times. Nothing here has to be exact: the linearisation is replayed
//! ([`super::replay`]), which checks it.

use super::replay::{Happening, Kind};
use crate::schedule::{Ticks, EPSILON};
use crate::search::eval::Touch;
use crate::search::snap::SnapTouch;
use crate::search::successor::Successors;
use crate::task::{AssignOp, Condition, Effects, Task};
use rustc_hash::FxHashMap;

/// What a happening needs of a fact or variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Need {
    True,
    False,
    /// The value as the plan had it (numeric reads, complex conditions).
    Exact,
}

/// How a happening writes a fact or variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Write {
    True,
    False,
    /// `increase`/`decrease`: commutes with others of its kind.
    Additive,
    /// A conditional or non-additive write.
    Other,
}

/// A fact (`Fact`) or variable (`Var`) key.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Item {
    Fact(u32),
    Var(u32),
}

/// One access of a happening to an item.
enum Access {
    Read(Need),
    Write(Write),
}

/// `t[to] >= t[from] + weight` over happening nodes `0..n` and boundaries.
struct Graph {
    nodes: usize,
    edges: Vec<(usize, usize, Ticks)>,
}

impl Graph {
    fn node(&mut self) -> usize {
        self.nodes += 1;
        self.nodes - 1
    }

    fn edge(&mut self, from: usize, to: usize, weight: Ticks) {
        if from != to {
            self.edges.push((from, to, weight));
        }
    }

    /// The earliest times (longest paths from 0 with every node `>= 0`);
    /// `None` when inconsistent (a positive cycle, or node 0 raised).
    fn earliest(&self) -> Option<Vec<Ticks>> {
        let mut t = vec![0 as Ticks; self.nodes];
        for _ in 0..=self.nodes {
            let mut changed = false;
            for &(a, b, w) in &self.edges {
                let candidate = t[a].saturating_add(w);
                if candidate > t[b] {
                    if b == 0 {
                        return None;
                    }
                    t[b] = candidate;
                    changed = true;
                }
            }
            if !changed {
                return Some(t);
            }
        }
        None
    }
}

/// A block of writers of one item.
struct Block {
    write: Write,
    writers: Vec<usize>,
    /// Readers that must come before the next block.
    pending: Vec<usize>,
    /// Readers that are also this block's first writer: before later joiners.
    leaders: Vec<usize>,
    /// The boundary node before this block (none for the first).
    boundary: Option<usize>,
    /// A read ended it: the next writer starts a new block.
    closed: bool,
}

/// Per item: the current block (`None`: still the initial value) and the
/// readers of the initial value.
#[derive(Default)]
struct Track {
    block: Option<Block>,
    init_pending: Vec<usize>,
}

/// The happenings of `seq` (a plan's, in time order) at the earliest times
/// of their deordered schedule, sorted by those times; `None` when that
/// schedule is inconsistent.
pub fn linearisation(succ: &Successors<'_>, seq: &[Happening]) -> Option<Vec<Happening>> {
    let mut graph = Graph {
        nodes: seq.len() + 1,
        edges: Vec::new(),
    };
    let node = |i: usize| i + 1;
    let mut tracks: FxHashMap<Item, Track> = FxHashMap::default();
    let mut open_starts: FxHashMap<u32, usize> = FxHashMap::default();
    for (i, h) in seq.iter().enumerate() {
        match h.kind {
            Kind::Start(_) => {
                open_starts.insert(h.step, i);
            }
            Kind::End(_) => {
                let s = open_starts.remove(&h.step)?;
                let d = h.time - seq[s].time;
                graph.edge(node(s), node(i), d);
                graph.edge(node(i), node(s), -d);
            }
            Kind::Event(_) => {
                graph.edge(0, node(i), h.time);
                graph.edge(node(i), 0, -h.time);
            }
            Kind::Instant(_) => {}
        }
        for (item, access) in accesses(succ, h.kind) {
            let track = tracks.entry(item).or_default();
            match access {
                Access::Read(need) => read(&mut graph, track, node(i), need),
                Access::Write(w) => write(&mut graph, track, node(i), w),
            }
        }
    }
    let times = graph.earliest()?;
    let mut order: Vec<(Ticks, usize)> = (0..seq.len()).map(|i| (times[node(i)], i)).collect();
    order.sort_unstable();
    Some(
        order
            .into_iter()
            .map(|(time, i)| Happening { time, ..seq[i] })
            .collect(),
    )
}

fn read(graph: &mut Graph, track: &mut Track, at: usize, need: Need) {
    let Some(block) = track.block.as_mut() else {
        track.init_pending.push(at);
        return;
    };
    let supported = matches!(
        (need, block.write),
        (Need::True, Write::True) | (Need::False, Write::False)
    );
    if supported {
        if let Some(&first) = block.writers.first() {
            graph.edge(first, at, EPSILON);
        }
    } else {
        for &w in &block.writers {
            graph.edge(w, at, EPSILON);
        }
        block.closed = true;
    }
    if block.writers.contains(&at) {
        return;
    }
    block.pending.push(at);
}

fn write(graph: &mut Graph, track: &mut Track, at: usize, w: Write) {
    if let Some(block) = track.block.as_mut() {
        let joins = !block.closed && block.write == w && w != Write::Other;
        if joins {
            if let Some(b) = block.boundary {
                graph.edge(b, at, 0);
            }
            for &l in &block.leaders {
                graph.edge(l, at, EPSILON);
            }
            block.writers.push(at);
            return;
        }
    }
    let boundary = graph.node();
    let (writers, pending) = match track.block.take() {
        Some(b) => (b.writers, b.pending),
        None => (Vec::new(), std::mem::take(&mut track.init_pending)),
    };
    let mut leaders = Vec::new();
    for &p in &pending {
        if p == at {
            leaders.push(at);
        } else {
            graph.edge(p, boundary, EPSILON);
        }
    }
    for &x in &writers {
        graph.edge(x, boundary, EPSILON);
    }
    graph.edge(boundary, at, 0);
    track.block = Some(Block {
        write: w,
        writers: vec![at],
        pending: Vec::new(),
        leaders,
        boundary: Some(boundary),
        closed: false,
    });
}

/// The conditions, touch and effects of a happening.
fn parts<'t>(
    succ: &'t Successors<'_>,
    kind: Kind,
) -> Option<(Vec<&'t Condition>, &'t SnapTouch, &'t Effects)> {
    let task: &'t Task = succ.task();
    let table = &succ.table;
    Some(match kind {
        Kind::Instant(a) => {
            let act = task.actions.get(a.index())?;
            (
                vec![&act.start_cond],
                table.start.get(a.index())?,
                &act.start_eff,
            )
        }
        Kind::Start(a) => {
            let act = task.actions.get(a.index())?;
            (
                vec![&act.start_cond, &act.inv],
                table.start.get(a.index())?,
                &act.start_eff,
            )
        }
        Kind::End(a) => {
            let act = task.actions.get(a.index())?;
            (
                vec![&act.end_cond, &act.inv],
                table.end.get(a.index())?,
                &act.end_eff,
            )
        }
        Kind::Event(k) => {
            let ev = task.timeline.get(k as usize)?;
            (
                Vec::new(),
                &table.events.get(k as usize)?.touch,
                &ev.effects,
            )
        }
    })
}

/// What a happening reads (before) and writes, per item; reads first.
fn accesses(succ: &Successors<'_>, kind: Kind) -> Vec<(Item, Access)> {
    let task = succ.task();
    let Some((conds, touch, eff)) = parts(succ, kind) else {
        return Vec::new();
    };
    let basic = |f: &crate::task::FactId| task.facts.get(f.index()).is_some_and(|x| !x.derived);
    let mut needs: Vec<(u32, Need)> = Vec::new();
    for c in &conds {
        needs.extend(c.pos.iter().filter(|f| basic(f)).map(|f| (f.0, Need::True)));
        needs.extend(
            c.neg
                .iter()
                .filter(|f| basic(f))
                .map(|f| (f.0, Need::False)),
        );
    }
    needs.sort_unstable_by_key(|&(f, _)| f);
    needs.dedup_by(|b, a| {
        if a.0 == b.0 && a.1 != b.1 {
            a.1 = Need::Exact;
        }
        a.0 == b.0
    });
    for f in touch.reads.facts.iter().chain(&touch.post_reads.facts) {
        if needs.binary_search_by_key(&f.0, |&(g, _)| g).is_err() {
            needs.push((f.0, Need::Exact));
            needs.sort_unstable_by_key(|&(g, _)| g);
        }
    }
    // Facts written.
    let mut writes: Vec<(u32, Write)> = Vec::new();
    let put = |list: &mut Vec<(u32, Write)>, id: u32, w: Write| {
        match list.iter_mut().find(|(x, _)| *x == id) {
            Some(slot) if slot.1 != w => {
                // Delete then add: the fact ends true (PDDL 2.1), unless a
                // conditional part makes it uncertain.
                slot.1 = match (slot.1, w) {
                    (Write::False, Write::True) | (Write::True, Write::False) => Write::True,
                    _ => Write::Other,
                }
            }
            Some(_) => {}
            None => list.push((id, w)),
        }
    };
    for f in &eff.del {
        put(&mut writes, f.0, Write::False);
    }
    for f in &eff.add {
        put(&mut writes, f.0, Write::True);
    }
    for c in &eff.conditional {
        for f in c.add.iter().chain(&c.del) {
            put(&mut writes, f.0, Write::Other);
        }
    }
    // Variables: real reads (not only the target of an additive update).
    let mut local = Touch::default();
    for c in &conds {
        local.condition(c);
    }
    let num_effects = eff
        .num
        .iter()
        .chain(eff.conditional.iter().flat_map(|c| c.num.iter()));
    for n in num_effects.clone() {
        local.expr(&n.expr);
    }
    for c in &eff.conditional {
        local.condition(&c.cond);
    }
    if let Kind::Start(a) = kind {
        if let Some(act) = task.actions.get(a.index()) {
            for e in act.duration.min.iter().chain(&act.duration.max) {
                local.expr(e);
            }
        }
    }
    local.normalise();
    let mut var_writes: Vec<(u32, Write)> = Vec::new();
    for n in num_effects {
        let w = match n.op {
            AssignOp::Increase | AssignOp::Decrease => Write::Additive,
            _ => Write::Other,
        };
        match var_writes.iter_mut().find(|(v, _)| *v == n.var.0) {
            Some(slot) => slot.1 = Write::Other,
            None => var_writes.push((n.var.0, w)),
        }
    }
    let mut var_reads: Vec<u32> = Vec::new();
    for v in touch.reads.vars.iter().chain(&touch.post_reads.vars) {
        let additive_target = var_writes
            .iter()
            .any(|&(x, w)| x == v.0 && w == Write::Additive);
        if !additive_target || local.vars.binary_search(v).is_ok() {
            var_reads.push(v.0);
        }
    }
    var_reads.sort_unstable();
    var_reads.dedup();

    let mut out: Vec<(Item, Access)> = Vec::new();
    out.extend(
        needs
            .into_iter()
            .map(|(f, n)| (Item::Fact(f), Access::Read(n))),
    );
    out.extend(
        var_reads
            .into_iter()
            .map(|v| (Item::Var(v), Access::Read(Need::Exact))),
    );
    out.extend(
        writes
            .into_iter()
            .map(|(f, w)| (Item::Fact(f), Access::Write(w))),
    );
    out.extend(
        var_writes
            .into_iter()
            .map(|(v, w)| (Item::Var(v), Access::Write(w))),
    );
    out
}
