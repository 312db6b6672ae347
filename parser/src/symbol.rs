//! Interned strings. PDDL names are case-insensitive: a [`Name`](crate::ast::Name)
//! holds the canonical lowercase [`Symbol`] (for equality and hashing) and the
//! original spelling (for display).
//!
//! The interner is global and append-only; interned text lives for the whole
//! process, so `as_str` hands out `&'static str`.

use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::cmp::Ordering;
use std::fmt;
use std::sync::{OnceLock, RwLock};

/// An interned string. Equality and hashing compare ids (cheap); ordering
/// compares the text, so sorted output never depends on interning order.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Symbol(u32);

/// The process-wide table: the single source of truth for ids.
#[derive(Default)]
struct Interner {
    map: FxHashMap<&'static str, u32>,
    strings: Vec<&'static str>,
}

fn interner() -> &'static RwLock<Interner> {
    static INTERNER: OnceLock<RwLock<Interner>> = OnceLock::new();
    INTERNER.get_or_init(|| RwLock::new(Interner::default()))
}

/// A per-thread front cache of the global table, so the hot paths (the
/// parser interns every name it reads, printers call `as_str` on every
/// name) take no lock once a thread has seen a string.
#[derive(Default)]
struct Local {
    /// text -> symbol of exactly that text.
    exact: FxHashMap<&'static str, Symbol>,
    /// text as written -> symbol of its lowercase form.
    lower: FxHashMap<&'static str, Symbol>,
    /// A prefix of the global `strings`, refreshed on a miss.
    strings: Vec<&'static str>,
}

thread_local! {
    static LOCAL: RefCell<Local> = RefCell::new(Local::default());
}

/// Interns in the global table (taking its lock).
fn intern_global(text: &str) -> (Symbol, &'static str) {
    {
        let guard = interner().read().unwrap_or_else(|e| e.into_inner());
        if let Some(&id) = guard.map.get(text) {
            return (Symbol(id), guard.strings[id as usize]);
        }
    }
    let mut guard = interner().write().unwrap_or_else(|e| e.into_inner());
    if let Some(&id) = guard.map.get(text) {
        return (Symbol(id), guard.strings[id as usize]);
    }
    let leaked: &'static str = Box::leak(text.to_owned().into_boxed_str());
    let id = u32::try_from(guard.strings.len()).expect("more than 2^32 distinct symbols");
    guard.strings.push(leaked);
    guard.map.insert(leaked, id);
    (Symbol(id), leaked)
}

fn as_str_global(id: u32) -> &'static str {
    let guard = interner().read().unwrap_or_else(|e| e.into_inner());
    guard.strings[id as usize]
}

impl Symbol {
    /// Interns `text` exactly as given.
    #[inline]
    pub fn intern(text: &str) -> Symbol {
        let cached = LOCAL
            .try_with(|l| l.borrow().exact.get(text).copied())
            .ok()
            .flatten();
        if let Some(s) = cached {
            return s;
        }
        let (sym, leaked) = intern_global(text);
        let _ = LOCAL.try_with(|l| {
            if let Ok(mut l) = l.try_borrow_mut() {
                l.exact.insert(leaked, sym);
            }
        });
        sym
    }

    /// Interns the ASCII-lowercased form of `text` (the canonical form of a PDDL name).
    #[inline]
    pub fn intern_lower(text: &str) -> Symbol {
        if !text.bytes().any(|b| b.is_ascii_uppercase()) {
            return Symbol::intern(text);
        }
        let cached = LOCAL
            .try_with(|l| l.borrow().lower.get(text).copied())
            .ok()
            .flatten();
        if let Some(s) = cached {
            return s;
        }
        let sym = Symbol::intern(&text.to_ascii_lowercase());
        let key = Symbol::intern(text).as_str();
        let _ = LOCAL.try_with(|l| {
            if let Ok(mut l) = l.try_borrow_mut() {
                l.lower.insert(key, sym);
            }
        });
        sym
    }

    /// The text of the symbol.
    #[inline]
    pub fn as_str(self) -> &'static str {
        let id = self.0 as usize;
        let local = LOCAL.try_with(|l| {
            if let Some(s) = l.borrow().strings.get(id) {
                return Some(*s);
            }
            let mut l = l.try_borrow_mut().ok()?;
            let guard = interner().read().unwrap_or_else(|e| e.into_inner());
            let have = l.strings.len();
            l.strings
                .extend_from_slice(guard.strings.get(have..).unwrap_or(&[]));
            l.strings.get(id).copied()
        });
        match local {
            Ok(Some(s)) => s,
            _ => as_str_global(self.0),
        }
    }

    /// The raw id; stable within one process only.
    pub fn id(self) -> u32 {
        self.0
    }
}

/// How many distinct strings the global interner holds and their total
/// length in bytes. Interned text is never freed, so a long-running loop
/// (the simulator re-plans thousands of times) must keep the names it
/// interns to a bounded vocabulary; this is how it checks (docs/sim.md).
pub fn interned() -> (usize, usize) {
    let guard = interner().read().unwrap_or_else(|e| e.into_inner());
    (
        guard.strings.len(),
        guard.strings.iter().map(|s| s.len()).sum(),
    )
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
    fn threads_share_ids() {
        let here = Symbol::intern_lower("Thread-Shared-Name");
        let there = std::thread::spawn(|| Symbol::intern_lower("THREAD-shared-NAME"))
            .join()
            .unwrap();
        assert_eq!(here, there);
        assert_eq!(there.as_str(), "thread-shared-name");
        let fresh = std::thread::spawn(|| Symbol::intern("made-in-another-thread"))
            .join()
            .unwrap();
        assert_eq!(fresh.as_str(), "made-in-another-thread");
    }

    #[test]
    fn ordering_is_by_text() {
        let z = Symbol::intern("zzz-order");
        let a = Symbol::intern("aaa-order");
        assert!(a < z);
    }
}
