//! One benchmark program run once, for a profiler: `profile NAME SIZE [trace]` (with the
//! detailed trace when a third argument is given). Prints the program's `done(...)` line.

fn main() {
    let mut args = std::env::args().skip(1);
    let (Some(name), Some(size)) = (args.next(), args.next()) else {
        eprintln!("usage: profile NAME SIZE [trace]");
        std::process::exit(2);
    };
    let size: u64 = size.parse().expect("SIZE is a number");
    let traced = args.next().is_some();
    let bench = profeta_bench::Bench::named(&name).expect("a benchmark program");
    let run = profeta_bench::run_engine_traced(&bench.source(size), u64::MAX, traced);
    println!("{:?}", run.expect("the program runs").done());
}
