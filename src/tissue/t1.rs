//! T1 transitions (neighbour exchange).
//!
//! The paper's two-stage rule — collapse the short junction into a four-fold vertex,
//! then resolve that vertex the other way — amounts to one flip: the two cells that
//! shared junction (a, b) stop touching, the two cells at its ends become neighbours, and
//! the new junction of length ℓ'_T1 is perpendicular to the old one, on its midpoint.

use super::{Tissue, Vec2, MAX_SIDES};
use crate::lanes::{F64x8, Lanes};

/// Why a T1 was not made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum T1Refusal {
    /// A cell on the junction would be left with fewer than three sides.
    TooFewSides { cell: u32 },
    /// A cell at an end of the junction would exceed `MAX_SIDES` sides.
    TooManySides { cell: u32 },
    /// The local topology is not the ordinary two-cells-share-a-junction picture
    /// (only seen in tiny tissues where a cell meets itself across the box).
    Degenerate,
}

impl Tissue {
    /// Flips junction (a, b). Cells that shared the junction lose a vertex each; the
    /// cells at its ends gain one each. Cell indices are unchanged.
    pub fn t1(&mut self, a: u32, b: u32, new_length: f64) -> Result<(), T1Refusal> {
        self.t1_in::<F64x8>(a, b, new_length)
    }

