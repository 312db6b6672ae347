//! Name resolution, arity and type checks, requirement warnings (being written).
