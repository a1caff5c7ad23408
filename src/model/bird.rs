//! Physical parameters of a bird (thesis Table 1, §4.2.2 and §5.3).

use serde::{Deserialize, Serialize};

use super::error::{check_positive, check_range, RangeError};

/// Wing planform: how the chord varies along the span of the outstretched wing.
///
/// Whatever the shape, the chord is scaled so that the element areas
/// `c_j Δr` sum to the wing area `S*` (docs/model.md#planform).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Planform {
    /// Constant chord from the shoulder to `r_t = taper_start · l*`, then an
    /// elliptic taper to the tip: `c(r) = c0 √(1 − ((r − r_t)/(l* − r_t))²)`.
    EllipticTip {
        /// Start of the elliptic taper as a fraction of the wing length, `r_t / l*`.
        taper_start: f64,
    },
    /// Chord tabulated at spanwise stations and interpolated linearly.
    Table {
        /// Spanwise stations `r / l*`, strictly increasing, from 0 to 1.
        span_fraction: Vec<f64>,
        /// Relative chord at each station (any scale; only the shape matters).
        relative_chord: Vec<f64>,
    },
}

impl Default for Planform {
    fn default() -> Self {
        Planform::EllipticTip { taper_start: 0.6 }
    }
}

/// Section lift and drag coefficients of the trigonometric model (eqs 27–28):
/// `c_l = A sin 2α`, `c_d = B + C cos 2α`, with `A = c_l45`,
/// `B = (c_d0 + c_d90)/2`, `C = (c_d0 − c_d90)/2`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SectionCoefficients {
    /// Maximum section lift coefficient, reached at α = 45°.
    pub cl45: f64,
    /// Section drag coefficient at α = 0 (`B + C`).
    pub cd0: f64,
    /// Section drag coefficient at α = 90° (`B − C`).
    pub cd90: f64,
}

impl SectionCoefficients {
    /// Thesis defaults: `c_l45 = 1.6`, `B = 1.135`, `C = −1.05` (§4.2.5).
    pub const THESIS: SectionCoefficients = SectionCoefficients {
        cl45: 1.6,
        cd0: 0.085,
        cd90: 2.185,
    };

    /// `A` of eq 27.
    pub fn lift_amplitude(&self) -> f64 {
        self.cl45
    }

    /// `B` of eq 28.
    pub fn drag_mean(&self) -> f64 {
        0.5 * (self.cd0 + self.cd90)
    }

    /// `C` of eq 28.
    pub fn drag_amplitude(&self) -> f64 {
        0.5 * (self.cd0 - self.cd90)
    }
}

/// Everything the inverse dynamic model needs to know about one bird.
///
/// Wing quantities are per wing; the model computes one wing and the bird is
/// the mirror pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Bird {
    /// Short name (preset name or `mass:KG`).
    pub name: String,
    /// Body mass `m` (kg).
    pub body_mass_kg: f64,
    /// Body frontal (reference) area `S_b` (m²), eq 9.
    pub body_frontal_area_m2: f64,
    /// Body drag coefficient `C_Db`, eq 9.
    pub body_drag_coefficient: f64,
    /// Outstretched wing length `l*`, shoulder to tip (m).
    pub wing_length_m: f64,
    /// Outstretched area of one wing `S*` (m²).
    pub wing_area_m2: f64,
    /// Mass of one wing `m_w` (kg).
    pub wing_mass_kg: f64,
    /// Radius of gyration of the outstretched wing about the elevation axis `R_g*` (m).
    pub radius_of_gyration_m: f64,
    /// Hand : wing length ratio `h`; the wrist sits at `w = (1 − h) l*`.
    pub hand_ratio: f64,
    /// Maximum hand circumduction `σ_max` (degrees), reached when fully retracted.
    pub max_circumduction_deg: f64,
    /// Chord distribution.
    pub planform: Planform,
    /// Section aerodynamic coefficients.
    pub section: SectionCoefficients,
    /// Air density `ρ` (kg/m³).
    pub air_density_kg_m3: f64,
    /// Gravitational acceleration `g` (m/s²).
    pub gravity_m_s2: f64,
}

impl Bird {
    /// The thesis's pigeon (Table 1 and §4.2.2, docs/model.md#pigeon-preset).
    pub fn pigeon() -> Bird {
        Bird {
            name: "pigeon".into(),
            body_mass_kg: 0.40,
            body_frontal_area_m2: 0.004416, // Pennycuick et al. 1988: 0.00813 m^0.666
            body_drag_coefficient: 0.25,
            wing_length_m: 0.32,
            wing_area_m2: 0.0316,
            wing_mass_kg: 0.0258,
            radius_of_gyration_m: 0.0969,
            hand_ratio: 0.74,
            max_circumduction_deg: 90.0,
            planform: Planform::default(),
            section: SectionCoefficients::THESIS,
            air_density_kg_m3: 1.225,
            gravity_m_s2: 9.81,
        }
    }

