//! ParaView output: the particles as VTK XML PolyData (`vtk/particles_NNNNNN.vtp`, raw binary
//! appended data) and a `particles.pvd` time series that ParaView opens as one animated dataset.
//!
//! A small writer of our own: the XML PolyData layout is a page of the VTK file-format document,
//! and `vtkio` (the Rust crate for it) has had no release since 2021 and writes no `.pvd`.

use crate::case::Case;
use crate::output::write_atomic;
use crate::sph::{Real, Solver, WallStress};
use anyhow::Context;
use glam::{DMat2, DVec2};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The particle kinds of the `kind` array.
pub const KIND_FLUID: i32 = 0;
pub const KIND_WALL: i32 = 1;
/// A wall mirror or an axis ghost: an image the solver builds from a fluid particle.
pub const KIND_IMAGE: i32 = 2;

/// Writes one `.vtp` file per call and keeps `particles.pvd` listing all of them.
pub struct VtkWriter {
    out: PathBuf,
    /// (time, path relative to `out`) of every file written.
    series: Vec<(Real, String)>,
}

/// One particle's values, in the order of [`ARRAYS`].
struct Row {
    x: DVec2,
    v: DVec2,
    p: Real,
    rho: Real,
    tau: DMat2,
    tau_extra: Real,
    kind: i32,
}

impl VtkWriter {
    pub fn new(out: &Path) -> anyhow::Result<Self> {
        let dir = out.join("vtk");
        std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
        Ok(Self { out: out.to_path_buf(), series: Vec::new() })
    }

    /// A writer that continues the series `particles.pvd` lists up to `time` (a resumed run).
    pub fn resume(out: &Path, series: Vec<(Real, String)>) -> anyhow::Result<Self> {
        let mut w = Self::new(out)?;
        w.series = series;
        Ok(w)
    }

    pub fn series(&self) -> &[(Real, String)] {
        &self.series
    }

    /// The solver's particles now: fluid, wall dummies, and the images (mirrors, axis ghosts).
    pub fn write(&mut self, solver: &Solver, case: &Case) -> anyhow::Result<()> {
        let rows = rows(solver);
        let name = format!("vtk/particles_{:06}.vtp", self.series.len());
        let axisymmetric = solver.params.axisymmetry.is_some();
        let bytes = polydata(&rows, solver.time, axisymmetric, case.name());
        write_atomic(&self.out.join(&name), &bytes)?;
        self.series.push((solver.time, name));
        write_atomic(&self.out.join("particles.pvd"), collection(&self.series).as_bytes())
    }
}

fn rows(solver: &Solver) -> Vec<Row> {
    let s = &solver.state;
    let params = &solver.params;
    let mut rows: Vec<Row> = (0..s.len())
        .map(|i| Row {
            x: s.x[i],
            v: s.v[i],
            p: solver.pressure(i),
            rho: s.rho[i],
            tau: s.tau[i],
            tau_extra: s.tau_extra[i],
            kind: KIND_FLUID,
        })
        .collect();
    let rho0 = params.eos.rho0;
    let mut dummy = 0;
    for wall in &params.walls {
        for &x in &wall.particles {
            // The Shepard wall stress (S13) is gathered afresh each step and not kept.
            let (tau, tau_extra) = match params.wall_stress {
                WallStress::Constitutive => (s.wall_tau[dummy], s.wall_tau_extra[dummy]),
                WallStress::Shepard => (DMat2::from_cols_array(&[Real::NAN; 4]), Real::NAN),
            };
            let p = params.eos.pressure(rho0);
            rows.push(Row { x, v: wall.velocity, p, rho: rho0, tau, tau_extra, kind: KIND_WALL });
            dummy += 1;
        }
    }
    for m in solver.mirrors() {
        let p = params.eos.pressure(m.rho);
        rows.push(Row { x: m.x, v: m.v, p, rho: m.rho, tau: m.tau, tau_extra: Real::NAN, kind: KIND_IMAGE });
    }
    rows
}

