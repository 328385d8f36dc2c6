//! Progress reports and cancellation inside a long stage.
//!
//! A stage that can run for seconds (the heat method's factorisations, slicing many levels, the
//! lattice of many curves) takes a [`Monitor`] and calls [`Monitor::checkpoint`] between units of
//! its work. The checkpoint reports the stage's completed fraction and returns
//! [`Error::Cancelled`] once the run's [`CancelToken`] is set, so a host's cancel takes effect
//! within a stage, not only between stages. Stages without a monitor use [`Monitor::none`].

use crate::error::{Error, Result};
use std::cell::{Cell, RefCell};
use std::sync::atomic::{AtomicBool, Ordering};

/// A flag another thread sets to stop a run; the run checks it at every checkpoint and then
/// returns [`Error::Cancelled`], dropping what it had computed.
#[derive(Debug, Default)]
pub struct CancelToken(AtomicBool);

impl CancelToken {
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Reports more often than this add callback cost and no information.
const STEPS: usize = 100;

/// The progress sink and cancel token of one stage. Not `Sync` (the sink is called on the thread
/// that runs the stage); worker threads poll [`Monitor::cancel_token`] instead.
pub struct Monitor<'a> {
    report: Option<RefCell<&'a mut dyn FnMut(f64)>>,
    cancel: Option<&'a CancelToken>,
    /// The last fraction reported, in 1/[`STEPS`] units.
    reported: Cell<usize>,
}

impl Monitor<'static> {
    /// No reports, never cancelled: what the plain stage entry points use.
    pub fn none() -> Monitor<'static> {
        Monitor {
            report: None,
            cancel: None,
            reported: Cell::new(0),
        }
    }
}

impl<'a> Monitor<'a> {
    /// `report` receives the completed fraction of the stage (0 < f <= 1), at most every 1%.
    pub fn new(report: &'a mut dyn FnMut(f64), cancel: Option<&'a CancelToken>) -> Monitor<'a> {
        Monitor {
            report: Some(RefCell::new(report)),
            cancel,
            reported: Cell::new(0),
        }
    }

    /// Whether the run was cancelled.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.is_some_and(CancelToken::is_cancelled)
    }

    /// The token, for worker threads of the stage to poll (the monitor itself stays on its thread).
    pub fn cancel_token(&self) -> Option<&'a CancelToken> {
        self.cancel
    }

    /// `done` of `total` units of the stage's work are complete: reports the fraction when it
    /// moved by at least 1%, then returns [`Error::Cancelled`] if the run was cancelled.
    pub fn checkpoint(&self, done: usize, total: usize) -> Result<()> {
        if let Some(report) = &self.report {
            // No work at all is complete work.
            let (done, total) = if total == 0 { (1, 1) } else { (done.min(total), total) };
            let step = done.saturating_mul(STEPS) / total;
            if step > self.reported.get() {
                self.reported.set(step);
                // A re-entrant checkpoint (a callback that runs a stage) skips its report.
                if let Ok(mut f) = report.try_borrow_mut() {
                    f(done as f64 / total as f64);
                }
            }
        }
        if self.is_cancelled() {
            return Err(Error::Cancelled);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_each_percent_once_and_stops_when_cancelled() {
        let token = CancelToken::default();
        let mut seen = Vec::new();
        {
            let mut sink = |f: f64| seen.push(f);
            let m = Monitor::new(&mut sink, Some(&token));
            for i in 0..1000 {
                m.checkpoint(i, 1000).unwrap();
            }
            m.checkpoint(1000, 1000).unwrap();
            token.cancel();
            assert_eq!(m.checkpoint(1000, 1000), Err(Error::Cancelled));
        }
        assert_eq!(seen.len(), 100);
        assert!(seen.windows(2).all(|w| w[0] < w[1]));
        assert_eq!((seen[0], seen[99]), (0.01, 1.0));
    }

    #[test]
    fn none_never_cancels_and_empty_work_is_complete() {
        let m = Monitor::none();
        assert!(m.checkpoint(0, 0).is_ok() && !m.is_cancelled() && m.cancel_token().is_none());
        let mut seen = Vec::new();
        let mut sink = |f: f64| seen.push(f);
        Monitor::new(&mut sink, None).checkpoint(3, 0).unwrap();
        assert_eq!(seen, vec![1.0]);
    }
}
