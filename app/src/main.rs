//! The `caging` binary: headless subcommands, or the viewer when run without arguments.

fn main() {
    let code = caging_app::cli::run(
        std::env::args_os().collect(),
        &mut std::io::stdout(),
        &mut std::io::stderr(),
    );
    std::process::exit(code);
}
