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

/// `p` as a part of larger work of `total` units: its fraction of its own total, taken of
/// `share` units after the first `base` (`base + share <= total`). The result never counts
/// more than its total, nor more than `base + share`.
pub(crate) fn within(p: Progress, base: u64, share: u64, total: u64) -> Progress {
    let own = p.total.max(p.done).max(1);
    let part = (u128::from(p.done.min(own)) * u128::from(share) / u128::from(own)) as u64;
    Progress {
        phase: p.phase,
        done: base.saturating_add(part).min(total),
        total,
    }
}

/// Where a phase's work sits in a larger one (see [`within`]).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Span {
    base: u64,
    share: u64,
    total: u64,
}

/// What [`Reporter::hold`] saved, for [`Reporter::release`].
pub(crate) struct Held {
    phase: Phase,
    total: u64,
    next: u64,
    span: Option<Span>,
}

/// Calls a progress callback about every 1% of the work and remembers a `Break`. Every
/// report counts at most its total. A phase may be a part of larger work ([`Reporter::span`]),
/// and nested work may report the outer work's progress instead of its own
/// ([`Reporter::hold`]: the enhancement's connection of its new nodes is still enhancing).
pub(crate) struct Reporter<'a> {
    callback: &'a mut dyn FnMut(Progress) -> Control,
    phase: Phase,
    total: u64,
    next: u64,
    stopped: Option<StopReason>,
    span: Option<Span>,
    /// The progress reported while nested work runs (see [`Reporter::hold`]).
    held: Option<Progress>,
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
            span: None,
            held: None,
        }
    }

    /// The report of `done` units of the current phase: its own count, or its share of the
    /// larger work of its [`span`](Self::span).
    fn view(&self, done: u64) -> Progress {
        let own = Progress {
            phase: self.phase,
            done,
            total: self.total.max(done),
        };
        match self.span {
            Some(s) => within(own, s.base, s.share, s.total),
            None => own,
        }
    }

    /// Reports `done` if another 1% is complete; returns whether to stop.
    pub(crate) fn tick(&mut self, done: u64, term: &Termination) -> bool {
        if self.stopped.is_some() {
            return true;
        }
        if done >= self.next {
            self.next = done + (self.total / 100).max(1);
            let p = self.held.unwrap_or_else(|| self.view(done));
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

    /// Switches to another phase with another total (in the same [`span`](Self::span), if
    /// any).
    pub(crate) fn phase(&mut self, phase: Phase, total: u64) {
        self.phase = phase;
        self.total = total;
        self.next = 0;
    }

    /// Makes the phases that follow report a part of larger work of `total` units: their
    /// progress is shown as `share` units after the first `base` (the rounds of a growth, each
    /// its share of all the nodes asked for).
    pub(crate) fn span(&mut self, base: u64, share: u64, total: u64) {
        self.span = Some(Span { base, share, total });
    }

    /// Nested work begins (it may switch phases): until [`release`](Self::release), its
    /// ticks report the current phase at `done`, as they were before it, and still see a stop.
    pub(crate) fn hold(&mut self, done: u64) -> Held {
        self.held = Some(self.view(done));
        Held {
            phase: self.phase,
            total: self.total,
            next: self.next,
            span: self.span,
        }
    }

    /// Nested work ended: the phase of [`hold`](Self::hold) goes on.
    pub(crate) fn release(&mut self, held: Held) {
        self.held = None;
        self.phase = held.phase;
        self.total = held.total;
        self.next = held.next;
        self.span = held.span;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn record(reports: &mut Vec<Progress>) -> impl FnMut(Progress) -> Control + '_ {
        |p| {
            reports.push(p);
            Control::Continue
        }
    }

    #[test]
    fn a_part_never_counts_more_than_its_share_or_total() {
        let p = |done, total| Progress {
            phase: Phase::Sampling,
            done,
            total,
        };
        assert_eq!(within(p(0, 1024), 1024, 2048, 20_000).done, 1024);
        assert_eq!(within(p(512, 1024), 1024, 2048, 20_000).done, 2048);
        assert_eq!(within(p(1024, 1024), 1024, 2048, 20_000).done, 3072);
        // a count above its own total, or a base past the total, still stops at the total
        assert_eq!(within(p(5000, 1024), 1024, 2048, 20_000).done, 3072);
        assert_eq!(within(p(9, 10), 19_990, 2048, 20_000).done, 20_000);
        assert_eq!(within(p(0, 0), 0, 10, 10).done, 0);
        assert_eq!(within(p(1, 0), 0, 10, 10).done, 10);
        assert_eq!(
            within(p(u64::MAX, u64::MAX), 0, u64::MAX, u64::MAX).done,
            u64::MAX
        );
    }

    #[test]
    fn rounds_report_their_share_of_the_whole_and_nested_work_the_outer_phase() {
        let mut reports = Vec::new();
        let term = Termination::none();
        {
            let mut cb = record(&mut reports);
            let mut r = Reporter::new(&mut cb, Phase::Sampling, 3072);
            // two rounds of a growth of 3072 nodes: 1024, then 2048
            for (base, round) in [(0u64, 1024u64), (1024, 2048)] {
                r.span(base, round, 3072);
                r.phase(Phase::Sampling, round);
                for done in 0..=round {
                    r.tick(done, &term);
                }
                // a connection counted in pairs
                r.phase(Phase::Connecting, 10 * round);
                for done in 0..=10 * round {
                    r.tick(done, &term);
                }
            }
        }
        assert!(reports.iter().all(|p| p.done <= p.total && p.total == 3072));
        let last = |phase| {
            reports
                .iter()
                .rev()
                .find(|p| p.phase == phase)
                .unwrap()
                .done
        };
        // (within a report every 1% of the round's own count of the end)
        assert!((3051..=3072).contains(&last(Phase::Sampling)));
        assert!((3051..=3072).contains(&last(Phase::Connecting)));
        // the second round starts where the first ended
        let second = reports
            .iter()
            .position(|p| p.phase == Phase::Sampling && p.done > 1024)
            .unwrap();
        assert_eq!(reports[second - 1].done, 1024);

        let mut reports = Vec::new();
        {
            let mut cb = record(&mut reports);
            let mut r = Reporter::new(&mut cb, Phase::Enhancing, 100);
            r.tick(40, &term);
            let held = r.hold(40);
            r.phase(Phase::Connecting, 7);
            for done in 0..=7 {
                r.tick(done, &term);
            }
            r.release(held);
            r.tick(41, &term);
        }
        assert!(
            reports
                .iter()
                .all(|p| p.phase == Phase::Enhancing && p.total == 100)
        );
        assert!(reports.iter().all(|p| p.done == 40 || p.done == 41));
        assert_eq!(reports.last().unwrap().done, 41);
    }

    #[test]
    fn a_count_above_the_estimate_raises_the_total() {
        let mut reports = Vec::new();
        {
            let mut cb = record(&mut reports);
            let mut r = Reporter::new(&mut cb, Phase::Enhancing, 10);
            for done in 0..30 {
                r.tick(done, &Termination::none());
            }
        }
        assert!(reports.iter().all(|p| p.done <= p.total));
    }
}
