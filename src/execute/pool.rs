//! Parallel work on a chosen number of threads: sweeps' members, map lanes, the figures' rig runs.
//! One rayon pool per call, so `--jobs N` means N threads whatever else runs; results come back in
//! input order (rayon's indexed collect), so output never depends on the thread count.

use rayon::prelude::*;

/// `work(item)` for every item on `threads` threads (at least one), results in item order. Work
/// that itself maps in parallel (rayon's `par_iter`) runs on the same threads.
pub fn map_in_order<T: Sync, R: Send>(threads: usize, items: &[T], work: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.clamp(1, items.len().max(1)))
        .build()
        .expect("a thread pool can be built (threads are available)");
    pool.install(|| items.par_iter().map(&work).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_in_item_order_whatever_the_thread_count() {
        let items: Vec<u64> = (0..200).collect();
        // Uneven work, so that threads finish out of order.
        let slow_square = |&i: &u64| {
            std::thread::sleep(std::time::Duration::from_micros((i * 7919) % 500));
            i * i
        };
        let alone = map_in_order(1, &items, slow_square);
        for threads in [2, 3, 8] {
            assert_eq!(map_in_order(threads, &items, slow_square), alone, "{threads} threads");
        }
    }
}
