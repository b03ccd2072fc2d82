//! Progress bars on stderr for long work: reading frames, eq. (2)'s tiles and the band. A bar
//! is shown only on a terminal that can draw one (TERM set and not `dumb`, the rule
//! indicatif's `console` applies too), only once the command has worked for about a second,
//! and never with --json. One bar per stage, replaced when the next stage starts and cleared
//! at the end, so nothing is left on the screen but the result.

use std::borrow::Cow;
use std::io::IsTerminal;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use deformseg::io::input::Input;
use deformseg::mesh::Topology;
use deformseg::progress::{Progress, Stage};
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

/// The bars of one command; clones share them. Inert when stderr cannot show a bar.
#[derive(Clone)]
pub struct Bars {
    shared: Option<Arc<Shared>>,
}

struct Shared {
    started: Instant,
    delay: Duration,
    current: Mutex<Option<ProgressBar>>,
}

impl Bars {
    /// Bars for a command; `wanted` is false under --json.
    pub fn new(wanted: bool) -> Self {
        let drawable = wanted && std::io::stderr().is_terminal() && can_draw();
        Self {
            shared: drawable.then(|| {
                Arc::new(Shared {
                    started: Instant::now(),
                    delay: delay(),
                    current: Mutex::new(None),
                })
            }),
        }
    }

    /// Starts a bar of `total` units, labelled `label`, in place of the previous one.
    fn begin(&self, label: &str, unit: &str, total: u64) {
        let Some(shared) = &self.shared else { return };
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
        let template =
            format!("{{msg}} {{bar:40}} {{pos}}/{{len}} {unit} ({{per_sec}}, eta {{eta}})");
        bar.set_style(ProgressStyle::with_template(&template).expect("a valid template"));
        bar.set_message(label.to_owned());
        let previous = shared
            .current
            .lock()
            .expect("no panic holds it")
            .replace(bar);
        if let Some(previous) = previous {
            previous.finish_and_clear();
        }
    }

    /// Advances the current bar, showing it once the command has run for the delay.
    fn step(&self, amount: u64) {
        let Some(shared) = &self.shared else { return };
        let Some(bar) = shared.current.lock().expect("no panic holds it").clone() else {
            return;
        };
        if bar.is_hidden() && shared.started.elapsed() >= shared.delay {
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.inc(amount);
    }

    /// Clears the current bar, if any.
    pub fn finish(&self) {
        let Some(shared) = &self.shared else { return };
        if let Some(bar) = shared.current.lock().expect("no panic holds it").take() {
            bar.finish_and_clear();
        }
    }
}

impl Drop for Shared {
    /// A command that fails mid-stage leaves no bar above its error message.
    fn drop(&mut self) {
        if let Some(bar) = self.current.get_mut().ok().and_then(Option::take) {
            bar.finish_and_clear();
        }
    }
}

impl Progress for Bars {
    fn start(&self, stage: Stage, total: u64) {
        self.begin(stage.label(), stage.unit(), total);
    }

    fn advance(&self, amount: u64) {
        self.step(amount);
    }
}

/// A frame source that advances a bar for every frame read: for work that reads frames
/// outside the pipeline (`info`, `convert`, the baselines), which reports its own stages.
pub struct Observed {
    inner: Box<dyn FrameSource + Send>,
    bars: Bars,
}

impl Observed {
    /// `input` with its source observed by a bar of `bars` labelled `label`.
    pub fn wrap_input(mut input: Input, label: &str, bars: &Bars) -> Input {
        if bars.shared.is_none() {
            return input;
        }
        bars.begin(label, "frames", input.source.frame_count() as u64);
        input.source = Box::new(Observed {
            inner: input.source,
            bars: bars.clone(),
        });
        input
    }
}

impl Drop for Observed {
    fn drop(&mut self) {
        self.bars.finish();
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
        self.bars.step(1);
        frame
    }

    fn frame_name(&self, index: usize) -> Option<String> {
        self.inner.frame_name(index)
    }
}
