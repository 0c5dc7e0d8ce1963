//! Progress reports of the long computations: each map says which step it is at (`stage`, a
//! short fixed name such as `"sphere refinement"`) and how far that step has got (`fraction`, from
//! 0 to 1: the share of a known amount of work, or for an iteration the share of the way from its
//! first residual to its tolerance on a log scale, see [`convergence`]).
//!
//! The reports go to the observer installed by [`observe`] on the calling thread; computations
//! that hand a loop to the thread pool carry the observer there with [`current`] and [`observe`].
//! Without an observer a report costs a thread-local read. An observer is called on the thread
//! doing the work, between steps, holding no lock of the library's; it may stop the computation by
//! unwinding (`std::panic::resume_unwind`): nothing the library keeps outlives the call, so the
//! caller that catches the unwind loses only that call's work.

use std::cell::RefCell;
use std::sync::Arc;

/// Who hears the reports: called with the stage and the fraction of it done.
pub type Observer = Arc<dyn Fn(&'static str, f64) + Send + Sync>;

thread_local! {
    static OBSERVER: RefCell<Option<Observer>> = const { RefCell::new(None) };
}

/// Runs `work` with `observer` hearing the reports made on this thread (`None`: nobody), then
/// puts back the observer there was before, also when `work` unwinds.
pub fn observe<T>(observer: Option<Observer>, work: impl FnOnce() -> T) -> T {
    struct Restore(Option<Observer>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let previous = self.0.take();
            OBSERVER.with(|o| *o.borrow_mut() = previous);
        }
    }
    let _restore = Restore(OBSERVER.with(|o| o.replace(observer)));
    work()
}

/// The observer of this thread, to install on the threads a computation hands work to.
pub fn current() -> Option<Observer> {
    OBSERVER.with(|o| o.borrow().clone())
}

/// `rayon::join(a, b)` with this thread's observer hearing the reports of both computations (the
/// pool may run `b`, or `a`, on another thread, which has no observer of its own). An observer
/// that unwinds in either stops the join: the unwind reaches the caller once both have returned,
/// as `rayon::join` passes on a panic.
pub fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    let (for_a, for_b) = (current(), current());
    rayon::join(move || observe(for_a, a), move || observe(for_b, b))
}

/// Tells this thread's observer, if any, that `stage` is `fraction` done (clamped to `[0, 1]`;
/// NaN is 0).
pub fn report(stage: &'static str, fraction: f64) {
    if let Some(observer) = current() {
        let fraction = if fraction.is_nan() {
            0.0
        } else {
            fraction.clamp(0.0, 1.0)
        };
        observer(stage, fraction);
    }
}

/// How far an iteration driving a residual from `initial` down to `tolerance` has got at
/// `residual`, on a log scale: `log(initial / residual) / log(initial / tolerance)` in `[0, 1]`
/// (1 once the residual is at the tolerance; 0 while it is not below `initial`).
pub fn convergence(initial: f64, residual: f64, tolerance: f64) -> f64 {
    if residual.is_nan() {
        return 0.0;
    }
    if residual <= tolerance {
        return 1.0;
    }
    if initial.is_nan() || initial <= tolerance || residual >= initial {
        return 0.0;
    }
    ((initial / residual).ln() / (initial / tolerance).ln()).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn reports_reach_the_observer_of_the_thread_and_stop_after() {
        let heard = Arc::new(Mutex::new(Vec::new()));
        let sink = heard.clone();
        let observer: Observer = Arc::new(move |stage, fraction| {
            sink.lock().unwrap().push((stage, fraction));
        });
        let value = observe(Some(observer), || {
            report("a", 0.25);
            report("a", 2.0);
            report("b", f64::NAN);
            7
        });
        report("after", 0.5);
        assert_eq!(value, 7);
        assert_eq!(
            *heard.lock().unwrap(),
            vec![("a", 0.25), ("a", 1.0), ("b", 0.0)]
        );
        assert!(current().is_none());
    }

    #[test]
    fn an_unwinding_observer_stops_the_work_and_is_removed() {
        let observer: Observer = Arc::new(|_, _| std::panic::resume_unwind(Box::new("stop")));
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            observe(Some(observer), || {
                report("step", 0.5);
                unreachable!("the observer stops the work");
            })
        }));
        let payload = outcome.unwrap_err();
        assert_eq!(payload.downcast_ref::<&str>(), Some(&"stop"));
        assert!(current().is_none());
    }

    #[test]
    fn both_sides_of_a_join_report_to_the_caller_and_an_unwind_stops_it() {
        let heard = Arc::new(Mutex::new(Vec::new()));
        let sink = heard.clone();
        let observer: Observer = Arc::new(move |stage, _| sink.lock().unwrap().push(stage));
        // A pool of two threads, each side of the join waiting for the other to start, so that
        // they run on different threads.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let started = std::sync::Barrier::new(2);
        let threads = pool.install(|| {
            observe(Some(observer), || {
                join(
                    || {
                        started.wait();
                        report("a", 1.0);
                        std::thread::current().id()
                    },
                    || {
                        started.wait();
                        report("b", 1.0);
                        std::thread::current().id()
                    },
                )
            })
        });
        assert_ne!(threads.0, threads.1);
        let mut stages = heard.lock().unwrap().clone();
        stages.sort_unstable();
        assert_eq!(stages, vec!["a", "b"]);

        let stop: Observer = Arc::new(|stage, _| {
            if stage == "b" {
                std::panic::resume_unwind(Box::new("stop"))
            }
        });
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            pool.install(|| {
                observe(Some(stop), || {
                    join(
                        || report("a", 1.0),
                        || {
                            report("b", 1.0);
                            unreachable!("the observer stops this side");
                        },
                    )
                })
            })
        }));
        assert_eq!(outcome.unwrap_err().downcast_ref::<&str>(), Some(&"stop"));
    }

    #[test]
    fn convergence_is_the_share_of_the_way_on_a_log_scale() {
        assert_eq!(convergence(1.0, 1.0, 1e-10), 0.0);
        assert!((convergence(1.0, 1e-5, 1e-10) - 0.5).abs() < 1e-12);
        assert_eq!(convergence(1.0, 1e-11, 1e-10), 1.0);
        assert_eq!(convergence(1.0, 10.0, 1e-10), 0.0);
        assert_eq!(convergence(1e-12, 1e-12, 1e-10), 1.0);
        assert_eq!(convergence(1.0, f64::NAN, 1e-10), 0.0);
    }
}
