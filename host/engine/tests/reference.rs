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

/// What both engines show of themselves, as compared.
trait Engine {
    fn cycle(&mut self) -> Result<bool, Fault>;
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
            fn cycle(&mut self) -> Result<bool, Fault> {
                <$t>::cycle(self, &mut World)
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

/// One cycle as compared: its result, its trace (the entries `shown` keeps), the intentions
/// after it.
fn observe(
    engine: &mut dyn Engine,
    result: Result<bool, Fault>,
    shown: fn(&Trace) -> bool,
) -> String {
    let result = match result {
        Ok(worked) => format!("{worked}"),
        Err(fault) => format!("fault: {fault}"),
    };
    let trace: Vec<String> = engine
        .take_trace()
        .iter()
        .filter(|t| shown(t))
        .map(|t| normal(&format!("{t:?}")))
        .collect();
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
    match (made, reference) {
        (Ok(mut a), Ok(mut b)) => lockstep(&mut a, &mut b, cycles, |_| true, source),
        (Err(a), Err(b)) => {
            assert_eq!(a.to_string(), b.to_string(), "refused differently:\n{source}");
            (0, Some(a.to_string()))
        }
        (a, b) => panic!("one refuses, one runs: {:?} / {:?}\n{source}", a.err(), b.err()),
    }
}

/// Runs `ours` and `theirs` side by side (see [`agree`]), comparing the trace entries `shown`
/// keeps.
fn lockstep(
    ours: &mut dyn Engine,
    theirs: &mut dyn Engine,
    cycles: usize,
    shown: fn(&Trace) -> bool,
    source: &str,
) -> (usize, Option<String>) {
    let mut history: Vec<String> = Vec::new();
    let mut now = 0;
    for n in 0..cycles {
        let (a, b) = (ours.cycle(), theirs.cycle());
        let (fault, worked) =
            (a.as_ref().err().map(|f| f.0.clone()), *a.as_ref().unwrap_or(&false));
        let (seen_a, seen_b) = (observe(ours, a, shown), observe(theirs, b, shown));
        if seen_a != seen_b {
            let recent = history.iter().rev().take(6).rev().cloned().collect::<Vec<_>>().join("\n");
            panic!(
                "cycle {n} differs:\nfirst:  {seen_a}\nsecond: {seen_b}\n\nbefore:\n{recent}\n\nprogram:\n{source}"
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
                    let clock = Clock { ms: now };
                    ours.set_clock(clock);
                    theirs.set_clock(clock);
                }
                _ => break,
            }
        }
    }
    let beliefs = |e: &dyn Engine| e.knowledge().beliefs.to_strings(&e.knowledge().symbols);
    assert_eq!(beliefs(ours), beliefs(theirs), "beliefs at the end:\n{source}");
    (history.len(), None)
}

/// Whether only the detailed trace records `entry` (how the agent reasons, not what it does).
fn is_detail(entry: &Trace) -> bool {
    matches!(
        entry,
        Trace::Event(_)
            | Trace::BeliefAdded(_)
            | Trace::BeliefRemoved(_)
            | Trace::PlanSelected { .. }
            | Trace::IntentionStarted(_)
            | Trace::IntentionEnded(_)
            | Trace::IntentionSuspended { .. }
            | Trace::IntentionResumed(_)
    )
}

/// The interpreter with the detailed trace on and off decides the same, cycle by cycle: the
/// trace is a hook that changes nothing else (what it records besides is compared too).
fn trace_changes_nothing(source: &str, quotas: Quotas, cycles: usize) {
    let program = profeta_syntax::parse_agent(source).unwrap_or_else(|e| panic!("{e}\n{source}"));
    let Ok(mut traced) = Agent::with_quotas("a", &program, quotas.clone()) else { return };
    let mut untraced = Agent::with_quotas("a", &program, quotas).expect("made once, made twice");
    untraced.set_detailed_trace(false);
    lockstep(&mut traced, &mut untraced, cycles, |t| !is_detail(t), source);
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
            // (The million-step tail recursion is compared for its first few thousand.)
            let (cycles, _) = agree(&source, Quotas::default(), 5_000);
            assert!(cycles > 0, "{} ran", path.display());
            trace_changes_nothing(&source, Quotas::default(), 5_000);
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
        trace_changes_nothing(&source, Quotas::default(), 2_000_000);
    }
}

