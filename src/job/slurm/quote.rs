//! Quoting for the two readers of a script: bash ([`sh_quote`]) and
//! sbatch's own reading of `#SBATCH` lines ([`sbatch_quote`], the option
//! lines, and `%` doubled in the log file names).

use std::path::Path;

use super::path_str;

/// Single-quote `text` for a POSIX shell.
pub fn sh_quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

/// Quote one argument of an `#SBATCH` line as sbatch reads it (not a
/// shell): in double quotes, with `\\` and `"` escaped by a backslash, so
/// spaces, `#` and quotes stay in the argument.
pub fn sbatch_quote(text: &str) -> String {
    format!("\"{}\"", text.replace('\\', "\\\\").replace('"', "\\\""))
}

/// An `#SBATCH` option line: the option's name bare when it is plain
/// (`--gres`, `-C`), then its value quoted — after `=` (`--gres=gpu:1`) or
/// as a separate argument (`-C x`); anything else is quoted whole.
pub(super) fn sbatch_line(option: &str) -> String {
    let plain = |name: &str| {
        name.starts_with('-')
            && name
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
    };
    if let Some((name, value)) = option.split_once('=').filter(|(n, _)| plain(n)) {
        return format!("#SBATCH {name}={}", sbatch_quote(value));
    }
    if let Some((name, value)) = option.split_once(' ').filter(|(n, _)| plain(n)) {
        return format!("#SBATCH {name} {}", sbatch_quote(value.trim_start()));
    }
    if plain(option) {
        return format!("#SBATCH {option}");
    }
    format!("#SBATCH {}", sbatch_quote(option))
}

/// A directory for sbatch's `--output`, whose `%` starts a pattern (`%a`
/// is the task): a literal `%` is written `%%`.
pub(super) fn sbatch_file_name(path: &Path) -> String {
    path_str(path).replace('%', "%%")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sbatch_option_lines_keep_each_value_one_argument() {
        assert_eq!(sbatch_line("--gres=gpu:1"), "#SBATCH --gres=\"gpu:1\"");
        assert_eq!(sbatch_line("-C x y"), "#SBATCH -C \"x y\"");
        assert_eq!(sbatch_line("--exclusive"), "#SBATCH --exclusive");
        assert_eq!(sbatch_line("--a\"b"), "#SBATCH \"--a\\\"b\"");
        assert_eq!(sbatch_quote(r"a\b"), r#""a\\b""#);
    }

    #[test]
    fn quoting_survives_single_quotes() {
        assert_eq!(sh_quote("a b"), "'a b'");
        assert_eq!(sh_quote("it's"), r"'it'\''s'");
    }
}
