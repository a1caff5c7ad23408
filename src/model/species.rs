//! A bird from what biologists measure: body mass, wing span, wing area (or
//! aspect ratio) and optionally the mass of one wing, turned into the
//! thesis's one-wing parameters by the rules of `docs/species.md` §3, each
//! value with the rule that gave it ([`Derivation`]).
//!
//! Conventions (docs/species.md §2): the span `b` is tip to tip, the area
//! `S` is Pennycuick's (both wings plus the body's root box between them);
//! the thesis's `l*`, `S*`, `m_w`, `R_g*` are of one wing. The rules:
//!
//! ```text
//! S    = b² / AR                                  definition of aspect ratio (§3.1)
//! S_b  = 0.00813 m^0.666                          Pennycuick, Obrecht & Fuller 1988 (§3.2)
//! w_b  = 2 √(S_b / π)                             assumption: circular body section (§3.3)
//! l*   = (b − w_b) / 2                            span minus the root box, halved (§3.4)
//! c_r  = S / (2 k l* + w_b),  S* = k c_r l*       root box chord = wing root chord (§3.5)
//! l*   = 0.528 m^0.396,  S* = 0.0782 m^0.718      van den Berg & Rayner 1995, Table 3 (§3.6)
//! m_w  = 0.0706 m^1.098,  R_g* = 0.339 l*^1.099   van den Berg & Rayner 1995, Table 3 (§3.6)
//! ```
//!
//! `k` is the area fraction of the planform ([`super::planform::area_fraction`]).
//! A bird of mass alone is exactly [`Bird::allometric`]. Everything the rules
//! do not give (hand ratio, circumduction, planform, section coefficients,
//! body drag coefficient, air) is the pigeon's, as in the thesis's scaled
//! birds (§5.3).

use serde::{Deserialize, Serialize};

use super::bird::Bird;
use super::error::{check_range, RangeError};
use super::planform::area_fraction;

/// Body masses (kg) a bird from measurements may have.
pub const MASS_RANGE_KG: (f64, f64) = (0.001, 50.0);
/// Wing spans (m) accepted.
pub const SPAN_RANGE_M: (f64, f64) = (0.01, 10.0);
/// Wing areas (m², Pennycuick's convention) accepted.
pub const AREA_RANGE_M2: (f64, f64) = (1e-5, 10.0);
/// Aspect ratios accepted: below 2 the mean chord exceeds half the span
/// (docs/species.md §4); 50 is far beyond any bird (albatross ≈ 15).
pub const ASPECT_RATIO_RANGE: (f64, f64) = (2.0, 50.0);
/// Aspect ratios of the birds in the library (docs/species.md §4): a warning outside.
pub const USUAL_ASPECT_RATIO: (f64, f64) = (4.0, 15.0);
/// Wing loadings `m g / S` (N/m²) of the library, widened by about 2 (a warning outside).
pub const USUAL_WING_LOADING_N_M2: (f64, f64) = (5.0, 300.0);
/// Masses (kg) of the data behind the allometric fits (a warning outside).
pub const USUAL_ALLOMETRIC_MASS_KG: (f64, f64) = (0.01, 10.0);

/// Body frontal area `S_b = 0.00813 m^0.666` (m²): Pennycuick, Obrecht &
/// Fuller 1988, J. Exp. Biol. 135:253 (docs/species.md §3.2).
pub fn frontal_area_pennycuick_1988(mass_kg: f64) -> f64 {
    0.00813 * mass_kg.powf(0.666)
}

/// One wing's length `l* = 0.528 m^0.396` (m): van den Berg & Rayner 1995,
/// J. Exp. Biol. 198:1655, Table 3 (docs/species.md §3.6).
pub fn wing_length_vdbr_1995(mass_kg: f64) -> f64 {
    0.528 * mass_kg.powf(0.396)
}

/// One wing's area `S* = 0.0782 m^0.718` (m²): van den Berg & Rayner 1995, Table 3.
pub fn wing_area_vdbr_1995(mass_kg: f64) -> f64 {
    0.0782 * mass_kg.powf(0.718)
}

