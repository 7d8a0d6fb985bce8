//! The live r_v and Q curves of the advised pairs, kept thinned as the
//! learner's history arrives, so that a session's memory and snapshots stay
//! bounded however long it runs.

use sculpt_advice::{Graph, PairId};
use sculpt_learn::HistoryRow;

use crate::view::CurveView;

/// Curves of advised pairs a snapshot carries (the most recently advised).
pub const MAX_CURVES: usize = 24;
/// Points per curve a snapshot carries at most.
pub const MAX_CURVE_POINTS: usize = 200;

/// Points a stored curve keeps before it is halved.
const STORED: usize = 2 * MAX_CURVE_POINTS;

/// One pair's curve as stored: every `stride`-th row (a grid that
/// doubles its stride whenever it holds more than `STORED` points, so the
/// points stay evenly spaced), and the latest row.
#[derive(Clone, Debug, PartialEq)]
struct Curve {
    sweeps: Vec<usize>,
    user_reward: Vec<f64>,
    q: Vec<f64>,
    /// Rows between two stored points.
    stride: usize,
    /// Rows seen.
    seen: usize,
    /// The latest row, when it is not on the grid.
    tail: Option<(usize, f64, f64)>,
    /// The bias of the last row.
    bias: i64,
    /// When it was last recommended: its bias rose (the order of "most
    /// recently advised").
    advised: (usize, usize),
}

impl Default for Curve {
    fn default() -> Curve {
        Curve {
            sweeps: Vec::new(),
            user_reward: Vec::new(),
            q: Vec::new(),
            stride: 1,
            seen: 0,
            tail: None,
            bias: 0,
            advised: (0, 0),
        }
    }
}

impl Curve {
    fn push(&mut self, row: &HistoryRow) {
        let on_grid = self.seen % self.stride == 0;
        self.seen += 1;
        if !on_grid {
            self.tail = Some((row.sweep, row.user_reward, row.q));
            return;
        }
        self.tail = None;
        self.sweeps.push(row.sweep);
        self.user_reward.push(row.user_reward);
        self.q.push(row.q);
        if self.sweeps.len() > STORED {
            // Every other point: the grid of twice the stride.
            let even = |i: usize| i % 2 == 0;
            retain(&mut self.sweeps, even);
            retain(&mut self.user_reward, even);
            retain(&mut self.q, even);
            self.stride *= 2;
        }
    }

    /// The stored points and the latest row: `(sweep, r_v, Q)`.
    fn points(&self) -> Vec<(usize, f64, f64)> {
        let mut points: Vec<(usize, f64, f64)> = (0..self.sweeps.len())
            .map(|i| (self.sweeps[i], self.user_reward[i], self.q[i]))
            .collect();
        points.extend(self.tail);
        points
    }
}

fn retain<T>(v: &mut Vec<T>, keep: impl Fn(usize) -> bool) {
    let mut i = 0;
    v.retain(|_| {
        let k = keep(i);
        i += 1;
        k
    });
}

/// The curves of every pair the learner tracks.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Curves {
    pairs: Vec<(PairId, Curve)>,
    /// Rows absorbed so far (orders the advice).
    rows: usize,
}

impl Curves {
    /// Takes in the learner's history rows, in order.
    pub fn absorb(&mut self, rows: &[HistoryRow]) {
        for row in rows {
            self.rows += 1;
            let at = match self.pairs.iter().position(|(k, _)| *k == row.pair) {
                Some(i) => i,
                None => {
                    self.pairs.push((row.pair, Curve::default()));
                    self.pairs.len() - 1
                }
            };
            let curve = &mut self.pairs[at].1;
            // Recommended (its bias rose), not merely discouraged by a
            // recommendation of another action at its state.
            if curve.sweeps.is_empty() || row.bias > curve.bias {
                curve.advised = (row.sweep, self.rows);
            }
            curve.bias = row.bias;
            curve.push(row);
        }
    }

