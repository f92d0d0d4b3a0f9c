//! The engine's fast paths against its general ones. Contexts of beliefs and comparisons are
//! solved by a loop of their own (the common case), everything else by the general search:
//! both must find the same first solution, after the same candidates; each such program runs
//! twice, once as written and once with a literal the loop does not take (`not absent`), which
//! sends the same context to the general search. A trigger of plain variables binds a ground
//! event's arguments directly, one with annotations is unified: both must bind the same. An
//! event holds its formula by value, so what is not a formula is refused where it comes in.
//! When the intention an event's plan goes on is the next to run, it is not queued only to
//! be taken off the queue, and a plan whose body is one goal runs that goal at once, without
//! being pushed: the reasoning, traced in detail cycle by cycle, must be the same as with
//! Jason's selection given explicitly, which turns both shortcuts off. A `-+b` that nothing
//! would see (no plan reacts, nobody waits, no detailed trace) is made without recording its
//! changes: the beliefs and the quota count must be as with them recorded. A plan of one goal
//! over its trigger's variables, run straight from its event when nothing is traced, or kept
//! on an intention that waits its turn in place of its frame, must leave every cycle's output
//! and intentions as the general cycle does, also when other intentions look for its goal or
//! end, fail or drop it. Last, 200 programs drawn from loops of those kinds by a seeded
//! generator, some with a watcher that drops, ends or fails another loop's goal, are run both
//! ways, within the default quotas and small ones.

use profeta_engine::{
    ActionRequest, Agent, Environment, Fault, JasonSelection, Knowledge, Outcome, Quotas, Term,
    Trace,
};

struct NoWorld;

impl Environment for NoWorld {
    fn act(&mut self, _: &mut Knowledge, _: ActionRequest<'_>) -> Result<Outcome, Fault> {
        unreachable!("these programs call no actions")
    }
    fn guard(&mut self, _: &mut Knowledge, _: u32, _: &[Term]) -> Result<bool, Fault> {
        unreachable!("these programs have no Rust guards")
    }
}

/// What `source` prints, or the fault that stopped it, within `quotas`.
fn run(source: &str, quotas: Quotas) -> Result<Vec<String>, String> {
    let program = profeta_syntax::parse_agent(source).expect("the program parses");
    let mut agent = Agent::with_quotas("test", &program, quotas).expect("a valid program");
    let mut printed = Vec::new();
    for _ in 0..1_000 {
        agent.cycle(&mut NoWorld).map_err(|fault| fault.0)?;
        for entry in agent.take_trace() {
            if let Trace::Print(line) = entry {
                printed.push(line);
            }
        }
        if agent.is_finished() {
            break;
        }
    }
    Ok(printed)
}

/// `source` as written, and with every `CONTEXT_END` marker turned into `& not absent`.
fn both_ways(
    source: &str,
    quotas: Quotas,
) -> (Result<Vec<String>, String>, Result<Vec<String>, String>) {
    let plain = source.replace(" CONTEXT_END", "");
    let general = source.replace(" CONTEXT_END", " & not absent");
    (run(&plain, quotas.clone()), run(&general, quotas))
}

const BACKTRACKING: &str = r#"
p(1). p(2). p(3).
q(2, a). q(3, b). q(3, c).
fact(0, zero). fact(1, one). fact(2, two).
!go.
+!go <- !pair; !none; !evaluated; !counted; !k(1); !k(5).
+!k(N) : N < 3 & N \== 2 CONTEXT_END <- .print(small(N)).
+!k(N) <- .print(big(N)).
+!pair : p(X) & q(X, Y) & Y \== a CONTEXT_END <- .print(pair(X, Y)).
+!none : p(X) & X > 2 & q(X, Y) & Y == d CONTEXT_END <- .print(wrong).
+!none <- .print(none).
+!evaluated : p(X) & X > 1 & fact(X mod 2, N) CONTEXT_END <- .print(evaluated(X, N)).
+!counted : p(X) & X >= 3 CONTEXT_END <- .print(counted(X)).
"#;

#[test]
fn the_loop_and_the_general_search_find_the_same_first_solution() {
    let (plain, general) = both_ways(BACKTRACKING, Quotas::default());
    let expected = ["pair(3,b)", "none", "evaluated(2,zero)", "counted(3)", "small(1)", "big(5)"];
    assert_eq!(plain.as_deref(), Ok(&expected.map(String::from)[..]));
    assert_eq!(plain, general);
}

#[test]
fn the_loop_counts_the_beliefs_it_tries_as_the_general_search_does() {
    // `p(X) & X > 4` tries all five beliefs before it finds p(5).
    let source =
        "p(1). p(2). p(3). p(4). p(5).\n!go.\n+!go : p(X) & X > 4 CONTEXT_END <- .print(X).";
    let within = Quotas { matches_per_cycle: 5, ..Quotas::default() };
    let (plain, general) = both_ways(source, within);
    assert_eq!(plain.as_deref(), Ok(&["5".to_string()][..]));
    assert_eq!(plain, general);
    let over = Quotas { matches_per_cycle: 4, ..Quotas::default() };
    let (plain, general) = both_ways(source, over);
    let fault = plain.expect_err("five beliefs tried, four allowed");
    assert!(fault.contains("beliefs tried in contexts in one cycle"), "{fault}");
    assert!(general.is_err());
}

