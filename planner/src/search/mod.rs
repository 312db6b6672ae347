//! Forward-chaining temporal search over snap actions (being written).
