//! The record of a bird as a run used it (docs/formats.md#provenance-bird):
//! where it came from — a built-in preset, a file by absolute path and the
//! SHA-256 of its bytes, or `mass:KG` — and every parameter, with its unit
//! in its name, after the study's `--set` bird overrides. A run keeps this
//! record and flies the bird from it (a resume, a rerun, an export reads
//! the record, never the file again).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::model::{Bird, Planform, SectionCoefficients};
use crate::preset::source::PresetSource;
use crate::study::spec::{apply_bird_overrides, bird_parameter};

/// Where a bird's parameters came from: a built-in preset, a bird file
/// (by absolute path, with the SHA-256 of its bytes), or `mass:KG`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum BirdSource {
    /// `mass:KG`: an allometric bird of this body mass (thesis §5.3).
    Allometric {
        /// Body mass (kg).
        mass_kg: f64,
    },
    /// A built-in preset or a bird file (`kind` `built-in` or `file`).
    #[serde(untagged)]
    Preset(PresetSource),
}

/// `[body]` of a bird: the body's mass and drag (thesis Table 1, eq 9).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodyParameters {
    /// Body mass `m` (kg).
    pub mass_kg: f64,
    /// Body frontal area `S_b` (m²).
    pub frontal_area_m2: f64,
    /// Body drag coefficient `C_Db`.
    pub drag_coefficient: f64,
}

/// `[wing]` of a bird: one wing, outstretched (thesis Table 1, §4.2.5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WingParameters {
    /// Wing length `l*`, shoulder to tip (m).
    pub length_m: f64,
    /// Area of one wing `S*` (m²).
    pub area_m2: f64,
    /// Mass of one wing `m_w` (kg).
    pub mass_kg: f64,
    /// Radius of gyration `R_g*` about the elevation axis (m).
    pub radius_of_gyration_m: f64,
    /// Hand : wing length ratio `h`.
    pub hand_ratio: f64,
    /// Maximum hand circumduction `σ_max` (degrees).
    pub max_circumduction_deg: f64,
    /// Chord distribution.
    pub planform: Planform,
}

/// `[environment]` of a bird.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentParameters {
    /// Air density `ρ` (kg/m³).
    pub air_density_kg_m3: f64,
    /// Gravitational acceleration `g` (m/s²).
    pub gravity_m_s2: f64,
}

/// Every parameter of a bird, in the tables of an explicit bird file (so
/// the record can be pasted into one) and keyed like `--set` (`body.mass_kg`,
/// `wing.area_m2`, `aero.cl45`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct BirdParameters {
    /// The body.
    pub body: BodyParameters,
    /// One wing.
    pub wing: WingParameters,
    /// Section coefficients of eqs 27–28 (`cl45`, `cd0`, `cd90`).
    pub aero: SectionCoefficients,
    /// Air and gravity.
    pub environment: EnvironmentParameters,
}

impl BirdParameters {
    /// The parameters of `bird`.
    pub fn of(bird: &Bird) -> BirdParameters {
        BirdParameters {
            body: BodyParameters {
                mass_kg: bird.body_mass_kg,
                frontal_area_m2: bird.body_frontal_area_m2,
                drag_coefficient: bird.body_drag_coefficient,
            },
            wing: WingParameters {
                length_m: bird.wing_length_m,
                area_m2: bird.wing_area_m2,
                mass_kg: bird.wing_mass_kg,
                radius_of_gyration_m: bird.radius_of_gyration_m,
                hand_ratio: bird.hand_ratio,
                max_circumduction_deg: bird.max_circumduction_deg,
                planform: bird.planform.clone(),
            },
            aero: bird.section,
            environment: EnvironmentParameters {
                air_density_kg_m3: bird.air_density_kg_m3,
                gravity_m_s2: bird.gravity_m_s2,
            },
        }
    }

    /// The bird called `name` with these parameters.
    pub fn bird(&self, name: &str) -> Bird {
        Bird {
            name: name.to_string(),
            body_mass_kg: self.body.mass_kg,
            body_frontal_area_m2: self.body.frontal_area_m2,
            body_drag_coefficient: self.body.drag_coefficient,
            wing_length_m: self.wing.length_m,
            wing_area_m2: self.wing.area_m2,
            wing_mass_kg: self.wing.mass_kg,
            radius_of_gyration_m: self.wing.radius_of_gyration_m,
            hand_ratio: self.wing.hand_ratio,
            max_circumduction_deg: self.wing.max_circumduction_deg,
            planform: self.wing.planform.clone(),
            section: self.aero,
            air_density_kg_m3: self.environment.air_density_kg_m3,
            gravity_m_s2: self.environment.gravity_m_s2,
        }
    }
}

/// One `--set` bird override of the study and the value it replaced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct BirdOverride {
    /// The parameter (`wing.area_m2`, `aero.cl45`, …).
    pub key: String,
    /// The value flown.
    pub value: f64,
    /// The value of the source (preset, file or allometric bird).
    pub source_value: f64,
}

/// A bird as a run used it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct BirdRecord {
    /// The bird as the study names it: `pigeon`, `./my.toml`, `mass:0.45`.
    pub spec: String,
    /// The bird's own name (a file's `name`, or `mass:KG`).
    pub name: String,
    /// The kind of bird: `explicit` or `allometric` (a file's `kind`).
    pub form: String,
    /// Where its parameters came from.
    pub source: BirdSource,
    /// Every parameter as flown: the source's, with the study's bird
    /// overrides applied (a sweep axis or study part may change some per
    /// point; the points record those).
    pub parameters: BirdParameters,
    /// The study's bird overrides, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub overrides: Vec<BirdOverride>,
}

impl BirdRecord {
    /// The record of `bird`, named `spec` by the study, from `source`, with
    /// `overrides` (the study's `bird_overrides`) applied.
    pub fn new(
        spec: &str,
        form: &str,
        source: BirdSource,
        bird: &Bird,
        overrides: &[(String, f64)],
    ) -> BirdRecord {
        let mut flown = bird.clone();
        apply_bird_overrides(&mut flown, overrides);
        BirdRecord {
            spec: spec.to_string(),
            name: bird.name.clone(),
            form: form.to_string(),
            source,
            parameters: BirdParameters::of(&flown),
            overrides: overrides
                .iter()
                .map(|(key, value)| BirdOverride {
                    key: key.clone(),
                    value: *value,
                    source_value: bird_parameter(bird, key).unwrap_or(f64::NAN),
                })
                .collect(),
        }
    }

    /// The bird as flown.
    pub fn bird(&self) -> Bird {
        self.parameters.bird(&self.name)
    }
}