/// Contexts of one belief the plan binds, then comparisons (`crate::context`), next to the
/// shapes that look like them and are not compiled (a repeated variable, one the trigger
/// binds, annotations).
const ONE_BELIEF: &str = r#"
p(1). p(2). p(3).
q(1, a). q(2.0, b). q(3, c).
s(x). s(1.5). s(2).
r(1, 2). r(2, 2).
t(a)[source(self)]. t(b)[source(other)].
!go.
+!go <- !first; !constant; !float; !mixed; !atom; !none; !twice; !bound(2); !annotated.
+!first : p(X) & X > 1 CONTEXT_END <- .print(first(X)).
+!constant : q(2, Y) CONTEXT_END <- .print(constant(Y)).
+!float : s(X) & X > 1 & X < 1.6 CONTEXT_END <- .print(float(X)).
+!mixed : q(K, V) & K > 1 & V \== b CONTEXT_END <- .print(mixed(K, V)).
+!atom : s(X) & X == x CONTEXT_END <- .print(atom(X)).
+!none : p(X) & X > 5 CONTEXT_END <- .print(wrong).
+!none <- .print(none).
+!twice : r(X, X) CONTEXT_END <- .print(twice(X)).
+!bound(N) : p(N) & N > 1 CONTEXT_END <- .print(bound(N)).
+!annotated : t(X)[source(other)] CONTEXT_END <- .print(annotated(X)).
"#;

#[test]
fn a_compiled_belief_context_finds_what_the_general_search_finds() {
    let (plain, general) = both_ways(ONE_BELIEF, Quotas::default());
    let expected = [
        "first(2)",
        "constant(b)",
        "float(1.5)",
        "mixed(3,c)",
        "atom(x)",
        "none",
        "twice(2)",
        "bound(2)",
        "annotated(b)",
    ];
    assert_eq!(plain.as_deref(), Ok(&expected.map(String::from)[..]));
    assert_eq!(plain, general);
}

#[test]
fn a_plain_trigger_binds_what_unification_binds() {
    // Trigger annotations make the trigger not plain: it is then unified with the event.
    let source = r#"
!g(1, f(a, [b, 2.5]), "s").
!g(x, [], y).
+!g(X, Y, Z) ANNOTS <- .print(X, Y, Z).
"#;
    let plain = run(&source.replace(" ANNOTS", ""), Quotas::default());
    let unified = run(&source.replace(" ANNOTS", "[source(self)]"), Quotas::default());
    let expected = ["1f(a,[b,2.5])s", "x[]y"];
    assert_eq!(plain.as_deref(), Ok(&expected.map(String::from)[..]));
    assert_eq!(plain, unified);
}

#[test]
fn an_external_goal_that_is_not_a_formula_is_refused_with_a_warning() {
    let program = profeta_syntax::parse_agent("+!go <- .print(went).").expect("parses");
    let mut agent = Agent::new(&program).expect("a valid program");
    agent.post_goal(Term::Int(5));
    let symbols = &mut agent.knowledge.symbols;
    let go = Term::Atom(symbols.intern("go"));
    agent.post_goal(go);
    let mut trace = Vec::new();
    for _ in 0..10 {
        agent.cycle(&mut NoWorld).expect("no fault");
        trace.extend(agent.take_trace());
    }
    let warned =
        trace.iter().any(|t| matches!(t, Trace::Warning(w) if w.contains("`5` is not a goal")));
    assert!(warned, "{trace:?}");
    assert!(trace.contains(&Trace::Print("went".into())), "the next goal still runs: {trace:?}");
}

/// Every cycle's detailed trace of `source` (and the fault that stopped it, if any), with
/// Jason's selection left to the engine (`explicit` false) or given to it.
fn reasoning(source: &str, quotas: Quotas, explicit: bool) -> (Vec<Vec<Trace>>, Option<String>) {
    let program = profeta_syntax::parse_agent(source).expect("the program parses");
    let mut agent = Agent::with_quotas("test", &program, quotas).expect("a valid program");
    if explicit {
        agent.set_selection(Box::new(JasonSelection));
    }
    let mut cycles = vec![agent.take_trace()];
    for _ in 0..1_000 {
        let outcome = agent.cycle(&mut NoWorld);
        cycles.push(agent.take_trace());
        match outcome {
            Err(fault) => return (cycles, Some(fault.0)),
            Ok(_) if agent.is_finished() => break,
            Ok(_) => {}
        }
    }
    (cycles, None)
}

const LONE_GOALS: &str = r#"
!count(0).
!other(0).
!fail(1).
+!count(N) : N < 5 <- !count(N + 1).
+!count(N) <- .print(counted(N)); !chain(a); !get(X); .print(got(X)); !big.
+!other(N) : N < 3 <- !other(N + 1).
+!other(N) <- .print(other(N)).
+!chain(A) <- !link(A, 1).
+!link(A, N) <- !end(f(A), N).
+!end(T, N) <- .print(end(T, N)).
+!get(X) <- !put(X).
+!put(7).
+!fail(N) <- !nowhere(N).
+!big <- !deep(0).
+!deep(N) : N < 4 <- !deep(N + 1); .print(back(N)).
+!deep(N) <- !bottom.
+!bottom <- !floor(x).
+!floor(X) <- .print(floor(X)).
"#;

#[test]
fn a_lone_goal_run_at_once_reasons_as_the_general_cycle_does() {
    let (fast, fault) = reasoning(LONE_GOALS, Quotas::default(), false);
    assert_eq!(fault, None);
    let prints: Vec<&Trace> =
        fast.iter().flatten().filter(|t| matches!(t, Trace::Print(_))).collect();
    let expected = [
        "counted(5)",
        "other(3)",
        "end(f(a),1)",
        "got(7)",
        "floor(x)",
        "back(3)",
        "back(2)",
        "back(1)",
        "back(0)",
    ];
    let shown: Vec<String> = prints
        .iter()
        .map(|t| match t {
            Trace::Print(line) => line.clone(),
            _ => unreachable!(),
        })
        .collect();
    let mut sorted = shown.clone();
    sorted.sort();
    let mut wanted = expected.map(String::from).to_vec();
    wanted.sort();
    assert_eq!(sorted, wanted, "{shown:?}");
    // The goal with no plan fails as it would have after a push.
    let warned = |t: &Trace| matches!(t, Trace::Warning(w) if w.contains("+!nowhere(1)"));
    assert!(fast.iter().flatten().any(warned), "{fast:?}");
    let (general, fault) = reasoning(LONE_GOALS, Quotas::default(), true);
    assert_eq!(fault, None);
    assert_eq!(fast, general);
}

