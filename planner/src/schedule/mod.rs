//! Simple temporal network scheduling (being written).
