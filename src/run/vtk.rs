//! ParaView export: a run's recorded tissue states as VTK XML PolyData (`.vtp`, one
//! polygon per cell) and a `.pvd` collection that orders them in time, the way
//! VMToolkit's and Chaste's outputs open in ParaView.
//!
//! Each cell is written with its own copy of its vertices, unwrapped around its first
//! one (the minimum image, as the simulator sees it), so a cell on the periodic edge is
//! drawn whole, reaching out of the box; the point array `vertex` gives each point's
//! vertex index in the tissue, to merge the copies. Cell data: `type` (0 = the ζ_e
//! population), `zeta`, `area`, `perimeter`, `director` (the principal axis of Q as a
//! unit vector, for glyphs) and `q_magnitude`.

use super::{RunRecord, TissueState};
use crate::error::{Error, Result};
use crate::tissue::{cell_shape, Tissue};
use std::path::{Path, PathBuf};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataArray, DataSet, ElementType, IOBuffer, PolyDataPiece, Version, VertexNumbers,
    Vtk,
};

fn vtk_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::BadData {
        path: path.into(),
        message: format!("VTK: {e}"),
    }
}

/// The tissue as VTK PolyData.
pub fn poly_data(tissue: &Tissue, title: &str) -> Vtk {
    let n = tissue.n_cells();
    let (mut points, mut vertex, mut connectivity, mut offsets) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut area, mut perimeter, mut director, mut q) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for c in 0..n {
        for (r, &v) in tissue.cell_polygon(c).iter().zip(tissue.cell_vertices(c)) {
            connectivity.push((points.len() / 3) as u64);
            points.extend([r.x, r.y, 0.0]);
            vertex.push(v);
        }
        offsets.push(connectivity.len() as u64);
        let s = cell_shape(tissue, c);
        let phi = s.director_angle();
        area.push(s.area);
        perimeter.push(s.perimeter);
        director.extend([phi.cos(), phi.sin(), 0.0]);
        q.push(s.q_magnitude());
    }
    let scalars = |name: &str, data: IOBuffer| Attribute::DataArray(DataArray::scalars(name, 1).with_data(data));
    let cell = vec![
        scalars(
            "type",
            tissue
                .cell_types()
                .iter()
                .map(|k| k.0 as i32)
                .collect::<Vec<_>>()
                .into(),
        ),
        scalars("zeta", tissue.activities().to_vec().into()),
        scalars("area", area.into()),
        scalars("perimeter", perimeter.into()),
        Attribute::DataArray(DataArray {
            name: "director".into(),
            elem: ElementType::Vectors,
            data: director.into(),
        }),
        scalars("q_magnitude", q.into()),
    ];
    Vtk {
        version: Version::new(),
        title: title.into(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(PolyDataPiece {
            points: points.into(),
            verts: None,
            lines: None,
            polys: Some(VertexNumbers::XML { connectivity, offsets }),
            strips: None,
            data: Attributes {
                point: vec![scalars("vertex", vertex.into())],
                cell,
            },
        }),
    }
}

/// Writes the tissue as `path` (a `.vtp`).
pub fn write_vtp(tissue: &Tissue, title: &str, path: &Path) -> Result<()> {
    let mut bytes = Vec::new();
    poly_data(tissue, title)
        .write_xml(&mut bytes)
        .map_err(|e| vtk_error(path, e))?;
    super::write_atomic(path, &bytes)
}

/// The states a finished run recorded, in time order: (file stem, state file). With
/// snapshots (`snapshot_every`), they and the final state if it is later; else the
/// initial and final states.
fn recorded_states(record: &RunRecord) -> Vec<(String, String)> {
    let snapshots = record.snapshot_files();
    let mut states: Vec<(String, String)> = if snapshots.is_empty() {
        vec![("initial".into(), "initial_state.json".into())]
    } else {
        snapshots
            .iter()
            .map(|f| {
                let stem = Path::new(f)
                    .file_stem()
                    .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
                (stem, f.to_string())
            })
            .collect()
    };
    let last_snapshot_step = (snapshots.len().checked_sub(1))
        .zip(record.config.snapshot_steps())
        .map(|(i, k)| i as u64 * k);
    if last_snapshot_step.is_none_or(|s| s < record.steps) {
        states.push(("final".into(), "final_state.json".into()));
    }
    states
}

