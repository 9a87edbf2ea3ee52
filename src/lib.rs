//! cellsort: a periodic active nematic vertex model and the harness that reproduces
//! *Cell Sorting in an Active Nematic Vertex Model* (Rozman & Yeomans). See
//! ARCHITECTURE.md for the map.

mod bench;
pub mod cli;
mod error;
mod experiments;
mod forces;
mod jobs;
pub mod kernel;
mod lanes;
mod layout;
mod measure;
mod params;
mod plot;
mod run;
mod sim;
mod tissue;

pub use error::{Error, Result};
pub use experiments::{
    find as find_experiment, make_figures, registry, rejudge_committed, verdict_lines, verdict_snapshot,
    verify_committed, Check, Claim, ClaimPart, ClaimsFile, Experiment, Figure, FigureOptions, Resimulate, RunRef,
    Scale, Table, Tabled, Verdict,
};
pub use forces::elastic::Elastic;
pub use forces::{compute_forces, ForceBuffers, ForceTerms};
pub use jobs::{run_key, Cache, RunData};
pub use measure::{
    area_stats, directors, largest_cluster, largest_cluster_cells, neighbour_sets, segregation_index, CentreTracker,
};
pub use params::ModelParams;
pub use run::{
    check_model_version, code_version, default_checkpoint_every, execute, guard_digest, random_mixture, run_in_dir,
    sha256_hex, start, tissue_digest, Checkpoint, RunConfig, RunOptions, RunOutput, RunState, Sample, TissueState,
    MODEL_VERSION,
};
pub use sim::{Simulation, Stage, T1Stats};
pub use tissue::{
    cell_centre, cell_shape, hexagon_side, CellShape, CellType, LatticeSpec, PeriodicBox, T1Refusal, Tissue,
    TopologyError, Vec2, MAX_SIDES,
};