/// One wing's mass `m_w = 0.0706 m^1.098` (kg): van den Berg & Rayner 1995, Table 3.
pub fn wing_mass_vdbr_1995(mass_kg: f64) -> f64 {
    0.0706 * mass_kg.powf(1.098)
}

/// Radius of gyration of one wing `R_g* = 0.339 l*^1.099` (m): van den Berg
/// & Rayner 1995, Table 3 (their `r_i` against the wing length `l_w`).
pub fn radius_of_gyration_vdbr_1995(wing_length_m: f64) -> f64 {
    0.339 * wing_length_m.powf(1.099)
}

/// Body width at the wing roots `w_b = 2 √(S_b/π)` (m): the diameter of a
/// circle of the body's frontal area. An assumption, not a published rule
/// (docs/species.md §3.3: no published rule was found; a measured pigeon's
/// torso is 46 % narrower).
pub fn body_width_circular(frontal_area_m2: f64) -> f64 {
    2.0 * (frontal_area_m2 / std::f64::consts::PI).sqrt()
}

/// What a biologist measured. Only the mass is required.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Measurements {
    /// Body mass `m` (kg).
    pub mass_kg: f64,
    /// Tip-to-tip span `b` (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wingspan_m: Option<f64>,
    /// Area of both wings and the root box `S` (m², Pennycuick's convention).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wing_area_m2: Option<f64>,
    /// Aspect ratio `b²/S`, instead of the area.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aspect_ratio: Option<f64>,
    /// Mass of one wing `m_w` (kg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wing_mass_kg: Option<f64>,
}

impl Measurements {
    /// A bird of mass alone (allometric).
    pub fn mass_only(mass_kg: f64) -> Measurements {
        Measurements {
            mass_kg,
            wingspan_m: None,
            wing_area_m2: None,
            aspect_ratio: None,
            wing_mass_kg: None,
        }
    }
}

/// The names the inputs go by where they were written, for error messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldNames {
    /// Body mass.
    pub mass: &'static str,
    /// Span.
    pub span: &'static str,
    /// Area.
    pub area: &'static str,
    /// Aspect ratio.
    pub aspect_ratio: &'static str,
    /// Mass of one wing.
    pub wing_mass: &'static str,
}

impl FieldNames {
    /// The keys of a `kind = "measured"` bird file's `[measured]` table.
    pub const FILE: FieldNames = FieldNames {
        mass: "mass_kg",
        span: "wingspan_m",
        area: "wing_area_m2",
        aspect_ratio: "aspect_ratio",
        wing_mass: "wing_mass_kg",
    };
}

/// Which rule gave a value (docs/species.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Rule {
    /// Measured: given as it was measured.
    Measured,
    /// Given in an explicit bird file (the thesis's parameters themselves).
    Explicit,
    /// `S = b²/AR` (§3.1).
    AreaFromAspectRatio,
    /// `S_b = 0.00813 m^0.666`, Pennycuick et al. 1988 (§3.2).
    FrontalArea1988,
    /// `w_b = 2√(S_b/π)`, an assumption (§3.3).
    BodyWidthCircular,
    /// `l* = (b − w_b)/2` (§3.4).
    LengthFromSpan,
    /// `c_r = S/(2 k l* + w_b)` (§3.5).
    RootChord,
    /// `S* = k c_r l*` (§3.5).
    AreaFromTotal,
    /// `l* = 0.528 m^0.396`, van den Berg & Rayner 1995 (§3.6).
    LengthAllometric,
    /// `S* = 0.0782 m^0.718`, van den Berg & Rayner 1995 (§3.6).
    AreaAllometric,
    /// `m_w = 0.0706 m^1.098`, van den Berg & Rayner 1995 (§3.6).
    WingMassAllometric,
    /// `R_g* = 0.339 l*^1.099`, van den Berg & Rayner 1995 (§3.6).
    GyrationAllometric,
}