    /// [`Self::t1`] inside the kernel of lane type `L` (see `Lanes::AVX512`).
    #[inline(always)]
    pub(crate) fn t1_in<L: Lanes>(&mut self, a: u32, b: u32, new_length: f64) -> Result<(), T1Refusal> {
        let (ca, cb) = (self.vertex_cells[a as usize], self.vertex_cells[b as usize]);
        // Two of a's cells also hold b (they share the junction); the third, cell_a,
        // sits at a's end, and cell_b at b's. Found by arithmetic rather than searches
        // (T1s are frequent and their cells unpredictable); only the checks branch.
        let others = |of: [u32; 3], [x, y, z]: [u32; 3]| of.map(|c| c != x && c != y && c != z);
        let (alone_a, alone_b) = (others(ca, cb), others(cb, ca));
        if alone_a.iter().filter(|&&x| x).count() != 1 || alone_b.iter().filter(|&&x| x).count() != 1 {
            return Err(T1Refusal::Degenerate);
        }
        let index = |alone: [bool; 3]| alone[1] as usize + 2 * alone[2] as usize;
        let (odd_a, odd_b) = (index(alone_a), index(alone_b));
        let (cell_a, cell_b) = (ca[odd_a], cb[odd_b]);
        let [p, q] = [[1, 2], [0, 2], [0, 1]][odd_a].map(|m| ca[m]);
        // c1 traverses a → b (it lies to the left of a → b), c2 traverses b → a.
        // `at1`, `at2`: where a sits in each.
        // Both are looked up and the tests combined without short cuts: which of the two
        // comes first is a coin toss, so a branch on it would mispredict.
        let (at_p, at_q) = (self.position_in(p, a), self.position_in(q, a));
        let b_follows = |c: u32, at: usize| {
            let ring = &self.rings[c as usize];
            ring.padded(cyclic(at + 1, ring.len())) == b
        };
        let (p_first, q_first) = (b_follows(p, at_p), b_follows(q, at_q));
        let (c1, c2, at1, at2) = if p_first {
            (p, q, at_p, at_q)
        } else {
            (q, p, at_q, at_p)
        };
        let r2 = &self.rings[c2 as usize];
        if (p_first == q_first) | (r2.padded(cyclic(at2 + r2.len() - 1, r2.len())) != b) {
            return Err(T1Refusal::Degenerate);
        }
        if cell_a == cell_b {
            return Err(T1Refusal::Degenerate);
        }
        for c in [c1, c2] {
            if self.rings[c as usize].len() <= 3 {
                return Err(T1Refusal::TooFewSides { cell: c });
            }
        }
        for c in [cell_a, cell_b] {
            if self.rings[c as usize].len() >= MAX_SIDES {
                return Err(T1Refusal::TooManySides { cell: c });
            }
        }

        // Topology. Around a: c1 (edge a1–a), c2 (edge a–a2), cell_a. Around b: c1
        // (edge b–b1), c2 (edge b2–b), cell_b. Afterwards a belongs to c1, cell_a,
        // cell_b and b to c2, cell_a, cell_b; cell_a reads a2, b, a, a1 and cell_b reads
        // b1, a, b, b2.
        // Every lookup happens before anything changes, so a refusal leaves no trace.
        let (at_a, at_b) = (self.position_in(cell_a, a), self.position_in(cell_b, b));
        let n2 = self.rings[c2 as usize].len();
        let at_b2 = cyclic(at2 + n2 - 1, n2);
        let r1 = &mut self.rings[c1 as usize];
        let at_b1 = cyclic(at1 + 1, r1.len());
        r1.remove_at::<L>(at_b1);
        self.rings[c2 as usize].remove_at::<L>(at2);
        // The ranks of a and b are set below, once their cells are known.
        self.rings[cell_a as usize].insert_at::<L>(at_a, b, 0);
        self.rings[cell_b as usize].insert_at::<L>(at_b, a, 0);
        for c in [cell_a, cell_b] {
            let sides = self.rings[c as usize].len() as u8;
            let recent = &mut self.recent_sides[c as usize];
            *recent = (*recent).max(sides);
        }
        replace(&mut self.vertex_cells[a as usize], c2, cell_b);
        replace(&mut self.vertex_cells[b as usize], c1, cell_a);
        // a and b changed cells, so their ranks in their rings may have changed. Where
        // they sit now: in c1 a is where it was, less one if b was before it; in c2 b
        // likewise; cell_a reads b, a and cell_b a, b from the insertion on.
        for (cell, v, at) in [
            (c1, a, at1 - (at1 > at_b1) as usize),
            (c2, b, at_b2 - (at_b2 > at2) as usize),
            (cell_a, b, at_a),
            (cell_a, a, at_a + 1),
            (cell_b, a, at_b),
            (cell_b, b, at_b + 1),
        ] {
            debug_assert_eq!(self.rings[cell as usize].padded(at), v);
            let rank = self.rank_of(cell, v);
            self.rings[cell as usize].set_rank(at, rank);
        }
        // Each ring changed from its edit on. a and b changed cells, so their slots are
        // re-derived too: in c1 a sits just before the removed b, in c2 b just before
        // the removed a, and in cell_a and cell_b both are at or after the insertion.
        let c1_from = if at_b1 == 0 { 0 } else { at1 };
        for (c, from) in [
            (c1, c1_from),
            (c2, at2.saturating_sub(1)),
            (cell_a, at_a),
            (cell_b, at_b),
        ] {
            self.refresh_slots_from::<L>(c as usize, from);
        }

        // Geometry: a moves towards c1 (left of the old a → b), b towards c2.
        let (pa, pb) = (self.positions[a as usize], self.positions[b as usize]);
        let d = self.bbox.minimum_image(pb - pa);
        let mid = pa + 0.5 * d;
        let len = d.norm();
        let left = if len > 0.0 {
            Vec2::new(-d.y, d.x) / len
        } else {
            Vec2::new(0.0, 1.0)
        };
        let half = 0.5 * new_length * left;
        self.positions[a as usize] = self.bbox.wrap(mid + half);
        self.positions[b as usize] = self.bbox.wrap(mid - half);
        Ok(())
    }
}

/// One T1 on its own, as the supplement's schematic (Fig. S1) shows it: the junction
/// whose midpoint is nearest the box centre, flipped by [`Tissue::t1`].
#[derive(Debug, Clone)]
pub struct T1Demo {
    pub before: Tissue,
    pub after: Tissue,
    /// The junction's two vertices (the new junction joins the same two).
    pub junction: [u32; 2],
    /// The cells that shared the junction (they stop touching): the schematic's 3 and 4.
    pub parted: [u32; 2],
    /// The cells at its ends (they become neighbours): the schematic's 1 and 2.
    pub joined: [u32; 2],
}

