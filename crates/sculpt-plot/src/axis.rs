//! Axes: ranges, ticks and number formatting.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;

use crate::PlotError;

/// An `f64` axis with the given ticks. (plotters' `with_key_points` on an `f64`
/// range loses the value formatter, so its mesh cannot be configured.)
pub(crate) struct TickedAxis {
    pub(crate) range: Range<f64>,
    pub(crate) ticks: Vec<f64>,
}

impl Ranged for TickedAxis {
    // Labels always come from an explicit formatter.
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        RangedCoordf64::from(self.range.clone()).map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        // Ticks are bold points only: no light mesh lines.
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

/// A tick every `step` cells, with `step` in 1, 2, 5, 10, 20, 50, … so that
/// there are at most `max_ticks` ticks (`max_ticks` ≥ 1).
pub(crate) fn tick_step(n: usize, max_ticks: usize) -> usize {
    let max_ticks = max_ticks.max(1);
    let mut scale: usize = 1;
    loop {
        for m in [1, 2, 5] {
            let step = scale.saturating_mul(m);
            if n.div_ceil(step) <= max_ticks {
                return step;
            }
        }
        scale = scale.saturating_mul(10);
    }
}

/// `lo..hi` covering `values` with `margin` × the span on each side; a
/// degenerate span is widened so that the axis stays readable. No values:
/// `0..1`.
pub(crate) fn padded_range(values: impl Iterator<Item = f64>, margin: f64) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo > hi {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(hi.abs()).max(1.0) {
        let pad = (lo.abs() * 0.1).max(0.5);
        return (lo - pad, hi + pad);
    }
    (lo - margin * span, hi + margin * span)
}

/// `(lo, hi)` if it can be an axis: finite ends with `lo < hi`.
pub(crate) fn checked_range(
    axis: &'static str,
    (lo, hi): (f64, f64),
) -> Result<(f64, f64), PlotError> {
    if lo.is_finite() && hi.is_finite() && lo < hi && (hi - lo).is_finite() {
        Ok((lo, hi))
    } else {
        Err(PlotError::InvalidRange { axis, lo, hi })
    }
}

/// `v` with three significant digits, without trailing zeros: 180, 12.5, 8,
/// 0.00123.
pub(crate) fn short_number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{}", if v == 0.0 { 0.0 } else { v });
    }
    let decimals = (2 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
    trim_zeros(format!("{v:.decimals$}"))
}

/// An axis tick: `v` rounded to 6 decimals, without trailing zeros (plotters
/// prints 50 as "50.0").
pub(crate) fn tick_label(v: f64) -> String {
    trim_zeros(format!("{v:.6}"))
}

fn trim_zeros(mut s: String) -> String {
    if s.contains('.') {
        let kept = s.trim_end_matches('0').trim_end_matches('.').len();
        s.truncate(kept);
    }
    if s == "-0" { "0".to_owned() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(short_number(180.0), "180");
        assert_eq!(short_number(12.5), "12.5");
        assert_eq!(short_number(8.0), "8");
        assert_eq!(short_number(0.0), "0");
        assert_eq!(short_number(-0.0), "0");
        assert_eq!(short_number(4213.7), "4214");
        assert_eq!(short_number(0.001234), "0.00123");
        assert_eq!(short_number(-2.0), "-2");
        assert_eq!(tick_label(50.0), "50");
        assert_eq!(tick_label(0.30000000000000004), "0.3");
        assert_eq!(tick_label(-0.0000001), "0");
        assert_eq!(tick_label(-1.5), "-1.5");
    }

    #[test]
    fn tick_steps_are_round() {
        assert_eq!(tick_step(0, 10), 1);
        assert_eq!(tick_step(1, 10), 1);
        assert_eq!(tick_step(10, 10), 1);
        assert_eq!(tick_step(12, 10), 2);
        assert_eq!(tick_step(50, 10), 5);
        assert_eq!(tick_step(51, 10), 10);
        assert_eq!(tick_step(100, 10), 10);
        assert_eq!(tick_step(101, 10), 20);
        assert_eq!(tick_step(usize::MAX, 10), tick_step(usize::MAX, 10));
        assert_eq!(tick_step(5, 0), 5, "at least one tick");
    }

    #[test]
    fn padded_ranges() {
        assert_eq!(padded_range([].into_iter(), 0.1), (0.0, 1.0));
        assert_eq!(padded_range([2.0].into_iter(), 0.1), (1.5, 2.5));
        assert_eq!(padded_range([10.0, 10.0].into_iter(), 0.1), (9.0, 11.0));
        assert_eq!(padded_range([0.0, 10.0].into_iter(), 0.1), (-1.0, 11.0));
        assert_eq!(
            padded_range([10.0, 0.0, 5.0].into_iter(), 0.1),
            (-1.0, 11.0)
        );
    }

    #[test]
    fn ranges_are_checked() {
        assert_eq!(checked_range("y", (0.0, 1.0)), Ok((0.0, 1.0)));
        for bad in [
            (1.0, 1.0),
            (1.0, 0.0),
            (f64::NAN, 1.0),
            (0.0, f64::INFINITY),
            (-f64::MAX, f64::MAX),
        ] {
            let err = checked_range("y", bad).unwrap_err();
            assert!(
                matches!(err, PlotError::InvalidRange { axis: "y", lo, hi }
                    if lo.to_bits() == bad.0.to_bits() && hi.to_bits() == bad.1.to_bits()),
                "{bad:?}: {err:?}"
            );
        }
    }
}
