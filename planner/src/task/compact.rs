//! [`CompactList`]: the list of a ground action's fact ids and arguments.
//!
//! One machine word (8 bytes) that holds an empty list or a one-element
//! list inline and only longer lists on the heap, in one block with an
//! 8-byte header. Most fact lists of the largest corpus tasks hold exactly
//! one fact (driverlog's `(at ?truck ?loc)` invariant, its one add and one
//! delete per snap part), and a heap block for each of them was the largest
//! part of a big task's memory (benchmarks/results/grounder.md). It derefs
//! to a slice, so readers write `&cond.pos[..]`, `.iter()`, `for f in &eff.add`.
//!
//! # Representation (the whole unsafe surface of this file)
//!
//! `word`, read as a `u64` number, is one of:
//! - `0`: the empty list;
//! - low two bits `01`: one element, stored in the half of `word` that
//!   holds the number's high 32 bits (byte offset 4 on a little-endian
//!   machine, 0 on a big-endian one); the other half is exactly `1`;
//! - low two bits `00`, non-zero: a pointer (zero-extended to 64 bits) to a
//!   heap block allocated with [`block_layout`]`(cap)`: a [`Header`]
//!   `{ len, cap }` followed by `cap` element slots of which the first
//!   `len >= 2` are initialised. The block's alignment is 4, so its address
//!   has the low two bits `00`, and it is never null.
//!
//! Each list owns its block (as a `Box` would): [`Clone`] copies it into a
//! new block, [`Drop`] frees it, so clones and moved lists stay valid
//! whatever happens to the original, and `Send`/`Sync` follow the element
//! type. Elements are [`Word32`] types: four bytes, alignment at most four,
//! no padding, so they can be stored in a half of `word` and every byte of
//! `word` stays initialised.

use std::alloc::{alloc, dealloc, handle_alloc_error, realloc, Layout};
use std::marker::PhantomData;
use std::ptr::NonNull;

/// A plain four-byte value that a [`CompactList`] can store.
///
/// # Safety
/// The type must be `Copy`, exactly four bytes, aligned to at most four
/// bytes, and every bit pattern its values have must be fully initialised
/// (no padding): a single `u32` field.
pub unsafe trait Word32: Copy {}

// SAFETY: each is a single `u32` field (sizes checked below).
unsafe impl Word32 for u32 {}
unsafe impl Word32 for super::FactId {}
unsafe impl Word32 for super::VarId {}
unsafe impl Word32 for super::ActionId {}
unsafe impl Word32 for pddl::Symbol {}

const _: () = {
    assert!(
        std::mem::size_of::<super::FactId>() == 4 && std::mem::align_of::<super::FactId>() <= 4
    );
    assert!(std::mem::size_of::<super::VarId>() == 4 && std::mem::align_of::<super::VarId>() <= 4);
    assert!(
        std::mem::size_of::<super::ActionId>() == 4 && std::mem::align_of::<super::ActionId>() <= 4
    );
    assert!(std::mem::size_of::<pddl::Symbol>() == 4 && std::mem::align_of::<pddl::Symbol>() <= 4);
};

/// The start of a heap block: the list's length and the block's capacity.
#[repr(C)]
struct Header {
    len: u32,
    cap: u32,
}

const TAG_MASK: u64 = 0b11;
const TAG_ONE: u64 = 0b01;
/// Which half (in units of four bytes) of `word` holds the inline element.
const ELEM_HALF: usize = if cfg!(target_endian = "little") { 1 } else { 0 };
/// Capacity of the first heap block (when a second element arrives).
const FIRST_CAP: usize = 4;

/// The layout of a heap block of `cap` elements.
fn block_layout<T>(cap: usize) -> Layout {
    let bytes = std::mem::size_of::<T>()
        .checked_mul(cap)
        .and_then(|b| b.checked_add(std::mem::size_of::<Header>()))
        .filter(|&b| cap <= u32::MAX as usize && b <= isize::MAX as usize)
        .expect("CompactList capacity overflow");
    // Both parts are aligned to 4 and the header is 8 bytes: the elements
    // start aligned right after it.
    Layout::from_size_align(bytes, 4).expect("CompactList layout")
}