impl T1Demo {
    /// Flips the central junction of `tissue`, the new junction `new_length` long.
    pub fn of(tissue: &Tissue, new_length: f64) -> Result<T1Demo, T1Refusal> {
        let b = tissue.bbox;
        let centre = Vec2::new(b.lx / 2.0, b.ly / 2.0);
        let distance = |[u, v]: [u32; 2]| {
            let (ru, rv) = (tissue.positions[u as usize], tissue.positions[v as usize]);
            let mid = ru + b.minimum_image(rv - ru) / 2.0;
            b.minimum_image(mid - centre).norm()
        };
        // Every junction once, as (lower vertex, higher vertex).
        let mut junctions: Vec<[u32; 2]> = (0..tissue.n_cells())
            .flat_map(|c| {
                let ring = tissue.cell_vertices(c);
                (0..ring.len()).map(move |k| {
                    let (u, v) = (ring[k], ring[(k + 1) % ring.len()]);
                    [u.min(v), u.max(v)]
                })
            })
            .collect();
        junctions.sort_unstable();
        junctions.dedup();
        let junction = junctions
            .into_iter()
            .min_by(|&p, &q| distance(p).total_cmp(&distance(q)).then(p.cmp(&q)))
            .ok_or(T1Refusal::Degenerate)?;
        let [u, v] = junction;
        let (cu, cv) = (tissue.vertex_cells(u as usize), tissue.vertex_cells(v as usize));
        let shared: Vec<u32> = cu.iter().copied().filter(|c| cv.contains(c)).collect();
        let end = |cells: [u32; 3]| cells.into_iter().find(|c| !shared.contains(c));
        let (Some(end_u), Some(end_v), &[p, q]) = (end(cu), end(cv), &shared[..]) else {
            return Err(T1Refusal::Degenerate);
        };
        let mut after = tissue.clone();
        after.t1(u, v, new_length)?;
        Ok(T1Demo {
            before: tissue.clone(),
            after,
            junction,
            parted: [p, q],
            joined: [end_u, end_v],
        })
    }
}

/// k mod n for k < 2n, without a division.
#[inline(always)]
fn cyclic(k: usize, n: usize) -> usize {
    debug_assert!(k < 2 * n);
    if k >= n {
        k - n
    } else {
        k
    }
}

/// Replaces `old` by `new` in a vertex's cells, keeping them in increasing order
/// (branch-free: the three cells are distinct, so the middle one is what the smallest
/// and the largest leave).
fn replace(cells: &mut [u32; 3], old: u32, new: u32) {
    assert!(cells.contains(&old), "vertex-cell table out of date");
    let [x, y, z] = cells.map(|c| if c == old { new } else { c });
    let (lo, hi) = (x.min(y).min(z), x.max(y).max(z));
    *cells = [lo, x ^ y ^ z ^ lo ^ hi, hi];
}

#[cfg(test)]
mod tests {
    use crate::measure::neighbour_sets;
    use crate::tissue::LatticeSpec;
    use rand::SeedableRng;
    use rand_pcg::Pcg64;

