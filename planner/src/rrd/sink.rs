//! A Rerun [`LogSink`] that encodes straight into a file and remembers the first error, so that
//! [`super::RrdRecorder::finish`] can report it (Rerun's own `FileSink` only logs write errors
//! on its writer thread and writes the footer when it is dropped).

use rerun::external::re_log_encoding::{CrateVersion, EncodeError, Encoder, EncodingOptions};
use rerun::log::LogMsg;
use rerun::sink::{LogSink, SinkFlushError};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

type FileEncoder = Encoder<BufWriter<File>>;

/// State shared by the sink (owned by the recording stream) and the recorder.
#[derive(Default)]
pub(crate) struct SinkState {
    encoder: Mutex<Option<FileEncoder>>,
    error: Mutex<Option<String>>,
}

impl SinkState {
    /// A state writing an `.rrd` stream (header now) to `file`.
    pub(crate) fn new(file: File) -> Result<Arc<Self>, EncodeError> {
        let encoder = Encoder::new_eager(
            CrateVersion::LOCAL,
            EncodingOptions::PROTOBUF_COMPRESSED,
            BufWriter::new(file),
        )?;
        Ok(Arc::new(Self {
            encoder: Mutex::new(Some(encoder)),
            error: Mutex::new(None),
        }))
    }

    fn record_error(&self, message: String) {
        lock(&self.error).get_or_insert(message);
    }

    /// The first error met while writing, if any.
    pub(crate) fn error(&self) -> Option<String> {
        lock(&self.error).clone()
    }

    /// Writes the end-of-stream marker and the footer, flushes and syncs the file.
    pub(crate) fn finish(&self) -> Result<(), String> {
        if let Some(e) = self.error() {
            return Err(e);
        }
        let mut encoder = lock(&self.encoder)
            .take()
            .ok_or("the recording was already closed")?;
        encoder.finish().map_err(|e| e.to_string())?;
        let writer = encoder.into_inner().map_err(|e| e.to_string())?;
        let file = writer.into_inner().map_err(|e| e.error().to_string())?;
        file.sync_all().map_err(|e| e.to_string())
    }

    /// Closes the file without a footer (the recording is abandoned).
    pub(crate) fn abandon(&self) {
        if let Some(encoder) = lock(&self.encoder).take() {
            if let Ok(mut w) = encoder.into_inner() {
                let _ = w.flush();
            }
        }
    }
}

/// Locks `m`, ignoring poisoning (a panic elsewhere must not hide the recording's state).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The sink handed to the recording stream.
pub(crate) struct EncoderSink(pub(crate) Arc<SinkState>);

impl LogSink for EncoderSink {
    fn send(&self, msg: LogMsg) {
        let mut guard = lock(&self.0.encoder);
        if let Some(encoder) = guard.as_mut() {
            if let Err(e) = encoder.append(&msg) {
                drop(guard);
                self.0.record_error(e.to_string());
            }
        }
    }

    fn flush_blocking(&self, _timeout: Duration) -> Result<(), SinkFlushError> {
        let mut guard = lock(&self.0.encoder);
        let result = match guard.as_mut() {
            Some(encoder) => encoder.flush_blocking().map_err(|e| e.to_string()),
            None => Ok(()),
        };
        drop(guard);
        result.map_err(|m| {
            self.0.record_error(m.clone());
            SinkFlushError::failed(m)
        })
    }
}
