//! A growable buffer of `f64` for recorded outputs. A long run records tens of
//! megabytes, written once into fresh memory; with 4 KiB pages the kernel
//! takes a page fault for every 512 values (measured: 14,000 faults and about
//! a third of the bare bench loop's wall time at 161,290 rows × 43). Large
//! buffers are therefore anonymous mappings advised to use transparent huge
//! pages (2 MiB: 512 times fewer faults); small ones stay on the heap.

use std::ops::{Deref, DerefMut};

use memmap2::{Advice, MmapMut};

/// One transparent huge page on x86-64 and aarch64 with 4 KiB base pages.
const HUGE_PAGE: usize = 2 << 20;

enum Storage {
    Heap(Vec<f64>),
    /// `len` values in use at the front of the mapping.
    Mapped { map: MmapMut, len: usize },
}

pub struct HugePageVec {
    storage: Storage,
}

impl HugePageVec {
    pub fn new() -> HugePageVec {
        HugePageVec { storage: Storage::Heap(Vec::new()) }
    }

    /// Room for `capacity` values without growing.
    pub fn with_capacity(capacity: usize) -> HugePageVec {
        let bytes = capacity.saturating_mul(size_of::<f64>());
        if bytes < HUGE_PAGE {
            return HugePageVec { storage: Storage::Heap(Vec::with_capacity(capacity)) };
        }
        // A whole number of huge pages: the kernel aligns only such anonymous
        // mappings to a huge-page boundary.
        let Some(mapped) = bytes.checked_next_multiple_of(HUGE_PAGE).and_then(|b| MmapMut::map_anon(b).ok()) else {
            return HugePageVec { storage: Storage::Heap(Vec::with_capacity(capacity)) };
        };
        // A hint: where the kernel refuses it the buffer merely keeps small pages.
        let _ = mapped.advise(Advice::HugePage);
        HugePageVec { storage: Storage::Mapped { map: mapped, len: 0 } }
    }

    pub fn capacity(&self) -> usize {
        match &self.storage {
            Storage::Heap(v) => v.capacity(),
            Storage::Mapped { map, .. } => map.len() / size_of::<f64>(),
        }
    }

    /// Room for `additional` more values, growing (at least doubling) if needed.
    pub fn reserve(&mut self, additional: usize) {
        let needed = self.len().checked_add(additional).expect("a recording's length fits in usize");
        if needed <= self.capacity() {
            return;
        }
        if let Storage::Heap(v) = &mut self.storage {
            if needed.saturating_mul(size_of::<f64>()) < HUGE_PAGE {
                v.reserve(additional);
                return;
            }
        }
        let mut grown = HugePageVec::with_capacity(needed.max(2 * self.capacity()));
        grown.extend_from_slice(self);
        *self = grown;
    }

    /// Appends `values`; the common case (room left) inlined, as `Vec`'s is.
    #[inline(always)]
    pub fn extend_from_slice(&mut self, values: &[f64]) {
        match &mut self.storage {
            Storage::Heap(v) if v.len() + values.len() <= v.capacity() => v.extend_from_slice(values),
            Storage::Mapped { map, len } if (*len + values.len()) * size_of::<f64>() <= map.len() => {
                // As bytes: a cast to `u8` needs no alignment check.
                let at = *len * size_of::<f64>();
                map[at..at + size_of_val(values)].copy_from_slice(bytemuck::cast_slice(values));
                *len += values.len();
            }
            _ => self.grow_and_extend(values),
        }
    }

    #[cold]
    #[inline(never)]
    fn grow_and_extend(&mut self, values: &[f64]) {
        self.reserve(values.len());
        self.extend_from_slice(values);
    }

    /// To `len` values, new ones `value`.
    pub fn resize(&mut self, len: usize, value: f64) {
        match len.checked_sub(self.len()) {
            None => self.truncate(len),
            Some(more) => {
                self.reserve(more);
                match &mut self.storage {
                    Storage::Heap(v) => v.resize(len, value),
                    Storage::Mapped { map, len: used } => {
                        as_values(map)[*used..len].fill(value);
                        *used = len;
                    }
                }
            }
        }
    }

    pub fn truncate(&mut self, len: usize) {
        match &mut self.storage {
            Storage::Heap(v) => v.truncate(len),
            Storage::Mapped { len: used, .. } => *used = len.min(*used),
        }
    }
}

/// The mapping's bytes as values: it is page-aligned, so the cast always succeeds.
fn as_values(map: &mut MmapMut) -> &mut [f64] {
    bytemuck::cast_slice_mut(&mut map[..])
}

impl Deref for HugePageVec {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        match &self.storage {
            Storage::Heap(v) => v,
            Storage::Mapped { map, len } => &bytemuck::cast_slice(&map[..])[..*len],
        }
    }
}

impl DerefMut for HugePageVec {
    fn deref_mut(&mut self) -> &mut [f64] {
        match &mut self.storage {
            Storage::Heap(v) => v,
            Storage::Mapped { map, len } => &mut as_values(map)[..*len],
        }
    }
}

impl Default for HugePageVec {
    fn default() -> HugePageVec {
        HugePageVec::new()
    }
}

impl Clone for HugePageVec {
    fn clone(&self) -> HugePageVec {
        let mut copy = HugePageVec::with_capacity(self.len());
        copy.extend_from_slice(self);
        copy
    }
}

impl PartialEq for HugePageVec {
    fn eq(&self, other: &HugePageVec) -> bool {
        self[..] == other[..]
    }
}

impl std::fmt::Debug for HugePageVec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self[..].fmt(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against a `Vec` doing the same, across the heap/mapping boundary both ways.
    fn same_as_vec(start_capacity: usize) {
        let mut ours = HugePageVec::with_capacity(start_capacity);
        let mut theirs: Vec<f64> = Vec::new();
        let row: Vec<f64> = (0..43).map(|j| j as f64 * 0.5 - 3.0).collect();
        for i in 0..20_000 {
            let r: Vec<f64> = row.iter().map(|v| v + i as f64).collect();
            ours.extend_from_slice(&r);
            theirs.extend_from_slice(&r);
        }
        assert_eq!(ours[..], theirs[..]);
        assert!(matches!(ours.storage, Storage::Mapped { .. }), "6.9 MB end up in a mapping");
        ours.resize(ours.len() + 1_000_000, -1.5);
        theirs.resize(theirs.len() + 1_000_000, -1.5);
        assert_eq!(ours[..], theirs[..]);
        ours.truncate(7);
        theirs.truncate(7);
        ours[3] = 99.0;
        theirs[3] = 99.0;
        assert_eq!(ours[..], theirs[..]);
        assert_eq!(ours.clone(), ours);
        assert_eq!(format!("{ours:?}"), format!("{theirs:?}"));
    }

    #[test]
    fn grows_from_the_heap_into_a_mapping() {
        same_as_vec(0);
    }

    #[test]
    fn a_mapping_sized_up_front_behaves_as_a_vec() {
        let ours = HugePageVec::with_capacity(20_000 * 43);
        assert!(matches!(ours.storage, Storage::Mapped { .. }), "860,000 values (6.9 MB) are mapped");
        assert!(ours.capacity() >= 20_000 * 43);
        same_as_vec(20_000 * 43);
    }

    #[test]
    fn small_buffers_stay_on_the_heap() {
        assert!(matches!(HugePageVec::with_capacity(1000).storage, Storage::Heap(_)));
    }
}
