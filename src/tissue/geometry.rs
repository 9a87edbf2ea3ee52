//! Per-cell geometry: area, perimeter and the shape tensor Q, computed in one walk
//! around the cell's ring. The force pass and the measures share this walk.

use super::{PeriodicBox, Tissue, Vec2, MAX_SIDES};

/// The shape of one cell.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CellShape {
    /// a_i, signed area (positive for a counter-clockwise ring).
    pub area: f64,
    /// p_i, perimeter.
    pub perimeter: f64,
    /// The shape tensor Q = (1/p) Σ ℓ t̂⊗t̂ − I/2, as (Q_xx, Q_xy); Q is traceless and
    /// symmetric, so Q_yy = −Q_xx.
    pub q: [f64; 2],
}

impl CellShape {
    /// Angle of the director (principal eigenvector of Q), in (−π/2, π/2].
    pub fn director_angle(&self) -> f64 {
        0.5 * self.q[1].atan2(self.q[0])
    }

    /// The positive eigenvalue of Q, |Q| = sqrt(Q_xx² + Q_xy²).
    pub fn q_magnitude(&self) -> f64 {
        self.q[0].hypot(self.q[1])
    }
}

/// The junction vectors of one cell (junction k runs from vertex k to vertex k+1) and
/// their inverse lengths, kept for the force pass.
pub(crate) struct Junctions {
    pub edge: [Vec2; MAX_SIDES],
    pub inv_length: [f64; MAX_SIDES],
}

impl Junctions {
    pub fn new() -> Self {
        Junctions {
            edge: [Vec2::zeros(); MAX_SIDES],
            inv_length: [0.0; MAX_SIDES],
        }
    }
}

/// Walks a ring once: fills `junctions`, calls `on_junction(from, to, length)` for each
/// junction, and returns the cell's shape.
#[inline(always)]
pub(crate) fn trace_ring(
    bbox: &PeriodicBox,
    positions: &[Vec2],
    ring: &[u32],
    junctions: &mut Junctions,
    mut on_junction: impl FnMut(u32, u32, f64),
) -> CellShape {
    let n = ring.len();
    let mut rel = Vec2::zeros(); // vertex k relative to vertex 0
    let mut prev = positions[ring[0] as usize];
    let (mut twice_area, mut perimeter, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        let to = ring[if k + 1 == n { 0 } else { k + 1 }];
        let next = positions[to as usize];
        let d = bbox.minimum_image(next - prev);
        prev = next;
        let length = d.norm();
        let inv = 1.0 / length;
        twice_area += rel.x * d.y - rel.y * d.x;
        rel += d;
        perimeter += length;
        // ℓ t̂⊗t̂ = d⊗d / ℓ
        sxx += d.x * d.x * inv;
        sxy += d.x * d.y * inv;
        junctions.edge[k] = d;
        junctions.inv_length[k] = inv;
        on_junction(ring[k], to, length);
    }
    CellShape {
        area: 0.5 * twice_area,
        perimeter,
        q: [sxx / perimeter - 0.5, sxy / perimeter],
    }
}

/// The shape of cell `cell`.
pub fn cell_shape(tissue: &Tissue, cell: usize) -> CellShape {
    let mut j = Junctions::new();
    trace_ring(
        &tissue.bbox,
        &tissue.positions,
        tissue.rings[cell].as_slice(),
        &mut j,
        |_, _, _| {},
    )
}

/// The centre of a cell: the mean of its vertices, unwrapped around its first vertex
/// (may lie up to a cell size outside the box).
pub fn cell_centre(tissue: &Tissue, cell: usize) -> Vec2 {
    let poly = tissue.cell_polygon(cell);
    poly.iter().sum::<Vec2>() / poly.len() as f64
}
