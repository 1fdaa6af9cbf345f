//! Where the runner's messages, printed output and progress go.
//!
//! One process-wide [`Reporter`] receives every message (progress lines, warnings), every line
//! of printed output (JSON summaries, key listings) and the progress of long loops. The default,
//! [`StdStreams`], writes messages to stderr and output to stdout and shows no progress; the
//! command line installs one with progress bars, a binding can install one that captures the
//! output ([`Capture`]). Progress calls come from worker threads, so a reporter is `Sync`.

use std::sync::{Arc, Mutex, RwLock};

/// Receives the runner's messages, output and progress.
pub trait Reporter: Send + Sync {
    /// A line of human-readable progress or a warning.
    fn message(&self, text: &str);
    /// A line of the command's printed output (JSON summary, key listing).
    fn output(&self, text: &str);
    /// A loop of `len` items called `what` starts (one at a time).
    fn start(&self, _what: &str, _len: u64) {}
    /// `n` more items of the current loop are done (called from worker threads).
    fn advance(&self, _n: u64) {}
    /// The current loop has ended.
    fn finish(&self) {}
    /// Whether the caller asked to stop (a binding's Ctrl-C); polled by [`check_interrupt`]
    /// before each point of a seed-000 sweep or map. The command line never asks.
    fn interrupted(&self) -> bool {
        false
    }
}

/// The unwinding payload of [`check_interrupt`]: a binding catches it
/// (`std::panic::catch_unwind`) and reports the interruption. It is raised with
/// [`std::panic::resume_unwind`], so no panic message is printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Interrupted;

/// Stops the current command by unwinding with [`Interrupted`] when the reporter says
/// [`Reporter::interrupted`]. Called before a sweep point starts, so every point finished so
/// far has been saved in the sweep's store (and `--resume` reuses it); with the default
/// reporters it never unwinds.
pub fn check_interrupt() {
    if reporter().interrupted() {
        std::panic::resume_unwind(Box::new(Interrupted));
    }
}

/// Messages to stderr, output to stdout, no progress display.
#[derive(Debug, Default, Clone, Copy)]
pub struct StdStreams;

impl Reporter for StdStreams {
    fn message(&self, text: &str) {
        eprintln!("{text}");
    }
    fn output(&self, text: &str) {
        println!("{text}");
    }
}

/// Collects messages and output in memory (for bindings and tests), and counts progress.
#[derive(Debug, Default)]
pub struct Capture {
    /// Every message, in order.
    pub messages: Mutex<Vec<String>>,
    /// Every output line, in order.
    pub output: Mutex<Vec<String>>,
    /// Items advanced over all loops.
    pub advanced: Mutex<u64>,
}

impl Reporter for Capture {
    fn message(&self, text: &str) {
        self.messages
            .lock()
            .expect("unpoisoned")
            .push(text.to_string());
    }
    fn output(&self, text: &str) {
        self.output
            .lock()
            .expect("unpoisoned")
            .push(text.to_string());
    }
    fn advance(&self, n: u64) {
        *self.advanced.lock().expect("unpoisoned") += n;
    }
}

static REPORTER: RwLock<Option<Arc<dyn Reporter>>> = RwLock::new(None);

/// Installs the process-wide reporter (replacing the previous one).
pub fn set_reporter(r: Arc<dyn Reporter>) {
    *REPORTER.write().expect("unpoisoned") = Some(r);
}

/// The current reporter ([`StdStreams`] unless one was installed).
pub fn reporter() -> Arc<dyn Reporter> {
    REPORTER
        .read()
        .expect("unpoisoned")
        .clone()
        .unwrap_or_else(|| Arc::new(StdStreams))
}

/// Sends a message to the reporter.
pub fn message(text: &str) {
    reporter().message(text);
}

/// Sends a line of output to the reporter.
pub fn output(text: &str) {
    reporter().output(text);
}

/// The progress of one loop; [`Bar::inc`] may be called from any thread.
pub struct Bar {
    reporter: Arc<dyn Reporter>,
}

impl Bar {
    /// `n` more items are done.
    pub fn inc(&self, n: u64) {
        self.reporter.advance(n);
    }
    /// The loop has ended.
    pub fn finish_and_clear(&self) {
        self.reporter.finish();
    }
}

/// Starts the progress of a loop of `len` items called `what`.
pub fn bar(len: u64, what: &str) -> Bar {
    let reporter = reporter();
    reporter.start(what, len);
    Bar { reporter }
}
