//! VTK XML files (docs/formats.md#vtk-xml): PolyData (`.vtp`),
//! UnstructuredGrid (`.vtu`), StructuredGrid (`.vts`), and the collections
//! that tie pieces together, MultiBlock (`.vtm`) and ParaView Data (`.pvd`,
//! a time series).
//!
//! # Why by hand
//!
//! The one Rust crate for VTK files, `vtkio`, was weighed: its last stable
//! release (0.6) is from 2021 and its 0.7 line has been a release candidate
//! since; it writes no `.pvd` or `.vtm` collection (the two files a time
//! series and a set of planes need), and by default it pulls in compression
//! crates with C libraries (`xz2`). What wingbeat writes is a handful of
//! elements — points, cells, named `Float64` arrays — so this module writes
//! them directly, and the tests read every file back with VTK's own readers
//! (ParaView's), PyVista and meshio.
//!
//! # Encoding
//!
//! ASCII (`format="ascii"`), the encoding every reader accepts: VTK and
//! ParaView, PyVista, meshio (which reads `.vtu` only), and a text editor.
//! Numbers are Rust's shortest round-trip form (`1.25e-3`), so a file
//! carries the stored numbers exactly; non-finite values never occur (the
//! wake stops with an error before one could be written).
//!
//! # Cells
//!
//! A [`Mesh`] holds vertices, polylines and polygons. As `.vtp` they are
//! `Verts`, `Lines` and `Polys`; as `.vtu` they are `VTK_VERTEX` (1),
//! two-point `VTK_LINE` (3) pieces of each polyline (meshio has no
//! poly-line cell) and `VTK_QUAD` (9) or `VTK_POLYGON` (7), cell data
//! repeated on every piece of a polyline.

use std::fmt::Write;

use crate::model::geometry::Point;

/// A named array of `Float64` values, `components` per point or cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Array {
    /// Name (with its unit suffix).
    pub name: String,
    /// Values per tuple (1 scalar, 3 vector).
    pub components: usize,
    /// The values, tuple-major.
    pub values: Vec<f64>,
}

impl Array {
    /// A scalar array.
    pub fn scalar(name: &str, values: impl IntoIterator<Item = f64>) -> Array {
        Array {
            name: name.to_string(),
            components: 1,
            values: values.into_iter().collect(),
        }
    }

    /// A 3-vector array.
    pub fn vector(name: &str, values: impl IntoIterator<Item = Point>) -> Array {
        Array {
            name: name.to_string(),
            components: 3,
            values: values.into_iter().flatten().collect(),
        }
    }

    fn tuples(&self) -> usize {
        self.values.len() / self.components.max(1)
    }

    /// Appends `<DataArray>` with the values, ten a line.
    fn write(&self, s: &mut String) {
        let _ = writeln!(
            s,
            r#"<DataArray type="Float64" Name="{}" NumberOfComponents="{}" format="ascii">"#,
            escape(&self.name),
            self.components
        );
        numbers(s, self.values.iter().copied());
        s.push_str("</DataArray>\n");
    }
}

/// Points with vertices, polylines and polygons, and data on them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Every point (m).
    pub points: Vec<Point>,
    /// Vertex cells (one point each).
    pub verts: Vec<usize>,
    /// Polylines through point indices.
    pub lines: Vec<Vec<usize>>,
    /// Polygons (quads for the wake surface).
    pub polys: Vec<Vec<usize>>,
    /// One tuple per point.
    pub point_data: Vec<Array>,
    /// One tuple per cell: vertices, then polylines, then polygons.
    pub cell_data: Vec<Array>,
    /// Whole-dataset values (`TimeValue` of a series frame).
    pub field_data: Vec<Array>,
}

