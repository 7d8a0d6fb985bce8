//! From bias to user reward: the weighting functions, the paper's
//! transforms, the loop-preventing bounds, and the baselines.

use std::fmt;
use std::sync::Arc;

use crate::{AdviceError, Bias, Graph};

/// `ω*(x) = x / (1 + x)`: the weight of a positive bias; it tends to 1.
#[inline]
pub fn omega_star(x: f64) -> f64 {
    x / (1.0 + x)
}

/// `ω_*(x) = x / 10`: the weight of a negative bias; each net discouragement
/// lowers it by 0.1.
#[inline]
pub fn omega_lower(x: f64) -> f64 {
    x / 10.0
}

/// The general upper bound on a user reward: `r_v(s, a) < (1 − γ) Q(s, a) −
/// r_τ(s, a)`. At the fixed point of the update it guarantees
/// `Q(s, a^t) < V(t)` for any success probability in (0, 1], so greedy steps
/// whose composite reward obeys it climb `V` strictly and cannot close a
/// loop.
#[inline]
pub fn upper_bound(gamma: f64, q: f64, task_reward: f64) -> f64 {
    (1.0 - gamma) * q - task_reward
}

/// The general lower bound on a user reward: `r_v(s, a) > −max_b Q(s, b) −
/// r_τ(s, a)`: below it the best action's value would drop to zero or less.
#[inline]
pub fn lower_bound(max_q: f64, task_reward: f64) -> f64 {
    -max_q - task_reward
}

/// A smoothed user reward's residue below this is convergence error of the
/// smoothing (it reaches its target geometrically), not a reward: the
/// default `noise` of [`within_bounds`] at a converged tolerance of 1e-10.
pub const BOUND_NOISE: f64 = 1e-9;

/// Whether a user reward `r_v` lies within the bounds `(lower, upper)` as the
/// guarantee states them: a positive `r_v` strictly below the upper bound,
/// a negative one strictly above the lower bound, and none above
/// `max(upper, 0)`. Residues within `noise` of 0 count as 0.
pub fn within_bounds(r_v: f64, (lower, upper): (f64, f64), noise: f64) -> bool {
    let above = r_v > noise && r_v >= upper;
    let below = r_v < -noise && r_v <= lower;
    !above && !below && r_v <= upper.max(0.0) + noise
}

/// The paper's closed-form upper bound for a single final reward `R` and no
/// other rewards, for a state `n ≥ 1` steps from the goal:
/// `r_v < (1 − γ²) γ^(n−1) R`. It is the exact threshold at which a reward
/// on the backward action `(s_B, a^{s_A})` of a chain (with `s_B` at `n`
/// steps and `s_A` one step further) makes the two-cycle `s_B ↔ s_A` pay:
/// `r_v + γ² V(s_B) = V(s_B)` with `V(s_B) = γ^(n−1) R`, deterministic
/// transitions.
#[inline]
pub fn closed_form_upper_bound(gamma: f64, n: u32, final_reward: f64) -> f64 {
    (1.0 - gamma * gamma) * gamma.powi(n as i32 - 1) * final_reward
}

/// What a user-reward transform sees of one state-action pair `(s, a)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairContext {
    /// `bias_T(s, a)`.
    pub bias: i64,
    /// The discount factor γ.
    pub gamma: f64,
    /// `Q_T(s, a)`.
    pub q: f64,
    /// `max_{b ≠ a} Q_T(s, b)`; 0 when `a` is the only action.
    pub max_q_other: f64,
    /// `max_b Q_T(s, b)`.
    pub max_q: f64,
    /// `r_τ,T(s, a)`.
    pub task_reward: f64,
}

/// A user-supplied transform from a pair's bias (and values) to its user
/// reward. Whether it respects the bounds is up to it; the engine reports
/// the bounds either way.
pub trait UserRewardFn: Send + Sync {
    /// The user reward `r_v,T(s, a)` (before smoothing).
    fn user_reward(&self, ctx: &PairContext) -> f64;
}

