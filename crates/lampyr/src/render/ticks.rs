//! "Nice" axis ticks: steps of 1, 2, 2.5 or 5 × 10^k, and their labels.
//!
//! For a range [min, max] and a wished-for number of intervals n, the step is the smallest nice
//! number ≥ (max − min) / n, and the ticks are the multiples of the step that lie in the range
//! (Heckbert 1990, "Nice numbers for graph labels", Graphics Gems, with 2.5 added to the mantissas).

/// The mantissas of nice steps, increasing.
const MANTISSAS: [f64; 4] = [1.0, 2.0, 2.5, 5.0];

/// The smallest nice step (1, 2, 2.5 or 5 × 10^k) that is at least `rough` (> 0, finite); `None`
/// for a step that is not positive and finite, or whose nice step would overflow.
pub fn nice_step(rough: f64) -> Option<f64> {
    if !(rough > 0.0 && rough.is_finite()) {
        return None;
    }
    let mut exponent = rough.log10().floor();
    // Rounding of log10 can put `rough` just outside [10^k, 10^(k+1)).
    if 10f64.powf(exponent) > rough {
        exponent -= 1.0;
    }
    let decade = 10f64.powf(exponent);
    let mantissa = MANTISSAS.iter().copied().find(|&m| m * decade >= rough * (1.0 - 1e-12)).unwrap_or(10.0);
    Some(mantissa * decade).filter(|step| step.is_finite())
}

/// Ticks for the range from `min` to `max` with about `intervals` intervals between them: the
/// multiples of [`nice_step`]((max − min) / intervals) within [min, max] (to a relative 10⁻⁹ of the
/// step), increasing. A range of one value gives that value alone; a range that is not finite, or
/// reversed, gives none.
pub fn nice_ticks(min: f64, max: f64, intervals: usize) -> Vec<f64> {
    if !(min.is_finite() && max.is_finite()) || max < min {
        return Vec::new();
    }
    match nice_step((max - min) / intervals.max(1) as f64) {
        Some(step) => ticks_with_step(min, max, step),
        None => vec![min],
    }
}

/// The multiples of `step` (> 0) within [`min`, `max`] (to a relative 10⁻⁹ of the step), increasing,
/// with the rounding noise of k × step removed; none for a step that is not positive and finite, or
/// more than 10⁵ ticks.
pub fn ticks_with_step(min: f64, max: f64, step: f64) -> Vec<f64> {
    if !(step > 0.0 && step.is_finite() && min.is_finite() && max.is_finite()) {
        return Vec::new();
    }
    let slack = 1e-9 * step;
    let first = ((min - slack) / step).ceil();
    let last = ((max + slack) / step).floor();
    if !(first.is_finite() && last.is_finite() && last - first <= 1e5) {
        return Vec::new();
    }
    (first as i64..=last as i64).map(|k| snap(k as f64 * step, step)).collect()
}

/// The step between successive ticks of `ticks`, or `None` for fewer than two.
pub fn tick_step(ticks: &[f64]) -> Option<f64> {
    (ticks.len() >= 2).then(|| ticks[1] - ticks[0])
}

/// `value` with the rounding noise of k × step removed (at the precision its label shows).
fn snap(value: f64, step: f64) -> f64 {
    let decimals = decimals_for(step);
    if decimals > 15 {
        return value;
    }
    let scale = 10f64.powi(decimals as i32);
    let snapped = (value * scale).round() / scale;
    if snapped == 0.0 {
        0.0
    } else {
        snapped
    }
}

/// Decimals that labels of ticks `step` apart need: none for steps ≥ 1 with an integer mantissa,
/// one more for a mantissa of 2.5.
pub fn decimals_for(step: f64) -> usize {
    if !(step > 0.0 && step.is_finite()) {
        return 0;
    }
    let mut decimals = 0usize;
    let mut scaled = step;
    // Shift the decimal point until the step is a whole number (to a relative 10⁻⁹).
    while decimals < 20 && (scaled - scaled.round()).abs() > 1e-9 * scaled.max(1.0) {
        scaled *= 10.0;
        decimals += 1;
    }
    decimals
}

