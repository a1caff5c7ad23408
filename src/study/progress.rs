//! What a study run reports while it works (`RunControl::progress` of
//! `study::run`): the search's starts, then the refine stage's points.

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

impl RefineProgress {
    /// The stage's finished share, 0–1 (refinement and warm starts count
    /// one half each).
    pub fn fraction(&self) -> f64 {
        if self.points == 0 {
            return 1.0;
        }
        self.steps_done() as f64 / self.steps() as f64
    }

    /// The stage's steps: each point is refined, then warm-started.
    pub fn steps(&self) -> usize {
        2 * self.points
    }

    /// Steps finished.
    pub fn steps_done(&self) -> usize {
        self.refined + self.warm_started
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
