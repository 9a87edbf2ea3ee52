//! The time-step loop. One step (SPEC §1):
//! 1. geometry and forces of every cell (T1 candidates noted on the way);
//! 2. explicit Euler move of every vertex, r += Δt f;
//! 3. the T1 pass on junctions now shorter than ℓ_T1.
//!
//! Observers run between steps (see `crate::measure`); they never change the state.
//! The simulator does no file I/O.

use crate::error::{Error, Result};
use crate::forces::{compute_forces_in, ForceBuffers};
use crate::kernel::Kernel;
use crate::lanes::{self, Entry, LaneJob, Lanes};
use crate::params::ModelParams;
use crate::tissue::{cell_shape, T1Refusal, Tissue, Vec2};

/// T1 candidates are the junctions that the force pass (before the move) sees shorter
/// than ℓ_T1 + slack. A move changes a junction's length by at most 2·max_move, so the
/// list is complete when 2·max_move ≤ slack; otherwise the T1 pass scans every junction,
/// so no T1 is ever missed. The slack follows the previous step's largest move with
/// this safety factor, so that the list holds only junctions about to flip.
const SLACK_PER_MOVE: f64 = 4.0;
/// The smallest slack (a fraction of ℓ_T1).
const MIN_SLACK: f64 = 0.01;

/// Steps between regroupings of the cells into batches of similar side count (layout
/// only; see `Tissue::regroup`). Side counts drift slowly, and a regrouping (about
/// 0.1 ms for 1024 cells) costs about as much as twenty steps' T1 passes.
const REGROUP_EVERY: u64 = 1000;

/// The stages of a step, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    Forces,
    Move,
    T1,
}

/// Counters of the T1 pass, cumulative over the run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct T1Stats {
    /// T1s made.
    pub made: u64,
    /// T1s refused because a cell would be left with fewer than three sides.
    pub refused_too_few_sides: u64,
    /// T1s skipped because a vertex already took part in a T1 this step.
    pub skipped_busy_vertex: u64,
    /// T1s refused for other reasons (too many sides, degenerate topology).
    pub refused_other: u64,
    /// Steps in which vertices moved too far for the candidate list (full scan used).
    pub full_scans: u64,
    /// Junctions listed as T1 candidates by the force pass.
    pub candidates: u64,
    /// Candidates that were shorter than ℓ_T1 after the move.
    pub short: u64,
}

/// One step as a job for a kernel's entry (`lanes::Entry::run`).
struct Step<'a, M> {
    sim: &'a mut Simulation,
    mark: M,
}

impl<M: FnMut(Stage)> LaneJob for Step<'_, M> {
    type Output = ();
    #[inline(always)]
    fn run<L: Lanes>(self) {
        self.sim.step_in::<L>(self.mark)
    }
}

/// A tissue with its parameters and clock; advances by explicit Euler steps.
#[derive(Debug, Clone)]
pub struct Simulation {
    tissue: Tissue,
    params: ModelParams,
    step: u64,
    t1: T1Stats,
    buffers: ForceBuffers,
    /// Step index + 1 at which each vertex last took part in a T1.
    t1_stamp: Vec<u64>,
    t1_queue: Vec<[u32; 2]>,
    /// The largest vertex move of the last step.
    last_max_move: f64,
    /// The instruction set the steps run in (speed only: every kernel gives the same
    /// bits), checked against this CPU.
    kernel: Entry,
}

impl Simulation {
    pub fn new(tissue: Tissue, params: ModelParams) -> Result<Self> {
        params.validate()?;
        let n = tissue.n_vertices();
        Ok(Simulation {
            tissue,
            params,
            step: 0,
            t1: T1Stats::default(),
            buffers: ForceBuffers::default(),
            t1_stamp: vec![0; n],
            t1_queue: Vec::new(),
            last_max_move: f64::INFINITY,
            kernel: Entry::of(crate::kernel::chosen())?,
        })
    }

    /// The kernel the steps run in: [`crate::kernel::chosen`] unless set here.
    pub fn kernel(&self) -> Kernel {
        self.kernel.kernel()
    }

