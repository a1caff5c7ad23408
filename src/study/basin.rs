//! Early stopping of mesh starts that enter the basin of a minimum already
//! found (`search.early_stop`, docs/performance.md).
//!
//! The mesh stays the set of starts (thesis §4.3.4): every start is run,
//! but a chunk's starts run one after another, and a start stops as soon as
//! an iterate x_k
//!
//! * lies within [`BASIN_RADIUS`] of a minimum x* that an earlier start of
//!   the same chunk converged to, in every scaled variable
//!   (`max_i |x_k,i − x*_i| ≤ r`), and
//! * has the same active set: the same variables on the same bounds.
//!
//! Such a start is recorded as having reached x* (`joined` names the start
//! that found it): it adds no candidate for refinement and counts towards
//! x*'s starts, as it would have once converged. Within a chunk the order is
//! the mesh's, so the outcome is the same for any number of threads, any
//! sharding and any resume (chunks are independent units).

use super::multistart::{max_distance, RunOutcome};

/// Radius of a found minimum's basin, in scaled units: well inside the
/// family radius (`families::FAMILY_TOLERANCE` = 0.02), so a start judged
/// to join x* is in x*'s family. It was 0.01 (half the family radius)
/// until a start was seen to pass that close to one minimum and run on
/// to another: climb's "climb to 90°" point at −60° lost its fourth
/// family (E = 0.86, γ = −2.3°, 0.066 from the third in E) at 2 mesh
/// points per variable (tests/search_methods.rs). At 0.003 the
/// reduced-settings climb keeps every family, and min-power-cruise,
/// cruise-speed-sweep and climb at defaults give the same results, for
/// 5 % (min-power-cruise) and 4 % (the sweep) more search evaluations
/// than at 0.01 (docs/performance-evidence.md, "Reduced settings").
pub const BASIN_RADIUS: f64 = 0.003;

/// Distance from a bound (scaled units) within which a variable counts as on it.
const ON_BOUND: f64 = 1e-9;

/// Which bound each variable of a scaled point (box [0, 1]) is on:
/// −1 lower, 1 upper, 0 neither.
fn active_set(x: &[f64]) -> Vec<i8> {
    x.iter()
        .map(|&v| {
            if v <= ON_BOUND {
                -1
            } else if v >= 1.0 - ON_BOUND {
                1
            } else {
                0
            }
        })
        .collect()
}

/// The distinct minima a chunk's starts have converged to so far.
#[derive(Default)]
pub struct FoundMinima {
    minima: Vec<(RunOutcome, Vec<i8>)>,
}

impl FoundMinima {
    /// The found minimum whose basin `x` is in (the first, in the order found).
    pub fn basin_of(&self, x: &[f64]) -> Option<&RunOutcome> {
        let active = active_set(x);
        self.minima
            .iter()
            .find(|(m, a)| *a == active && max_distance(&m.x, x) <= BASIN_RADIUS)
            .map(|(m, _)| m)
    }

    /// Remember `outcome` if it converged to a minimum not yet known
    /// (farther than `dedupe` from every known one).
    pub fn learn(&mut self, outcome: &RunOutcome, dedupe: f64) {
        let new = outcome.converged
            && outcome.joined.is_none()
            && self
                .minima
                .iter()
                .all(|(m, _)| max_distance(&m.x, &outcome.x) > dedupe);
        if new {
            self.minima.push((outcome.clone(), active_set(&outcome.x)));
        }
    }
}
