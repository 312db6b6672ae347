//! Splits a durative action's condition, effect and duration constraint by
//! time point: at start, at end, over all, continuous.

use crate::error::ValidateError;
use pddl::ast::{
    AssignOp, CompOp, DurEffect, DurEffectKind, DurGd, DurGdKind, DurationConstraint, DurationKind,
    DurativeAction, Effect, FluentTerm, Gd, Name, NumExpr, TimeSpec, Typed,
};

/// A condition under `forall` prefixes (all of them must hold).
#[derive(Clone, Debug)]
pub struct CondPart<'a> {
    pub vars: Vec<Typed>,
    pub gd: &'a Gd,
}

/// A timed effect, possibly under a temporal `when`.
#[derive(Clone, Debug)]
pub struct EffPart<'a> {
    pub vars: Vec<Typed>,
    /// `(at start c)` parts of the `when` condition (evaluated at the start).
    pub cond_start: Vec<&'a Gd>,
    /// `(at end c)` parts (evaluated at the end).
    pub cond_end: Vec<&'a Gd>,
    pub eff: &'a Effect,
}

/// A continuous effect `(increase (f) (* #t rate))`.
#[derive(Clone, Debug)]
pub struct ContPart<'a> {
    pub vars: Vec<Typed>,
    pub op: AssignOp,
    pub fluent: &'a FluentTerm,
    pub expr: &'a NumExpr,
}

/// A preference inside a durative condition.
#[derive(Clone, Debug)]
pub struct PrefPart<'a> {
    pub name: Option<Name>,
    pub when: Option<TimeSpec>,
    pub part: CondPart<'a>,
}

