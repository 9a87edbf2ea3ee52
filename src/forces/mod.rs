//! Vertex forces. Each term lives in its own file and is summed here:
//! - `elastic`: area and perimeter elasticity, the passive energy e_VM;
//! - `nematic`: the active nematic stress σ = −ζQ;
//! - `polar`: constant self-propulsion α n̂ shared among a cell's vertices.
//!
//! The two shape terms act on vertex j of cell i only through ∇_j a_i and ∇_j p_i, so
//! each term contributes per-cell coefficients and one pass turns them into vertex
//! forces: f_j = Σ_i [ M_i ∇_j a_i − c_i ∇_j p_i ]. This module reads the tissue and
//! writes force buffers; it never moves vertices or changes topology.

pub mod elastic;
pub mod nematic;
pub mod polar;

use crate::params::ModelParams;
use crate::tissue::{trace_ring, CellShape, Junctions, Tissue, Vec2};

/// Per-cell coefficients of the shape forces: the force on vertex j of the cell is
/// M ∇_j a − c ∇_j p, with M symmetric (stored as xx, xy, yy).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ShapeCoefficients {
    pub area_xx: f64,
    pub area_xy: f64,
    pub area_yy: f64,
    pub perimeter: f64,
}

/// Scratch buffers of the force pass, kept apart from the tissue state.
#[derive(Debug, Clone, Default)]
pub struct ForceBuffers {
    /// Total force on each vertex.
    pub forces: Vec<Vec2>,
    /// Each cell's shape, as seen by the last force pass.
    pub shapes: Vec<CellShape>,
    /// Junctions (from, to) with from < to that were shorter than the candidate length.
    pub short_junctions: Vec<(u32, u32)>,
}

/// Computes all forces on all vertices into `out.forces`, records every cell's shape,
/// and lists the junctions shorter than `candidate_length` (T1 candidates).
pub fn compute_forces(tissue: &Tissue, params: &ModelParams, candidate_length: f64, out: &mut ForceBuffers) {
    out.forces.clear();
    out.forces.resize(tissue.positions.len(), Vec2::zeros());
    out.shapes.resize(tissue.rings.len(), CellShape::default());
    out.short_junctions.clear();
    let elastic = elastic::Elastic::from(params);
    let mut junctions = Junctions::new();
    let forces = &mut out.forces;
    let short = &mut out.short_junctions;
    for (cell, ring) in tissue.rings.iter().enumerate() {
        let vs = ring.as_slice();
        let shape = trace_ring(
            &tissue.bbox,
            &tissue.positions,
            vs,
            &mut junctions,
            |from, to, length| {
                if length < candidate_length && from < to {
                    short.push((from, to));
                }
            },
        );
        out.shapes[cell] = shape;
        let mut c = ShapeCoefficients::default();
        elastic.add_coefficients(&shape, &mut c);
        nematic::add_coefficients(tissue.activity[cell], &shape, &mut c);
        scatter_shape_forces(vs, &junctions, &c, forces);
    }
    polar::add_forces(tissue, forces);
}

/// f_j += M ∇_j a − c ∇_j p for every vertex j of one cell, where (junction k from
/// vertex k to k+1, e_k its vector) ∇_j a = ½ (e_{j−1} + e_j)^⊥ with (x, y)^⊥ = (y, −x),
/// and ∇_j p = t̂_{j−1} − t̂_j.
#[inline(always)]
fn scatter_shape_forces(vs: &[u32], j: &Junctions, c: &ShapeCoefficients, forces: &mut [Vec2]) {
    let n = vs.len();
    let mut km = n - 1;
    for k in 0..n {
        let (e0, e1) = (j.edge[km], j.edge[k]);
        let s = e0 + e1;
        let (gax, gay) = (0.5 * s.y, -0.5 * s.x);
        let gp = e0 * j.inv_length[km] - e1 * j.inv_length[k];
        let f = Vec2::new(
            c.area_xx * gax + c.area_xy * gay - c.perimeter * gp.x,
            c.area_xy * gax + c.area_yy * gay - c.perimeter * gp.y,
        );
        forces[vs[k] as usize] += f;
        km = k;
    }
}

#[cfg(test)]
pub(crate) mod testing {
    //! Shared helpers for force tests.
    use crate::tissue::{LatticeSpec, Tissue};
    use rand::SeedableRng;
    use rand_pcg::Pcg64;

    /// A small lattice with strongly perturbed vertices (still valid polygons).
    pub fn rough_tissue(seed: u64) -> Tissue {
        let mut rng = Pcg64::seed_from_u64(seed);
        LatticeSpec {
            perturbation: 0.2,
            ..LatticeSpec::new(6, 6)
        }
        .build(&mut rng)
        .unwrap()
    }
}