/// Exports the finished run in `run_dir` into `out` (created): one `.vtp` per recorded
/// state (`initial.vtp` and `final.vtp`, or with snapshots `state_NNNNN.vtp` and, if
/// later than the last, `final.vtp`) and `run.pvd` (their times). Refuses a directory
/// that is not a finished run, and an `out` that already holds an export. Returns the
/// files written.
pub fn export_run(run_dir: &Path, out: &Path) -> Result<Vec<PathBuf>> {
    let record_path = run_dir.join("run.json");
    if !record_path.is_file() {
        return Err(Error::invalid(
            "RUN_DIR",
            if run_dir.exists() {
                format!("{} is not a finished run (no run.json)", run_dir.display())
            } else {
                format!("{} does not exist", run_dir.display())
            },
        ));
    }
    let text = std::fs::read_to_string(&record_path).map_err(|e| Error::io(&record_path, e))?;
    let record: RunRecord = serde_json::from_str(&text).map_err(|e| Error::BadData {
        path: record_path.clone(),
        message: format!("not a run record: {e}"),
    })?;
    let pvd = out.join("run.pvd");
    if pvd.exists() {
        return Err(Error::invalid(
            "--out",
            format!(
                "{} already holds an export ({}); choose another",
                out.display(),
                pvd.display()
            ),
        ));
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let mut written = Vec::new();
    let mut entries = String::new();
    for (stem, file) in recorded_states(&record) {
        let path = run_dir.join(&file);
        let state = TissueState::load(&path)?;
        let tissue = state.to_tissue().map_err(|e| Error::BadData {
            path: path.clone(),
            message: e.to_string(),
        })?;
        let vtp = out.join(format!("{stem}.vtp"));
        write_vtp(&tissue, &format!("cellsort {stem} state, t = {}", state.time), &vtp)?;
        entries += &format!(
            "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{stem}.vtp\"/>\n",
            state.time
        );
        written.push(vtp);
    }
    let text = format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  \
         <Collection>\n{entries}  </Collection>\n</VTKFile>\n"
    );
    super::write_atomic(&pvd, text.as_bytes())?;
    written.push(pvd);
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tissue::LatticeSpec;
    use rand::SeedableRng;
    use rand_pcg::Pcg64;

    /// The shoelace area of polygon `k` of a read-back piece.
    fn areas(piece: &PolyDataPiece) -> Vec<f64> {
        let points: Vec<f64> = piece.points.clone().cast_into().unwrap();
        let Some(VertexNumbers::XML { connectivity, offsets }) = &piece.polys else {
            panic!("polygons as XML offsets");
        };
        let mut start = 0;
        offsets
            .iter()
            .map(|&end| {
                let ids = &connectivity[start as usize..end as usize];
                start = end;
                let p = |i: usize| (points[3 * ids[i] as usize], points[3 * ids[i] as usize + 1]);
                (0..ids.len())
                    .map(|i| {
                        let ((x0, y0), (x1, y1)) = (p(i), p((i + 1) % ids.len()));
                        x0 * y1 - x1 * y0
                    })
                    .sum::<f64>()
                    / 2.0
            })
            .collect()
    }

    #[test]
    fn a_written_tissue_parses_back_with_its_cells_and_their_areas() {
        let mut rng = Pcg64::seed_from_u64(5);
        // A perturbed lattice: cells on the periodic edge must come back whole.
        let t = LatticeSpec::new(6, 4).build(&mut rng).unwrap();
        let dir = std::env::temp_dir().join(format!("cellsort-vtk-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.vtp");
        write_vtp(&t, "test", &path).unwrap();
        let back = Vtk::import(&path).unwrap();
        let DataSet::PolyData { pieces, .. } = back.data else {
            panic!("PolyData");
        };
        let vtkio::model::Piece::Inline(piece) = &pieces[0] else {
            panic!("an inline piece");
        };
        let a = areas(piece);
        assert_eq!(a.len(), t.n_cells());
        for (c, &area) in a.iter().enumerate() {
            let expected = cell_shape(&t, c).area;
            assert!((area - expected).abs() < 1e-9, "cell {c}: {area} vs {expected}");
        }
        let names: Vec<String> = piece
            .data
            .cell
            .iter()
            .map(|a| match a {
                Attribute::DataArray(d) => d.name.clone(),
                Attribute::Field { name, .. } => name.clone(),
            })
            .collect();
        assert_eq!(names, ["type", "zeta", "area", "perimeter", "director", "q_magnitude"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
