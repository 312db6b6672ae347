//! Diagnostics rendered as rustc-style snippets (being written).
