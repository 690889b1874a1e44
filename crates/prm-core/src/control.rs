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
    /// Answering a query (joining start and goal, searching the graph).
    Querying,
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

    /// The deadline alone, without the sample budget (what ends a connection: it draws
    /// nothing).
    pub(crate) fn deadline_only(&self) -> Self {
        Self {
            deadline: self.deadline,
            max_samples: None,
        }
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

/// Why a long-running call stopped before finishing its work.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum StopReason {
    /// The deadline passed.
    Timeout,
    /// The sample budget was used up.
    SampleBudget,
    /// The progress callback returned [`Control::Break`].
    Cancelled,
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            StopReason::Timeout => "the time limit was reached",
            StopReason::SampleBudget => "the sample budget was used up",
            StopReason::Cancelled => "the run was cancelled",
        })
    }
}

/// Calls a progress callback about every 1% of the work and remembers a `Break`.
pub(crate) struct Reporter<'a> {
    callback: &'a mut dyn FnMut(Progress) -> Control,
    phase: Phase,
    total: u64,
    next: u64,
    stopped: Option<StopReason>,
}

impl<'a> Reporter<'a> {
    pub(crate) fn new(
        callback: &'a mut dyn FnMut(Progress) -> Control,
        phase: Phase,
        total: u64,
    ) -> Self {
        Self {
            callback,
            phase,
            total,
            next: 0,
            stopped: None,
        }
    }

    /// Reports `done` if another 1% is complete; returns whether to stop.
    pub(crate) fn tick(&mut self, done: u64, term: &Termination) -> bool {
        if self.stopped.is_some() {
            return true;
        }
        if done >= self.next {
            self.next = done + (self.total / 100).max(1);
            let p = Progress {
                phase: self.phase,
                done,
                total: self.total.max(done),
            };
            if (self.callback)(p) == Control::Break {
                self.stopped = Some(StopReason::Cancelled);
                return true;
            }
            if term.timed_out() {
                self.stopped = Some(StopReason::Timeout);
                return true;
            }
        }
        false
    }

    /// Switches to another phase with another total.
    pub(crate) fn phase(&mut self, phase: Phase, total: u64) {
        self.phase = phase;
        self.total = total;
        self.next = 0;
    }

    /// Records a stop decided elsewhere.
    pub(crate) fn stop(&mut self, reason: StopReason) {
        self.stopped.get_or_insert(reason);
    }

    /// Forgets a stop, returning it: work that the stop did not end goes on.
    pub(crate) fn resume(&mut self) -> Option<StopReason> {
        self.stopped.take()
    }

    /// Why the work stopped early, if it did.
    pub(crate) fn stopped(&self) -> Option<StopReason> {
        self.stopped
    }
}
