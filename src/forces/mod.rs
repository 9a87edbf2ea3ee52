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
use crate::tissue::{slot_buffer_len, slot_index, trace_cells, Cells, Junctions, Shapes, Tissue, Vec2};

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
    /// The force of each cell on each of its vertices, x and y, laid out by
    /// [`slot_index`] (slots past a cell's last vertex hold values nobody reads).
    slot_x: Vec<f64>,
    slot_y: Vec<f64>,
    /// How the last pass took the junction vectors, batch by batch.
    pub(crate) batches: BatchCounts,
}

/// Batches of a force pass by how they took their junction vectors.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct BatchCounts {
    /// Minimum images (a `seam` batch).
    pub minimum_image: usize,
    /// Raw differences.
    pub raw: usize,
    /// Raw differences, then redone with minimum images (a junction crossed the edge).
    pub redone: usize,
}

/// The batch width of the force pass.
type Batch = F64x8;

/// Computes all forces on all vertices into `out.forces` and lists the junctions
/// shorter than `candidate_length` (T1 candidates).
pub fn compute_forces(tissue: &Tissue, params: &ModelParams, candidate_length: f64, out: &mut ForceBuffers) {
    compute_forces_in::<Batch>(tissue, params, candidate_length, out)
}

/// The forces on every vertex, term by term (for drawing them, e.g. Fig. S6's arrows;
/// the step uses [`compute_forces`], their sum).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceTerms {
    /// Area and perimeter elasticity.
    pub elastic: Vec<Vec2>,
    /// The active nematic stress σ = −ζQ (extensile and contractile cells alike).
    pub nematic: Vec<Vec2>,
    pub polar: Vec<Vec2>,
}

impl ForceTerms {
    /// Each term from the force pass with the others switched off.
    pub fn of(tissue: &Tissue, params: &ModelParams) -> ForceTerms {
        let mut passive = tissue.clone();
        for c in 0..tissue.n_cells() {
            passive.set_cell(c, tissue.cell_types()[c], 0.0);
            passive.set_polarity(c, 0.0, tissue.polar_angles()[c]);
        }
        let mut active = tissue.clone();
        for c in 0..tissue.n_cells() {
            active.set_polarity(c, 0.0, tissue.polar_angles()[c]);
        }
        let without_elasticity = ModelParams {
            k_area: 0.0,
            k_perimeter: 0.0,
            ..*params
        };
        let pass = |t: &Tissue, p: &ModelParams| {
            let mut out = ForceBuffers::default();
            compute_forces(t, p, 0.0, &mut out);
            out.forces
        };
        let mut polar = vec![Vec2::zeros(); tissue.n_vertices()];
        polar::add_forces(tissue, &mut polar);
        ForceTerms {
            elastic: pass(&passive, params),
            nematic: pass(&active, &without_elasticity),
            polar,
        }
    }
}

/// The force pass, `L::WIDTH` cells (then vertices) at a time. Each cell writes its
/// force on each of its vertices into that vertex's slot; then each vertex sums its
/// three slots, in increasing cell order (no scattered writes, and a fixed order).
#[inline(always)]
pub(crate) fn compute_forces_in<L: Lanes>(
    tissue: &Tissue,
    params: &ModelParams,
    candidate_length: f64,
    out: &mut ForceBuffers,
) {
    let n_slots = slot_buffer_len(tissue.n_cells());
    out.slot_x.resize(n_slots, 0.0);
    out.slot_y.resize(n_slots, 0.0);
    out.short_junctions.clear();
    let elastic = elastic::Elastic::from(params);
    let mut junctions = Junctions::<L>::new();
    let crossing_perimeter = L::splat(tissue.crossing_perimeter());
    out.batches = BatchCounts::default();
    for (first, cells) in tissue.batches::<L>() {
        let sides = cells.max_sides(L::WIDTH);
        let listed = out.short_junctions.len();
        let mut shapes = trace::<L>(
            tissue,
            cells,
            sides,
            cells.slots.seam,
            candidate_length,
            &mut junctions,
            &mut out.short_junctions,
        );
        // Raw differences are exact unless a junction crosses the box edge; such a
        // junction is longer than half the box, so the perimeter tells.
        if cells.slots.seam {
            out.batches.minimum_image += 1;
        } else if L::bits(L::gt(shapes.perimeter, crossing_perimeter)) != 0 {
            out.short_junctions.truncate(listed);
            shapes = trace::<L>(
                tissue,
                cells,
                sides,
                true,
                candidate_length,
                &mut junctions,
                &mut out.short_junctions,
            );
            out.batches.redone += 1;
        } else {
            out.batches.raw += 1;
        }
        let mut c = ShapeCoefficients::zero();
        elastic.add_coefficients(&shapes, &mut c);
        nematic::add_coefficients(L::load(&cells.slots.activity[cells.lane..]), &shapes, &mut c);
        // Slot k of these cells is at `at + 8k`.
        let at = slot_index(first, 0) as usize;
        shape_forces(sides, &junctions, &c, &mut out.slot_x[at..], &mut out.slot_y[at..]);
    }
    sum_vertex_slots::<L>(tissue, &out.slot_x, &out.slot_y, &mut out.forces);
    polar::add_forces(tissue, &mut out.forces);
}

