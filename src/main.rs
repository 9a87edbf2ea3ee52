fn main() -> std::process::ExitCode {
    cellsort::cli::main()
}
