//! Temporal relaxed planning graph heuristic (being written).