/// The cells of a [`Mesh`] as an unstructured grid: VTK cell type, points.
pub(crate) fn unstructured_cells(mesh: &Mesh) -> (Vec<(u8, Vec<usize>)>, Vec<usize>) {
    let mut cells = Vec::new();
    // For each cell of the mesh (verts, lines, polys), how many cells here.
    let mut repeats = Vec::new();
    for &v in &mesh.verts {
        cells.push((1, vec![v]));
        repeats.push(1);
    }
    for l in &mesh.lines {
        let pieces: Vec<(u8, Vec<usize>)> = l.windows(2).map(|w| (3, w.to_vec())).collect();
        repeats.push(pieces.len());
        cells.extend(pieces);
    }
    for p in &mesh.polys {
        cells.push((if p.len() == 4 { 9 } else { 7 }, p.clone()));
        repeats.push(1);
    }
    (cells, repeats)
}

impl Mesh {
    /// The number of cells of the `.vtp` form (vertices, lines, polygons).
    pub fn cells(&self) -> usize {
        self.verts.len() + self.lines.len() + self.polys.len()
    }

    /// VTK XML PolyData (`.vtp`).
    pub fn vtp(&self) -> String {
        let mut s = String::with_capacity(100 * (self.points.len() + self.cells() + 1));
        open(&mut s, "PolyData");
        self.field(&mut s);
        let _ = writeln!(
            s,
            r#"<Piece NumberOfPoints="{}" NumberOfVerts="{}" NumberOfLines="{}" NumberOfStrips="0" NumberOfPolys="{}">"#,
            self.points.len(),
            self.verts.len(),
            self.lines.len(),
            self.polys.len()
        );
        self.data(&mut s, &self.cell_data);
        points(&mut s, &self.points);
        let singles: Vec<Vec<usize>> = self.verts.iter().map(|&v| vec![v]).collect();
        for (tag, cells) in [
            ("Verts", &singles),
            ("Lines", &self.lines),
            ("Polys", &self.polys),
        ] {
            let _ = writeln!(s, "<{tag}>");
            connectivity(&mut s, cells.iter().map(Vec::as_slice));
            let _ = writeln!(s, "</{tag}>");
        }
        close(&mut s, "PolyData");
        s
    }

    /// VTK XML UnstructuredGrid (`.vtu`): the cells of the module docs.
    pub fn vtu(&self) -> String {
        let (cells, repeats) = unstructured_cells(self);
        let cell_data: Vec<Array> = self
            .cell_data
            .iter()
            .map(|a| Array {
                name: a.name.clone(),
                components: a.components,
                values: repeat_tuples(a, &repeats),
            })
            .collect();
        let mut s = String::with_capacity(100 * (self.points.len() + cells.len() + 1));
        open(&mut s, "UnstructuredGrid");
        self.field(&mut s);
        let _ = writeln!(
            s,
            r#"<Piece NumberOfPoints="{}" NumberOfCells="{}">"#,
            self.points.len(),
            cells.len()
        );
        self.data(&mut s, &cell_data);
        points(&mut s, &self.points);
        s.push_str("<Cells>\n");
        connectivity(&mut s, cells.iter().map(|(_, c)| c.as_slice()));
        s.push_str(r#"<DataArray type="UInt8" Name="types" format="ascii">"#);
        s.push('\n');
        let types: Vec<String> = cells.iter().map(|(t, _)| t.to_string()).collect();
        lines_of(&mut s, &types);
        s.push_str("</DataArray>\n</Cells>\n");
        close(&mut s, "UnstructuredGrid");
        s
    }

    fn field(&self, s: &mut String) {
        if self.field_data.is_empty() {
            return;
        }
        s.push_str("<FieldData>\n");
        for a in &self.field_data {
            let _ = writeln!(
                s,
                r#"<DataArray type="Float64" Name="{}" NumberOfTuples="{}" NumberOfComponents="{}" format="ascii">"#,
                escape(&a.name),
                a.tuples(),
                a.components
            );
            numbers(s, a.values.iter().copied());
            s.push_str("</DataArray>\n");
        }
        s.push_str("</FieldData>\n");
    }

    fn data(&self, s: &mut String, cell_data: &[Array]) {
        point_and_cell_data(s, &self.point_data, cell_data);
    }
}

/// Each tuple of `a` repeated `repeats[i]` times.
pub(crate) fn repeat_tuples(a: &Array, repeats: &[usize]) -> Vec<f64> {
    let c = a.components.max(1);
    a.values
        .chunks(c)
        .zip(repeats)
        .flat_map(|(t, &n)| std::iter::repeat_n(t, n).flatten().copied())
        .collect()
}

/// A structured grid of `dims` = (ni, nj, nk) points, i fastest
/// (`.vts`): a field plane is (1, ny, nz).
#[derive(Debug, Clone, PartialEq)]
pub struct StructuredGrid {
    /// Points along i, j, k.
    pub dims: [usize; 3],
    /// The points, i fastest, then j, then k (m).
    pub points: Vec<Point>,
    /// One tuple per point.
    pub point_data: Vec<Array>,
    /// Whole-dataset values.
    pub field_data: Vec<Array>,
}

impl StructuredGrid {
    /// VTK XML StructuredGrid (`.vts`).
    pub fn vts(&self) -> String {
        let [ni, nj, nk] = self.dims;
        let extent = format!("0 {} 0 {} 0 {}", ni - 1, nj - 1, nk - 1);
        let mut s = String::with_capacity(100 * (self.points.len() + 1));
        let _ = writeln!(
            s,
            r#"<?xml version="1.0"?>
<VTKFile type="StructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
<StructuredGrid WholeExtent="{extent}">"#
        );
        Mesh {
            field_data: self.field_data.clone(),
            ..Mesh::default()
        }
        .field(&mut s);
        let _ = writeln!(s, r#"<Piece Extent="{extent}">"#);
        point_and_cell_data(&mut s, &self.point_data, &[]);
        points(&mut s, &self.points);
        close(&mut s, "StructuredGrid");
        s
    }
}

/// One piece of a collection: its file (relative to the collection's
/// directory of pieces), its bytes, and what the collection says of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// File name inside the directory of pieces.
    pub file: String,
    /// Its contents.
    pub bytes: Vec<u8>,
    /// The block's name in a `.vtm`.
    pub name: String,
    /// Its time (s) in a `.pvd`.
    pub time_s: f64,
}

/// Which collection a set of pieces forms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CollectionKind {
    /// ParaView Data (`.pvd`): one dataset per time step.
    Pvd,
    /// MultiBlock (`.vtm`): one block per piece.
    Vtm,
}

