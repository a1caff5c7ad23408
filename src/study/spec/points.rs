//! The sweep points of a study: its parts, each part's axis combinations
//! (first axis slowest), each crossed with the speeds.

use super::{PointSpec, StudySpec};
use crate::study::error::SetError;

impl StudySpec {
    /// Every sweep point: the axis values applied (`(key, value)` pairs) and
    /// the resulting spec, crossed with the speeds. Axis values were checked
    /// when they were set, so applying them cannot fail here.
    pub fn points(&self) -> Vec<PointSpec> {
        if self.parts.is_empty() {
            return self.part_points("", 0, 0);
        }
        let mut points = Vec::new();
        let mut group = 0;
        for part in &self.parts {
            let mut spec = self.clone();
            spec.parts.clear();
            spec.validation = None;
            for kv in &part.sets {
                let (k, v) = kv.split_once('=').expect("part overrides are validated");
                spec.set(k, v).expect("part overrides are validated");
            }
            let mut more = spec.part_points(&part.name, points.len(), group);
            group = more.iter().map(|p| p.group + 1).max().unwrap_or(group);
            points.append(&mut more);
        }
        points
    }

    /// Check every part's overrides apply (called by validation).
    pub(super) fn validate_parts(&self) -> Result<(), SetError> {
        for part in &self.parts {
            let mut spec = self.clone();
            spec.parts.clear();
            spec.validation = None;
            for kv in &part.sets {
                let in_part = |source| SetError::Part {
                    part: part.name.clone(),
                    source: Box::new(source),
                };
                let (k, v) = kv.split_once('=').ok_or_else(|| {
                    in_part(SetError::Inconsistent(format!("`{kv}` is not KEY=VALUE")))
                })?;
                spec.set(k, v).map_err(in_part)?;
            }
            spec.validate().map_err(|source| SetError::Part {
                part: part.name.clone(),
                source: Box::new(source),
            })?;
        }
        Ok(())
    }

    fn part_points(&self, part: &str, first_index: usize, first_group: usize) -> Vec<PointSpec> {
        let mut combos: Vec<Vec<(String, String)>> = vec![Vec::new()];
        for axis in &self.axes {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    axis.values.iter().map(move |v| {
                        let mut c = c.clone();
                        c.push((axis.key.clone(), v.clone()));
                        c
                    })
                })
                .collect();
        }
        let mut points: Vec<PointSpec> = Vec::new();
        for (g, combo) in combos.into_iter().enumerate() {
            let mut spec = self.clone();
            spec.axes.clear();
            for (k, v) in &combo {
                spec.set(k, v).expect("axis values are validated when set");
            }
            for speed in spec.point_speeds() {
                points.push(PointSpec {
                    index: first_index + points.len(),
                    group: first_group + g,
                    part: part.to_string(),
                    axes: combo.clone(),
                    speed,
                    variables: spec.point_variables(speed),
                    spec: spec.clone(),
                });
            }
        }
        points
    }
}
