//! The `caging` command as a process for the end-to-end suite (exit codes, files left behind by
//! a killed run). Its `main` is the binary's (`app/src/main.rs`) line for line, so the suite can
//! spawn it without depending on whether `target/debug/caging` was built, or is stale.

fn main() {
    let code = caging_app::cli::run(
        std::env::args_os().collect(),
        &mut std::io::stdout(),
        &mut std::io::stderr(),
    );
    std::process::exit(code);
}
