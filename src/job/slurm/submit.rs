//! Submitting the scripts of an [`ArrayPlan`]: `sbatch --parsable`, the
//! merge job after the array (`--dependency=afterok`), and the same as
//! shell commands to run by hand.

use std::process::Command;

use super::quote::sh_quote;
use super::{path_str, ArrayPlan};
use crate::job::error::{JobError, Result};

impl ArrayPlan {
    /// Submits the array, then the merge after it: their job ids.
    pub fn submit(&self) -> Result<(String, String)> {
        let array = sbatch(&[self.array_script_path().display().to_string()])?;
        let merge = sbatch(&[
            format!("--dependency=afterok:{array}"),
            self.merge_script_path().display().to_string(),
        ])?;
        Ok((array, merge))
    }

    /// The shell commands that submit both jobs, the merge after the array.
    pub fn submit_commands(&self) -> Vec<String> {
        vec![
            format!(
                "ARRAY=$(sbatch --parsable {})",
                sh_quote(&path_str(&self.array_script_path()))
            ),
            format!(
                "sbatch --parsable --dependency=afterok:${{ARRAY%%;*}} {}",
                sh_quote(&path_str(&self.merge_script_path()))
            ),
        ]
    }
}

/// Runs `sbatch --parsable ARGS…` and returns the job id it prints
/// (`ID` or `ID;CLUSTER`).
fn sbatch(args: &[String]) -> Result<String> {
    let out = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .map_err(|e| {
            JobError::System(format!(
                "cannot run sbatch ({e}); is SLURM installed and on the PATH?"
            ))
        })?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(JobError::System(format!(
            "sbatch {} failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    parse_job_id(&stdout)
        .ok_or_else(|| JobError::System(format!("sbatch printed no job id: {:?}", stdout.trim())))
}

/// The job id in `sbatch --parsable` output: `ID` or `ID;CLUSTER`.
pub fn parse_job_id(stdout: &str) -> Option<String> {
    let id = stdout.trim().split(';').next()?.trim();
    (!id.is_empty() && id.bytes().all(|b| b.is_ascii_digit())).then(|| id.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn job_ids_from_parsable_output() {
        assert_eq!(parse_job_id("1234\n").as_deref(), Some("1234"));
        assert_eq!(parse_job_id("1234;cluster\n").as_deref(), Some("1234"));
        assert_eq!(parse_job_id("Submitted batch job 1"), None);
    }
}
