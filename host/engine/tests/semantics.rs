//! AgentSpeak(L) semantics as Jason defines them, checked on small programs written with the
//! SDK's builder and run by the engine against a recording environment.

use profeta_engine::{
    ActionRequest, Agent, Environment, Fault, FrameView, IntentionStatus, IntentionView, Knowledge,
    Outcome, Term, Trace,
};
use profeta_sdk::prelude::*;

profeta_sdk::declare! {
    belief value(v);
    belief counter(n);
    belief flag;
    belief seen(x);
    goal start;
    goal get(x);
    goal a;
    goal b;
    goal c;
    goal count(n);
    goal task(name);
    goal go(x);
    goal p(a);
    goal h(w);
    goal probe(v);
    goal spin(n);
    belief cur(x);
    action report(x);
    action step(name, i);
    action fails;
    action recover;
    action after;
    action slow(x);
    action done(n);
}

/// Records every action; `fails` fails, `slow` is durative.
#[derive(Default)]
struct World {
    log: Vec<String>,
    pending: Vec<u64>,
}

impl Environment for World {
    fn act(&mut self, kb: &mut Knowledge, req: ActionRequest<'_>) -> Result<Outcome, Fault> {
        let args: Vec<String> = req.args.iter().map(|a| a.show(&kb.symbols).to_string()).collect();
        self.log.push(format!("{}({})", req.decl.name, args.join(",")));
        Ok(match req.decl.name.as_str() {
            "fails" => Outcome::Failed("told to".into()),
            "slow" => {
                self.pending.push(req.ticket);
                Outcome::Pending
            }
            _ => Outcome::Done,
        })
    }
    fn guard(&mut self, _: &mut Knowledge, _: u32, _: &[Term]) -> Result<bool, Fault> {
        unreachable!("these programs have no Rust guards")
    }
}

fn execute(strategy: Strategy) -> (Agent, World) {
    let mut agent = Agent::new(&strategy.compile().program).expect("valid program");
    let mut world = World::default();
    for _ in 0..1000 {
        if !agent.cycle(&mut world).expect("no fault") {
            break;
        }
    }
    (agent, world)
}

/// What the AgentSpeak program `source` prints, run until it is idle.
fn printed(source: &str) -> Vec<String> {
    let program = profeta_syntax::parse_agent(source).expect("parses");
    let mut agent = Agent::new(&program).expect("valid program");
    let mut world = World::default();
    while agent.cycle(&mut world).expect("no fault") {}
    (agent.take_trace().into_iter())
        .filter_map(|t| if let Trace::Print(p) = t { Some(p) } else { None })
        .collect()
}

fn warnings(agent: &mut Agent) -> Vec<String> {
    let trace = agent.take_trace();
    trace
        .into_iter()
        .filter_map(|t| if let Trace::Warning(w) = t { Some(w) } else { None })
        .collect()
}

#[test]
fn first_applicable_plan_in_source_order() {
    let x = var("X");
    let s = Strategy::new()
        .belief(value(2))
        .goal(start())
        .plan((!start() | value(x) & x.gt(5)) >> (report("big"),))
        .plan((!start() | value(x)) >> (report(x),))
        .plan(!start() >> (report("fallback"),));
    assert_eq!(execute(s).1.log, ["report(2)"]);
}

#[test]
fn context_backtracks_over_beliefs() {
    let (x, y) = (var("X"), var("Y"));
    // Initial beliefs keep source order; only value(1) has seen(1) either way.
    let s = Strategy::new()
        .belief(value(1))
        .belief(value(3))
        .belief(seen(1))
        .goal(start())
        .plan((!start() | value(x) & seen(x) & not(counter(y))) >> (report(x),));
    assert_eq!(execute(s).1.log, ["report(1)"]);
}

#[test]
fn subgoal_bindings_flow_back_to_the_caller() {
    let (x, v) = (var("X"), var("V"));
    let s = Strategy::new()
        .belief(value(7))
        .goal(start())
        .plan(!start() >> (!get(x), report(x)))
        .plan((!get(v) | value(v)) >> ());
    assert_eq!(execute(s).1.log, ["report(7)"]);
}

