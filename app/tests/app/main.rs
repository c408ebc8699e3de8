//! The app's test binary: the viewer under egui_kittest ([`ui`]) and the `caging` binary as a
//! process ([`process`], [`plan3d`]).

mod plan3d;
mod process;
mod ui;
/// The viewer on a depth frame (issue 11).
mod ui_depth;
mod view3d;

/// Rerun's reader of `.rrd` files, shared with the end-to-end suite (`tests/rrd.rs`).
#[path = "../../../tests/rrd.rs"]
#[allow(dead_code)]
mod rrd;

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A fresh scratch directory, removed when dropped.
pub(crate) struct TempDir(PathBuf);

static COUNTER: AtomicUsize = AtomicUsize::new(0);

impl TempDir {
    /// Creates `$TMPDIR/caging-app-<pid>-<n>-<label>`.
    pub(crate) fn new(label: &str) -> Self {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("caging-app-{}-{n}-{label}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create scratch dir");
        Self(dir)
    }

    /// `name` inside the directory.
    pub(crate) fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// Names of the files in the directory, sorted.
    pub(crate) fn files(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&self.0)
            .expect("read scratch dir")
            .map(|e| {
                e.expect("dir entry")
                    .file_name()
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        names.sort();
        names
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Waits (up to two minutes) until the thread of the plan Esc cancelled has returned: the
/// planner itself stopped, not only the viewer's interest in its result.
pub(crate) fn wait_for_cancelled_plan(app: &caging_app::viewer::ViewerApp) {
    let start = std::time::Instant::now();
    while app.cancelled_plan_stopped() != Some(true) {
        assert!(
            start.elapsed().as_secs() < 120,
            "the cancelled GA kept running"
        );
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}
