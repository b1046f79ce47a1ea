//! The `pamkit` command line.

fn main() -> std::process::ExitCode {
    pamkit_cli::main()
}