impl Rule {
    /// The rule as a formula with its source and the section of docs/species.md.
    pub fn text(self) -> &'static str {
        match self {
            Rule::Measured => "measured",
            Rule::Explicit => "given in the bird file",
            Rule::AreaFromAspectRatio => "S = b²/AR (docs/species.md §3.1)",
            Rule::FrontalArea1988 => {
                "S_b = 0.00813 m^0.666, Pennycuick, Obrecht & Fuller 1988 (docs/species.md §3.2)"
            }
            Rule::BodyWidthCircular => {
                "w_b = 2√(S_b/π), an assumption: circular body section (docs/species.md §3.3)"
            }
            Rule::LengthFromSpan => "l* = (b − w_b)/2 (docs/species.md §3.4)",
            Rule::RootChord => "c_r = S/(2 k l* + w_b) (docs/species.md §3.5)",
            Rule::AreaFromTotal => "S* = k c_r l* (docs/species.md §3.5)",
            Rule::LengthAllometric => {
                "l* = 0.528 m^0.396, van den Berg & Rayner 1995 Table 3 (docs/species.md §3.6)"
            }
            Rule::AreaAllometric => {
                "S* = 0.0782 m^0.718, van den Berg & Rayner 1995 Table 3 (docs/species.md §3.6)"
            }
            Rule::WingMassAllometric => {
                "m_w = 0.0706 m^1.098, van den Berg & Rayner 1995 Table 3 (docs/species.md §3.6)"
            }
            Rule::GyrationAllometric => {
                "R_g* = 0.339 l*^1.099, van den Berg & Rayner 1995 Table 3 (docs/species.md §3.6)"
            }
        }
    }

    /// One letter for tables: `m` measured, `f` file, `r` a rule from the
    /// measurements (span, area), `a` an allometric fit.
    pub fn letter(self) -> char {
        match self {
            Rule::Measured => 'm',
            Rule::Explicit => 'f',
            Rule::AreaFromAspectRatio
            | Rule::BodyWidthCircular
            | Rule::LengthFromSpan
            | Rule::RootChord
            | Rule::AreaFromTotal => 'r',
            Rule::FrontalArea1988
            | Rule::LengthAllometric
            | Rule::AreaAllometric
            | Rule::WingMassAllometric
            | Rule::GyrationAllometric => 'a',
        }
    }

    /// True for the allometric fits (valid only near the masses they were fitted on).
    pub fn is_allometric(self) -> bool {
        self.letter() == 'a'
    }
}

/// One derived value and the rule that gave it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Derived {
    /// The value (SI units).
    pub value: f64,
    /// Where it comes from.
    pub rule: Rule,
}

impl Derived {
    fn new(value: f64, rule: Rule) -> Derived {
        Derived { value, rule }
    }
}

/// Every thesis parameter of a bird from its measurements, each with its rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Derivation {
    /// What was measured.
    pub measured: Measurements,
    /// Area of both wings and the root box `S` (m²), when known.
    pub total_area_m2: Option<Derived>,
    /// Body frontal area `S_b` (m²).
    pub body_frontal_area_m2: Derived,
    /// Body width at the wing roots `w_b` (m), when a span or an area needs it.
    pub body_width_m: Option<Derived>,
    /// Root chord `c_r` (m), when the area is known.
    pub root_chord_m: Option<Derived>,
    /// One wing's length `l*` (m).
    pub wing_length_m: Derived,
    /// One wing's area `S*` (m²).
    pub wing_area_m2: Derived,
    /// One wing's mass `m_w` (kg).
    pub wing_mass_kg: Derived,
    /// One wing's radius of gyration `R_g*` (m).
    pub radius_of_gyration_m: Derived,
    /// Values outside the range of the library or of the allometric data
    /// (docs/species.md §4): accepted, said.
    pub warnings: Vec<String>,
}

fn in_range(field: &str, value: f64, (lo, hi): (f64, f64), unit: &str) -> Result<f64, RangeError> {
    check_range(field, value, lo, hi).map_err(|mut e| {
        e.allowed = format!("{} {unit}", e.allowed).trim_end().to_string();
        e
    })?;
    Ok(value)
}

