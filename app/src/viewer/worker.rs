//! Long work off the UI thread: a job runs on its own thread, reports progress through an
//! atomic counter and hands its result back through a channel; the UI polls it every frame.
//!
//! Cancelling detaches the job: the UI stops waiting at once and the result is discarded when
//! it arrives (the planner's searches have no cancellation point, so the thread runs to its end).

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
    started: Instant,
}

impl<T: Send + 'static> Job<T> {
    /// Starts `work` on a new thread; it gets a tick function for progress. `ctx` is asked to
    /// repaint on every tick and at the end, so the window updates while it runs.
    pub fn spawn(
        label: impl Into<String>,
        total: usize,
        ctx: &egui::Context,
        work: impl FnOnce(Box<dyn Fn(usize) + Send>) -> T + Send + 'static,
    ) -> Self {
        let (tx, rx) = mpsc::channel();
        let done = Arc::new(AtomicUsize::new(0));
        let cancelled = Arc::new(AtomicBool::new(false));
        let (d, c, ctx1, ctx2) = (done.clone(), cancelled.clone(), ctx.clone(), ctx.clone());
        std::thread::spawn(move || {
            let tick = Box::new(move |n: usize| {
                d.store(n, Ordering::Relaxed);
                ctx1.request_repaint();
            });
            let out = work(tick);
            if !c.load(Ordering::Relaxed) {
                let _ = tx.send(out);
            }
            ctx2.request_repaint();
        });
        Self {
            label: label.into(),
            total,
            rx,
            done,
            cancelled,
            started: Instant::now(),
        }
    }

    /// The result, once finished.
    pub fn poll(&self) -> Option<T> {
        self.rx.try_recv().ok()
    }

    /// Stops waiting for the job; its result will be dropped.
    pub fn cancel(&self) {
        self.cancelled.store(true, Ordering::Relaxed);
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
