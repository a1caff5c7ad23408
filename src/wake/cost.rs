//! What a wake simulation will cost, from its settings alone, before it
//! runs: its work (Biot–Savart pair evaluations) and its peak memory. The
//! run layer says the estimate of a big run and refuses one that cannot fit
//! in the machine's memory (docs/reliability.md).
//!
//! A march of `N` steps releasing a row of `K` points of the modelled wing
//! every `e` steps holds `M(n) = K (⌊n/e⌋ + 1)` points after step `n`; each
//! induces on itself from both wings (`2 M` sources, twice as many with the
//! spanwise elements of a lattice), so the work is
//!
//! `W = Σₙ 2 M(n)² ≈ 2 K² e Σ_{r=1}^{R} r² = 2 K² e R(R+1)(2R+1)/6`, `R = ⌈N/e⌉`
//!
//! plus the field planes: every node sums over the `2 M(N)` sources. Memory
//! is the points (live, and a copy per snapshot), the model's histories
//! (`N_t × N_j` per quantity) and the field grids. Release gaps
//! (`release_only_extended`) only make a wake smaller: the estimate is an
//! upper bound.

use serde::Serialize;

use super::WakeSettings;

/// Bytes per point of the modelled wing, for each copy of the wake (the
/// live march, each snapshot): the marker and its step buffers, the
/// finished wake's markers of both wings, their JSON in `wake-N.json`.
/// Measured (peak RSS): 2.1 kB per point with the two default snapshots
/// (`wake-convergence`'s wingbeat, 3 208 against 488 points), so 0.7 kB a
/// copy; this allows half as much again.
pub const BYTES_PER_MARKER: f64 = 1024.0;
/// Bytes per time point and blade element of the model's histories.
/// Measured: 61 B (`steps_per_beat` 20 000 against 400, 32 elements).
pub const BYTES_PER_MODEL_POINT: f64 = 128.0;
/// Bytes per field-plane node (velocity, vorticity, their JSON).
/// Measured: 183 B (401 × 401 nodes, two planes, against 21 × 21).
pub const BYTES_PER_FIELD_NODE: f64 = 384.0;

/// The size of one march: what [`super::march_size`] reads off the clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MarchSize {
    /// Time steps.
    pub steps: usize,
    /// Steps between releases.
    pub release_every: usize,
    /// Time points of the model's histories `N_t`.
    pub model_points: usize,
}

/// The field planes reconstructed after a march.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldSize {
    /// Planes (streamwise positions × snapshot phases).
    pub planes: usize,
    /// Grid nodes per side.
    pub nodes_per_side: usize,
}

/// The estimated work and peak memory of a wake run (one case or a sum).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct WakeCost {
    /// Time steps, summed over cases.
    pub steps: f64,
    /// Points of the modelled wing at the end, summed over cases.
    pub markers: f64,
    /// Biot–Savart pair evaluations of the marches and the field planes.
    pub pair_evaluations: f64,
    /// Peak memory (bytes); the cases of a study are all kept, so they add.
    pub memory_bytes: f64,
}

impl WakeCost {
    /// One march of `size` with `settings`, and its `fields`.
    pub fn of_case(settings: &WakeSettings, size: MarchSize, fields: FieldSize) -> WakeCost {
        let k = settings.control_points as f64;
        let e = size.release_every.max(1) as f64;
        let rows = (size.steps as f64 / e).ceil() + 1.0;
        let lattice = match settings.shed_vorticity {
            super::ShedVorticity::Trailing => 1.0,
            super::ShedVorticity::Lattice => 2.0,
        };
        let markers = k * rows;
        let sum_r2 = rows * (rows + 1.0) * (2.0 * rows + 1.0) / 6.0;
        let march = 2.0 * lattice * k * k * e * sum_r2;
        let nodes = (fields.planes * fields.nodes_per_side * fields.nodes_per_side) as f64;
        let field = nodes * 2.0 * lattice * markers;
        let snapshots = settings.snapshot_phases.len() as f64;
        let memory = markers * BYTES_PER_MARKER * (1.0 + snapshots)
            + (size.model_points * settings.elements) as f64 * BYTES_PER_MODEL_POINT
            + nodes * BYTES_PER_FIELD_NODE;
        WakeCost {
            steps: size.steps as f64,
            markers,
            pair_evaluations: march + field,
            memory_bytes: memory,
        }
    }

    /// The cost of this run and `other` (run one after the other, both kept).
    pub fn plus(self, other: WakeCost) -> WakeCost {
        WakeCost {
            steps: self.steps + other.steps,
            markers: self.markers + other.markers,
            pair_evaluations: self.pair_evaluations + other.pair_evaluations,
            memory_bytes: self.memory_bytes + other.memory_bytes,
        }
    }

    /// `n` cases of this cost.
    pub fn times(self, n: usize) -> WakeCost {
        let n = n as f64;
        WakeCost {
            steps: self.steps * n,
            markers: self.markers * n,
            pair_evaluations: self.pair_evaluations * n,
            memory_bytes: self.memory_bytes * n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn size(steps: usize, release_every: usize) -> MarchSize {
        MarchSize {
            steps,
            release_every,
            model_points: 4,
        }
    }

    const NO_FIELDS: FieldSize = FieldSize {
        planes: 0,
        nodes_per_side: 0,
    };

    #[test]
    fn the_work_is_the_sum_over_steps_of_two_m_squared() {
        // Counted step by step: M(n) = K (⌊n/e⌋ + 1) for n = 0..N, plus the
        // row the last step would release (the estimate's `R = ⌈N/e⌉ + 1`).
        let settings = WakeSettings::default();
        let (steps, e) = (1200, 20);
        let k = settings.control_points as f64;
        let rows = steps / e + 1;
        let counted: f64 = (1..=rows)
            .map(|r| 2.0 * (k * r as f64).powi(2) * e as f64)
            .sum();
        let cost = WakeCost::of_case(&settings, size(steps, e), NO_FIELDS);
        assert_eq!(cost.markers, k * rows as f64);
        assert!((cost.pair_evaluations / counted - 1.0).abs() < 1e-12);
    }

    #[test]
    fn halving_the_release_stride_quadruples_the_work() {
        let settings = WakeSettings::default();
        let a = WakeCost::of_case(&settings, size(1200, 20), NO_FIELDS);
        let b = WakeCost::of_case(&settings, size(1200, 10), NO_FIELDS);
        // Twice the rows, each step's sum 4× larger, over the same steps.
        let ratio = b.pair_evaluations / a.pair_evaluations;
        assert!((ratio - 4.0).abs() < 0.2, "{ratio}");
    }
}
