//! Measures of a tissue (SPEC §1 "Measures"): segregation index, largest same-type
//! cluster, area statistics per type, directors, and unwrapped cell centres for the
//! mean squared displacement (the passive energy is `Elastic::energy`). Measures read the tissue; they never
//! change it.

mod msd;

pub use msd::CentreTracker;

use crate::forces::ForceTerms;
use crate::params::ModelParams;
use crate::tissue::{cell_shape, CellType, Tissue, Vec2};

/// Each cell's distinct junction neighbours, sorted.
pub fn neighbour_sets(tissue: &Tissue) -> Vec<Vec<u32>> {
    (0..tissue.n_cells())
        .map(|c| {
            let mut n: Vec<u32> = tissue.junction_neighbours(c).collect();
            n.sort_unstable();
            n.dedup();
            n
        })
        .collect()
}

/// SI = (1/N) Σ_i n_i / (n_i + n'_i), n_i the distinct neighbours of the same type as
/// cell i and n'_i those of the other type. ≈ 0.5 for a random 50:50 mix, 1 when sorted.
pub fn segregation_index(tissue: &Tissue) -> f64 {
    let types = tissue.cell_types();
    let sets = neighbour_sets(tissue);
    let total: f64 = sets
        .iter()
        .enumerate()
        .map(|(c, ns)| {
            let same = ns.iter().filter(|&&n| types[n as usize] == types[c]).count();
            same as f64 / ns.len() as f64
        })
        .sum();
    total / tissue.n_cells() as f64
}

/// Size (in cells) of the largest connected cluster of cells of type `kind`, adjacency
/// being a shared junction. 0 if there is no such cell.
pub fn largest_cluster(tissue: &Tissue, kind: CellType) -> usize {
    largest_cluster_cells(tissue, kind).len()
}

