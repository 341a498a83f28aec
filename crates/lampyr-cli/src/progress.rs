//! Progress on stderr while the engine works (hidden when stderr is not a terminal).

use std::sync::Mutex;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

/// A bar of `total` steps with a message (hidden when stderr is not a terminal).
pub fn bar(message: impl Into<String>, total: u64) -> ProgressBar {
    let bar = ProgressBar::new(total);
    bar.set_style(bar_style());
    bar.set_message(message.into());
    bar
}

/// A bar with its count, the time spent and the time left.
fn bar_style() -> ProgressStyle {
    ProgressStyle::with_template("{msg:28} [{bar:30}] {pos}/{len} {elapsed} (eta {eta})")
        .expect("valid template")
        .progress_chars("=> ")
}

/// The engine's progress reports, shown on a bar.
pub struct BarProgress<'a>(pub &'a ProgressBar);

impl lampyr::progress::Progress for BarProgress<'_> {
    fn advance(&self, done: u64) {
        self.0.inc(done);
    }
}

/// A bar a stage of the engine's work, with the time left where the stage's size is known (a
/// spinner until then), and its notes printed above it.
#[derive(Default)]
pub struct StageBars {
    bar: Mutex<Option<ProgressBar>>,
}

impl StageBars {
    /// Clears the bar of the last stage.
    pub fn finish(&self) {
        if let Some(bar) = self.bar.lock().unwrap_or_else(|p| p.into_inner()).take() {
            bar.finish_and_clear();
        }
    }
}

impl lampyr::progress::Progress for StageBars {
    fn set_total(&self, total: u64) {
        // The same bar, sized: a spinner becomes a bar with the time left.
        if let Some(bar) = self.bar.lock().unwrap_or_else(|p| p.into_inner()).as_ref() {
            bar.disable_steady_tick();
            bar.set_length(total);
            bar.set_style(bar_style());
        }
    }
    fn stage(&self, name: &str, total: u64) {
        self.finish();
        let bar = if total > 0 {
            let bar = ProgressBar::new(total);
            bar.set_style(bar_style());
            bar
        } else {
            let bar = ProgressBar::new_spinner();
            bar.set_style(ProgressStyle::with_template("{spinner} {msg} {elapsed}").expect("valid template"));
            bar.enable_steady_tick(Duration::from_millis(120));
            bar
        };
        bar.set_message(name.to_string());
        *self.bar.lock().unwrap_or_else(|p| p.into_inner()) = Some(bar);
    }
    fn advance(&self, done: u64) {
        if let Some(bar) = self.bar.lock().unwrap_or_else(|p| p.into_inner()).as_ref() {
            bar.inc(done);
        }
    }
    fn note(&self, message: &str) {
        match self.bar.lock().unwrap_or_else(|p| p.into_inner()).as_ref() {
            Some(bar) => bar.suspend(|| eprintln!("lampyr: {message}")),
            None => eprintln!("lampyr: {message}"),
        }
    }
}
