//! The tissue: a periodic box, vertex positions, cells as counter-clockwise rings of
//! vertex indices, and the per-cell attributes (type, activities). This module owns the
//! mesh and its topology (lattice construction, T1 transitions, invariant checks).
//! It knows nothing of forces, time stepping or files.
//!
//! **Invariant:** between time steps every vertex is shared by exactly three cells and
//! every cell lists its vertices counter-clockwise; cell indices never change.

mod geometry;
mod lattice;
mod t1;
mod topology;

pub use geometry::{cell_centre, cell_shape, CellShape};
pub(crate) use geometry::{trace_cells, Junctions, Shapes};

pub use lattice::{hexagon_side, LatticeSpec};
pub use t1::{T1Demo, T1Refusal};
pub use topology::TopologyError;

use crate::lanes::{F64x8, Lanes};
pub(crate) use crate::layout::{slot_buffer_len, slot_index, Cells, SlotBatch, NO_CELL};
pub use crate::layout::{PeriodicBox, Vec2, MAX_SIDES};
use serde::{Deserialize, Serialize};

/// A cell's vertices in counter-clockwise order, stored inline (no heap), two AVX-512
/// registers wide so that a T1's edit is a pair of permutes. The force pass reads the
/// slot-major copy in the cell's [`SlotBatch`], not the ring. The slots after the last
/// vertex repeat the first one, so that a kernel walking several cells in step can read
/// slot k of any cell: a padded junction has zero length and contributes nothing.
#[derive(Debug, Clone, Copy)]
#[repr(C)]
pub(crate) struct Ring {
    len: u32,
    /// Two AVX-512 registers' worth (at least `MAX_SIDES + 1`), so that an edit is two
    /// permutes; every slot past the last vertex holds the first.
    vertices: [u32; RING_CAPACITY],
    /// ranks[k]: this cell's place (0, 1, 2) among vertex k's three cells in increasing
    /// order, which says where vertex k keeps its slot of this cell (`vertex_slots`).
    /// Derived from the vertex→cell table and kept in step by the tissue; moves with
    /// the vertices in an edit (slots past the last vertex hold nothing useful).
    ranks: [u32; RING_CAPACITY],
}

/// Rings are equal when their vertices are (the ranks are derived).
impl PartialEq for Ring {
    fn eq(&self, other: &Self) -> bool {
        self.len == other.len && self.vertices == other.vertices
    }
}

impl Eq for Ring {}

const RING_CAPACITY: usize = 32;
const _: () = assert!(RING_CAPACITY > MAX_SIDES);

impl Ring {
    pub fn new(vertices: &[u32]) -> Self {
        assert!(
            (1..=MAX_SIDES).contains(&vertices.len()),
            "a cell with {} sides",
            vertices.len()
        );
        let mut ring = Ring {
            len: vertices.len() as u32,
            vertices: [0; RING_CAPACITY],
            ranks: [0; RING_CAPACITY],
        };
        ring.vertices[..vertices.len()].copy_from_slice(vertices);
        ring.repad();
        ring
    }

    fn repad(&mut self) {
        let first = self.vertices[0];
        self.vertices[self.len as usize..].fill(first);
    }

    #[inline(always)]
    pub fn as_slice(&self) -> &[u32] {
        &self.vertices[..self.len as usize]
    }

    #[inline(always)]
    pub fn len(&self) -> usize {
        self.len as usize
    }

    /// Slot k (0 ≤ k ≤ MAX_SIDES): the k-th vertex, or the first vertex past the end.
    #[inline(always)]
    pub fn padded(&self, k: usize) -> u32 {
        self.vertices[k]
    }

    /// The rank of vertex k (< len): see `ranks`.
    #[inline(always)]
    pub fn rank(&self, k: usize) -> u32 {
        self.ranks[k]
    }

    #[inline(always)]
    pub fn set_rank(&mut self, k: usize, rank: u32) {
        debug_assert!(rank < 3);
        self.ranks[k] = rank;
    }

    pub fn position(&self, vertex: u32) -> Option<usize> {
        self.as_slice().iter().position(|&v| v == vertex)
    }

    // T1s call these constantly. Each slot k of the edited ring is some slot of the old
    // one (or the new vertex), so in the AVX-512 kernel (`L::AVX512`) an edit is two
    // permutes, with no branch on the shift's length (which is unpredictable); in the
    // others the tail is shifted by hand.

