//! Progress on stderr: a spinner per long stage, hidden when stderr is not a terminal.

use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A spinner shown while a stage runs; finished (and cleared) when dropped.
#[derive(Debug)]
pub struct Stage {
    bar: ProgressBar,
}

/// Starts a stage spinner with `message` (e.g. "decimating to 2000 vertices").
pub fn stage(message: impl Into<String>) -> Stage {
    // stderr() draws only when stderr is a terminal, so pipes and CI logs stay clean.
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{elapsed_precise}]")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.set_message(message.into());
    bar.enable_steady_tick(Duration::from_millis(120));
    Stage { bar }
}

impl Drop for Stage {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
