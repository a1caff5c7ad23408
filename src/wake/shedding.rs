//! Where vortex points leave the wing and how strong they are (thesis §4.4.1,
//! eq 73 and Fig 26).
//!
//! # Layout
//!
//! `K` wake control points per wing at spans `r_0 < r_1 < … < r_{K−1} = l*`
//! (on the outstretched wing; they move with the retracting wing like any
//! point of it). By default `r_k = l* (k + ½)/(K − ½)`: evenly spaced, the last
//! at the tip, the first half a spacing out from the shoulder so the two
//! wings' root filaments do not coincide on the plane of symmetry (the thesis
//! notes their downwash there, §5.6.2).
//!
//! The control points are the edges of `K − 1` spanwise strips — the
//! "vortex filaments" of Fig 26 in the vortex-lattice sense, a horseshoe of
//! bound circulation `Γ_i` each. Strip `i` spans `[b_i, b_{i+1}]` with
//! `b_0 = 0` (the innermost strip carries the lift from the shoulder) and
//! `b_i = r_i` otherwise.
//!
//! # Circulation (eq 73)
//!
//! The circulation of a blade element follows from its lift per unit span
//! by Kutta–Joukowski, `Γ_j = l′_j / (ρ U)` with `l′_j = ½ρ|u4|² c_j c_l`:
//!
//! * [`CirculationSpeed::Local`] (default): `U = |u4|`, the element's local
//!   speed, `Γ_j = ½ |u4| c_j c_l` — the section's own Kutta–Joukowski
//!   relation, valid at any flight speed including hover (`V∞ → 0`);
//! * [`CirculationSpeed::Freestream`]: `U = ‖V∞‖` as eq 73 prints it
//!   (falls back to the local speed when `V∞ = 0`).
//!
//! `c_l` is signed, so is `Γ`; positive `Γ` is lift along `û4 × ŷ4` (up on a
//! downstroke). The strip circulation is the span-weighted mean of the
//! element circulations over the strip (the blade elements are piecewise
//! constant; the thesis's "finite difference approximation of the lift
//! distribution").
//!
//! # Vortex-point strengths (Fig 26)
//!
//! "The strength of a vortex point … is defined in the same manner as in the
//! standard vortex lattice method, by subtracting the strength of the two
//! neighbouring vortex filaments at the instant the vortex point is released
//! … points released from the most inboard or outboard control points are
//! assigned strengths based on the circulation of the most inboard or
//! outboard filaments." So the point released at control point `k` carries
//!
//! ```text
//! Γ_point,k = Γ_{k−1} − Γ_k,   with Γ_{−1} = Γ_{K−1} = 0
//! ```
//!
//! (the root point gets `−Γ_0`, the tip point `+Γ_{K−2}`; the sum over a wing
//! is zero at every instant), oriented along its filament from older to newer
//! points, i.e. towards the wing.
//!
//! The root point shedding `−Γ_0` is what "circulation zero between the two
//! wings" means: each wing is a free-ended lifting line. Off the plane of
//! symmetry (the default `r_0 > 0`) the two wings' root filaments form a
//! counter-rotating pair whose vorticity largely cancels far away (as the
//! thesis says, §5.6.2) but which induces *upwash* on the line of symmetry of
//! a glide; the thesis describes downwash there, which this reading does not
//! reproduce (it would need root points of the tip's sense, and then a wing's
//! trailing circulation would not sum to zero). With the root control point on
//! the shoulder (`span_fractions` starting at 0) the root filaments coincide,
//! cancel exactly, and the classical lifting-line wake with downwash across
//! the whole span results. This is the trailing vorticity; the thesis
//! does not shed the spanwise vorticity of a changing bound circulation. As an
//! option ([`ShedVorticity::Lattice`](super::ShedVorticity)) the change
//! `Γ_i(t_j) − Γ_i(t_{j−1})` of each strip between releases is also shed, as a
//! spanwise element between the rows of points, which makes the lattice
//! satisfy Helmholtz's laws.