    /// Removes the vertex at index `at` (< len, len > 1): the shifted tail, then the
    /// first vertex as padding (the old second one when the first is removed).
    #[inline(always)]
    pub(crate) fn remove_at<L: Lanes>(&mut self, at: usize) {
        let n = self.len();
        assert!(at < n && n > 1);
        if L::AVX512 {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `L::AVX512` holds only in the AVX-512 kernel (`Lanes`' contract).
            unsafe {
                self.remove_at_avx512(at, n)
            }
        } else {
            for k in at..n - 1 {
                self.vertices[k] = self.vertices[k + 1];
                self.ranks[k] = self.ranks[k + 1];
            }
            let first = self.vertices[0];
            self.vertices[n - 1..].fill(first);
        }
        self.len -= 1;
    }

    /// Inserts `vertex` (with its rank) so that it sits at index `at` (≤ len), shifting
    /// the rest; it is also the padding when it becomes the first.
    #[inline(always)]
    pub(crate) fn insert_at<L: Lanes>(&mut self, at: usize, vertex: u32, rank: u32) {
        let n = self.len();
        assert!(n < MAX_SIDES && at <= n);
        if L::AVX512 {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `L::AVX512` holds only in the AVX-512 kernel (`Lanes`' contract).
            unsafe {
                self.insert_at_avx512(at, n, vertex, rank)
            }
        } else {
            for k in (at..n).rev() {
                self.vertices[k + 1] = self.vertices[k];
                self.ranks[k + 1] = self.ranks[k];
            }
            self.vertices[at] = vertex;
            self.ranks[at] = rank;
            if at == 0 {
                self.vertices[n + 1..].fill(vertex);
            }
        }
        self.len += 1;
    }
}

/// The AVX-512 ring edits. Each is register arithmetic on the ring's own 32 u32 (two
/// vectors).
///
/// # Safety
/// The CPU must have avx512f (the callers run only in the AVX-512 kernel).
#[cfg(target_arch = "x86_64")]
impl Ring {
    #[inline(always)]
    unsafe fn remove_at_avx512(&mut self, at: usize, n: usize) {
        use std::arch::x86_64::*;
        let (at, last, pad) = (at as i32, n as i32 - 1, (at == 0) as i32);
        // SAFETY: the caller's (avx512f); the sources are below 32.
        unsafe {
            self.permute_avx512(
                |k| {
                    let one = _mm512_set1_epi32(1);
                    let shifted = _mm512_mask_add_epi32(k, _mm512_cmpge_epi32_mask(k, _mm512_set1_epi32(at)), k, one);
                    let source = _mm512_mask_blend_epi32(
                        _mm512_cmpge_epi32_mask(k, _mm512_set1_epi32(last)),
                        shifted,
                        _mm512_set1_epi32(pad),
                    );
                    (source, 0)
                },
                [0, 0],
            )
        }
    }

    #[inline(always)]
    unsafe fn insert_at_avx512(&mut self, at: usize, n: usize, vertex: u32, rank: u32) {
        use std::arch::x86_64::*;
        let (at, n) = (at as i32, n as i32);
        // SAFETY: the caller's (avx512f); the sources are below 32.
        unsafe {
            self.permute_avx512(
                |k| {
                    let (at_v, n_v) = (_mm512_set1_epi32(at), _mm512_set1_epi32(n));
                    let past = _mm512_cmpgt_epi32_mask(k, n_v);
                    let shifted = _mm512_mask_sub_epi32(k, _mm512_cmpgt_epi32_mask(k, at_v), k, _mm512_set1_epi32(1));
                    let source = _mm512_mask_blend_epi32(past, shifted, _mm512_setzero_si512());
                    let new = _mm512_cmpeq_epi32_mask(k, at_v) | if at == 0 { past } else { 0 };
                    (source, new)
                },
                [vertex, rank],
            )
        }
    }

    /// slot k ← old slot source_k, or `extra` where the mask says, of the vertices and
    /// the ranks (extra = [vertex, rank]); `rule(k)` gives (source, mask) for a vector
    /// of slots k.
    ///
    /// # Safety
    /// The CPU must have avx512f; the rule's sources must be below 32.
    #[inline(always)]
    unsafe fn permute_avx512(
        &mut self,
        rule: impl Fn(std::arch::x86_64::__m512i) -> (std::arch::x86_64::__m512i, u16),
        extra: [u32; 2],
    ) {
        use std::arch::x86_64::*;
        const _: () = assert!(RING_CAPACITY == 32);
        let iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        let (rule_lo, rule_hi) = (rule(iota), rule(_mm512_add_epi32(iota, _mm512_set1_epi32(16))));
        for (values, extra) in [&mut self.vertices, &mut self.ranks].into_iter().zip(extra) {
            let v = values.as_mut_ptr() as *mut __m512i;
            let (lo, hi) = (
                _mm512_loadu_si512(v as *const _),
                _mm512_loadu_si512(v.add(1) as *const _),
            );
            let extra = _mm512_set1_epi32(extra as i32);
            let half = |(source, new): (__m512i, u16)| {
                _mm512_mask_blend_epi32(new, _mm512_permutex2var_epi32(lo, source, hi), extra)
            };
            let (new_lo, new_hi) = (half(rule_lo), half(rule_hi));
            _mm512_storeu_si512(v as *mut _, new_lo);
            _mm512_storeu_si512(v.add(1) as *mut _, new_hi);
        }
    }
}

/// At a regrouping, a cell with a vertex this close to the box edge goes into a `seam`
/// batch, so that few other cells reach the edge before the next regrouping.
const SEAM_MARGIN: f64 = 0.5;

/// A cell's label for measures (segregation index, clusters, per-type statistics).
/// Activities are separate from the type, so that e.g. two extensile populations can
/// be told apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct CellType(pub u8);

impl CellType {
    /// The first population (ζ = `RunConfig::zeta_first`): Fig. 1's extensile cells, or a
    /// figure's bulk.
    pub const FIRST: CellType = CellType(0);
    /// The second population (ζ = `RunConfig::zeta_second`): Fig. 1's contractile cells, or
    /// a figure's cluster, pair or stripes.
    pub const SECOND: CellType = CellType(1);
}

/// The vertex model's state: geometry, topology and per-cell attributes.
/// Equality compares the state, not the derived tables or their layout.
#[derive(Debug, Clone)]
pub struct Tissue {
    pub(crate) bbox: PeriodicBox,
    /// Vertex positions, always inside the box.
    pub(crate) positions: Vec<Vec2>,
    /// Each cell's vertices, counter-clockwise.
    pub(crate) rings: Vec<Ring>,
    /// The three cells that share each vertex, in increasing order.
    pub(crate) vertex_cells: Vec<[u32; 3]>,
    /// `vertex_slots[m · n_vertices + v]`: the slot (see [`slot_index`]) at which vertex v sits in
    /// its m-th cell `vertex_cells[v][m]` (derived, kept in sync with the rings).
    pub(crate) vertex_slots: Vec<u32>,
    /// `rings` in slot-major batches of eight (derived).
    pub(crate) slot_batches: Vec<SlotBatch>,
    /// Each cell's place in the batches, 8 · batch + lane (derived).
    pub(crate) place: Vec<u32>,
    /// Each cell's most sides since the last [`Tissue::regroup`], which groups by it.
    pub(crate) recent_sides: Vec<u8>,
    pub(crate) cell_type: Vec<CellType>,
    /// ζ_i: > 0 extensile, < 0 contractile, 0 passive.
    pub(crate) activity: Vec<f64>,
    /// α_i, the polar activity (0 = no polar force).
    pub(crate) polar_activity: Vec<f64>,
    /// θ_i, the fixed polarity angle.
    pub(crate) polar_angle: Vec<f64>,
}

impl PartialEq for Tissue {
    fn eq(&self, other: &Self) -> bool {
        self.bbox == other.bbox
            && self.positions == other.positions
            && self.rings == other.rings
            && self.cell_type == other.cell_type
            && self.activity == other.activity
            && self.polar_activity == other.polar_activity
            && self.polar_angle == other.polar_angle
    }
}

impl Tissue {
    /// Builds a tissue from raw parts, checking the topology (used to load saved states).
    pub fn from_parts(
        bbox: PeriodicBox,
        positions: Vec<Vec2>,
        cells: Vec<Vec<u32>>,
        cell_type: Vec<CellType>,
        activity: Vec<f64>,
    ) -> Result<Self, TopologyError> {
        let n_cells = cells.len();
        if cell_type.len() != n_cells || activity.len() != n_cells {
            return Err(TopologyError::new(
                "cell attribute lists differ in length from the cell list",
            ));
        }
        if let Some((i, c)) = cells
            .iter()
            .enumerate()
            .find(|(_, c)| c.len() < 3 || c.len() > MAX_SIDES)
        {
            return Err(TopologyError::new(format!(
                "cell {i} has {} sides (allowed 3..={MAX_SIDES})",
                c.len()
            )));
        }
        if cells.iter().flatten().any(|&v| v as usize >= positions.len()) {
            return Err(TopologyError::new("a cell names a vertex that does not exist"));
        }
        let rings: Vec<Ring> = cells.iter().map(|c| Ring::new(c)).collect();
        let vertex_cells = topology::vertex_cells(positions.len(), &rings)?;
        let n_vertices = positions.len();
        let mut tissue = Tissue {
            bbox,
            positions,
            vertex_slots: vec![0; 3 * n_vertices],
            slot_batches: vec![SlotBatch::EMPTY; n_cells.div_ceil(8)],
            place: vec![0; n_cells],
            recent_sides: rings.iter().map(|r| r.len() as u8).collect(),
            rings,
            vertex_cells,
            cell_type,
            activity,
            polar_activity: vec![0.0; n_cells],
            polar_angle: vec![0.0; n_cells],
        };
        for c in 0..n_cells {
            for k in 0..tissue.rings[c].len() {
                let rank = tissue.rank_of(c as u32, tissue.rings[c].padded(k));
                tissue.rings[c].set_rank(k, rank);
            }
        }
        tissue.regroup();
        tissue.check_topology()?;
        Ok(tissue)
    }

    /// Regroups the cells into batches of eight by their recent side counts, so that
    /// the force pass, which walks each batch up to its most sides, wastes few lanes.
    /// Layout only: the forces are bit-identical for every grouping (each lane's
    /// arithmetic is its own, and every vertex sums its cells in cell order).
    /// Cells near the box edge are grouped apart, into batches marked `seam`.
    pub(crate) fn regroup(&mut self) {
        let near: Vec<bool> = (0..self.n_cells()).map(|c| self.near_edge(c)).collect();
        let mut order: Vec<u32> = (0..self.n_cells() as u32).collect();
        order.sort_unstable_by_key(|&c| (near[c as usize], self.recent_sides[c as usize], c));
        self.slot_batches.fill(SlotBatch::EMPTY);
        for (place, &c) in order.iter().enumerate() {
            self.place[c as usize] = place as u32;
            let batch = &mut self.slot_batches[place / 8];
            batch.cells[place % 8] = c;
            batch.activity[place % 8] = self.activity[c as usize];
            batch.seam |= near[c as usize];
        }
        for c in 0..self.n_cells() {
            self.refresh_slots(c);
            self.recent_sides[c] = self.rings[c].len() as u8;
        }
    }

    /// A lane of a batch that skips the minimum image is redone with it when its
    /// perimeter exceeds this: a junction across the box edge has a raw length above
    /// half the box (the 10 % less is far more than rounding needs).
    pub(crate) fn crossing_perimeter(&self) -> f64 {
        0.9 * 0.5 * self.bbox.lx.min(self.bbox.ly)
    }

    /// Whether a cell goes into a `seam` batch: it has a junction across the box edge,
    /// or a vertex within `SEAM_MARGIN` of it, or a perimeter so large (in a small box)
    /// that it would often be redone.
    fn near_edge(&self, cell: usize) -> bool {
        let b = self.bbox;
        if cell_shape(self, cell).perimeter > 0.5 * self.crossing_perimeter() {
            return true;
        }
        let vs = self.rings[cell].as_slice();
        let near =
            |r: &Vec2| r.x < SEAM_MARGIN || r.x > b.lx - SEAM_MARGIN || r.y < SEAM_MARGIN || r.y > b.ly - SEAM_MARGIN;
        vs.iter().any(|&v| near(&self.positions[v as usize])) || self.crosses_edge(cell)
    }

    /// Whether some junction of the cell has a raw difference other than its minimum
    /// image.
    fn crosses_edge(&self, cell: usize) -> bool {
        let vs = self.rings[cell].as_slice();
        (0..vs.len()).any(|k| {
            let d = self.positions[vs[(k + 1) % vs.len()] as usize] - self.positions[vs[k] as usize];
            self.bbox.minimum_image(d) != d
        })
    }

    /// Copies cell `cell`'s ring into its slot batch and records each of its vertices'
    /// slot in `vertex_slots` (the ring's ranks must be up to date).
    pub(crate) fn refresh_slots(&mut self, cell: usize) {
        self.refresh_slots_from::<F64x8>(cell, 0);
    }

    /// As [`Self::refresh_slots`] after an edit of the ring that left slots before
    /// `from` unchanged, and no vertex before `from` changed cells.
    #[inline(always)]
    pub(crate) fn refresh_slots_from<L: Lanes>(&mut self, cell: usize, from: usize) {
        let ring = &self.rings[cell];
        let n = ring.len();
        let place = self.place[cell] as usize;
        let n_vertices = self.positions.len();
        // In the AVX-512 kernel, one masked scatter per sixteen slots (one in all for a
        // cell of up to 16 sides), with no branch on the tail's length (which is
        // unpredictable).
        if L::AVX512 {
            #[cfg(target_arch = "x86_64")]
            {
                let base = slot_index(place, 0);
                assert!(self.vertex_slots.len() == 3 * n_vertices && n_vertices <= i32::MAX as usize / 3);
                for half in [0, 16] {
                    if half >= n {
                        break;
                    }
                    // SAFETY: the CPU has avx512f (the AVX-512 kernel, see `Lanes::AVX512`);
                    // every rank is below 3 and every vertex below n_vertices (the tissue's
                    // invariants), so each entry is inside vertex_slots and fits an i32
                    // (checked above); the ring holds 32 slots.
                    unsafe {
                        use std::arch::x86_64::*;
                        let k = _mm512_add_epi32(
                            _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15),
                            _mm512_set1_epi32(half as i32),
                        );
                        let tail = _mm512_cmpge_epi32_mask(k, _mm512_set1_epi32(from as i32))
                            & _mm512_cmplt_epi32_mask(k, _mm512_set1_epi32(n as i32));
                        let v = _mm512_loadu_si512(ring.vertices[half..].as_ptr() as *const _);
                        let r = _mm512_loadu_si512(ring.ranks[half..].as_ptr() as *const _);
                        let entry = _mm512_add_epi32(_mm512_mullo_epi32(r, _mm512_set1_epi32(n_vertices as i32)), v);
                        // Inside the table whatever the ranks (one instruction of insurance).
                        let tail = tail & _mm512_cmplt_epu32_mask(entry, _mm512_set1_epi32(3 * n_vertices as i32));
                        let slot = _mm512_add_epi32(_mm512_set1_epi32(base as i32), _mm512_slli_epi32::<3>(k));
                        _mm512_mask_i32scatter_epi32::<4>(self.vertex_slots.as_mut_ptr() as *mut _, tail, entry, slot);
                    }
                }
            }
        } else {
            for (k, &v) in ring.as_slice().iter().enumerate().skip(from) {
                let entry = ring.rank(k) as usize * n_vertices + v as usize;
                self.vertex_slots[entry] = slot_index(place, k);
            }
        }
        let batch = &mut self.slot_batches[place / 8];
        let lane = place % 8;
        batch.sides[lane] = n as u32;
        // The whole padded column: a fixed number of stores, no branches.
        for (row, &v) in batch.slots.iter_mut().zip(&ring.vertices) {
            row[lane] = v;
        }
    }

    /// The units of work of a kernel `L::WIDTH` lanes wide, each with the batch place of
    /// its first lane: every batch for an eight-lane kernel, every occupied lane for a
    /// one-lane kernel.
    pub(crate) fn batches<L: Lanes>(&self) -> impl Iterator<Item = (usize, Cells<'_>)> {
        assert!(L::WIDTH == 1 || L::WIDTH == 8, "kernels are one or eight lanes wide");
        self.slot_batches.iter().enumerate().flat_map(|(b, slots)| {
            (0..8)
                .step_by(L::WIDTH)
                .filter(move |&lane| L::WIDTH == 8 || slots.cells[lane] != NO_CELL)
                .map(move |lane| (8 * b + lane, Cells { slots, lane }))
        })
    }

    /// Where vertex `v` sits in the ring of `cell`, one of its three cells (read off
    /// the slot table, no search).
    #[inline(always)]
    pub(crate) fn position_in(&self, cell: u32, v: u32) -> usize {
        (self.vertex_slots[self.vertex_slot_entry(cell, v)] as usize / 8) % MAX_SIDES
    }

    /// The index in `vertex_slots` of vertex `v`'s slot in `cell`, one of its cells.
    #[inline(always)]
    fn vertex_slot_entry(&self, cell: u32, v: u32) -> usize {
        self.rank_of(cell, v) as usize * self.positions.len() + v as usize
    }

    /// The place (0, 1, 2) of `cell` among vertex `v`'s three cells, in increasing order
    /// (`cell` must be one of them).
    #[inline(always)]
    pub(crate) fn rank_of(&self, cell: u32, v: u32) -> u32 {
        let cells = self.vertex_cells[v as usize];
        let m = (cells[1] == cell) as u32 + 2 * (cells[2] == cell) as u32;
        debug_assert_eq!(cells[m as usize], cell);
        m
    }

    /// Cell `cell` alone, as a kernel batch of one.
    pub(crate) fn one_cell(&self, cell: usize) -> Cells<'_> {
        let place = self.place[cell] as usize;
        Cells {
            slots: &self.slot_batches[place / 8],
            lane: place % 8,
        }
    }

