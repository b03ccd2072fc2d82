//! A progress bar on stderr for long reads: shown only on a terminal that can draw one (TERM
//! set and not `dumb`, the rule indicatif's `console` applies too), only once the work has
//! taken about a second, and never with --json.

use std::borrow::Cow;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use deformseg::io::input::Input;
use deformseg::mesh::Topology;
use deformseg::sequence::FrameSource;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Work shorter than this shows no bar; `DEFORMSEG_PROGRESS_DELAY_MS` overrides it (tests
/// set 0 to see the bar on a small input).
fn delay() -> Duration {
    std::env::var("DEFORMSEG_PROGRESS_DELAY_MS")
        .ok()
        .and_then(|ms| ms.parse().ok())
        .map_or(Duration::from_secs(1), Duration::from_millis)
}

/// Whether TERM names a terminal that moves its cursor: unset or `dumb` does not.
fn can_draw() -> bool {
    std::env::var_os("TERM").is_some_and(|term| term != "dumb")
}

/// A frame source that advances a progress bar for every frame read.
pub struct Observed {
    inner: Box<dyn FrameSource + Send>,
    bar: ProgressBar,
    started: Instant,
    delay: Duration,
    shown: AtomicBool,
    terminal: bool,
}

impl Observed {
    /// `input` with its source observed by a bar labelled `label` (when `enabled`).
    pub fn wrap_input(mut input: Input, label: &str, enabled: bool) -> Input {
        let terminal = enabled && std::io::stderr().is_terminal() && can_draw();
        if !terminal {
            return input;
        }
        let frames = input.source.frame_count() as u64;
        let bar = ProgressBar::with_draw_target(Some(frames), ProgressDrawTarget::hidden());
        let style = ProgressStyle::with_template(
            "{msg} {bar:40} {pos}/{len} frames ({per_sec}, eta {eta})",
        )
        .expect("a valid template");
        bar.set_style(style);
        bar.set_message(label.to_owned());
        input.source = Box::new(Observed {
            inner: input.source,
            bar,
            started: Instant::now(),
            delay: delay(),
            shown: AtomicBool::new(false),
            terminal,
        });
        input
    }

    fn tick(&self) {
        if self.terminal
            && self.started.elapsed() >= self.delay
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        self.bar.inc(1);
    }
}

impl Drop for Observed {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

impl FrameSource for Observed {
    fn frame_count(&self) -> usize {
        self.inner.frame_count()
    }

    fn topology(&self) -> &Topology {
        self.inner.topology()
    }

    fn frame(&self, index: usize) -> deformseg::Result<Cow<'_, [[f64; 3]]>> {
        let frame = self.inner.frame(index);
        self.tick();
        frame
    }

    fn frame_name(&self, index: usize) -> Option<String> {
        self.inner.frame_name(index)
    }
}
