//! Per-cell geometry: area, perimeter and the shape tensor Q, computed in one walk
//! around each cell's ring. The kernel is generic over [`Lanes`], so the force pass
//! walks eight cells in step while the measures walk one, with the same arithmetic.

use super::{Cells, PeriodicBox, Tissue, Vec2, MAX_SIDES};
use crate::lanes::Lanes;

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

/// Shapes of a batch of cells, one per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Shapes<L> {
    pub area: L,
    pub perimeter: L,
    pub qxx: L,
    pub qxy: L,
}

impl<L: Lanes> Shapes<L> {
    /// Writes lane i's shape into `out[i]` (out.len() ≤ WIDTH).
    pub fn store(&self, out: &mut [CellShape]) {
        let mut lanes = [[0.0; 8]; 4];
        for (v, buf) in [self.area, self.perimeter, self.qxx, self.qxy]
            .into_iter()
            .zip(&mut lanes)
        {
            v.store(buf);
        }
        for (i, s) in out.iter_mut().enumerate() {
            *s = CellShape {
                area: lanes[0][i],
                perimeter: lanes[1][i],
                q: [lanes[2][i], lanes[3][i]],
            };
        }
    }
}

/// The junction vectors of a batch of cells (junction k runs from vertex k to k+1)
/// and their inverse lengths, kept for the force pass.
pub(crate) struct Junctions<L> {
    pub dx: [L; MAX_SIDES],
    pub dy: [L; MAX_SIDES],
    pub inv_length: [L; MAX_SIDES],
    /// The closing junction (last vertex → first) of each lane: dx, dy, 1/ℓ.
    pub closing: [L; 3],
}

impl<L: Lanes> Junctions<L> {
    pub fn new() -> Self {
        let z = L::splat(0.0);
        Junctions {
            dx: [z; MAX_SIDES],
            dy: [z; MAX_SIDES],
            inv_length: [z; MAX_SIDES],
            closing: [z; 3],
        }
    }
}

/// The minimum image of a difference d along an axis of length l (h = l/2, mh = −l/2).
/// A function, not a closure, so that it is surely inlined into the kernel it runs in.
#[inline(always)]
fn minimum_image<L: Lanes>(d: L, l: L, h: L, mh: L) -> L {
    L::select(L::gt(d, h), d - l, L::select(L::lt(d, mh), d + l, d))
}

/// Walks the rings of a batch of cells (`sides` = the most sides among them): fills
/// `junctions`, appends each junction [from, to] with from < to that is shorter than
/// `short` to `short_out`, and returns the shapes. With `WRAP` the junction vectors
/// are minimum images; without, raw differences, which are the same bits for cells
/// that do not cross the box edge.
#[inline(always)]
pub(crate) fn trace_cells<L: Lanes, const WRAP: bool>(
    bbox: &PeriodicBox,
    positions: &[Vec2],
    cells: Cells,
    sides: usize,
    junctions: &mut Junctions<L>,
    short: f64,
    short_out: &mut Vec<[u32; 2]>,
) -> Shapes<L> {
    let zero = L::splat(0.0);
    let (lx, ly) = (L::splat(bbox.lx), L::splat(bbox.ly));
    let (hx, hy) = (L::splat(0.5 * bbox.lx), L::splat(0.5 * bbox.ly));
    let (mhx, mhy) = (L::splat(-0.5 * bbox.lx), L::splat(-0.5 * bbox.ly));
    let short = L::splat(short);
    let mut from = L::load_index(cells.slot(0));
    let (mut px, mut py) = L::gather(positions, from);
    // vertex k relative to vertex 0
    let (mut rx, mut ry) = (zero, zero);
    let (mut twice_area, mut perimeter, mut sxx, mut sxy) = (zero, zero, zero, zero);
    // Bit i of short_bits[k]: junction k of lane i is short.
    let mut short_bits = [0u8; MAX_SIDES];
    for (k, short_bits) in short_bits.iter_mut().enumerate().take(sides) {
        let to = L::load_index(cells.slot(k + 1));
        let (nx, ny) = L::gather(positions, to);
        // Past a cell's last side both ends are its first vertex: d = 0, so ℓ = 0 and
        // 1/ℓ is large but finite; every term below then adds exactly 0.
        let (dx, dy) = if WRAP {
            (minimum_image(nx - px, lx, hx, mhx), minimum_image(ny - py, ly, hy, mhy))
        } else {
            (nx - px, ny - py)
        };
        let dxx = dx * dx;
        let squared = dy.mul_add(dy, dxx);
        let inv = squared.inv_sqrt();
        let length = squared * inv;
        twice_area = ry.neg_mul_add(dx, rx.mul_add(dy, twice_area));
        rx = rx + dx;
        ry = ry + dy;
        perimeter = perimeter + length;
        // ℓ t̂⊗t̂ = d⊗d / ℓ
        sxx = dxx.mul_add(inv, sxx);
        sxy = (dx * dy).mul_add(inv, sxy);
        junctions.dx[k] = dx;
        junctions.dy[k] = dy;
        junctions.inv_length[k] = inv;
        // A padded junction has from = to, so the ordering test leaves it out.
        *short_bits = L::ordered_bits(L::lt(length, short), from, to);
        from = to;
        (px, py) = (nx, ny);
    }
    // Short junctions are rare (about one per batch), so they are listed apart from the
    // arithmetic.
    for (k, &bits) in short_bits[..sides].iter().enumerate() {
        let mut bits = bits;
        while bits != 0 {
            let lane = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            short_out.push([cells.vertex(k, lane), cells.vertex(k + 1, lane)]);
        }
    }
    // The closing junction, n − 1 for a cell with n sides.
    let last = L::saturating_dec(L::load_index(cells.sides()));
    junctions.closing = [
        L::pick(&junctions.dx, last),
        L::pick(&junctions.dy, last),
        L::pick(&junctions.inv_length, last),
    ];
    Shapes {
        area: L::splat(0.5) * twice_area,
        perimeter,
        qxx: sxx / perimeter - L::splat(0.5),
        qxy: sxy / perimeter,
    }
}

/// The shape of cell `cell`.
pub fn cell_shape(tissue: &Tissue, cell: usize) -> CellShape {
    let cells = tissue.one_cell(cell);
    let mut j = Junctions::<f64>::new();
    let mut out = [CellShape::default()];
    trace_cells::<f64, true>(
        &tissue.bbox,
        &tissue.positions,
        cells,
        tissue.rings[cell].len(),
        &mut j,
        0.0,
        &mut Vec::new(),
    )
    .store(&mut out);
    out[0]
}

/// The centre of a cell: the mean of its vertices, unwrapped around its first vertex
/// (may lie up to a cell size outside the box).
pub fn cell_centre(tissue: &Tissue, cell: usize) -> Vec2 {
    let poly = tissue.cell_polygon(cell);
    poly.iter().sum::<Vec2>() / poly.len() as f64
}
