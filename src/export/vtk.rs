//! Legacy VTK (ASCII) building blocks shared by the wake and wingbeat
//! exports, and a writer for sets of polylines with point scalars.
//!
//! Numbers use Rust's shortest round-trip formatting in scientific notation
//! (`1.25e-3`), which C, Python and VTK readers parse.
//!
//! [`Polylines::polydata`] writes `DATASET POLYDATA` with one `LINES` cell
//! per polyline (what ParaView's legacy reader shows as lines);
//! [`unstructured`] writes any [`Mesh`] as an `UNSTRUCTURED_GRID` (the
//! legacy field planes, which meshio also reads).

use std::fmt::Write;

use super::vtk_xml::{repeat_tuples, unstructured_cells, Array, Mesh};

/// The four header lines of a legacy VTK file: version, title, `ASCII`,
/// `DATASET …`.
pub fn header(s: &mut String, title: &str, dataset: &str) {
    let _ = writeln!(s, "# vtk DataFile Version 3.0");
    let _ = writeln!(s, "{}", one_line(title));
    let _ = writeln!(s, "ASCII");
    let _ = writeln!(s, "DATASET {dataset}");
}

/// A `POINTS n double` section.
pub fn points(s: &mut String, points: impl ExactSizeIterator<Item = [f64; 3]>) {
    let _ = writeln!(s, "POINTS {} double", points.len());
    for p in points {
        let _ = writeln!(s, "{:e} {:e} {:e}", p[0], p[1], p[2]);
    }
}

/// One `SCALARS name double 1` array with the default lookup table.
pub fn scalars(s: &mut String, name: &str, values: impl Iterator<Item = f64>) {
    let _ = writeln!(s, "SCALARS {name} double 1");
    let _ = writeln!(s, "LOOKUP_TABLE default");
    for v in values {
        let _ = writeln!(s, "{v:e}");
    }
}

/// A `LINES` section: one polyline cell per list of point indices (none
/// when there are no lines).
pub fn lines(s: &mut String, lines: &[Vec<usize>]) {
    if lines.is_empty() {
        return;
    }
    let size: usize = lines.iter().map(|l| l.len() + 1).sum();
    let _ = writeln!(s, "LINES {} {size}", lines.len());
    for l in lines {
        let _ = write!(s, "{}", l.len());
        for i in l {
            let _ = write!(s, " {i}");
        }
        s.push('\n');
    }
}

/// VTK titles are one line of at most 256 characters.
pub fn one_line(title: &str) -> String {
    let t: String = title
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .take(255)
        .collect();
    if t.trim().is_empty() {
        "wingbeat".into()
    } else {
        t
    }
}

/// Points joined into polylines, with named scalars per point and per line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Polylines {
    /// Every point (m).
    pub points: Vec<[f64; 3]>,
    /// Each polyline as indices into [`Self::points`], in drawing order.
    pub lines: Vec<Vec<usize>>,
    /// Point scalars: name and one value per point.
    pub point_scalars: Vec<(String, Vec<f64>)>,
    /// Line scalars: name and one value per polyline.
    pub line_scalars: Vec<(String, Vec<f64>)>,
}

impl Polylines {
    /// Appends a polyline through `pts`; returns its index.
    pub fn push_line(&mut self, pts: &[[f64; 3]]) -> usize {
        let start = self.points.len();
        self.points.extend_from_slice(pts);
        self.lines.push((start..start + pts.len()).collect());
        self.lines.len() - 1
    }

    fn data(&self, s: &mut String, cells_per_line: impl Fn(&[usize]) -> usize) {
        if !self.point_scalars.is_empty() && !self.points.is_empty() {
            let _ = writeln!(s, "POINT_DATA {}", self.points.len());
            for (name, v) in &self.point_scalars {
                scalars(s, name, v.iter().copied());
            }
        }
        if !self.line_scalars.is_empty() && !self.lines.is_empty() {
            let cells: usize = self.lines.iter().map(|l| cells_per_line(l)).sum();
            let _ = writeln!(s, "CELL_DATA {cells}");
            for (name, v) in &self.line_scalars {
                let per_cell = self
                    .lines
                    .iter()
                    .zip(v)
                    .flat_map(|(l, &x)| std::iter::repeat_n(x, cells_per_line(l)));
                scalars(s, name, per_cell);
            }
        }
    }