use serde::{Deserialize, Serialize};

use crate::model::geometry::WingGeometry;
use crate::model::Histories;

/// Which speed turns lift per span into circulation (eq 73).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum CirculationSpeed {
    /// The element's local speed `|u4|`: `Γ = ½ |u4| c c_l`.
    #[default]
    Local,
    /// The flight speed `‖V∞‖` (eq 73 as printed); the local speed when `V∞ = 0`.
    Freestream,
}

/// Default span fractions of the `K` wake control points, `(k + ½)/(K − ½)`.
pub fn default_span_fractions(k: usize) -> Vec<f64> {
    let denom = k as f64 - 0.5;
    (0..k).map(|i| (i as f64 + 0.5) / denom).collect()
}

/// Control points and strips of one wing.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ReleaseLayout {
    /// Spans of the `K` wake control points on the outstretched wing (m).
    pub span_m: Vec<f64>,
    /// `K` strip boundaries `b_0 = 0, b_1 = r_1, …, b_{K−1} = r_{K−1}` (m).
    pub strip_bounds_m: Vec<f64>,
    /// Weights of element `j` in strip `i`, `[i * N_j + j]`, each row summing to 1.
    #[serde(skip)]
    weights: Vec<f64>,
    #[serde(skip)]
    elements: usize,
}

impl ReleaseLayout {
    /// Lay out control points at `span_fractions` (strictly increasing, in
    /// `[0, 1]`, at least two) of `geometry`'s wing.
    ///
    /// # Panics
    ///
    /// With fewer than two span fractions ([`WakeSettings::validate`](super::WakeSettings::validate)
    /// refuses those).
    pub fn new(geometry: &WingGeometry, span_fractions: &[f64]) -> ReleaseLayout {
        assert!(
            span_fractions.len() >= 2,
            "a wake needs at least two control points per wing"
        );
        let l = geometry.wing_length_m();
        let span_m: Vec<f64> = span_fractions.iter().map(|f| f * l).collect();
        let k = span_m.len();
        let mut strip_bounds_m = span_m.clone();
        strip_bounds_m[0] = 0.0;
        let el = geometry.elements();
        let n_j = el.len();
        let mut weights = vec![0.0; (k - 1) * n_j];
        for i in 0..k - 1 {
            let (a, b) = (strip_bounds_m[i], strip_bounds_m[i + 1]);
            for j in 0..n_j {
                let lo = j as f64 * el.width_m;
                let hi = lo + el.width_m;
                let overlap = (b.min(hi) - a.max(lo)).max(0.0);
                weights[i * n_j + j] = overlap / (b - a);
            }
        }
        ReleaseLayout {
            span_m,
            strip_bounds_m,
            weights,
            elements: n_j,
        }
    }

    /// Number of control points `K`.
    pub fn len(&self) -> usize {
        self.span_m.len()
    }

    /// True when there are no control points.
    pub fn is_empty(&self) -> bool {
        self.span_m.is_empty()
    }

    /// Number of strips `K − 1`.
    pub fn strips(&self) -> usize {
        self.span_m.len() - 1
    }

    /// Strip circulations from element circulations.
    pub fn strip_circulation(&self, element_circulation: &[f64], out: &mut [f64]) {
        let n_j = self.elements;
        for (i, o) in out.iter_mut().enumerate() {
            let w = &self.weights[i * n_j..(i + 1) * n_j];
            *o = w
                .iter()
                .zip(element_circulation)
                .map(|(w, g)| w * g)
                .sum::<f64>();
        }
    }
}

