//! Perception to first actuator command, in the host, through a strategy component: the
//! time from a new percept (`obstacle(D)`) to the environment receiving `brake(D)`, when a
//! Rust guard in the component decides; next to the same reflex decided in AgentSpeak
//! (`seen(D)`, no call into the component), measured in the same run.
//!
//! `cargo bench -p profeta-tests --bench latency`
//!
//! Timing uses the wall clock: this measures the host, it decides nothing a robot does.

use std::time::{Duration, Instant};

use profeta_engine::{ActionRequest, Agent, Environment, Fault, Knowledge, Outcome, Term};
use profeta_host::sandbox::{Guest, Limits, Runtime};
use profeta_tests::component;

/// Percepts per series.
const SAMPLES: usize = 20_000;

/// Guards go to the component; the first action of a sample is timed.
struct Reflex<'a> {
    guest: &'a mut Guest,
    acted: Option<Instant>,
}

impl Environment for Reflex<'_> {
    fn act(&mut self, _: &mut Knowledge, _: ActionRequest<'_>) -> Result<Outcome, Fault> {
        self.acted.get_or_insert_with(Instant::now);
        Ok(Outcome::Done)
    }
    fn guard(&mut self, kb: &mut Knowledge, id: u32, args: &[Term]) -> Result<bool, Fault> {
        self.guest.guard(kb, id, args)
    }
}

fn main() {
    let runtime = Runtime::new(Limits::default()).expect("runtime");
    let (name, compiled) = runtime.compile_file(&component("bench-reflex")).expect("compiles");
    println!(
        "{:<34} {:>12} {:>12} {:>10}",
        "perception -> brake", "median (us)", "p99 (us)", "ratio"
    );
    let mut baseline = None;
    for (what, belief) in
        [("AgentSpeak guard (baseline)", "seen"), ("Rust guard in the component", "obstacle")]
    {
        let mut guest = runtime.instantiate(&name, &compiled).expect("instantiates");
        let mut agent = Agent::new(guest.program()).expect("valid");
        agent.set_detailed_trace(false);
        let times = series(&mut agent, &mut guest, belief);
        let (median, p99) = (times[times.len() / 2], times[times.len() * 99 / 100]);
        let base = *baseline.get_or_insert(median);
        println!(
            "{what:<34} {:>12.2} {:>12.2} {:>9.2}x",
            micros(median),
            micros(p99),
            median.as_secs_f64() / base.as_secs_f64()
        );
    }
}

/// Latencies of [`SAMPLES`] percepts `belief(D)`, sorted.
fn series(agent: &mut Agent, guest: &mut Guest, belief: &str) -> Vec<Duration> {
    let functor = agent.knowledge.symbols.intern(belief);
    let mut times = Vec::with_capacity(SAMPLES);
    for i in 0..SAMPLES {
        let percept = Term::structure(functor, vec![Term::Int((i % 250) as i64)]);
        let mut world = Reflex { guest: &mut *guest, acted: None };
        let start = Instant::now();
        agent.perceive(percept.clone());
        while world.acted.is_none() {
            agent.cycle(&mut world).expect("no fault");
        }
        times.push(world.acted.expect("acted") - start);
        // Let the intention finish and the percept go before the next sample.
        agent.forget(&percept);
        while agent.cycle(&mut world).expect("no fault") {}
    }
    times.sort();
    times
}

fn micros(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}