/// An 8-byte list of four-byte values; see the module documentation.
#[repr(C, align(8))]
pub struct CompactList<T: Word32> {
    word: u64,
    _items: PhantomData<T>,
}

// SAFETY: the list owns its elements (inline or in its own block) as a
// `Box<[T]>` would; no sharing between lists.
unsafe impl<T: Word32 + Send> Send for CompactList<T> {}
unsafe impl<T: Word32 + Sync> Sync for CompactList<T> {}

impl<T: Word32> CompactList<T> {
    pub const fn new() -> Self {
        CompactList {
            word: 0,
            _items: PhantomData,
        }
    }

    fn block(&self) -> Option<NonNull<Header>> {
        if self.word & TAG_MASK == 0 {
            NonNull::new(self.word as usize as *mut Header)
        } else {
            None
        }
    }

    /// Pointer to the first element slot of a heap block.
    fn elems(block: NonNull<Header>) -> *mut T {
        // SAFETY: the block is at least a header long; the slots follow it.
        unsafe { block.as_ptr().add(1).cast::<T>() }
    }

    fn inline_slot(&self) -> *const T {
        (&self.word as *const u64)
            .cast::<T>()
            .wrapping_add(ELEM_HALF)
    }

    pub fn len(&self) -> usize {
        match self.block() {
            // SAFETY: a block pointer always points to a live header.
            Some(b) => unsafe { b.as_ref().len as usize },
            None => usize::from(self.word != 0),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.word == 0
    }

    pub fn as_slice(&self) -> &[T] {
        match self.block() {
            // SAFETY: the first `len` slots of the block are initialised and
            // live as long as `self` (the block is freed only by `self`).
            Some(b) => unsafe {
                std::slice::from_raw_parts(Self::elems(b), b.as_ref().len as usize)
            },
            // SAFETY: tag `01`: the element half holds a `T` written by
            // `set_one`; `word` is 8-aligned, the half 4-aligned.
            None if self.word != 0 => unsafe { std::slice::from_raw_parts(self.inline_slot(), 1) },
            None => &[],
        }
    }

    pub fn as_mut_slice(&mut self) -> &mut [T] {
        match self.block() {
            // SAFETY: as in `as_slice`, with `&mut self` exclusive.
            Some(b) => unsafe {
                std::slice::from_raw_parts_mut(Self::elems(b), b.as_ref().len as usize)
            },
            None if self.word != 0 => {
                let slot = (&mut self.word as *mut u64)
                    .cast::<T>()
                    .wrapping_add(ELEM_HALF);
                // SAFETY: as in `as_slice`; writes through the slice keep a
                // fully initialised `T` there and never touch the tag half.
                unsafe { std::slice::from_raw_parts_mut(slot, 1) }
            }
            None => &mut [],
        }
    }

    /// Makes `self` the inline list `[item]` (whatever it held is forgotten:
    /// the caller has freed any block).
    fn set_one(&mut self, item: T) {
        self.word = 1;
        let slot = (&mut self.word as *mut u64)
            .cast::<T>()
            .wrapping_add(ELEM_HALF);
        // SAFETY: the half is inside `word`, 4-aligned, and `T` is 4 bytes.
        unsafe { slot.write(item) };
        debug_assert_eq!(self.word & TAG_MASK, TAG_ONE);
    }

    /// A new block of capacity `cap >= len` holding `items`.
    fn new_block(items: &[T], cap: usize) -> NonNull<Header> {
        debug_assert!(cap >= items.len());
        let layout = block_layout::<T>(cap);
        // SAFETY: the layout is non-zero sized (the header).
        let raw = unsafe { alloc(layout) }.cast::<Header>();
        let Some(block) = NonNull::new(raw) else {
            handle_alloc_error(layout)
        };
        // SAFETY: fresh block of `cap` slots; `items` fits.
        unsafe {
            block.as_ptr().write(Header {
                len: items.len() as u32,
                cap: cap as u32,
            });
            std::ptr::copy_nonoverlapping(items.as_ptr(), Self::elems(block), items.len());
        }
        block
    }

    fn set_block(&mut self, block: NonNull<Header>) {
        self.word = block.as_ptr() as usize as u64;
        debug_assert!(self.word != 0 && self.word & TAG_MASK == 0);
    }

    /// Frees the block, if any, and leaves the list empty.
    fn release(&mut self) {
        if let Some(b) = self.block() {
            // SAFETY: the block was allocated with `block_layout(cap)` and is
            // owned by `self` alone; `word` is reset right after.
            unsafe {
                let cap = b.as_ref().cap as usize;
                dealloc(b.as_ptr().cast(), block_layout::<T>(cap));
            }
        }
        self.word = 0;
    }

    /// Sets the list to `items` exactly (no spare capacity).
    fn assign(&mut self, items: &[T]) {
        self.release();
        match items {
            [] => {}
            [one] => self.set_one(*one),
            _ => {
                let block = Self::new_block(items, items.len());
                self.set_block(block);
            }
        }
    }

    pub fn push(&mut self, item: T) {
        match self.block() {
            None if self.word == 0 => self.set_one(item),
            None => {
                let first = self.as_slice()[0];
                let block = Self::new_block(&[first, item], FIRST_CAP);
                self.set_block(block);
            }
            Some(mut b) => {
                // SAFETY: a live header owned by `self`.
                let (len, cap) = unsafe { (b.as_ref().len as usize, b.as_ref().cap as usize) };
                if len == cap {
                    let new_cap = cap.saturating_mul(2).max(FIRST_CAP);
                    let new_layout = block_layout::<T>(new_cap);
                    // SAFETY: `b` was allocated with `block_layout(cap)`; the
                    // new size is non-zero; on success the old pointer is dead
                    // and `word` takes the new one at once.
                    let raw = unsafe {
                        realloc(b.as_ptr().cast(), block_layout::<T>(cap), new_layout.size())
                    };
                    let Some(nb) = NonNull::new(raw.cast::<Header>()) else {
                        handle_alloc_error(new_layout)
                    };
                    b = nb;
                    // SAFETY: the header moved with the block.
                    unsafe { b.as_mut().cap = new_cap as u32 };
                    self.set_block(b);
                }
                // SAFETY: `len < cap` now: slot `len` exists and is free.
                unsafe {
                    Self::elems(b).add(len).write(item);
                    b.as_mut().len = len as u32 + 1;
                }
            }
        }
    }

    pub fn pop(&mut self) -> Option<T> {
        let items = self.as_slice();
        let last = *items.last()?;
        let rest = items.len() - 1;
        self.truncate(rest);
        Some(last)
    }

    /// Keeps the first `len` elements (spare capacity stays, as with `Vec`;
    /// one element or none moves inline).
    pub fn truncate(&mut self, len: usize) {
        let Some(mut b) = self.block() else {
            if len == 0 {
                self.word = 0;
            }
            return;
        };
        // SAFETY: a live header owned by `self`.
        let old = unsafe { b.as_ref().len as usize };
        if len >= old {
            return;
        }
        match len {
            0 => self.release(),
            1 => {
                let first = self.as_slice()[0];
                self.release();
                self.set_one(first);
            }
            // SAFETY: shrinking the initialised prefix of a live block.
            _ => unsafe { b.as_mut().len = len as u32 },
        }
    }

    pub fn clear(&mut self) {
        self.release();
    }

    /// Frees spare capacity: the block is made exactly as long as the list
    /// (a list of one element or none moves inline).
    pub fn shrink_to_fit(&mut self) {
        let Some(b) = self.block() else { return };
        // SAFETY: a live header owned by `self`.
        let (len, cap) = unsafe { (b.as_ref().len as usize, b.as_ref().cap as usize) };
        if len < cap {
            let new_layout = block_layout::<T>(len);
            // SAFETY: `b` was allocated with `block_layout(cap)`; the new size
            // (header + `len` slots) is non-zero and keeps the initialised
            // prefix; `word` takes the new pointer at once.
            let raw =
                unsafe { realloc(b.as_ptr().cast(), block_layout::<T>(cap), new_layout.size()) };
            let Some(mut nb) = NonNull::new(raw.cast::<Header>()) else {
                handle_alloc_error(new_layout)
            };
            // SAFETY: the header moved with the block.
            unsafe { nb.as_mut().cap = len as u32 };
            self.set_block(nb);
        }
    }

    pub fn retain(&mut self, mut keep: impl FnMut(&T) -> bool) {
        if self.is_empty() {
            return;
        }
        let items = self.as_mut_slice();
        let mut kept = 0;
        for i in 0..items.len() {
            if keep(&items[i]) {
                items[kept] = items[i];
                kept += 1;
            }
        }
        self.truncate(kept);
    }

    pub fn dedup(&mut self)
    where
        T: PartialEq,
    {
        if self.block().is_none() {
            return; // one element or none
        }
        let items = self.as_mut_slice();
        let mut kept = 1;
        for i in 1..items.len() {
            if items[i] != items[kept - 1] {
                items[kept] = items[i];
                kept += 1;
            }
        }
        self.truncate(kept);
    }

    pub fn iter(&self) -> std::slice::Iter<'_, T> {
        self.as_slice().iter()
    }
}

