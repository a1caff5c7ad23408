//! Pictures of one wingbeat as data: the wing's postures (outlines at `n`
//! instants) and the wingtip and wrist paths, as CSV, JSON or legacy VTK.
//!
//! Positions are metres in freestream axes (x0 forward, y0 towards the
//! modelled left wing, z0 up), shoulder at the origin in body axes, or
//! advancing at `+V t` along x0 in still-air axes ([`PathFrame`]).
//!
//! * Postures CSV: one row per instant and spanwise station (element
//!   boundaries and the wrist): `posture, phase, time_s, stroke,
//!   elevation_deg, pronation_deg, extension, span_m, chord_m`, then
//!   `le_*_m`, `qc_*_m`, `te_*_m` (leading edge, quarter chord, trailing
//!   edge; x, y, z).
//! * Paths CSV: one row per instant: `sample, phase, time_s, stroke`, then
//!   `tip_*_m`, `wrist_*_m`, `shoulder_*_m` and `tip_radius_m` (tip to shoulder).
//! * VTK (legacy POLYDATA, XML `.vtp` and `.vtu`, the same polylines):
//!   postures as one closed outline polyline per instant
//!   (leading edge root → tip, trailing edge back), point scalar `phase`,
//!   cell scalars `phase`, `posture` and `downstroke` (1 downstroke, 0
//!   otherwise); paths as two polylines (cell scalar `point`: 0 tip, 1 wrist),
//!   closed over the beat in body axes, with point scalars `phase` and
//!   `downstroke`.
//!
//! The wing comes from a stored solution ([`solution_wing`]): geometry of
//! its kinematics on its bird's planform, no aerodynamics.

use serde_json::Value;

use super::document::{
    ExportInfo, PathsDocument, PictureDocumentInfo, PosturesDocument, EXPORT_SCHEMA_VERSION,
};
use super::number::{cell, Style};
use super::request::{instants_for, Format, FrameChoice, Request, What};
use super::vtk::Polylines;
use super::{pretty, ExportError};
use crate::model::geometry::{PathFrame, PathSample, Point, Posture, Stroke};
use crate::study::replay::{self, SolutionWing};
use crate::study::results::StudyResults;

/// The wing of the stored solution `id`: its bird's planform (the bird the
/// run recorded) at the study's resolution, its kinematics and flight condition — what postures and
/// paths are drawn from. Geometry only: nothing here evaluates the
/// aerodynamic model, so the workbench draws its pictures through this.
pub fn solution_wing(results: &StudyResults, id: &str) -> Result<SolutionWing, ExportError> {
    let resolve = crate::preset::provenance::bird_resolver(results);
    replay::wing_of(results, id, &resolve).map_err(ExportError::Solution)
}

const POSTURE_HEADER: [&str; 18] = [
    "posture",
    "phase",
    "time_s",
    "stroke",
    "elevation_deg",
    "pronation_deg",
    "extension",
    "span_m",
    "chord_m",
    "le_x_m",
    "le_y_m",
    "le_z_m",
    "qc_x_m",
    "qc_y_m",
    "qc_z_m",
    "te_x_m",
    "te_y_m",
    "te_z_m",
];

const PATH_HEADER: [&str; 14] = [
    "sample",
    "phase",
    "time_s",
    "stroke",
    "tip_x_m",
    "tip_y_m",
    "tip_z_m",
    "wrist_x_m",
    "wrist_y_m",
    "wrist_z_m",
    "shoulder_x_m",
    "shoulder_y_m",
    "shoulder_z_m",
    "tip_radius_m",
];

fn num(x: f64) -> String {
    cell(x, Style::Digits10)
}

fn xyz(p: Point) -> [String; 3] {
    p.map(num)
}

