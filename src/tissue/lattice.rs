//! The initial lattice: nx × ny regular hexagons of unit area tiling the torus, with
//! every vertex displaced by a small uniform random perturbation (a regular hexagon has
//! Q = 0 and would feel no active force).

use super::{PeriodicBox, Tissue, Vec2};
use crate::error::{Error, Result};
use rand::Rng;
use rand_pcg::Pcg64;
use std::collections::HashMap;

/// The side a of a regular hexagon of area 1: (3√3/2) a² = 1.
pub fn hexagon_side() -> f64 {
    (2.0 / (3.0 * 3f64.sqrt())).sqrt()
}

/// A hexagonal lattice of `nx` × `ny` cells (`ny` even, so that the offset rows close
/// on the torus).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatticeSpec {
    pub nx: usize,
    pub ny: usize,
    /// Each vertex coordinate is displaced uniformly in ±`perturbation`·a.
    pub perturbation: f64,
}

/// The most cells a tissue may have (4096 × 4096).
pub const MAX_CELLS: usize = 1 << 24;

impl LatticeSpec {
    pub fn new(nx: usize, ny: usize) -> Self {
        LatticeSpec {
            nx,
            ny,
            perturbation: 0.05,
        }
    }

    pub fn validate(&self) -> Result<()> {
        if self.nx < 2 || self.ny < 2 {
            return Err(Error::invalid(
                "lattice",
                format!("[{}, {}]: need at least 2 × 2 cells", self.nx, self.ny),
            ));
        }
        if self.nx.saturating_mul(self.ny) > MAX_CELLS {
            return Err(Error::invalid(
                "lattice",
                format!(
                    "[{}, {}]: more than {MAX_CELLS} cells (2²⁴; each takes about 1.3 KB, and the force pass \
                     indexes its slots in 32 bits)",
                    self.nx, self.ny
                ),
            ));
        }
        if !self.ny.is_multiple_of(2) {
            return Err(Error::invalid(
                "lattice",
                format!(
                    "[{}, {}]: the row count must be even for the hexagonal lattice to tile the torus",
                    self.nx, self.ny
                ),
            ));
        }
        if !(0.0..0.5).contains(&self.perturbation) {
            return Err(Error::invalid(
                "perturbation",
                format!("{} must be in [0, 0.5) (a fraction of the side a)", self.perturbation),
            ));
        }
        Ok(())
    }

    /// The box: L_x = nx·√3·a, L_y = ny·1.5·a.
    pub fn periodic_box(&self) -> PeriodicBox {
        let a = hexagon_side();
        PeriodicBox {
            lx: self.nx as f64 * 3f64.sqrt() * a,
            ly: self.ny as f64 * 1.5 * a,
        }
    }

    /// Builds the perturbed lattice; every cell gets type 0 and no activity.
    pub fn build(&self, rng: &mut Pcg64) -> Result<Tissue> {
        self.validate()?;
        let a = hexagon_side();
        let bbox = self.periodic_box();
        // Vertices sit on an integer grid of (√3a/2, a/2); keys wrap exactly.
        let (gx, gy) = (2 * self.nx as i64, 3 * self.ny as i64);
        // Pointy-top hexagon corners, counter-clockwise from the top, in grid units
        // relative to the centre grid point.
        const CORNERS: [(i64, i64); 6] = [(0, 2), (-1, 1), (-1, -1), (0, -2), (1, -1), (1, 1)];
        let mut index: HashMap<(i64, i64), u32> = HashMap::new();
        let mut positions = Vec::new();
        let mut cells = Vec::with_capacity(self.nx * self.ny);
        for j in 0..self.ny as i64 {
            for i in 0..self.nx as i64 {
                let cx = 2 * i + (j % 2);
                let cy = 3 * j;
                let ring: Vec<u32> = CORNERS
                    .iter()
                    .map(|&(dx, dy)| {
                        let key = ((cx + dx).rem_euclid(gx), (cy + dy).rem_euclid(gy));
                        *index.entry(key).or_insert_with(|| {
                            positions.push(Vec2::new(key.0 as f64 * 0.5 * 3f64.sqrt() * a, key.1 as f64 * 0.5 * a));
                            (positions.len() - 1) as u32
                        })
                    })
                    .collect();
                cells.push(ring);
            }
        }
        let delta = self.perturbation * a;
        for r in &mut positions {
            if delta > 0.0 {
                r.x += rng.random_range(-delta..delta);
                r.y += rng.random_range(-delta..delta);
            }
            *r = bbox.wrap(*r);
        }
        let n = cells.len();
        Tissue::from_parts(bbox, positions, cells, vec![super::CellType(0); n], vec![0.0; n])
            .map_err(|e| Error::invalid("lattice", format!("built an invalid mesh: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tissue::cell_shape;
    use rand::SeedableRng;

    #[test]
    fn unperturbed_lattice_is_regular_unit_hexagons() {
        let mut rng = Pcg64::seed_from_u64(1);
        let spec = LatticeSpec {
            perturbation: 0.0,
            ..LatticeSpec::new(4, 6)
        };
        let t = spec.build(&mut rng).unwrap();
        assert_eq!(t.n_cells(), 24);
        assert_eq!(t.n_vertices(), 48);
        let a = hexagon_side();
        for c in 0..t.n_cells() {
            let s = cell_shape(&t, c);
            assert!((s.area - 1.0).abs() < 1e-12, "area {}", s.area);
            assert!((s.perimeter - 6.0 * a).abs() < 1e-12);
            assert!(
                s.q.iter().all(|q| q.abs() < 1e-12),
                "regular hexagon has Q = 0: {:?}",
                s.q
            );
        }
        assert!((t.periodic_box().area() - 24.0).abs() < 1e-12);
    }

    #[test]
    fn odd_rows_are_rejected() {
        let mut rng = Pcg64::seed_from_u64(1);
        let err = LatticeSpec::new(4, 5).build(&mut rng).unwrap_err();
        assert!(err.to_string().contains("even"), "{err}");
    }
}
