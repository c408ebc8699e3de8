//! The Rerun `.rrd` sink (feature `rerun`, DESIGN §5): the only module of the planner that names
//! Rerun types.
//!
//! [`RrdRecorder`] implements [`Recorder`] and writes every stage to a recording whose entity
//! paths and timelines ([`layout`]) are a public contract, documented in `recordings/README.md`:
//! 1. [`RrdRecorder::create`] opens a temporary file next to the final path (a hidden
//!    `.<stem>.<pid>-<n>.rrd.tmp`);
//! 2. every [`Recorder`] event logs its entities (static geometry through `log_static`, the rest
//!    on the `stage`, `generation` or `sim_time` timeline);
//! 3. [`RrdRecorder::finish`] sends the default [`blueprint`] chosen from what was logged
//!    (GA generations, a replay), flushes, writes the footer, syncs and renames the file into place;
//!    dropping an unfinished recorder removes the temporary file, so no partial `.rrd` ever
//!    appears under the final name.
//!
//! Recordings are always written, whatever the `RERUN` environment variable says; only the
//! default blueprint is left out under `RERUN=off` (Rerun 0.36.3 cannot build one then).

pub mod blueprint;
mod concave;
pub mod depth;
pub mod layout;
mod log;
pub mod palette;
mod sink;
pub mod spatial;
mod verify;

pub use palette::finger_color;