/// The junctions and shapes of a batch's cells, with minimum images if `wrap`. (A
/// function, not a closure: the kernels' `#[target_feature]` entry points would not
/// inline a closure this big, which would then run without their instructions.)
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn trace<L: Lanes>(
    tissue: &Tissue,
    cells: Cells,
    sides: usize,
    wrap: bool,
    candidate_length: f64,
    junctions: &mut Junctions<L>,
    short: &mut Vec<[u32; 2]>,
) -> Shapes<L> {
    let (bbox, positions) = (&tissue.bbox, &tissue.positions);
    if wrap {
        trace_cells::<L, true>(bbox, positions, cells, sides, junctions, candidate_length, short)
    } else {
        trace_cells::<L, false>(bbox, positions, cells, sides, junctions, candidate_length, short)
    }
}

/// The force M ∇_k a − c ∇_k p on vertex k of each cell of a batch, where (junction k
/// from vertex k to k+1, e_k its vector) ∇_k a = ½ (e_{k−1} + e_k)^⊥ with
/// (x, y)^⊥ = (y, −x), and ∇_k p = t̂_{k−1} − t̂_k. Slot k goes to `x[8k..]`, `y[8k..]`.
#[inline(always)]
fn shape_forces<L: Lanes>(sides: usize, j: &Junctions<L>, c: &ShapeCoefficients<L>, x: &mut [f64], y: &mut [f64]) {
    let half = L::splat(0.5);
    // ½ M, so that M ∇a = ½ M (sy, −sx) for s = e_{k−1} + e_k.
    let (hxx, hxy, hyy) = (half * c.area_xx, half * c.area_xy, half * c.area_yy);
    let [mut e0x, mut e0y, mut i0] = j.closing;
    for k in 0..sides {
        let (e1x, e1y, i1) = (j.dx[k], j.dy[k], j.inv_length[k]);
        let (sx, sy) = (e0x + e1x, e0y + e1y);
        let gpx = e1x.neg_mul_add(i1, e0x * i0);
        let gpy = e1y.neg_mul_add(i1, e0y * i0);
        c.perimeter
            .neg_mul_add(gpx, hxy.neg_mul_add(sx, hxx * sy))
            .store(&mut x[8 * k..]);
        c.perimeter
            .neg_mul_add(gpy, hyy.neg_mul_add(sx, hxy * sy))
            .store(&mut y[8 * k..]);
        (e0x, e0y, i0) = (e1x, e1y, i1);
    }
}