/// Postures as CSV (see the module docs for the columns).
pub fn postures_csv(postures: &[Posture]) -> Result<Vec<u8>, ExportError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(POSTURE_HEADER)?;
    for p in postures {
        let pose = &p.pose;
        for st in &pose.stations {
            let mut row = vec![
                p.index.to_string(),
                num(pose.phase),
                num(pose.time_s),
                p.stroke.name().to_string(),
                num(pose.elevation_deg),
                num(pose.pronation_deg),
                num(pose.extension),
                num(st.span_m),
                num(st.chord_m),
            ];
            for point in [st.leading_edge, st.quarter_chord, st.trailing_edge] {
                row.extend(xyz(point));
            }
            w.write_record(&row)?;
        }
    }
    w.into_inner().map_err(|e| ExportError::Csv(e.to_string()))
}

/// Distance between two points (m).
pub fn distance(a: Point, b: Point) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Paths as CSV (see the module docs for the columns).
pub fn paths_csv(samples: &[PathSample]) -> Result<Vec<u8>, ExportError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(PATH_HEADER)?;
    for (i, s) in samples.iter().enumerate() {
        let mut row = vec![
            i.to_string(),
            num(s.phase),
            num(s.time_s),
            s.stroke.name().to_string(),
        ];
        for point in [s.tip, s.wrist, s.shoulder] {
            row.extend(xyz(point));
        }
        row.push(num(distance(s.tip, s.shoulder)));
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| ExportError::Csv(e.to_string()))
}

/// What a picture export describes, echoed in its JSON and VTK title.
#[derive(Debug, Clone, PartialEq)]
pub struct PictureInfo {
    /// Where the kinematics come from (solution id, or `eval`).
    pub source: String,
    /// The axes of the positions.
    pub frame: PathFrame,
    /// Outstretched wing length `l*` (m).
    pub wing_length_m: f64,
    /// Wrist span `w` (m).
    pub wrist_m: f64,
}

impl PictureInfo {
    /// The `info` of a JSON export of this picture, with `export`'s.
    fn document_info(&self, export: &ExportInfo) -> PictureDocumentInfo {
        PictureDocumentInfo {
            source: self.source.clone(),
            frame: self.frame,
            axes: "freestream: x0 forward, y0 towards the modelled (left) wing, z0 up; metres"
                .into(),
            wing_length_m: self.wing_length_m,
            wrist_m: self.wrist_m,
            export: export.clone(),
        }
    }
}

/// Postures as one JSON document: `schema_version`, `info` (the picture and
/// `export`) and `postures` (each with `index`, `stroke` and the `pose`:
/// phase, time, joint angles, shoulder, wrist, tip and the stations' edges).
pub fn postures_json(info: &PictureInfo, postures: &[Posture], export: &ExportInfo) -> Value {
    serde_json::to_value(PosturesDocument {
        schema_version: EXPORT_SCHEMA_VERSION,
        info: info.document_info(export),
        postures: postures.to_vec(),
    })
    .unwrap_or(Value::Null)
}

/// Paths as one JSON document: `schema_version`, `info` (the picture and
/// `export`) and `samples` (phase, time, stroke, tip, wrist, shoulder).
pub fn paths_json(info: &PictureInfo, samples: &[PathSample], export: &ExportInfo) -> Value {
    serde_json::to_value(PathsDocument {
        schema_version: EXPORT_SCHEMA_VERSION,
        info: info.document_info(export),
        samples: samples.to_vec(),
    })
    .unwrap_or(Value::Null)
}

fn downstroke(s: Stroke) -> f64 {
    if s == Stroke::Downstroke {
        1.0
    } else {
        0.0
    }
}

