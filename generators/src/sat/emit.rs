//! PDDL emission: the domains (shipped in domains/, parsed once into ASTs)
//! and a mission's problem as a `pddl` AST, printed by `pddl::print`.

use super::mission::{Mission, Vehicle};
use pddl::ast::{BinOp, CompOp, Domain, GdKind, Metric, NumExprKind, Optimization, Problem, Typed};
use pddl::{FileId, Span};
use std::fmt::Write as _;
use std::sync::OnceLock;

/// The UAV domain (domains/uav/domain.pddl).
pub const UAV_DOMAIN: &str = include_str!("../../../domains/uav/domain.pddl");
/// The quadcopter domain with the `operate` envelope.
pub const QUAD_OPERATE_DOMAIN: &str =
    include_str!("../../../domains/quadcopter/operate/domain.pddl");
/// The quadcopter domain with `recharge`.
pub const QUAD_RECHARGE_DOMAIN: &str =
    include_str!("../../../domains/quadcopter/recharge/domain.pddl");

/// The domain text for a vehicle.
pub fn domain_text(v: Vehicle) -> &'static str {
    match v {
        Vehicle::Uav => UAV_DOMAIN,
        Vehicle::QuadOperate => QUAD_OPERATE_DOMAIN,
        Vehicle::QuadRecharge => QUAD_RECHARGE_DOMAIN,
    }
}

/// The domain's name as declared in its file.
pub fn domain_name(v: Vehicle) -> &'static str {
    match v {
        Vehicle::Uav => "uav",
        Vehicle::QuadOperate => "quadcopter-operate",
        Vehicle::QuadRecharge => "quadcopter-recharge",
    }
}

