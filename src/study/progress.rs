//! What a study run reports while it works (`RunControl::progress` of
//! `study::run`): the search's starts, then the refine stage's points.

use crate::session::StageProgress;

/// A progress report.
#[derive(Debug, Clone, PartialEq)]
pub struct ProgressUpdate {
    /// Mesh starts finished (including ones loaded from checkpoints).
    pub done: usize,
    /// Mesh starts in the whole study.
    pub total: usize,
    /// Lowest cost of a converged start so far (search resolution).
    pub best_cost: Option<f64>,
    /// `search`, `refine` or `done`.
    pub stage: &'static str,
    /// In the `refine` stage, how far it has come (`None` in the others).
    pub refine: Option<RefineProgress>,
}

/// How far the `refine` stage has come: it refines every point's distinct
/// search end points, then runs every point's warm starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RefineProgress {
    /// Points whose refinement has finished.
    pub refined: usize,
    /// Points whose warm starts have finished.
    pub warm_started: usize,
    /// Points in the whole study.
    pub points: usize,
}

impl From<RefineProgress> for StageProgress {
    /// The stage's steps: each point is refined, then warm-started, so
    /// refinement and warm starts count one half each.
    fn from(r: RefineProgress) -> StageProgress {
        StageProgress {
            done: (r.refined + r.warm_started) as u64,
            total: 2 * r.points as u64,
            detail: r.to_string(),
        }
    }
}

impl std::fmt::Display for RefineProgress {
    /// `12/45 points refined, 0/45 warm-started`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}/{} points refined, {}/{} warm-started",
            self.refined, self.points, self.warm_started, self.points
        )
    }
}