/// Pieces tied together by one index file (`.pvd` or `.vtm`) that names them
/// as `DIR/FILE`, `DIR` being the index file's name without its extension.
#[derive(Debug, Clone, PartialEq)]
pub struct Collection {
    /// `.pvd` or `.vtm`.
    pub kind: CollectionKind,
    /// The pieces, in order.
    pub pieces: Vec<Piece>,
}

impl Collection {
    /// The index file, naming each piece as `dir/FILE`.
    pub fn index(&self, dir: &str) -> Vec<u8> {
        let mut s = String::from("<?xml version=\"1.0\"?>\n");
        let path = |p: &Piece| escape(&format!("{dir}/{}", p.file));
        match self.kind {
            CollectionKind::Pvd => {
                s.push_str(
                    "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
                );
                for p in &self.pieces {
                    let _ = writeln!(
                        s,
                        r#"<DataSet timestep="{:e}" group="" part="0" file="{}"/>"#,
                        p.time_s,
                        path(p)
                    );
                }
                s.push_str("</Collection>\n</VTKFile>\n");
            }
            CollectionKind::Vtm => {
                s.push_str(
                    "<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" byte_order=\"LittleEndian\">\n<vtkMultiBlockDataSet>\n",
                );
                for (i, p) in self.pieces.iter().enumerate() {
                    let _ = writeln!(
                        s,
                        r#"<DataSet index="{i}" name="{}" file="{}"/>"#,
                        escape(&p.name),
                        path(p)
                    );
                }
                s.push_str("</vtkMultiBlockDataSet>\n</VTKFile>\n");
            }
        }
        s.into_bytes()
    }

    /// The index file's extension.
    pub fn extension(&self) -> &'static str {
        match self.kind {
            CollectionKind::Pvd => "pvd",
            CollectionKind::Vtm => "vtm",
        }
    }
}

