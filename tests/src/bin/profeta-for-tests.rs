//! The `profeta` command line, built with the tests: the in-process runs of
//! `profeta_tests::profeta` compile their components in worker processes of this executable,
//! as the real binary does with itself (cargo builds it before any test of this package).

fn main() {
    let (mut out, mut err) = (std::io::stdout(), std::io::stderr());
    let code = profeta_host::cli::main(std::env::args_os(), &mut out, &mut err);
    std::process::exit(code.into());
}
