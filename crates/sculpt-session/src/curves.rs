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

/// One pair's curve as stored.
#[derive(Clone, Debug, Default, PartialEq)]
struct Curve {
    sweeps: Vec<usize>,
    user_reward: Vec<f64>,
    q: Vec<f64>,
    /// The bias of the last row.
    bias: i64,
    /// When it was last recommended: its bias rose (the order of "most
    /// recently advised").
    advised: (usize, usize),
}

impl Curve {
    fn push(&mut self, row: &HistoryRow) {
        self.sweeps.push(row.sweep);
        self.user_reward.push(row.user_reward);
        self.q.push(row.q);
        if self.sweeps.len() > STORED {
            // Every other point, the last kept: the same points whatever
            // the chunks the rows arrived in.
            let n = self.sweeps.len();
            let keep = |i: usize| i % 2 == 0 || i == n - 1;
            retain(&mut self.sweeps, keep);
            retain(&mut self.user_reward, keep);
            retain(&mut self.q, keep);
        }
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
                let n = c.sweeps.len();
                let stride = n.div_ceil(MAX_CURVE_POINTS.saturating_sub(1).max(1)).max(1);
                let keep = |i: usize| n <= MAX_CURVE_POINTS || i % stride == 0 || i + 1 == n;
                let pick = |v: &[f64]| -> Vec<f64> {
                    v.iter()
                        .enumerate()
                        .filter(|&(i, _)| keep(i))
                        .map(|(_, &x)| x)
                        .collect()
                };
                CurveView {
                    from: name(graph.source(*k)),
                    to: name(graph.target(*k)),
                    sweeps: c
                        .sweeps
                        .iter()
                        .enumerate()
                        .filter(|&(i, _)| keep(i))
                        .map(|(_, &x)| x)
                        .collect(),
                    user_reward: pick(&c.user_reward),
                    q: pick(&c.q),
                }
            })
            .collect()
    }
}