#[test]
fn a_lone_goal_run_at_once_meets_the_stack_quota_as_a_pushed_plan_does() {
    // `!deep` stacks a plan per level; the lone `+!deep(N) <- !bottom` is the fifth.
    let quotas = Quotas { stack_depth: 4, ..Quotas::default() };
    let (fast, fault) = reasoning(LONE_GOALS, quotas.clone(), false);
    let fault = fault.expect("over the stack quota");
    assert!(fault.contains("plans on an intention's stack (5 in intention"), "{fault}");
    assert!(fault.contains("<- !bottom"), "{fault}");
    let (general, general_fault) = reasoning(LONE_GOALS, quotas, true);
    assert_eq!((fast, Some(fault)), (general, general_fault));
}

/// What `source` prints and its beliefs at the end (or the fault), traced in detail or not.
fn printed_and_believed(source: &str, quotas: Quotas, detailed: bool) -> (Vec<String>, String) {
    printed_and_believed_after(source, &[], quotas, detailed)
}

/// [`printed_and_believed`] with beliefs `perceived` first, `(functor, integer)` each.
fn printed_and_believed_after(
    source: &str,
    perceived: &[(&str, i64)],
    quotas: Quotas,
    detailed: bool,
) -> (Vec<String>, String) {
    let program = profeta_syntax::parse_agent(source).expect("the program parses");
    let mut agent = Agent::with_quotas("test", &program, quotas).expect("a valid program");
    agent.set_detailed_trace(detailed);
    for (functor, value) in perceived {
        let functor = agent.knowledge.symbols.intern(functor);
        agent.perceive(Term::structure(functor, vec![Term::Int(*value)]));
    }
    let mut printed = Vec::new();
    for _ in 0..1_000 {
        let outcome = agent.cycle(&mut NoWorld);
        for entry in agent.take_trace() {
            if let Trace::Print(line) = entry {
                printed.push(line);
            }
        }
        if let Err(fault) = outcome {
            printed.push(fault.0);
            break;
        }
        if agent.is_finished() {
            break;
        }
    }
    let beliefs = agent.knowledge.beliefs.to_strings(&agent.knowledge.symbols).join(" ");
    (printed, beliefs)
}

const REPLACED: &str = r#"
counter(0).
!count.
+!count : counter(C) & C < 5 <- -+counter(C + 1); !count.
+!count : counter(C) <- .print(counted(C)).
"#;

#[test]
fn a_replacement_nothing_sees_changes_the_beliefs_as_a_recorded_one() {
    // With a detailed trace every change is recorded (and traced); without, one that no plan
    // reacts to and nobody waits for is made in place, unrecorded.
    let quiet = printed_and_believed(REPLACED, Quotas::default(), false);
    assert_eq!(quiet.0, ["counted(5)"]);
    assert!(quiet.1.contains("counter(5)") && !quiet.1.contains("counter(4)"), "{}", quiet.1);
    assert_eq!(quiet, printed_and_believed(REPLACED, Quotas::default(), true));
    // The addition still counts towards the quota of beliefs added in a cycle.
    let none = Quotas { beliefs_per_cycle: 0, ..Quotas::default() };
    let (quiet, _) = printed_and_believed(REPLACED, none.clone(), false);
    assert!(quiet.last().is_some_and(|f| f.contains("beliefs added in one cycle")), "{quiet:?}");
    assert_eq!(quiet, printed_and_believed(REPLACED, none, true).0);
}

/// `-+b` of the shapes the in-place rewrites take and of those they leave to the general
/// replacement: a lone belief perceived (`counter(0)`, its formula the agent's alone, so the
/// first `-+` already rewrites it), two arguments, a group of two, a new argument that is not
/// a constant.
const REWRITTEN: &str = r#"
pair(1, a)[source(percept)].
two(1). two(2).
!count.
+!count : counter(C)[source(S)] & C < 3 <- .print(S); -+counter(C + 1); -+pair(C, b); -+two(C); !count.
+!count : counter(C) & pair(K, V)[source(T)]
    <- -+counter(f(C)); ?counter(F); .print(counted(C, F, K, V, T)).
"#;

#[test]
fn a_rewrite_in_place_changes_the_beliefs_as_a_recorded_replacement() {
    let run = |quotas: &Quotas, detailed| {
        printed_and_believed_after(REWRITTEN, &[("counter", 0)], quotas.clone(), detailed)
    };
    let quiet = run(&Quotas::default(), false);
    // The percept rewritten by the agent is its own.
    assert_eq!(quiet.0, ["percept", "self", "self", "counted(3,f(3),2,b,self)"]);
    assert_eq!(quiet.1, "counter(f(3)) pair(2,b) two(2)");
    assert_eq!(quiet, run(&Quotas::default(), true));
    // The addition counts towards the quota of beliefs added in a cycle.
    let counting = "!count.\n+!count : counter(C) & C < 3 <- -+counter(C + 1); !count.";
    let none = Quotas { beliefs_per_cycle: 0, ..Quotas::default() };
    let run = |detailed| {
        printed_and_believed_after(counting, &[("counter", 0)], none.clone(), detailed).0
    };
    let quiet = run(false);
    assert!(matches!(&quiet[..], [f] if f.contains("beliefs added in one cycle")), "{quiet:?}");
    assert_eq!(quiet, run(true));
}

