//! AST back to canonical PDDL (being written).
