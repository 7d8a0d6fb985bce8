//! Statistics for learning runs: censored times (runs that may not reach
//! their reference within the budget) and paired per-seed measures (the
//! conditions of a study share their seeds, so seed `i` of one condition and
//! seed `i` of another form a pair).
//!
//! - Censored times: Kaplan–Meier survival curves, quantiles read off them,
//!   the settled fraction with a Wilson interval; the log-rank and Fisher
//!   tests for *independent* groups.
//! - Paired measures: the Wilcoxon signed-rank test, the exact sign test
//!   (for censored pairs, on the pairs whose order is known), a seeded
//!   percentile bootstrap over pairs for intervals, Holm's correction
//!   across a family of tests, and quantiles of plain numbers.
//!
//! Conventions: quantiles of plain numbers interpolate linearly between
//! order statistics (Hyndman and Fan's type 7, numpy's and R's default), so
//! the median of an even count is the mean of the two middle values; a
//! Kaplan–Meier quantile is the first time at which the curve falls to
//! `1 − q` or below. p-values are two-sided.
//!
//! Numerics: the Kaplan–Meier estimator, Fisher's test, the sign test and
//! the signed-rank test's exact distribution (up to 50 non-zero pairs
//! without ties) are exact up to rounding (Fisher's test and the sign test
//! sum probabilities in log space, relative error about 1e-12). The
//! log-rank test and the signed-rank test's large-sample form use the
//! normal approximation through [`erfc`] (absolute error below 1e-12).
//! The bootstrap is a Monte Carlo estimate: deterministic given its seed.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::Serialize;

/// One run's outcome: settled after `time` (executions, sweeps), or still
/// unsettled when its budget ran out at `time` (censored).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Outcome {
    /// When it settled, or when it was last seen unsettled.
    pub time: f64,
    /// Whether it settled (`false`: censored at `time`).
    pub settled: bool,
}

impl Outcome {
    /// A run that settled at `time`.
    pub fn settled(time: f64) -> Outcome {
        Outcome {
            time,
            settled: true,
        }
    }

    /// A run censored at `time`.
    pub fn censored(time: f64) -> Outcome {
        Outcome {
            time,
            settled: false,
        }
    }
}

/// A Kaplan–Meier estimate of `S(t) = P(not yet settled after t)`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KaplanMeier {
    /// `(t, S(t))` just after each distinct settling time, ascending; `S` is
    /// 1 before the first.
    pub steps: Vec<(f64, f64)>,
    /// The censoring times (for tick marks on the curve).
    pub censored: Vec<f64>,
    /// Number of runs.
    pub n: usize,
}

impl KaplanMeier {
    /// The estimate from `outcomes` (any order). At a time where runs both
    /// settle and are censored, the settled ones count first (the usual
    /// convention).
    pub fn new(outcomes: &[Outcome]) -> KaplanMeier {
        let mut sorted = outcomes.to_vec();
        sorted.sort_by(|a, b| a.time.total_cmp(&b.time).then(b.settled.cmp(&a.settled)));
        let mut at_risk = sorted.len();
        let mut s = 1.0;
        let mut steps = Vec::new();
        let mut censored = Vec::new();
        let mut i = 0;
        while i < sorted.len() {
            let t = sorted[i].time;
            let (mut events, mut gone) = (0usize, 0usize);
            while i < sorted.len() && sorted[i].time == t {
                if sorted[i].settled {
                    events += 1;
                } else {
                    censored.push(t);
                }
                gone += 1;
                i += 1;
            }
            if events > 0 {
                s *= 1.0 - events as f64 / at_risk as f64;
                steps.push((t, s));
            }
            at_risk -= gone;
        }
        KaplanMeier {
            steps,
            censored,
            n: outcomes.len(),
        }
    }

    /// `S(t)`.
    pub fn survival(&self, t: f64) -> f64 {
        self.steps
            .iter()
            .take_while(|&&(ti, _)| ti <= t)
            .last()
            .map_or(1.0, |&(_, s)| s)
    }

    /// The `q`-quantile of the settling time, `q ∈ (0, 1)`: the first time
    /// at which `S(t) ≤ 1 − q`; `None` when the curve never gets that low
    /// (too many runs censored to know).
    pub fn quantile(&self, q: f64) -> Option<f64> {
        self.steps
            .iter()
            .find(|&&(_, s)| s <= 1.0 - q + 1e-12)
            .map(|&(t, _)| t)
    }
}

/// The summary of one condition's runs that a report prints.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CensoredSummary {
    /// Runs.
    pub n: usize,
    /// Runs that settled within their budget.
    pub settled: usize,
    /// Wilson 95 % interval of the settled fraction.
    pub settled_ci: (f64, f64),
    /// Kaplan–Meier quartiles of the settling time (`None`: not reached).
    pub q1: Option<f64>,
    /// The median.
    pub median: Option<f64>,
    /// The third quartile.
    pub q3: Option<f64>,
    /// The survival curve.
    pub curve: KaplanMeier,
}