#[test]
fn a_replacement_is_heard_by_a_plan_or_a_waiting_intention() {
    let reacting = format!("{REPLACED}+counter(3) <- .print(three).");
    let (printed, _) = printed_and_believed(&reacting, Quotas::default(), false);
    assert_eq!(printed, ["three", "counted(5)"]);
    let waiting = format!("{REPLACED}!watch.\n+!watch <- .wait({{+counter(4)}}); .print(four).");
    let (printed, _) = printed_and_believed(&waiting, Quotas::default(), false);
    assert!(printed.contains(&"four".to_string()), "{printed:?}");
}

/// What a cycle printed or warned, and the intentions after it.
type Cycle = (Vec<Trace>, Vec<profeta_engine::IntentionView>);
/// Each cycle's trace and intentions after it, and the fault that stopped the run.
type Untraced = (Vec<Cycle>, Option<String>);

/// Every cycle of `source` run without a detailed trace: what it printed or warned, and its
/// intentions after the cycle; and the fault that stopped it, if any. With Jason's selection
/// left to the engine (`explicit` false), or given to it, which turns the shortcuts off.
fn untraced(source: &str, quotas: Quotas, explicit: bool) -> Untraced {
    let program = profeta_syntax::parse_agent(source).expect("the program parses");
    let mut agent = Agent::with_quotas("test", &program, quotas).expect("a valid program");
    agent.set_detailed_trace(false);
    if explicit {
        agent.set_selection(Box::new(JasonSelection));
    }
    let mut cycles = Vec::new();
    for _ in 0..1_000 {
        let outcome = agent.cycle(&mut NoWorld);
        cycles.push((agent.take_trace(), agent.intentions()));
        match outcome {
            Err(fault) => return (cycles, Some(fault.0)),
            Ok(_) if agent.is_finished() => break,
            Ok(_) => {}
        }
    }
    (cycles, None)
}

/// [`untraced`] with the engine's own selection, once checked to give every cycle's output
/// and intentions, and the fault, that Jason's selection given explicitly (which turns the
/// fast paths off) gives.
fn untraced_both_ways(source: &str, quotas: Quotas) -> Untraced {
    let fast = untraced(source, quotas.clone(), false);
    assert_eq!(fast, untraced(source, quotas, true), "the fast paths against the general cycle");
    fast
}

/// The cycles of [`untraced_both_ways`] within the default quotas, checked to end without a
/// fault having printed each of `lines`, and every line printed.
fn printing_both_ways(source: &str, lines: &[&str]) -> (Vec<Cycle>, Vec<String>) {
    let (fast, fault) = untraced_both_ways(source, Quotas::default());
    assert_eq!(fault, None);
    let printed: Vec<String> = printed_in(&fast).into_iter().map(String::from).collect();
    for line in lines {
        assert!(printed.iter().any(|p| p == line), "{line} in {printed:?}");
    }
    (fast, printed)
}

/// The fault that stops [`untraced_both_ways`] under `quotas`; `what` says which quota.
fn fault_both_ways(source: &str, quotas: Quotas, what: &str) -> String {
    let (_, fault) = untraced_both_ways(source, quotas);
    fault.unwrap_or_else(|| panic!("over the {what} quota"))
}

/// Every line the cycles of an [`untraced`] run printed, in order.
fn printed_in(cycles: &[(Vec<Trace>, Vec<profeta_engine::IntentionView>)]) -> Vec<&str> {
    (cycles.iter().flat_map(|(trace, _)| trace))
        .filter_map(|t| match t {
            Trace::Print(line) => Some(line.as_str()),
            _ => None,
        })
        .collect()
}

/// Loops whose first step rewrites their counter, run before their frame is pushed when the
/// intention runs next: alone, taking turns with another, with the rewrite as the whole body
/// (not taken), and over a counter another plan reacts to (not taken either).
const FIRST_REWRITES: &str = r#"
counter(0).
other(0).
heard(0).
!count.
!watch.
+!count : counter(C) & C < 4 <- -+counter(C + 1); .print(counted(C)); !count.
+!count : counter(C) <- -+counter(C + 10); !once; !loud.
+!once : counter(C) <- -+counter(C + 1).
+!loud : heard(H) & H < 2 <- -+heard(H + 1); !loud.
+!loud : counter(C) & other(O) & heard(H) <- .print(done(C, O, H)).
+!watch : other(O) & O < 2 <- -+other(O + 1); !watch.
+!watch : counter(C) <- .print(watched(C)).
+heard(H) <- .print(heard(H)).
"#;

#[test]
fn a_first_step_rewritten_before_the_push_reasons_as_the_general_cycle_does() {
    let (fast, fault) = untraced_both_ways(FIRST_REWRITES, Quotas::default());
    assert_eq!(fault, None);
    let printed = printed_in(&fast);
    assert_eq!(printed.last(), Some(&"done(15,2,2)"), "{printed:?}");
    assert!(printed.contains(&"heard(2)") && printed.contains(&"counted(3)"), "{printed:?}");
    // The stack quota meets the pushed frame as it meets it after the general push.
    let shallow = Quotas { stack_depth: 0, ..Quotas::default() };
    let (_, fault) = untraced_both_ways(FIRST_REWRITES, shallow);
    assert!(fault.as_ref().is_some_and(|f| f.contains("plans on an intention's stack")));
}

/// Loops whose first step rewrites their counter and whose second posts a goal: over the
/// trigger's variables (kept on the intention, goal built, after the first step), or over a
/// context variable (pushed as a frame); with a caller below them. (`+!go` replaces the
/// counters first, by a formula it builds: the program's own beliefs share their formulas
/// with it, so a `-+` of them is never made in place.)
const KEPT_AFTER_REWRITES: &str = r#"
other(0).
third(0).
!go.
+!go <- Z = 0; -+other(Z); -+third(Z); !w(0); !v; .print(end).
+!w(N) : other(O) & O < 4 <- -+other(O + 1); !w(N + 1).
+!w(N) <- .print(w(N)).
+!v : third(T) & T < 3 <- -+third(T + 1); !v2(T).
+!v2(T) <- .print(v2(T)); !v.
+!v <- .print(v_done).
"#;