fn refuse(field: &str, value: f64, allowed: String) -> RangeError {
    RangeError {
        field: field.into(),
        value,
        allowed,
    }
}

/// The area `S` from an area or an aspect ratio (never both; an aspect
/// ratio needs the span), checked.
fn total_area(m: &Measurements, names: &FieldNames) -> Result<Option<Derived>, RangeError> {
    match (m.wing_area_m2, m.aspect_ratio, m.wingspan_m) {
        (Some(_), Some(ar), _) => Err(refuse(
            names.aspect_ratio,
            ar,
            format!(
                "either {} or {}, not both (one fact in one place)",
                names.area, names.aspect_ratio
            ),
        )),
        (None, Some(ar), None) => Err(refuse(
            names.aspect_ratio,
            ar,
            format!("an aspect ratio needs {} (S = b²/AR)", names.span),
        )),
        (None, Some(ar), Some(b)) => {
            let ar = in_range(names.aspect_ratio, ar, ASPECT_RATIO_RANGE, "")?;
            Ok(Some(Derived::new(b * b / ar, Rule::AreaFromAspectRatio)))
        }
        (Some(s), None, _) => Ok(Some(Derived::new(
            in_range(names.area, s, AREA_RANGE_M2, "m²")?,
            Rule::Measured,
        ))),
        (None, None, _) => Ok(None),
    }
}

