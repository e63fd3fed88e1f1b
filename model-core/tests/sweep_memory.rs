//! Bounded sweep memory: the peak heap of a sweep grows with the number of values only by the
//! result (16 bytes per track and value, plus the waves), not by the eigenvectors of every
//! point, which a 66-dof brake needs 70 kB for.
//!
//! The heap is measured by a counting global allocator; this file holds one test so that no
//! other test allocates at the same time.

use model_core::studies::{sweep, SweepOptions};
use model_core::{brakes, RuntimeModel};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The slot of coefficient `name` of `model` (names are resolved once; studies take slots).
fn slot<M: model_core::Model + ?Sized>(model: &M, name: &str) -> model_core::Slot {
    model.slot(name).expect(name)
}

/// The system allocator, counting live bytes and their peak.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call forwards to the system allocator unchanged; the counters are only
// bookkeeping (a global allocator can only be written with `unsafe impl`).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc(layout);
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout);
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Peak heap above the level before the sweep, and the number of values solved.
fn peak_of(steps: usize) -> (usize, usize) {
    let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
    let values: Vec<f64> = (0..steps)
        .map(|i| 0.7 * i as f64 / (steps - 1) as f64)
        .collect();
    let options = SweepOptions {
        vectors_everywhere: true,
        ..Default::default()
    };
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let r = sweep(&brake, slot(&brake, "mu"), &values, &options).unwrap();
    let peak = PEAK.load(Ordering::Relaxed) - base;
    (peak, r.values.len())
}

#[test]
fn peak_memory_of_a_vectors_everywhere_sweep_does_not_grow_with_the_vectors() {
    let (small, n_small) = peak_of(300);
    let (large, n_large) = peak_of(1500);
    // What the result may add per value: s (16 B) and a wave (40 B) per track, 66 tracks, with
    // room for the vectors' doubling.
    let per_value = 2 * 66 * (16 + 40) + 64;
    let grown = large.saturating_sub(small);
    let allowed = per_value * (n_large - n_small);
    // Holding every point's eigenvectors (66 x 66 complex) would add 70 kB per value.
    let vectors = 66 * 66 * 16 * (n_large - n_small);
    println!(
        "peak {small} B at {n_small} values, {large} B at {n_large}: grew {grown} B \
         (allowed {allowed}, every vector kept would be {vectors})"
    );
    assert!(grown <= allowed, "grew {grown} B, allowed {allowed} B");
}
