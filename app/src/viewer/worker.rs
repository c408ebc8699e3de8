//! Long work off the UI thread: a job runs on its own thread, reports progress through an
//! atomic counter and hands its result back through a channel; the UI polls it every frame.
//!
//! Cancelling (Esc) sets the job's [`CancelFlag`], which the planner's searches poll between
//! units of work (a start index, a generation), so the thread stops soon after; the UI stops
//! waiting at once and a result that still arrives is discarded.

use caging_planner::search::CancelFlag;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Instant;

/// A running background job producing a `T`.
pub struct Job<T> {
    /// What it does (shown next to the progress bar).
    pub label: String,
    /// Expected number of progress ticks (0 when unknown).
    pub total: usize,
    rx: mpsc::Receiver<T>,
    done: Arc<AtomicUsize>,
    cancelled: Arc<AtomicBool>,
    flag: CancelFlag,
    finished: Arc<AtomicBool>,
    started: Instant,
}

impl<T: Send + 'static> Job<T> {
    /// Starts `work` on a new thread; it gets a tick function for progress and the job's
    /// [`CancelFlag`] to hand to the planner. `ctx` is asked to repaint on every tick and at the
    /// end, so the window updates while it runs.
    pub fn spawn(
        label: impl Into<String>,
        total: usize,
        ctx: &egui::Context,
        work: impl FnOnce(Box<dyn Fn(usize) + Send>, CancelFlag) -> T + Send + 'static,
    ) -> Self {
        let (tx, rx) = mpsc::channel();
        let done = Arc::new(AtomicUsize::new(0));
        let cancelled = Arc::new(AtomicBool::new(false));
        let finished = Arc::new(AtomicBool::new(false));
        let flag = CancelFlag::default();
        let (d, c, ctx1, ctx2) = (done.clone(), cancelled.clone(), ctx.clone(), ctx.clone());
        let (f, fin) = (flag.clone(), finished.clone());
        std::thread::spawn(move || {
            let tick = Box::new(move |n: usize| {
                d.store(n, Ordering::Relaxed);
                ctx1.request_repaint();
            });
            let out = work(tick, f);
            if !c.load(Ordering::Relaxed) {
                let _ = tx.send(out);
            }
            fin.store(true, Ordering::Release);
            ctx2.request_repaint();
        });
        Self {
            label: label.into(),
            total,
            rx,
            done,
            cancelled,
            flag,
            finished,
            started: Instant::now(),
        }
    }

    /// The result, once finished.
    pub fn poll(&self) -> Option<T> {
        self.rx.try_recv().ok()
    }

    /// Stops the job: its [`CancelFlag`] is set (the planner stops at its next check) and its
    /// result, should one still arrive, is dropped.
    pub fn cancel(&self) {
        self.cancelled.store(true, Ordering::Relaxed);
        self.flag.cancel();
    }

    /// A handle that tells when the job's thread has returned (after a result or a cancel).
    pub fn finished(&self) -> Arc<AtomicBool> {
        self.finished.clone()
    }

    /// Progress in `[0, 1]`, or `None` when the total is unknown.
    pub fn fraction(&self) -> Option<f32> {
        (self.total > 0)
            .then(|| (self.done.load(Ordering::Relaxed) as f32 / self.total as f32).min(1.0))
    }

    /// Ticks so far.
    pub fn ticks(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    /// Seconds since the start.
    pub fn elapsed(&self) -> f32 {
        self.started.elapsed().as_secs_f32()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use caging_planner::input::builtin;
    use caging_planner::plan::PlanParams;
    use caging_planner::search::SolverKind;

    /// Esc's cancel stops the planner's thread: a GA that would not finish by itself (a
    /// billion generations, no stagnation stop) returns once the flag is set, with the
    /// planner's "cancelled" error.
    #[test]
    fn cancel_stops_an_endless_plan() {
        let mut params = PlanParams {
            solver: SolverKind::Ga,
            ..PlanParams::default()
        };
        params.ga.generations = 1_000_000_000;
        params.ga.stagnation = 1_000_000_000;
        let ctx = egui::Context::default();
        let (tx, rx) = mpsc::channel();
        let job = Job::spawn("planning", 0, &ctx, move |tick, flag| {
            let r = super::super::analysis::analyse_cancellable(
                &builtin::polygon(),
                &params,
                Some(tick),
                flag,
            );
            let _ = tx.send(r.err());
        });
        // Wait until the GA is demonstrably running (generations tick), then cancel.
        while job.ticks() < 5 {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        assert!(!job.finished().load(Ordering::Acquire), "still running");
        job.cancel();
        let err = rx
            .recv_timeout(std::time::Duration::from_secs(120))
            .expect("the cancelled plan returns");
        let err = err.expect("a cancelled plan is an error");
        assert!(err.contains("cancelled"), "{err}");
        assert!(job.poll().is_none(), "a cancelled job's result is dropped");
    }
}