/// A generator of small programs: xorshift with a fixed seed, so that every run draws the
/// same programs.
struct Draw(u64);

impl Draw {
    fn below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % n
    }

    fn pick<'a>(&mut self, choices: &[&'a str]) -> &'a str {
        choices[self.below(choices.len() as u64) as usize]
    }
}

/// One part of a drawn program, its names numbered `n`: its plans (and beliefs, rules) and
/// the goal that starts it. Each kind exercises other instructions.
fn drawn_part(draw: &mut Draw, n: usize) -> (String, String) {
    let bound = 2 + draw.below(8);
    let by = draw.pick(&["1", "2", "3"]);
    match draw.below(17) {
        // Tail-recursive loops over one or two numbers, from an integer or a float.
        0 => (
            format!("+!p{n}(K) : K < {bound} <- !p{n}(K + {by}).\n+!p{n}(K) <- .print(p{n}(K)).\n"),
            format!("!p{n}({})", draw.pick(&["0", "0.5", "-1"])),
        ),
        // A chain of distinct goals (no tail recursion: the triggers differ).
        1 => {
            let chain: String =
                (0..bound).map(|i| format!("+!g{n}_{i} <- !g{n}_{}.\n", i + 1)).collect();
            (format!("{chain}+!g{n}_{bound} <- .print(g{n}).\n"), format!("!g{n}_0"))
        }
        // Plans of one functor keyed by their first argument.
        2 => (
            format!(
                "+!h{n}(0) <- !h{n}(1).\n+!h{n}(1) : {bound} < 3 <- .print(h{n}(one)).\n\
                 +!h{n}(1) <- !h{n}(2).\n+!h{n}(X) : X < {bound} <- !h{n}(X + 1).\n\
                 +!h{n}(X) <- .print(h{n}(X)).\n"
            ),
            format!("!h{n}(0)"),
        ),
        // A counter churned with -+ and read in the context.
        3 => (
            format!(
                "c{n}(0).\n+!c{n} : c{n}(C) & C < {bound} <- -+c{n}(C + 1); !c{n}.\n\
                 +!c{n} : c{n}(C) <- .print(c{n}(C)).\n"
            ),
            format!("!c{n}"),
        ),
        // Non-tail recursion with results bound back.
        4 => (
            format!(
                "+!f{n}(N, F) : N > 1 <- !f{n}(N - 1, A); !f{n}(N - 2, B); F = A + B.\n\
                 +!f{n}(N, F) <- F = N.\n+!s{n} <- !f{n}({}, F); .print(fib{n}(F)).\n",
                bound.min(7)
            ),
            format!("!s{n}"),
        ),
        // Failure some levels down, recovered by a failure plan or not.
        5 => {
            let how = draw.pick(&[".fail", "1 > 2", "?nothing{n}", "!missing{n}", "fail_act{n}"]);
            let how = how.replace("{n}", &n.to_string());
            let recover = draw.pick(&[
                "-!m{n}(X) <- .print(recovered{n}(X)).",
                "-!m{n}(X)[error(E)] <- .print(err{n}(E)).",
                "-!t{n} <- .print(top{n}).",
                "",
            ]);
            let recover = recover.replace("{n}", &n.to_string());
            (
                format!(
                    "+!t{n} <- !m{n}(1); .print(after{n}).\n+!m{n}(X) <- !l{n}(X).\n\
                     +!l{n}(X) <- {how}; .print(unreached{n}).\n{recover}\n"
                ),
                format!("!t{n}"),
            )
        }
        // Rules over lists in a context, .findall and .count over rules, not and or.
        6 => (
            format!(
                "item{n}(1). item{n}(2). item{n}(3). item{n}(4).\n\
                 big{n}(X) :- item{n}(X) & X > {}.\nsmall{n}(X) :- item{n}(X) & not big{n}(X).\n\
                 len{n}([], 0).\nlen{n}([_ | T], L) :- len{n}(T, M) & L = M + 1.\n\
                 +!r{n} : .findall(X, big{n}(X), L) & len{n}(L, N) & .count(small{n}(_), C) <- .print(r{n}(L, N, C)); !q{n}.\n\
                 +!q{n} : (item{n}(9) | item{n}(2)) & not (item{n}(1) & item{n}(7)) <- .print(q{n}).\n",
                draw.below(4)
            ),
            format!("!r{n}"),
        ),
        // Test goals answered by a belief, a rule, a +? plan, or nothing.
        7 => (
            format!(
                "v{n}(3).\nw{n}(X, Y) :- Y = X * 2.\n\
                 +!u{n} <- ?v{n}(A); ?w{n}(A, B); ?d{n}(B, C); .print(u{n}(A, B, C)); ?none{n}(_).\n\
                 +?d{n}(B, C) <- C = B + 1.\n-!u{n} <- .print(u{n}failed).\n"
            ),
            format!("!u{n}"),
        ),
        // Belief events handled on the intention that caused them, and on their own.
        8 => (
            format!(
                "+!b{n} <- +e{n}(0); .print(b{n}).\n+e{n}(N) : N < {bound} <- -e{n}(N); +f{n}(N).\n\
                 +f{n}(N) <- -f{n}(N); +>e{n}(N + 1).\n+e{n}(N) <- .print(e{n}(N)).\n-e{n}(N) <- .print(gone{n}(N)).\n"
            ),
            format!("!b{n}"),
        ),
        // if / elif / else, while and for, with their bindings undone between iterations.
        9 => (
            format!(
                "k{n}(1). k{n}(2). k{n}(3).\n+!l{n}(X) <- if (X > 2) {{ .print(big{n}) }} elif (X == 2) {{ .print(two{n}) }} else {{ .print(small{n}) }};\n\
                 for (k{n}(Y)) {{ .print(k{n}(Y)) }};\n\
                 -+i{n}(0); while (i{n}(I) & I < {bound}) {{ -+i{n}(I + 1); Z = I }};\n\
                 .print(done{n}).\n+!z{n} <- !l{n}({}).\n",
                draw.below(4)
            ),
            format!("!z{n}"),
        ),
        // The library on lists and strings.
        10 => (
            format!(
                "+!y{n} <- .concat([1, 2], [{bound}], L); .length(L, N); .nth(1, L, E); .min(L, Lo); .max(L, Hi);\n\
                 .sort([c, a, b, 3, \"s\", f(1)], S); .member(M, L); .concat(\"a\", \"b\", T); .length(T, TL);\n\
                 .print(y{n}(L, N, E, Lo, Hi, S, M, T, TL)); .nth(9, L, Never).\n-!y{n} <- .print(y{n}failed).\n"
            ),
            format!("!y{n}"),
        ),
        // New intentions, and a watcher that finds one with .intend and acts on it.
        11 => {
            let act = draw.pick(&[".drop_intention", ".succeed_goal", ".fail_goal"]);
            (
                format!(
                    "+!o{n} <- !!x{n}(0); !!x{n}(10); !w{n}(0).\n+!x{n}(K) : K < {} <- !x{n}(K + 1).\n+!x{n}(K) <- .print(x{n}(K)).\n\
                     +!w{n}(K) : K == {} & .intend(x{n}(_)) <- .print(found{n}); {act}(x{n}(_)); .print(acted{n}).\n\
                     +!w{n}(K) : K < 8 <- !w{n}(K + 1).\n+!w{n}(K) <- .print(w{n}).\n-!x{n}(K) <- .print(failed{n}(K)).\n",
                    5 + bound,
                    draw.below(5)
                ),
                format!("!o{n}"),
            )
        }
        // Waiting for time and for an event.
        12 => (
            format!(
                "+!a{n} <- !!s{n}; .wait({{+sig{n}(X)}}, {}); .print(woke{n}(X)).\n+!s{n} <- .wait({}); +sig{n}({bound}).\n\
                 -!a{n} <- .print(timeout{n}).\n",
                10 * draw.below(4),
                10 * draw.below(3)
            ),
            format!("!a{n}"),
        ),
        // Annotations: sources, a trigger asking for them, removing one source.
        13 => (
            format!(
                "+!n{n} <- +m{n}(1)[src(a)]; +m{n}(1); -m{n}(1)[src(a)]; ?m{n}(V)[source(S)]; .print(n{n}(V, S)).\n\
                 +m{n}(X)[src(A)] <- .print(from{n}(A)).\n"
            ),
            format!("!n{n}"),
        ),
        // An atomic plan among interleaved intentions.
        14 => (
            format!(
                "+!at{n} <- !!i{n}(a); !!i{n}(b); !j{n}.\n+!i{n}(X) <- .print(i{n}(X, 1)); .print(i{n}(X, 2)).\n\
                 @j{n}[atomic] +!j{n} <- .print(j{n}(1)); .print(j{n}(2)); .print(j{n}(3)).\n"
            ),
            format!("!at{n}"),
        ),
        // Actions that succeed and fail, and the rest of the library.
        15 => (
            format!(
                "old{n}(1). old{n}(2).\n+!ac{n} <- go{n}(1, [a]); .my_name(Me); .random(R); .time(H, M, S);\n\
                 .abolish(old{n}(_)); .count(old{n}(_), C); .desire(ac{n}); .print(ac{n}(Me, C, H, M, S)); fail_go{n}.\n\
                 -!ac{n}[error(E)] <- .print(ac{n}(E)).\n"
            ),
            format!("!ac{n}"),
        ),
        // Arithmetic of every kind, = and =.., and relations over terms.
        _ => (
            format!(
                "+!e{n} <- X = 7 div 2; Y = 7 mod 3; Z = 7 / 2; W = 2 ** 3; V = -X; U = 1.5 + 2; f(a, [1]) =.. L;\n\
                 .print(e{n}(X, Y, Z, W, V, U, L)); b > a; \"x\" < f(1); [1, 2] = [H | R]; .print(e{n}(H, R)); X == 4.\n\
                 -!e{n}[error(E)] <- .print(e{n}(E)).\n"
            ),
            format!("!e{n}"),
        ),
    }
}