/// How advice becomes reward.
#[derive(Clone)]
pub enum RewardModel {
    /// The paper's experiment (the default): for a positive bias
    /// `f₁ = ω*(bias) · U`, with `U = (1 − γ) Q(s, a) − r_τ` the upper
    /// bound, and 0 where `U ≤ 0` (a recommendation never punishes); for a
    /// negative bias `f₂ = min(0, max(ω_*(bias), ω*(|bias|) · L'))`, with
    /// `L' = −max_{b≠a} Q(s, b) − r_τ` (a discouragement never rewards, and
    /// approaches the lower bound without reaching it); 0 for a zero bias.
    /// See the crate docs, "The bounds case by case", for why each clamp
    /// is there.
    Paper,
    /// The generic form `f₁ = k · ω*(bias)`, still held below the upper
    /// bound (`min(k ω*, ω* U)` with `U` the upper bound, never negative);
    /// negative biases as [`RewardModel::Paper`].
    Generic {
        /// Scale of the positive user reward (≥ 0).
        k: f64,
    },
    /// Baseline: the bounds switched off. `k · ω*(bias)` for a positive
    /// bias and `k · ω_*(bias)` for a negative one, unclamped. Shows the
    /// loops of the paper's Figure 3.
    Unbounded {
        /// Scale (≥ 0).
        k: f64,
    },
    /// Baseline: potential-based shaping (Ng, Harada & Russell 1999),
    /// `F(s, a^t) = γ Φ(t) − Φ(s)`, with `Φ(t) = k · ω*(β(t))` where `β(t)`
    /// is the sum of the positive biases of the pairs that lead into `t`
    /// (how strongly the advisor wants the robot to arrive at `t`); `Φ` is 0
    /// at terminal states (goals, states without actions), and a failed
    /// controller (a transition from `s` to `s`) earns `(γ − 1) Φ(s)`. Then
    /// `Q'(s, a) = Q(s, a) − Φ(s)` exactly, so shaping cannot change the
    /// optimal policy, and cannot tune the route either.
    Potential {
        /// Scale of the potential (≥ 0).
        k: f64,
    },
    /// A user-supplied transform.
    Custom(Arc<dyn UserRewardFn>),
}

impl fmt::Debug for RewardModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RewardModel::Paper => f.write_str("Paper"),
            RewardModel::Generic { k } => write!(f, "Generic {{ k: {k} }}"),
            RewardModel::Unbounded { k } => write!(f, "Unbounded {{ k: {k} }}"),
            RewardModel::Potential { k } => write!(f, "Potential {{ k: {k} }}"),
            RewardModel::Custom(_) => f.write_str("Custom(..)"),
        }
    }
}

impl RewardModel {
    /// Checks the model's parameters.
    pub fn validate(&self) -> Result<(), AdviceError> {
        match self {
            RewardModel::Generic { k }
            | RewardModel::Unbounded { k }
            | RewardModel::Potential { k } => {
                if k.is_finite() && *k >= 0.0 {
                    Ok(())
                } else {
                    Err(AdviceError::InvalidParameter {
                        name: "k",
                        value: *k,
                        expected: "a finite number >= 0",
                    })
                }
            }
            RewardModel::Paper | RewardModel::Custom(_) => Ok(()),
        }
    }

    /// Whether the model keeps user rewards within the bounds by
    /// construction.
    pub fn is_bounded(&self) -> bool {
        matches!(self, RewardModel::Paper | RewardModel::Generic { .. })
    }

    /// The user reward of one pair, for the pairwise models. `None` for
    /// [`RewardModel::Potential`], which needs the whole bias table (see
    /// [`potentials`]).
    pub fn user_reward(&self, ctx: &PairContext) -> Option<f64> {
        let x = ctx.bias as f64;
        Some(match self {
            RewardModel::Paper => paper(ctx, 1.0, f64::INFINITY),
            RewardModel::Generic { k } => paper(ctx, 0.0, *k),
            RewardModel::Unbounded { k } => match ctx.bias {
                b if b > 0 => k * omega_star(x),
                b if b < 0 => k * omega_lower(x),
                _ => 0.0,
            },
            RewardModel::Potential { .. } => return None,
            RewardModel::Custom(f) => f.user_reward(ctx),
        })
    }
}