/// The cells of the largest connected cluster of type `kind`, ascending (of two equally
/// large clusters, the one holding the lowest cell index). Empty if there is no such cell.
pub fn largest_cluster_cells(tissue: &Tissue, kind: CellType) -> Vec<usize> {
    let types = tissue.cell_types();
    let sets = neighbour_sets(tissue);
    let mut seen = vec![false; tissue.n_cells()];
    let mut best: Vec<usize> = Vec::new();
    let mut stack = Vec::new();
    for start in 0..tissue.n_cells() {
        if seen[start] || types[start] != kind {
            continue;
        }
        seen[start] = true;
        stack.push(start);
        let mut cluster = Vec::new();
        while let Some(c) = stack.pop() {
            cluster.push(c);
            for &n in &sets[c] {
                let n = n as usize;
                if !seen[n] && types[n] == kind {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
        if cluster.len() > best.len() {
            best = cluster;
        }
    }
    best.sort_unstable();
    best
}

/// Mean and (population) standard deviation of the area of cells of type `kind`;
/// NaN if there are none.
pub fn area_stats(tissue: &Tissue, kind: CellType) -> (f64, f64) {
    let areas: Vec<f64> = (0..tissue.n_cells())
        .filter(|&c| tissue.cell_types()[c] == kind)
        .map(|c| cell_shape(tissue, c).area)
        .collect();
    if areas.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = areas.len() as f64;
    let mean = areas.iter().sum::<f64>() / n;
    let var = areas.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / n;
    (mean, var.sqrt())
}

/// Each cell's director angle (principal axis of Q) and |Q|.
pub fn directors(tissue: &Tissue) -> Vec<(f64, f64)> {
    (0..tissue.n_cells())
        .map(|c| {
            let s = cell_shape(tissue, c);
            (s.director_angle(), s.q_magnitude())
        })
        .collect()
}

/// The active forces on one vertex: its position and the polar and nematic terms of the
/// force on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActiveForces {
    pub vertex: u32,
    pub at: Vec2,
    pub polar: Vec2,
    pub nematic: Vec2,
}

/// The active forces on the vertices of `cells` (each vertex once, in ascending order),
/// each term from the force pass with the others switched off ([`ForceTerms`]): what
/// Fig. S6 draws as arrows.
pub fn active_forces_on(tissue: &Tissue, params: &ModelParams, cells: &[usize]) -> Vec<ActiveForces> {
    let terms = ForceTerms::of(tissue, params);
    let mut vertices: Vec<u32> = cells.iter().flat_map(|&c| tissue.cell_vertices(c).to_vec()).collect();
    vertices.sort_unstable();
    vertices.dedup();
    vertices
        .into_iter()
        .map(|v| ActiveForces {
            vertex: v,
            at: tissue.positions()[v as usize],
            polar: terms.polar[v as usize],
            nematic: terms.nematic[v as usize],
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tissue::LatticeSpec;
    use rand::SeedableRng;
    use rand_pcg::Pcg64;

    fn lattice(nx: usize, ny: usize) -> Tissue {
        let mut rng = Pcg64::seed_from_u64(0);
        LatticeSpec::new(nx, ny).build(&mut rng).unwrap()
    }

    /// A polar pair in a passive tissue: the pair's vertices each once, in order, where
    /// they are; a polar push on them (on a vertex of both cells, at most their two
    /// pushes) and no nematic force (no cell is active).
    #[test]
    fn active_forces_on_a_polar_pair_in_a_passive_tissue() {
        let mut t = lattice(6, 6);
        let alpha = 0.05;
        t.set_polarity(14, alpha, 0.3);
        t.set_polarity(15, alpha, 0.3);
        let forces = active_forces_on(&t, &ModelParams::default(), &[14, 15]);
        let mut expected: Vec<u32> = [14, 15].iter().flat_map(|&c| t.cell_vertices(c).to_vec()).collect();
        expected.sort_unstable();
        expected.dedup();
        assert_eq!(forces.iter().map(|f| f.vertex).collect::<Vec<_>>(), expected);
        assert!(expected.len() < 12, "the pair shares a junction");
        // Each polar cell pushes each of its vertices by α n̂ / 3 (a vertex has three
        // cells): α/3 on a vertex of one of the pair, 2α/3 on one of both.
        let n = Vec2::new(0.3f64.cos(), 0.3f64.sin());
        for f in &forces {
            assert_eq!(f.at, t.positions()[f.vertex as usize]);
            assert_eq!(f.nematic.norm(), 0.0);
            let holders = [14, 15]
                .iter()
                .filter(|&&c| t.cell_vertices(c).contains(&f.vertex))
                .count();
            let want = holders as f64 * alpha / 3.0 * n;
            assert!((f.polar - want).norm() < 1e-15, "{f:?}: want {want}");
        }
    }

    #[test]
    fn stripes_and_halves_have_the_analytic_index() {
        // Rows alternate type every two rows: each hexagon has 2 same-row neighbours
        // and, of its 4 off-row neighbours, 2 in its own row pair → SI = 4/6.
        let mut t = lattice(8, 8);
        for c in 0..t.n_cells() {
            let row = c / 8;
            t.set_cell(c, CellType((row / 2 % 2) as u8), 0.0);
        }
        assert!((segregation_index(&t) - 4.0 / 6.0).abs() < 1e-12);
        assert_eq!(largest_cluster(&t, CellType(0)), 16);
        // Half the box (rows 0..4 vs 4..8): only the cells on the two interfaces (one
        // row each side of each, 4 rows of 8) have 2 unlike neighbours.
        for c in 0..t.n_cells() {
            t.set_cell(c, CellType((c / 8 >= 4) as u8), 0.0);
        }
        let expected = (32.0 * 1.0 + 32.0 * 4.0 / 6.0) / 64.0;
        assert!((segregation_index(&t) - expected).abs() < 1e-12);
        assert_eq!(largest_cluster(&t, CellType(1)), 32);
        assert_eq!(largest_cluster_cells(&t, CellType(1)), (32..64).collect::<Vec<_>>());
        // One type only: SI = 1.
        for c in 0..t.n_cells() {
            t.set_cell(c, CellType(0), 0.0);
        }
        assert_eq!(segregation_index(&t), 1.0);
        assert_eq!(largest_cluster(&t, CellType(0)), 64);
        assert_eq!(largest_cluster(&t, CellType(1)), 0);
    }

    #[test]
    fn the_largest_cluster_is_the_bigger_of_two_apart() {
        // Two bands of type 1 in an 8 × 8 lattice, rows 0–1 (16 cells) and row 4 (8
        // cells), apart: rows 2–3 and 5–7 (which wraps onto row 0) are type 0.
        let mut t = lattice(8, 8);
        for c in 0..t.n_cells() {
            let row = c / 8;
            t.set_cell(c, CellType((row <= 1 || row == 4) as u8), 0.0);
        }
        assert_eq!(largest_cluster_cells(&t, CellType(1)), (0..16).collect::<Vec<_>>());
        // Row 1 made type 0: two bands of 8; the tie goes to the one holding cell 0.
        for c in 8..16 {
            t.set_cell(c, CellType(0), 0.0);
        }
        assert_eq!(largest_cluster_cells(&t, CellType(1)), (0..8).collect::<Vec<_>>());
    }

    #[test]
    fn area_stats_of_unit_lattice() {
        let mut t = lattice(4, 4);
        // The cells tile a box of area n_cells: their mean area is 1.
        let (m, _) = area_stats(&t, CellType(0));
        assert!((m - 1.0).abs() < 1e-12, "{m}");
        assert!(area_stats(&t, CellType(1)).0.is_nan());
        // Per type: mean and population standard deviation of the shoelace areas.
        for c in (0..t.n_cells()).step_by(3) {
            t.set_cell(c, CellType(1), 0.0);
        }
        let shoelace = |c: usize| {
            let p = t.cell_polygon(c);
            (0..p.len())
                .map(|k| {
                    let (a, b) = (p[k], p[(k + 1) % p.len()]);
                    a.x * b.y - b.x * a.y
                })
                .sum::<f64>()
                / 2.0
        };
        for kind in [CellType(0), CellType(1)] {
            let areas: Vec<f64> = (0..t.n_cells())
                .filter(|&c| t.cell_types()[c] == kind)
                .map(shoelace)
                .collect();
            let mean = areas.iter().sum::<f64>() / areas.len() as f64;
            let sd = (areas.iter().map(|a| (a - mean) * (a - mean)).sum::<f64>() / areas.len() as f64).sqrt();
            let (m, s) = area_stats(&t, kind);
            assert!(sd > 1e-4, "the perturbed lattice's areas differ");
            assert!(
                (m - mean).abs() < 1e-12 && (s - sd).abs() < 1e-12,
                "{kind:?}: {m} {s} vs {mean} {sd}"
            );
        }
    }
}
