//! Interned strings. PDDL names are case-insensitive: a [`Name`](crate::ast::Name)
//! holds the canonical lowercase [`Symbol`] (for equality and hashing) and the
//! original spelling (for display).
//!
//! The interner is global and append-only; interned text lives for the whole
//! process, so `as_str` hands out `&'static str`.

use rustc_hash::FxHashMap;
use std::cmp::Ordering;
use std::fmt;
use std::sync::{OnceLock, RwLock};

/// An interned string. Equality and hashing compare ids (cheap); ordering
/// compares the text, so sorted output never depends on interning order.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Symbol(u32);

#[derive(Default)]
struct Interner {
    map: FxHashMap<&'static str, u32>,
    strings: Vec<&'static str>,
}

fn interner() -> &'static RwLock<Interner> {
    static INTERNER: OnceLock<RwLock<Interner>> = OnceLock::new();
    INTERNER.get_or_init(|| RwLock::new(Interner::default()))
}

impl Symbol {
    /// Interns `text` exactly as given.
    pub fn intern(text: &str) -> Symbol {
        {
            let guard = interner().read().unwrap_or_else(|e| e.into_inner());
            if let Some(&id) = guard.map.get(text) {
                return Symbol(id);
            }
        }
        let mut guard = interner().write().unwrap_or_else(|e| e.into_inner());
        if let Some(&id) = guard.map.get(text) {
            return Symbol(id);
        }
        let leaked: &'static str = Box::leak(text.to_owned().into_boxed_str());
        let id = guard.strings.len() as u32;
        guard.strings.push(leaked);
        guard.map.insert(leaked, id);
        Symbol(id)
    }

    /// Interns the ASCII-lowercased form of `text` (the canonical form of a PDDL name).
    pub fn intern_lower(text: &str) -> Symbol {
        if text.bytes().any(|b| b.is_ascii_uppercase()) {
            Symbol::intern(&text.to_ascii_lowercase())
        } else {
            Symbol::intern(text)
        }
    }

    pub fn as_str(self) -> &'static str {
        let guard = interner().read().unwrap_or_else(|e| e.into_inner());
        guard.strings[self.0 as usize]
    }

    /// The raw id; stable within one process only.
    pub fn id(self) -> u32 {
        self.0
    }
}

impl PartialOrd for Symbol {
    fn partial_cmp(&self, other: &Symbol) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Symbol {
    fn cmp(&self, other: &Symbol) -> Ordering {
        if self.0 == other.0 {
            Ordering::Equal
        } else {
            self.as_str().cmp(other.as_str())
        }
    }
}

impl fmt::Debug for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.as_str())
    }
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interning_is_idempotent_and_lowercases() {
        let a = Symbol::intern_lower("Spiral1");
        let b = Symbol::intern("spiral1");
        assert_eq!(a, b);
        assert_eq!(a.as_str(), "spiral1");
        assert_ne!(Symbol::intern("Spiral1"), b);
    }

    #[test]
    fn ordering_is_by_text() {
        let z = Symbol::intern("zzz-order");
        let a = Symbol::intern("aaa-order");
        assert!(a < z);
    }
}