#[test]
fn test_goals_use_beliefs_then_plans_then_fail() {
    let (x, v) = (var("X"), var("V"));
    let from_beliefs = Strategy::new()
        .belief(value(4))
        .goal(start())
        .plan(!start() >> (test(value(x)), report(x)));
    assert_eq!(execute(from_beliefs).1.log, ["report(4)"]);

    let from_plan = Strategy::new()
        .goal(start())
        .plan(!start() >> (test(value(x)), report(x)))
        .plan(test(value(v)) >> (v.unify(9),));
    assert_eq!(execute(from_plan).1.log, ["report(9)"]);

    let failing = Strategy::new().goal(start()).plan(!start() >> (test(value(x)), report(x)));
    let (mut agent, world) = execute(failing);
    assert!(world.log.is_empty());
    let w = warnings(&mut agent);
    assert!(w[0].contains("test goal ?value(_"), "{w:?}");
}

#[test]
fn failure_unwinds_to_the_nearest_failure_plan_and_continues_after_it() {
    let s = Strategy::new()
        .goal(a())
        .plan(!a() >> (!b(), after()))
        .plan(!b() >> (!c(), report("unreachable")))
        .plan(!c() >> (fails(), report("unreachable")))
        .plan(-!b() >> (recover(),));
    assert_eq!(execute(s).1.log, ["fails()", "recover()", "after()"]);
}

#[test]
fn a_goal_with_no_applicable_plan_fails_its_caller() {
    let x = var("X");
    let s = Strategy::new()
        .goal(a())
        .plan(!a() >> (!get(1), after()))
        .plan((!get(x) | value(x)) >> ())
        .plan(-!get(x) >> (report(x),));
    assert_eq!(execute(s).1.log, ["report(1)", "after()"]);
}

#[test]
fn unhandled_failure_drops_the_intention_with_a_warning() {
    let s = Strategy::new().goal(a()).plan(!a() >> (fails(), after()));
    let (mut agent, world) = execute(s);
    assert_eq!(world.log, ["fails()"]);
    assert!(agent.is_finished());
    let w = warnings(&mut agent);
    assert_eq!(w.len(), 1);
    assert!(w[0].contains("dropped") && w[0].contains("action fails failed"), "{w:?}");
}

#[test]
fn failure_inside_a_failure_plan_drops_the_intention() {
    // As in Jason: nothing handles the failure of a failure plan, even an outer -!a.
    let s = Strategy::new()
        .goal(a())
        .plan(!a() >> (!b(), after()))
        .plan(!b() >> (fails(),))
        .plan(-!b() >> (fails(),))
        .plan(-!a() >> (recover(),));
    let (mut agent, world) = execute(s);
    assert_eq!(world.log, ["fails()", "fails()"]);
    let w = warnings(&mut agent);
    assert!(w[0].contains("inside the failure plan `-!b <- fails.`"), "{w:?}");
}

#[test]
fn the_nearest_failure_plan_must_apply_or_the_intention_is_dropped() {
    // -!b is relevant but its context is false: Jason does not look further down for -!a.
    let s = Strategy::new()
        .goal(a())
        .plan(!a() >> (!b(), after()))
        .plan(!b() >> (fails(),))
        .plan((-!b() | flag()) >> (recover(),))
        .plan(-!a() >> (recover(),));
    let (mut agent, world) = execute(s);
    assert_eq!(world.log, ["fails()"]);
    let w = warnings(&mut agent);
    assert!(w[0].contains("no failure plan for -!b applies"), "{w:?}");
}

#[test]
fn a_goal_without_failure_plans_passes_the_failure_down() {
    let s = Strategy::new()
        .goal(a())
        .plan(!a() >> (!b(), after()))
        .plan(!b() >> (!c(),))
        .plan(!c() >> (fails(),))
        .plan(-!a() >> (recover(),));
    assert_eq!(execute(s).1.log, ["fails()", "recover()"]);
}

#[test]
fn arithmetic_and_tail_recursion() {
    let n = var("N");
    let s = Strategy::new()
        .goal(count(0))
        .plan((!count(n) | n.lt(3)) >> (report(n), !count(n + 1)))
        .plan(!count(n) >> (report(n * 10),));
    assert_eq!(execute(s).1.log, ["report(0)", "report(1)", "report(2)", "report(30)"]);
}

