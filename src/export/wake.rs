//! Text writers for wakes and fields ([`crate::wake`]): CSV, JSON and legacy
//! VTK (ASCII); the VTK XML files are in [`super::wake_vtk`]. They return
//! strings; writing them anywhere is the caller's business.
//!
//! Numbers are written with Rust's shortest round-trip formatting
//! (scientific notation, `1.25e-3`), which C, Python, R, MATLAB and VTK
//! readers parse.
//!
//! # CSV
//!
//! * Markers: one row per marker ([`MARKER_CSV_HEADER`]); the series adds
//!   `frame`, `step`, `time_s` and `phase` in front ([`series_csv`]).
//! * Field: one row per node of every grid ([`FIELD_CSV_HEADER`]), with the
//!   grid's `plane` (its number among the field's streamwise positions),
//!   `phase` and `time_s`, so planes and phases are told apart by column.
//!
//! # Legacy VTK wake (`POLYDATA`)
//!
//! * `POINTS`: every marker, in [`Wake::markers`] order;
//! * `VERTICES`: one per marker (the Lagrangian markers, Fig 28a);
//! * `LINES`: one polyline per filament (wing, control point, segment),
//!   through its markers in release order (the filaments);
//! * `POLYGONS`: the wake surface (Fig 28b) as quads between adjacent
//!   filaments of the same wing at consecutive release rows,
//!   `(k, j) (k+1, j) (k+1, j+1) (k, j+1)`; linear between markers (a viewer's
//!   subdivision filter smooths it like the thesis's cubic interpolation);
//! * `POINT_DATA`: `strength_magnitude_m3_s`, `release_time_s`,
//!   `circulation_m2_s`, `filament`, and the vector `strength_m3_s`.
//!
//! # Legacy VTK field (`UNSTRUCTURED_GRID`)
//!
//! Every grid's nodes and quads ([`super::wake_vtk::fields_mesh`]), with
//! `VECTORS induced_velocity_ms` and `SCALARS vorticity_x_per_s`, `grid`,
//! `plane`, `phase`, `time_s`.

use std::collections::HashMap;
use std::fmt::Write;

use super::number::{cell, Style};
use super::vtk;
use crate::wake::field::FieldGrid;
use crate::wake::{Marker, Wake, WakeSeries, Wing};

/// Header of [`markers_csv`].
pub const MARKER_CSV_HEADER: &str = "wing,filament,release_index,segment,release_time_s,x_m,y_m,z_m,strength_x_m3_s,strength_y_m3_s,strength_z_m3_s,circulation_m2_s";

/// Header of [`fields_csv`].
pub const FIELD_CSV_HEADER: &str =
    "plane,phase,time_s,x_m,y_m,z_m,velocity_x_ms,velocity_y_ms,velocity_z_ms,vorticity_x_per_s";

/// The columns of [`MARKER_CSV_HEADER`] of one marker.
fn marker_cells(m: &Marker) -> String {
    let numbers = [
        m.release_time_s,
        m.position[0],
        m.position[1],
        m.position[2],
        m.strength[0],
        m.strength[1],
        m.strength[2],
        m.circulation_m2_s,
    ];
    let mut row = format!(
        "{},{},{},{}",
        m.wing.name(),
        m.filament,
        m.release_index,
        m.segment
    );
    for x in numbers {
        row.push(',');
        row.push_str(&cell(x, Style::Exponent));
    }
    row
}

/// One row per marker: wing, filament, release, position (m), vector
/// strength `Γ dl` (m³/s) and circulation (m²/s).
pub fn markers_csv(markers: &[Marker]) -> String {
    let mut s = String::with_capacity(160 * (markers.len() + 1));
    s.push_str(MARKER_CSV_HEADER);
    s.push('\n');
    for m in markers {
        s.push_str(&marker_cells(m));
        s.push('\n');
    }
    s
}

/// The wake series as one long table: `frame`, `step`, `time_s`, `phase`,
/// then the marker columns, one row per marker of every frame.
pub fn series_csv(series: &WakeSeries) -> String {
    let mut s = format!("frame,step,time_s,phase,{MARKER_CSV_HEADER}\n");
    for (i, f) in series.frames.iter().enumerate() {
        let front = format!(
            "{i},{},{},{},",
            f.step,
            cell(f.time_s, Style::Exponent),
            cell(f.phase, Style::Exponent)
        );
        for m in series.markers(f) {
            s.push_str(&front);
            s.push_str(&marker_cells(&m));
            s.push('\n');
        }
    }
    s
}

