//! The statistics of the frequency ratios, measured against predicted
//! ([`RatioStats`]).

use serde::Serialize;

/// Statistics of predicted/measured frequency ratios.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RatioStats {
    /// Number of ratios.
    pub n: usize,
    /// Median ratio.
    pub median: f64,
    /// Smallest and largest ratio.
    pub range: [f64; 2],
    /// Geometric standard deviation `exp(sd(ln r))`.
    pub geometric_sd: f64,
    /// `b` of `ratio ∝ m^b` (least squares on logs), with at least three masses.
    pub mass_exponent: Option<f64>,
}

fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

/// Least-squares slope of `y` on `x`.
fn slope(xy: &[(f64, f64)]) -> Option<f64> {
    let n = xy.len() as f64;
    let (mx, my) = xy
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxx: f64 = xy.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    (xy.len() >= 3 && sxx > 0.0).then(|| sxy / sxx)
}

/// The statistics of `(ratio, mass)` pairs, if any.
pub fn ratio_stats(pairs: &[(f64, Option<f64>)]) -> Option<RatioStats> {
    if pairs.is_empty() {
        return None;
    }
    let mut r: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    r.sort_by(f64::total_cmp);
    let logs: Vec<f64> = r.iter().map(|x| x.ln()).collect();
    let n = logs.len() as f64;
    let mean = logs.iter().sum::<f64>() / n;
    let var = logs.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    let by_mass: Vec<(f64, f64)> = pairs
        .iter()
        .filter_map(|(ratio, m)| Some(((*m)?.ln(), ratio.ln())))
        .collect();
    Some(RatioStats {
        n: r.len(),
        median: median(&r),
        range: [r[0], r[r.len() - 1]],
        geometric_sd: var.sqrt().exp(),
        mass_exponent: slope(&by_mass),
    })
}