#[test]
fn a_plan_kept_after_its_first_step_reasons_as_its_frame_would() {
    let (fast, printed) = printing_both_ways(KEPT_AFTER_REWRITES, &[]);
    assert_eq!(printed, ["w(4)", "v2(0)", "v2(1)", "v2(2)", "v_done", "end"]);
    // The kept plan shows as its frame at its second step.
    let kept = |(_, views): &(Vec<Trace>, Vec<profeta_engine::IntentionView>)| {
        views.iter().any(|v| v.stack.iter().any(|f| f.event == "+!w(2)" && f.step == 1))
    };
    assert!(fast.iter().any(kept), "{fast:?}");
    // It counts on its intention's stack: `+!w` above `+!go` is two.
    let quotas = Quotas { stack_depth: 1, ..Quotas::default() };
    let fault = fault_both_ways(KEPT_AFTER_REWRITES, quotas, "stack");
    assert!(fault.contains("plans on an intention's stack (2 in intention"), "{fault}");
}

/// Counter loops (`+!w(N) : other(O) & O < N <- -+other(O + 1); !w(N)`), whose first step
/// is made straight from the event: behind a plan a shortcut turns down and one it cannot
/// decide, with a constant in the belief (and one the belief holds as a float), over a group
/// of two beliefs, over a float.
const COUNTERS: &str = r#"
one(0).
pair(k, 0).
two(0). two(5).
real(0.5).
mixed(1.0, 0).
!go.
+!go <- Z = 0; -+one(Z); -+pair(k, Z); !a(3); !b(3); !c(2); !d(1); !e; !f(2); .print(end).
+!f(N) : mixed(1, O) & O < N <- -+mixed(1.0, O + 1); !f(N).
+!f(N) : mixed(K, O) & O < 10 <- -+mixed(K, O + 5); !f(N).
+!f(N) : mixed(K, O) <- .print(f(K, O)).
+!a(N) : N < 0 <- !a(N).
+!a(N) : one(O) & O < N <- -+one(O + 1); !a(N).
+!a(N) <- .print(a(N)).
+!b(N) : pair(j, O) & O < N <- -+pair(j, O + 1); !b(N).
+!b(N) : pair(k, O) & O < N <- -+pair(k, O + 1); !b(N).
+!b(N) <- .print(b(N)).
+!c(N) : two(O) & O < N <- -+two(O + 1); !c(N).
+!c(N) <- .print(c(N)).
+!d(N) : real(R) & R < N <- -+real(R + 1); !d(N).
+!d(N) <- .print(d(N)).
+!e : one(O) & O < 5 & .count(two(_), 2) <- -+one(O + 1); .print(counted); !e.
+!e : one(O) & O < 6 <- -+one(O + 1); !e.
+!e <- .print(e).
"#;

#[test]
fn a_counter_step_made_from_its_event_reasons_as_the_general_cycle_does() {
    let (_, printed) = printing_both_ways(COUNTERS, &[]);
    let expected = ["a(3)", "b(3)", "c(2)", "d(1)", "counted", "counted", "e", "f(1,12)", "end"];
    assert_eq!(printed, expected);
    // The beliefs tried count towards their quota as the solver counts them, and the kept
    // plan on its intention's stack.
    for quotas in [
        Quotas { matches_per_cycle: 1, ..Quotas::default() },
        Quotas { matches_per_cycle: 2, ..Quotas::default() },
        Quotas { stack_depth: 1, ..Quotas::default() },
    ] {
        let (_, fault) = untraced_both_ways(COUNTERS, quotas.clone());
        assert!(fault.is_some(), "{quotas:?}");
    }
}

const SHORTCUTS: &str = r#"
!count(0).
!chain.
!caller.
!fl(0.5).
!kk.
!look.
!m(0).
+!count(N) : N < 5 & N >= 0 <- !count(N + 1).
+!count(N) <- .print(counted(N)).
+!chain <- !hop(1, a).
+!hop(1, X) <- !hop(2, X).
+!hop(2, X) : X == a <- !hop(3, X).
+!hop(3, X) <- .print(hopped(X)).
+!caller <- !inner(0); .print(back).
+!inner(N) : N < 3 <- !inner(N + 1).
+!inner(3).
+!fl(N) : N < 2 <- !fl(N + 1).
+!fl(N) <- .print(fl(N)).
+!kk <- !k(1).
+!k(1.0) <- !k(2).
+!k(X) <- !kp(X).
+!kp(X) <- .print(k(X)).
+!look <- +seen(4).
+seen(X) <- !saw(X).
+!saw(X) <- .print(saw(X)).
+!m(N) : N < 1 <- !m(1 mod N).
+!m(X) <- .print(m(X)).
!ov(9223372036854775806).
+!ov(N) : N > 9223372036854775805 <- !ov(N + 1).
+!ov(N) <- .print(ov(N)).
"#;

#[test]
fn a_plan_run_straight_from_its_event_reasons_as_the_general_cycle_does() {
    // Loops of one goal (shortcuts), a constant in the trigger, a caller waiting for the
    // result, a comparison of atoms, a float where an integer is compared, a number of the
    // other kind against a trigger's constant, a belief event, a next goal with no value
    // (`1 mod 0`): each cycle prints, warns and leaves the intentions as with the shortcuts
    // off.
    let (_, printed) = printing_both_ways(
        SHORTCUTS,
        &["counted(5)", "hopped(a)", "back", "fl(2.5)", "k(2)", "saw(4)"],
    );
    assert!(printed.iter().any(|line| line.starts_with("m(1 mod 0")), "{printed:?}");
    // Past the largest integer, the sum is the general path's (a float).
    assert!(printed.iter().any(|line| line.starts_with("ov(9.2")), "{printed:?}");
}