    /// An allometrically scaled bird of body mass `m` (kg), thesis §5.3:
    /// van den Berg & Rayner 1995 (J. Exp. Biol. 198:1655, Table 3) for the wing,
    /// Pennycuick's frontal area for the body; everything else as the pigeon's.
    ///
    /// ```text
    /// m_w = 0.0706 m^1.098     S* = 0.0782 m^0.718     l* = 0.528 m^0.396
    /// R_g* = 0.339 l*^1.099    S_b = 0.00813 m^0.666
    /// ```
    pub fn allometric(body_mass_kg: f64) -> Bird {
        let m = body_mass_kg;
        let wing_length_m = 0.528 * m.powf(0.396);
        Bird {
            name: format!("mass:{m}"),
            body_mass_kg: m,
            body_frontal_area_m2: 0.00813 * m.powf(0.666),
            wing_length_m,
            wing_area_m2: 0.0782 * m.powf(0.718),
            wing_mass_kg: 0.0706 * m.powf(1.098),
            radius_of_gyration_m: 0.339 * wing_length_m.powf(1.099),
            ..Bird::pigeon()
        }
    }

    /// Check every parameter lies in the range the model is meaningful for;
    /// the error names the parameter by its preset key (`wing.length_m`).
    pub fn validate(&self) -> Result<(), RangeError> {
        let bird = self;
        check_positive("body.mass_kg", bird.body_mass_kg, 1000.0)?;
        check_range("body.frontal_area_m2", bird.body_frontal_area_m2, 0.0, 10.0)?;
        check_range(
            "body.drag_coefficient",
            bird.body_drag_coefficient,
            0.0,
            5.0,
        )?;
        check_positive("wing.length_m", bird.wing_length_m, 10.0)?;
        check_positive("wing.area_m2", bird.wing_area_m2, 10.0)?;
        check_range("wing.mass_kg", bird.wing_mass_kg, 0.0, 100.0)?;
        check_range(
            "wing.radius_of_gyration_m",
            bird.radius_of_gyration_m,
            0.0,
            bird.wing_length_m,
        )?;
        check_range("wing.hand_ratio", bird.hand_ratio, 0.0, 1.0)?;
        check_range(
            "wing.max_circumduction_deg",
            bird.max_circumduction_deg,
            0.0,
            180.0,
        )?;
        check_range("aero.cl45", bird.section.cl45, 0.0, 10.0)?;
        check_range("aero.cd0", bird.section.cd0, 0.0, 10.0)?;
        check_range("aero.cd90", bird.section.cd90, bird.section.cd0, 10.0)?;
        check_positive(
            "environment.air_density_kg_m3",
            bird.air_density_kg_m3,
            100.0,
        )?;
        check_range("environment.gravity_m_s2", bird.gravity_m_s2, 0.0, 100.0)?;
        match &bird.planform {
            Planform::EllipticTip { taper_start } => {
                check_range("wing.planform.taper_start", *taper_start, 0.0, 0.999)?
            }
            Planform::Table {
                span_fraction,
                relative_chord,
            } => {
                let bad = |allowed: &str, value: f64| RangeError {
                    field: "wing.planform".into(),
                    value,
                    allowed: allowed.into(),
                };
                if span_fraction.len() != relative_chord.len() || span_fraction.len() < 2 {
                    return Err(bad(
                        "at least two stations, span_fraction and relative_chord of equal length",
                        span_fraction.len() as f64,
                    ));
                }
                for w in span_fraction.windows(2) {
                    if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                        return Err(bad("span_fraction strictly increasing", w[1]));
                    }
                }
                for &x in span_fraction {
                    check_range("wing.planform.span_fraction", x, 0.0, 1.0)?;
                }
                for &c in relative_chord {
                    check_range("wing.planform.relative_chord", c, 0.0, 1e6)?;
                }
                if relative_chord.iter().all(|&c| c == 0.0) {
                    return Err(bad("a relative chord above zero somewhere", 0.0));
                }
            }
        }
        Ok(())
    }

    /// Weight `m g` (N).
    pub fn weight_n(&self) -> f64 {
        self.body_mass_kg * self.gravity_m_s2
    }

    /// Wing loading `m g / (2 S*)` (N/m², eq 67).
    pub fn wing_loading_n_m2(&self) -> f64 {
        self.weight_n() / (2.0 * self.wing_area_m2)
    }

    /// Wrist position `w = (1 − h) l*` along the outstretched wing (m).
    pub fn wrist_m(&self) -> f64 {
        (1.0 - self.hand_ratio) * self.wing_length_m
    }
}
