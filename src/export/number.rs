//! Numbers in CSV cells, written so that every common reader parses them
//! (docs/formats.md#conventions): pandas, R's `read.csv`, MATLAB's
//! `readtable`, Excel, the C library.
//!
//! A finite number is written in one of three styles (all parse as a
//! double everywhere); a value that is not finite (NaN, ±∞) is an **empty
//! cell**, which every one of those readers takes as missing (`NaN` in
//! pandas and MATLAB, `NA` in R). The spellings `inf`, `-inf` and `NaN`
//! that Rust's formatting would give are never written: R reads `inf` as
//! text and MATLAB and Excel read none of them alike.

/// How a finite number is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Shortest round trip, plain (`12.1`, `0.001`, `1e-7`): the solutions table.
    Plain,
    /// Shortest round trip in scientific notation (`1.21e1`): wakes and fields.
    Exponent,
    /// Ten significant digits in scientific notation (`1.516109385e-3`):
    /// time histories and wingbeat pictures.
    Digits10,
}

/// The CSV cell of `x`: written in `style`, or empty when not finite.
pub fn cell(x: f64, style: Style) -> String {
    if !x.is_finite() {
        return String::new();
    }
    match style {
        Style::Plain => format!("{x}"),
        Style::Exponent => format!("{x:e}"),
        Style::Digits10 => format!("{x:.9e}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_numbers_are_empty_cells() {
        for style in [Style::Plain, Style::Exponent, Style::Digits10] {
            for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(cell(x, style), "");
            }
        }
        assert_eq!(cell(12.1, Style::Plain), "12.1");
        assert_eq!(cell(12.1, Style::Exponent), "1.21e1");
        assert_eq!(cell(1.516109385e-3, Style::Digits10), "1.516109385e-3");
        assert_eq!(cell(-0.0, Style::Exponent), "-0e0");
    }
}
