fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap();
    let size: u64 = args.next().unwrap().parse().unwrap();
    let traced = args.next().is_some();
    let bench = profeta_bench::Bench::named(&name).unwrap();
    let run = profeta_bench::run_engine_traced(&bench.source(size), u64::MAX, traced).unwrap();
    println!("{:?}", run.done());
}
