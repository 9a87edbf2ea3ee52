//! Unwrapped cell centres, for the mean squared displacement. The tracker follows the
//! periodic images: between two updates a centre is assumed to move less than half a
//! box length, so updates must be frequent enough (any sane sampling interval is).

use crate::tissue::{cell_centre, CellType, Tissue, Vec2};

#[derive(Debug, Clone)]
pub struct CentreTracker {
    /// Last seen centre (as computed, possibly just outside the box).
    last: Vec<Vec2>,
    /// Unwrapped centre.
    unwrapped: Vec<Vec2>,
    /// Unwrapped centres at the MSD reference time t0, once it has been reached.
    origin: Option<Vec<Vec2>>,
}

impl CentreTracker {
    pub fn new(tissue: &Tissue) -> Self {
        let c: Vec<Vec2> = (0..tissue.n_cells()).map(|i| cell_centre(tissue, i)).collect();
        CentreTracker {
            last: c.clone(),
            unwrapped: c,
            origin: None,
        }
    }

    /// Follows every centre to its new position.
    pub fn update(&mut self, tissue: &Tissue) {
        let bbox = tissue.periodic_box();
        for i in 0..tissue.n_cells() {
            let now = cell_centre(tissue, i);
            self.unwrapped[i] += bbox.minimum_image(now - self.last[i]);
            self.last[i] = now;
        }
    }

    /// Makes the current unwrapped centres the MSD reference (t0).
    pub fn set_origin(&mut self) {
        self.origin = Some(self.unwrapped.clone());
    }

    pub fn has_origin(&self) -> bool {
        self.origin.is_some()
    }

    pub fn unwrapped(&self) -> &[Vec2] {
        &self.unwrapped
    }

    /// The tracker's whole state (for checkpoints): last seen centres, unwrapped
    /// centres, and the t0 reference if set.
    pub fn parts(&self) -> (&[Vec2], &[Vec2], Option<&[Vec2]>) {
        (&self.last, &self.unwrapped, self.origin.as_deref())
    }

    /// A tracker from the parts [`CentreTracker::parts`] gave; `None` if their lengths
    /// differ.
    pub fn from_parts(last: Vec<Vec2>, unwrapped: Vec<Vec2>, origin: Option<Vec<Vec2>>) -> Option<Self> {
        let n = last.len();
        (unwrapped.len() == n && origin.as_ref().is_none_or(|o| o.len() == n)).then_some(CentreTracker {
            last,
            unwrapped,
            origin,
        })
    }

    /// MSD(t) = (1/N) Σ_i |r_i(t) − r_i(t0)|² over the cells selected (all if `kind` is
    /// None); NaN before t0 or if no cell is selected.
    pub fn msd(&self, tissue: &Tissue, kind: Option<CellType>) -> f64 {
        let Some(origin) = &self.origin else { return f64::NAN };
        let types = tissue.cell_types();
        let (mut sum, mut n) = (0.0, 0usize);
        for i in 0..self.unwrapped.len() {
            if kind.is_none_or(|k| types[i] == k) {
                sum += (self.unwrapped[i] - origin[i]).norm_squared();
                n += 1;
            }
        }
        if n == 0 {
            f64::NAN
        } else {
            sum / n as f64
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tissue::LatticeSpec;
    use rand::SeedableRng;
    use rand_pcg::Pcg64;

    #[test]
    fn rigid_translation_across_the_boundary_is_followed() {
        let mut rng = Pcg64::seed_from_u64(0);
        let mut t = LatticeSpec::new(4, 4).build(&mut rng).unwrap();
        let mut tracker = CentreTracker::new(&t);
        tracker.set_origin();
        let lx = t.periodic_box().lx;
        // Translate by 1.3 box widths in 13 small steps.
        for _ in 0..13 {
            for v in 0..t.n_vertices() {
                let r = t.positions()[v] + Vec2::new(0.1 * lx, 0.0);
                t.set_position(v, r);
            }
            tracker.update(&t);
        }
        let expected = (1.3 * lx).powi(2);
        assert!((tracker.msd(&t, None) - expected).abs() < 1e-9 * expected);
    }
}