    /// The [`MAX_CURVES`] most recently advised pairs' curves (oldest
    /// first), each thinned to at most [`MAX_CURVE_POINTS`] points (every
    /// k-th, the last always kept).
    pub fn views(
        &self,
        graph: &Graph,
        name: &dyn Fn(sculpt_advice::StateId) -> String,
    ) -> Vec<CurveView> {
        let mut order: Vec<&(PairId, Curve)> = self.pairs.iter().collect();
        order.sort_by_key(|(_, c)| c.advised);
        let skip = order.len().saturating_sub(MAX_CURVES);
        order
            .into_iter()
            .skip(skip)
            .map(|(k, c)| {
                let points = c.points();
                let n = points.len();
                let stride = n.div_ceil(MAX_CURVE_POINTS.saturating_sub(1).max(1)).max(1);
                let shown: Vec<&(usize, f64, f64)> = points
                    .iter()
                    .enumerate()
                    .filter(|&(i, _)| n <= MAX_CURVE_POINTS || i % stride == 0 || i + 1 == n)
                    .map(|(_, p)| p)
                    .collect();
                CurveView {
                    from: name(graph.source(*k)),
                    to: name(graph.target(*k)),
                    sweeps: shown.iter().map(|p| p.0).collect(),
                    user_reward: shown.iter().map(|p| p.1).collect(),
                    q: shown.iter().map(|p| p.2).collect(),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sculpt_advice::StateId;

    /// `0 → {1, 2}`: pairs 0 and 1 at state 0.
    fn graph() -> Graph {
        Graph::from_adjacency(&[vec![1, 2], vec![], vec![]]).unwrap()
    }

    fn row(sweep: usize, pair: u32, bias: i64) -> HistoryRow {
        HistoryRow {
            sweep,
            pair: PairId(pair),
            user_reward: sweep as f64 / 1000.0,
            q: 1.0 - sweep as f64 / 1000.0,
            bias,
        }
    }

    fn name(s: StateId) -> String {
        format!("s{}", s.0)
    }

    #[test]
    fn a_curve_is_kept_whole_up_to_its_store_then_halved() {
        let mut c = Curves::default();
        let rows: Vec<HistoryRow> = (0..STORED).map(|s| row(s, 0, 1)).collect();
        c.absorb(&rows);
        assert_eq!(
            c.pairs[0].1.sweeps.len(),
            STORED,
            "nothing dropped up to the store"
        );
        c.absorb(&[row(STORED, 0, 1)]);
        let curve = &c.pairs[0].1;
        // One more row: every other point of the 401 (the new one is on
        // the grid of stride 2).
        assert_eq!(curve.sweeps.len(), STORED / 2 + 1);
        assert_eq!(curve.sweeps[..3], [0, 2, 4]);
        assert_eq!(*curve.sweeps.last().unwrap(), STORED);
        assert_eq!(curve.stride, 2);
        assert_eq!(curve.q.len(), curve.sweeps.len());
        assert_eq!(curve.user_reward[1], 0.002);
        // The next row is off the grid: kept as the tail, shown last.
        c.absorb(&[row(STORED + 1, 0, 1)]);
        assert_eq!(c.pairs[0].1.sweeps.len(), STORED / 2 + 1);
        let points = c.pairs[0].1.points();
        assert_eq!(points.last().unwrap().0, STORED + 1);
    }

    #[test]
    fn the_points_do_not_depend_on_how_rows_arrive() {
        let rows: Vec<HistoryRow> = (0..5000).map(|s| row(s, 0, 1)).collect();
        let mut whole = Curves::default();
        whole.absorb(&rows);
        let mut chunked = Curves::default();
        for chunk in rows.chunks(7) {
            chunked.absorb(chunk);
        }
        assert_eq!(whole, chunked);
    }

    #[test]
    fn a_view_has_at_most_its_points_evenly_and_the_last() {
        let mut c = Curves::default();
        let rows: Vec<HistoryRow> = (0..3000).map(|s| row(s, 0, 1)).collect();
        c.absorb(&rows);
        let v = &c.views(&graph(), &name)[0];
        assert!(v.sweeps.len() <= MAX_CURVE_POINTS, "{}", v.sweeps.len());
        assert!(v.sweeps.len() >= MAX_CURVE_POINTS / 2, "{}", v.sweeps.len());
        assert_eq!(v.sweeps[0], 0);
        assert_eq!(*v.sweeps.last().unwrap(), 2999);
        let gaps: Vec<usize> = v.sweeps.windows(2).map(|w| w[1] - w[0]).collect();
        let inner = &gaps[..gaps.len() - 1];
        let (lo, hi) = (inner.iter().min().unwrap(), inner.iter().max().unwrap());
        assert_eq!(lo, hi, "evenly spaced but for the last: {gaps:?}");
        assert_eq!((v.from.as_str(), v.to.as_str()), ("s0", "s1"));
        for (i, &s) in v.sweeps.iter().enumerate() {
            assert_eq!(v.q[i], 1.0 - s as f64 / 1000.0);
            assert_eq!(v.user_reward[i], s as f64 / 1000.0);
        }
        // A short curve is shown whole.
        let mut short = Curves::default();
        short.absorb(&rows[..MAX_CURVE_POINTS]);
        assert_eq!(
            short.views(&graph(), &name)[0].sweeps.len(),
            MAX_CURVE_POINTS
        );
    }

    #[test]
    fn the_most_recently_recommended_come_last_and_the_oldest_go() {
        let mut c = Curves::default();
        // Pair 0 recommended at sweep 0, pair 1 at sweep 5 (pair 0's bias
        // falls then: discouraged, not recommended), pair 0 again at 9.
        c.absorb(&[row(0, 0, 1)]);
        c.absorb(&[row(5, 1, 1), row(5, 0, 0)]);
        let order = |c: &Curves| -> Vec<String> {
            c.views(&graph(), &name).into_iter().map(|v| v.to).collect()
        };
        assert_eq!(order(&c), ["s1", "s2"]);
        c.absorb(&[row(9, 0, 2), row(9, 1, 0)]);
        assert_eq!(order(&c), ["s2", "s1"]);
        // More pairs than shown: the least recently recommended go.
        let mut many = Curves::default();
        for k in 0..(MAX_CURVES as u32 + 3) {
            many.absorb(&[row(k as usize, k, 1)]);
        }
        let views = many.views(&graph_of(MAX_CURVES + 3), &name);
        assert_eq!(views.len(), MAX_CURVES);
        assert_eq!(views[0].to, "s4", "pairs 0, 1, 2 dropped");
    }

    #[test]
    fn the_store_holds_400_points_then_201() {
        assert_eq!(STORED, 400);
        let mut c = Curves::default();
        let rows: Vec<HistoryRow> = (0..400).map(|s| row(s, 0, 1)).collect();
        c.absorb(&rows);
        assert_eq!(c.pairs[0].1.sweeps.len(), 400);
        assert_eq!(c.pairs[0].1.stride, 1);
        c.absorb(&[row(400, 0, 1)]);
        assert_eq!(c.pairs[0].1.sweeps.len(), 201);
        assert_eq!(c.pairs[0].1.stride, 2);
    }

    #[test]
    fn advice_in_the_same_sweep_is_ordered_by_row() {
        let mut c = Curves::default();
        // Pair 0 first seen at sweep 0; at sweep 5 pair 1's row comes
        // before pair 0's, both recommended: pair 0 is the more recent.
        c.absorb(&[row(0, 0, 1)]);
        c.absorb(&[row(5, 1, 1), row(5, 0, 2)]);
        let to: Vec<String> = c.views(&graph(), &name).into_iter().map(|v| v.to).collect();
        assert_eq!(to, ["s2", "s1"]);
        assert_eq!(c.pairs[0].1.advised, (5, 3));
        assert_eq!(c.pairs[1].1.advised, (5, 2));
    }

    #[test]
    fn a_bias_that_stays_the_same_is_not_a_new_recommendation() {
        let mut c = Curves::default();
        c.absorb(&[row(0, 0, 1), row(5, 1, 1), row(6, 0, 1)]);
        let to: Vec<String> = c.views(&graph(), &name).into_iter().map(|v| v.to).collect();
        assert_eq!(to, ["s1", "s2"]);
        assert_eq!(c.pairs[0].1.advised, (0, 1));
    }

    /// `0 → 1, 2, …, n`: n pairs at state 0.
    fn graph_of(n: usize) -> Graph {
        let mut adjacency = vec![(1..=n as u32).collect::<Vec<_>>()];
        adjacency.extend((0..n).map(|_| Vec::new()));
        Graph::from_adjacency(&adjacency).unwrap()
    }
}
