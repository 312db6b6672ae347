//! A best-first open list: lowest key first, ties by insertion order.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Entries ordered by `(key, insertion order)`.
#[derive(Debug)]
pub struct OpenList<T> {
    heap: BinaryHeap<Reverse<(u64, u64, u64)>>,
    items: Vec<Option<T>>,
    counter: u64,
    free: Vec<usize>,
}

impl<T> Default for OpenList<T> {
    fn default() -> Self {
        OpenList {
            heap: BinaryHeap::new(),
            items: Vec::new(),
            counter: 0,
            free: Vec::new(),
        }
    }
}

impl<T> OpenList<T> {
    /// Adds `item` with priority `(primary, secondary)` (lower first).
    pub fn push(&mut self, primary: u64, secondary: u64, item: T) {
        let slot = match self.free.pop() {
            Some(i) => {
                self.items[i] = Some(item);
                i
            }
            None => {
                self.items.push(Some(item));
                self.items.len() - 1
            }
        };
        let key = primary
            .saturating_mul(1 << 20)
            .saturating_add(secondary.min((1 << 20) - 1));
        self.heap.push(Reverse((key, self.counter, slot as u64)));
        self.counter += 1;
    }

    /// Removes the best item.
    pub fn pop(&mut self) -> Option<T> {
        let Reverse((_, _, slot)) = self.heap.pop()?;
        let item = self.items.get_mut(slot as usize)?.take();
        self.free.push(slot as usize);
        item
    }

    pub fn len(&self) -> usize {
        self.heap.len()
    }

    pub fn is_empty(&self) -> bool {
        self.heap.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lowest_first_then_fifo() {
        let mut o = OpenList::default();
        o.push(3, 0, "c");
        o.push(1, 5, "b");
        o.push(1, 2, "a1");
        o.push(1, 2, "a2");
        assert_eq!(o.pop(), Some("a1"));
        assert_eq!(o.pop(), Some("a2"));
        assert_eq!(o.pop(), Some("b"));
        o.push(0, 0, "z");
        assert_eq!(o.pop(), Some("z"));
        assert_eq!(o.pop(), Some("c"));
        assert_eq!(o.pop(), None);
    }
}