/// The paper's transforms: for a positive bias `ω* · U` (with `U` the upper
/// bound, 0 when `U ≤ 0`), capped by `k · ω*` unless `bound_only`; for a
/// negative bias [`discouragement`].
fn paper(ctx: &PairContext, bound_only: f64, k: f64) -> f64 {
    let x = ctx.bias as f64;
    match ctx.bias {
        b if b > 0 => {
            let u = upper_bound(ctx.gamma, ctx.q, ctx.task_reward);
            if u <= 0.0 {
                return 0.0;
            }
            let w = omega_star(x);
            let bounded = w * u;
            if bound_only > 0.0 {
                bounded
            } else {
                bounded.min(k * w)
            }
        }
        b if b < 0 => discouragement(ctx),
        _ => 0.0,
    }
}

/// `f₂` for a negative bias `x`: `min(0, max(ω_*(x), ω*(−x) · L'))` with
/// `L' = −max_{b≠a} Q(s, b) − r_τ(s, a)`.
///
/// - As printed, `f₂ = max(ω_*, L')` is positive whenever `L' > 0`, i.e.
///   whenever every other action at `s` is worth less than `−r_τ(s, a)`
///   (they all lead towards states to avoid): the discouraged pair would be
///   *rewarded*, above its upper bound, and can close a loop. The outer
///   `min(0, ·)` forbids that: a discouragement never rewards.
/// - As printed, `f₂` reaches `L'` exactly after finitely many
///   discouragements; where `L'` equals the lower bound (the other actions
///   are worth at least as much as `a`) the pair then sits *on* the bound,
///   which the paper states strictly. On a transition into a goal whose
///   alternatives are worth 0 (dead ends) that makes the goal transition
///   worth exactly 0, a tie the greedy policy may break towards the dead
///   end. Weighting the bound by `ω*(−x) ∈ [½, 1)`, as `f₁` weights the
///   upper bound, approaches it as advice accumulates without reaching it.
fn discouragement(ctx: &PairContext) -> f64 {
    let x = ctx.bias as f64;
    let l_other = -ctx.max_q_other - ctx.task_reward;
    omega_lower(x).max(omega_star(-x) * l_other).min(0.0)
}