/// The point arrays: name, components, value of a row.
type Array = (&'static str, usize, fn(&Row) -> [Real; 3]);
const ARRAYS: [Array; 8] = [
    ("velocity", 3, |r| [r.v.x, r.v.y, 0.0]),
    ("p", 1, |r| [r.p, 0.0, 0.0]),
    ("rho", 1, |r| [r.rho, 0.0, 0.0]),
    ("tau_xx", 1, |r| [r.tau.x_axis.x, 0.0, 0.0]),
    ("tau_xy", 1, |r| [r.tau.y_axis.x, 0.0, 0.0]),
    ("tau_yy", 1, |r| [r.tau.y_axis.y, 0.0, 0.0]),
    // τ_θθ of an axisymmetric run, named tau_zz in a planar one (the out-of-plane component).
    ("tau_tt", 1, |r| [r.tau_extra, 0.0, 0.0]),
    ("tr_tau", 1, |r| {
        [r.tau.x_axis.x + r.tau.y_axis.y + if r.tau_extra.is_nan() { 0.0 } else { r.tau_extra }, 0.0, 0.0]
    }),
];

/// A `.vtp` file: XML header with every array as raw appended data (UInt64 byte counts, little-endian).
fn polydata(rows: &[Row], time: Real, axisymmetric: bool, case_name: &str) -> Vec<u8> {
    let n = rows.len();
    let mut blocks: Vec<Vec<u8>> = Vec::new();
    let mut xml = String::new();
    let mut offset = 0usize;
    let mut array = |xml: &mut String, blocks: &mut Vec<Vec<u8>>, head: String, data: Vec<u8>| {
        let _ = writeln!(xml, "{head} format=\"appended\" offset=\"{offset}\"/>");
        offset += 8 + data.len();
        blocks.push(data);
    };
    let f64s =
        |values: &mut dyn Iterator<Item = Real>| values.flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>();
    let _ = writeln!(xml, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        xml,
        "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    );
    let _ = writeln!(xml, "<PolyData>");
    let _ = writeln!(xml, "<FieldData>");
    let _ = writeln!(
        xml,
        "<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{time:e}</DataArray>"
    );
    let _ = writeln!(xml, "</FieldData>");
    let _ = writeln!(
        xml,
        "<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    let _ = writeln!(xml, "<!-- {} -->", case_name.replace("--", "-"));
    let _ = writeln!(xml, "<PointData Scalars=\"p\" Vectors=\"velocity\">");
    for (name, components, value) in ARRAYS {
        let name = if name == "tau_tt" && !axisymmetric { "tau_zz" } else { name };
        let head = format!("<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{components}\"");
        let data = f64s(&mut rows.iter().flat_map(|r| value(r).into_iter().take(components)));
        array(&mut xml, &mut blocks, head, data);
    }
    let kinds: Vec<u8> = rows.iter().flat_map(|r| r.kind.to_le_bytes()).collect();
    array(
        &mut xml,
        &mut blocks,
        "<DataArray type=\"Int32\" Name=\"kind\" NumberOfComponents=\"1\"".into(),
        kinds,
    );
    if axisymmetric {
        // The meridian plane's coordinates: r = x, z = y for the drop (axis x = 0); r = y, z = x for the pipe.
        for (name, pick) in [("r", 0usize), ("z", 1usize)] {
            let head = format!("<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"1\"");
            let data = f64s(&mut rows.iter().map(|r| r.x.to_array()[pick]));
            array(&mut xml, &mut blocks, head, data);
        }
    }
    let _ = writeln!(xml, "</PointData>");
    let _ = writeln!(xml, "<Points>");
    let points = f64s(&mut rows.iter().flat_map(|r| [r.x.x, r.x.y, 0.0]));
    array(&mut xml, &mut blocks, "<DataArray type=\"Float64\" NumberOfComponents=\"3\"".into(), points);
    let _ = writeln!(xml, "</Points>");
    let _ = writeln!(xml, "<Verts>");
    let ids: Vec<u8> = (0..n as i64).flat_map(|i| i.to_le_bytes()).collect();
    let ends: Vec<u8> = (1..=n as i64).flat_map(|i| i.to_le_bytes()).collect();
    array(&mut xml, &mut blocks, "<DataArray type=\"Int64\" Name=\"connectivity\"".into(), ids);
    array(&mut xml, &mut blocks, "<DataArray type=\"Int64\" Name=\"offsets\"".into(), ends);
    let _ = writeln!(xml, "</Verts>");
    let _ = writeln!(xml, "</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">");
    let mut bytes = xml.into_bytes();
    bytes.push(b'_');
    for b in blocks {
        bytes.extend_from_slice(&(b.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&b);
    }
    bytes.extend_from_slice(b"\n</AppendedData>\n</VTKFile>\n");
    bytes
}

/// `particles.pvd`: the files with their times.
fn collection(series: &[(Real, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (t, file) in series {
        let _ = writeln!(s, "<DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{file}\"/>");
    }
    s + "</Collection>\n</VTKFile>\n"
}