/// Circulation of element `j` at time point `n` (m²/s), eq 73.
pub fn element_circulation(
    histories: &Histories,
    n: usize,
    j: usize,
    mode: CirculationSpeed,
    flight_speed_ms: f64,
) -> f64 {
    let n_j = histories.element_count();
    let u = histories.element_speed_ms[n * n_j + j];
    let c = histories.element_chord_m[j];
    let cl = histories.lift_coefficient[n * n_j + j];
    match mode {
        CirculationSpeed::Freestream if flight_speed_ms > 0.0 => {
            0.5 * u * u * c * cl / flight_speed_ms
        }
        _ => 0.5 * u * c * cl,
    }
}

/// Trailing circulation of the `K` control points from the `K − 1` strip
/// circulations: `Γ_{k−1} − Γ_k` with zero beyond both ends (Fig 26).
pub fn trailing_circulation(strips: &[f64], out: &mut [f64]) {
    let k = strips.len() + 1;
    debug_assert_eq!(out.len(), k);
    for (i, o) in out.iter_mut().enumerate() {
        let inner = if i > 0 { strips[i - 1] } else { 0.0 };
        let outer = if i < k - 1 { strips[i] } else { 0.0 };
        *o = inner - outer;
    }
}

/// Strip circulation at every time point of the beat, `[n * (K−1) + i]` (m²/s).
#[derive(Debug, Clone, PartialEq)]
pub struct CirculationTable {
    strips: usize,
    values: Vec<f64>,
}

impl CirculationTable {
    /// From the model's histories.
    pub fn new(
        histories: &Histories,
        layout: &ReleaseLayout,
        mode: CirculationSpeed,
        flight_speed_ms: f64,
    ) -> CirculationTable {
        let n_t = histories.len();
        let n_j = histories.element_count();
        let strips = layout.strips();
        let mut values = vec![0.0; n_t * strips];
        let mut elem = vec![0.0; n_j];
        for n in 0..n_t {
            for (j, g) in elem.iter_mut().enumerate() {
                *g = element_circulation(histories, n, j, mode, flight_speed_ms);
            }
            layout.strip_circulation(&elem, &mut values[n * strips..(n + 1) * strips]);
        }
        CirculationTable { strips, values }
    }

    /// Strip circulations at time point `n`.
    pub fn strips_at(&self, n: usize) -> &[f64] {
        &self.values[n * self.strips..(n + 1) * self.strips]
    }

    /// Number of time points.
    pub fn len(&self) -> usize {
        self.values.len() / self.strips.max(1)
    }

    /// True when the table is empty.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Bird, Resolution};

    #[test]
    fn default_layout_ends_at_the_tip_and_strips_cover_the_wing() {
        let f = default_span_fractions(8);
        assert_eq!(f.len(), 8);
        assert!((f[7] - 1.0).abs() < 1e-15);
        assert!((f[0] - 1.0 / 15.0).abs() < 1e-15);
        let g = WingGeometry::new(&Bird::pigeon(), Resolution::default()).unwrap();
        let layout = ReleaseLayout::new(&g, &f);
        assert_eq!(layout.strips(), 7);
        // Each element's weights over the strips, times strip widths, add to its width.
        let n_j = g.elements().len();
        for j in 0..n_j {
            let covered: f64 = (0..7)
                .map(|i| {
                    layout.weights[i * n_j + j]
                        * (layout.strip_bounds_m[i + 1] - layout.strip_bounds_m[i])
                })
                .sum();
            assert!((covered - g.elements().width_m).abs() < 1e-15);
        }
        for i in 0..7 {
            let s: f64 = layout.weights[i * n_j..(i + 1) * n_j].iter().sum();
            assert!((s - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn trailing_strengths_telescope_to_zero() {
        let strips = [0.3, 0.5, 0.45, 0.2];
        let mut t = [0.0; 5];
        trailing_circulation(&strips, &mut t);
        assert_eq!(t[0], -0.3);
        assert_eq!(t[4], 0.2);
        assert!((t[1] + 0.2).abs() < 1e-15);
        assert!(t.iter().sum::<f64>().abs() < 1e-15);
    }
}
