//! Progress of long studies: a bar on stderr, hidden when stderr is not a terminal, ticked through
//! the studies' own [`Control`].

use indicatif::{ProgressBar, ProgressStyle};
use model_core::studies::Control;

/// A progress bar of `len` solves with a message.
pub fn bar(len: u64, message: &str) -> ProgressBar {
    // `ProgressBar::new` draws to stderr and draws nothing when it is not a terminal.
    let bar = ProgressBar::new(len);
    if let Ok(style) =
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} solves, {elapsed}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(message.to_string());
    bar
}

/// The study control that ticks `bar` by the solves reported.
pub fn control(bar: &ProgressBar) -> Control {
    let bar = bar.clone();
    Control::new().with_progress(move |n| {
        bar.inc(n as u64);
        // Refinement points and events add solves the bar did not plan for.
        if bar.length().is_some_and(|len| bar.position() > len) {
            bar.set_length(bar.position());
        }
    })
}
