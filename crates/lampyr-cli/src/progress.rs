//! Progress on stderr while the engine works (hidden when stderr is not a terminal).

use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

/// A spinner with a message, ticking on its own until dropped or finished.
pub fn spinner(message: impl Into<String>) -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    bar.set_style(ProgressStyle::with_template("{spinner} {msg} {elapsed}").expect("valid template"));
    bar.set_message(message.into());
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

/// A bar of `total` steps with a message (hidden when stderr is not a terminal).
pub fn bar(message: impl Into<String>, total: u64) -> ProgressBar {
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{msg:24} [{bar:30}] {pos}/{len} {elapsed} (eta {eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message(message.into());
    bar
}

/// The engine's progress reports, shown on a bar.
pub struct BarProgress<'a>(pub &'a ProgressBar);

impl lampyr::progress::Progress for BarProgress<'_> {
    fn advance(&self, done: u64) {
        self.0.inc(done);
    }
}