impl<T: Word32> Drop for CompactList<T> {
    fn drop(&mut self) {
        self.release();
    }
}

impl<T: Word32> Clone for CompactList<T> {
    fn clone(&self) -> Self {
        let mut out = CompactList::new();
        out.assign(self.as_slice());
        out
    }
}

impl<T: Word32> Default for CompactList<T> {
    fn default() -> Self {
        CompactList::new()
    }
}

impl<T: Word32> std::ops::Deref for CompactList<T> {
    type Target = [T];
    fn deref(&self) -> &[T] {
        self.as_slice()
    }
}

impl<T: Word32> std::ops::DerefMut for CompactList<T> {
    fn deref_mut(&mut self) -> &mut [T] {
        self.as_mut_slice()
    }
}

impl<T: Word32 + std::fmt::Debug> std::fmt::Debug for CompactList<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl<T: Word32 + PartialEq> PartialEq for CompactList<T> {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl<T: Word32 + Eq> Eq for CompactList<T> {}

impl<T: Word32 + PartialEq> PartialEq<Vec<T>> for CompactList<T> {
    fn eq(&self, other: &Vec<T>) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl<T: Word32 + PartialEq> PartialEq<[T]> for CompactList<T> {
    fn eq(&self, other: &[T]) -> bool {
        self.as_slice() == other
    }
}

impl<T: Word32 + PartialEq> PartialEq<&[T]> for CompactList<T> {
    fn eq(&self, other: &&[T]) -> bool {
        self.as_slice() == *other
    }
}

impl<T: Word32 + PartialEq, const N: usize> PartialEq<[T; N]> for CompactList<T> {
    fn eq(&self, other: &[T; N]) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl<T: Word32 + std::hash::Hash> std::hash::Hash for CompactList<T> {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.as_slice().hash(state)
    }
}

impl<T: Word32> From<&[T]> for CompactList<T> {
    fn from(items: &[T]) -> Self {
        let mut out = CompactList::new();
        out.assign(items);
        out
    }
}

impl<T: Word32, const N: usize> From<[T; N]> for CompactList<T> {
    fn from(items: [T; N]) -> Self {
        CompactList::from(&items[..])
    }
}

impl<T: Word32> From<Vec<T>> for CompactList<T> {
    fn from(items: Vec<T>) -> Self {
        CompactList::from(&items[..])
    }
}

impl<T: Word32> From<thin_vec::ThinVec<T>> for CompactList<T> {
    fn from(items: thin_vec::ThinVec<T>) -> Self {
        CompactList::from(&items[..])
    }
}

impl<T: Word32> FromIterator<T> for CompactList<T> {
    fn from_iter<I: IntoIterator<Item = T>>(iter: I) -> Self {
        let mut out = CompactList::new();
        out.extend(iter);
        out.shrink_to_fit();
        out
    }
}

impl<T: Word32> Extend<T> for CompactList<T> {
    fn extend<I: IntoIterator<Item = T>>(&mut self, iter: I) {
        for item in iter {
            self.push(item);
        }
    }
}

impl<'a, T: Word32 + 'a> Extend<&'a T> for CompactList<T> {
    fn extend<I: IntoIterator<Item = &'a T>>(&mut self, iter: I) {
        for item in iter {
            self.push(*item);
        }
    }
}