impl CensoredSummary {
    /// Summarises `outcomes`.
    pub fn new(outcomes: &[Outcome]) -> CensoredSummary {
        let curve = KaplanMeier::new(outcomes);
        let settled = outcomes.iter().filter(|o| o.settled).count();
        CensoredSummary {
            n: outcomes.len(),
            settled,
            settled_ci: wilson(settled, outcomes.len()),
            q1: curve.quantile(0.25),
            median: curve.quantile(0.5),
            q3: curve.quantile(0.75),
            curve,
        }
    }
}

/// The Wilson score 95 % interval of a proportion `k / n` (`(0, 1)` for
/// `n = 0`).
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054;
    let (n, p) = (n as f64, k as f64 / n as f64);
    let denom = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / denom;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The log-rank test of equal settling-time distributions in two groups:
/// `(χ², p)` with one degree of freedom. `p = 1` when no run settled.
pub fn log_rank(a: &[Outcome], b: &[Outcome]) -> (f64, f64) {
    let mut times: Vec<f64> = a
        .iter()
        .chain(b)
        .filter(|o| o.settled)
        .map(|o| o.time)
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    let (mut observed_minus_expected, mut variance) = (0.0, 0.0);
    for &t in &times {
        let at_risk = |g: &[Outcome]| g.iter().filter(|o| o.time >= t).count() as f64;
        let events = |g: &[Outcome]| g.iter().filter(|o| o.settled && o.time == t).count() as f64;
        let (n1, n2) = (at_risk(a), at_risk(b));
        let (d1, d) = (events(a), events(a) + events(b));
        let n = n1 + n2;
        observed_minus_expected += d1 - d * n1 / n;
        if n > 1.0 {
            variance += d * (n1 / n) * (n2 / n) * (n - d) / (n - 1.0);
        }
    }
    if variance <= 0.0 {
        return (0.0, 1.0);
    }
    let chi2 = observed_minus_expected * observed_minus_expected / variance;
    (chi2, erfc((chi2 / 2.0).sqrt()))
}

/// Fisher's exact test (two-sided) of equal proportions `k1 / n1` and
/// `k2 / n2`: the probability, under the hypergeometric law with the
/// margins fixed, of a table at most as likely as the one observed.
pub fn fisher_exact(k1: usize, n1: usize, k2: usize, n2: usize) -> f64 {
    let (k, n) = (k1 + k2, n1 + n2);
    let lf = log_factorials(n);
    let log_p = |x: usize| -> f64 {
        // P(X = x): x successes in group 1.
        lf[k] + lf[n - k] + lf[n1] + lf[n2]
            - lf[x]
            - lf[k - x]
            - lf[n1 - x]
            - lf[n2 - (k - x)]
            - lf[n]
    };
    let lo = k.saturating_sub(n2);
    let hi = k.min(n1);
    let observed = log_p(k1);
    let total: f64 = (lo..=hi)
        .map(log_p)
        .filter(|&lp| lp <= observed + 1e-9)
        .map(f64::exp)
        .sum();
    total.min(1.0)
}

fn log_factorials(n: usize) -> Vec<f64> {
    let mut lf = vec![0.0; n + 1];
    for i in 1..=n {
        lf[i] = lf[i - 1] + (i as f64).ln();
    }
    lf
}

/// The complementary error function `erfc(x) = 1 − erf(x)`: the Maclaurin
/// series of `erf` for `|x| < 3`, and for larger `|x|` the continued
/// fraction `erfc(x) = e^(−x²)/√π · 1/(x + (1/2)/(x + 1/(x + (3/2)/(x + …))))`
/// evaluated bottom-up with 60 terms. Absolute error below 1e-12 (the
/// series loses a few digits to cancellation near 3).
pub fn erfc(x: f64) -> f64 {
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    let sqrt_pi = std::f64::consts::PI.sqrt();
    if x < 3.0 {
        // erf(x) = 2/√π Σ (−1)^n x^(2n+1) / (n! (2n + 1)).
        let (mut term, mut sum) = (x, x);
        for n in 1..200 {
            term *= -x * x / n as f64;
            let add = term / (2 * n + 1) as f64;
            sum += add;
            if add.abs() < 1e-17 * sum.abs() {
                break;
            }
        }
        1.0 - 2.0 / sqrt_pi * sum
    } else {
        let mut f = x;
        for k in (1..=60).rev() {
            f = x + (k as f64 / 2.0) / f;
        }
        (-x * x).exp() / sqrt_pi / f
    }
}

