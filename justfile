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
