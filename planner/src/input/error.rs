//! Typed input errors: every variant names the file and the problem.

use std::fmt;
use std::path::PathBuf;

/// One problem found while validating an outline (validation reports all of them at once).
#[derive(Clone, Debug, PartialEq)]
pub enum Problem {
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// Index of the offending point in the input.
        index: usize,
    },
    /// Fewer than three distinct points remain after removing repeats.
    TooFewPoints {
        /// Number of distinct points found.
        found: usize,
    },
    /// The outline encloses no area (all points collinear or coincident).
    ZeroArea,
    /// Two non-adjacent edges of the outline cross or touch.
    SelfIntersection {
        /// First edge (from point `first` to the next).
        first: usize,
        /// Second edge.
        second: usize,
    },
    /// A circle's radius is not a positive finite number.
    BadRadius(f64),
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::NonFinite { index } => {
                write!(f, "point {index} has a NaN or infinite coordinate")
            }
            Problem::TooFewPoints { found } => {
                write!(f, "fewer than 3 distinct points (found {found})")
            }
            Problem::ZeroArea => write!(f, "the outline has zero area"),
            Problem::SelfIntersection { first, second } => write!(
                f,
                "the outline is self-intersecting (edge {first} crosses edge {second})"
            ),
            Problem::BadRadius(r) => write!(f, "the circle radius {r} is not a positive number"),
        }
    }
}

/// Why a shape file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read the file: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not well-formed JSON.
    #[error("{path}: malformed JSON at line {line}, column {column}: {message}")]
    Json {
        /// The file.
        path: PathBuf,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// The JSON is well-formed but not one of the accepted shape formats.
    #[error("{path}: not a shape file: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is missing or wrong.
        message: String,
    },
    /// The outline failed validation; every problem found is listed.
    #[error("{path}: invalid outline: {}", join(problems))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// All problems found.
        problems: Vec<Problem>,
    },
    /// The image could not be decoded.
    #[error("{path}: cannot decode the image: {message}")]
    Image {
        /// The file.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// The image is larger than any sensible mask.
    #[error("{path}: image too large ({width}×{height} pixels; the limit is {limit} pixels)")]
    ImageTooLarge {
        /// The file.
        path: PathBuf,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
        /// Largest accepted pixel count.
        limit: u64,
    },
    /// The mask has no object pixel (or its largest component is too small to outline).
    #[error("{path}: empty mask: {message}")]
    EmptyMask {
        /// The file.
        path: PathBuf,
        /// What was found.
        message: String,
    },
    /// A PCD header is malformed or inconsistent (missing entry, fields of different counts,
    /// `WIDTH × HEIGHT ≠ POINTS`, an unknown `DATA` kind, …).
    #[error("{path}: bad PCD header: {message}")]
    PcdHeader {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The data ends before the header's promised size.
    #[error("{path}: truncated {what}: expected {expected} bytes, found {found}")]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Which part is short (`binary data`, `compressed data`, `ascii data` (in lines), …).
        what: String,
        /// Bytes (or lines) the header promises.
        expected: u64,
        /// Bytes (or lines) present.
        found: u64,
    },
    /// The data section cannot be decoded (corrupt compression, a non-numeric value, …).
    #[error("{path}: corrupt data: {message}")]
    CorruptData {
        /// The file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// A depth image is not a single-channel 16-bit image.
    #[error(
        "{path}: wrong pixel format {found}: a depth image must be 16-bit greyscale (millimetres)"
    )]
    BitDepth {
        /// The file.
        path: PathBuf,
        /// The colour type found (e.g. `L8`, `Rgb8`).
        found: String,
    },
    /// A colour image does not have the depth image's size.
    #[error("{path}: the colour image is {found_width}×{found_height}, the depth image {width}×{height}")]
    SizeMismatch {
        /// The colour file.
        path: PathBuf,
        /// Depth width.
        width: u32,
        /// Depth height.
        height: u32,
        /// Colour width.
        found_width: u32,
        /// Colour height.
        found_height: u32,
    },
    /// The frame has no pixel with a depth reading.
    #[error("{path}: no valid depth pixel in the {width}×{height} frame")]
    NoValidPixel {
        /// The file.
        path: PathBuf,
        /// Frame width.
        width: usize,
        /// Frame height.
        height: usize,
    },
    /// No support plane was found in a depth frame.
    #[error("{path}: no support plane: {message}")]
    NoPlane {
        /// The file.
        path: PathBuf,
        /// What was found.
        message: String,
    },
    /// A depth frame has no object above its plane that can be a target.
    #[error("{path}: no object: {message}")]
    NoObject {
        /// The file.
        path: PathBuf,
        /// What was found.
        message: String,
    },
    /// The requested object id is not among the frame's objects.
    #[error("{path}: no object {id} (the frame has {count} objects, ids 0..{count})")]
    NoSuchObject {
        /// The file.
        path: PathBuf,
        /// The id asked for.
        id: usize,
        /// Number of objects found.
        count: usize,
    },
    /// The file's extension is not one the planner reads.
    #[error("{path}: unsupported file type (expected .json or .png)")]
    Unsupported {
        /// The file.
        path: PathBuf,
    },
}

fn join(problems: &[Problem]) -> String {
    problems
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}

impl InputError {
    /// The file the error is about.
    pub fn path(&self) -> &std::path::Path {
        match self {
            InputError::Io { path, .. }
            | InputError::Json { path, .. }
            | InputError::Format { path, .. }
            | InputError::Invalid { path, .. }
            | InputError::Image { path, .. }
            | InputError::ImageTooLarge { path, .. }
            | InputError::EmptyMask { path, .. }
            | InputError::PcdHeader { path, .. }
            | InputError::Truncated { path, .. }
            | InputError::CorruptData { path, .. }
            | InputError::BitDepth { path, .. }
            | InputError::SizeMismatch { path, .. }
            | InputError::NoValidPixel { path, .. }
            | InputError::NoPlane { path, .. }
            | InputError::NoObject { path, .. }
            | InputError::NoSuchObject { path, .. }
            | InputError::Unsupported { path } => path,
        }
    }
}