/// The `q`-quantile of `xs` (any order, no NaN), `q ∈ [0, 1]`, by linear
/// interpolation between order statistics (type 7); `None` for no numbers.
pub fn quantile(xs: &[f64], q: f64) -> Option<f64> {
    if xs.is_empty() {
        return None;
    }
    Some(quantile_in_place(&mut xs.to_vec(), q))
}

/// [`quantile`] of a non-empty `v`, reordering it. The one or two order
/// statistics type 7 needs, by selection (O(n)): the same values a full
/// sort gives (`total_cmp` orders them).
pub(crate) fn quantile_in_place(v: &mut [f64], q: f64) -> f64 {
    let h = (v.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    let (_, &mut at, rest) = v.select_nth_unstable_by(lo, f64::total_cmp);
    match rest.iter().copied().min_by(f64::total_cmp) {
        Some(next) if frac > 0.0 => at + frac * (next - at),
        _ => at,
    }
}

fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    match sorted.get(lo + 1) {
        Some(&next) if frac > 0.0 => sorted[lo] + frac * (next - sorted[lo]),
        _ => sorted[lo],
    }
}

/// Median and quartiles of plain (uncensored) numbers, type 7.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Quartiles {
    /// The first quartile.
    pub q1: f64,
    /// The median.
    pub median: f64,
    /// The third quartile.
    pub q3: f64,
}

impl Quartiles {
    /// The quartiles of `xs`; `None` for no numbers.
    pub fn of(xs: &[f64]) -> Option<Quartiles> {
        if xs.is_empty() {
            return None;
        }
        let mut sorted = xs.to_vec();
        sorted.sort_by(f64::total_cmp);
        Some(Quartiles {
            q1: quantile_sorted(&sorted, 0.25),
            median: quantile_sorted(&sorted, 0.5),
            q3: quantile_sorted(&sorted, 0.75),
        })
    }
}

/// The Wilcoxon signed-rank test of "the paired differences are symmetric
/// about 0".
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SignedRank {
    /// Pairs with a non-zero difference (zeros are dropped: Wilcoxon's
    /// convention).
    pub n: usize,
    /// The sum of the ranks of the positive differences (midranks for
    /// ties of `|d|`).
    pub w_plus: f64,
    /// The normal score of `w_plus` (with the tie correction of the
    /// variance; no continuity correction), `0` when `n = 0`.
    pub z: f64,
    /// Two-sided p.
    pub p: f64,
    /// Whether `p` is from the exact distribution (`n ≤ 50`, no ties) or
    /// the normal approximation.
    pub exact: bool,
}

/// The Wilcoxon signed-rank test on paired differences `d` (no NaN). Exact
/// for up to 50 non-zero differences without ties, else the normal
/// approximation. Agrees with `scipy.stats.wilcoxon(d)`: with its defaults
/// when `d` has no zeros; with zeros, with `method="exact"` in the exact
/// range (scipy's default then switches to the normal approximation,
/// while here the exact law of the non-zero differences is used).
pub fn wilcoxon_signed_rank(d: &[f64]) -> SignedRank {
    let mut nz: Vec<f64> = d.iter().copied().filter(|&x| x != 0.0).collect();
    let n = nz.len();
    if n == 0 {
        return SignedRank {
            n: 0,
            w_plus: 0.0,
            z: 0.0,
            p: 1.0,
            exact: true,
        };
    }
    nz.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    let (mut w_plus, mut ties_term, mut tied) = (0.0, 0.0, false);
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && nz[j + 1].abs() == nz[i].abs() {
            j += 1;
        }
        // Ranks i+1 ..= j+1 share their mean.
        let rank = (i + j + 2) as f64 / 2.0;
        let t = (j - i + 1) as f64;
        if t > 1.0 {
            tied = true;
            ties_term += t * t * t - t;
        }
        w_plus += rank * nz[i..=j].iter().filter(|&&x| x > 0.0).count() as f64;
        i = j + 1;
    }
    let nf = n as f64;
    let mean = nf * (nf + 1.0) / 4.0;
    let var = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - ties_term / 48.0;
    let z = if var > 0.0 {
        (w_plus - mean) / var.sqrt()
    } else {
        0.0
    };
    let exact = n <= 50 && !tied;
    let p = if exact {
        signed_rank_exact_p(n, w_plus.round() as usize)
    } else if var > 0.0 {
        erfc(z.abs() / std::f64::consts::SQRT_2)
    } else {
        1.0
    };
    SignedRank {
        n,
        w_plus,
        z,
        p: p.min(1.0),
        exact,
    }
}

