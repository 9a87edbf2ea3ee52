//! The active nematic force (Lin et al. 2023). Cell i with activity ζ_i carries the
//! stress σ_i = −ζ_i Q_i; the force on its junction (j, j+1) is f = −ℓ σ n̂ (n̂ the
//! outward normal), and each end vertex takes half of each of its junction forces.
//! Since ℓ n̂ for the two junctions at vertex j add up to 2 ∇_j a, the vertex force
//! reduces to ζ Q ∇_j a — a coefficient of ∇a, like the area pressure. The net active
//! force on a cell is zero because Σ_j ∇_j a = 0.

use super::ShapeCoefficients;
use crate::lanes::Lanes;
use crate::tissue::Shapes;

/// Adds ζ Q to the cell's ∇a coefficient matrix.
#[inline(always)]
pub(crate) fn add_coefficients<L: Lanes>(activity: L, s: &Shapes<L>, c: &mut ShapeCoefficients<L>) {
    let (qxx, qxy) = (activity * s.qxx, activity * s.qxy);
    c.area_xx = c.area_xx + qxx;
    c.area_xy = c.area_xy + qxy;
    c.area_yy = c.area_yy - qxx;
}

#[cfg(test)]
mod tests {
    use crate::forces::testing::rough_tissue;
    use crate::forces::{compute_forces, ForceBuffers};
    use crate::params::ModelParams;
    use crate::tissue::{cell_shape, Tissue, Vec2};

    fn active_only() -> ModelParams {
        ModelParams {
            k_area: 0.0,
            k_perimeter: 0.0,
            ..Default::default()
        }
    }

    /// The paper's definition, junction by junction, with no shortcut: per cell, the
    /// force on each vertex.
    fn junction_forces(t: &Tissue, cell: usize) -> Vec<(u32, Vec2)> {
        let zeta = t.activities()[cell];
        let s = cell_shape(t, cell);
        let poly = t.cell_polygon(cell);
        let vs = t.cell_vertices(cell);
        let n = vs.len();
        // σ = −ζ Q
        let sigma = nalgebra::Matrix2::new(-zeta * s.q[0], -zeta * s.q[1], -zeta * s.q[1], zeta * s.q[0]);
        let junction = |k: usize| {
            let d = poly[(k + 1) % n] - poly[k];
            let d = if k + 1 == n {
                t.periodic_box().minimum_image(d)
            } else {
                d
            };
            let length = d.norm();
            let outward = Vec2::new(d.y, -d.x) / length;
            -length * (sigma * outward)
        };
        (0..n)
            .map(|k| (vs[k], 0.5 * (junction(k) + junction((k + n - 1) % n))))
            .collect()
    }

    #[test]
    fn reduced_form_matches_junction_definition_and_cells_feel_no_net_force() {
        let mut t = rough_tissue(5);
        for c in 0..t.n_cells() {
            t.set_cell(c, crate::tissue::CellType(0), if c % 3 == 0 { -0.8 } else { 0.3 });
        }
        let mut expected = vec![Vec2::zeros(); t.n_vertices()];
        for c in 0..t.n_cells() {
            for (v, f) in junction_forces(&t, c) {
                expected[v as usize] += f;
            }
        }
        let mut buf = ForceBuffers::default();
        compute_forces(&t, &active_only(), 0.0, &mut buf);
        for (v, (a, b)) in buf.forces.iter().zip(&expected).enumerate() {
            assert!((a - b).norm() < 1e-14, "vertex {v}: {a} vs {b}");
        }
        // The code's own forces: with a single active cell, they act on its vertices
        // only and sum to zero there.
        for cell in [0, 7, 20] {
            let mut one = t.clone();
            for c in 0..one.n_cells() {
                one.set_cell(c, crate::tissue::CellType(0), if c == cell { -0.8 } else { 0.0 });
            }
            compute_forces(&one, &active_only(), 0.0, &mut buf);
            let own = one.cell_vertices(cell).to_vec();
            let net: Vec2 = own.iter().map(|&v| buf.forces[v as usize]).sum();
            let size: f64 = own.iter().map(|&v| buf.forces[v as usize].norm()).sum();
            assert!(size > 1e-3, "cell {cell} feels no active force");
            assert!(
                net.norm() < 1e-14 * size.max(1.0),
                "net active force on cell {cell} is {net}"
            );
            for v in 0..one.n_vertices() as u32 {
                if !own.contains(&v) {
                    assert_eq!(buf.forces[v as usize], Vec2::zeros(), "vertex {v} outside cell {cell}");
                }
            }
        }
    }

    /// Moves only one cell's vertices under its own active force and reports the
    /// change of |Q| (its elongation along the director).
    fn elongation_change(zeta: f64) -> f64 {
        let mut t = rough_tissue(9);
        let cell = 14;
        t.set_cell(cell, crate::tissue::CellType(0), zeta);
        let before = cell_shape(&t, cell);
        let mut buf = ForceBuffers::default();
        compute_forces(&t, &active_only(), 0.0, &mut buf);
        for &v in t.cell_vertices(cell).to_vec().iter() {
            let r = t.positions()[v as usize] + 1e-3 * buf.forces[v as usize];
            t.set_position(v as usize, r);
        }
        let after = cell_shape(&t, cell);
        // Projection of the new Q on the old director: growth means elongation along it.
        let phi = before.director_angle();
        let along = |s: &crate::tissue::CellShape| s.q[0] * (2.0 * phi).cos() + s.q[1] * (2.0 * phi).sin();
        assert!(before.q_magnitude() > 1e-3);
        along(&after) - along(&before)
    }

    #[test]
    fn extensile_cell_elongates_along_director_contractile_shortens() {
        assert!(elongation_change(0.5) > 0.0, "extensile cell should elongate");
        assert!(elongation_change(-0.5) < 0.0, "contractile cell should shorten");
    }
}