#[test]
fn a_plan_run_straight_from_its_event_meets_the_stack_quota_as_a_pushed_plan_does() {
    // `+!inner` runs on `+!caller`'s intention: two plans on its stack.
    let quotas = Quotas { stack_depth: 1, ..Quotas::default() };
    let fault = fault_both_ways(SHORTCUTS, quotas, "stack");
    assert!(fault.contains("plans on an intention's stack (2 in intention"), "{fault}");
    assert!(fault.contains("+!inner(N) : N < 3"), "{fault}");
}

const TAKING_TURNS: &str = r#"
!a(0).
!b(0).
!c(0).
!watch(0).
!caller(1).
!caller(2).
!busy(1, 0).
!busy(2, 0).
+!caller(I) <- !inner(I, 0); .print(back(I)).
+!inner(I, N) : N < 9 <- !inner(I, N + 1).
+!inner(I, 9).
+!busy(K, N) : N < 30 <- X = N; !busy(K, X + 1).
+!a(N) : N < 40 <- !a(N + 1).
+!a(N) <- .print(a_done(N)).
+!b(N) : N < 40 <- !b(N + 1).
+!b(N) <- .print(b_done(N)).
-!b(N) <- .print(b_failed(N)).
+!c(N) : N < 40 <- !c(N + 1).
+!c(N) <- .print(c_done(N)).
+!watch(K) : K == 4 & .intend(a(N)) <- .print(intends(a)); .succeed_goal(a(_)); !watch(K + 1).
+!watch(K) : K == 6 & .intend(b(N)) & .desire(b(N)) <- .print(desires(b)); .fail_goal(b(_)); !watch(K + 1).
+!watch(K) : K == 8 & .intend(c(N)) <- .drop_intention(c(_)); .print(dropped(c)); !watch(K + 1).
+!watch(K) : K == 4 | K == 6 | K == 8 <- X = K; !watch(X).
+!watch(K) : K < 10 <- !watch(K + 1).
+!watch(K) <- .print(watched(K)).
"#;

#[test]
fn a_plan_kept_for_its_turn_is_seen_and_acted_on_as_its_frame_would_be() {
    // Four intentions take turns, so each loop's plan waits for its intention's turn (kept,
    // not pushed); the watcher finds those goals (`.intend`, `.desire`) and ends, fails and
    // drops them while they wait: the same output and intentions, cycle by cycle, as with the
    // shortcuts off.
    let (fast, printed) = printing_both_ways(
        TAKING_TURNS,
        &["intends(a)", "desires(b)", "dropped(c)", "watched(10)", "back(1)", "back(2)"],
    );
    assert!(printed.iter().any(|l| l.starts_with("b_failed(")), "{printed:?}");
    assert!(!printed.iter().any(|l| l.ends_with("_done(40)")), "{printed:?}");
    let waiting = |(_, views): &(Vec<Trace>, Vec<profeta_engine::IntentionView>)| {
        views.iter().any(|v| v.stack.iter().any(|f| f.event.starts_with("+!a(")))
    };
    assert!(fast.iter().any(waiting), "the loops' plans show while they wait");
    // A kept plan counts on its intention's stack: `+!inner` above `+!caller` is two.
    let quotas = Quotas { stack_depth: 1, ..Quotas::default() };
    let fault = fault_both_ways(TAKING_TURNS, quotas, "stack");
    assert!(fault.contains("plans on an intention's stack (2 in intention"), "{fault}");
}

/// Kept plans whose goal is not all constants once their turn comes: a compound argument
/// that stays where it is, a value that is not a number (`1 mod 0`), a sum past the largest
/// integer. A loop of two steps
/// keeps its intention runnable between them, so that their plans wait their turn, kept.
const KEPT_UNBUILT: &str = r#"
!b(0).
!sp.
!sq.
!so.
+!sp <- !p(f(a), 0).
+!sq <- !q(0).
+!so <- !ov(9223372036854775806).
+!ov(N) : N > 9223372036854775805 <- !ov(N + 1).
+!ov(N) <- .print(ov(N)).
+!b(N) : N < 9 <- X = N; !b(X + 1).
+!b(N) <- .print(b(N)).
+!p(X, N) : N < 3 <- !p(X, N + 1).
+!p(X, N) <- .print(p(X, N)).
+!q(N) : N < 1 <- !q(1 mod N).
+!q(X) <- .print(q(X)).
"#;

#[test]
fn a_kept_goal_that_is_not_all_constants_is_posted_as_the_general_path_posts_it() {
    let (fast, printed) = printing_both_ways(KEPT_UNBUILT, &["p(f(a),3)", "b(9)"]);
    assert!(printed.iter().any(|line| line.starts_with("q(1 mod 0")), "{printed:?}");
    assert!(printed.iter().any(|line| line.starts_with("ov(9.2")), "{printed:?}");
    let kept = |(_, views): &(Vec<Trace>, Vec<profeta_engine::IntentionView>)| {
        views.iter().any(|v| v.stack.iter().any(|f| f.event == "+!q(0)"))
    };
    assert!(fast.iter().any(kept), "the loop's plan waits its turn");
}

/// Goals of two arguments posted by plans run straight from their events: kept for their
/// turn (`+!v`), the event rewritten in place (`+!two`), a counter loop's (`+!churn`).
const TWO_ARGUMENTS: &str = r#"
c(0).
!start.
!one.
+!start <- !!w(0); !!w(1); !!w(2).
+!w(I) <- !v(I).
+!v(I) <- !cnt(I, 0).
+!cnt(I, K) : K < 5 <- !cnt(I, K + 1).
+!cnt(I, K) <- .print(cnt(I, K)).
+!one <- !two.
+!two <- !churn(0, 0).
+!churn(X, Y) : c(C) & C < 5 <- -+c(C + 1); !churn(X, Y).
+!churn(X, Y) <- .print(churned).
"#;

