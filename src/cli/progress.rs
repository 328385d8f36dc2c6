//! Stage-by-stage progress on stderr, only when a person is watching (stderr is a terminal).

use std::io::IsTerminal;

pub struct Progress {
    enabled: bool,
}

impl Progress {
    pub fn new(quiet: bool) -> Self {
        Progress {
            enabled: !quiet && std::io::stderr().is_terminal(),
        }
    }

    /// One line for a pipeline stage about to run.
    pub fn stage(&self, index: usize, name: &str) {
        if self.enabled {
            eprintln!("[{}/{}] {name}", index + 1, appg::pipeline::STAGES.len());
        }
    }

    /// A free-form step (building the prototype, writing files).
    pub fn note(&self, text: &str) {
        if self.enabled {
            eprintln!("{text}");
        }
    }
}
