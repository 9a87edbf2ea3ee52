# cellsort recipes. Install just with `cargo install just`; every recipe is a plain
# cargo command, so nothing here is required.

# Run the test suite (what CI runs).
test:
    cargo test --release

# Measure ns per cell-step (1024 cells, warmed up, single thread).
bench *ARGS:
    cargo run --release -- bench {{ARGS}}

# Run one simulation from a TOML config into DIR.
simulate CONFIG DIR:
    cargo run --release -- simulate --config {{CONFIG}} --out {{DIR}}

# Make one figure at a scale (smoke | reduced | full).
figure NAME SCALE="reduced":
    cargo run --release -- figure {{NAME}} --scale {{SCALE}}

# Every figure at reduced scale, then the review page figures/README.md.
figures:
    cargo run --release -- figure all
    cargo run --release -- report

# Every claim at reduced scale against expected/claims-reduced.snap (non-zero exit on a difference).
validate:
    cargo run --release -- validate

# Submit an experiment's runs (full scale by default) to Slurm as a job array.
slurm NAME *ARGS:
    cargo run --release -- slurm {{NAME}} {{ARGS}}

# How an experiment's runs stand in the cache (full scale by default).
status NAME *ARGS:
    cargo run --release -- status {{NAME}} {{ARGS}}