/// Everything of one durative action, by time point.
#[derive(Clone, Debug, Default)]
pub struct DurSplit<'a> {
    pub start: Vec<CondPart<'a>>,
    pub end: Vec<CondPart<'a>>,
    pub over_all: Vec<CondPart<'a>>,
    pub prefs: Vec<PrefPart<'a>>,
    pub eff_start: Vec<EffPart<'a>>,
    pub eff_end: Vec<EffPart<'a>>,
    pub cont: Vec<ContPart<'a>>,
    pub dur_start: Vec<(CompOp, &'a NumExpr)>,
    pub dur_end: Vec<(CompOp, &'a NumExpr)>,
}

impl<'a> DurSplit<'a> {
    pub fn new(a: &'a DurativeAction) -> Result<DurSplit<'a>, ValidateError> {
        let mut s = DurSplit::default();
        if let Some(c) = &a.condition {
            s.cond(c, &mut Vec::new(), None)?;
        }
        if let Some(e) = &a.effect {
            s.effect(e, &mut Vec::new(), &[], &[])?;
        }
        s.duration(&a.duration, TimeSpec::Start)?;
        Ok(s)
    }

    fn cond(
        &mut self,
        c: &'a DurGd,
        vars: &mut Vec<Typed>,
        pref: Option<Option<Name>>,
    ) -> Result<(), ValidateError> {
        match &c.kind {
            DurGdKind::And(cs) => {
                for x in cs {
                    self.cond(x, vars, pref)?;
                }
            }
            DurGdKind::At(ts, gd) => {
                let part = CondPart {
                    vars: vars.clone(),
                    gd,
                };
                match pref {
                    Some(name) => self.prefs.push(PrefPart {
                        name,
                        when: Some(*ts),
                        part,
                    }),
                    None => match ts {
                        TimeSpec::Start => self.start.push(part),
                        TimeSpec::End => self.end.push(part),
                    },
                }
            }
            DurGdKind::OverAll(gd) => {
                let part = CondPart {
                    vars: vars.clone(),
                    gd,
                };
                match pref {
                    Some(name) => self.prefs.push(PrefPart {
                        name,
                        when: None,
                        part,
                    }),
                    None => self.over_all.push(part),
                }
            }
            DurGdKind::Forall(vs, body) => {
                let n = vars.len();
                vars.extend(vs.iter().cloned());
                self.cond(body, vars, pref)?;
                vars.truncate(n);
            }
            DurGdKind::Preference(name, body) => {
                self.cond(body, vars, Some(*name))?;
            }
        }
        Ok(())
    }

    fn effect(
        &mut self,
        e: &'a DurEffect,
        vars: &mut Vec<Typed>,
        cs: &[&'a Gd],
        ce: &[&'a Gd],
    ) -> Result<(), ValidateError> {
        match &e.kind {
            DurEffectKind::And(es) => {
                for x in es {
                    self.effect(x, vars, cs, ce)?;
                }
            }
            DurEffectKind::At(ts, eff) => {
                let part = EffPart {
                    vars: vars.clone(),
                    cond_start: cs.to_vec(),
                    cond_end: ce.to_vec(),
                    eff,
                };
                match ts {
                    TimeSpec::Start => {
                        if !ce.is_empty() {
                            return Err(ValidateError::input(
                                "an (at start) effect cannot depend on an (at end) condition",
                            ));
                        }
                        self.eff_start.push(part)
                    }
                    TimeSpec::End => {
                        if !cs.is_empty() && !vars.is_empty() {
                            return Err(ValidateError::unsupported(
                                "a conditional (at end) effect with an (at start) condition under forall",
                            ));
                        }
                        self.eff_end.push(part)
                    }
                }
            }
            DurEffectKind::Forall(vs, body) => {
                let n = vars.len();
                vars.extend(vs.iter().cloned());
                self.effect(body, vars, cs, ce)?;
                vars.truncate(n);
            }
            DurEffectKind::When(cond, body) => {
                let mut cs2 = cs.to_vec();
                let mut ce2 = ce.to_vec();
                split_when_cond(cond, &mut cs2, &mut ce2)?;
                self.effect(body, vars, &cs2, &ce2)?;
            }
            DurEffectKind::Continuous(op, f, expr) => {
                if !cs.is_empty() || !ce.is_empty() {
                    return Err(ValidateError::unsupported("conditional continuous effects"));
                }
                self.cont.push(ContPart {
                    vars: vars.clone(),
                    op: *op,
                    fluent: f,
                    expr,
                });
            }
        }
        Ok(())
    }

    fn duration(&mut self, d: &'a DurationConstraint, ts: TimeSpec) -> Result<(), ValidateError> {
        match &d.kind {
            DurationKind::None => {}
            DurationKind::And(ds) => {
                for x in ds {
                    self.duration(x, ts)?;
                }
            }
            DurationKind::Simple(op, e) => match ts {
                TimeSpec::Start => self.dur_start.push((*op, e)),
                TimeSpec::End => self.dur_end.push((*op, e)),
            },
            DurationKind::At(t, inner) => self.duration(inner, *t)?,
        }
        Ok(())
    }
}

fn split_when_cond<'a>(
    c: &'a DurGd,
    cs: &mut Vec<&'a Gd>,
    ce: &mut Vec<&'a Gd>,
) -> Result<(), ValidateError> {
    match &c.kind {
        DurGdKind::And(xs) => {
            for x in xs {
                split_when_cond(x, cs, ce)?;
            }
            Ok(())
        }
        DurGdKind::At(TimeSpec::Start, g) => {
            cs.push(g);
            Ok(())
        }
        DurGdKind::At(TimeSpec::End, g) => {
            ce.push(g);
            Ok(())
        }
        DurGdKind::OverAll(_) => Err(ValidateError::unsupported(
            "(over all ...) conditions in a conditional effect",
        )),
        DurGdKind::Forall(_, _) => Err(ValidateError::unsupported(
            "forall inside the condition of a temporal conditional effect",
        )),
        DurGdKind::Preference(_, _) => Err(ValidateError::input(
            "a preference inside the condition of a conditional effect",
        )),
    }
}
