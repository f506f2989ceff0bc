//! Work spread over the machine's cores with scoped threads.

use std::sync::atomic::{AtomicUsize, Ordering};

/// The most threads one spread of work uses; 0 is one per core.
static MAX_THREADS: AtomicUsize = AtomicUsize::new(0);

/// Caps the threads each spread of the analyses' work uses: the app leaves a core to drawing
/// frames, so a child's model never stutters while it is analysed.
pub fn set_max_threads(threads: usize) {
    MAX_THREADS.store(threads, Ordering::Relaxed);
}

/// The cores of this machine.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `f` of every item, in order, computed on as many threads as there are cores (or as
/// [`set_max_threads`] allows); each thread takes the next item when it is done with one, so
/// uneven items still keep every core busy.
pub fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let cap = match MAX_THREADS.load(Ordering::Relaxed) {
        0 => cores(),
        n => n,
    };
    let threads = cap.clamp(1, items.len().max(1));
    let next = AtomicUsize::new(0);
    let mut results: Vec<Option<R>> = (0..items.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(item) = items.get(i) else { break };
                        done.push((i, f(item)));
                    }
                    done
                })
            })
            .collect();
        for worker in workers {
            let done = worker.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            for (i, r) in done {
                results[i] = Some(r);
            }
        }
    });
    results.into_iter().map(|r| r.expect("every item was taken by a thread")).collect()
}