    /// Runs the steps in `kernel` (an error if this CPU cannot).
    pub fn set_kernel(&mut self, kernel: Kernel) -> Result<()> {
        self.kernel = Entry::of(kernel)?;
        Ok(())
    }

    pub fn tissue(&self) -> &Tissue {
        &self.tissue
    }
    pub fn params(&self) -> &ModelParams {
        &self.params
    }
    /// Steps taken so far.
    pub fn step_count(&self) -> u64 {
        self.step
    }
    /// t = steps · Δt.
    pub fn time(&self) -> f64 {
        self.step as f64 * self.params.dt
    }
    pub fn t1_stats(&self) -> T1Stats {
        self.t1
    }

    /// The largest vertex move of the last step (infinite before the first), which sets
    /// the next step's T1 candidate slack.
    pub fn last_max_move(&self) -> f64 {
        self.last_max_move
    }

    /// A simulation resumed from a checkpoint: the tissue, the clock, the T1 counters
    /// and the last step's largest move. Stepping it gives the same bits as stepping the
    /// simulation the checkpoint was taken from (the batch layout is rebuilt, and the
    /// forces do not depend on it; a T1 stamp matters only within its step).
    pub fn restore(tissue: Tissue, params: ModelParams, step: u64, t1: T1Stats, last_max_move: f64) -> Result<Self> {
        let mut sim = Simulation::new(tissue, params)?;
        sim.step = step;
        sim.t1 = t1;
        sim.last_max_move = last_max_move;
        Ok(sim)
    }

    /// One explicit Euler step: forces → move → T1s.
    pub fn step(&mut self) {
        self.step_marked(|_| {});
    }

    /// One step, calling `mark(stage)` as each stage ends (for the benchmark's
    /// breakdown; a no-op `mark` compiles away), in the simulation's kernel.
    #[inline(always)]
    pub fn step_marked(&mut self, mark: impl FnMut(Stage)) {
        let kernel = self.kernel;
        kernel.run(Step { sim: self, mark });
    }

    /// The step in lane type `L`, inlined into the kernel that calls it.
    #[inline(always)]
    fn step_in<L: Lanes>(&mut self, mut mark: impl FnMut(Stage)) {
        let slack = (SLACK_PER_MOVE * self.last_max_move).max(MIN_SLACK * self.params.t1_threshold);
        let candidate_length = self.params.t1_threshold + slack;
        compute_forces_in::<L>(&self.tissue, &self.params, candidate_length, &mut self.buffers);
        mark(Stage::Forces);
        let max_move = self.move_vertices::<L>();
        mark(Stage::Move);
        self.resolve_t1s::<L>(2.0 * max_move <= slack);
        self.last_max_move = max_move;
        self.step += 1;
        if self.step.is_multiple_of(REGROUP_EVERY) {
            self.tissue.regroup();
        }
        mark(Stage::T1);
    }

    /// Advances `n` steps, checking the state every `check_every` steps (0 = only at
    /// the end).
    pub fn advance(&mut self, n: u64, check_every: u64) -> Result<()> {
        for i in 1..=n {
            self.step();
            if check_every > 0 && i % check_every == 0 {
                self.check_sane()?;
            }
        }
        self.check_sane()
    }

    /// Returns a bound on the largest vertex displacement of the move (√2 times the
    /// largest displacement component).
    #[inline(always)]
    fn move_vertices<L: Lanes>(&mut self) -> f64 {
        lanes::euler_move::<L>(
            &mut self.tissue.positions,
            &self.buffers.forces,
            self.params.dt,
            &self.tissue.bbox,
        )
    }

