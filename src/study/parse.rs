//! The one parser of `--set` values — numbers, integers, lists, sweeps
//! `START:STOP:STEP` and bounds `LOWER:UPPER` — and the range checks of a
//! finished spec, for optimisation studies, scans and wake studies alike.
//!
//! One message format: a refused value names the key, the value as given
//! and the allowed range, `--set KEY=VALUE is out of range (allowed: LO ≤
//! KEY ≤ HI)`; an item of a list adds which item, `--set KEY=A,B: B is out
//! of range (allowed: LO ≤ each of KEY ≤ HI)` ([`SetError`]).

use std::fmt;

use super::error::{FieldError, SetError};

/// Most values a `START:STOP:STEP` sweep may have.
pub const MAX_SWEEP_VALUES: usize = 10_000;

/// `lo ≤ key ≤ hi`.
pub fn closed_range(key: &str, lo: impl fmt::Display, hi: impl fmt::Display) -> String {
    format!("{lo} ≤ {key} ≤ {hi}")
}

/// `lo–hi` for help texts, negative numbers with a minus sign (`−90–90`).
pub fn span(lo: f64, hi: f64) -> String {
    let signed = |x: f64| x.to_string().replace('-', "−");
    format!("{}–{}", signed(lo), signed(hi))
}

fn not_a_number(key: &str, value: &str, item: &str, expected: String) -> SetError {
    SetError::NotANumber {
        key: key.into(),
        value: value.into(),
        item: item.into(),
        expected,
    }
}

fn out_of_range(key: &str, value: &str, item: impl fmt::Display, allowed: String) -> SetError {
    SetError::OutOfRange {
        key: key.into(),
        value: value.into(),
        item: item.to_string(),
        allowed,
    }
}

/// A name of a closed set (a cost, a model variant, a variable, a search
/// method) as the value of `key`.
pub fn by_name<T: std::str::FromStr<Err = crate::model::named::UnknownName>>(
    key: &str,
    name: &str,
) -> Result<T, SetError> {
    name.parse().map_err(|source| SetError::Name {
        key: key.into(),
        source,
    })
}

/// A value of the wrong form, in words.
pub fn invalid(key: &str, value: &str, problem: impl Into<String>) -> SetError {
    SetError::Invalid {
        key: key.into(),
        value: value.into(),
        problem: problem.into(),
    }
}

/// `item` (the value, or one item of it) as a finite number.
fn finite(key: &str, value: &str, item: &str) -> Result<f64, SetError> {
    let item = item.trim();
    item.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| not_a_number(key, value, item, "a finite number".into()))
}

/// A finite number.
pub fn number(key: &str, value: &str) -> Result<f64, SetError> {
    finite(key, value, value)
}

/// A finite number for which `inside` holds, `allowed` saying where that is.
fn number_where(
    key: &str,
    value: &str,
    inside: impl Fn(f64) -> bool,
    allowed: impl FnOnce() -> String,
) -> Result<f64, SetError> {
    let x = number(key, value)?;
    if inside(x) {
        Ok(x)
    } else {
        Err(out_of_range(key, value, value.trim(), allowed()))
    }
}

/// A finite number with `lo ≤ x ≤ hi`.
pub fn number_in(key: &str, value: &str, lo: f64, hi: f64) -> Result<f64, SetError> {
    number_where(
        key,
        value,
        |x| (lo..=hi).contains(&x),
        || closed_range(key, lo, hi),
    )
}

/// A finite number with `0 < x ≤ hi`.
pub fn positive_up_to(key: &str, value: &str, hi: f64) -> Result<f64, SetError> {
    number_where(
        key,
        value,
        |x| x > 0.0 && x <= hi,
        || format!("0 < {key} ≤ {hi}"),
    )
}

/// `item` as an integer with `lo ≤ n ≤ hi`, `allowed` saying so.
fn integer_item(
    key: &str,
    value: &str,
    item: &str,
    (lo, hi): (usize, usize),
    allowed: String,
) -> Result<usize, SetError> {
    let item = item.trim();
    let n = item
        .parse::<usize>()
        .map_err(|_| not_a_number(key, value, item, format!("an integer (allowed: {allowed})")))?;
    if (lo..=hi).contains(&n) {
        Ok(n)
    } else {
        Err(out_of_range(key, value, n, allowed))
    }
}

/// An integer with `lo ≤ n ≤ hi`.
pub fn integer_in(key: &str, value: &str, lo: usize, hi: usize) -> Result<usize, SetError> {
    let allowed = format!("an integer with {}", closed_range(key, lo, hi));
    integer_item(key, value, value, (lo, hi), allowed)
}