#[test]
fn intentions_take_turns() {
    let name = var("Name");
    let s = Strategy::new()
        .goal(task("a"))
        .goal(task("b"))
        .plan(!task(name) >> (step(name, 1), step(name, 2), step(name, 3)));
    let log = execute(s).1.log;
    // One event per cycle: `b` starts a cycle after `a`, then they alternate.
    let expected = [
        "step(\"a\",1)",
        "step(\"a\",2)",
        "step(\"b\",1)",
        "step(\"a\",3)",
        "step(\"b\",2)",
        "step(\"b\",3)",
    ];
    assert_eq!(log, expected);
}

#[test]
fn belief_updates_in_a_body_are_handled_in_the_same_intention() {
    let (x, n) = (var("X"), var("N"));
    let s = Strategy::new()
        .belief(counter(0))
        .goal(start())
        .plan(!start() >> (-counter(n), counter(n + 1), seen("x")))
        .plan(seen(x) >> (report(x),))
        .plan(-counter(n) >> (report(n),));
    let (agent, world) = execute(s);
    assert_eq!(world.log, ["report(0)", "report(\"x\")"]);
    let beliefs = agent.knowledge.beliefs.to_strings(&agent.knowledge.symbols);
    assert_eq!(beliefs, ["counter(1)", "seen(\"x\")"]);
}

#[test]
fn perception_raises_external_events() {
    let x = var("X");
    let s = Strategy::new().plan(seen(x) >> (report(x),));
    let (mut agent, mut world) = execute(s);
    let seen_sym = agent.knowledge.symbols.intern("seen");
    agent.perceive(Term::structure(seen_sym, vec![Term::Int(5)]));
    while agent.cycle(&mut world).unwrap() {}
    assert_eq!(world.log, ["report(5)"]);
}

#[test]
fn a_durative_action_suspends_only_its_intention() {
    let name = var("Name");
    let s = Strategy::new()
        .goal(task("slow"))
        .goal(task("fast"))
        .plan((!task(name) | name.equals("slow")) >> (slow(1), report("slow done")))
        .plan(!task(name) >> (step(name, 1), step(name, 2)));
    let (mut agent, mut world) = execute(s);
    assert_eq!(world.log, ["slow(1)", "step(\"fast\",1)", "step(\"fast\",2)"]);
    assert!(agent.is_idle() && !agent.is_finished());
    let ticket = world.pending[0];
    agent.finish_action(ticket, Ok(()), &mut world).unwrap();
    while agent.cycle(&mut world).unwrap() {}
    assert_eq!(world.log.last().unwrap(), "report(\"slow done\")");
    assert!(agent.is_finished());
}

#[test]
fn a_failed_durative_action_runs_the_failure_plan() {
    let s =
        Strategy::new().goal(a()).plan(!a() >> (slow(1), report("no"))).plan(-!a() >> (recover(),));
    let (mut agent, mut world) = execute(s);
    let ticket = world.pending[0];
    agent.finish_action(ticket, Err("blocked".into()), &mut world).unwrap();
    while agent.cycle(&mut world).unwrap() {}
    assert_eq!(world.log, ["slow(1)", "recover()"]);
}

#[test]
fn a_durative_action_is_traced_from_issue_to_end() {
    let s = Strategy::new().goal(a()).plan(!a() >> (slow(1), report("done")));
    let (mut agent, mut world) = execute(s);
    let ticket = world.pending[0];
    let slow = || "slow(1)".to_string();
    assert_eq!(
        agent.take_trace(),
        [
            Trace::Event("+!a".into()),
            Trace::IntentionStarted(1),
            Trace::PlanSelected { event: "+!a".into(), plan: 0, intention: 1 },
            Trace::Action { intention: 1, ticket, action: slow() },
            Trace::IntentionSuspended { intention: 1, reason: slow() },
        ]
    );
    assert_eq!(agent.pending_tickets(), [ticket]);
    agent.finish_action(ticket, Ok(()), &mut world).unwrap();
    assert_eq!(
        agent.take_trace(),
        [Trace::ActionDone { ticket, action: slow() }, Trace::IntentionResumed(1)]
    );
    assert!(agent.pending_tickets().is_empty());
    // An action done at once is traced done at once, under its own ticket.
    while agent.cycle(&mut world).unwrap() {}
    let report = "report(\"done\")".to_string();
    let trace = agent.take_trace();
    let Trace::Action { ticket: next, .. } = trace[0] else { panic!("{trace:?}") };
    assert_ne!(next, ticket);
    assert_eq!(
        trace,
        [
            Trace::Action { intention: 1, ticket: next, action: report.clone() },
            Trace::ActionDone { ticket: next, action: report },
            Trace::IntentionEnded(1),
        ]
    );
    // A ticket already reported is ignored.
    agent.finish_action(ticket, Ok(()), &mut world).unwrap();
    assert!(agent.take_trace().is_empty());
}