/// A number as PDDL text: integers without a point, others with at most
/// four decimals and no trailing zeros.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return "0".into();
    }
    let r = (x * 10_000.0).round() / 10_000.0;
    if (r - r.round()).abs() < 1e-9 {
        return format!("{}", r.round() as i64);
    }
    let s = format!("{r:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The shipped domain of a vehicle as an AST, parsed once.
pub fn domain(v: Vehicle) -> &'static Domain {
    static DOMAINS: [OnceLock<Domain>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    let i = match v {
        Vehicle::Uav => 0,
        Vehicle::QuadOperate => 1,
        Vehicle::QuadRecharge => 2,
    };
    DOMAINS[i].get_or_init(|| {
        // The texts are the files in domains/, checked by the tests.
        pddl::parse::parse_domain(domain_text(v), FileId(0))
            .unwrap_or_else(|d| panic!("the shipped {v:?} domain does not parse: {d:?}"))
    })
}

/// AST builders with dummy spans.
mod build {
    use pddl::ast::*;
    use pddl::Span;

    pub fn name(s: &str) -> Name {
        Name::new(s, Span::DUMMY)
    }

    fn terms(args: &[&str]) -> Args {
        args.iter().map(|a| Term::Const(name(a))).collect()
    }

    pub fn atom(pred: &str, args: &[&str]) -> Atom {
        Atom {
            pred: name(pred),
            args: terms(args),
            span: Span::DUMMY,
        }
    }

    pub fn fluent(func: &str, args: &[&str]) -> FluentTerm {
        FluentTerm {
            func: name(func),
            args: terms(args),
            span: Span::DUMMY,
        }
    }

    pub fn init(kind: InitKind) -> InitElem {
        InitElem {
            kind,
            span: Span::DUMMY,
        }
    }

    pub fn fact(pred: &str, args: &[&str]) -> InitElem {
        init(InitKind::Atom(atom(pred, args)))
    }

    pub fn value(func: &str, args: &[&str], v: f64) -> InitElem {
        init(InitKind::NumAssign(fluent(func, args), v))
    }

    pub fn at(t: f64, e: InitElem) -> InitElem {
        init(InitKind::At(t, Box::new(e)))
    }

    pub fn not(e: InitElem) -> InitElem {
        match e.kind {
            InitKind::Atom(a) => init(InitKind::NotAtom(a)),
            other => init(other),
        }
    }

    pub fn num(kind: NumExprKind) -> NumExpr {
        NumExpr {
            kind,
            span: Span::DUMMY,
        }
    }

    pub fn gd(kind: GdKind) -> Gd {
        Gd {
            kind,
            span: Span::DUMMY,
        }
    }

    pub fn typed(n: &str, ty: &str) -> Typed {
        Typed {
            name: name(n),
            ty: Some(TypeRef::Single(name(ty))),
        }
    }
}

/// A number as the problem states it: at most four decimals.
fn round4(x: f64) -> f64 {
    if !x.is_finite() {
        return 0.0;
    }
    let r = (x * 10_000.0).round() / 10_000.0;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// The mission's problem as a PDDL AST, laid out as in Tables 3-5 of the
/// paper: the objects, the vehicle's state, each candidate's duration,
/// entry and exit, battery and confusion, reward steps (TIFs) and active
/// window (TILs), the flight times, the goal and the metric.
pub fn problem(m: &Mission) -> Problem {
    let cfg = &m.config;
    problem_named(m, &format!("{}-seed{}", domain_name(cfg.vehicle), cfg.seed))
}

/// [`problem`] under the given problem name (a caller that generates many
/// missions in one process, such as the simulator, names them all alike so
/// the global symbol table stays flat).
pub fn problem_named(m: &Mission, problem_name: &str) -> Problem {
    use build::*;
    let cfg = &m.config;
    let v = cfg.vehicle;
    let mut objects: Vec<Typed> = m
        .waypoints
        .iter()
        .map(|w| typed(&w.name, "waypoint"))
        .collect();
    let mut types: Vec<&str> = m.candidates.iter().map(|c| m.pddl_type(c)).collect();
    types.sort_unstable();
    types.dedup();
    for t in types {
        for c in m.candidates.iter().filter(|c| m.pddl_type(c) == t) {
            objects.push(typed(&c.name, t));
        }
    }
    let mut init = vec![fact("at", &["origin"]), value("reward", &[], 0.0)];
    if let Some(q) = &m.quad {
        let p = &cfg.profile;
        init.push(fact("onGround", &[]));
        init.push(fact("idle", &[]));
        if v == Vehicle::QuadOperate {
            init.push(fact("canOperate", &[]));
            init.push(value("flightTime", &[], round4(p.endurance)));
        } else {
            init.push(value("batteryCapacity", &[], round4(q.capacity)));
            init.push(value("rechargeTime", &[], round4(p.recharge)));
        }
        init.push(value("batteryLevel", &[], round4(q.capacity)));
        init.push(value("confusion", &[], 0.0));
        init.push(value("maxConfusion", &[], round4(q.max_confusion)));
        for (time, battery, t, b) in [
            (
                "takeOffTime",
                "takeOffBattery",
                p.takeoff,
                q.takeoff_battery,
            ),
            ("landTime", "landBattery", p.land, q.land_battery),
            ("hoverTime", "hoverBattery", p.hover, q.hover_battery),
            (
                "relocaliseTime",
                "relocaliseBattery",
                p.relocalise,
                q.relocalise_battery,
            ),
        ] {
            init.push(value(time, &[], round4(t)));
            init.push(value(battery, &[], round4(b)));
        }
        for w in m.waypoints.iter().filter(|w| w.localisation) {
            init.push(fact("localisationPoint", &[&w.name]));
        }
    }
    for c in &m.candidates {
        let n = c.name.as_str();
        init.push(value("timeFor", &[n], round4(c.duration)));
        init.push(fact("beginAt", &[&m.waypoints[c.entry].name, n]));
        init.push(fact("endAt", &[&m.waypoints[c.exit].name, n]));
        if m.quad.is_some() {
            init.push(value("batteryRequired", &[n], round4(c.battery)));
            init.push(value("confusionPattern", &[n], round4(c.confusion)));
        }
        let mut last = None;
        for (i, &(t, val)) in c.steps.iter().enumerate() {
            let val = round4(val);
            if i == 0 {
                init.push(value("rewardOf", &[n], val));
            } else if last.is_none_or(|l: f64| (l - val).abs() > 1e-9) && t > 0.0 {
                init.push(at(round4(t), value("rewardOf", &[n], val)));
            }
            last = Some(val);
        }
        if c.active.0 <= 0.0 {
            init.push(fact("active", &[n]));
        } else {
            init.push(at(round4(c.active.0), fact("active", &[n])));
        }
        init.push(at(round4(c.active.1), not(fact("active", &[n]))));
    }
    let rate = m.quad.as_ref().map(|q| q.rate);
    for &(a, b, t) in &m.fly {
        let (wa, wb) = (m.waypoints[a].name.as_str(), m.waypoints[b].name.as_str());
        match rate {
            None => init.push(value("distance", &[wa, wb], round4(t))),
            Some(r) => {
                init.push(value("flyTime", &[wa, wb], round4(t)));
                init.push(value(
                    "flyBattery",
                    &[wa, wb],
                    round4((t * r * 100.0).round() / 100.0),
                ));
            }
        }
    }
    let reward = || num(NumExprKind::Fluent(fluent("reward", &[])));
    let mut goals = vec![gd(GdKind::Compare(
        CompOp::Gt,
        reward(),
        num(NumExprKind::Number(0.0)),
    ))];
    let metric_expr = if m.quad.is_some() {
        goals.push(gd(GdKind::Atom(atom("onGround", &[]))));
        goals.push(gd(GdKind::Atom(atom("idle", &[]))));
        num(NumExprKind::Op(
            BinOp::Sub,
            vec![
                reward(),
                num(NumExprKind::Op(
                    BinOp::Mul,
                    vec![
                        num(NumExprKind::Number(round4(cfg.profile.confusion_weight))),
                        num(NumExprKind::Fluent(fluent("confusion", &[]))),
                    ],
                )),
            ],
        ))
    } else {
        reward()
    };
    Problem {
        name: name(problem_name),
        domain: name(domain_name(v)),
        requirements: Vec::new(),
        objects,
        init,
        goal: Some(gd(GdKind::And(goals))),
        constraints: None,
        metrics: vec![Metric {
            direction: Optimization::Maximize,
            expr: metric_expr,
            span: Span::DUMMY,
        }],
        length: None,
        dialects: Vec::new(),
        span: Span::DUMMY,
    }
}

/// The comment lines heading a problem file: the command, the search area,
/// the destinations and one line per candidate.
pub fn header(m: &Mission, command: &str) -> String {
    let cfg = &m.config;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "; Search-and-tracking mission generated by tplan: {command}"
    );
    let _ = writeln!(
        o,
        "; LKP {:.5},{:.5} bearing {} deg; sector radius {}, half-angle {} deg",
        cfg.lkp.lat,
        cfg.lkp.lon,
        num(cfg.bearing_deg),
        if m.sector.radius >= 1000.0 {
            format!("{:.1} km", m.sector.radius / 1000.0)
        } else {
            format!("{:.1} m", m.sector.radius)
        },
        num(cfg.half_angle_deg)
    );
    if cfg.since_loss > 0.0 || cfg.loss_time != 0.0 {
        let _ = writeln!(
            o,
            "; target lost at {} s; time 0 of this problem is {} s after the loss",
            num(cfg.loss_time),
            num(cfg.since_loss)
        );
    }
    let _ = writeln!(
        o,
        "; grid {} x {} cells of {} m, road graph {} nodes / {} edges; {}",
        m.graph.grid.nx,
        m.graph.grid.ny,
        num(cfg.delta),
        m.graph.node_count(),
        m.graph.edge_count(),
        match &m.marginals {
            Some(mg) => format!(
                "{} particles, {} checkpoints every {} s",
                mg.particles,
                cfg.checkpoints,
                num(cfg.spacing)
            ),
            None => "heuristic probability map (no simulation)".to_string(),
        }
    );
    let dests: Vec<String> = m
        .simulation
        .iter()
        .flat_map(|sim| &sim.destinations)
        .map(|d| format!("{} {:.3}", d.name, d.prior))
        .collect();
    let _ = writeln!(o, "; destinations: {}", dests.join(", "));
    for c in &m.candidates {
        let rule = match (c.checkpoint, c.stream) {
            (Some(k), Some(d)) => format!(
                " @checkpoint {k} stream {}",
                m.simulation
                    .as_ref()
                    .and_then(|sim| sim.destinations.get(d))
                    .map_or("?", |dest| dest.name.as_str())
            ),
            (Some(k), None) => format!(" @checkpoint {k}"),
            _ => String::new(),
        };
        let _ = writeln!(
            o,
            "; {} {:?}{rule} centre ({:.0}, {:.0}) m, {} m path, p_d {:.3}, p_a {:.3}, target there {:.0}-{:.0} s",
            c.name,
            c.shape.kind,
            c.shape.centre.x,
            c.shape.centre.y,
            c.shape.length().round(),
            c.p_d,
            c.p_a,
            c.presence.0,
            c.presence.1
        );
    }
    o
}

/// The problem file for a mission: the [`header`] comments, then the
/// [`problem`] AST printed by `pddl::print`. `command` is echoed in the header.
pub fn problem_text(m: &Mission, command: &str) -> String {
    let mut o = header(m, command);
    o.push_str(&pddl::print::problem_to_string(&problem(m)));
    o
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn numbers() {
        assert_eq!(num(299.0), "299");
        assert_eq!(num(0.3612), "0.3612");
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(-2.0), "-2");
        assert_eq!(num(1.000_04), "1");
        assert_eq!(num(f64::NAN), "0");
    }
}