/// f_v = the sum of vertex v's three slots (its cells in increasing order).
#[inline(always)]
fn sum_vertex_slots<L: Lanes>(tissue: &Tissue, slot_x: &[f64], slot_y: &[f64], forces: &mut Vec<Vec2>) {
    let n = tissue.n_vertices();
    forces.resize(n, Vec2::zeros());
    let (s0, rest) = tissue.vertex_slots.split_at(n);
    let (s1, s2) = rest.split_at(n);
    let len = slot_buffer_len(tissue.n_cells());
    assert!(slot_x.len() >= len && slot_y.len() >= len && s0.len() == n && s1.len() == n && s2.len() == n);
    // The AVX-512 gather reads its indices as i32.
    assert!(len <= i32::MAX as usize, "tissue too large for the force pass");
    let full = n / L::WIDTH * L::WIDTH;
    for v in (0..full).step_by(L::WIDTH) {
        let (i0, i1, i2) = (
            L::load_index(&s0[v..]),
            L::load_index(&s1[v..]),
            L::load_index(&s2[v..]),
        );
        // SAFETY: every vertex slot is `slot_index(place, k)` for the place of a cell of
        // the tissue (< n_cells) and k < MAX_SIDES (the tissue's invariant), so below `len`, which both
        // buffers hold and which fits an i32 (checked above).
        let (x, y) = unsafe {
            let x = L::gather_values(slot_x, i0) + L::gather_values(slot_x, i1) + L::gather_values(slot_x, i2);
            let y = L::gather_values(slot_y, i0) + L::gather_values(slot_y, i1) + L::gather_values(slot_y, i2);
            (x, y)
        };
        L::store_vec2(x, y, &mut forces[v..]);
    }
    for v in full..n {
        let (i0, i1, i2) = (s0[v] as usize, s1[v] as usize, s2[v] as usize);
        forces[v] = Vec2::new(
            slot_x[i0] + slot_x[i1] + slot_x[i2],
            slot_y[i0] + slot_y[i1] + slot_y[i2],
        );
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
    fn the_terms_add_up_to_the_force_and_each_is_its_own() {
        let mut t = rough_tissue(8);
        for c in 0..t.n_cells() {
            t.set_cell(c, CellType((c % 2) as u8), if c % 2 == 0 { 0.3 } else { -0.6 });
        }
        t.set_polarity(5, 0.05, 2.0);
        let params = ModelParams::default();
        let terms = ForceTerms::of(&t, &params);
        let mut all = ForceBuffers::default();
        compute_forces(&t, &params, 0.0, &mut all);
        for v in 0..t.n_vertices() {
            let sum = terms.elastic[v] + terms.nematic[v] + terms.polar[v];
            assert!((sum - all.forces[v]).norm() < 1e-12, "vertex {v}");
        }
        // The polar term is cell 5's push, a third on each of its vertices; the nematic
        // one vanishes without activity.
        for &v in t.cell_vertices(5) {
            assert!((terms.polar[v as usize] - 0.05 / 3.0 * Vec2::new(2f64.cos(), 2f64.sin())).norm() < 1e-15);
        }
        for c in 0..t.n_cells() {
            t.set_cell(c, CellType(0), 0.0);
        }
        assert!(ForceTerms::of(&t, &params).nematic.iter().all(|f| f.norm() == 0.0));
    }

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

    #[test]
    fn grouping_of_cells_into_batches_does_not_change_the_forces() {
        let mut t = rough_tissue(22);
        for c in 0..t.n_cells() {
            t.set_cell(c, CellType((c % 3) as u8), 0.1 * (c % 5) as f64 - 0.2);
        }
        for c in [2, 9, 17] {
            let vs = t.cell_vertices(c).to_vec();
            t.t1(vs[0], vs[1], 0.011).unwrap();
        }
        let params = ModelParams::default();
        let bits = |t: &Tissue| {
            let mut out = ForceBuffers::default();
            compute_forces(t, &params, 0.5, &mut out);
            let mut short = out.short_junctions.clone();
            short.sort_unstable();
            let f: Vec<_> = out.forces.iter().flat_map(|r| [r.x.to_bits(), r.y.to_bits()]).collect();
            (f, short)
        };
        let before = bits(&t);
        let places = t.place.clone();
        // Group by an unrelated key instead of the side counts.
        for (c, s) in t.recent_sides.iter_mut().enumerate() {
            *s = ((c * 7) % 11) as u8;
        }
        t.regroup();
        assert_ne!(t.place, places, "the grouping changed");
        t.check_topology().unwrap();
        assert_eq!(bits(&t), before);
    }
}