    #[test]
    fn one_t1_swaps_neighbours_and_keeps_invariants() {
        let mut rng = Pcg64::seed_from_u64(3);
        let mut t = LatticeSpec::new(6, 6).build(&mut rng).unwrap();
        let (a, b) = (t.rings[7].as_slice()[0], t.rings[7].as_slice()[1]);
        let ca = t.vertex_cells(a as usize);
        let cb = t.vertex_cells(b as usize);
        let shared: Vec<u32> = ca.iter().copied().filter(|c| cb.contains(c)).collect();
        let end_a = *ca.iter().find(|c| !shared.contains(c)).unwrap();
        let end_b = *cb.iter().find(|c| !shared.contains(c)).unwrap();
        let before = neighbour_sets(&t);
        assert!(before[shared[0] as usize].contains(&shared[1]));
        assert!(!before[end_a as usize].contains(&end_b));
        let sides: Vec<usize> = (0..t.n_cells()).map(|c| t.cell_vertices(c).len()).collect();

        t.t1(a, b, 0.011).unwrap();
        t.check_topology().unwrap();
        let after = neighbour_sets(&t);
        assert!(
            !after[shared[0] as usize].contains(&shared[1]),
            "the cells that shared the junction stop touching"
        );
        assert!(
            after[end_a as usize].contains(&end_b),
            "the cells at its ends become neighbours"
        );
        for c in 0..t.n_cells() as u32 {
            let expected = sides[c as usize] as i64 - shared.contains(&c) as i64 + [end_a, end_b].contains(&c) as i64;
            assert_eq!(t.cell_vertices(c as usize).len() as i64, expected, "cell {c}");
        }
        let d = t
            .periodic_box()
            .minimum_image(t.positions()[b as usize] - t.positions()[a as usize]);
        assert!((d.norm() - 0.011).abs() < 1e-12, "new junction has length ℓ'_T1");
    }

    #[test]
    fn the_demonstration_flips_the_central_junction_perpendicular_on_its_midpoint() {
        use super::T1Demo;
        let mut rng = Pcg64::seed_from_u64(1);
        let t = LatticeSpec {
            perturbation: 0.0,
            ..LatticeSpec::new(6, 6)
        }
        .build(&mut rng)
        .unwrap();
        let d = T1Demo::of(&t, 0.4).unwrap();
        d.after.check_topology().unwrap();
        let (before, after) = (neighbour_sets(&d.before), neighbour_sets(&d.after));
        let [p, q] = d.parted;
        let [e, f] = d.joined;
        assert!(before[p as usize].contains(&q) && !after[p as usize].contains(&q));
        assert!(!before[e as usize].contains(&f) && after[e as usize].contains(&f));
        let b = t.periodic_box();
        let [u, v] = d.junction.map(|x| x as usize);
        let old = b.minimum_image(t.positions()[v] - t.positions()[u]);
        let new = b.minimum_image(d.after.positions()[v] - d.after.positions()[u]);
        // A regular hexagon's side, then the new length, at right angles.
        assert!((old.norm() - (2.0 / (3.0 * 3f64.sqrt())).sqrt()).abs() < 1e-12);
        assert!((new.norm() - 0.4).abs() < 1e-12);
        assert!(old.dot(&new).abs() < 1e-12);
        let mid = |r: &[crate::tissue::Vec2], d: crate::tissue::Vec2| b.wrap(r[u] + d / 2.0);
        assert!((mid(t.positions(), old) - mid(d.after.positions(), new)).norm() < 1e-12);
        // The central junction: no other junction's midpoint is nearer the centre.
        let centre = crate::tissue::Vec2::new(b.lx / 2.0, b.ly / 2.0);
        let near = b.minimum_image(mid(t.positions(), old) - centre).norm();
        for c in 0..t.n_cells() {
            let ring = t.cell_vertices(c);
            for k in 0..ring.len() {
                let (x, y) = (ring[k] as usize, ring[(k + 1) % ring.len()] as usize);
                let m = t.positions()[x] + b.minimum_image(t.positions()[y] - t.positions()[x]) / 2.0;
                assert!(b.minimum_image(m - centre).norm() >= near - 1e-12);
            }
        }
    }

