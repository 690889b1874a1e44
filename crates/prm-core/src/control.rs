//! Progress reporting, cancellation and budgets for long-running calls (OMPL
//! `PlannerTerminationCondition`; petgraph `Control`).

use std::time::{Duration, Instant};

/// What a progress callback tells a long-running call to do next.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Control {
    /// Go on.
    #[default]
    Continue,
    /// Stop as soon as possible and return what has been done.
    Break,
}

/// The phase a long-running call is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Phase {
    /// Sampling collision-free configurations.
    Sampling,
    /// Connecting nodes to their neighbours.
    Connecting,
    /// Enhancing the roadmap.
    Enhancing,
    /// Smoothing a path.
    Smoothing,
}

/// A progress report: `done` of `total` units of work in `phase`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// The current phase.
    pub phase: Phase,
    /// Units done so far.
    pub done: u64,
    /// Units in total (an estimate when the amount is not known in advance).
    pub total: u64,
}

/// A budget that ends long-running work: a deadline and/or a sample budget.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Termination {
    /// Stop when this instant has passed.
    pub deadline: Option<Instant>,
    /// Stop when the roadmap has drawn this many samples in total (valid or not).
    pub max_samples: Option<u64>,
}

impl Termination {
    /// No limit.
    pub fn none() -> Self {
        Self::default()
    }

    /// A deadline `timeout` from now.
    pub fn after(timeout: Duration) -> Self {
        Self {
            deadline: Instant::now().checked_add(timeout),
            max_samples: None,
        }
    }

    /// Adds a sample budget.
    pub fn with_max_samples(mut self, max_samples: u64) -> Self {
        self.max_samples = Some(max_samples);
        self
    }

    /// Whether the deadline has passed.
    pub fn timed_out(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Whether `samples_drawn` exhausts the sample budget.
    pub fn samples_exhausted(&self, samples_drawn: u64) -> bool {
        self.max_samples.is_some_and(|m| samples_drawn >= m)
    }
}

/// A progress callback that never stops the work.
pub fn no_progress(_: Progress) -> Control {
    Control::Continue
}
