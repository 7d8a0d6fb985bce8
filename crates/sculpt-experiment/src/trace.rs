//! One learning run, execution by execution, and the measures read off it.
//!
//! A [`Trace`] keeps the greedy route from the start after every
//! execution, compressed to the executions where it changed, with the
//! route's true value, and the executions at the end of each episode. Every
//! measure of the speed-up study is a function of a trace, a reference and
//! a budget (a prefix of the episodes), so one run of 600 episodes answers
//! for the budgets of 150 and 300 too.

use sculpt_advice::StateId;
use serde::Serialize;

use crate::stats::Outcome;

/// A greedy route from the start and its true value, in force from
/// execution `from` (1-based) until the next change.
#[derive(Clone, Debug, PartialEq)]
pub struct RouteSpan {
    /// The first execution after which this was the greedy route.
    pub from: u64,
    /// The route's via-points.
    pub route: Vec<StateId>,
    /// Its true value from the start.
    pub value: f64,
}

/// One run: the greedy route after every execution (as spans) and the
/// executions at the end of each episode.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Spans in execution order; the first starts at execution 1.
    pub spans: Vec<RouteSpan>,
    /// Executions in all after each episode (non-decreasing).
    pub episode_ends: Vec<u64>,
}

/// How a run's reference is recognised: the route itself, or its value
/// within a fraction (the sensitivity table's "within x %", two-sided).
#[derive(Clone, Copy, Debug)]
pub enum Criterion<'r> {
    /// The greedy route is exactly this route.
    Route(&'r [StateId]),
    /// `|value − reference| ≤ within · reference`.
    Within {
        /// The reference value.
        reference: f64,
        /// The fraction, e.g. 0.01.
        within: f64,
    },
}

impl Criterion<'_> {
    fn holds(&self, span: &RouteSpan) -> bool {
        match *self {
            Criterion::Route(r) => span.route == r,
            Criterion::Within { reference, within } => {
                (span.value - reference).abs() <= within * reference.abs()
            }
        }
    }
}

/// A run's budget seen as a prefix of its episodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Horizon {
    /// Episodes counted.
    pub episodes: usize,
    /// Episodes the criterion must keep holding after the one in which it
    /// began to.
    pub window: usize,
}

impl Trace {
    /// Records the greedy route after execution `at` (1-based, called once
    /// per execution in order); a new span only where the route changed.
    pub fn observe(&mut self, at: u64, route: &[StateId], value: impl FnOnce() -> f64) {
        if self.spans.last().is_some_and(|s| s.route == route) {
            return;
        }
        self.spans.push(RouteSpan {
            from: at,
            route: route.to_vec(),
            value: value(),
        });
    }

    /// Executions in the first `episodes` episodes.
    pub fn executions(&self, episodes: usize) -> u64 {
        match episodes {
            0 => 0,
            e => self.episode_ends[e.min(self.episode_ends.len()) - 1],
        }
    }

    /// The spans clipped to executions `1..=end`: `(span, first, last)`.
    fn clipped(&self, end: u64) -> impl Iterator<Item = (&RouteSpan, u64, u64)> {
        self.spans.iter().enumerate().filter_map(move |(i, s)| {
            let last = self.spans.get(i + 1).map_or(end, |n| (n.from - 1).min(end));
            (s.from <= last).then_some((s, s.from, last))
        })
    }

    /// Cumulative regret over the first `episodes` episodes: the sum over
    /// executions of `|reference − true value of the greedy route after
    /// it|`.
    pub fn regret(&self, reference: f64, episodes: usize) -> f64 {
        self.clipped(self.executions(episodes))
            .map(|(s, a, b)| (reference - s.value).abs() * (b - a + 1) as f64)
            .sum()
    }

    /// The greedy route at the end of the first `episodes` episodes.
    pub fn final_route(&self, episodes: usize) -> Option<&RouteSpan> {
        let end = self.executions(episodes);
        self.spans.iter().rev().find(|s| s.from <= end)
    }

