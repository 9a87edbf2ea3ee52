//! End-to-end physics checks of the simulator, against independent math and the
//! paper's headline behaviour. Sizes are small so the whole file runs in about a minute.

use cellsort::{
    cell_shape, compute_forces, execute, random_mixture, segregation_index, tissue_digest, CellType, Elastic,
    ForceBuffers, ModelParams, RunConfig, Simulation, Tissue, Vec2,
};
use rand::SeedableRng;
use rand_pcg::Pcg64;

fn mixture(nx: usize, ny: usize, zeta_e: f64, zeta_c: f64, seed: u64) -> Simulation {
    let config = RunConfig {
        lattice: [nx, ny],
        zeta_first: zeta_e,
        zeta_second: zeta_c,
        seed,
        ..RunConfig::default()
    };
    let mut rng = Pcg64::seed_from_u64(seed);
    Simulation::new(random_mixture(&config, &mut rng).unwrap(), config.model()).unwrap()
}

/// Central finite differences of e_VM at every vertex against the computed forces of a
/// passive copy of the tissue.
fn check_passive_forces(tissue: &Tissue, params: &ModelParams) {
    let mut passive = tissue.clone();
    for c in 0..passive.n_cells() {
        passive.set_cell(c, CellType(0), 0.0);
    }
    let mut buf = ForceBuffers::default();
    compute_forces(&passive, params, 0.0, &mut buf);
    let elastic = Elastic::from(params);
    let h = 1e-6;
    let mut probe = passive.clone();
    let mut worst: f64 = 0.0;
    for (v, force) in buf.forces.iter().enumerate() {
        let r = passive.positions()[v];
        for axis in 0..2 {
            let mut step = Vec2::zeros();
            step[axis] = h;
            probe.set_position(v, r + step);
            let up = elastic.energy(&probe);
            probe.set_position(v, r - step);
            let down = elastic.energy(&probe);
            probe.set_position(v, r);
            worst = worst.max((-(up - down) / (2.0 * h) - force[axis]).abs());
        }
    }
    assert!(worst < 1e-7, "passive force differs from −∇e_VM by {worst}");
}

#[test]
fn passive_forces_are_the_energy_gradient_after_many_t1s() {
    let mut sim = mixture(8, 8, 0.1, -0.4, 3);
    sim.advance(200_000, 10_000).unwrap();
    let t1s = sim.t1_stats().made;
    assert!(t1s > 1000, "expected many T1s, got {t1s}");
    check_passive_forces(sim.tissue(), sim.params());
}

#[test]
fn topology_invariants_hold_through_thousands_of_t1s() {
    let mut sim = mixture(12, 12, 0.2, -0.4, 5);
    let mut checks = 0;
    while sim.t1_stats().made < 20_000 {
        sim.advance(5_000, 0).unwrap();
        sim.tissue()
            .check_topology()
            .unwrap_or_else(|e| panic!("after {} T1s: {e}", sim.t1_stats().made));
        checks += 1;
        assert!(checks < 200, "too few T1s: {:?}", sim.t1_stats());
    }
    // The net active force on every cell is zero (vertex forces of an active-only model).
    let t = sim.tissue();
    let active_only = ModelParams {
        k_area: 0.0,
        k_perimeter: 0.0,
        ..*sim.params()
    };
    for cell in 0..t.n_cells() {
        let mut one = t.clone();
        for c in 0..one.n_cells() {
            let zeta = if c == cell { t.activities()[c] } else { 0.0 };
            one.set_cell(c, t.cell_types()[c], zeta);
        }
        let mut buf = ForceBuffers::default();
        compute_forces(&one, &active_only, 0.0, &mut buf);
        let net: Vec2 = t.cell_vertices(cell).iter().map(|&v| buf.forces[v as usize]).sum();
        assert!(net.norm() < 1e-14, "cell {cell}: net active force {net}");
        if cell > 20 {
            break;
        }
    }
    let _ = cell_shape(t, 0);
}

fn run_digest(seed: u64) -> String {
    let config = RunConfig {
        lattice: [8, 8],
        t_end: 500.0,
        sample_every: 100.0,
        seed,
        ..RunConfig::default()
    };
    let out = execute(&config, &indicatif::ProgressBar::hidden()).unwrap();
    tissue_digest(out.simulation.tissue())
}

#[test]
fn same_seed_is_bit_identical_and_another_seed_is_not() {
    let a = run_digest(7);
    assert_eq!(a, run_digest(7));
    assert_ne!(a, run_digest(8));
    insta::with_settings!({ snapshot_path => "../expected", prepend_module_to_snapshot => false }, {
        insta::assert_snapshot!("digest_8x8_t500_seed7", a);
    });
}

/// SI of a 16 × 16 mixture (seed 1) at t = 0 and at t = 2×10⁴.
fn si_from_start_to_2e4(zeta_e: f64, zeta_c: f64) -> (f64, f64) {
    let mut sim = mixture(16, 16, zeta_e, zeta_c, 1);
    let start = segregation_index(sim.tissue());
    sim.advance(2_000_000, 100_000).unwrap();
    (start, segregation_index(sim.tissue()))
}

// The margins below come from the fig1 replicates (16 × 16 at t = 2×10⁴, in the scale
// study's runs): at (ζe, ζc) = (0.1, −0.4) SI rises from 0.50 (seed-to-seed spread 0.025)
// to 0.74 (spread 0.01–0.03), so "a rise of more than 0.1, to above 0.6" is several
// spreads from both the measured value and no sorting. Without extensile activity no T1
// happens at all (0 in every ζe = 0 run), so SI does not change; 0.03 is a margin for
// a future model with rare passive T1s, not for noise.

#[test]
fn extensile_contractile_mixture_sorts() {
    let (start, end) = si_from_start_to_2e4(0.1, -0.4);
    assert!(
        end > 0.6 && end - start > 0.1,
        "SI {start:.3} → {end:.3} by t = 2e4 (ζe = 0.1, ζc = −0.4): expected a rise of more than 0.1, to above 0.6"
    );
}

#[test]
fn without_extensile_activity_there_is_no_sorting() {
    let (start, end) = si_from_start_to_2e4(0.0, -0.4);
    assert!(
        (end - start).abs() < 0.03,
        "SI {start:.3} → {end:.3} by t = 2e4 (ζe = 0, ζc = −0.4): expected no change beyond 0.03"
    );
}
