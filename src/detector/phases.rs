//! Where the host's time goes in one `detect` call: recording, waiting, converting. A caller
//! reads it to tell a slow GPU frame from a slow readback (the records' copy and mapping show in
//! `wait`, the host's copy into its lists in `convert`).

use std::time::Duration;

/// The phases of the last [`Detector::detect`](super::Detector::detect) or
/// [`Detector::detect_into`](super::Detector::detect_into) call, host wall time, summed over
/// its trips (a regrow or a second trip adds to each). All zero on `wasm32`, whose `std` has no
/// clock.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DetectPhases {
    /// Recording and submitting the work (the frame, and the records' copy behind it).
    pub record: Duration,
    /// Waiting until the GPU has run it and the counters and records are mapped.
    pub wait: Duration,
    /// Converting the mapped records into the caller's lists, and unmapping.
    pub convert: Duration,
    /// Chunks the records came back in, each in a submission of its own
    /// ([`Config::chunked_readback`](crate::Config::chunked_readback)); 1 for one.
    pub readback_chunks: u32,
}

impl DetectPhases {
    pub fn total(&self) -> Duration {
        self.record + self.wait + self.convert
    }
}

/// Laps of host wall time (none on wasm32).
pub(super) struct Stopwatch {
    #[cfg(not(target_arch = "wasm32"))]
    last: std::time::Instant,
}

impl Stopwatch {
    pub(super) fn start() -> Self {
        Self {
            #[cfg(not(target_arch = "wasm32"))]
            last: std::time::Instant::now(),
        }
    }

    /// Time since the last lap (or the start).
    pub(super) fn lap(&mut self) -> Duration {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let now = std::time::Instant::now();
            let d = now - self.last;
            self.last = now;
            d
        }
        #[cfg(target_arch = "wasm32")]
        Duration::ZERO
    }
}