    /// `complete`: the force pass's candidate list holds every junction that can now be
    /// shorter than ℓ_T1.
    #[inline(always)]
    fn resolve_t1s<L: Lanes>(&mut self, complete: bool) {
        let threshold = self.params.t1_threshold;
        let bbox = self.tissue.bbox;
        let positions = &self.tissue.positions;
        let threshold_squared = threshold * threshold;
        let short_now = |&[a, b]: &[u32; 2]| {
            bbox.minimum_image(positions[b as usize] - positions[a as usize])
                .norm_squared()
                < threshold_squared
        };
        self.t1_queue.clear();
        self.t1.candidates += self.buffers.short_junctions.len() as u64;
        if complete {
            // Branch-free compaction: about one candidate in six is short.
            let candidates = &self.buffers.short_junctions;
            self.t1_queue.resize(candidates.len(), [0, 0]);
            let mut kept = 0;
            for j in candidates {
                self.t1_queue[kept] = *j;
                kept += short_now(j) as usize;
            }
            self.t1_queue.truncate(kept);
        } else {
            self.t1.full_scans += 1;
            for ring in &self.tissue.rings {
                let vs = ring.as_slice();
                for k in 0..vs.len() {
                    let j = [vs[k], vs[(k + 1) % vs.len()]];
                    if j[0] < j[1] && short_now(&j) {
                        self.t1_queue.push(j);
                    }
                }
            }
        }
        // A canonical order, so that the T1s made do not depend on how they were found.
        self.t1_queue
            .sort_unstable_by_key(|&[a, b]| (a as u64) << 32 | b as u64);
        self.t1.short += self.t1_queue.len() as u64;
        let stamp = self.step + 1;
        for &[a, b] in &self.t1_queue {
            if self.t1_stamp[a as usize] == stamp || self.t1_stamp[b as usize] == stamp {
                self.t1.skipped_busy_vertex += 1;
                continue;
            }
            match self.tissue.t1_in::<L>(a, b, self.params.t1_new_length) {
                Ok(()) => {
                    self.t1.made += 1;
                    self.t1_stamp[a as usize] = stamp;
                    self.t1_stamp[b as usize] = stamp;
                }
                Err(T1Refusal::TooFewSides { .. }) => self.t1.refused_too_few_sides += 1,
                Err(_) => self.t1.refused_other += 1,
            }
        }
    }

    /// Stops the run if it has become unphysical: a vertex not finite, a vertex far from
    /// the centre of one of its cells, or a cell inverted or collapsed. The error names
    /// the step, the time and the cell. (Self-intersecting cells are counted, not
    /// fatal: see [`Simulation::self_intersecting_cells`].)
    pub fn check_sane(&self) -> Result<()> {
        let unstable = |cell, what: String| Error::Unstable {
            step: self.step,
            time: self.time(),
            cell,
            what,
        };
        if let Some(v) = self
            .tissue
            .positions
            .iter()
            .position(|r: &Vec2| !(r.x.is_finite() && r.y.is_finite()))
        {
            return Err(unstable(None, format!("vertex {v} has a non-finite position")));
        }
        let far = FAR_FROM_CELL * self.tissue.bbox.lx.min(self.tissue.bbox.ly);
        for c in 0..self.tissue.n_cells() {
            let polygon = self.tissue.cell_polygon(c);
            let centre = polygon.iter().sum::<Vec2>() / polygon.len() as f64;
            if let Some(k) = polygon.iter().position(|r| (r - centre).norm() > far) {
                return Err(unstable(
                    Some(c),
                    format!(
                        "vertex {} is {:.3} from its cell's centre (more than {far:.3}, {FAR_FROM_CELL} of the box)",
                        self.tissue.cell_vertices(c)[k],
                        (polygon[k] - centre).norm()
                    ),
                ));
            }
            let area = cell_shape(&self.tissue, c).area;
            if area.is_nan() || area <= 0.0 {
                return Err(unstable(
                    Some(c),
                    format!("cell area {area}: the cell is inverted or collapsed"),
                ));
            }
        }
        Ok(())
    }
}

/// A vertex farther than this fraction of the box's shorter side from the centre of one
/// of its cells means the run has blown up: the cell no longer fits the minimum-image
/// convention its geometry relies on. (Measured on 16 × 16 mixtures to t = 3×10³: the
/// farthest vertex is 1.7 from its centre at (ζe, ζc) = (0.1, −0.4) and 3.6 at
/// (0.8, −0.8); the bound there is 6.0.)
const FAR_FROM_CELL: f64 = 0.4;

