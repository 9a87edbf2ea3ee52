//! Area and perimeter elasticity: e_VM = Σ_i [ k_A/2 (a_i − 1)² + k_P/2 (p_i − p₀)² ].

use super::ShapeCoefficients;
use crate::lanes::Lanes;
use crate::params::ModelParams;
use crate::tissue::{cell_shape, CellShape, Shapes, Tissue};

/// The passive vertex-model energy term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastic {
    /// k_A
    pub k_area: f64,
    /// k_P
    pub k_perimeter: f64,
    /// p₀
    pub target_perimeter: f64,
}

impl From<&ModelParams> for Elastic {
    fn from(p: &ModelParams) -> Self {
        Elastic {
            k_area: p.k_area,
            k_perimeter: p.k_perimeter,
            target_perimeter: p.target_perimeter,
        }
    }
}

impl Elastic {
    /// One cell's energy (the preferred area is 1).
    pub fn cell_energy(&self, s: &CellShape) -> f64 {
        let da = s.area - 1.0;
        let dp = s.perimeter - self.target_perimeter;
        0.5 * self.k_area * da * da + 0.5 * self.k_perimeter * dp * dp
    }

    /// e_VM of the whole tissue.
    pub fn energy(&self, tissue: &Tissue) -> f64 {
        (0..tissue.n_cells())
            .map(|c| self.cell_energy(&cell_shape(tissue, c)))
            .sum()
    }

    /// −∇e = −k_A (a − 1) ∇a − k_P (p − p₀) ∇p.
    #[inline(always)]
    pub(crate) fn add_coefficients<L: Lanes>(&self, s: &Shapes<L>, c: &mut ShapeCoefficients<L>) {
        let pressure = L::splat(self.k_area) * (s.area - L::splat(1.0));
        c.area_xx = c.area_xx - pressure;
        c.area_yy = c.area_yy - pressure;
        c.perimeter = c.perimeter + L::splat(self.k_perimeter) * (s.perimeter - L::splat(self.target_perimeter));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forces::testing::rough_tissue;
    use crate::forces::{compute_forces, ForceBuffers};
    use crate::tissue::Vec2;

    /// Central finite differences of `energy` at every vertex against `force`.
    fn assert_force_is_minus_gradient(tissue: &Tissue, energy: impl Fn(&Tissue) -> f64, force: &[Vec2]) {
        let h = 1e-6;
        let mut worst: f64 = 0.0;
        let scale = force.iter().map(|f| f.norm()).fold(0.0, f64::max).max(1e-3);
        let mut t = tissue.clone();
        for (v, f) in force.iter().enumerate() {
            for axis in 0..2 {
                let r = tissue.positions()[v];
                let mut plus = r;
                plus[axis] += h;
                let mut minus = r;
                minus[axis] -= h;
                t.set_position(v, plus);
                let ep = energy(&t);
                t.set_position(v, minus);
                let em = energy(&t);
                t.set_position(v, r);
                let fd = -(ep - em) / (2.0 * h);
                worst = worst.max((fd - f[axis]).abs());
            }
        }
        assert!(
            worst < 1e-6 * scale.max(1.0),
            "force differs from −∇e by {worst} (force scale {scale})"
        );
    }

    #[test]
    fn elastic_force_is_minus_energy_gradient() {
        for (seed, params) in [
            (1, ModelParams::default()),
            (
                2,
                ModelParams {
                    k_area: 5.0,
                    k_perimeter: 0.3,
                    target_perimeter: 1.0,
                    ..Default::default()
                },
            ),
        ] {
            let tissue = rough_tissue(seed);
            let mut buf = ForceBuffers::default();
            compute_forces(&tissue, &params, 0.0, &mut buf);
            let e = Elastic::from(&params);
            assert!(e.energy(&tissue).is_finite());
            assert_force_is_minus_gradient(&tissue, |t| e.energy(t), &buf.forces);
        }
    }
}