/// Postures as polylines: one closed outline per instant.
pub fn postures_polylines(postures: &[Posture]) -> Polylines {
    let mut out = Polylines::default();
    let mut phase = Vec::new();
    for p in postures {
        let outline = p.outline();
        phase.extend(std::iter::repeat_n(p.pose.phase, outline.len()));
        out.push_line(&outline);
    }
    out.point_scalars.push(("phase".into(), phase));
    out.line_scalars.push((
        "phase".into(),
        postures.iter().map(|p| p.pose.phase).collect(),
    ));
    out.line_scalars.push((
        "posture".into(),
        postures.iter().map(|p| p.index as f64).collect(),
    ));
    out.line_scalars.push((
        "downstroke".into(),
        postures.iter().map(|p| downstroke(p.stroke)).collect(),
    ));
    out
}

/// Tip and wrist paths as two polylines, closed over the beat when `closed`.
pub fn paths_polylines(samples: &[PathSample], closed: bool) -> Polylines {
    let mut out = Polylines::default();
    let mut ordered: Vec<&PathSample> = samples.iter().collect();
    if closed {
        ordered.extend(samples.first());
    }
    let mut phase = Vec::new();
    let mut down = Vec::new();
    for pick in [|s: &PathSample| s.tip, |s: &PathSample| s.wrist] {
        let pts: Vec<Point> = ordered.iter().map(|s| pick(s)).collect();
        out.push_line(&pts);
        phase.extend(ordered.iter().map(|s| s.phase));
        down.extend(ordered.iter().map(|s| downstroke(s.stroke)));
    }
    out.point_scalars.push(("phase".into(), phase));
    out.point_scalars.push(("downstroke".into(), down));
    out.line_scalars.push(("point".into(), vec![0.0, 1.0]));
    out
}

/// The VTK title of a picture export.
pub fn vtk_title(what: &str, info: &PictureInfo) -> String {
    let frame = match info.frame {
        PathFrame::Body => "body axes".to_string(),
        PathFrame::FlightPath { speed_ms, .. } => format!("still-air axes, V = {speed_ms} m/s"),
    };
    format!("wingbeat {what} of {} ({frame}, metres)", info.source)
}

/// The polylines of a picture in a VTK format (legacy POLYDATA, `.vtp` or `.vtu`).
fn vtk_bytes(lines: &Polylines, format: Format, title: &str) -> Vec<u8> {
    match format {
        Format::Vtp => lines.mesh().vtp().into_bytes(),
        Format::Vtu => lines.mesh().vtu().into_bytes(),
        _ => lines.polydata(title).into_bytes(),
    }
}

/// The bytes of a picture export (`What::Postures` or `What::Paths`) of one
/// wing: geometry of its stored kinematics, no aerodynamics; a JSON
/// document carries `export` in its `info`.
pub fn picture_bytes(
    wing: &SolutionWing,
    request: &Request,
    export: &ExportInfo,
) -> Result<Vec<u8>, ExportError> {
    let (what, format, options) = (request.what, request.format, request.pictures);
    let n = instants_for(what, options.instants)?;
    let frame = match options.frame {
        FrameChoice::Body => PathFrame::Body,
        FrameChoice::StillAir => PathFrame::still_air(wing.condition.speed_ms),
    };
    let g = &wing.geometry;
    let info = PictureInfo {
        source: wing.id.clone(),
        frame,
        wing_length_m: g.wing_length_m(),
        wrist_m: g.wrist_m(),
    };
    let k = &wing.kinematics;
    if what == What::Postures {
        let postures = g.postures(k, n, frame);
        return match format {
            Format::Csv => postures_csv(&postures),
            Format::Json => pretty(&postures_json(&info, &postures, export)),
            _ => Ok(vtk_bytes(
                &postures_polylines(&postures),
                format,
                &vtk_title("postures", &info),
            )),
        };
    }
    let samples = g.paths(k, n, frame);
    match format {
        Format::Csv => paths_csv(&samples),
        Format::Json => pretty(&paths_json(&info, &samples, export)),
        _ => {
            let closed = frame == PathFrame::Body && k.frequency_hz > 0.0;
            Ok(vtk_bytes(
                &paths_polylines(&samples, closed),
                format,
                &vtk_title("paths", &info),
            ))
        }
    }
}
