//! The two `sbatch` scripts of an [`ArrayPlan`]: the job array (one shard
//! per task, a requeued task resuming its session) and the merge job, and
//! writing them with the log directory.

use super::quote::{sbatch_file_name, sbatch_line, sbatch_quote, sh_quote};
use super::{path_str, ArrayPlan};
use crate::job::error::{JobError, Result};
use crate::session::write_atomic;

impl ArrayPlan {
    /// The `#SBATCH` lines, `set -euo pipefail`, the `--setup` lines and
    /// the variables both scripts use. The study in the comment cannot end
    /// the comment: it holds no newline ([`check_line`](super::check_line)).
    fn header(&self, job: &str, log: &str, extra: &[String]) -> String {
        let mut lines = vec![
            "#!/bin/bash".to_string(),
            format!(
                "# Written by `wingbeat slurm` for study {}; submit with `sbatch --parsable`.",
                self.study
            ),
            format!("#SBATCH --job-name=wingbeat-{job}"),
        ];
        lines.extend(extra.iter().cloned());
        lines.push(format!("#SBATCH --cpus-per-task={}", self.cpus_per_task));
        lines.push(format!(
            "#SBATCH --output={}",
            sbatch_quote(&format!("{}/{log}", sbatch_file_name(&self.log_dir())))
        ));
        lines.extend(self.options.iter().map(|o| sbatch_line(o)));
        lines.push("set -euo pipefail".into());
        if !self.setup.is_empty() {
            lines.push("# --setup: the environment wingbeat runs in".into());
            lines.extend(self.setup.iter().cloned());
        }
        lines.push(format!("WINGBEAT={}", sh_quote(&path_str(&self.exe))));
        lines.push(format!("STUDY={}", sh_quote(&self.study)));
        lines.push(format!(
            "THREADS=\"${{SLURM_CPUS_PER_TASK:-{}}}\"",
            self.cpus_per_task
        ));
        lines.join("\n") + "\n"
    }

    /// The job-array script: task `I` runs shard `I/N` into its session, or
    /// resumes that session when it exists (a requeued task).
    pub fn array_script(&self) -> String {
        let sets: String = self
            .sets
            .iter()
            .map(|s| format!(" --set {}", sh_quote(s)))
            .collect();
        // DIR/BASE-shard, the task id, ofN: quoted apart so only the id expands.
        let marker = "\u{0}";
        let name = self.shard_name(marker);
        let (before, after) = name
            .split_once(marker)
            .expect("the shard name holds the index");
        let session = format!(
            "{}\"${{SLURM_ARRAY_TASK_ID}}\"{}",
            sh_quote(&format!("{}/{before}", path_str(&self.dir))),
            sh_quote(after)
        );
        let array = format!("#SBATCH --array=0-{}", self.shards - 1);
        self.header("shards", "shard-%a.out", &[array])
            + &format!(
                "SESSION={session}\n\
                 if [ -f \"$SESSION/manifest.json\" ]; then\n  \
                 exec \"$WINGBEAT\" run \"$STUDY\" --resume --session \"$SESSION\" --threads \"$THREADS\"\n\
                 fi\n\
                 exec \"$WINGBEAT\" run \"$STUDY\"{sets} --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\" \
                 --session \"$SESSION\" --threads \"$THREADS\"\n",
                n = self.shards
            )
    }

    /// The merge script: merges every shard session into the merged session
    /// (or resumes the merged session when it exists).
    pub fn merge_script(&self) -> String {
        let shards: String = (0..self.shards)
            .map(|i| format!(" {}", sh_quote(&path_str(&self.shard_session(i)))))
            .collect();
        let out = sh_quote(&path_str(&self.merged_session()));
        self.header("merge", "merge.out", &[])
            + &format!(
                "OUT={out}\n\
                 if [ -f \"$OUT/manifest.json\" ]; then\n  \
                 exec \"$WINGBEAT\" run \"$STUDY\" --resume --session \"$OUT\" --threads \"$THREADS\"\n\
                 fi\n\
                 exec \"$WINGBEAT\" merge \"$OUT\"{shards} --threads \"$THREADS\"\n"
            )
    }

    /// Writes both scripts (and creates the log directory).
    pub fn write_scripts(&self) -> Result<()> {
        let logs = self.log_dir();
        std::fs::create_dir_all(&logs)
            .map_err(|e| JobError::System(format!("cannot create {}: {e}", logs.display())))?;
        for (path, text) in [
            (self.array_script_path(), self.array_script()),
            (self.merge_script_path(), self.merge_script()),
        ] {
            write_atomic(&path, text.as_bytes())?;
        }
        Ok(())
    }
}
