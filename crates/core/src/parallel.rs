//! Work spread over the machine's cores with scoped threads, as many as the caller hands over.

use std::cell::Cell;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

thread_local! {
    /// The threads each spread of work started on this thread may use; 0 is one per core.
    static THREADS: Cell<usize> = const { Cell::new(0) };
}

/// The cores of this machine, asked once: the standard library reads the scheduler's affinity
/// and the control group's quota each time, and a solve spreads hundreds of products.
pub fn cores() -> usize {
    static CORES: OnceLock<usize> = OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// Runs `work` with every spread of work in it (and in the threads those start) on at most
/// `threads` threads: the app leaves a core to drawing frames, and the class report, which checks
/// a model per core, gives each check one.
///
/// ```
/// use printready_core::parallel::{map, with_threads};
///
/// let doubled = with_threads(1, || map(&[1, 2, 3], |x| x * 2));
/// assert_eq!(doubled, vec![2, 4, 6]);
/// ```
pub fn with_threads<R>(threads: usize, work: impl FnOnce() -> R) -> R {
    let before = THREADS.replace(threads.max(1));
    let result = work();
    THREADS.set(before);
    result
}

/// `work`, to run on a thread this one starts as it would here: with the threads
/// [`with_threads`] allows (a spread inside a spread shares this one's), in this thread's timing
/// recording.
pub fn carried<R>(work: impl FnOnce() -> R + Send) -> impl FnOnce() -> R + Send {
    let (threads, recording) = (THREADS.get(), crate::timing::current());
    move || {
        THREADS.set(threads);
        crate::timing::with(recording, work)
    }
}

/// `a()` and `b()` at once, `b` on this thread, `a` on one it starts (carried, as [`carried`]
/// says).
pub fn join<A: Send, B>(a: impl FnOnce() -> A + Send, b: impl FnOnce() -> B) -> (A, B) {
    std::thread::scope(|scope| {
        let a = scope.spawn(carried(a));
        let b = b();
        (a.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)), b)
    })
}

/// `f` of every item, in order, computed on as many threads as there are cores (or as
/// [`with_threads`] allows); each thread takes the next item when it is done with one, so
/// uneven items still keep every core busy.
pub fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = allowed().clamp(1, items.len().max(1));
    let next = AtomicUsize::new(0);
    let mut results: Vec<Option<R>> = (0..items.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(carried(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(item) = items.get(i) else { break };
                        done.push((i, f(item)));
                    }
                    done
                }))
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

/// `f(start, chunk)` on `items` cut into one run of neighbours a thread (as many threads as
/// [`map`] would use), `start` being the chunk's first index: for work on many small items, where
/// taking them one at a time would cost more than the work.
///
/// ```
/// let mut squares = vec![0; 100];
/// printready_core::parallel::chunks(&mut squares, |start, chunk| {
///     chunk.iter_mut().enumerate().for_each(|(n, x)| *x = (start + n) * (start + n));
/// });
/// assert_eq!(squares[9], 81);
/// ```
pub fn chunks<T: Send>(items: &mut [T], f: impl Fn(usize, &mut [T]) + Sync) {
    let length = items.len().div_ceil(allowed().max(1)).max(1);
    std::thread::scope(|scope| {
        let mut parts = items.chunks_mut(length).enumerate();
        let first = parts.next();
        for (n, chunk) in parts {
            let f = &f;
            scope.spawn(carried(move || f(n * length, chunk)));
        }
        if let Some((_, chunk)) = first {
            f(0, chunk);
        }
    });
}

/// The threads a spread of work may use here.
fn allowed() -> usize {
    match THREADS.get() {
        0 => cores(),
        n => n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The most threads seen working at once by `map` on `items` items under `with_threads(n)`.
    fn most_at_once(n: usize, items: usize) -> usize {
        let (now, most) = (AtomicUsize::new(0), AtomicUsize::new(0));
        with_threads(n, || {
            map(&vec![(); items], |_| {
                let at_once = now.fetch_add(1, Ordering::SeqCst) + 1;
                most.fetch_max(at_once, Ordering::SeqCst);
                std::thread::sleep(std::time::Duration::from_millis(5));
                now.fetch_sub(1, Ordering::SeqCst);
            })
        });
        most.load(Ordering::SeqCst)
    }

    #[test]
    fn the_threads_handed_over_are_the_most_used() {
        assert_eq!(most_at_once(1, 8), 1);
        assert!(most_at_once(2, 8) <= 2);
    }

    #[test]
    fn join_gives_both_results_and_carries_the_cap() {
        let (a, b) = with_threads(1, || join(|| THREADS.get(), || 2));
        assert_eq!((a, b), (1, 2));
    }

    #[test]
    fn the_cap_ends_with_the_work() {
        with_threads(1, || assert_eq!(THREADS.get(), 1));
        assert_eq!(THREADS.get(), 0);
    }

    #[test]
    fn a_thread_started_with_carried_work_keeps_the_cap() {
        let started = |work: Box<dyn FnOnce() -> usize + Send>| std::thread::scope(|s| s.spawn(work).join().unwrap());
        assert_eq!(with_threads(1, || started(Box::new(carried(|| THREADS.get())))), 1);
        // Without it the new thread knows nothing of the cap: all the cores.
        assert_eq!(with_threads(1, || started(Box::new(|| THREADS.get()))), 0);
    }
}