/// The label of a tick at `value` among ticks `step` apart: fixed decimals as the step needs,
/// U+2212 "−" for negative values, no "−0"; scientific notation (`1.5e-7`, `2e+09`) for magnitudes
/// of 10⁷ and over, or steps under 10⁻⁴.
pub fn format_tick(value: f64, step: f64) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    let magnitude = value.abs().max(step.abs());
    let text = if magnitude >= 1e7 || (step > 0.0 && step < 1e-4) {
        let mantissa_decimals = decimals_for(step / 10f64.powf(magnitude.log10().floor())).min(6);
        let text = format!("{value:.mantissa_decimals$e}");
        // Rust writes 1.5e-7 and 2e9; show the exponent's sign for positive exponents too.
        match text.split_once('e') {
            Some((m, e)) if !e.starts_with('-') => format!("{m}e+{e}"),
            _ => text,
        }
    } else {
        let decimals = decimals_for(step);
        format!("{:.*}", decimals, value)
    };
    let text = if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        text.trim_start_matches('-').to_string()
    } else {
        text
    };
    match text.strip_prefix('-') {
        Some(rest) => format!("−{rest}"),
        None => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_round_up_to_one_two_two_and_a_half_or_five() {
        let cases = [
            (1.0, 1.0),
            (1.2, 2.0),
            (2.0, 2.0),
            (2.1, 2.5),
            (2.6, 5.0),
            (5.1, 10.0),
            (0.03, 0.05),
            (730.0, 1000.0),
            (0.22, 0.25),
            (1e-9, 1e-9),
        ];
        for (rough, step) in cases {
            let got = nice_step(rough).unwrap();
            assert!((got - step).abs() <= 1e-12 * step, "{rough} → {got}, expected {step}");
        }
        assert_eq!(nice_step(0.0), None);
        assert_eq!(nice_step(-1.0), None);
        assert_eq!(nice_step(f64::NAN), None);
        assert_eq!(nice_step(f64::INFINITY), None);
        assert_eq!(nice_step(1.5e308), None);
        assert!(ticks_with_step(-1e308, 1e308, 1e-300).is_empty());
        assert!(ticks_with_step(0.0, 1.0, 0.0).is_empty());
    }

    #[test]
    fn ticks_are_the_multiples_of_the_step_within_the_range() {
        assert_eq!(nice_ticks(0.0, 10.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(nice_ticks(13.0, 87.0, 6), vec![20.0, 40.0, 60.0, 80.0]);
        assert_eq!(nice_ticks(-1.0, 1.0, 4), vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        assert_eq!(nice_ticks(0.0, 1.0, 4), vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        // Rounding noise of k × 0.1 is removed, and the end is kept despite it.
        assert_eq!(nice_ticks(0.0, 0.3, 3), vec![0.0, 0.1, 0.2, 0.3]);
        assert_eq!(nice_ticks(0.7, 0.7, 5), vec![0.7]);
        assert!(nice_ticks(1.0, 0.0, 5).is_empty());
        assert!(nice_ticks(f64::NAN, 1.0, 5).is_empty());
        assert!(nice_ticks(0.0, f64::INFINITY, 5).is_empty());
        for (min, max, n) in [(3.7, 1234.5, 6), (-0.013, 0.0021, 5), (1e5, 1e5 + 3.0, 7)] {
            let ticks = nice_ticks(min, max, n);
            let step = tick_step(&ticks).unwrap();
            assert!(ticks.len() >= n / 2 && ticks.len() <= 2 * n + 1, "{min}..{max}: {ticks:?}");
            assert!(ticks.iter().all(|&t| t >= min - 1e-9 * step && t <= max + 1e-9 * step));
            assert!(ticks.windows(2).all(|w| ((w[1] - w[0]) - step).abs() < 1e-9 * step));
        }
    }

    #[test]
    fn labels_show_the_decimals_the_step_needs() {
        assert_eq!(format_tick(200.0, 50.0), "200");
        assert_eq!(format_tick(0.5, 0.5), "0.5");
        assert_eq!(format_tick(0.75, 0.25), "0.75");
        assert_eq!(format_tick(2.5, 2.5), "2.5");
        assert_eq!(format_tick(1.0, 0.5), "1.0");
        assert_eq!(format_tick(-2.0, 1.0), "−2");
        assert_eq!(format_tick(-0.0, 1.0), "0");
        assert_eq!(format_tick(-1e-17, 0.1), "0.0");
        assert_eq!(format_tick(1.5e-7, 5e-8), "1.5e-7");
        assert_eq!(format_tick(2e9, 1e9), "2e+9");
        assert_eq!(format_tick(-3e8, 1e8), "−3e+8");
        assert_eq!(decimals_for(0.025), 3);
        assert_eq!(decimals_for(100.0), 0);
    }
}
