//! The interpreter against the reference engine (`profeta_engine::reference`), cycle by
//! cycle: what each cycle records (actions, prints, warnings, events, plans, belief changes),
//! the intentions after it, how it ends (a fault and its message), and the beliefs at the end.
//! On the conformance programs, the benchmark programs at small sizes, and a few hundred
//! drawn programs that use every instruction.

use profeta_engine::reference::Agent as Reference;
use profeta_engine::{
    ActionRequest, Agent, Clock, Environment, Fault, IntentionView, Knowledge, Outcome, Quotas,
    Term, Trace,
};

/// Actions succeed, but those whose name starts with `fail`.
struct World;

impl Environment for World {
    fn act(&mut self, _: &mut Knowledge, req: ActionRequest<'_>) -> Result<Outcome, Fault> {
        Ok(match req.decl.name.starts_with("fail") {
            true => Outcome::Failed("told to".into()),
            false => Outcome::Done,
        })
    }
    fn guard(&mut self, _: &mut Knowledge, _: u32, _: &[Term]) -> Result<bool, Fault> {
        Ok(true)
    }
}

/// What both engines show of themselves.
trait Engine {
    fn cycle(&mut self, env: &mut dyn Environment) -> Result<bool, Fault>;
    fn take_trace(&mut self) -> Vec<Trace>;
    fn intentions(&self) -> Vec<IntentionView>;
    fn knowledge(&self) -> &Knowledge;
    fn is_idle(&self) -> bool;
    fn next_wake(&self) -> Option<u64>;
    fn set_clock(&mut self, clock: Clock);
}

macro_rules! engine {
    ($t:ty) => {
        impl Engine for $t {
            fn cycle(&mut self, env: &mut dyn Environment) -> Result<bool, Fault> {
                <$t>::cycle(self, env)
            }
            fn take_trace(&mut self) -> Vec<Trace> {
                <$t>::take_trace(self)
            }
            fn intentions(&self) -> Vec<IntentionView> {
                <$t>::intentions(self)
            }
            fn knowledge(&self) -> &Knowledge {
                &self.knowledge
            }
            fn is_idle(&self) -> bool {
                <$t>::is_idle(self)
            }
            fn next_wake(&self) -> Option<u64> {
                <$t>::next_wake(self)
            }
            fn set_clock(&mut self, clock: Clock) {
                <$t>::set_clock(self, clock)
            }
        }
    };
}
engine!(Agent);
engine!(Reference);

/// `_12` and `_3` alike: the two engines number variables their own way.
fn normal(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        out.push(c);
        if c == '_' && chars.peek().is_some_and(|d| d.is_ascii_digit()) {
            while chars.peek().is_some_and(|d| d.is_ascii_digit()) {
                chars.next();
            }
        }
    }
    out
}

/// One cycle as compared: its result, its trace, the intentions after it.
fn observe(engine: &mut dyn Engine, result: Result<bool, Fault>) -> String {
    let result = match result {
        Ok(worked) => format!("{worked}"),
        Err(fault) => format!("fault: {fault}"),
    };
    let trace: Vec<String> =
        engine.take_trace().iter().map(|t| normal(&format!("{t:?}"))).collect();
    let intentions: Vec<String> = engine
        .intentions()
        .iter()
        .map(|i| {
            let stack: Vec<String> = i
                .stack
                .iter()
                .map(|f| format!("{}@{} {}", f.plan, f.step, normal(&f.event)))
                .collect();
            format!("{} {:?} [{}]", i.id, i.state, stack.join(", "))
        })
        .collect();
    format!("{result}\n  trace: {}\n  intentions: {}", trace.join(" | "), intentions.join("; "))
}

/// Runs `source` on both engines within `quotas`, for at most `cycles` cycles, as `profeta
/// run` does with no scenario (time jumps to the next wake-up when all sleep). Panics at the
/// first cycle where they differ. Returns the cycles run and whether it ended in a fault.
fn agree(source: &str, quotas: Quotas, cycles: usize) -> (usize, Option<String>) {
    let program = profeta_syntax::parse_agent(source).unwrap_or_else(|e| panic!("{e}\n{source}"));
    let made = Agent::with_quotas("a", &program, quotas.clone());
    let reference = Reference::with_quotas("a", &program, quotas);
    let (mut ours, mut theirs) = match (made, reference) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(a), Err(b)) => {
            assert_eq!(a.to_string(), b.to_string(), "refused differently:\n{source}");
            return (0, Some(a.to_string()));
        }
        (a, b) => panic!("one refuses, one runs: {:?} / {:?}\n{source}", a.err(), b.err()),
    };
    let mut history: Vec<String> = Vec::new();
    let mut now = 0;
    for n in 0..cycles {
        let (a, b) = (ours.cycle(&mut World), theirs.cycle(&mut World));
        let (fault, worked) =
            (a.as_ref().err().map(|f| f.0.clone()), *a.as_ref().unwrap_or(&false));
        let (seen_a, seen_b) = (observe(&mut ours, a), observe(&mut theirs, b));
        if seen_a != seen_b {
            let recent = history.iter().rev().take(6).rev().cloned().collect::<Vec<_>>().join("\n");
            panic!(
                "cycle {n} differs:\ninterpreter: {seen_a}\nreference:   {seen_b}\n\nbefore:\n{recent}\n\nprogram:\n{source}"
            );
        }
        history.push(seen_a);
        if fault.is_some() {
            return (n + 1, fault);
        }
        if !worked {
            match (ours.is_idle(), ours.next_wake()) {
                (true, Some(wake)) if wake > now => {
                    now = wake;
                    let clock = Clock { ms: now, nanos: now as i64 * 1_000_000 };
                    ours.set_clock(clock);
                    theirs.set_clock(clock);
                }
                _ => break,
            }
        }
    }
    let beliefs = |e: &dyn Engine| e.knowledge().beliefs.to_strings(&e.knowledge().symbols);
    assert_eq!(beliefs(&ours), beliefs(&theirs), "beliefs at the end:\n{source}");
    (history.len(), None)
}

/// Every conformance program.
#[test]
fn conformance_programs_run_alike() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../strategies/conformance/asl");
    let mut files: Vec<_> =
        std::fs::read_dir(dir).expect("the conformance programs").flatten().collect();
    files.sort_by_key(|f| f.path());
    let mut n = 0;
    for file in files {
        let path = file.path();
        if path.extension().is_some_and(|e| e == "asl") {
            let source = std::fs::read_to_string(&path).expect("readable");
            let (cycles, _) = agree(&source, Quotas::default(), 100_000);
            assert!(cycles > 0, "{} ran", path.display());
            n += 1;
        }
    }
    assert!(n >= 20, "{n} conformance programs");
}

/// Every benchmark program, at a small size.
#[test]
fn benchmark_programs_run_alike() {
    for bench in profeta_bench::ALL {
        let source = bench.source(bench.small_size);
        let (cycles, fault) = agree(&source, Quotas::default(), 2_000_000);
        assert_eq!(fault, None, "{}", bench.name);
        assert!(cycles > 10, "{} ran", bench.name);
    }
}