#[test]
fn a_failed_durative_action_is_traced_with_its_text() {
    let s =
        Strategy::new().goal(a()).plan(!a() >> (slow(1), report("no"))).plan(-!a() >> (recover(),));
    let (mut agent, mut world) = execute(s);
    let ticket = world.pending[0];
    agent.take_trace();
    agent.finish_action(ticket, Err("blocked".into()), &mut world).unwrap();
    assert_eq!(
        agent.take_trace(),
        [
            Trace::ActionFailed { ticket, action: "slow(1)".into(), reason: "blocked".into() },
            Trace::IntentionResumed(1),
            Trace::GoalFailed { goal: "+!a".into(), reason: "blocked".into() },
            Trace::Event("-!a".into()),
            Trace::PlanSelected { event: "-!a".into(), plan: 1, intention: 1 },
        ]
    );
    assert!(agent.pending_tickets().is_empty());
}

#[test]
fn an_action_that_fails_at_once_is_traced_with_its_ticket() {
    let s = Strategy::new().goal(a()).plan(!a() >> (fails(),));
    let (mut agent, _) = execute(s);
    let trace = agent.take_trace();
    let issued = trace.iter().find_map(|t| match t {
        Trace::Action { ticket, .. } => Some(*ticket),
        _ => None,
    });
    let failed = trace.iter().find_map(|t| match t {
        Trace::ActionFailed { ticket, action, reason } => Some((*ticket, action, reason)),
        _ => None,
    });
    let (ticket, action, reason) = failed.expect("traced");
    assert_eq!((Some(ticket), action.as_str(), reason.as_str()), (issued, "fails", "told to"));
}

#[test]
fn queued_events_are_traced() {
    let x = var("X");
    let s = Strategy::new()
        .goal(start())
        .plan(!start() >> (seen(1), flag(), !go(2), test(value(x))))
        .plan(seen(x) >> ())
        .plan(!go(x) >> (fails(),))
        .plan(-!go(x) >> ())
        .plan(test(value(x)) >> (x.unify(3),));
    let (mut agent, _) = execute(s);
    let events: Vec<String> = agent
        .take_trace()
        .into_iter()
        .filter_map(|t| if let Trace::Event(e) = t { Some(e) } else { None })
        .collect();
    // No plan is relevant for +flag: no event. `?value(X)` shows its unbound variable.
    assert_eq!(events.len(), 5, "{events:?}");
    assert_eq!(events[..4], ["+!start", "+seen(1)", "+!go(2)", "-!go(2)"]);
    assert!(events[4].starts_with("+?value(_"), "{events:?}");
}

