//! The speed layout: the data the kernels read, below both the lane types (`lanes`) and
//! the mesh (`tissue`), so that `lanes` needs nothing of `tissue` (which imports `lanes`
//! for its ring edits): the dependency runs one way.
//! The tissue keeps these tables in step with its rings (`Tissue::regroup`,
//! `Tissue::refresh_slots_from`); the kernels only read them.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// A 2D vector.
pub type Vec2 = Vector2<f64>;

/// The most sides a cell may have. A T1 that would exceed it is refused; with area
/// elasticity a cell this many-sided is never seen in practice.
pub const MAX_SIDES: usize = 24;

/// The rings of eight cells in slot-major order, for kernels that walk eight cells in
/// step: `slots[k][l]` is slot k of the cell in lane l. Which cells share a batch is a
/// matter of layout only (see [`crate::tissue::Tissue::regroup`]). Derived from the rings and kept in
/// sync by every topology change. An empty lane has no sides and reads vertex 0.
#[derive(Debug, Clone, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct SlotBatch {
    pub sides: [u32; 8],
    /// The cell in each lane ([`NO_CELL`] for an empty lane).
    pub cells: [u32; 8],
    /// ζ of each lane's cell (0 in an empty lane).
    pub activity: [f64; 8],
    pub slots: [[u32; 8]; MAX_SIDES + 1],
    /// Some cell of the batch was near the box edge at the last regrouping: the force
    /// pass takes minimum images. Other batches first try raw differences, which are
    /// the same bits unless a junction crosses the edge (then they redo the batch).
    /// A hint for speed only.
    pub seam: bool,
}

/// The cell id of an empty batch lane.
pub(crate) const NO_CELL: u32 = u32::MAX;

impl SlotBatch {
    pub(crate) const EMPTY: SlotBatch = SlotBatch {
        sides: [0; 8],
        cells: [NO_CELL; 8],
        activity: [0.0; 8],
        slots: [[0; 8]; MAX_SIDES + 1],
        seam: false,
    };
}

/// Where slot k of the cell at batch place `place` (= 8 · batch + lane) lives in a
/// per-slot buffer laid out like the slot batches: batch-major, then slot, then lane
/// (eight lanes per slot, `MAX_SIDES` slots per batch). A buffer for n cells has
/// [`slot_buffer_len`]`(n)` values.
#[inline(always)]
pub(crate) fn slot_index(place: usize, k: usize) -> u32 {
    u32::try_from(((place / 8) * MAX_SIDES + k) * 8 + place % 8).expect("tissue too large for u32 slot indices")
}

/// The length of a per-slot buffer for `n_cells` cells.
pub(crate) fn slot_buffer_len(n_cells: usize) -> usize {
    n_cells.div_ceil(8) * MAX_SIDES * 8
}

/// The cells a kernel works on at once: a slot batch, and for a one-cell kernel the
/// lane of its cell.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cells<'a> {
    pub slots: &'a SlotBatch,
    pub lane: usize,
}

impl<'a> Cells<'a> {
    /// Slot k's vertex of each cell, from the first lane on (a kernel `WIDTH` lanes wide
    /// loads its `WIDTH`). Rings are padded with their first vertex, so any k ≤
    /// `MAX_SIDES` is valid; a lane with no cell reads vertex 0.
    #[inline(always)]
    pub fn slot(self, k: usize) -> &'a [u32] {
        &self.slots.slots[k][self.lane..]
    }

    /// Each cell's number of sides, from the first lane on (0 for a lane with no cell).
    #[inline(always)]
    pub fn sides(self) -> &'a [u32] {
        &self.slots.sides[self.lane..]
    }

    /// Slot k's vertex of the cell in lane `lane` of a kernel's `WIDTH` (`lane` < WIDTH).
    #[inline(always)]
    pub fn vertex(self, k: usize, lane: usize) -> u32 {
        self.slots.slots[k][self.lane + lane]
    }

    /// The most sides among the cells of the first `width` lanes.
    #[inline(always)]
    pub fn max_sides(self, width: usize) -> usize {
        self.sides()[..width].iter().copied().max().unwrap_or(0) as usize
    }
}

/// A periodic rectangular box [0, lx) × [0, ly) (a torus).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeriodicBox {
    /// Box width L_x.
    pub lx: f64,
    /// Box height L_y.
    pub ly: f64,
}

impl PeriodicBox {
    /// The minimum image of a difference vector. Valid for |d| < 1.5 L (always true for
    /// differences of positions inside the box).
    #[inline(always)]
    pub fn minimum_image(&self, mut d: Vec2) -> Vec2 {
        let (hx, hy) = (0.5 * self.lx, 0.5 * self.ly);
        if d.x > hx {
            d.x -= self.lx;
        } else if d.x < -hx {
            d.x += self.lx;
        }
        if d.y > hy {
            d.y -= self.ly;
        } else if d.y < -hy {
            d.y += self.ly;
        }
        d
    }

    /// Brings a position that is at most one box length outside back into the box.
    #[inline(always)]
    pub fn wrap(&self, mut r: Vec2) -> Vec2 {
        if r.x >= self.lx {
            r.x -= self.lx;
        } else if r.x < 0.0 {
            r.x += self.lx;
        }
        if r.y >= self.ly {
            r.y -= self.ly;
        } else if r.y < 0.0 {
            r.y += self.ly;
        }
        r
    }

    pub fn area(&self) -> f64 {
        self.lx * self.ly
    }
}