#[test]
fn a_goal_over_the_size_quota_is_left_to_the_general_path_which_reports_it() {
    printing_both_ways(TWO_ARGUMENTS, &["cnt(2,5)", "churned"]);
    // Two nodes a term at most: none of those goals fits.
    let quotas = Quotas { term_nodes: 2, ..Quotas::default() };
    let fault = fault_both_ways(TWO_ARGUMENTS, quotas, "size");
    assert!(fault.contains("limit of 2 nodes in one term"), "{fault}");
}

/// Goals whose first plan, known at load, does not apply: by its context (`+!a`), by its
/// constant (`+!h(1)` for `!h(2)`), by a belief (`+!churn`), or for want of a shortcut
/// (`+!h(1)`'s body is no goal). Alone, then taking turns with a loop of two steps.
const FIRST_PLANS: &str = r#"
c(0).
!a(0).
!h(0).
!churn.
+!a(N) : N < 3 <- !a(N + 1).
+!a(N) <- .print(a(N)).
+!h(0) <- !h(1).
+!h(1) : 1 > 2 <- .print(never).
+!h(1) <- !h(2).
+!h(X) <- .print(h(X)).
+!churn : c(C) & C < 3 <- -+c(C + 1); !churn.
+!churn : c(C) <- .print(churned(C)).
"#;

#[test]
fn an_event_tried_first_on_the_plan_its_goal_knew_is_selected_as_the_general_cycle_does() {
    let busy = "!b(0).\n+!b(N) : N < 9 <- X = N; !b(X + 1).\n+!b(N).\n";
    for source in [FIRST_PLANS.to_string(), format!("{busy}{FIRST_PLANS}")] {
        printing_both_ways(&source, &["a(3)", "h(2)", "churned(3)"]);
        // The last `!churn` tries `c(C)` twice, once for each plan, as the general cycle
        // counts it: not once for the plan tried first and again in the lookup.
        let quotas = Quotas { matches_per_cycle: 1, ..Quotas::default() };
        let fault = fault_both_ways(&source, quotas, "beliefs tried");
        assert!(fault.contains("(2 in the context of `+!churn : c(C) <-"), "{fault}");
    }
}

#[test]
fn a_trigger_constant_that_is_an_equal_number_of_another_sign_leaves_the_general_path_to_decide() {
    // `+!z(0.0)` takes an event `z(-0.0)` (equal numbers): the frame shows the plan's own
    // `0.0`, so the kept plan must too (`.intend` reads it: 1 / 0.0 is inf, 1 / -0.0 -inf).
    let source = r#"
!a(0). !c. !w(0).
+!a(N) : N < 9 <- !a(N + 1).
+!c <- X = -1 * 0.0; !z(X).
+!z(0.0) <- !zz.
+!zz.
+!w(N) : .intend(z(Y)) <- Z = 1 / Y; .print(Z).
+!w(N) : N < 9 <- !w(N + 1).
"#;
    let (fast, fault) = untraced_both_ways(source, Quotas::default());
    assert_eq!(fault, None);
    assert_eq!(printed_in(&fast), ["inf"]);
}

#[test]
fn an_intention_dropped_or_failed_while_its_goal_waits_in_the_queue_leaves_no_event_behind() {
    // `+!c` waits for `!a(0)`'s plan when `+!d` drops it, fails it or ends it: the queued
    // event has nothing to go on any more and goes (it used to be handled for the dropped
    // intention: a panic; or on top of `-!c`, whose step it then skipped).
    for (action, expected) in [
        (".drop_intention(c)", vec!["d"]),
        (".fail_goal(c)", vec!["c_failed", "d"]),
        (".succeed_goal(c)", vec!["d"]),
    ] {
        let source = format!(
            "!c. !d.\n+!c <- !a(0); .print(back).\n-!c <- .print(c_failed).\n\
             +!a(N) : N < 5 <- !a(N + 1).\n+!a(N).\n+!d <- {action}; .print(d).\n"
        );
        let (fast, fault) = untraced_both_ways(&source, Quotas::default());
        assert_eq!(fault, None, "{action}");
        let mut printed = printed_in(&fast);
        printed.sort();
        assert_eq!(printed, expected, "{action}");
    }
}

#[test]
fn a_belief_change_made_by_an_intention_dropped_before_its_plan_runs_is_still_reacted_to() {
    // `+!c`'s `+seen(1)` waits in the queue behind the loops' goals when `+!d` drops `+!c`:
    // the change happened, so its plan still runs, on an intention of its own.
    let source = r#"
!a(0). !b(0). !c. !d.
+!a(N) : N < 20 <- !a(N + 1).
+!b(N) : N < 20 <- !b(N + 1).
+!c <- +seen(1); .print(back).
+seen(X) <- .print(seen(X)).
+!d <- .drop_intention(c); .print(dropped).
"#;
    let (fast, fault) = untraced_both_ways(source, Quotas::default());
    assert_eq!(fault, None);
    assert_eq!(printed_in(&fast), ["dropped", "seen(1)"]);
}

/// A generator of small programs for [`fast_paths_decide_what_the_general_cycle_decides`]:
/// xorshift with a fixed seed, so that every run draws the same programs.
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