    pub fn periodic_box(&self) -> PeriodicBox {
        self.bbox
    }
    pub fn n_cells(&self) -> usize {
        self.rings.len()
    }
    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }
    pub fn positions(&self) -> &[Vec2] {
        &self.positions
    }
    pub fn cell_vertices(&self, cell: usize) -> &[u32] {
        self.rings[cell].as_slice()
    }
    pub fn vertex_cells(&self, vertex: usize) -> [u32; 3] {
        self.vertex_cells[vertex]
    }
    pub fn cell_types(&self) -> &[CellType] {
        &self.cell_type
    }
    pub fn activities(&self) -> &[f64] {
        &self.activity
    }
    pub fn polar_activities(&self) -> &[f64] {
        &self.polar_activity
    }
    pub fn polar_angles(&self) -> &[f64] {
        &self.polar_angle
    }

    /// Sets a cell's type and nematic activity ζ.
    pub fn set_cell(&mut self, cell: usize, kind: CellType, activity: f64) {
        self.cell_type[cell] = kind;
        self.activity[cell] = activity;
        let place = self.place[cell] as usize;
        self.slot_batches[place / 8].activity[place % 8] = activity;
    }

    /// Sets a cell's polar activity α and polarity angle θ.
    pub fn set_polarity(&mut self, cell: usize, alpha: f64, theta: f64) {
        self.polar_activity[cell] = alpha;
        self.polar_angle[cell] = theta;
    }

    /// Mutable vertex positions (for tests and initial conditions). Positions are
    /// wrapped back into the box.
    pub fn set_position(&mut self, vertex: usize, r: Vec2) {
        let b = self.bbox;
        self.positions[vertex] = b.wrap(Vec2::new(r.x.rem_euclid(b.lx), r.y.rem_euclid(b.ly)));
    }

    /// The cell's vertex positions unwrapped around its first vertex (no jumps across
    /// the periodic boundary), first vertex at its true position.
    pub fn cell_polygon(&self, cell: usize) -> Vec<Vec2> {
        let ring = self.rings[cell].as_slice();
        let mut r = self.positions[ring[0] as usize];
        let mut out = Vec::with_capacity(ring.len());
        out.push(r);
        for w in ring.windows(2) {
            let d = self
                .bbox
                .minimum_image(self.positions[w[1] as usize] - self.positions[w[0] as usize]);
            r += d;
            out.push(r);
        }
        out
    }

    /// The neighbours of a cell across each of its junctions, in ring order (junction
    /// k joins vertex k and k+1). A neighbour appears once per shared junction.
    pub fn junction_neighbours(&self, cell: usize) -> impl Iterator<Item = u32> + '_ {
        let ring = self.rings[cell];
        let n = ring.len();
        (0..n).map(move |k| {
            let a = ring.as_slice()[k];
            let b = ring.as_slice()[(k + 1) % n];
            self.other_cell(a, b, cell as u32)
        })
    }

    /// The cell other than `cell` that shares both vertices `a` and `b`.
    pub(crate) fn other_cell(&self, a: u32, b: u32, cell: u32) -> u32 {
        let cb = self.vertex_cells[b as usize];
        for c in self.vertex_cells[a as usize] {
            if c != cell && cb.contains(&c) {
                return c;
            }
        }
        u32::MAX
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ring's slots as they should be: its vertices, then the first one as padding.
    fn padded(vertices: &[u32]) -> Vec<u32> {
        (0..RING_CAPACITY)
            .map(|k| *vertices.get(k).unwrap_or(&vertices[0]))
            .collect()
    }

    #[test]
    fn a_state_listing_a_vertex_twice_in_one_cell_is_refused() {
        // Vertex v still appears three times, but twice in cell x: the vertex→cell
        // table would hold x twice, and the ranks (where the slots go) be wrong.
        use rand::SeedableRng;
        let t = LatticeSpec::new(6, 6)
            .build(&mut rand_pcg::Pcg64::seed_from_u64(1))
            .unwrap();
        let mut cells: Vec<Vec<u32>> = (0..t.n_cells()).map(|c| t.cell_vertices(c).to_vec()).collect();
        let v = cells[0][0];
        let [x, _, z] = t.vertex_cells(v as usize);
        cells[z as usize].retain(|&u| u != v);
        let at = cells[x as usize].iter().position(|&u| u == v).unwrap();
        cells[x as usize].insert(at, v);
        let err = Tissue::from_parts(
            t.periodic_box(),
            t.positions().to_vec(),
            cells,
            t.cell_types().to_vec(),
            t.activities().to_vec(),
        )
        .unwrap_err();
        assert!(err.to_string().contains("more than once"), "{err}");
    }

    #[test]
    fn ring_edits_match_vec_insert_and_remove_with_padding_and_ranks() {
        // In every kernel this CPU has (the AVX-512 one edits with permutes).
        struct RingEdits;
        impl crate::lanes::LaneJob for RingEdits {
            type Output = ();
            #[inline(always)]
            fn run<L: Lanes>(self) {
                check_ring_edits::<L>()
            }
        }
        for kernel in crate::kernel::Kernel::available_here() {
            crate::lanes::Entry::of(kernel).unwrap().run(RingEdits);
        }
    }

    /// The ring edits of the kernel of lane type `L`.
    #[inline(always)]
    fn check_ring_edits<L: Lanes>() {
        // Removal from a full ring too; insertion only below MAX_SIDES.
        for n in 2..=MAX_SIDES {
            let vertices: Vec<u32> = (0..n as u32).map(|k| 100 + 7 * k).collect();
            let ranks: Vec<u32> = (0..n as u32).map(|k| k % 3).collect();
            let ring = || {
                let mut ring = Ring::new(&vertices);
                for (k, &r) in ranks.iter().enumerate() {
                    ring.set_rank(k, r);
                }
                ring
            };
            let ranks_of = |ring: &Ring| (0..ring.len()).map(|k| ring.rank(k)).collect::<Vec<_>>();
            for at in 0..n {
                let mut ring = ring();
                ring.remove_at::<L>(at);
                let (mut expected, mut expected_ranks) = (vertices.clone(), ranks.clone());
                expected.remove(at);
                expected_ranks.remove(at);
                assert_eq!(ring.as_slice(), &expected[..], "remove {at} of {n}");
                assert_eq!(
                    ring.vertices.to_vec(),
                    padded(&expected),
                    "padding after remove {at} of {n}"
                );
                assert_eq!(ranks_of(&ring), expected_ranks, "ranks after remove {at} of {n}");
            }
            for at in (0..=n).filter(|_| n < MAX_SIDES) {
                let mut ring = ring();
                ring.insert_at::<L>(at, 9, 2);
                let (mut expected, mut expected_ranks) = (vertices.clone(), ranks.clone());
                expected.insert(at, 9);
                expected_ranks.insert(at, 2);
                assert_eq!(ring.as_slice(), &expected[..], "insert at {at} of {n}");
                assert_eq!(
                    ring.vertices.to_vec(),
                    padded(&expected),
                    "padding after insert at {at} of {n}"
                );
                assert_eq!(ranks_of(&ring), expected_ranks, "ranks after insert at {at} of {n}");
            }
        }
    }
}