impl Simulation {
    /// How many cells are self-intersecting (two of their sides cross: a bow-tie).
    /// Not an error: at the paper's activities such cells are common (see ARCHITECTURE.md,
    /// "Self-intersecting cells"), so the run records how many it saw.
    pub fn self_intersecting_cells(&self) -> usize {
        (0..self.tissue.n_cells())
            .filter(|&c| crossing_sides(&self.tissue.cell_polygon(c)).is_some())
            .count()
    }
}

/// Two sides of a polygon (not neighbours) that cross, if any: side k joins vertex k and
/// k + 1. Touching is not crossing.
fn crossing_sides(polygon: &[Vec2]) -> Option<(usize, usize)> {
    let n = polygon.len();
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp(&(b - o));
    let side = |k: usize| (polygon[k], polygon[(k + 1) % n]);
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let ((a, b), (c, d)) = (side(i), side(j));
            if cross(a, b, c) * cross(a, b, d) < 0.0 && cross(c, d, a) * cross(c, d, b) < 0.0 {
                return Some((i, j));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forces::compute_forces;
    use crate::tissue::LatticeSpec;
    use rand::SeedableRng;
    use rand_pcg::Pcg64;

    #[test]
    fn cells_away_from_the_box_edge_skip_the_minimum_image_with_the_same_bits() {
        // An active mix, warmed up until T1s are common; then every cell pushed the same
        // way, so that the tissue drifts through the box and vertices wrap all the time.
        let mut rng = Pcg64::seed_from_u64(5);
        let mut tissue = LatticeSpec {
            perturbation: 0.2,
            ..LatticeSpec::new(24, 24)
        }
        .build(&mut rng)
        .unwrap();
        for c in 0..tissue.n_cells() {
            let (kind, zeta) = if c % 2 == 0 { (0, 0.2) } else { (1, -0.4) };
            tissue.set_cell(c, crate::tissue::CellType(kind), zeta);
        }
        let params = ModelParams::default();
        let mut sim = Simulation::new(tissue, params).unwrap();
        sim.advance(20_000, 0).unwrap();
        for c in 0..sim.tissue.n_cells() {
            sim.tissue.set_polarity(c, 0.5, 0.3);
        }
        let t1s_before = sim.t1_stats().made;
        let forces = |t: &Tissue| {
            let mut out = ForceBuffers::default();
            compute_forces(t, &params, 0.02, &mut out);
            let bits = out.forces.iter().flat_map(|f| [f.x.to_bits(), f.y.to_bits()]);
            (bits.collect::<Vec<_>>(), out.batches)
        };
        let (mut raw, mut redone) = (0, 0);
        for step in 0..2 * REGROUP_EVERY + 500 {
            sim.step();
            if step % 25 == 0 {
                sim.tissue().check_topology().unwrap();
                let mut everywhere = sim.tissue().clone();
                for batch in &mut everywhere.slot_batches {
                    batch.seam = true;
                }
                let ((fast, batches), (reference, _)) = (forces(sim.tissue()), forces(&everywhere));
                assert_eq!(fast, reference, "step {step}");
                (raw, redone) = (raw + batches.raw, redone + batches.redone);
            }
        }
        // The drift (speed α = 0.5 for 25 time units) carries every cell across an edge.
        let t1s = sim.t1_stats().made - t1s_before;
        assert!(t1s > 100, "only {t1s} T1s");
        assert!(raw > 0, "no batch ever took raw differences");
        assert!(redone > 0, "no batch ever had to be redone");
    }

    #[test]
    fn passive_tissue_relaxes_with_non_increasing_energy() {
        let mut rng = Pcg64::seed_from_u64(11);
        let tissue = LatticeSpec {
            perturbation: 0.2,
            ..LatticeSpec::new(8, 8)
        }
        .build(&mut rng)
        .unwrap();
        let mut sim = Simulation::new(tissue, ModelParams::default()).unwrap();
        let elastic = crate::forces::elastic::Elastic::from(sim.params());
        let mut last = elastic.energy(sim.tissue());
        let first = last;
        for _ in 0..200 {
            sim.advance(10, 0).unwrap();
            let e = elastic.energy(sim.tissue());
            // Overdamped gradient flow; a T1 can only lower e by a term of order ℓ_T1.
            assert!(
                e <= last + 1e-12,
                "energy rose from {last} to {e} at step {}",
                sim.step_count()
            );
            last = e;
        }
        assert!(last < first, "the perturbed lattice should relax ({first} -> {last})");
    }

    #[test]
    fn a_bow_tie_cell_is_counted_and_a_far_vertex_stops_the_run_naming_the_cell() {
        let mut rng = Pcg64::seed_from_u64(1);
        let tissue = LatticeSpec::new(6, 6).build(&mut rng).unwrap();
        let sane = Simulation::new(tissue.clone(), ModelParams::default()).unwrap();
        sane.check_sane().unwrap();
        assert_eq!(sane.self_intersecting_cells(), 0);
        // Two neighbouring vertices of cell 14 swap places: in cell 14 and in the cell
        // across their junction, the two sides beside them cross.
        let mut bow_tie = tissue.clone();
        let ring = bow_tie.cell_vertices(14).to_vec();
        let (p, q) = (
            bow_tie.positions()[ring[1] as usize],
            bow_tie.positions()[ring[2] as usize],
        );
        bow_tie.set_position(ring[1] as usize, q);
        bow_tie.set_position(ring[2] as usize, p);
        let bow_tie = Simulation::new(bow_tie, ModelParams::default()).unwrap();
        assert_eq!(bow_tie.self_intersecting_cells(), 2);
        // A vertex thrown 7.5 along x in a 16 × 16 tissue (box 17.2 × 14.9, so the bound is
        // 0.4 · 14.9 = 5.96; its cells' centres follow it by about a sixth).
        let mut far = LatticeSpec::new(16, 16).build(&mut rng).unwrap();
        let v = far.cell_vertices(20)[0] as usize;
        far.set_position(v, far.positions()[v] + Vec2::new(7.5, 0.0));
        let err = Simulation::new(far, ModelParams::default())
            .unwrap()
            .check_sane()
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(&format!("vertex {v} is")) && err.contains("from its cell's centre"),
            "{err}"
        );
        assert!(err.contains("step 0 (t = 0)") && err.contains("(cell "), "{err}");
    }

    #[test]
    fn crossing_sides_finds_a_bow_tie_and_not_a_convex_or_concave_polygon() {
        let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(x, y)| Vec2::new(x, y));
        assert_eq!(crossing_sides(&square), None);
        let arrow = [(0.0, 0.0), (2.0, 1.0), (0.0, 2.0), (0.5, 1.0)].map(|(x, y)| Vec2::new(x, y));
        assert_eq!(crossing_sides(&arrow), None);
        let bow_tie = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)].map(|(x, y)| Vec2::new(x, y));
        assert_eq!(crossing_sides(&bow_tie), Some((0, 2)));
    }

    #[test]
    fn inverted_cell_stops_the_run_naming_it() {
        let mut rng = Pcg64::seed_from_u64(1);
        let mut tissue = LatticeSpec::new(4, 4).build(&mut rng).unwrap();
        // A mirror image of the tissue: every ring is now clockwise (negative area).
        let lx = tissue.periodic_box().lx;
        for v in 0..tissue.n_vertices() {
            let r = tissue.positions()[v];
            tissue.set_position(v, Vec2::new(lx - r.x, r.y));
        }
        let sim = Simulation::new(tissue, ModelParams::default()).unwrap();
        let err = sim.check_sane().unwrap_err().to_string();
        assert!(
            err.contains("step 0") && err.contains("inverted") && err.contains("(cell 0)"),
            "{err}"
        );
    }
}