/// A span must reach beyond the body; an area per span must leave a wing
/// whose chord is shorter than its length (aspect ratio ≥ 2).
fn check_consistency(
    names: &FieldNames,
    span: Option<f64>,
    area: Option<f64>,
    body_width: f64,
) -> Result<(), RangeError> {
    if let Some(b) = span {
        if b <= body_width {
            return Err(refuse(
                names.span,
                b,
                format!(
                    "{} > w_b = {body_width:.4} m, the body width at this mass (docs/species.md §3.3): this span is shorter than the body",
                    names.span
                ),
            ));
        }
        if let Some(s) = area {
            let most = b * b / ASPECT_RATIO_RANGE.0;
            if s > most {
                return Err(refuse(
                    names.area,
                    s,
                    format!(
                        "{} ≤ b²/{} = {most:.5} m² at span {b} m: a larger area per span implies a mean chord longer than half the span (aspect ratio b²/S = {:.2} < {})",
                        names.area,
                        ASPECT_RATIO_RANGE.0,
                        b * b / s,
                        ASPECT_RATIO_RANGE.0
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The wing mass: measured (one wing, lighter than half the bird) or allometric.
fn wing_mass(m: &Measurements, names: &FieldNames) -> Result<Derived, RangeError> {
    match m.wing_mass_kg {
        Some(w) if w.is_finite() && w > 0.0 && w < 0.5 * m.mass_kg => {
            Ok(Derived::new(w, Rule::Measured))
        }
        Some(w) => Err(refuse(
            names.wing_mass,
            w,
            format!(
                "0 < {} < {}/2 = {} kg (one wing; two wings lighter than the whole bird)",
                names.wing_mass,
                names.mass,
                0.5 * m.mass_kg
            ),
        )),
        None => Ok(Derived::new(
            wing_mass_vdbr_1995(m.mass_kg),
            Rule::WingMassAllometric,
        )),
    }
}

/// Derive every thesis parameter from `m` (docs/species.md §3), refusing
/// impossible or inconsistent values with the field (named as in `names`),
/// the value and the reason.
pub fn derive(m: &Measurements, names: &FieldNames) -> Result<Derivation, RangeError> {
    let mass = in_range(names.mass, m.mass_kg, MASS_RANGE_KG, "kg")?;
    let span = match m.wingspan_m {
        Some(b) => Some(in_range(names.span, b, SPAN_RANGE_M, "m")?),
        None => None,
    };
    let total = total_area(m, names)?;
    let frontal = Derived::new(frontal_area_pennycuick_1988(mass), Rule::FrontalArea1988);
    let width = body_width_circular(frontal.value);
    check_consistency(names, span, total.map(|s| s.value), width)?;
    let uses_width = span.is_some() || total.is_some();
    let wing_length = match span {
        Some(b) => Derived::new(0.5 * (b - width), Rule::LengthFromSpan),
        None => Derived::new(wing_length_vdbr_1995(mass), Rule::LengthAllometric),
    };
    let planform = Bird::pigeon().planform;
    let k = area_fraction(&planform);
    let root_chord = total.map(|s| {
        Derived::new(
            s.value / (2.0 * k * wing_length.value + width),
            Rule::RootChord,
        )
    });
    let wing_area = match root_chord {
        Some(c) => Derived::new(k * c.value * wing_length.value, Rule::AreaFromTotal),
        None => Derived::new(wing_area_vdbr_1995(mass), Rule::AreaAllometric),
    };
    let mut derivation = Derivation {
        measured: *m,
        total_area_m2: total,
        body_frontal_area_m2: frontal,
        body_width_m: uses_width.then(|| Derived::new(width, Rule::BodyWidthCircular)),
        root_chord_m: root_chord,
        wing_length_m: wing_length,
        wing_area_m2: wing_area,
        wing_mass_kg: wing_mass(m, names)?,
        radius_of_gyration_m: Derived::new(
            radius_of_gyration_vdbr_1995(wing_length.value),
            Rule::GyrationAllometric,
        ),
        warnings: Vec::new(),
    };
    derivation.warnings = warnings(&derivation, Bird::pigeon().gravity_m_s2);
    Ok(derivation)
}

/// What lies outside the library's ranges (docs/species.md §4).
fn warnings(d: &Derivation, gravity_m_s2: f64) -> Vec<String> {
    let mut out = Vec::new();
    let m = d.measured.mass_kg;
    let outside = |x: f64, (lo, hi): (f64, f64)| x < lo || x > hi;
    if let (Some(b), Some(s)) = (d.measured.wingspan_m, d.total_area_m2) {
        let ar = b * b / s.value;
        if outside(ar, USUAL_ASPECT_RATIO) {
            out.push(format!(
                "aspect ratio b²/S = {ar:.2} is outside {}–{}, the range of the birds in the library",
                USUAL_ASPECT_RATIO.0, USUAL_ASPECT_RATIO.1
            ));
        }
    }
    if let Some(s) = d.total_area_m2 {
        let loading = m * gravity_m_s2 / s.value;
        if outside(loading, USUAL_WING_LOADING_N_M2) {
            out.push(format!(
                "wing loading m g/S = {loading:.1} N/m² is outside {}–{} N/m² (about twice the library's range)",
                USUAL_WING_LOADING_N_M2.0, USUAL_WING_LOADING_N_M2.1
            ));
        }
    }
    let allometric = [
        d.wing_length_m,
        d.wing_area_m2,
        d.wing_mass_kg,
        d.radius_of_gyration_m,
        d.body_frontal_area_m2,
    ]
    .iter()
    .any(|v| v.rule.is_allometric());
    if allometric && outside(m, USUAL_ALLOMETRIC_MASS_KG) {
        out.push(format!(
            "mass {m} kg is outside {}–{} kg, roughly the masses the allometric fits were made on: an extrapolation",
            USUAL_ALLOMETRIC_MASS_KG.0, USUAL_ALLOMETRIC_MASS_KG.1
        ));
    }
    out
}

impl Derivation {
    /// The bird: the derived one-wing values, the rest the pigeon's.
    pub fn bird(&self, name: &str) -> Bird {
        Bird {
            name: name.to_string(),
            body_mass_kg: self.measured.mass_kg,
            body_frontal_area_m2: self.body_frontal_area_m2.value,
            wing_length_m: self.wing_length_m.value,
            wing_area_m2: self.wing_area_m2.value,
            wing_mass_kg: self.wing_mass_kg.value,
            radius_of_gyration_m: self.radius_of_gyration_m.value,
            ..Bird::pigeon()
        }
    }
}

#[cfg(test)]
mod tests;