/// The whole wake (markers, snapshots, RMS geometry, settings) as JSON.
pub fn wake_json(wake: &Wake) -> Result<String, serde_json::Error> {
    serde_json::to_string(wake)
}

/// The plane number of every grid: the index of its streamwise position
/// among the grids' positions, in the order they first appear (the field's
/// `planes_x_m`; the grids are phase-major).
pub fn plane_numbers(fields: &[FieldGrid]) -> Vec<usize> {
    let mut seen: Vec<f64> = Vec::new();
    fields
        .iter()
        .map(|g| match seen.iter().position(|&x| x == g.plane.x_m) {
            Some(p) => p,
            None => {
                seen.push(g.plane.x_m);
                seen.len() - 1
            }
        })
        .collect()
}

/// Every grid of a wake case as one tidy table ([`FIELD_CSV_HEADER`]): one
/// row per node (y fastest), its grid's plane number, phase and time first.
pub fn fields_csv(fields: &[FieldGrid]) -> String {
    let nodes: usize = fields.iter().map(|g| g.velocity_ms.len()).sum();
    let mut s = String::with_capacity(150 * (nodes + 1));
    s.push_str(FIELD_CSV_HEADER);
    s.push('\n');
    for (g, plane) in fields.iter().zip(plane_numbers(fields)) {
        let front = format!(
            "{plane},{},{}",
            cell(g.phase, Style::Exponent),
            cell(g.time_s, Style::Exponent)
        );
        for (iz, z) in g.z_m.iter().enumerate() {
            for (iy, y) in g.y_m.iter().enumerate() {
                let v = g.velocity_at(iy, iz);
                s.push_str(&front);
                for x in [
                    g.plane.x_m,
                    *y,
                    *z,
                    v[0],
                    v[1],
                    v[2],
                    g.vorticity_at(iy, iz),
                ] {
                    s.push(',');
                    s.push_str(&cell(x, Style::Exponent));
                }
                s.push('\n');
            }
        }
    }
    s
}

/// Every grid as a legacy UNSTRUCTURED_GRID (see the module docs).
pub fn fields_vtk(fields: &[FieldGrid], title: &str) -> String {
    vtk::unstructured(&super::wake_vtk::fields_mesh(fields), title)
}

/// The markers' connectivity: filament polylines and wake-surface quads
/// (indices into the marker slice).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WakeMesh {
    /// One polyline per (wing, filament, segment) with at least two markers,
    /// in release order.
    pub lines: Vec<Vec<usize>>,
    /// Quads `(k, j) (k+1, j) (k+1, j+1) (k, j+1)` between adjacent filaments
    /// of the same wing and segment at consecutive release rows.
    pub quads: Vec<[usize; 4]>,
}

impl WakeMesh {
    /// Connectivity of `markers` (any order; each (wing, filament, release
    /// row) at most once).
    pub fn new(markers: &[Marker]) -> WakeMesh {
        let index: HashMap<(Wing, usize, usize), usize> = markers
            .iter()
            .enumerate()
            .map(|(i, m)| ((m.wing, m.filament, m.release_index), i))
            .collect();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut group_of: HashMap<(Wing, usize, usize), usize> = HashMap::new();
        for (i, m) in markers.iter().enumerate() {
            let g = *group_of
                .entry((m.wing, m.filament, m.segment))
                .or_insert_with(|| {
                    groups.push(Vec::new());
                    groups.len() - 1
                });
            groups[g].push(i);
        }
        let lines = groups
            .into_iter()
            .map(|mut v| {
                v.sort_by_key(|&i| markers[i].release_index);
                v
            })
            .filter(|v| v.len() >= 2)
            .collect();
        let mut quads = Vec::new();
        for (i, m) in markers.iter().enumerate() {
            let (w, k, j) = (m.wing, m.filament, m.release_index);
            let (Some(&b), Some(&c), Some(&d)) = (
                index.get(&(w, k + 1, j)),
                index.get(&(w, k + 1, j + 1)),
                index.get(&(w, k, j + 1)),
            ) else {
                continue;
            };
            let same = |x: usize| markers[x].segment == m.segment;
            if same(b) && same(c) && same(d) {
                quads.push([i, b, c, d]);
            }
        }
        WakeMesh { lines, quads }
    }
}