#[test]
fn intentions_show_each_plan_and_the_step_it_is_at() {
    let x = var("X");
    let s = Strategy::new()
        .goal(start())
        .plan(!a() >> ())
        .plan(!start() >> (report("a"), !go(7), after()))
        .plan(!go(x) >> (report(x), slow(x), done(x)));
    let mut agent = Agent::new(&s.compile().program).unwrap();
    let mut world = World::default();
    let view = |state, stack: &[(usize, &str, usize)]| {
        let stack = stack
            .iter()
            .map(|&(plan, event, step)| FrameView { plan, event: event.into(), step })
            .collect();
        vec![IntentionView { id: 1, state, stack }]
    };
    use IntentionStatus::*;
    assert!(agent.intentions().is_empty());
    // report("a") done: the next step is !go(7).
    agent.cycle(&mut world).unwrap();
    assert_eq!(agent.intentions(), view(Runnable, &[(1, "+!start", 1)]));
    // !go(7) posted: the intention waits for a plan, still at that step.
    agent.cycle(&mut world).unwrap();
    assert_eq!(agent.intentions(), view(AwaitingPlan, &[(1, "+!start", 1)]));
    // The +!go(X) plan runs on top, with X bound.
    agent.cycle(&mut world).unwrap();
    let both = |top| [(1, "+!start", 1), (2, "+!go(7)", top)];
    assert_eq!(agent.intentions(), view(Runnable, &both(1)));
    // slow(7) is under way: both plans are at their running step.
    agent.cycle(&mut world).unwrap();
    assert_eq!(agent.intentions(), view(AwaitingAction, &both(1)));
    assert!(!agent.cycle(&mut world).unwrap());
    assert_eq!(agent.intentions(), view(AwaitingAction, &both(1)));
    agent.finish_action(world.pending[0], Ok(()), &mut world).unwrap();
    assert_eq!(agent.intentions(), view(Runnable, &both(2)));
    // done(7) ends the sub-plan: the caller moves past !go(7).
    agent.cycle(&mut world).unwrap();
    assert_eq!(agent.intentions(), view(Runnable, &[(1, "+!start", 2)]));
    agent.cycle(&mut world).unwrap();
    assert!(agent.intentions().is_empty() && agent.is_finished());
    assert_eq!(world.log, ["report(\"a\")", "report(7)", "slow(7)", "done(7)", "after()"]);
}

#[test]
fn malformed_programs_are_refused() {
    let mut program = Strategy::new().goal(a()).plan(!a() >> (after(),)).compile().program;
    program.plans[0].body[0] = profeta_sdk::syntax::Step::Act { action: 9, args: vec![] };
    let err = Agent::new(&program).err().expect("refused");
    assert!(err.to_string().contains("unknown action id 9"), "{err}");
}

#[test]
fn external_goal_without_plan_warns() {
    let s = Strategy::new().goal(start()).plan(!a() >> ());
    let (mut agent, _) = execute(s);
    let w = warnings(&mut agent);
    assert!(w.iter().any(|w| w.contains("no relevant plan for external event +!start")), "{w:?}");
}

fn quiet_run(strategy: Strategy, quotas: profeta_engine::Quotas) -> (Agent, World, Vec<String>) {
    let mut agent = Agent::with_quotas("test", &strategy.compile().program, quotas).unwrap();
    let mut world = World::default();
    while agent.cycle(&mut world).expect("no fault") {}
    let w = warnings(&mut agent);
    (agent, world, w)
}

#[test]
fn a_subgoal_with_arithmetic_flows_back_and_the_caller_goes_on() {
    let x = var("X");
    let s = Strategy::new()
        .goal(start())
        .plan(!start() >> (!go(1 + 1), after()))
        .plan(!go(x) >> (report(x),));
    let (agent, world, w) = quiet_run(s, Default::default());
    assert_eq!(world.log, ["report(2)", "after()"]);
    assert!(w.is_empty() && agent.is_finished(), "{w:?}");
}

#[test]
fn fresh_variables_of_a_subgoal_do_not_alias_the_callers() {
    let (x, a_, w_, u) = (var("X"), var("A"), var("W"), var("U"));
    fn f(t: impl profeta_sdk::IntoExpr) -> profeta_sdk::Expr {
        profeta_sdk::Expr::Compound("f".into(), vec![t.into_expr()])
    }
    let s = Strategy::new()
        .goal(start())
        .plan(!start() >> (!p(x), report(x)))
        .plan(!p(a_) >> (!h(w_), w_.unify(f(7)), report(a_)))
        .plan(!h(f(u)) >> ());
    let (_, world, w) = quiet_run(s, Default::default());
    assert!(w.is_empty(), "{w:?}");
    assert_eq!(world.log.len(), 2);
    assert!(
        world.log.iter().all(|l| !l.contains('7')),
        "A and X must stay unbound: {:?}",
        world.log
    );
}

#[test]
fn a_failed_test_goal_does_not_run_an_achievement_failure_plan() {
    let (x, v) = (var("X"), var("V"));
    let s = Strategy::new()
        .goal(start())
        .plan(!start() >> (test(value(x)), report(x)))
        .plan((test(value(v)) | counter(v)) >> ())
        .plan(-!probe(v) >> (report("wrong plan"),))
        .plan(-!start() >> (recover(),));
    let (_, world, _) = quiet_run(s, Default::default());
    assert_eq!(world.log, ["recover()"]);
}

