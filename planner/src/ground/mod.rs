//! Normalisation and reachability grounding of PDDL into a ground `Task` (being written).
