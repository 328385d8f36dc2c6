//! Stage-by-stage progress on stderr, only when a person is watching (stderr is a terminal): one
//! line per stage, its percentage updated in place while the stage reports.

use appg::pipeline::{Progress as StageProgress, STAGES};
use std::cell::Cell;
use std::io::IsTerminal;

pub struct Progress {
    enabled: bool,
    /// Whether a stage line is open (no newline yet), to be ended before any other output.
    open: Cell<bool>,
}

impl Progress {
    pub fn new(quiet: bool) -> Self {
        Progress {
            enabled: !quiet && std::io::stderr().is_terminal(),
            open: Cell::new(false),
        }
    }

    /// A pipeline stage starting (fraction 0) or reporting how far it is.
    pub fn report(&self, p: &StageProgress) {
        if !self.enabled {
            return;
        }
        let line = format!("[{}/{}] {}", p.stage + 1, STAGES.len(), p.name);
        if p.fraction <= 0.0 {
            self.end_line();
            eprint!("{line}");
            self.open.set(true);
        } else {
            eprint!("\r{line} {:>3.0}%", 100.0 * p.fraction.min(1.0));
        }
    }

    /// A free-form step (building the prototype, writing files).
    pub fn note(&self, text: &str) {
        if self.enabled {
            self.end_line();
            eprintln!("{text}");
        }
    }

    fn end_line(&self) {
        if self.open.replace(false) {
            eprintln!();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.end_line();
    }
}