/// The items of `A,B,C` (or `[A, B, C]`); none is refused, the message
/// giving `example`.
fn list_items<'v>(key: &str, value: &'v str, example: &str) -> Result<Vec<&'v str>, SetError> {
    let v = value.trim();
    let v = v.strip_prefix('[').unwrap_or(v);
    let v = v.strip_suffix(']').unwrap_or(v);
    let items: Vec<&str> = v
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    if items.is_empty() {
        return Err(invalid(
            key,
            value,
            format!("give a comma-separated list{example}"),
        ));
    }
    Ok(items)
}

/// `x`, one number of the list `value`, checked against `lo ≤ x ≤ hi`.
fn each_in(key: &str, value: &str, x: f64, lo: f64, hi: f64) -> Result<f64, SetError> {
    if (lo..=hi).contains(&x) {
        Ok(x)
    } else {
        let allowed = format!("{lo} ≤ each of {key} ≤ {hi}");
        Err(out_of_range(key, value, x, allowed))
    }
}

/// `A,B,C` (or `[A, B, C]`) numbers, each with `lo ≤ x ≤ hi`.
pub fn number_list(key: &str, value: &str, lo: f64, hi: f64) -> Result<Vec<f64>, SetError> {
    list_items(key, value, ", e.g. 1,2,3")?
        .iter()
        .map(|item| each_in(key, value, finite(key, value, item)?, lo, hi))
        .collect()
}

/// `A,B,C` integers, each with `lo ≤ n ≤ hi`.
pub fn integer_list(key: &str, value: &str, lo: usize, hi: usize) -> Result<Vec<usize>, SetError> {
    let allowed = format!("integers with {lo} ≤ each of {key} ≤ {hi}");
    list_items(key, value, " of integers, e.g. 2,4,8")?
        .iter()
        .map(|item| integer_item(key, value, item, (lo, hi), allowed.clone()))
        .collect()
}

/// `START:STOP:STEP` (inclusive of STOP within rounding, at most
/// [`MAX_SWEEP_VALUES`] values) or `V1,V2,…`.
pub fn sweep(key: &str, value: &str) -> Result<Vec<f64>, SetError> {
    let values: Vec<f64> = if value.contains(':') {
        let parts: Vec<&str> = value.split(':').collect();
        let [start, stop, step] = parts[..] else {
            return Err(invalid(
                key,
                value,
                "a range is START:STOP:STEP, e.g. 0:24:4",
            ));
        };
        let (start, stop, step) = (
            finite(key, value, start)?,
            finite(key, value, stop)?,
            finite(key, value, step)?,
        );
        if step <= 0.0 || stop < start {
            return Err(invalid(key, value, "need STEP > 0 and STOP ≥ START"));
        }
        let count = ((stop - start) / step + 1e-9).floor() as usize + 1;
        if count > MAX_SWEEP_VALUES {
            return Err(invalid(
                key,
                value,
                format!("more than {MAX_SWEEP_VALUES} values"),
            ));
        }
        (0..count).map(|i| start + i as f64 * step).collect()
    } else {
        value
            .split(',')
            .map(|item| finite(key, value, item))
            .collect::<Result<_, _>>()?
    };
    if values.is_empty() {
        return Err(invalid(key, value, "no values"));
    }
    Ok(values)
}

/// A [`sweep`], each value with `lo ≤ x ≤ hi`.
pub fn sweep_in(key: &str, value: &str, lo: f64, hi: f64) -> Result<Vec<f64>, SetError> {
    sweep(key, value)?
        .into_iter()
        .map(|x| each_in(key, value, x, lo, hi))
        .collect()
}

/// `LOWER:UPPER`, two finite numbers (their order is checked with the limits
/// of the variable, by the caller).
pub fn bounds(key: &str, value: &str) -> Result<(f64, f64), SetError> {
    match value.split(':').collect::<Vec<_>>()[..] {
        [lower, upper] => Ok((finite(key, value, lower)?, finite(key, value, upper)?)),
        _ => Err(invalid(key, value, "bounds are LOWER:UPPER, e.g. 0:85")),
    }
}

/// Check `lo ≤ x ≤ hi` (and finite) for a field of a finished spec.
pub fn check(field: &str, x: f64, lo: f64, hi: f64) -> Result<(), FieldError> {
    if x.is_finite() && (lo..=hi).contains(&x) {
        Ok(())
    } else {
        Err(FieldError::OutOfRange {
            field: field.into(),
            value: x.to_string(),
            allowed: closed_range(field, lo, hi),
        })
    }
}

