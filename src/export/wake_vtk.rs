//! Wakes, wake series and field planes as VTK files
//! (docs/formats.md#vtk-xml), built on [`super::vtk_xml`]:
//!
//! * **wake** (`.vtp`, `.vtu`): the markers as vertices, the filaments as
//!   polylines and the wake surface as quads ([`WakeMesh`]), with the point
//!   data `strength_magnitude_m3_s`, `release_time_s`, `circulation_m2_s`,
//!   `filament`, `release_index`, `wing` (0 left, 1 right) and the vector
//!   `strength_m3_s`; field data `TimeValue` (s).
//! * **wake series** (`.pvd` of `.vtp` or `.vtu`): one such piece per stored
//!   frame, `frame-NNNN.EXT`, at its time.
//! * **field planes** (`.vtm` of `.vts`): one StructuredGrid of 1 × ny × nz
//!   points per grid of `field-N.json`, named `plane P (x = X m), phase p`,
//!   with the point data `induced_velocity_ms` (vector) and
//!   `vorticity_x_per_s`, and field data `TimeValue` (s), `phase`,
//!   `plane`, `plane_x_m`;
//! * **field planes** in one file (`.vtu`, and legacy `.vtk`): every grid's
//!   nodes and quads, with the point data above and `grid`, `plane`,
//!   `phase`, `time_s` to tell them apart.

use super::vtk_xml::{Array, Collection, CollectionKind, Mesh, Piece, StructuredGrid};
use super::wake::{plane_numbers, WakeMesh};
use super::ExportError;
use crate::wake::field::FieldGrid;
use crate::wake::{Marker, WakeSeries, Wing};

/// The markers, filaments and wake surface with their point data, at `time_s`.
pub fn markers_mesh(markers: &[Marker], time_s: f64) -> Mesh {
    let wake = WakeMesh::new(markers);
    let scalar =
        |name: &str, f: &dyn Fn(&Marker) -> f64| Array::scalar(name, markers.iter().map(f));
    Mesh {
        points: markers.iter().map(|m| m.position).collect(),
        verts: (0..markers.len()).collect(),
        lines: wake.lines,
        polys: wake.quads.iter().map(|q| q.to_vec()).collect(),
        point_data: vec![
            scalar("strength_magnitude_m3_s", &|m| m.strength_magnitude()),
            scalar("release_time_s", &|m| m.release_time_s),
            scalar("circulation_m2_s", &|m| m.circulation_m2_s),
            scalar("filament", &|m| m.filament as f64),
            scalar("release_index", &|m| m.release_index as f64),
            scalar("wing", &|m| f64::from(u8::from(m.wing == Wing::Right))),
            Array::vector("strength_m3_s", markers.iter().map(|m| m.strength)),
        ],
        cell_data: Vec::new(),
        field_data: vec![Array::scalar("TimeValue", [time_s])],
    }
}

/// `.vtp` (`unstructured` false) or `.vtu` text of a mesh.
fn xml(mesh: &Mesh, unstructured: bool) -> Vec<u8> {
    if unstructured {
        mesh.vtu().into_bytes()
    } else {
        mesh.vtp().into_bytes()
    }
}

/// The wake as `.vtp` or (`unstructured`) `.vtu`.
pub fn wake_xml(markers: &[Marker], time_s: f64, unstructured: bool) -> Vec<u8> {
    xml(&markers_mesh(markers, time_s), unstructured)
}

/// The wake at every stored frame: a `.pvd` of `frame-NNNN.vtp` (or `.vtu`).
/// `cancelled` is asked before each frame: a signal stops a long series
/// with [`ExportError::Cancelled`].
pub fn series_collection(
    series: &WakeSeries,
    unstructured: bool,
    cancelled: &dyn Fn() -> bool,
) -> Result<Collection, ExportError> {
    let ext = if unstructured { "vtu" } else { "vtp" };
    let pieces = series
        .frames
        .iter()
        .enumerate()
        .map(|(i, f)| {
            check(cancelled)?;
            Ok(Piece {
                file: format!("frame-{i:04}.{ext}"),
                bytes: wake_xml(&series.markers(f), f.time_s, unstructured),
                name: format!("step {}", f.step),
                time_s: f.time_s,
            })
        })
        .collect::<Result<_, ExportError>>()?;
    Ok(Collection {
        kind: CollectionKind::Pvd,
        pieces,
    })
}

