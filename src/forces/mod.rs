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

use crate::lanes::{F64x8, Lanes};
use crate::params::ModelParams;
use crate::tissue::{trace_cells, Junctions, Tissue, Vec2};

/// Per-cell coefficients of the shape forces: the force on vertex j of the cell is
/// M ∇_j a − c ∇_j p, with M symmetric (stored as xx, xy, yy). One value per lane.
#[derive(Debug, Clone, Copy)]
pub struct ShapeCoefficients<L> {
    pub area_xx: L,
    pub area_xy: L,
    pub area_yy: L,
    pub perimeter: L,
}

impl<L: Lanes> ShapeCoefficients<L> {
    fn zero() -> Self {
        let z = L::splat(0.0);
        ShapeCoefficients {
            area_xx: z,
            area_xy: z,
            area_yy: z,
            perimeter: z,
        }
    }
}

/// Scratch buffers of the force pass, kept apart from the tissue state.
#[derive(Debug, Clone, Default)]
pub struct ForceBuffers {
    /// Total force on each vertex.
    pub forces: Vec<Vec2>,
    /// Junctions (from, to) with from < to that were shorter than the candidate length.
    pub short_junctions: Vec<[u32; 2]>,
}

/// The batch width of the force pass.
type Batch = F64x8;

/// Computes all forces on all vertices into `out.forces` and lists the junctions
/// shorter than `candidate_length` (T1 candidates).
pub fn compute_forces(tissue: &Tissue, params: &ModelParams, candidate_length: f64, out: &mut ForceBuffers) {
    compute_forces_in::<Batch>(tissue, params, candidate_length, out)
}

/// The force pass, `L::WIDTH` cells at a time.
pub(crate) fn compute_forces_in<L: Lanes>(
    tissue: &Tissue,
    params: &ModelParams,
    candidate_length: f64,
    out: &mut ForceBuffers,
) {
    out.forces.clear();
    out.forces.resize(tissue.positions.len(), Vec2::zeros());
    out.short_junctions.clear();
    let elastic = elastic::Elastic::from(params);
    let mut junctions = Junctions::<L>::new();
    let mut fx = [[0.0; 8]; crate::tissue::MAX_SIDES];
    let mut fy = fx;
    let forces = &mut out.forces;
    let short = &mut out.short_junctions;
    for (batch, rings) in tissue.rings.chunks(L::WIDTH).enumerate() {
        let first = batch * L::WIDTH;
        let cells = tissue.cells(first, rings.len());
        let sides = L::max_sides(cells);
        let shapes = trace_cells(
            &tissue.bbox,
            &tissue.positions,
            cells,
            sides,
            &mut junctions,
            candidate_length,
            short,
        );
        let mut c = ShapeCoefficients::zero();
        elastic.add_coefficients(&shapes, &mut c);
        nematic::add_coefficients(L::load(&tissue.activity[first..]), &shapes, &mut c);
        shape_forces(cells, sides, &junctions, &c, &mut fx, &mut fy);
        // Cells in order, so that each vertex sums its cells' forces in a fixed order.
        // Every lane runs to the batch's most sides (a padded slot adds a zero force
        // to the cell's first vertex), so the loop length does not depend on the cell.
        for i in 0..rings.len() {
            for k in 0..sides {
                forces[L::slot(cells, k, i) as usize] += Vec2::new(fx[k][i], fy[k][i]);
            }
        }
    }
    polar::add_forces(tissue, forces);
}

/// The force M ∇_k a − c ∇_k p on vertex k of each cell of a batch, where (junction k
/// from vertex k to k+1, e_k its vector) ∇_k a = ½ (e_{k−1} + e_k)^⊥ with
/// (x, y)^⊥ = (y, −x), and ∇_k p = t̂_{k−1} − t̂_k.
#[inline(always)]
fn shape_forces<L: Lanes>(
    cells: crate::tissue::Cells,
    sides: usize,
    j: &Junctions<L>,
    c: &ShapeCoefficients<L>,
    fx: &mut [[f64; 8]],
    fy: &mut [[f64; 8]],
) {
    let (half, minus_half, zero) = (L::splat(0.5), L::splat(-0.5), L::splat(0.0));
    let counts = L::side_counts(cells);
    let [mut e0x, mut e0y, mut i0] = j.closing;
    for k in 0..sides {
        let real = L::has_side(counts, k);
        let (e1x, e1y, i1) = (j.dx[k], j.dy[k], j.inv_length[k]);
        let (sx, sy) = (e0x + e1x, e0y + e1y);
        let (gax, gay) = (half * sy, minus_half * sx);
        let (gpx, gpy) = (e0x * i0 - e1x * i1, e0y * i0 - e1y * i1);
        L::select(real, c.area_xx * gax + c.area_xy * gay - c.perimeter * gpx, zero).store(&mut fx[k]);
        L::select(real, c.area_xy * gax + c.area_yy * gay - c.perimeter * gpy, zero).store(&mut fy[k]);
        (e0x, e0y, i0) = (e1x, e1y, i1);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forces::testing::rough_tissue;
    use crate::tissue::CellType;

    #[test]
    fn batched_pass_is_bit_identical_to_one_cell_at_a_time() {
        // 36 cells: four full batches of eight and a partial one of four.
        let mut t = rough_tissue(21);
        for c in 0..t.n_cells() {
            t.set_cell(c, CellType((c % 2) as u8), if c % 2 == 0 { 0.1 } else { -0.4 });
        }
        t.set_polarity(3, 0.02, 1.0);
        // Unequal side counts in a batch, so that padded slots are exercised.
        let vs = t.cell_vertices(9).to_vec();
        t.t1(vs[0], vs[1], 0.011).unwrap();
        let params = ModelParams::default();
        let (mut one, mut eight) = (ForceBuffers::default(), ForceBuffers::default());
        compute_forces_in::<f64>(&t, &params, 0.5, &mut one);
        compute_forces_in::<F64x8>(&t, &params, 0.5, &mut eight);
        let bits = |v: &[Vec2]| {
            v.iter()
                .flat_map(|r| [r.x.to_bits(), r.y.to_bits()])
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&one.forces), bits(&eight.forces));
        assert!(!one.short_junctions.is_empty());
        let (mut a, mut b) = (one.short_junctions.clone(), eight.short_junctions.clone());
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b);
    }
}
