//! Heap bytes of the whole process, for the peak memory per particle that `ptt-sph bench` and
//! `summary.json` report. The count exists only where a program installs [`Counting`] as its
//! global allocator (the `ptt-sph` binary does); elsewhere the functions return `None`. Also the
//! memory a run may use, against which a case is checked before it allocates.

use crate::Real;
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

/// Heap bytes a run needs per fluid particle: `ptt-sph bench` measures a peak of 1.1–2.1 kB
/// (channels 1.1–1.2 kB, drops with their plate 2.0–2.1 kB); with a margin.
pub const BYTES_PER_PARTICLE: Real = 2500.0;

/// Where [`available_memory`] reads the memory a run may use.
pub const MEMORY_SOURCE: &str = "MemAvailable of /proc/meminfo, or PTT_SPH_MEMORY=BYTES (K, M, G suffixes)";

/// The memory a run may use [bytes]: `PTT_SPH_MEMORY` when set (e.g. `8G` on a shared machine),
/// else what the system reports available; `None` when neither says.
pub fn available_memory() -> Option<Real> {
    if let Ok(v) = std::env::var("PTT_SPH_MEMORY") {
        let v = v.trim();
        let (digits, unit) = match v.char_indices().last() {
            Some((i, c)) if c.is_ascii_alphabetic() => (&v[..i], c.to_ascii_uppercase()),
            _ => (v, 'B'),
        };
        let factor = match unit {
            'K' => 1e3,
            'M' => 1e6,
            'G' => 1e9,
            _ => 1.0,
        };
        return digits.trim().parse::<Real>().ok().map(|n| n * factor);
    }
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: Real = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// "1.2 MB", "41.3 GB".
pub fn human_bytes(b: Real) -> String {
    match b {
        b if b >= 1e9 => format!("{:.1} GB", b / 1e9),
        b if b >= 1e6 => format!("{:.1} MB", b / 1e6),
        b => format!("{:.0} kB", b / 1e3),
    }
}