/// Check `0 < x ≤ hi` for a field of a finished spec.
pub fn check_positive(field: &str, x: f64, hi: f64) -> Result<(), FieldError> {
    if x > 0.0 && x <= hi {
        Ok(())
    } else {
        Err(FieldError::OutOfRange {
            field: field.into(),
            value: x.to_string(),
            allowed: format!("0 < {field} ≤ {hi}"),
        })
    }
}

/// Check a list of a finished spec: not empty, each value within range.
pub fn check_list(field: &str, xs: &[f64], lo: f64, hi: f64) -> Result<(), FieldError> {
    if xs.is_empty() {
        return Err(FieldError::Missing {
            field: field.into(),
            problem: "the list is empty".into(),
        });
    }
    xs.iter().try_for_each(|&x| check(field, x, lo, hi))
}

/// Check a list is strictly increasing (no repeats).
pub fn check_increasing<T: PartialOrd + fmt::Debug>(
    field: &str,
    xs: &[T],
) -> Result<(), FieldError> {
    if xs.windows(2).all(|w| w[0] < w[1]) {
        Ok(())
    } else {
        Err(FieldError::Invalid {
            field: field.into(),
            value: format!("{xs:?}"),
            problem: "give the values in increasing order, without repeats".into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The message of a refused value.
    fn message<T: fmt::Debug>(r: Result<T, impl fmt::Display>) -> String {
        match r {
            Ok(v) => panic!("accepted: {v:?}"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn one_message_format_names_the_key_the_value_and_the_range() {
        let k = "k";
        for (got, want) in [
            (
                message(number_in(k, "4", 0.0, 3.0)),
                "--set k=4 is out of range (allowed: 0 ≤ k ≤ 3)",
            ),
            (
                message(number(k, "x")),
                "--set k=x: `x` is not a finite number",
            ),
            (
                message(integer_in(k, "0", 1, 10)),
                "--set k=0 is out of range (allowed: an integer with 1 ≤ k ≤ 10)",
            ),
            (
                message(integer_in(k, "2.5", 1, 10)),
                "--set k=2.5: `2.5` is not an integer (allowed: an integer with 1 ≤ k ≤ 10)",
            ),
            (
                message(number_list(k, "1,4", 0.0, 3.0)),
                "--set k=1,4: 4 is out of range (allowed: 0 ≤ each of k ≤ 3)",
            ),
            (
                message(integer_list(k, "2,x", 1, 10)),
                "--set k=2,x: `x` is not an integer (allowed: integers with 1 ≤ each of k ≤ 10)",
            ),
            (
                message(sweep_in(k, "0:200:100", 0.0, 100.0)),
                "--set k=0:200:100: 200 is out of range (allowed: 0 ≤ each of k ≤ 100)",
            ),
        ] {
            assert_eq!(got, want);
        }
    }

    #[test]
    fn valid_values_parse() {
        assert_eq!(number_in("k", " 2.5", 0.0, 3.0), Ok(2.5));
        assert!(number("k", "inf").is_err());
        assert_eq!(integer_in("k", "3", 1, 10), Ok(3));
        assert_eq!(number_list("k", "[1, 2.5]", 0.0, 3.0).unwrap(), [1.0, 2.5]);
        assert_eq!(integer_list("k", "2,4,8", 1, 10).unwrap(), [2, 4, 8]);
        assert!(integer_list("k", "", 1, 10).is_err());
    }

    #[test]
    fn sweeps_and_bounds() {
        assert_eq!(sweep("speeds", "0:24:8").unwrap(), [0.0, 8.0, 16.0, 24.0]);
        assert_eq!(sweep("speeds", "5, 12").unwrap(), [5.0, 12.0]);
        assert!(message(sweep("speeds", "1:0:1")).contains("need STEP > 0"));
        assert!(message(sweep("speeds", "0:1e9:1")).contains("more than 10000 values"));
        assert_eq!(bounds("b", "0:85"), Ok((0.0, 85.0)));
        assert_eq!(span(-90.0, 0.5), "−90–0.5");
        assert!(message(bounds("b", "0:85:1")).contains("LOWER:UPPER"));
    }

    #[test]
    fn checks_of_a_finished_spec_name_the_field() {
        assert_eq!(
            message(check("kinematics.extension", 2.0, 0.0, 1.0)),
            "kinematics.extension = 2 is out of range (allowed: 0 ≤ kinematics.extension ≤ 1)"
        );
        assert!(message(check_list("p", &[], 0.0, 1.0)).contains("empty"));
        assert!(check_increasing("p", &[1, 1]).is_err());
    }
}
