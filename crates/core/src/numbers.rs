//! Rounding of reported figures: reports give millimetres to the micrometre, so that the same
//! model gives the same text on every machine.

/// `x` to the nearest multiple of `step`, a power of ten's reciprocal (1e-3, 1e-6).
pub(crate) fn round_to(x: f64, step: f64) -> f64 {
    // Dividing by the whole number of steps a unit gives the double nearest the decimal
    // (11261 / 1000 is 11.261; 11261 * 0.001 is 11.261000000000001). Adding zero turns -0 into 0,
    // which reads better in a report.
    let steps = (1.0 / step).round();
    (x * steps).round() / steps + 0.0
}

/// A point in millimetres, to the micrometre.
pub(crate) fn round_point(p: [f64; 3]) -> [f64; 3] {
    p.map(|x| round_to(x, 1e-3))
}

/// A figure that spans many orders of magnitude (a safety factor, a stress), to four significant
/// digits.
pub(crate) fn round_significant(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(3 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounded_figures_are_the_doubles_nearest_their_decimals() {
        assert_eq!(round_to(11.2610004, 1e-3).to_string(), "11.261");
        assert_eq!(round_to(3.5999999999999996, 1e-6).to_string(), "3.6");
        assert_eq!(round_to(-0.0001, 1e-3).to_string(), "0");
    }
}
