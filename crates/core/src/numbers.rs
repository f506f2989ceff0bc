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