    #[test]
    fn t1_keeps_the_tables_wherever_the_junction_sits_in_the_rings() {
        // Where a and b sit in the four rings decides which slots a T1 shifts and where
        // the ranks go (the wrap-around cases included): every rotation of each ring.
        let mut rng = Pcg64::seed_from_u64(3);
        let t0 = LatticeSpec::new(6, 6).build(&mut rng).unwrap();
        let (a, b) = (t0.cell_vertices(7)[0], t0.cell_vertices(7)[1]);
        let mut four: Vec<u32> = t0
            .vertex_cells(a as usize)
            .into_iter()
            .chain(t0.vertex_cells(b as usize))
            .collect();
        four.sort_unstable();
        four.dedup();
        assert_eq!(four.len(), 4);
        let base: Vec<Vec<u32>> = (0..t0.n_cells()).map(|c| t0.cell_vertices(c).to_vec()).collect();
        let sides: Vec<usize> = four.iter().map(|&c| base[c as usize].len()).collect();
        let mut after = None;
        for r in 0..sides.iter().product::<usize>() {
            let (mut rotated, mut rest) = (base.clone(), r);
            for (&c, &n) in four.iter().zip(&sides) {
                rotated[c as usize].rotate_left(rest % n);
                rest /= n;
            }
            let mut t = crate::tissue::Tissue::from_parts(
                t0.periodic_box(),
                t0.positions().to_vec(),
                rotated,
                t0.cell_types().to_vec(),
                t0.activities().to_vec(),
            )
            .unwrap();
            t.t1(a, b, 0.011).unwrap();
            t.check_topology().unwrap();
            // The same flip whatever the rotation: the same neighbours and positions.
            let state = (neighbour_sets(&t), t.positions().to_vec());
            assert_eq!(after.get_or_insert_with(|| state.clone()), &state, "rotation {r}");
        }
    }

    #[test]
    fn a_cell_grown_past_sixteen_sides_keeps_its_tables() {
        // Flipping the junctions that radiate from a cell's vertices gives it a side
        // each time; its ring then spans both halves of the vectorised table updates.
        let mut rng = Pcg64::seed_from_u64(5);
        let mut t = LatticeSpec::new(8, 8).build(&mut rng).unwrap();
        let cell = 27;
        let mut k = 0;
        while t.cell_vertices(cell).len() < 20 {
            let ring = t.cell_vertices(cell).to_vec();
            let a = ring[k % ring.len()];
            k += 1;
            // The other end of the junction at a that is not a side of the cell.
            let b = t
                .vertex_cells(a as usize)
                .iter()
                .filter(|&&c| c as usize != cell)
                .flat_map(|&c| {
                    let vs = t.cell_vertices(c as usize);
                    let at = vs.iter().position(|&v| v == a).unwrap();
                    [vs[(at + 1) % vs.len()], vs[(at + vs.len() - 1) % vs.len()]]
                })
                .find(|v| !ring.contains(v))
                .unwrap();
            let sides = ring.len();
            if t.t1(a, b, 0.011).is_ok() {
                assert_eq!(t.cell_vertices(cell).len(), sides + 1);
            }
            t.check_tables().unwrap();
            assert!(k < 200, "the cell stopped growing at {sides} sides");
        }
    }

    #[test]
    fn triangle_cannot_lose_a_side() {
        let mut rng = Pcg64::seed_from_u64(3);
        let mut t = LatticeSpec::new(6, 6).build(&mut rng).unwrap();
        // Flip the junctions of cell 0 until one of its neighbours is a triangle, then
        // check that the refusal names a too-small cell and changes nothing.
        let mut refused = false;
        for _ in 0..200 {
            let tri = (0..t.n_cells()).find(|&c| t.cell_vertices(c).len() == 3);
            if let Some(c) = tri {
                let vs = t.cell_vertices(c).to_vec();
                let before = t.clone();
                let err = t.t1(vs[0], vs[1], 0.011).unwrap_err();
                assert_eq!(err, super::T1Refusal::TooFewSides { cell: c as u32 });
                assert_eq!(t, before);
                t.check_topology().unwrap();
                refused = true;
                break;
            }
            let vs = t.cell_vertices(0).to_vec();
            let _ = t.t1(vs[0], vs[1], 0.011);
        }
        assert!(refused, "never produced a triangle to test");
    }
}
