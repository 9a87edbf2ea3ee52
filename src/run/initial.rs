//! Initial conditions: the perturbed hexagonal lattice (from the seed), then which cells
//! are of which population and, optionally, which carry a polar force. Chosen by the
//! run config's `initial`, `cluster_cells`, `polar_alpha` and `polar_angle`.
//! (A disk of half the tissue, s7's separated start, is `cluster` with `cluster_cells`
//! = n/2.)
//!
//! The two populations are the lattice's two cell types: the first (`CellType::FIRST`,
//! ζ = `zeta_first`, key `zeta_extensile`) and the second (`CellType::SECOND`, ζ =
//! `zeta_second`, key `zeta_contractile`).
//! The names are the paper's mixture's; an activity may have either sign (a passive
//! bulk is the first type with ζ = 0).

pub use super::config::{Initial, PolarAngle};
use super::RunConfig;
use crate::error::Result;
use crate::tissue::{cell_centre, CellType, Tissue, Vec2};
use rand::seq::SliceRandom;
use rand::Rng;
use rand_pcg::Pcg64;

/// The config's initial tissue, from the lattice its seed's generator builds.
pub fn initial_tissue(config: &RunConfig, rng: &mut Pcg64) -> Result<Tissue> {
    config.validate()?;
    let mut tissue = config.lattice_spec().build(rng)?;
    let n = tissue.n_cells();
    let second: Vec<usize> = match config.initial {
        Initial::Mixture => {
            let mut cells: Vec<usize> = (0..n).collect();
            cells.shuffle(rng);
            cells.split_off(n / 2)
        }
        Initial::PureFirst => Vec::new(),
        Initial::PureSecond => (0..n).collect(),
        Initial::Cluster => nearest_centre(&tissue, 0..n)
            .into_iter()
            .take(config.cluster_cells)
            .collect(),
        Initial::Stripes => nearest(&tissue, 0..n, |d| d.x.abs()).into_iter().take(n / 2).collect(),
        Initial::Pair => {
            let first = nearest_centre(&tissue, 0..n)[0];
            let second = nearest_centre(&tissue, tissue.junction_neighbours(first).map(|c| c as usize))[0];
            vec![first, second]
        }
    };
    let mut is_second = vec![false; n];
    for &c in &second {
        is_second[c] = true;
    }
    for (c, &s) in is_second.iter().enumerate() {
        if s {
            tissue.set_cell(c, CellType::SECOND, config.zeta_second);
        } else {
            tissue.set_cell(c, CellType::FIRST, config.zeta_first);
        }
    }
    if config.polar_alpha != 0.0 {
        let bbox = tissue.periodic_box();
        for c in (0..n).filter(|&c| is_second[c]) {
            let theta = match config.polar_angle {
                PolarAngle::Random => rng.random::<f64>() * std::f64::consts::TAU,
                PolarAngle::Apart => {
                    let other = if c == second[0] { second[1] } else { second[0] };
                    let away = bbox.minimum_image(cell_centre(&tissue, c) - cell_centre(&tissue, other));
                    away.y.atan2(away.x)
                }
            };
            tissue.set_polarity(c, config.polar_alpha, theta);
        }
    }
    Ok(tissue)
}

/// `cells`, nearest the box centre first (ties by index).
fn nearest_centre(tissue: &Tissue, cells: impl IntoIterator<Item = usize>) -> Vec<usize> {
    nearest(tissue, cells, |d| d.norm())
}

