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

/// How long a command runs silently before its spinner appears (issue 18: every command over
/// about 2 s shows progress).
const QUIET: std::time::Duration = std::time::Duration::from_secs(2);

/// A spinner on stderr for a command that has no bar of its own; it appears only after
/// [`QUIET`], only on a terminal, and is cleared when dropped.
pub struct Working(ProgressBar);

impl Working {
    /// Starts the spinner's clock with `message` (`squeal analyze: solving`).
    pub fn new(message: &str) -> Working {
        let bar = ProgressBar::with_draw_target(None, indicatif::ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template("{spinner} {msg} {elapsed}") {
            bar.set_style(style);
        }
        bar.set_message(message.to_string());
        let shown = bar.clone();
        // A detached timer: if the command is done first, the bar is finished and stays hidden;
        // the thread ends after one sleep either way.
        std::thread::spawn(move || {
            std::thread::sleep(QUIET);
            if !shown.is_finished() {
                shown.set_draw_target(indicatif::ProgressDrawTarget::stderr());
                shown.enable_steady_tick(std::time::Duration::from_millis(120));
            }
        });
        Working(bar)
    }
}

impl Drop for Working {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}