/// A program of one to four drawn parts, each started as an initial goal, as a new intention
/// (`!!`) or as a subgoal of a starter; and the quotas to run it within: the default ones,
/// or a small quota of beliefs tried, plans on a stack, nodes in a term or work in a cycle.
fn drawn_program(draw: &mut Draw) -> (String, Quotas) {
    let (mut source, mut starts) = (String::new(), Vec::new());
    let parts = 1 + draw.below(4) as usize;
    for n in 0..parts {
        let (plans, start) = drawn_part(draw, n);
        source.push_str(&plans);
        starts.push(start);
    }
    let mut starter = Vec::new();
    for start in &starts {
        match draw.below(3) {
            0 => source.push_str(&format!("{start}.\n")),
            1 => starter.push(format!("!{start}")),
            _ => starter.push(start.clone()),
        }
    }
    if !starter.is_empty() {
        source.push_str(&format!("!start.\n+!start <- {}.\n", starter.join("; ")));
    }
    let quotas = match draw.below(6) {
        0 => Quotas { matches_per_cycle: 1 + draw.below(4) as usize, ..Quotas::default() },
        1 => Quotas { stack_depth: 1 + draw.below(4) as usize, ..Quotas::default() },
        2 => Quotas { term_nodes: 2 + draw.below(4) as usize, ..Quotas::default() },
        _ => Quotas::default(),
    };
    (source, quotas)
}

/// 400 drawn programs ([`drawn_program`]) run alike.
#[test]
fn drawn_programs_run_alike() {
    let mut draw = Draw(0x2545_f491_4f6c_dd1d);
    let (mut cycles, mut faults) = (0, 0);
    for _ in 0..400 {
        let (source, quotas) = drawn_program(&mut draw);
        let (run, fault) = agree(&source, quotas.clone(), 5_000);
        trace_changes_nothing(&source, quotas, 5_000);
        assert!(run > 0, "refused at load: {fault:?}\n{source}");
        cycles += run;
        faults += usize::from(fault.is_some());
    }
    eprintln!("{cycles} cycles, {faults} faults");
    // Most run to their end, some meet a quota on the way.
    assert!(cycles > 10_000, "the programs ran: {cycles} cycles");
    assert!((10..=250).contains(&faults), "{faults} of 400 stopped by a quota");
}