/// Two-sided exact p of `W⁺ = w` with `n` untied non-zero differences:
/// `2 · min(P(W⁺ ≤ w), P(W⁺ ≥ w))`, the counts of subsets of `1..=n` by sum.
fn signed_rank_exact_p(n: usize, w: usize) -> f64 {
    let max = n * (n + 1) / 2;
    let mut ways = vec![0f64; max + 1];
    ways[0] = 1.0;
    for r in 1..=n {
        for s in (r..=max).rev() {
            ways[s] += ways[s - r];
        }
    }
    let total = 2f64.powi(n as i32);
    let below: f64 = ways[..=w.min(max)].iter().sum();
    let above: f64 = ways[w.min(max)..].iter().sum();
    (2.0 * below.min(above) / total).min(1.0)
}

/// The exact two-sided sign test: of `plus + minus` pairs whose order is
/// known, `plus` went one way; `p = min(1, 2 · P(X ≤ min(plus, minus)))`
/// with `X ~ Binomial(plus + minus, 1/2)`. `1` when no pair is ordered.
pub fn sign_test(plus: usize, minus: usize) -> f64 {
    let n = plus + minus;
    if n == 0 {
        return 1.0;
    }
    let lf = log_factorials(n);
    let k = plus.min(minus);
    let ln_half_n = n as f64 * 0.5f64.ln();
    let tail: f64 = (0..=k)
        .map(|x| (lf[n] - lf[x] - lf[n - x] + ln_half_n).exp())
        .sum();
    (2.0 * tail).min(1.0)
}

/// A seeded percentile bootstrap over `n` paired units: `resamples` times,
/// `n` units drawn with replacement (their indices given to `statistic`);
/// the interval between the `(1 − level)/2` and `(1 + level)/2` quantiles
/// of the statistic (type 7). Statistics that come out infinite or NaN in a
/// resample (a median not reached) are kept in order (NaN sorts last), so
/// an interval may be open-ended. `None` for `n = 0`.
pub fn bootstrap_interval(
    n: usize,
    statistic: &dyn Fn(&[usize]) -> f64,
    level: f64,
    resamples: usize,
    seed: u64,
) -> Option<(f64, f64)> {
    bootstrap_intervals(n, statistic, &[level], resamples, seed).map(|v| v[0])
}

/// [`bootstrap_interval`] at several `levels` from one set of resamples:
/// the same intervals as one call per level with the same `seed`, for the
/// work of one.
pub fn bootstrap_intervals(
    n: usize,
    statistic: &dyn Fn(&[usize]) -> f64,
    levels: &[f64],
    resamples: usize,
    seed: u64,
) -> Option<Vec<(f64, f64)>> {
    if n == 0 || resamples == 0 {
        return None;
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut idx = vec![0usize; n];
    let mut stats: Vec<f64> = (0..resamples)
        .map(|_| {
            for i in &mut idx {
                *i = rng.random_range(0..n);
            }
            statistic(&idx)
        })
        .collect();
    stats.sort_by(f64::total_cmp);
    Some(
        levels
            .iter()
            .map(|level| {
                let tail = (1.0 - level) / 2.0;
                (
                    quantile_sorted(&stats, tail),
                    quantile_sorted(&stats, 1.0 - tail),
                )
            })
            .collect(),
    )
}

/// Holm's step-down adjustment of the p-values of a family of tests (any
/// order; the adjusted values come back in the same order): the `i`-th
/// smallest is multiplied by `m − i` (0-based `i`), made non-decreasing,
/// capped at 1. It controls the family-wise error rate under any
/// dependence between the tests.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]).then(a.cmp(&b)));
    let mut adjusted = vec![0.0; m];
    let mut running: f64 = 0.0;
    for (i, &k) in order.iter().enumerate() {
        running = running.max(((m - i) as f64 * p[k]).min(1.0));
        adjusted[k] = running;
    }
    adjusted
}