/// The potentials `Φ(t) = k · ω*(β(t))` of [`RewardModel::Potential`], one per
/// state, where `β(t)` sums the positive biases of the pairs leading into `t`.
pub fn potentials(k: f64, graph: &Graph, bias: &Bias) -> Vec<f64> {
    let mut beta = vec![0i64; graph.states()];
    for (pair, b) in bias.entries() {
        if b > 0 {
            beta[graph.target(pair).get()] += b;
        }
    }
    beta.into_iter()
        .map(|b| if b > 0 { k * omega_star(b as f64) } else { 0.0 })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx(bias: i64, q: f64, max_q_other: f64) -> PairContext {
        PairContext {
            bias,
            gamma: 0.9,
            q,
            max_q_other,
            max_q: q.max(max_q_other),
            task_reward: 0.0,
        }
    }

    #[test]
    fn weights_are_the_papers() {
        // ω*(x) = x / (1 + x) and ω_*(x) = x / 10, compared with literals.
        assert_eq!(omega_star(1.0), 0.5);
        assert_eq!(omega_star(3.0), 0.75);
        assert_eq!(omega_lower(-1.0), -0.1);
        assert_eq!(omega_lower(-3.0), -0.3);
        assert_eq!(omega_lower(-10.0), -1.0);
    }

    #[test]
    fn paper_quadruple() {
        let m = RewardModel::Paper;
        // bias 2: ω* = 2/3 of the upper bound 0.1 · 50 = 5.
        assert!((m.user_reward(&ctx(2, 50.0, 40.0)).unwrap() - 10.0 / 3.0).abs() < 1e-12);
        // The task reward enters the upper bound: 0.1 · 50 − (−2) = 7.
        let with_task = PairContext {
            task_reward: -2.0,
            ..ctx(1, 50.0, 40.0)
        };
        assert!((m.user_reward(&with_task).unwrap() - 3.5).abs() < 1e-12);
        // Negative bias: −0.1 per discouragement while far from the bound.
        assert_eq!(m.user_reward(&ctx(-3, 50.0, 40.0)), Some(-0.3));
        // Near the bound: ω*(30) · (−max_{b≠a} Q − r_τ) = (30/31) · (−0.5).
        let v = m.user_reward(&ctx(-30, 50.0, 0.5)).unwrap();
        assert!((v - (-0.5 * 30.0 / 31.0)).abs() < 1e-15, "{v}");
        assert!(v > -0.5, "strictly above the bound");
        assert_eq!(m.user_reward(&ctx(0, 50.0, 40.0)), Some(0.0));
        // A negative upper bound: a recommendation never punishes.
        assert_eq!(m.user_reward(&ctx(5, -1.0, 0.0)), Some(0.0));
        assert_eq!(m.user_reward(&ctx(5, 0.0, 0.0)), Some(0.0));
    }

    #[test]
    fn f2_takes_the_other_actions_only() {
        // a is the best action (Q 0.8) and the others are worth 0.3: the
        // bound uses max_{b≠a} Q = 0.3, not max_b Q = 0.8.
        let c = PairContext {
            bias: -20,
            gamma: 0.9,
            q: 0.8,
            max_q_other: 0.3,
            max_q: 0.8,
            task_reward: 0.0,
        };
        let v = RewardModel::Paper.user_reward(&c).unwrap();
        assert!((v - (-0.3 * 20.0 / 21.0)).abs() < 1e-15, "{v}");
    }

    #[test]
    fn a_discouragement_never_rewards() {
        // Every other action at s is worth less than 0 (they lead towards a
        // state to avoid): −max_{b≠a} Q − r_τ = 9 > 0. As printed, f₂ would
        // be +9; it is 0.
        let c = PairContext {
            bias: -1,
            gamma: 0.9,
            q: 0.5,
            max_q_other: -9.0,
            max_q: 0.5,
            task_reward: 0.0,
        };
        assert_eq!(RewardModel::Paper.user_reward(&c), Some(0.0));
        assert_eq!(RewardModel::Generic { k: 1.0 }.user_reward(&c), Some(0.0));
        // Just below zero, the weighted bound: (1/2) · (−0.02) = −0.01.
        let c = PairContext {
            max_q_other: 0.02,
            ..c
        };
        assert!((RewardModel::Paper.user_reward(&c).unwrap() + 0.01).abs() < 1e-15);
    }

    #[test]
    fn generic_and_unbounded() {
        let g = RewardModel::Generic { k: 1.0 };
        assert!(
            (g.user_reward(&ctx(1, 50.0, 0.0)).unwrap() - 0.5).abs() < 1e-12,
            "k ω* below the bound"
        );
        assert!(
            (g.user_reward(&ctx(1, 4.0, 0.0)).unwrap() - 0.2).abs() < 1e-12,
            "held at ω* U"
        );
        let u = RewardModel::Unbounded { k: 100.0 };
        assert_eq!(u.user_reward(&ctx(1, 4.0, 0.0)), Some(50.0));
        assert_eq!(u.user_reward(&ctx(-2, 4.0, 0.0)), Some(-20.0));
        assert!(RewardModel::Unbounded { k: f64::NAN }.validate().is_err());
    }

    #[test]
    fn within_bounds_is_strict_with_a_noise_floor() {
        let n = 1e-9;
        assert!(within_bounds(0.05, (-1.0, 0.1), n));
        assert!(!within_bounds(0.1, (-1.0, 0.1), n), "on the upper bound");
        assert!(within_bounds(-0.5, (-1.0, 0.1), n));
        assert!(!within_bounds(-1.0, (-1.0, 0.1), n), "on the lower bound");
        // A negative upper bound (a goal transition): 0 and small negative
        // rewards are allowed, a positive one is not.
        assert!(within_bounds(0.0, (-2.0, -0.9), n));
        assert!(within_bounds(-0.1, (-2.0, -0.9), n));
        assert!(!within_bounds(0.01, (-2.0, -0.9), n));
        // Residues within the noise are 0; beyond it they count.
        assert!(within_bounds(5e-10, (-1.0, -0.5), n));
        assert!(!within_bounds(2e-9, (-1.0, -0.5), n));
        assert!(within_bounds(-5e-10, (0.3, 1.0), n));
        assert!(!within_bounds(-2e-9, (0.3, 1.0), n));
    }

    #[test]
    fn closed_form_is_the_two_cycle_threshold() {
        let (gamma, r): (f64, f64) = (0.9, 100.0);
        for n in 1..6 {
            let v_b = gamma.powi(n - 1) * r;
            let bound = closed_form_upper_bound(gamma, n as u32, r);
            assert!((bound + gamma * gamma * v_b - v_b).abs() < 1e-9);
        }
    }
}
