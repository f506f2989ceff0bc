//! Rounding of reported figures: reports give millimetres to the micrometre, so that the same
//! model gives the same text on every machine.

pub(crate) fn round_to(x: f64, step: f64) -> f64 {
    // Adding zero turns -0 into 0, which reads better in a report.
    (x / step).round() * step + 0.0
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