/// `cells` ordered by `distance` of their centre's offset from the box centre (the
/// minimum image), smallest first (ties by index).
fn nearest(tissue: &Tissue, cells: impl IntoIterator<Item = usize>, distance: impl Fn(Vec2) -> f64) -> Vec<usize> {
    let bbox = tissue.periodic_box();
    let centre = Vec2::new(0.5 * bbox.lx, 0.5 * bbox.ly);
    let mut by_distance: Vec<(f64, usize)> = cells
        .into_iter()
        .map(|c| (distance(bbox.minimum_image(cell_centre(tissue, c) - centre)), c))
        .collect();
    by_distance.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    by_distance.into_iter().map(|(_, c)| c).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::largest_cluster;
    use rand::SeedableRng;

    fn config(initial: Initial) -> RunConfig {
        RunConfig {
            lattice: [16, 16],
            initial,
            zeta_first: 0.0,
            zeta_second: -0.3,
            seed: 5,
            ..RunConfig::default()
        }
    }

    fn build(c: &RunConfig) -> Tissue {
        initial_tissue(c, &mut Pcg64::seed_from_u64(c.seed)).unwrap()
    }

    fn second(t: &Tissue) -> Vec<usize> {
        (0..t.n_cells())
            .filter(|&c| t.cell_types()[c] == CellType::SECOND)
            .collect()
    }

    #[test]
    fn pure_tissues_are_all_one_population_with_its_activity() {
        let t = build(&config(Initial::PureFirst));
        assert!(second(&t).is_empty() && t.activities().iter().all(|&z| z == 0.0));
        let t = build(&config(Initial::PureSecond));
        assert_eq!(second(&t).len(), 256);
        assert!(t.activities().iter().all(|&z| z == -0.3));
        assert!(t.polar_activities().iter().all(|&a| a == 0.0));
    }

    #[test]
    fn the_mixture_is_a_random_half() {
        // (That it is the same tissue as before initial conditions existed is the
        // determinism guard's: its core part's digest did not change.)
        let t = build(&config(Initial::Mixture));
        let half = second(&t);
        assert_eq!(half.len(), 128);
        let low = half.iter().filter(|&&c| c < 128).count();
        assert!((40..=88).contains(&low), "{low} of the half among the first 128 cells");
    }

    #[test]
    fn a_cluster_is_the_cells_nearest_the_centre_one_connected_round_patch() {
        let c = RunConfig {
            cluster_cells: 64,
            ..config(Initial::Cluster)
        };
        let t = build(&c);
        let bbox = t.periodic_box();
        let centre = Vec2::new(0.5 * bbox.lx, 0.5 * bbox.ly);
        let distance = |c: usize| bbox.minimum_image(cell_centre(&t, c) - centre).norm();
        let inside = second(&t);
        assert_eq!(inside.len(), 64);
        let farthest_in = inside.iter().map(|&c| distance(c)).fold(0.0, f64::max);
        let nearest_out = (0..256)
            .filter(|c| !inside.contains(c))
            .map(distance)
            .fold(f64::INFINITY, f64::min);
        assert!(farthest_in <= nearest_out, "{farthest_in} > {nearest_out}");
        // One piece, and round: 64 cells of area ~1 fill a disc of radius √(64/π) ≈ 4.5.
        assert_eq!(largest_cluster(&t, CellType::SECOND), 64);
        assert!(
            farthest_in < 1.25 * (64.0 / std::f64::consts::PI).sqrt(),
            "{farthest_in}"
        );
        assert!(inside.iter().all(|&c| t.activities()[c] == -0.3));
    }

    #[test]
    fn stripes_are_the_half_nearest_the_centre_line_two_bands_across_the_box() {
        let t = build(&config(Initial::Stripes));
        let bbox = t.periodic_box();
        let offset = |c: usize| bbox.minimum_image(cell_centre(&t, c) - Vec2::new(0.5 * bbox.lx, 0.0)).x;
        let inside = second(&t);
        assert_eq!(inside.len(), 128);
        let widest_in = inside.iter().map(|&c| offset(c).abs()).fold(0.0, f64::max);
        let nearest_out = (0..256)
            .filter(|c| !inside.contains(c))
            .map(|c| offset(c).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(widest_in <= nearest_out, "{widest_in} > {nearest_out}");
        // A band half the box wide (about a quarter of lx each side, to within a
        // cell's half-width of 0.54), centred on the line: its mean offset is near 0.
        assert!(
            (widest_in - 0.25 * bbox.lx).abs() < 0.6,
            "{widest_in} vs lx/4 = {}",
            0.25 * bbox.lx
        );
        let mean_offset = inside.iter().map(|&c| offset(c)).sum::<f64>() / 128.0;
        assert!(mean_offset.abs() < 0.1, "{mean_offset}");
        // Each stripe is one piece spanning the box: every row of cells meets both.
        assert_eq!(largest_cluster(&t, CellType::SECOND), 128);
        assert_eq!(largest_cluster(&t, CellType::FIRST), 128);
        // (The lattice's rows are 0.93 apart and its perturbation 0.03: by height, every
        // 16 cells are a row.)
        let mut by_height: Vec<usize> = (0..256).collect();
        by_height.sort_by(|&a, &b| cell_centre(&t, a).y.total_cmp(&cell_centre(&t, b).y));
        for (row, cells) in by_height.chunks(16).enumerate() {
            let n_in = cells.iter().filter(|c| inside.contains(c)).count();
            assert!(
                (7..=9).contains(&n_in),
                "row {row}: {n_in} of its 16 cells in the stripe"
            );
        }
        // Two straight interfaces of length ly each (a mixture's is about half its
        // junctions): the cells at them are about 4 of every 16 in a row.
        let unlike: usize = (0..256)
            .filter(|&c| {
                t.junction_neighbours(c)
                    .any(|d| t.cell_types()[d as usize] != t.cell_types()[c])
            })
            .count();
        assert!((56..=72).contains(&unlike), "{unlike} cells at an interface");
    }

    #[test]
    fn a_disk_of_half_the_tissue_is_a_cluster_of_n_over_2() {
        let c = RunConfig {
            cluster_cells: 128,
            ..config(Initial::Cluster)
        };
        let t = build(&c);
        assert_eq!(second(&t).len(), 128);
        assert_eq!(largest_cluster(&t, CellType::SECOND), 128);
        assert_eq!(largest_cluster(&t, CellType::FIRST), 128);
    }

    #[test]
    fn a_pair_is_two_neighbours_at_the_centre_pushed_apart() {
        let c = RunConfig {
            polar_alpha: 0.1,
            polar_angle: PolarAngle::Apart,
            ..config(Initial::Pair)
        };
        let t = build(&c);
        let pair = second(&t);
        assert_eq!(pair.len(), 2);
        assert!(t.junction_neighbours(pair[0]).any(|c| c as usize == pair[1]));
        let bbox = t.periodic_box();
        for (&a, &b) in [(&pair[0], &pair[1]), (&pair[1], &pair[0])] {
            let away = bbox.minimum_image(cell_centre(&t, a) - cell_centre(&t, b)).normalize();
            let theta = t.polar_angles()[a];
            let n = Vec2::new(theta.cos(), theta.sin());
            assert!(
                (n.dot(&away) - 1.0).abs() < 1e-12,
                "cell {a} points {n:?}, away is {away:?}"
            );
            assert_eq!(t.polar_activities()[a], 0.1);
        }
        let polar = (0..256).filter(|&c| t.polar_activities()[c] != 0.0).count();
        assert_eq!(polar, 2, "only the pair is polar");
    }

    #[test]
    fn random_polar_angles_are_drawn_for_the_second_population_only() {
        let c = RunConfig {
            polar_alpha: 0.05,
            ..config(Initial::Cluster)
        };
        let t = build(&c);
        let inside = second(&t);
        let angles: Vec<f64> = inside.iter().map(|&c| t.polar_angles()[c]).collect();
        assert!(angles.iter().all(|a| (0.0..std::f64::consts::TAU).contains(a)));
        let mean_direction = angles.iter().map(|a| Vec2::new(a.cos(), a.sin())).sum::<Vec2>() / 64.0;
        assert!(
            mean_direction.norm() < 0.4,
            "64 uniform angles: |mean| ~ 1/8, got {mean_direction:?}"
        );
        for c in (0..256).filter(|c| !inside.contains(c)) {
            assert_eq!(t.polar_activities()[c], 0.0);
        }
    }

    #[test]
    fn bad_initial_keys_are_named() {
        let bad = [
            (
                RunConfig {
                    cluster_cells: 0,
                    ..config(Initial::Cluster)
                },
                "cluster_cells",
            ),
            (
                RunConfig {
                    cluster_cells: 256,
                    ..config(Initial::Cluster)
                },
                "cluster_cells",
            ),
            (
                RunConfig {
                    polar_alpha: f64::NAN,
                    ..config(Initial::Pair)
                },
                "polar_alpha",
            ),
            (
                RunConfig {
                    polar_alpha: 0.1,
                    ..config(Initial::PureFirst)
                },
                "polar_alpha",
            ),
            (
                RunConfig {
                    polar_angle: PolarAngle::Apart,
                    ..config(Initial::Cluster)
                },
                "polar_angle",
            ),
        ];
        for (c, key) in bad {
            let e = c.validate().unwrap_err().to_string();
            assert!(e.contains(&format!("`{key}`")), "{key}: {e}");
        }
    }
}
