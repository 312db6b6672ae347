//! Derived predicates: the stratified fixpoint, recomputed after every step.

use super::bitset::FactSet;
use super::eval::View;
use crate::task::Task;

/// Recomputes every derived fact of `facts` from the basic ones: derived
/// facts are cleared, then each stratum is saturated in order.
pub fn apply_axioms(task: &Task, facts: &mut FactSet, values: &[Option<f64>]) {
    if task.axiom_strata.is_empty() {
        return;
    }
    for ax in task.axiom_strata.iter().flatten() {
        facts.remove(ax.head);
    }
    for stratum in &task.axiom_strata {
        loop {
            let mut changed = false;
            for ax in stratum {
                if facts.contains(ax.head) {
                    continue;
                }
                let holds = View {
                    facts,
                    values,
                    duration: 0.0,
                }
                .condition(&ax.body);
                if holds {
                    facts.insert(ax.head);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{Axiom, Condition, Fact, FactId};

    fn fact(name: &str, derived: bool) -> Fact {
        Fact {
            name: name.into(),
            derived,
        }
    }

    #[test]
    fn transitive_closure_and_negation_by_stratum() {
        // edge(0,1), edge(1,2); path derived transitively; far = not path02 in stratum 2.
        let task = Task {
            facts: vec![
                fact("(edge a b)", false),
                fact("(edge b c)", false),
                fact("(path a b)", true),
                fact("(path b c)", true),
                fact("(path a c)", true),
                fact("(unreachable a c)", true),
            ],
            axiom_strata: vec![
                vec![
                    Axiom {
                        head: FactId(2),
                        body: Condition {
                            pos: vec![FactId(0)].into(),
                            ..Condition::default()
                        },
                    },
                    Axiom {
                        head: FactId(4),
                        body: Condition {
                            pos: vec![FactId(2), FactId(3)].into(),
                            ..Condition::default()
                        },
                    },
                    Axiom {
                        head: FactId(3),
                        body: Condition {
                            pos: vec![FactId(1)].into(),
                            ..Condition::default()
                        },
                    },
                ],
                vec![Axiom {
                    head: FactId(5),
                    body: Condition {
                        neg: vec![FactId(4)].into(),
                        ..Condition::default()
                    },
                }],
            ],
            ..Task::default()
        };
        let mut facts = FactSet::new(6);
        facts.insert(FactId(0));
        facts.insert(FactId(1));
        facts.insert(FactId(5));
        apply_axioms(&task, &mut facts, &[]);
        assert!(facts.contains(FactId(4)));
        assert!(!facts.contains(FactId(5)));
        facts.remove(FactId(1));
        apply_axioms(&task, &mut facts, &[]);
        assert!(!facts.contains(FactId(4)));
        assert!(facts.contains(FactId(5)));
    }
}
