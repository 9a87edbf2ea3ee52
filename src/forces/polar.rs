//! Polar self-propulsion (Sussman 2017, cellGPU): cell i pushes each of its vertices
//! with α_i n̂_i / n_j, n̂_i = (cos θ_i, sin θ_i), n_j = 3 the cells sharing vertex j.

use crate::tissue::{Tissue, Vec2};

/// Every vertex is three-fold between steps, so each cell's push is split in thirds.
const CELLS_PER_VERTEX: f64 = 3.0;

pub fn add_forces(tissue: &Tissue, forces: &mut [Vec2]) {
    // Most tissues have no polar cells; a branch-free scan (vectorised) says so fast.
    if !tissue.polar_activity.iter().fold(false, |any, &a| any | (a != 0.0)) {
        return;
    }
    for (cell, &alpha) in tissue.polar_activity.iter().enumerate() {
        if alpha == 0.0 {
            continue;
        }
        let theta = tissue.polar_angle[cell];
        let push = alpha / CELLS_PER_VERTEX * Vec2::new(theta.cos(), theta.sin());
        for &v in tissue.rings[cell].as_slice() {
            forces[v as usize] += push;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forces::testing::rough_tissue;

    #[test]
    fn vertex_gets_mean_of_its_cells_polarities() {
        let mut t = rough_tissue(4);
        for c in [3, 4, 10] {
            t.set_polarity(c, 0.02 * c as f64, 0.7 * c as f64);
        }
        let mut forces = vec![Vec2::zeros(); t.n_vertices()];
        add_forces(&t, &mut forces);
        for (v, f) in forces.iter().enumerate() {
            let cells = t.vertex_cells(v);
            let expected: Vec2 = cells
                .iter()
                .map(|&c| {
                    let (a, th) = (t.polar_activities()[c as usize], t.polar_angles()[c as usize]);
                    a * Vec2::new(th.cos(), th.sin())
                })
                .sum::<Vec2>()
                / cells.len() as f64;
            assert!((f - expected).norm() < 1e-15, "vertex {v}");
        }
    }
}
