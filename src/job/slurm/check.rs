//! The checks of every value `wingbeat slurm` writes into a script: one
//! line each ([`check_line`]), and the `#SBATCH` values SLURM would refuse
//! (or misread) — the time limit, the partition, the memory and every
//! `--sbatch-arg`.

use super::{SlurmError, SlurmRequest};

/// Refuses a value for a script that holds a control character (a
/// newline, a tab, an escape): it could end the line it is written on.
pub fn check_line(what: &str, value: &str) -> std::result::Result<(), SlurmError> {
    if value.chars().any(char::is_control) {
        return Err(SlurmError::ControlCharacter {
            what: what.to_string(),
            value: value.escape_debug().to_string(),
        });
    }
    Ok(())
}

/// Checks `--mem`: a whole number with an optional unit K, M, G or T.
pub(super) fn check_mem(text: &str) -> std::result::Result<(), SlurmError> {
    let digits = text.trim_end_matches(['K', 'M', 'G', 'T', 'k', 'm', 'g', 't']);
    let unit_len = text.len() - digits.len();
    let ok = !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) && unit_len <= 1;
    if ok {
        Ok(())
    } else {
        Err(SlurmError::Mem(text.to_string()))
    }
}

/// Checks an `--sbatch-arg`: one option (`--gres=gpu:1`, `-C x`), on one line.
pub(super) fn check_sbatch_arg(arg: &str) -> std::result::Result<(), SlurmError> {
    check_line("--sbatch-arg", arg)?;
    if !arg.starts_with('-') {
        return Err(SlurmError::SbatchArg(arg.to_string()));
    }
    Ok(())
}

/// Checks a SLURM time limit: `HH:MM:SS` or `D-HH:MM:SS`, minutes and seconds 00–59.
pub fn check_time(text: &str) -> std::result::Result<(), SlurmError> {
    let bad = || SlurmError::Time(text.to_string());
    let (days, hms) = match text.split_once('-') {
        Some((d, rest)) => (Some(d), rest),
        None => (None, text),
    };
    let number = |s: &str, max: u32, width: std::ops::RangeInclusive<usize>| {
        width.contains(&s.len())
            && s.bytes().all(|b| b.is_ascii_digit())
            && s.parse::<u32>().is_ok_and(|v| v <= max)
    };
    if days.is_some_and(|d| !number(d, 365, 1..=3)) {
        return Err(bad());
    }
    let parts: Vec<&str> = hms.split(':').collect();
    match parts.as_slice() {
        [h, m, s] if number(h, 999, 1..=3) && number(m, 59, 2..=2) && number(s, 59, 2..=2) => {
            Ok(())
        }
        _ => Err(bad()),
    }
}

pub(super) fn check_partition(p: &str) -> std::result::Result<(), SlurmError> {
    let ok = !p.is_empty()
        && p.bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'.' | b','));
    if ok {
        Ok(())
    } else {
        Err(SlurmError::Partition(p.to_string()))
    }
}

impl SlurmRequest {
    /// Every value given for the scripts is one line.
    pub(super) fn check_lines(&self) -> std::result::Result<(), SlurmError> {
        let named = [
            ("--study", Some(&self.study)),
            ("--bird", self.bird.as_ref()),
            ("--partition", self.partition.as_ref()),
            ("--time", self.time.as_ref()),
            ("--account", self.account.as_ref()),
            ("--qos", self.qos.as_ref()),
            ("--mem", self.mem.as_ref()),
            ("--constraint", self.constraint.as_ref()),
        ];
        for (what, value) in named {
            if let Some(v) = value {
                check_line(what, v)?;
            }
        }
        for line in &self.setup {
            check_line("--setup", line)?;
        }
        for set in &self.sets {
            check_line("--set", set)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_limits() {
        for ok in ["02:00:00", "0:05:00", "1-12:00:00", "100:00:00"] {
            assert!(check_time(ok).is_ok(), "{ok}");
        }
        for bad in [
            "2:00",
            "01:60:00",
            "01:00:5",
            "x",
            "1-2-03:00:00",
            "",
            "01:00:00:00",
        ] {
            let e = check_time(bad).unwrap_err().to_string();
            assert!(e.contains("--time") && e.contains("HH:MM:SS"), "{e}");
        }
    }
}