/// A p-value as a report prints it: `p = 0.042` from 0.001 up, else in
/// scientific notation (`p = 3.1e-12`), `p < 1e-300` where it underflows.
pub fn format_p(p: f64) -> String {
    if p >= 0.001 {
        format!("p = {p:.3}")
    } else if p > 1e-300 {
        format!("p = {p:.1e}")
    } else {
        "p < 1e-300".into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kaplan_meier_by_hand() {
        // Times 1, 2, 2 (settled), 3 (censored), 4 (settled), 5 (censored).
        let o = [
            Outcome::settled(2.0),
            Outcome::censored(3.0),
            Outcome::settled(1.0),
            Outcome::settled(4.0),
            Outcome::settled(2.0),
            Outcome::censored(5.0),
        ];
        let km = KaplanMeier::new(&o);
        // S(1) = 5/6; S(2) = 5/6 · 3/5 = 1/2; S(4) = 1/2 · 1/2 = 1/4.
        let expect = [(1.0, 5.0 / 6.0), (2.0, 0.5), (4.0, 0.25)];
        assert_eq!(km.steps.len(), 3);
        for ((t, s), (te, se)) in km.steps.iter().zip(expect) {
            assert_eq!(*t, te);
            assert!((s - se).abs() < 1e-15, "{s} vs {se}");
        }
        assert_eq!(km.censored, [3.0, 5.0]);
        assert_eq!(km.survival(0.5), 1.0);
        assert_eq!(km.survival(3.0), 0.5);
        assert_eq!(km.quantile(0.5), Some(2.0));
        assert_eq!(km.quantile(0.25), Some(2.0));
        assert_eq!(km.quantile(0.75), Some(4.0));
        assert_eq!(km.quantile(0.9), None);
    }

    #[test]
    fn censoring_ties_count_after_events() {
        let km = KaplanMeier::new(&[Outcome::censored(1.0), Outcome::settled(1.0)]);
        assert_eq!(km.steps, [(1.0, 0.5)]);
    }

    #[test]
    fn summary_of_all_censored() {
        let s = CensoredSummary::new(&[Outcome::censored(10.0); 4]);
        assert_eq!((s.n, s.settled, s.median), (4, 0, None));
        assert_eq!(s.settled_ci.0, 0.0);
        assert!(
            (s.settled_ci.1 - 0.489_891_2).abs() < 1e-6,
            "{:?}",
            s.settled_ci
        );
    }

    #[test]
    fn wilson_reference_values() {
        // 8 of 10: Wilson 95 % interval (0.4902, 0.9433).
        let (lo, hi) = wilson(8, 10);
        assert!(
            (lo - 0.490_162).abs() < 1e-5 && (hi - 0.943_318).abs() < 1e-5,
            "{lo} {hi}"
        );
    }

    #[test]
    fn erfc_reference_values() {
        for (x, e) in [
            (0.0, 1.0),
            (0.5, 0.479_500_122_186_953_5),
            (1.0, 0.157_299_207_050_285_1),
            (2.0, 0.004_677_734_981_047_266),
            (-1.0, 1.842_700_792_949_715),
            (3.5, 7.430_983_723_414_128e-7),
            (5.0, 1.537_459_794_428_035e-12),
        ] {
            assert!(
                (erfc(x) - e).abs() < 1e-12,
                "erfc({x}) = {} vs {e}",
                erfc(x)
            );
        }
    }

    #[test]
    fn fisher_reference_values() {
        // Lady tasting tea: 3 of 4 against 1 of 4, two-sided p = 0.4857.
        assert!((fisher_exact(3, 4, 1, 4) - 0.485_714_285_714).abs() < 1e-9);
        // 10/10 against 0/10: p = 2 / C(20, 10).
        assert!((fisher_exact(10, 10, 0, 10) - 2.0 / 184_756.0).abs() < 1e-15);
        assert!((fisher_exact(5, 10, 5, 10) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn log_rank_by_hand() {
        // Group a settles at 1 and 2, group b at 3 and 4 (no censoring).
        let a = [Outcome::settled(1.0), Outcome::settled(2.0)];
        let b = [Outcome::settled(3.0), Outcome::settled(4.0)];
        // t=1: n1 2, n 4, d 1: O−E = 1 − 1/2, V = 1·(1/2)(1/2)(3/3) = 1/4.
        // t=2: n1 1, n 3, d 1: O−E = 1 − 1/3, V = (1/3)(2/3) = 2/9.
        // t=3, 4: n1 = 0: O−E −0, V 0. χ² = (7/6)² / (17/36) = 49/17.
        let (chi2, p) = log_rank(&a, &b);
        assert!((chi2 - 49.0 / 17.0).abs() < 1e-12, "{chi2}");
        assert!((p - erfc((chi2 / 2.0).sqrt())).abs() < 1e-15);
        assert!(p > 0.05 && p < 0.1, "{p}");
        assert_eq!(
            log_rank(&[Outcome::censored(1.0)], &[Outcome::censored(2.0)]),
            (0.0, 1.0)
        );
    }

    proptest::proptest! {
        /// Selection gives bit for bit what a full sort gives, ties,
        /// signed zeros, infinities and NaN included.
        #[test]
        fn quantile_by_selection_is_the_sorted_one(
            xs in proptest::collection::vec(
                proptest::prop_oneof![
                    -1e3f64..1e3,
                    proptest::strategy::Just(0.0),
                    proptest::strategy::Just(-0.0),
                    proptest::strategy::Just(f64::INFINITY),
                    proptest::strategy::Just(f64::NAN),
                    proptest::strategy::Strategy::prop_map(0i32..5, f64::from),
                ],
                1..60,
            ),
            q in 0.0f64..=1.0,
        ) {
            let mut sorted = xs.clone();
            sorted.sort_by(f64::total_cmp);
            let want = quantile_sorted(&sorted, q);
            let got = quantile(&xs, q).unwrap();
            proptest::prop_assert_eq!(got.to_bits(), want.to_bits(), "{:?} at {}", xs, q);
        }
    }

    #[test]
    fn bootstrap_intervals_are_the_one_level_intervals() {
        let d: Vec<f64> = (0..37)
            .map(|i| ((i * 7919) % 101) as f64 / 10.0 - 3.0)
            .collect();
        let stat =
            |idx: &[usize]| quantile(&idx.iter().map(|&i| d[i]).collect::<Vec<_>>(), 0.5).unwrap();
        let both = bootstrap_intervals(d.len(), &stat, &[0.95, 0.9], 500, 17).unwrap();
        assert_eq!(
            both[0],
            bootstrap_interval(d.len(), &stat, 0.95, 500, 17).unwrap()
        );
        assert_eq!(
            both[1],
            bootstrap_interval(d.len(), &stat, 0.9, 500, 17).unwrap()
        );
        assert!(both[1].0 >= both[0].0 && both[1].1 <= both[0].1);
        assert!(bootstrap_intervals(0, &stat, &[0.95], 500, 17).is_none());
    }

    #[test]
    fn quantiles_interpolate_like_numpy() {
        // numpy.quantile([1, 2, 3, 4], [0.25, 0.5, 0.75]) = 1.75, 2.5, 3.25.
        let q = Quartiles::of(&[4.0, 1.0, 3.0, 2.0]).unwrap();
        assert_eq!((q.q1, q.median, q.q3), (1.75, 2.5, 3.25));
        let q = Quartiles::of(&[7.0, 1.0, 3.0]).unwrap();
        assert_eq!((q.q1, q.median, q.q3), (2.0, 3.0, 5.0));
        assert_eq!(quantile(&[5.0], 0.9), Some(5.0));
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&[1.0, 2.0], 0.0), Some(1.0));
        assert_eq!(quantile(&[1.0, 2.0], 1.0), Some(2.0));
    }

    /// `scipy.stats.wilcoxon` (1.x, defaults) on the tied and the large
    /// example below.
    const P_TIES: f64 = 0.031_307_797_908_540_22;
    const P_LARGE: f64 = 0.035_900_123_215_878_11;

    #[test]
    fn signed_rank_matches_scipy() {
        // scipy.stats.wilcoxon(d): exact (n ≤ 50, no ties).
        let d = [1.5, -0.5, 2.0, 3.0, -4.0, 6.0, 7.0, 0.0, 9.0, -1.0];
        let r = wilcoxon_signed_rank(&d);
        assert_eq!((r.n, r.exact), (9, true));
        // Ranks of |d| (zero dropped): 0.5→1, 1→2, 1.5→3, 2→4, 3→5, 4→6,
        // 6→7, 7→8, 9→9; W⁻ = 1+6+2 = 9, W⁺ = 45 − 9 = 36; scipy's p.
        assert_eq!(r.w_plus, 36.0);
        assert!((r.p - 0.128_906_25).abs() < 1e-12, "{}", r.p);
        // With ties: the normal approximation with the tie correction.
        let d = [1.0, 1.0, 2.0, -2.0, 3.0, 3.0, 3.0, -1.0, 4.0, 5.0];
        let r = wilcoxon_signed_rank(&d);
        assert!(!r.exact);
        // |d| ranks: 1,1,1 → 2; 2,2 → 4.5; 3,3,3 → 7; W⁻ = 2 + 4.5.
        assert_eq!(r.w_plus, 48.5);
        // var = 10·11·21/24 − (24 + 6 + 24)/48; scipy's |z| and p.
        assert!((r.z - 2.153_138_466_574_267).abs() < 1e-9, "{}", r.z);
        assert!((r.p - P_TIES).abs() < 1e-12, "{}", r.p);
        // Large n: the normal approximation.
        let d: Vec<f64> = (1..=60)
            .map(|i| if i % 3 == 0 { -(i as f64) } else { i as f64 })
            .collect();
        let r = wilcoxon_signed_rank(&d);
        assert_eq!((r.n, r.exact, r.w_plus), (60, false, 1200.0));
        assert!((r.p - P_LARGE).abs() < 1e-12, "{}", r.p);
        let zero = wilcoxon_signed_rank(&[0.0, 0.0]);
        assert_eq!((zero.n, zero.p), (0, 1.0));
    }

    #[test]
    fn signed_rank_exact_tails_by_hand() {
        // n = 3: sums 0..=6 have 1,1,1,2,1,1,1 subsets of 8; W⁺ = 6 is the
        // top: p = 2 · 1/8.
        assert!((signed_rank_exact_p(3, 6) - 0.25).abs() < 1e-15);
        assert!((signed_rank_exact_p(3, 0) - 0.25).abs() < 1e-15);
        // W⁺ = 3, the middle: capped at 1.
        assert_eq!(signed_rank_exact_p(3, 3), 1.0);
        // W⁺ = 1: P(≤ 1) = 2/8.
        assert!((signed_rank_exact_p(3, 1) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn sign_test_is_the_binomial_tail() {
        // 9 of 10 one way: 2 · (1 + 10) / 1024.
        assert!((sign_test(9, 1) - 22.0 / 1024.0).abs() < 1e-14);
        assert!((sign_test(1, 9) - 22.0 / 1024.0).abs() < 1e-14);
        assert_eq!(sign_test(5, 5), 1.0);
        assert_eq!(sign_test(0, 0), 1.0);
        // 0 of 20: 2 / 2²⁰.
        assert!((sign_test(20, 0) - 2.0 / 1_048_576.0).abs() < 1e-18);
    }

    #[test]
    fn holm_by_hand() {
        // m = 4: sorted 0.01, 0.02, 0.03, 0.5 → 0.04, 0.06, 0.06, 0.5.
        let adj = holm(&[0.03, 0.5, 0.01, 0.02]);
        let expect = [0.06, 0.5, 0.04, 0.06];
        for (a, e) in adj.iter().zip(expect) {
            assert!((a - e).abs() < 1e-15, "{adj:?}");
        }
        assert_eq!(holm(&[0.6, 0.9]), [1.0, 1.0]);
        assert!(holm(&[]).is_empty());
    }

    #[test]
    fn bootstrap_is_seeded_and_covers_the_statistic() {
        let xs: Vec<f64> = (0..101).map(f64::from).collect();
        let median = |idx: &[usize]| {
            let v: Vec<f64> = idx.iter().map(|&i| xs[i]).collect();
            quantile(&v, 0.5).unwrap()
        };
        let a = bootstrap_interval(xs.len(), &median, 0.95, 2000, 7).unwrap();
        let b = bootstrap_interval(xs.len(), &median, 0.95, 2000, 7).unwrap();
        assert_eq!(a, b);
        assert!(
            a.0 < 50.0 && a.1 > 50.0 && a.0 > 30.0 && a.1 < 70.0,
            "{a:?}"
        );
        // A constant statistic: a zero-width interval.
        assert_eq!(
            bootstrap_interval(5, &|_| 2.0, 0.95, 100, 1),
            Some((2.0, 2.0))
        );
        assert_eq!(bootstrap_interval(0, &|_| 2.0, 0.95, 100, 1), None);
    }

    #[test]
    fn p_values_are_never_printed_as_zero() {
        assert_eq!(format_p(0.0421), "p = 0.042");
        assert_eq!(format_p(0.001), "p = 0.001");
        assert_eq!(format_p(0.000_31), "p = 3.1e-4");
        assert_eq!(format_p(0.0), "p < 1e-300");
        assert_eq!(format_p(1.0), "p = 1.000");
    }

    // ---- pins found by cargo mutants (docs/mutants.md) ----

    #[test]
    fn log_rank_with_events_in_both_groups_at_once() {
        // a settles at 1 and 2, b at 1 and 3.
        let a = [Outcome::settled(1.0), Outcome::settled(2.0)];
        let b = [Outcome::settled(1.0), Outcome::settled(3.0)];
        // t=1: n1 2, n 4, d 2 (one each): O−E = 1 − 2·2/4 = 0,
        //      V = 2·(1/2)(1/2)·2/3 = 1/3.
        // t=2: n1 1, n 2, d 1: O−E = 1 − 1/2, V = 1·(1/2)(1/2)·1/1 = 1/4.
        // t=3: n1 0: nothing. χ² = (1/2)² / (7/12) = 3/7.
        let (chi2, p) = log_rank(&a, &b);
        assert!((chi2 - 3.0 / 7.0).abs() < 1e-15, "{chi2}");
        assert!((p - 0.512_690_760_261_923_4).abs() < 1e-12, "{p}");
        // The groups swapped: the same test.
        let (chi2_ba, _) = log_rank(&b, &a);
        assert!((chi2_ba - 3.0 / 7.0).abs() < 1e-15, "{chi2_ba}");
    }

    #[test]
    fn log_rank_skips_the_variance_of_a_lone_run() {
        // a settles at 1, b at 2. t=1: n1 1, n 2, d 1: O−E = 1/2, V = 1/4.
        // t=2: one run at risk (n = 1): no variance term (it would be
        // 0/0). χ² = (1/4) / (1/4) = 1, p = erfc(√½).
        let (chi2, p) = log_rank(&[Outcome::settled(1.0)], &[Outcome::settled(2.0)]);
        assert_eq!(chi2, 1.0);
        assert!((p - 0.317_310_507_862_914).abs() < 1e-12, "{p}");
    }

    #[test]
    fn erfc_at_three_takes_the_continued_fraction() {
        // The series near 3 is good to about 3e-14 here; the continued
        // fraction, used from 3 on, to the last digit.
        assert!(
            (erfc(3.0) - 2.209_049_699_858_544e-5).abs() < 1e-18,
            "{}",
            erfc(3.0)
        );
    }

    #[test]
    fn quantiles_on_an_order_statistic_next_to_infinity() {
        // A median that is never reached is infinite: a quantile that
        // falls exactly on the finite neighbour is that number, not
        // 0 · ∞ = NaN.
        let inf = f64::INFINITY;
        assert_eq!(quantile(&[1.0, 2.0, inf], 0.5), Some(2.0));
        assert_eq!(quantile(&[1.0, inf], 0.0), Some(1.0));
        assert_eq!(quantile(&[1.0, inf], 1.0), Some(inf));
        let q = Quartiles::of(&[4.0, inf, 1.0, 3.0, 2.0]).unwrap();
        assert_eq!((q.q1, q.median, q.q3), (2.0, 3.0, 4.0));
        assert_eq!(quantile(&[1.0, 2.0, inf], 0.75), Some(inf));
    }

    #[test]
    fn signed_rank_is_exact_up_to_50_pairs() {
        // 1..=n, every 4th negative, no ties.
        let d = |n: i32| -> Vec<f64> {
            (1..=n)
                .map(|i| {
                    if i % 4 == 0 {
                        -f64::from(i)
                    } else {
                        f64::from(i)
                    }
                })
                .collect()
        };
        // n = 50: W⁻ = 4 · (1 + … + 12) = 312, W⁺ = 1275 − 312 = 963; the
        // exact two-sided p (subset counts, computed with exact integers)
        // is 0.001330357872394…; the normal approximation would give
        // 0.001677.
        let r = wilcoxon_signed_rank(&d(50));
        assert_eq!((r.n, r.w_plus, r.exact), (50, 963.0, true));
        assert!((r.p - 0.001_330_357_872_394_216_7).abs() < 1e-15, "{}", r.p);
        // n = 51: the normal approximation, z = (1014 − 663) / √11381.5.
        let r = wilcoxon_signed_rank(&d(51));
        assert_eq!((r.n, r.w_plus, r.exact), (51, 1014.0, false));
        assert!((r.z - 3.290_086_870_618_966).abs() < 1e-12, "{}", r.z);
        assert!((r.p - 0.001_001_564_564_926_420_2).abs() < 1e-12, "{}", r.p);
    }

    #[test]
    fn p_values_at_the_underflow_boundary() {
        assert_eq!(format_p(1e-300), "p < 1e-300");
        assert_eq!(format_p(2e-300), "p = 2.0e-300");
        assert_eq!(format_p(0.000_999), "p = 1.0e-3");
    }

    #[test]
    fn bootstrap_interval_is_between_the_tail_quantiles_of_the_resamples() {
        // A statistic that counts its calls: the 101 resamples give 0, 1,
        // …, 100, so the 50 % interval is their 25 % and 75 % quantiles,
        // 25 and 75, whatever the draws.
        let calls = std::cell::Cell::new(0usize);
        let count = |idx: &[usize]| {
            assert_eq!(idx.len(), 3);
            assert!(idx.iter().all(|&i| i < 3), "{idx:?}");
            let c = calls.get();
            calls.set(c + 1);
            c as f64
        };
        assert_eq!(
            bootstrap_interval(3, &count, 0.5, 101, 11),
            Some((25.0, 75.0))
        );
        assert_eq!(calls.get(), 101);
        // Level 0: the median of the resamples, at both ends.
        calls.set(0);
        assert_eq!(
            bootstrap_interval(3, &count, 0.0, 101, 11),
            Some((50.0, 50.0))
        );
        assert_eq!(bootstrap_interval(3, &count, 0.5, 0, 11), None);
    }

    #[test]
    fn sign_test_sums_binomial_coefficients_beyond_the_first_two() {
        // 8 of 10 one way: 2 · (1 + 10 + 45) / 1024.
        assert!((sign_test(8, 2) - 112.0 / 1024.0).abs() < 1e-14);
        // 3 of 12: 2 · (1 + 12 + 66 + 220) / 4096.
        assert!((sign_test(3, 9) - 598.0 / 4096.0).abs() < 1e-14);
    }
}