impl<'a, T: Word32> IntoIterator for &'a CompactList<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

impl<'a, T: Word32> IntoIterator for &'a mut CompactList<T> {
    type Item = &'a mut T;
    type IntoIter = std::slice::IterMut<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.as_mut_slice().iter_mut()
    }
}

/// The elements of a list by value, front to back.
pub struct IntoIter<T: Word32> {
    list: CompactList<T>,
    next: usize,
}

impl<T: Word32> Iterator for IntoIter<T> {
    type Item = T;
    fn next(&mut self) -> Option<T> {
        let item = self.list.as_slice().get(self.next).copied()?;
        self.next += 1;
        Some(item)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.list.len() - self.next;
        (left, Some(left))
    }
}

impl<T: Word32> ExactSizeIterator for IntoIter<T> {}

impl<T: Word32> IntoIterator for CompactList<T> {
    type Item = T;
    type IntoIter = IntoIter<T>;
    fn into_iter(self) -> IntoIter<T> {
        IntoIter {
            list: self,
            next: 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_compact_list_is_one_word_and_keeps_short_lists_inline() {
        assert_eq!(std::mem::size_of::<CompactList<u32>>(), 8);
        let mut list = CompactList::<u32>::new();
        assert!(list.block().is_none() && list.is_empty());
        list.push(7);
        assert!(list.block().is_none());
        assert_eq!(&list[..], &[7]);
        list.push(8);
        assert!(list.block().is_some());
        assert_eq!(&list[..], &[7, 8]);
        list.pop();
        assert!(list.block().is_none(), "one element moves back inline");
        assert_eq!(&list[..], &[7]);
        assert_eq!(list.pop(), Some(7));
        assert_eq!(list.pop(), None);
        assert!(list.is_empty());
    }

    /// Every operation against a `Vec` doing the same, over a fixed
    /// pseudo-random sequence (the list code is the unsafe part of the task).
    #[test]
    fn every_operation_agrees_with_a_vec() {
        let mut list = CompactList::<u32>::new();
        let mut model: Vec<u32> = Vec::new();
        let mut seed = 0x9e37_79b9_u32;
        let mut clones = Vec::new();
        for step in 0..20_000 {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            let value = seed % 64;
            match seed % 11 {
                0..=3 => {
                    list.push(value);
                    model.push(value);
                }
                4 => assert_eq!(list.pop(), model.pop()),
                5 => {
                    let keep = |x: &u32| x % 3 != value % 3;
                    list.retain(keep);
                    model.retain(keep);
                }
                6 => {
                    list.sort_unstable();
                    list.dedup();
                    model.sort_unstable();
                    model.dedup();
                }
                7 => {
                    list.shrink_to_fit();
                    let at = (value as usize).min(model.len());
                    list.truncate(at);
                    model.truncate(at);
                }
                8 => {
                    if let Some(first) = list.first_mut() {
                        *first = value;
                        model[0] = value;
                    }
                }
                9 => clones.push((list.clone(), model.clone())),
                _ => {
                    if step % 500 == 0 {
                        list.clear();
                        model.clear();
                    }
                    list.extend([value, value + 1]);
                    model.extend([value, value + 1]);
                }
            }
            assert_eq!(&list[..], &model[..]);
            assert_eq!(list.len(), model.len());
            if clones.len() > 64 {
                clones.clear();
            }
        }
        for (copy, expected) in &clones {
            assert_eq!(
                &copy[..],
                &expected[..],
                "clones stay valid after the original changed"
            );
        }
        let collected: Vec<u32> = list.clone().into_iter().collect();
        assert_eq!(collected, model);
        let built: CompactList<u32> = model.iter().copied().collect();
        assert_eq!(built, list);
        assert_eq!(CompactList::from(model.clone()), list);
    }

    #[test]
    fn a_list_moved_between_threads_stays_valid() {
        let list: CompactList<u32> = (0..100).collect();
        let back = std::thread::spawn(move || list).join().expect("thread");
        assert_eq!(back.iter().copied().sum::<u32>(), 4950);
    }
}