/// One loop of the kinds the fast paths take, its plans named by `n`, and how it is started:
/// steps over one or two integers (up, down, by more than one; from a float too, which the
/// fast paths leave to the general one, and past a float that stays and is compared), chains of constant goals,
/// plans of one functor keyed by their first argument, counter loops over a belief, loops of
/// two steps that keep their intention runnable, and callers waiting for a loop's result.
fn drawn_loop(draw: &mut Draw, n: usize) -> (String, String) {
    let bound = 2 + draw.below(10);
    let by = draw.pick(&["1", "2", "3"]);
    match draw.below(8) {
        0 => (
            format!("+!p{n}(K) : K < {bound} <- !p{n}(K + {by}).\n+!p{n}(K) <- .print(p{n}(K)).\n"),
            format!("!p{n}({})", draw.pick(&["0", "0.5", "-1"])),
        ),
        1 => (
            format!(
                "+!q{n}(I, K) : K > 0 <- !q{n}(I, K - {by}).\n+!q{n}(I, K) <- .print(q{n}(I, K)).\n"
            ),
            format!("!q{n}({n}, {bound})"),
        ),
        2 => {
            let chain: String =
                (0..bound).map(|i| format!("+!g{n}_{i} <- !g{n}_{}.\n", i + 1)).collect();
            (format!("{chain}+!g{n}_{bound} <- .print(g{n}).\n"), format!("!g{n}_0"))
        }
        3 => (
            format!(
                "+!h{n}(0) <- !h{n}(1).\n+!h{n}(1) : {bound} < 3 <- .print(h{n}(one)).\n\
                 +!h{n}(1) <- !h{n}(2).\n+!h{n}(X) : X < {bound} <- !h{n}(X + 1).\n\
                 +!h{n}(X) <- .print(h{n}(X)).\n"
            ),
            format!("!h{n}(0)"),
        ),
        4 => (
            format!(
                "c{n}(0).\n+!c{n} : c{n}(C) & C < {bound} <- -+c{n}(C + 1); !c{n}.\n\
                 +!c{n} : c{n}(C) <- .print(c{n}(C)).\n"
            ),
            format!("!c{n}"),
        ),
        5 => (
            format!(
                "+!b{n}(N) : N < {bound} <- X = N; !b{n}(X + {by}).\n+!b{n}(N) <- .print(b{n}(N)).\n"
            ),
            format!("!b{n}(0)"),
        ),
        6 => (
            format!(
                "+!m{n}(X, K) : X < 3 & K < {bound} <- !m{n}(X, K + 1).\n\
                 +!m{n}(X, K) <- .print(m{n}(X, K)).\n"
            ),
            format!("!m{n}({}, 0)", draw.pick(&["1", "0.5"])),
        ),
        _ => (
            format!(
                "+!k{n} <- !r{n}(0); .print(back{n}).\n+!r{n}(K) : K < {bound} <- !r{n}(K + 1).\n\
                 +!r{n}(K).\n"
            ),
            format!("!k{n}"),
        ),
    }
}

/// A loop named `n` that, at a step of its own, looks for the goal `target` (a loop's start,
/// `!p0(0)`, read as `p0(_)`) with `.intend` and drops, ends or fails it: the kept plans of
/// every intention are settled into frames first, and a dropped intention's events leave the
/// queue.
fn drawn_watcher(draw: &mut Draw, n: usize, target: &str) -> (String, String) {
    let name = target.trim_start_matches('!');
    let functor = name.split('(').next().expect("a name");
    let arity = name.matches(',').count() + usize::from(name.contains('('));
    let args = vec!["_"; arity].join(", ");
    let goal = if arity == 0 { functor.to_string() } else { format!("{functor}({args})") };
    let act = draw.pick(&[".drop_intention", ".succeed_goal", ".fail_goal"]);
    let (at, bound) = (draw.below(6), 6 + draw.below(6));
    let plans = format!(
        "+!w{n}(K) : K == {at} & .intend({goal}) <- .print(intends({functor})); {act}({goal}); \
         !w{n}(K + 1).\n+!w{n}(K) : K < {bound} <- !w{n}(K + 1).\n+!w{n}(K) <- .print(w{n}).\n"
    );
    (plans, format!("!w{n}(0)"))
}

/// A program of two to five drawn loops, half the time with a watcher of one of them, each
/// started as an initial goal, as a new intention (`!!`) or as a subgoal of a starter; and
/// the quotas to run it within: the default ones, or a small beliefs-tried, stack or term
/// quota.
fn drawn_program(draw: &mut Draw) -> (String, Quotas) {
    let (mut source, mut starts) = (String::new(), Vec::new());
    let loops = 2 + draw.below(4) as usize;
    for n in 0..loops {
        let (plans, start) = drawn_loop(draw, n);
        source.push_str(&plans);
        starts.push(start);
    }
    if draw.below(2) == 0 {
        let target = starts[draw.below(loops as u64) as usize].clone();
        let (plans, start) = drawn_watcher(draw, loops, &target);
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
    let quotas = match draw.below(4) {
        0 => Quotas { matches_per_cycle: 1 + draw.below(3) as usize, ..Quotas::default() },
        1 => Quotas { stack_depth: 1 + draw.below(3) as usize, ..Quotas::default() },
        2 => Quotas { term_nodes: 2 + draw.below(2) as usize, ..Quotas::default() },
        _ => Quotas::default(),
    };
    (source, quotas)
}

/// 200 drawn programs ([`drawn_program`]): the fast paths (shortcuts, kept plans, counter
/// steps, first plans known at load) must give every cycle's output, intentions and fault as
/// the general cycle does.
#[test]
fn fast_paths_decide_what_the_general_cycle_decides() {
    let mut draw = Draw(0x2545_f491_4f6c_dd1d);
    let (mut cycles, mut faults, mut watched) = (0, 0, 0);
    for program in 0..200 {
        let (source, quotas) = drawn_program(&mut draw);
        let (run, fault) = std::panic::catch_unwind(|| untraced_both_ways(&source, quotas.clone()))
            .unwrap_or_else(|_| panic!("program {program} ({quotas:?}):\n{source}"));
        cycles += run.len();
        faults += usize::from(fault.is_some());
        watched += usize::from(printed_in(&run).iter().any(|l| l.starts_with("intends(")));
    }
    // Most run to their end, some meet a quota on the way.
    assert!(cycles > 5_000, "the programs ran: {cycles} cycles");
    assert!((20..=150).contains(&faults), "{faults} of 200 stopped by a quota");
    assert!(watched >= 10, "{watched} programs looked for another loop's goal");
}