    /// Time to the criterion: the first execution `t` after which it holds
    /// at every execution through the end of the `window`-th episode after
    /// the one in which `t` happened, that episode within the horizon.
    /// Censored, when no `t` qualifies, at the last execution of episode
    /// `episodes − window` (the last episode in which a settling could still
    /// be confirmed); such a run's true time, if any, is later than that.
    ///
    /// # Panics
    /// If `window ≥ episodes` or the trace has fewer episodes.
    pub fn time_to(&self, criterion: Criterion<'_>, h: Horizon) -> Outcome {
        assert!(
            h.window < h.episodes && h.episodes <= self.episode_ends.len(),
            "a horizon of {} episodes with a window of {} on a trace of {}",
            h.episodes,
            h.window,
            self.episode_ends.len()
        );
        let end = self.executions(h.episodes);
        // Consecutive spans where the criterion holds merge into one run.
        let mut start: Option<u64> = None;
        let mut runs: Vec<(u64, u64)> = Vec::new();
        for (s, a, b) in self.clipped(end) {
            match (criterion.holds(s), start) {
                (true, None) => start = Some(a),
                (false, Some(x)) => {
                    runs.push((x, a - 1));
                    start = None;
                }
                _ => {}
            }
            if b == end
                && let Some(x) = start.take()
            {
                runs.push((x, b));
            }
        }
        for (a, b) in runs {
            // The 0-based episode in which execution `a` happened.
            let episode = self.episode_ends.partition_point(|&e| e < a);
            let confirm = episode + h.window;
            if confirm < h.episodes && b >= self.episode_ends[confirm] {
                return Outcome::settled(a as f64);
            }
        }
        Outcome::censored(self.executions(h.episodes - h.window) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(xs: &[u32]) -> Vec<StateId> {
        xs.iter().map(|&x| StateId(x)).collect()
    }

    /// Episodes of 3 executions: ends 3, 6, 9, 12, 15. Route x (worth 0.5)
    /// after executions 1–4, the reference y (worth 1) from 5 to 7, x
    /// again at 8, y from 9 on.
    fn trace() -> Trace {
        let mut t = Trace {
            episode_ends: vec![3, 6, 9, 12, 15],
            ..Trace::default()
        };
        let (x, y) = (r(&[0, 1]), r(&[0, 2]));
        for at in 1..=15u64 {
            let route = if (5..=7).contains(&at) || at >= 9 {
                &y
            } else {
                &x
            };
            t.observe(at, route, || if route == &y { 1.0 } else { 0.5 });
        }
        t
    }

    #[test]
    fn spans_only_where_the_route_changes() {
        let t = trace();
        let froms: Vec<u64> = t.spans.iter().map(|s| s.from).collect();
        assert_eq!(froms, [1, 5, 8, 9]);
    }

    #[test]
    fn regret_sums_the_gap_per_execution_over_the_prefix() {
        let t = trace();
        // Executions 1–4 and 8 on x: 5 × 0.5.
        assert_eq!(t.regret(1.0, 5), 2.5);
        // The first two episodes: executions 1–4 on x (2.0), 5–6 on y.
        assert_eq!(t.regret(1.0, 2), 2.0);
        // Two-sided: against a reference of 0.5, y costs 0.5 each.
        assert_eq!(t.regret(0.5, 3), 0.5 * 3.0 + 0.0 * 5.0 + 0.5);
        assert_eq!(t.regret(1.0, 0), 0.0);
    }

    #[test]
    fn time_to_the_route_needs_the_whole_window() {
        let t = trace();
        let y = r(&[0, 2]);
        // y from 5 breaks at 8; from 9 (episode 3, 0-based 2) it holds to
        // 15. Window 1: confirmed by the end of episode 4 (execution 12).
        let h = Horizon {
            episodes: 5,
            window: 1,
        };
        assert_eq!(t.time_to(Criterion::Route(&y), h), Outcome::settled(9.0));
        // Window 2: episode 2 + 2 = 4 (0-based), the last one: still in.
        let h2 = Horizon { window: 2, ..h };
        assert_eq!(t.time_to(Criterion::Route(&y), h2), Outcome::settled(9.0));
        // Window 3: 2 + 3 = 5 is past the horizon: censored at the end of
        // episode 5 − 3 = 2 (execution 6).
        let h3 = Horizon { window: 3, ..h };
        assert_eq!(t.time_to(Criterion::Route(&y), h3), Outcome::censored(6.0));
        // Within 60 % of 1, x (0.5) qualifies too: from execution 1.
        let within = Criterion::Within {
            reference: 1.0,
            within: 0.6,
        };
        assert_eq!(t.time_to(within, h3), Outcome::settled(1.0));
        // Within 40 %: only y, as for the route.
        let within = Criterion::Within {
            reference: 1.0,
            within: 0.4,
        };
        assert_eq!(t.time_to(within, h), Outcome::settled(9.0));
    }

    #[test]
    fn a_short_spell_inside_one_episode_counts_once_confirmed() {
        // Window 0: the criterion must hold to the end of its own episode.
        let t = trace();
        let y = r(&[0, 2]);
        let h = Horizon {
            episodes: 5,
            window: 0,
        };
        // y from 5 holds to 7 ≥ the end of episode 2 (6): settled at 5.
        assert_eq!(t.time_to(Criterion::Route(&y), h), Outcome::settled(5.0));
        // The budget of 1 episode never sees y.
        let h1 = Horizon {
            episodes: 1,
            window: 0,
        };
        assert_eq!(t.time_to(Criterion::Route(&y), h1), Outcome::censored(3.0));
    }

    #[test]
    fn the_final_route_is_the_one_in_force_at_the_end() {
        let t = trace();
        assert_eq!(t.final_route(2).unwrap().route, r(&[0, 2]));
        assert_eq!(t.final_route(1).unwrap().route, r(&[0, 1]));
        assert_eq!(t.executions(5), 15);
        assert_eq!(t.executions(9), 15);
    }

    // ---- pins found by cargo mutants (docs/mutants.md) ----

    #[test]
    fn the_final_route_may_begin_at_the_last_execution() {
        // y begins at execution 9, the last of episode 3.
        let t = trace();
        assert_eq!(t.final_route(3).unwrap().route, r(&[0, 2]));
        assert_eq!(t.final_route(3).unwrap().from, 9);
        assert_eq!(t.final_route(0), None);
    }

    /// Episodes of 3 executions (ends 3, 6, 9, 12); the reference y (worth
    /// 1) after executions `first..=last`, x (worth 0.5) before and after.
    fn spell_of_y(first: u64, last: u64) -> Trace {
        let mut t = Trace {
            episode_ends: vec![3, 6, 9, 12],
            ..Trace::default()
        };
        let (x, y) = (r(&[0, 1]), r(&[0, 2]));
        for at in 1..=12u64 {
            let route = if (first..=last).contains(&at) { &y } else { &x };
            t.observe(at, route, || if route == &y { 1.0 } else { 0.5 });
        }
        t
    }

    #[test]
    fn a_spell_must_last_to_the_end_of_its_confirming_episode() {
        let y = r(&[0, 2]);
        let h = Horizon {
            episodes: 4,
            window: 0,
        };
        // y from 4 through 6, the end of its own episode: confirmed.
        let t = spell_of_y(4, 6);
        assert_eq!(t.time_to(Criterion::Route(&y), h), Outcome::settled(4.0));
        assert_eq!(t.regret(1.0, 4), 0.5 * 9.0);
        // Window 1: it would have to hold through 9; censored at the end
        // of episode 4 − 1 = 3 (execution 9).
        let h1 = Horizon { window: 1, ..h };
        assert_eq!(t.time_to(Criterion::Route(&y), h1), Outcome::censored(9.0));
        // y from 4 through 5 only: x is back at 6, the episode's last
        // execution; censored at the end of episode 4 (execution 12).
        let t = spell_of_y(4, 5);
        assert_eq!(t.time_to(Criterion::Route(&y), h), Outcome::censored(12.0));
    }

    #[test]
    #[should_panic(expected = "a horizon of 3 episodes with a window of 3 on a trace of 5")]
    fn a_window_as_long_as_the_horizon_is_refused() {
        let y = r(&[0, 2]);
        let h = Horizon {
            episodes: 3,
            window: 3,
        };
        trace().time_to(Criterion::Route(&y), h);
    }

    #[test]
    #[should_panic(expected = "a horizon of 6 episodes with a window of 0 on a trace of 5")]
    fn a_horizon_past_the_trace_is_refused() {
        let y = r(&[0, 2]);
        let h = Horizon {
            episodes: 6,
            window: 0,
        };
        trace().time_to(Criterion::Route(&y), h);
    }

    #[test]
    fn within_is_a_fraction_of_the_reference() {
        // Against a reference of 2, within 50 % is |value − 2| ≤ 1: y (1)
        // qualifies, x (0.5) does not.
        let t = trace();
        let h = Horizon {
            episodes: 5,
            window: 1,
        };
        let within = Criterion::Within {
            reference: 2.0,
            within: 0.5,
        };
        assert_eq!(t.time_to(within, h), Outcome::settled(9.0));
        // Within 40 % (|value − 2| ≤ 0.8): neither.
        let within = Criterion::Within {
            reference: 2.0,
            within: 0.4,
        };
        assert_eq!(t.time_to(within, h), Outcome::censored(12.0));
    }
}