fn vtk_points(s: &mut String, markers: &[Marker]) {
    vtk::points(s, markers.iter().map(|m| m.position));
}

fn vtk_point_data(s: &mut String, markers: &[Marker]) {
    if markers.is_empty() {
        return;
    }
    let _ = writeln!(s, "POINT_DATA {}", markers.len());
    let scalar = |s: &mut String, name: &str, f: &dyn Fn(&Marker) -> f64| {
        vtk::scalars(s, name, markers.iter().map(f));
    };
    scalar(s, "strength_magnitude_m3_s", &|m| m.strength_magnitude());
    scalar(s, "release_time_s", &|m| m.release_time_s);
    scalar(s, "circulation_m2_s", &|m| m.circulation_m2_s);
    scalar(s, "filament", &|m| m.filament as f64);
    let _ = writeln!(s, "VECTORS strength_m3_s double");
    for m in markers {
        let a = m.strength;
        let _ = writeln!(s, "{:e} {:e} {:e}", a[0], a[1], a[2]);
    }
}

/// Legacy VTK POLYDATA of the markers (VERTICES), filaments (LINES) and wake
/// surface (POLYGONS), with the point data described in the module docs.
pub fn wake_vtk(markers: &[Marker], title: &str) -> String {
    let n = markers.len();
    let mesh = WakeMesh::new(markers);
    let mut s = String::with_capacity(200 * (n + 1));
    vtk::header(&mut s, title, "POLYDATA");
    vtk_points(&mut s, markers);
    if n > 0 {
        let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
        for i in 0..n {
            let _ = writeln!(s, "1 {i}");
        }
    }
    vtk::lines(&mut s, &mesh.lines);
    if !mesh.quads.is_empty() {
        let _ = writeln!(s, "POLYGONS {} {}", mesh.quads.len(), 5 * mesh.quads.len());
        for q in &mesh.quads {
            let _ = writeln!(s, "4 {} {} {} {}", q[0], q[1], q[2], q[3]);
        }
    }
    vtk_point_data(&mut s, markers);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid_markers() -> Vec<Marker> {
        let mut v = Vec::new();
        for wing in [Wing::Left, Wing::Right] {
            for k in 0..3 {
                for j in 0..4 {
                    let y = if wing == Wing::Left { 1.0 } else { -1.0 } * (0.1 + 0.1 * k as f64);
                    v.push(Marker {
                        wing,
                        filament: k,
                        release_index: j,
                        segment: 0,
                        release_time_s: 0.01 * j as f64,
                        position: [-0.1 * (3 - j) as f64, y, 0.0],
                        strength: [0.01, 0.0, 0.0],
                        circulation_m2_s: 0.1,
                    });
                }
            }
        }
        v
    }

    #[test]
    fn vtk_counts_points_lines_and_quads() {
        let m = grid_markers();
        let vtk = wake_vtk(&m, "test\nwake");
        assert!(vtk.starts_with("# vtk DataFile Version 3.0\ntest wake\nASCII\nDATASET POLYDATA\n"));
        assert!(vtk.contains("POINTS 24 double"));
        assert!(vtk.contains("VERTICES 24 48"));
        // 2 wings × 3 filaments, 4 points each.
        assert!(vtk.contains("LINES 6 30"));
        // 2 wings × 2 strips × 3 row gaps.
        assert!(vtk.contains("POLYGONS 12 60"));
        assert!(vtk.contains("POINT_DATA 24"));
    }

    #[test]
    fn csv_has_one_row_per_marker_and_units_in_the_header() {
        let m = grid_markers();
        let csv = markers_csv(&m);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 25);
        assert!(lines[0].contains("x_m") && lines[0].contains("strength_x_m3_s"));
        let cols: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(cols.len(), 12);
        assert_eq!(cols[0], "left");
        assert_eq!(cols[5].parse::<f64>().unwrap(), -0.30000000000000004);
    }
}