fn open(s: &mut String, kind: &str) {
    let _ = writeln!(
        s,
        r#"<?xml version="1.0"?>
<VTKFile type="{kind}" version="1.0" byte_order="LittleEndian" header_type="UInt64">
<{kind}>"#
    );
}

fn close(s: &mut String, kind: &str) {
    let _ = writeln!(s, "</Piece>\n</{kind}>\n</VTKFile>");
}

fn point_and_cell_data(s: &mut String, point_data: &[Array], cell_data: &[Array]) {
    for (tag, arrays) in [("PointData", point_data), ("CellData", cell_data)] {
        if arrays.is_empty() {
            continue;
        }
        let _ = writeln!(s, "<{tag}>");
        for a in arrays {
            a.write(s);
        }
        let _ = writeln!(s, "</{tag}>");
    }
}

fn points(s: &mut String, points: &[Point]) {
    s.push_str("<Points>\n");
    Array::vector("Points", points.iter().copied()).write(s);
    s.push_str("</Points>\n");
}

/// `connectivity` and `offsets` arrays of cells given as point lists.
fn connectivity<'a>(s: &mut String, cells: impl Iterator<Item = &'a [usize]> + Clone) {
    let ids: Vec<String> = cells.clone().flatten().map(usize::to_string).collect();
    s.push_str("<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    lines_of(s, &ids);
    s.push_str("</DataArray>\n");
    let mut end = 0;
    let offsets: Vec<String> = cells
        .map(|c| {
            end += c.len();
            end.to_string()
        })
        .collect();
    s.push_str("<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    lines_of(s, &offsets);
    s.push_str("</DataArray>\n");
}

fn numbers(s: &mut String, values: impl Iterator<Item = f64>) {
    let text: Vec<String> = values.map(|v| format!("{v:e}")).collect();
    lines_of(s, &text);
}

/// Words ten to a line.
fn lines_of(s: &mut String, words: &[String]) {
    for chunk in words.chunks(10) {
        s.push_str(&chunk.join(" "));
        s.push('\n');
    }
}

/// Text for an XML attribute.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Mesh {
        Mesh {
            points: vec![[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
            verts: vec![0, 1, 2, 3],
            lines: vec![vec![0, 1, 2]],
            polys: vec![vec![0, 1, 2, 3]],
            point_data: vec![Array::scalar("phase", [0.0, 0.25, 0.5, 0.75])],
            cell_data: vec![Array::scalar("kind", [0.0, 0.0, 0.0, 0.0, 1.0, 2.0])],
            field_data: vec![Array::scalar("TimeValue", [0.5])],
        }
    }

    #[test]
    fn polydata_counts_and_offsets() {
        let vtp = square().vtp();
        assert!(vtp.contains(r#"NumberOfPoints="4" NumberOfVerts="4" NumberOfLines="1" NumberOfStrips="0" NumberOfPolys="1""#));
        assert!(vtp.contains("<Lines>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n0 1 2\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n3\n"));
        assert!(vtp.contains("Name=\"TimeValue\" NumberOfTuples=\"1\""));
    }

    #[test]
    fn unstructured_splits_polylines_and_repeats_their_cell_data() {
        let vtu = square().vtu();
        // 4 vertices, 2 line pieces, 1 quad.
        assert!(vtu.contains(r#"NumberOfCells="7""#));
        assert!(vtu.contains("Name=\"types\" format=\"ascii\">\n1 1 1 1 3 3 9\n"));
        assert!(vtu.contains("Name=\"kind\" NumberOfComponents=\"1\" format=\"ascii\">\n0e0 0e0 0e0 0e0 1e0 1e0 2e0\n"));
    }

    #[test]
    fn collections_name_their_pieces_under_the_index_files_stem() {
        let c = Collection {
            kind: CollectionKind::Pvd,
            pieces: vec![Piece {
                file: "frame-0000.vtp".into(),
                bytes: Vec::new(),
                name: "t".into(),
                time_s: 0.025,
            }],
        };
        let text = String::from_utf8(c.index("wake & series")).unwrap();
        assert!(text.contains(r#"<DataSet timestep="2.5e-2" group="" part="0" file="wake &amp; series/frame-0000.vtp"/>"#));
    }
}
