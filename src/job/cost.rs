//! Before a new session is created: the run's estimated work and memory
//! (the formulas live with the computation, [`crate::wake::cost`]) against
//! the memory the machine has. A run that cannot fit is refused (exit 2),
//! naming its size settings, their values and the limit; a big one is
//! announced before it starts (docs/reliability.md#work-and-memory).
//!
//! Wake studies are costed; an optimisation's work is bounded by its mesh
//! and iteration limits, which the preset checks already.

use super::error::{JobError, Result};
use crate::preset::provenance::Inputs;
use crate::study::AnyStudy;
use crate::wake::{WakeCost, WakeSettings};

/// A run with more pair evaluations than this is announced (about a minute
/// of one core or more).
pub const BIG_WORK: f64 = 1e10;
/// A run needing more memory than this is announced (bytes).
pub const BIG_MEMORY: f64 = (1u64 << 30) as f64;
/// Only this share of the available memory may be planned for.
pub const MEMORY_SHARE: f64 = 0.8;

/// Memory the run may use (bytes) and where that figure came from.
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryLimit {
    /// Bytes available.
    pub bytes: f64,
    /// Where the figure came from.
    pub source: &'static str,
}

impl MemoryLimit {
    /// The machine's available memory: `MemAvailable` of `/proc/meminfo`,
    /// or less when the process's control group (a SLURM job's) allows less;
    /// `None` when neither can be read (then nothing is refused).
    pub fn of_machine() -> Option<MemoryLimit> {
        let meminfo = std::fs::read_to_string("/proc/meminfo").ok();
        let available = meminfo.as_deref().and_then(mem_available);
        let cgroup = cgroup_room();
        match (available, cgroup) {
            (Some(a), Some(c)) if c < a => Some(MemoryLimit {
                bytes: c,
                source: "the control group's memory.max",
            }),
            (Some(a), _) => Some(MemoryLimit {
                bytes: a,
                source: "MemAvailable in /proc/meminfo",
            }),
            (None, Some(c)) => Some(MemoryLimit {
                bytes: c,
                source: "the control group's memory.max",
            }),
            (None, None) => None,
        }
    }
}

/// `MemAvailable` (bytes) of a `/proc/meminfo` text.
pub fn mem_available(meminfo: &str) -> Option<f64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Room left under this process's cgroup v2 memory limit (bytes), if any.
fn cgroup_room() -> Option<f64> {
    let cgroup = std::fs::read_to_string("/proc/self/cgroup").ok()?;
    let path = cgroup.lines().find_map(|l| l.strip_prefix("0::"))?;
    let dir = std::path::Path::new("/sys/fs/cgroup").join(path.trim_start_matches('/'));
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).ok();
    let max: f64 = read("memory.max")?.trim().parse().ok()?;
    let current: f64 = read("memory.current")
        .and_then(|c| c.trim().parse().ok())
        .unwrap_or(0.0);
    Some((max - current).max(0.0))
}

/// Checks the estimate of `study` against `limit`: refused when it cannot
/// fit, else a note to show for a big run (none for a small one).
pub fn check(
    study: &AnyStudy,
    inputs: &Inputs,
    limit: Option<&MemoryLimit>,
) -> Result<Option<String>> {
    let AnyStudy::Wake(spec) = study else {
        return Ok(None);
    };
    let bird = inputs
        .bird(&spec.bird)
        .map_err(|e| JobError::Study(e.into()))?;
    let flapping_cases = inputs.wake_source().map_or(1, |s| s.points().len().max(1));
    let cost = spec.cost(&bird, flapping_cases).map_err(JobError::Wake)?;
    if let Some(limit) = limit {
        if cost.memory_bytes > MEMORY_SHARE * limit.bytes {
            return Err(JobError::TooBig {
                estimate: describe(&cost),
                settings: size_settings(&spec.settings, spec.plane_nodes),
                limit: format!(
                    "{} of {} available ({})",
                    gib(MEMORY_SHARE * limit.bytes),
                    gib(limit.bytes),
                    limit.source
                ),
            });
        }
    }
    let big = cost.pair_evaluations > BIG_WORK || cost.memory_bytes > BIG_MEMORY;
    Ok(big.then(|| {
        let of = limit.map_or(" (available memory unknown)".to_string(), |l| {
            format!(" of {} available", gib(l.bytes))
        });
        format!("a big run: {}{of}", describe(&cost))
    }))
}

/// The estimate in words.
fn describe(cost: &WakeCost) -> String {
    format!(
        "about {:.1e} vortex-pair evaluations over {:.0} time steps and {:.2e} wake points, {} of memory",
        cost.pair_evaluations,
        cost.steps,
        cost.markers,
        gib(cost.memory_bytes)
    )
}

/// The settings that size a wake, with their values.
fn size_settings(s: &WakeSettings, plane_nodes: usize) -> String {
    format!(
        "wake.control_points = {}, wake.releases_per_beat = {}, wake.steps_per_beat = {}, \
         wake.beats = {}, wake.elements = {}, plane_nodes = {plane_nodes}",
        s.control_points, s.releases_per_beat, s.steps_per_beat, s.beats, s.elements
    )
}

fn gib(bytes: f64) -> String {
    format!("{:.1} GiB", bytes / (1u64 << 30) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_wake_preset_is_refused_or_even_big() {
        let limit = MemoryLimit::of_machine();
        for (name, ..) in crate::preset::wake::list() {
            let (study, overrides) = crate::preset::any::build(&name, None, &[]).unwrap();
            let inputs = Inputs::resolve(&name, &overrides, &study).unwrap();
            assert_eq!(
                check(&study, &inputs, limit.as_ref()).unwrap(),
                None,
                "{name}"
            );
        }
    }

    #[test]
    fn mem_available_is_read_in_kib() {
        let text = "MemTotal:       24000000 kB\nMemFree:  100 kB\nMemAvailable:   2048 kB\n";
        assert_eq!(mem_available(text), Some(2048.0 * 1024.0));
        assert_eq!(mem_available("MemTotal: 1 kB\n"), None);
    }
}