/// [`ExportError::Cancelled`] once `cancelled` says so.
fn check(cancelled: &dyn Fn() -> bool) -> Result<(), ExportError> {
    if cancelled() {
        return Err(ExportError::Cancelled);
    }
    Ok(())
}

/// The nodes of a grid, y fastest (m).
fn nodes(g: &FieldGrid) -> impl Iterator<Item = [f64; 3]> + '_ {
    g.z_m
        .iter()
        .flat_map(move |&z| g.y_m.iter().map(move |&y| [g.plane.x_m, y, z]))
}

/// One grid as a StructuredGrid of 1 × ny × nz points, its plane number `plane`.
pub fn field_structured(g: &FieldGrid, plane: usize) -> StructuredGrid {
    StructuredGrid {
        dims: [1, g.plane.ny, g.plane.nz],
        points: nodes(g).collect(),
        point_data: vec![
            Array::vector("induced_velocity_ms", g.velocity_ms.iter().copied()),
            Array::scalar("vorticity_x_per_s", g.vorticity_x_per_s.iter().copied()),
        ],
        field_data: vec![
            Array::scalar("TimeValue", [g.time_s]),
            Array::scalar("phase", [g.phase]),
            Array::scalar("plane", [plane as f64]),
            Array::scalar("plane_x_m", [g.plane.x_m]),
        ],
    }
}

/// Every grid as a block of a `.vtm`: `grid-GG.vts`; `cancelled` is asked
/// before each grid.
pub fn fields_collection(
    fields: &[FieldGrid],
    cancelled: &dyn Fn() -> bool,
) -> Result<Collection, ExportError> {
    let planes = plane_numbers(fields);
    let pieces = fields
        .iter()
        .zip(&planes)
        .enumerate()
        .map(|(i, (g, &p))| {
            check(cancelled)?;
            Ok(Piece {
                file: format!("grid-{i:02}.vts"),
                bytes: field_structured(g, p).vts().into_bytes(),
                name: format!("plane {p} (x = {} m), phase {}", g.plane.x_m, g.phase),
                time_s: g.time_s,
            })
        })
        .collect::<Result<_, ExportError>>()?;
    Ok(Collection {
        kind: CollectionKind::Vtm,
        pieces,
    })
}

/// Every grid's nodes and quads in one mesh, with `grid`, `plane`, `phase`
/// and `time_s` on every node.
pub fn fields_mesh(fields: &[FieldGrid]) -> Mesh {
    let planes = plane_numbers(fields);
    let mut mesh = Mesh::default();
    let mut per_node: [Vec<f64>; 4] = Default::default();
    for (k, (g, &plane)) in fields.iter().zip(&planes).enumerate() {
        let start = mesh.points.len();
        let ny = g.plane.ny;
        mesh.points.extend(nodes(g));
        for iz in 0..g.plane.nz.saturating_sub(1) {
            for iy in 0..ny.saturating_sub(1) {
                let a = start + iz * ny + iy;
                mesh.polys.push(vec![a, a + 1, a + 1 + ny, a + ny]);
            }
        }
        let n = g.velocity_ms.len();
        for (column, value) in per_node
            .iter_mut()
            .zip([k as f64, plane as f64, g.phase, g.time_s])
        {
            column.extend(std::iter::repeat_n(value, n));
        }
    }
    let [grid, plane, phase, time] = per_node;
    mesh.point_data = vec![
        Array::vector(
            "induced_velocity_ms",
            fields.iter().flat_map(|g| g.velocity_ms.iter().copied()),
        ),
        Array::scalar(
            "vorticity_x_per_s",
            fields
                .iter()
                .flat_map(|g| g.vorticity_x_per_s.iter().copied()),
        ),
        Array::scalar("grid", grid),
        Array::scalar("plane", plane),
        Array::scalar("phase", phase),
        Array::scalar("time_s", time),
    ];
    mesh
}
