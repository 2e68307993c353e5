//! Heap bytes of the whole process, for the peak memory per particle that `ptt-sph bench` and
//! `summary.json` report. The count exists only where a program installs [`Counting`] as its
//! global allocator (the `ptt-sph` binary does); elsewhere the functions return `None`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

/// The system allocator with a count of live and peak bytes.
pub struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(bytes: usize) {
    let now = LIVE.fetch_add(bytes, Relaxed) + bytes;
    PEAK.fetch_max(now, Relaxed);
}

// SAFETY: every call is passed on unchanged to the system allocator; only counters are added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE.fetch_sub(layout.size(), Relaxed);
            grew(new_size);
        }
        p
    }
}

/// Whether [`Counting`] is the global allocator: it has counted the program's allocations so far.
fn counting() -> bool {
    LIVE.load(Relaxed) > 0
}

/// Sets the peak to the live heap and returns it [bytes]; `None` where [`Counting`] is not the
/// global allocator.
pub fn reset_peak() -> Option<usize> {
    let now = LIVE.load(Relaxed);
    PEAK.store(now, Relaxed);
    counting().then_some(now)
}

/// Largest live heap since the last reset [bytes]; `None` where [`Counting`] is not the global
/// allocator.
pub fn peak() -> Option<usize> {
    counting().then(|| PEAK.load(Relaxed))
}

/// The peak heap added since `baseline` (what [`reset_peak`] returned) [bytes].
pub fn peak_since(baseline: Option<usize>) -> Option<usize> {
    Some(peak()?.saturating_sub(baseline?))
}