use crate::boundary::BoundaryCloud;
use crate::convexify::Convexified;
use crate::etplanning::{Attempt, AttemptObserver};
use crate::hull::RoundedConvex;
use crate::input::Shape;
use crate::outcome::PlanReport;
use crate::pivots::Pivots;
use crate::recorder::{Recorder, ReplayFrame, VerifyEvent};
use crate::search::ga::GenerationReport;
use crate::search::SearchObserver;
use rerun::{RecordingStream, RecordingStreamBuilder};
use sink::{EncoderSink, SinkState};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// Why a recording could not be written; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The path cannot hold a recording (no file name, or a directory).
    #[error("{0}: not a valid recording path")]
    BadPath(PathBuf),
    /// The temporary file could not be created.
    #[error("{path}: cannot create the recording: {source}")]
    Create {
        /// Final path of the recording.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Rerun failed to start, serialise or write the stream.
    #[error("{path}: cannot write the recording: {message}")]
    Write {
        /// Final path of the recording.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The complete file could not be renamed into place.
    #[error("{path}: cannot move the finished recording into place: {source}")]
    Rename {
        /// Final path of the recording.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// Writes a Rerun recording of every stage to a file, atomically (see the module docs).
pub struct RrdRecorder {
    sink: Arc<SinkState>,
    path: PathBuf,
    temp: PathBuf,
    logger: log::Logger,
    finished: bool,
}

static TEMP_COUNTER: AtomicUsize = AtomicUsize::new(0);

/// The temporary name next to `path`: `.<file name>.<pid>-<n>.rrd.tmp`.
fn temp_path(path: &Path) -> Result<PathBuf, RecordingError> {
    let name = path
        .file_name()
        .ok_or_else(|| RecordingError::BadPath(path.to_path_buf()))?;
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let temp = format!(
        ".{}.{}-{n}.rrd.tmp",
        name.to_string_lossy(),
        std::process::id()
    );
    Ok(path.with_file_name(temp))
}

impl RrdRecorder {
    /// Starts a recording that will appear at `path` when [finished](Self::finish); until then it
    /// is written to a temporary file in the same directory. `app_id` is Rerun's application id.
    pub fn create(path: &Path, app_id: &str) -> Result<Self, RecordingError> {
        if path.is_dir() {
            return Err(RecordingError::BadPath(path.to_path_buf()));
        }
        let temp = temp_path(path)?;
        let file = std::fs::File::create(&temp).map_err(|source| RecordingError::Create {
            path: path.to_path_buf(),
            source,
        })?;
        let write_err = |message: String| RecordingError::Write {
            path: path.to_path_buf(),
            message,
        };
        let opened = SinkState::new(file)
            .map_err(|e| write_err(e.to_string()))
            .and_then(|sink| {
                let stream = open_stream(app_id, &sink).map_err(write_err)?;
                Ok((sink, stream))
            });
        match opened {
            Ok((sink, stream)) => Ok(Self {
                logger: log::Logger::new(stream),
                sink,
                path: path.to_path_buf(),
                temp,
                finished: false,
            }),
            Err(e) => {
                let _ = std::fs::remove_file(&temp);
                Err(e)
            }
        }
    }

    /// The final path of the recording.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary file the recording is written to until it is finished.
    pub fn temp_path(&self) -> &Path {
        &self.temp
    }

    /// Flushes, writes the footer, syncs, and renames the file into place atomically. On error
    /// the temporary file is removed and nothing appears at the final path.
    pub fn finish(mut self) -> Result<(), RecordingError> {
        let result = self.finish_inner();
        if result.is_err() {
            self.abandon();
        }
        self.finished = true;
        result
    }

    fn finish_inner(&mut self) -> Result<(), RecordingError> {
        let write_err = |message: String| RecordingError::Write {
            path: self.path.clone(),
            message,
        };
        if let Some(e) = self.logger.error() {
            return Err(write_err(e));
        }
        let contents = self.logger.wrap_up();
        // Rerun 0.36.3 builds blueprint messages through an internal stream that obeys
        // `RERUN=off` and panics when it is disabled; without Rerun enabled the recording has
        // no blueprint.
        if rerun::decide_logging_enabled(true) {
            if let Some(stream) = self.logger.stream() {
                blueprint::default_blueprint(contents)
                    .send(
                        stream,
                        // Active, not only default: by the time the end of the file is read the
                        // viewer has made a heuristic layout, which a default would not replace.
                        rerun::blueprint::BlueprintActivation {
                            make_active: true,
                            make_default: true,
                        },
                    )
                    .map_err(|e| write_err(e.to_string()))?;
            }
        }
        self.logger.flush().map_err(write_err)?;
        self.logger.close();
        self.sink.finish().map_err(write_err)?;
        std::fs::rename(&self.temp, &self.path).map_err(|source| RecordingError::Rename {
            path: self.path.clone(),
            source,
        })
    }

    /// Stops the stream and removes the temporary file.
    fn abandon(&mut self) {
        self.logger.close();
        self.sink.abandon();
        let _ = std::fs::remove_file(&self.temp);
    }
}

/// A recording stream (always enabled) writing into `sink`; the default blueprint is sent when
/// the recording is finished, chosen from what it holds.
fn open_stream(app_id: &str, sink: &Arc<SinkState>) -> Result<RecordingStream, String> {
    // `into_args` + `RecordingStream::new` is what the builder's own sinks do, minus the
    // `RERUN=off` check: a recording asked for with `--save` is always written.
    let app = rerun::ApplicationId::try_new(app_id)
        .map_err(|e| format!("application id {app_id:?}: {e}"))?;
    let builder = RecordingStreamBuilder::new(app);
    let (_enabled, store_info, properties, batcher, hooks, _blueprint) = builder.into_args();
    let stream = RecordingStream::new(
        store_info,
        properties,
        batcher,
        hooks,
        Box::new(EncoderSink(sink.clone())),
    )
    .map_err(|e| e.to_string())?;
    Ok(stream)
}

impl Drop for RrdRecorder {
    fn drop(&mut self) {
        // After `finish` the file was renamed (or already removed): nothing to do.
        if !self.finished {
            self.abandon();
        }
    }
}

impl SearchObserver for RrdRecorder {
    fn generation(&mut self, report: &GenerationReport) {
        self.logger.generation(report);
    }
}

impl AttemptObserver for RrdRecorder {
    fn attempt(&mut self, attempt: &Attempt) {
        self.logger.attempt(attempt);
    }
}

impl Recorder for RrdRecorder {
    fn boundary(&mut self, shape: &Shape, cloud: &BoundaryCloud) {
        self.logger.boundary(shape, cloud);
    }
    fn convexify(&mut self, convexified: &Convexified) {
        self.logger.convexify(convexified);
    }
    fn pivots(&mut self, pivots: &Pivots) {
        self.logger.pivots(pivots);
    }
    fn cspace(&mut self, difference_body: &RoundedConvex) {
        self.logger.cspace(difference_body);
    }
    fn outcome(&mut self, report: &PlanReport) {
        let summary = crate::report::summary_markdown(report);
        // The plan's margin, not the drawn set's: for a concave target the fingers moved into
        // pockets, and `b` is the hull plan's (`b_hull`), as the summary says.
        match (report.plan(), report.geometry()) {
            (Some(p), Some(g)) => self.logger.plan(&g, p.margin, &summary),
            _ => self.logger.no_cage(&summary),
        }
        if let Some(c) = &report.concave {
            self.logger.concave(report, c);
        }
    }
    fn replay_frame(&mut self, frame: &ReplayFrame) {
        self.logger.replay_frame(frame);
    }
    fn replay_verdict(&mut self, verdict: &str) {
        self.logger.replay_verdict(verdict);
    }
    fn spatial_plan(
        &mut self,
        solid: &crate::spatial::mesh::Solid,
        plan: &crate::spatial::etplanning::SpatialPlan,
    ) {
        self.logger.spatial_plan(solid, plan);
    }
    fn verification(&mut self, event: &VerifyEvent<'_>) {
        self.logger.verification(event);
    }
}