    /// Legacy VTK POLYDATA: `POINTS`, one `LINES` cell per polyline,
    /// `POINT_DATA` and `CELL_DATA` scalars.
    pub fn polydata(&self, title: &str) -> String {
        let mut s = String::with_capacity(64 * (self.points.len() + 1));
        header(&mut s, title, "POLYDATA");
        points(&mut s, self.points.iter().copied());
        lines(&mut s, &self.lines);
        self.data(&mut s, |_| 1);
        s
    }

    /// The polylines as a [`Mesh`] (for the VTK XML files): the lines,
    /// the point scalars, the line scalars as cell data.
    pub fn mesh(&self) -> Mesh {
        Mesh {
            points: self.points.clone(),
            lines: self.lines.clone(),
            point_data: self
                .point_scalars
                .iter()
                .map(|(name, v)| Array::scalar(name, v.iter().copied()))
                .collect(),
            cell_data: self
                .line_scalars
                .iter()
                .map(|(name, v)| Array::scalar(name, v.iter().copied()))
                .collect(),
            ..Mesh::default()
        }
    }
}

/// A [`Mesh`] as a legacy UNSTRUCTURED_GRID (the cells of
/// [`super::vtk_xml`]'s `.vtu`): `POINTS`, `CELLS`, `CELL_TYPES`, then
/// `POINT_DATA` and `CELL_DATA` (scalars as `SCALARS`, 3-vectors as `VECTORS`).
pub fn unstructured(mesh: &Mesh, title: &str) -> String {
    let (cells, repeats) = unstructured_cells(mesh);
    let mut s = String::with_capacity(80 * (mesh.points.len() + cells.len() + 1));
    header(&mut s, title, "UNSTRUCTURED_GRID");
    points(&mut s, mesh.points.iter().copied());
    let size: usize = cells.iter().map(|(_, c)| c.len() + 1).sum();
    let _ = writeln!(s, "CELLS {} {size}", cells.len());
    for (_, c) in &cells {
        let _ = write!(s, "{}", c.len());
        for i in c {
            let _ = write!(s, " {i}");
        }
        s.push('\n');
    }
    let _ = writeln!(s, "CELL_TYPES {}", cells.len());
    for (t, _) in &cells {
        let _ = writeln!(s, "{t}");
    }
    let arrays = |s: &mut String, arrays: &[Array]| {
        for a in arrays {
            if a.components == 3 {
                let _ = writeln!(s, "VECTORS {} double", a.name);
                for v in a.values.chunks(3) {
                    let _ = writeln!(s, "{:e} {:e} {:e}", v[0], v[1], v[2]);
                }
            } else {
                scalars(s, &a.name, a.values.iter().copied());
            }
        }
    };
    if !mesh.point_data.is_empty() && !mesh.points.is_empty() {
        let _ = writeln!(s, "POINT_DATA {}", mesh.points.len());
        arrays(&mut s, &mesh.point_data);
    }
    if !mesh.cell_data.is_empty() && !cells.is_empty() {
        let _ = writeln!(s, "CELL_DATA {}", cells.len());
        let repeated: Vec<Array> = mesh
            .cell_data
            .iter()
            .map(|a| Array {
                values: repeat_tuples(a, &repeats),
                ..a.clone()
            })
            .collect();
        arrays(&mut s, &repeated);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polylines_count_points_lines_and_data() {
        let mut p = Polylines::default();
        p.push_line(&[[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]]);
        p.push_line(&[[0.0, 0.0, 1.0], [0.0, 1.0, 1.0]]);
        p.point_scalars
            .push(("phase".into(), vec![0.0, 0.1, 0.2, 0.3, 0.4]));
        p.line_scalars.push(("posture".into(), vec![0.0, 1.0]));
        let poly = p.polydata("a\ntitle");
        assert!(poly.starts_with("# vtk DataFile Version 3.0\na title\nASCII\nDATASET POLYDATA\n"));
        assert!(poly.contains("POINTS 5 double\n"));
        assert!(poly.contains("LINES 2 7\n3 0 1 2\n2 3 4\n"));
        assert!(poly.contains("POINT_DATA 5\nSCALARS phase double 1\n"));
        assert!(poly.contains("CELL_DATA 2\n"));
        let grid = unstructured(&p.mesh(), "t");
        assert!(grid.contains("CELLS 3 9\n2 0 1\n2 1 2\n2 3 4\nCELL_TYPES 3\n3\n3\n3\n"));
        assert!(grid.contains(
            "CELL_DATA 3\nSCALARS posture double 1\nLOOKUP_TABLE default\n0e0\n0e0\n1e0\n"
        ));
    }
}
