//! What the benchmark suite can fail with: the library's errors, and writing its report.

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Selvedge(#[from] selvedge::Error),
    #[error("writing the benchmark report: {0}")]
    Io(#[from] std::io::Error),
    #[error("writing report.json: {0}")]
    Json(#[from] serde_json::Error),
    #[error("drawing a chart: {0}")]
    Draw(String),
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