#[test]
fn unification_has_an_occurs_check() {
    let x = var("X");
    let f = profeta_sdk::Expr::Compound("f".into(), vec![profeta_sdk::IntoExpr::into_expr(x)]);
    let s = Strategy::new().goal(start()).plan(!start() >> (x.unify(f), report(x)));
    let (_, world, w) = quiet_run(s, Default::default());
    assert!(world.log.is_empty());
    assert!(w[0].contains("does not hold"), "{w:?}");
}

#[test]
fn tail_calls_run_in_constant_stack() {
    let n = var("N");
    let quotas = profeta_engine::Quotas { stack_depth: 10, ..Default::default() };
    let s = Strategy::new()
        .goal(start())
        .plan(!start() >> (!spin(0), after()))
        .plan((!spin(n) | n.lt(50_000)) >> (!spin(n + 1),))
        .plan(!spin(n) >> (done(n),));
    let (agent, world, w) = quiet_run(s, quotas);
    assert_eq!(world.log, ["done(50000)", "after()"]);
    assert!(w.is_empty() && agent.is_finished(), "{w:?}");
}

#[test]
fn a_goal_that_waits_for_its_tail_call_keeps_its_frame() {
    // `!get(X)` as the last step shares X with the trigger: the result must flow back.
    let (x, v) = (var("X"), var("V"));
    let s = Strategy::new()
        .belief(value(5))
        .goal(start())
        .plan(!start() >> (!get(x), report(x)))
        .plan(!get(x) >> (!go(x),))
        .plan((!go(v) | value(v)) >> ());
    let (_, world, w) = quiet_run(s, Default::default());
    assert_eq!(world.log, ["report(5)"], "{w:?}");
}

#[test]
fn belief_events_no_plan_handles_are_not_queued() {
    let quotas = profeta_engine::Quotas { events: 10, ..Default::default() };
    let mut agent = Agent::with_quotas("test", &Strategy::new().compile().program, quotas).unwrap();
    let seen_sym = agent.knowledge.symbols.intern("noise");
    for i in 0..1000 {
        agent.perceive(Term::structure(seen_sym, vec![Term::Int(i)]));
    }
    assert!(agent.cycle(&mut World::default()).is_ok());
    assert_eq!(agent.knowledge.beliefs.len(), 1000);
}

#[test]
fn a_goal_that_evaluates_to_a_number_fails_the_plan() {
    let mut program = Strategy::new().goal(start()).plan(!start() >> (after(),)).compile().program;
    let sum = profeta_sdk::syntax::Term::compound(
        "+",
        vec![profeta_sdk::syntax::Term::Int(1), profeta_sdk::syntax::Term::Int(2)],
    );
    program.plans[0].body[0] = profeta_sdk::syntax::Step::Achieve(sum);
    let mut agent = Agent::new(&program).unwrap();
    let mut world = World::default();
    while agent.cycle(&mut world).unwrap() {}
    let w = warnings(&mut agent);
    assert!(w[0].contains("`3` is not a goal"), "{w:?}");
    assert!(agent.is_finished());
}

#[test]
fn a_belief_plan_runs_on_top_of_the_intention_that_added_the_belief() {
    // Jason's default (`sameFocus`): the `+seen` plan runs before the rest of `+!start`.
    let x = var("X");
    let s = Strategy::new()
        .goal(start())
        .plan(!start() >> (seen(1), report("after")))
        .plan(seen(x) >> (report(x),));
    let (_, world, w) = quiet_run(s, Default::default());
    assert_eq!(world.log, ["report(1)", "report(\"after\")"], "{w:?}");
}

#[test]
fn initial_beliefs_keep_source_order_and_raise_events() {
    let x = var("X");
    let s = Strategy::new()
        .belief(value(1))
        .belief(value(2))
        .goal(start())
        .plan((!start() | value(x)) >> (report(x),))
        .plan(value(x) >> (step("seen", x),));
    let (_, world, w) = quiet_run(s, Default::default());
    // The two +value events are queued before !start; the first value in source order wins.
    assert_eq!(world.log, ["step(\"seen\",1)", "step(\"seen\",2)", "report(1)"], "{w:?}");
}

