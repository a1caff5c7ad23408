//! The checkpointed units of an optimisation study's work and their keys:
//! chunks of [`CHUNK`] mesh starts of a sweep point (`pPPP-cCCCC`), a
//! point's refinement (`pPPP-refine`) and its warm starts (`pPPP-warm`, and
//! `pPPP-warm-search` at the search resolution); the
//! search units of a study, and which of them a run covers ([`Scope`]).
//! Pure: needs no bird and runs nothing; shards and merges agree on it.

use std::collections::BTreeSet;

use super::spec::StudySpec;

/// Mesh starts per checkpointed unit.
pub const CHUNK: usize = 64;

/// One search work unit: chunk `chunk` (of [`CHUNK`] mesh starts) of sweep point `point`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SearchUnit {
    /// Index of the sweep point.
    pub point: usize,
    /// Index of the chunk within the point's mesh.
    pub chunk: usize,
}

impl SearchUnit {
    /// The unit's checkpoint key, `pPPP-cCCCC`.
    pub fn key(&self) -> String {
        chunk_key(self.point, self.chunk)
    }
}

/// Which search units a run covers.
#[derive(Debug, Clone, Copy)]
pub enum Scope<'a> {
    /// Every search unit of the study.
    Whole,
    /// Only the units with these checkpoint keys: the others are left out,
    /// as if their mesh starts did not exist (a shard, or a partial merge).
    Only(&'a BTreeSet<String>),
}

impl Scope<'_> {
    /// Whether `unit` is in the scope.
    pub(super) fn covers(&self, unit: &SearchUnit) -> bool {
        match self {
            Scope::Whole => true,
            Scope::Only(keys) => keys.contains(&unit.key()),
        }
    }
}

/// Number of mesh starts for `free` variables at `k` points per variable (`k^free`).
fn mesh_len(free: usize, k: usize) -> usize {
    if k == 0 {
        return 0;
    }
    (0..free).fold(1usize, |acc, _| acc.saturating_mul(k))
}

/// The search units of points with these `(index, mesh length)`, point by point.
pub(super) fn units_of(points: impl Iterator<Item = (usize, usize)>) -> Vec<SearchUnit> {
    points
        .flat_map(|(point, len)| {
            (0..len.div_ceil(CHUNK)).map(move |chunk| SearchUnit { point, chunk })
        })
        .collect()
}

/// Every search unit of `spec`, in study order (point by point, chunk by
/// chunk). Pure: needs no bird and runs nothing.
pub fn search_units(spec: &StudySpec) -> Vec<SearchUnit> {
    let k = spec.points_per_variable;
    units_of(
        spec.points()
            .iter()
            .map(|p| (p.index, mesh_len(p.variables.free_variables().len(), k))),
    )
}

/// Start indices of warm starts (seeded from a neighbouring point) begin here,
/// so they never collide with mesh start indices.
pub const WARM_START_BASE: usize = 1_000_000;

/// Checkpoint key of a point's warm-start refinement.
pub fn warm_key(point: usize) -> String {
    format!("p{point:03}-warm")
}

/// Checkpoint key of a point's warm starts at the search resolution
/// (`search.warm_starts=screened`, `super::warm`).
pub fn warm_search_key(point: usize) -> String {
    format!("p{point:03}-warm-search")
}

/// Checkpoint key of a search chunk.
pub fn chunk_key(point: usize, chunk: usize) -> String {
    format!("p{point:03}-c{chunk:04}")
}

/// Checkpoint key of a point's refinement.
pub fn refine_key(point: usize) -> String {
    format!("p{point:03}-refine")
}

/// Mesh starts in chunk `chunk` of a mesh of `mesh_len` starts.
pub(super) fn chunk_len(chunk: usize, mesh_len: usize) -> usize {
    ((chunk + 1) * CHUNK).min(mesh_len) - chunk * CHUNK
}
