//! The time histories of a run's solutions: written into the session when
//! the run finishes (`histories-ID.json`, one per solution), so readers
//! such as the workbench never evaluate the model; and read back for
//! exports, replayed from the stored kinematics only for a session that
//! lacks them (one written before the histories were stored).

pub use super::error::HistoriesError;
use crate::export::history::{to_json, HistoryColumns, HistoryTable};
use crate::export::ExportError;
use crate::preset::provenance::bird_resolver;
use crate::session::{names, Session};
use crate::study::replay;
use crate::study::results::StudyResults;
use crate::study::run::BirdResolver;

/// Stores the time histories of every solution of `results` in `session`,
/// its birds from `resolve` (the run's).
pub fn write_all(
    session: &Session,
    results: &StudyResults,
    resolve: BirdResolver,
) -> Result<(), HistoriesError> {
    for p in &results.points {
        for s in &p.solutions {
            let h = replay::histories(results, &s.id, resolve).map_err(HistoriesError::Replay)?;
            session.write_result(&names::histories(&s.id), &to_json(&h, HistoryColumns::Beat))?;
        }
    }
    Ok(())
}

/// The histories of solution `id` of `session`: the stored ones, else
/// (a session without them, or an unknown id, whose error the replay
/// reports) replayed from the stored kinematics and the recorded bird.
pub fn stored_or_replayed(
    session: &Session,
    results: &StudyResults,
    id: &str,
) -> Result<HistoryTable, ExportError> {
    if results.solution(id).is_some() {
        match HistoryTable::load(session, id) {
            Err(ExportError::NoStoredHistories { .. }) => {}
            stored => return stored,
        }
    }
    let resolve = bird_resolver(results);
    let h = replay::histories(results, id, &resolve).map_err(ExportError::Solution)?;
    Ok(HistoryTable::of(&h))
}