#[test]
fn a_term_that_doubles_every_cycle_hits_the_size_quota() {
    let x = var("X");
    fn f(a: impl profeta_sdk::IntoExpr, b: impl profeta_sdk::IntoExpr) -> profeta_sdk::Expr {
        profeta_sdk::Expr::Compound("f".into(), vec![a.into_expr(), b.into_expr()])
    }
    let s = Strategy::new()
        .goal(start())
        .plan(!start() >> (cur(atom("a")),))
        .plan(cur(x) >> (-cur(x), cur(f(x, x))));
    let quotas = profeta_engine::Quotas { term_nodes: 1000, ..Default::default() };
    let mut agent = Agent::with_quotas("doubler", &s.compile().program, quotas).unwrap();
    let mut world = World::default();
    let fault = loop {
        match agent.cycle(&mut world) {
            Ok(true) => continue,
            Ok(false) => panic!("the doubling never stops by itself"),
            Err(fault) => break fault,
        }
    };
    assert!(fault.0.starts_with("strategy `doubler` exceeded its limit of 1000 nodes in one term (1024 in `+cur(X) <- -cur(X); +cur(f(X,X)).`)"), "{fault}");
}

#[test]
fn a_context_that_explodes_hits_the_matching_quota() {
    let (a, b, c) = (var("A"), var("B"), var("C"));
    let mut s = Strategy::new().goal(start());
    for i in 0..100 {
        s = s.belief(value(i));
    }
    // value(A) & value(B) & value(C) & A + B + C > 1000: a million combinations, none holds.
    let s =
        s.plan((!start() | value(a) & value(b) & value(c) & (a + b + c).gt(1000)) >> (report(a),));
    let quotas = profeta_engine::Quotas { matches_per_cycle: 50_000, ..Default::default() };
    let mut agent = Agent::with_quotas("search", &s.compile().program, quotas).unwrap();
    let mut world = World::default();
    let fault = loop {
        match agent.cycle(&mut world) {
            Ok(true) => continue,
            Ok(false) => panic!("the search should be stopped"),
            Err(fault) => break fault,
        }
    };
    assert!(fault.0.starts_with("strategy `search` exceeded its limit of 50000 beliefs tried in contexts in one cycle (50001 in the context of `+!start : value(A)"), "{fault}");
}

#[test]
fn a_term_that_nests_deeper_every_step_hits_the_depth_quota() {
    // Each call wraps the goal's argument in 60 more levels: without a depth limit, the
    // engine's recursive term walks would overflow the host's stack.
    let t = var("T");
    let mut deep = profeta_sdk::IntoExpr::into_expr(t);
    for _ in 0..60 {
        deep = profeta_sdk::Expr::Compound("s".into(), vec![deep]);
    }
    let s = Strategy::new().goal(go(atom("z"))).plan(!go(t) >> (!go(deep),));
    let mut agent = Agent::new(&s.compile().program).unwrap();
    let mut world = World::default();
    let fault = loop {
        match agent.cycle(&mut world) {
            Ok(true) => continue,
            Ok(false) => panic!("the nesting never stops by itself"),
            Err(fault) => break fault,
        }
    };
    assert!(fault.0.contains("exceeded its limit of 100 levels of nesting in one term"), "{fault}");
}

/// Found by the `asl` fuzz target: an arithmetic operand whose arguments are numbers with no
/// integer result (`mod 0`, `div 0`) panicked the host. `mod 0` is NaN, as in Jason (which
/// takes it in doubles); `div 0`, which throws in Jason, stays an unevaluated term
/// (docs/agentspeak.md).
#[test]
fn a_division_by_zero_in_an_operand_does_not_panic() {
    let source = "!g(2).\n+!g(K) <- +v((7 * K) mod 0); ?v(X); .print(X); Y = K div 0; .print(Y).\n";
    assert_eq!(printed(source), ["NaN", "(2 div 0)"]);
}

/// Found by the `asl` fuzz target: `.sort` of the empty list took the logarithm of 0 for its
/// work estimate and panicked the host. Jason gives `[]`.
#[test]
fn sorting_the_empty_list_gives_the_empty_list() {
    assert_eq!(printed("!g.\n+!g <- .sort([], L); .print(L).\n"), ["[]"]);
}
