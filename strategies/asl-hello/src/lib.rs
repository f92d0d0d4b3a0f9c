//! A strategy written in an `.asl` file (`hello.asl`), included at compile time with
//! `include_asl!`. The file's `log_count/1` action runs here in Rust; every other action it
//! calls (`wave/1`) is the environment's.

use profeta_sdk::Strategy;
use profeta_sdk::syntax::Term;

/// The program of `hello.asl`, with `log_count` in Rust.
pub fn strategy() -> Strategy {
    profeta_sdk::include_asl!("hello.asl").rust_action("log_count", 1, log_count)
}

/// Logs the count it is given; fails on anything but an integer.
fn log_count(args: &[Term]) -> Result<(), String> {
    match args {
        [Term::Int(n)] => {
            profeta_sdk::host::info(&format!("count is now {n}"));
            Ok(())
        }
        other => Err(format!("log_count expects an integer, got {other:?}")),
    }
}

profeta_sdk::export_strategy!(strategy);

#[cfg(test)]
mod tests {
    use profeta_sdk::syntax::{Term, parse_agent};

    #[test]
    fn the_program_is_the_parsed_file_with_one_rust_action() {
        let compiled = super::strategy().compile();
        let mut parsed = parse_agent(include_str!("../hello.asl")).unwrap();
        parsed.actions[1].rust = true;
        assert_eq!(compiled.program, parsed);
        let actions: Vec<(&str, bool)> =
            compiled.program.actions.iter().map(|a| (a.name.as_str(), a.rust)).collect();
        assert_eq!(actions, [("wave", false), ("log_count", true)]);
        assert!(compiled.act(0, &[Term::Int(1)]).is_err(), "wave is not Rust code");
        let wrong = compiled.act(1, &[Term::Str("x".into())]);
        assert_eq!(wrong, Err("log_count expects an integer, got [Str(\"x\")]".to_string()));
    }
}
