//! Wall-clock time of each pipeline stage.

use std::time::Instant;

use serde::Serialize;

/// Stage names with their wall time in seconds, in the order they ran.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Timings(pub Vec<(String, f64)>);

impl Timings {
    /// Records the time since `start` under `stage`.
    pub fn push(&mut self, stage: &str, start: Instant) {
        self.record(stage, start.elapsed().as_secs_f64());
    }

    /// Records `seconds` under `stage` (a time measured elsewhere, e.g. on another thread).
    pub fn record(&mut self, stage: &str, seconds: f64) {
        self.0.push((stage.to_string(), seconds));
    }

    /// Appends another stage list (e.g. a sub-stage's timings).
    pub fn extend(&mut self, other: &Timings) {
        self.0.extend(other.0.iter().cloned());
    }

    /// Seconds of `stage` summed over its occurrences.
    #[must_use]
    pub fn get(&self, stage: &str) -> f64 {
        self.0
            .iter()
            .filter(|(s, _)| s == stage)
            .map(|(_, t)| t)
            .sum()
    }
}
