//! Jason's extensions to AgentSpeak(L) in the engine: rules, disjunction and negated
//! conjunctions, internal actions, `!!g`, `-+b`, `+>b`, `if`/`while`/`for`, atomic plans and
//! `.wait`. Programs are built as syntax trees here (terms read from text), so these tests
//! need no parser of whole programs.

use profeta_engine::{
    ActionRequest, Agent, Clock, Environment, Fault, Knowledge, Outcome, Term, Trace,
};
use profeta_syntax::{self as syntax, Branch, InternalCall, Literal, Step, TriggerKind, TriggerOp};

/// Builds one clause's terms with shared variable numbering.
#[derive(Default)]
struct Clause {
    names: Vec<String>,
}

impl Clause {
    /// A term read from text, its variables numbered in this clause.
    fn t(&mut self, text: &str) -> syntax::Term {
        let parsed = syntax::parse_term(text).unwrap_or_else(|e| panic!("{text}: {e}"));
        parsed.term.map_vars(&mut |v| {
            let name = &parsed.vars[v as usize];
            let i = self.names.iter().position(|n| n == name).unwrap_or_else(|| {
                self.names.push(name.clone());
                self.names.len() - 1
            });
            syntax::Term::Var(i as u32)
        })
    }

    /// `text[annots]`.
    fn ann(&mut self, text: &str, annots: &[&str]) -> syntax::Term {
        let term = Box::new(self.t(text));
        syntax::Term::Annotated { term, annots: annots.iter().map(|a| self.t(a)).collect() }
    }

    fn belief(&mut self, text: &str) -> Literal {
        Literal::Belief(self.t(text))
    }

    /// `lhs op rhs` (the term reader has no relations).
    fn relation(&mut self, text: &str) -> Literal {
        let op =
            [" >= ", " <= ", " > ", " < ", " == ", " = "].into_iter().find(|op| text.contains(op));
        let op = op.unwrap_or_else(|| panic!("no relation in {text}"));
        let (lhs, rhs) = text.split_once(op).expect("found");
        let args = vec![self.t(lhs), self.t(rhs)];
        Literal::Relation(syntax::Term::compound(op.trim(), args))
    }

    fn ia(&mut self, name: &str, args: &[&str]) -> InternalCall {
        InternalCall { name: name.into(), args: args.iter().map(|a| self.t(a)).collect() }
    }

    fn print(&mut self, args: &[&str]) -> Step {
        Step::Internal(self.ia("print", args))
    }

    fn plan(
        self,
        op: TriggerOp,
        goal: syntax::Term,
        context: Vec<Literal>,
        body: Vec<Step>,
    ) -> syntax::Plan {
        let trigger = syntax::Trigger { op, kind: TriggerKind::Achieve, atom: goal };
        syntax::Plan {
            label: None,
            annots: Vec::new(),
            trigger,
            context,
            body,
            var_names: self.names,
        }
    }
}

/// `+!goal : context <- body.` built by `f` on a fresh clause.
fn achieve(goal: &str, f: impl FnOnce(&mut Clause) -> (Vec<Literal>, Vec<Step>)) -> syntax::Plan {
    let mut c = Clause::default();
    let goal = c.t(goal);
    let (context, body) = f(&mut c);
    c.plan(TriggerOp::Add, goal, context, body)
}

fn program(beliefs: &[&str], plans: Vec<syntax::Plan>) -> syntax::Agent {
    let mut c = Clause::default();
    syntax::Agent {
        beliefs: beliefs.iter().map(|b| c.t(b)).collect(),
        goals: vec![c.t("start")],
        plans,
        ..syntax::Agent::default()
    }
}

/// Records environment actions; `fails` fails.
#[derive(Default)]
struct World {
    actions: Vec<String>,
}

impl Environment for World {
    fn act(&mut self, kb: &mut Knowledge, req: ActionRequest<'_>) -> Result<Outcome, Fault> {
        let call = Term::structure(kb.symbols.intern(&req.decl.name), req.args.to_vec());
        self.actions.push(call.show(&kb.symbols).to_string());
        Ok(if req.decl.name == "fails" { Outcome::Failed("told to".into()) } else { Outcome::Done })
    }
    fn guard(&mut self, _: &mut Knowledge, _: u32, _: &[Term]) -> Result<bool, Fault> {
        unreachable!("no Rust guards here")
    }
}

/// Runs `agent` to the end; what it printed, with the clock stepping 10 ms a cycle.
fn run(agent: &syntax::Agent) -> (Vec<String>, Agent) {
    let mut agent = Agent::new(agent).expect("valid program");
    let mut world = World::default();
    let mut printed = Vec::new();
    for cycle in 0..10_000u64 {
        agent.set_clock(Clock { ms: cycle * 10 });
        agent.cycle(&mut world).expect("no fault");
        for entry in agent.take_trace() {
            if let Trace::Print(line) = entry {
                printed.push(line);
            }
        }
        if agent.is_finished() {
            break;
        }
    }
    (printed, agent)
}

/// Runs `n` cycles of an agent already made; what it printed.
fn cycles(agent: &mut Agent, n: usize) -> Vec<String> {
    let mut world = World::default();
    let mut printed = Vec::new();
    for _ in 0..n {
        agent.cycle(&mut world).expect("no fault");
        let entries = agent.take_trace().into_iter();
        printed
            .extend(entries.filter_map(|t| if let Trace::Print(p) = t { Some(p) } else { None }));
    }
    printed
}

fn prints(agent: &syntax::Agent) -> Vec<String> {
    run(agent).0
}

#[test]
fn print_concatenates_and_unquotes_strings() {
    let plan = achieve("start", |c| {
        (vec![], vec![c.print(&["\"x = \"", "1 + 1", "\" \"", "f(\"s\", 2.0, 2.5)"])])
    });
    // Whole numbers print without a fraction, as Jason's doubles do.
    assert_eq!(prints(&program(&[], vec![plan])), ["x = 2 f(\"s\",2,2.5)"]);
}

/// `parent(tom, bob). parent(bob, ann). parent(ann, joe).` and the ancestor rules.
fn family() -> syntax::Agent {
    let mut agent = program(&["parent(tom, bob)", "parent(bob, ann)", "parent(ann, joe)"], vec![]);
    let mut base = Clause::default();
    let head = base.t("ancestor(X, Y)");
    let body = vec![base.belief("parent(X, Y)")];
    agent.rules.push(syntax::Rule { head, body, var_names: base.names });
    let mut step = Clause::default();
    let head = step.t("ancestor(X, Y)");
    let body = vec![step.belief("parent(X, Z)"), step.belief("ancestor(Z, Y)")];
    agent.rules.push(syntax::Rule { head, body, var_names: step.names });
    agent
}

#[test]
fn recursive_rules_backtrack_in_contexts_and_findall() {
    let mut agent = family();
    agent.plans.push(achieve("start", |c| {
        let context = vec![c.belief("ancestor(tom, joe)")];
        let findall = c.ia("findall", &["Y", "ancestor(tom, Y)", "L"]);
        (context, vec![Step::Internal(findall), c.print(&["L"])])
    }));
    assert_eq!(prints(&agent), ["[bob,ann,joe]"]);
}

#[test]
fn a_rule_that_does_not_hold_leaves_the_next_plan() {
    let mut agent = family();
    agent.plans.push(achieve("start", |c| {
        (vec![c.belief("ancestor(joe, tom)")], vec![c.print(&["wrong"])])
    }));
    agent.plans.push(achieve("start", |c| (vec![], vec![c.print(&["right"])])));
    assert_eq!(prints(&agent), ["right"]);
}

#[test]
fn disjunction_and_negated_conjunction() {
    let plan = achieve("start", |c| {
        let or =
            Literal::Or(vec![vec![c.belief("a(X)"), c.relation("X > 5")], vec![c.belief("b(X)")]]);
        let not = Literal::Not(vec![c.belief("a(Y)"), c.relation("Y > 100")]);
        (vec![or, not], vec![c.print(&["X"])])
    });
    assert_eq!(prints(&program(&["a(1)", "b(7)"], vec![plan])), ["7"]);
}

#[test]
fn internal_actions_answer_in_contexts_and_bodies() {
    let plan = achieve("start", |c| {
        let context =
            vec![Literal::Internal(c.ia("member", &["X", "[3, 1, 2]"])), c.relation("X < 3")];
        let body = vec![
            Step::Internal(c.ia("length", &["[a, b, c]", "N"])),
            Step::Internal(c.ia("sort", &["[c, a, b, a]", "S"])),
            Step::Internal(c.ia("concat", &["[1]", "[2, 3]", "L"])),
            Step::Internal(c.ia("nth", &["1", "L", "Second"])),
            Step::Internal(c.ia("max", &["[4, 9, 2]", "Max"])),
            Step::Internal(c.ia("count", &["b(_)", "Count"])),
            c.print(&[
                "X", "\" \"", "N", "\" \"", "S", "\" \"", "L", "\" \"", "Second", "\" \"", "Max",
                "\" \"", "Count",
            ]),
        ];
        (context, body)
    });
    assert_eq!(prints(&program(&["b(1)", "b(2)"], vec![plan])), ["1 3 [a,a,b,c] [1,2,3] 2 9 2"]);
}

#[test]
fn a_failing_internal_action_fails_the_plan() {
    let start = achieve("start", |c| {
        (vec![], vec![Step::Internal(c.ia("nth", &["5", "[a]", "X"])), c.print(&["unreached"])])
    });
    let mut c = Clause::default();
    let goal = c.t("start");
    let recover = c.plan(
        TriggerOp::Del,
        goal,
        vec![],
        vec![Step::Internal(InternalCall {
            name: "print".into(),
            args: vec![syntax::Term::Str("recovered".into())],
        })],
    );
    assert_eq!(prints(&program(&[], vec![start, recover])), ["recovered"]);
}

#[test]
fn replace_add_last_and_new_intentions() {
    let start = achieve("start", |c| {
        let body = vec![
            Step::AddBelief(c.t("n(1)")),
            Step::AddBeliefLast(c.t("n(0)")),
            Step::ReplaceBelief(c.t("c(5)")),
            Step::AchieveNew(c.t("other")),
            Step::Internal(c.ia("findall", &["X", "n(X)", "L"])),
            Step::Internal(c.ia("findall", &["Y", "c(Y)", "M"])),
            c.print(&["L", "M"]),
        ];
        (vec![], body)
    });
    let other = achieve("other", |c| (vec![], vec![c.print(&["\"other\""])]));
    // `-+c(5)` replaces the first `c` (the beliefs keep source order): `c(1)`. `other` runs
    // in an intention of its own, which gets its plan after `start`'s next step.
    let printed = prints(&program(&["c(1)", "c(2)"], vec![start, other]));
    assert_eq!(printed, ["other", "[1,0][5,2]"]);
}

#[test]
fn if_elif_else_while_and_for() {
    let start = achieve("start", |c| {
        let branch = |c: &mut Clause, cond: &str, text: &str| Branch {
            condition: vec![c.relation(cond)],
            body: vec![c.print(&[text])],
        };
        let choose = Step::If {
            branches: vec![branch(c, "2 > 3", "\"if\""), branch(c, "2 > 1", "\"elif\"")],
            otherwise: vec![c.print(&["\"else\""])],
        };
        let count = Step::While(Branch {
            condition: vec![c.belief("k(K)"), c.relation("K < 3")],
            body: vec![c.print(&["K"]), Step::ReplaceBelief(c.t("k(K + 1)"))],
        });
        let each = Step::For(Branch {
            condition: vec![Literal::Internal(c.ia("member", &["M", "[x, y]"]))],
            body: vec![c.print(&["M"])],
        });
        (vec![], vec![choose, count, each, c.print(&["\"done\""])])
    });
    assert_eq!(prints(&program(&["k(0)"], vec![start])), ["elif", "0", "1", "2", "x", "y", "done"]);
}

#[test]
fn wait_suspends_only_its_intention() {
    let start = achieve("start", |c| {
        (vec![], vec![Step::AchieveNew(c.t("slow")), Step::AchieveNew(c.t("fast"))])
    });
    let slow = achieve("slow", |c| {
        (vec![], vec![Step::Internal(c.ia("wait", &["50"])), c.print(&["\"slow\""])])
    });
    let fast = achieve("fast", |c| (vec![], vec![c.print(&["\"fast\""])]));
    assert_eq!(prints(&program(&[], vec![start, slow, fast])), ["fast", "slow"]);
}

#[test]
fn an_atomic_plan_runs_alone() {
    let start = achieve("start", |c| {
        (vec![], vec![Step::AchieveNew(c.t("a")), Step::AchieveNew(c.t("b"))])
    });
    let a = |atomic: bool| {
        let mut plan =
            achieve("a", |c| (vec![], vec![c.print(&["a1"]), c.print(&["a2"]), c.print(&["a3"])]));
        if atomic {
            plan.label = Some("l".into());
            plan.annots = vec![syntax::Term::Atom("atomic".into())];
        }
        plan
    };
    let b = achieve("b", |c| (vec![], vec![c.print(&["b1"]), c.print(&["b2"])]));
    let plain = prints(&program(&[], vec![start.clone(), a(false), b.clone()]));
    assert_ne!(plain, ["a1", "a2", "a3", "b1", "b2"], "without atomic the intentions interleave");
    assert_eq!(prints(&program(&[], vec![start, a(true), b])), ["a1", "a2", "a3", "b1", "b2"]);
}

#[test]
fn stop_mas_ends_the_run() {
    let start = achieve("start", |c| {
        (vec![], vec![c.print(&["1"]), Step::Internal(c.ia("stopMAS", &[])), c.print(&["2"])])
    });
    let (printed, agent) = run(&program(&[], vec![start]));
    assert_eq!(printed, ["1"]);
    assert!(agent.is_stopped());
}

#[test]
fn drop_and_succeed_goals() {
    let start = achieve("start", |c| {
        (
            vec![],
            vec![
                Step::AchieveNew(c.t("forever")),
                Step::Achieve(c.t("quit")),
                c.print(&["\"after\""]),
            ],
        )
    });
    let forever = achieve("forever", |c| {
        (vec![], vec![Step::Internal(c.ia("wait", &["1000"])), c.print(&["\"woke\""])])
    });
    let quit = achieve("quit", |c| {
        (
            vec![],
            vec![
                Step::Internal(c.ia("drop_intention", &["forever"])),
                Step::Internal(c.ia("succeed_goal", &["quit"])),
                c.print(&["\"unreached\""]),
            ],
        )
    });
    assert_eq!(prints(&program(&[], vec![start, forever, quit])), ["after"]);
}

#[test]
fn unknown_internal_actions_are_refused_at_load() {
    let start = achieve("start", |c| (vec![], vec![Step::Internal(c.ia("teleport", &["1"]))]));
    let error = Agent::new(&program(&[], vec![start])).err().expect("refused").to_string();
    assert!(
        error.contains("`.teleport` with 1 argument(s), which is not in the library"),
        "{error}"
    );
}

#[test]
fn random_is_seeded() {
    let start = achieve("start", |c| {
        (vec![], vec![Step::Internal(c.ia("random", &["R"])), c.print(&["R"])])
    });
    let p = program(&[], vec![start]);
    let draw = |seed| {
        let mut agent = Agent::new(&p).unwrap();
        agent.seed(seed);
        cycles(&mut agent, 10)
    };
    assert_eq!(draw(1), draw(1));
    assert_ne!(draw(1), draw(2));
    let value: f64 = draw(3)[0].parse().unwrap();
    assert!((0.0..1.0).contains(&value));
}

#[test]
fn lists_with_a_tail_take_lists_apart_and_build_them() {
    // +!sum([H|T], A) <- !sum(T, A + H).   +!sum([], A) <- .print(A).
    let sum = |c: &mut Clause| {
        let list = syntax::Term::Cons { items: vec![c.t("H")], tail: Box::new(c.t("T")) };
        syntax::Term::compound("sum", vec![list, c.t("A")])
    };
    let mut c = Clause::default();
    let trigger = sum(&mut c);
    let recurse = vec![Step::Achieve(c.t("sum(T, A + H)"))];
    let step = c.plan(TriggerOp::Add, trigger, vec![], recurse);
    let done = achieve("sum([], A)", |c| (vec![], vec![c.print(&["A"])]));
    let start = achieve("start", |c| {
        let built = syntax::Term::Cons { items: vec![c.t("0")], tail: Box::new(c.t("[1, 2]")) };
        let bind = Step::Check(syntax::Term::compound("=", vec![c.t("L"), built]));
        (vec![], vec![bind, c.print(&["L"]), Step::Achieve(c.t("sum(L, 0)"))])
    });
    assert_eq!(prints(&program(&[], vec![start, step, done])), ["[0,1,2]", "3"]);
}

#[test]
fn wait_for_an_event_resumes_with_its_bindings_or_times_out() {
    let event =
        |c: &mut Clause| syntax::Term::trigger(TriggerOp::Add, TriggerKind::Belief, c.t("go(X)"));
    let start = achieve("start", |c| {
        (
            vec![],
            vec![
                Step::AchieveNew(c.t("listen")),
                Step::AchieveNew(c.t("impatient")),
                Step::Internal(c.ia("wait", &["30"])),
                Step::AddBelief(c.t("go(7)")),
            ],
        )
    });
    let listen = achieve("listen", |c| {
        let wait = InternalCall { name: "wait".into(), args: vec![event(c)] };
        (vec![], vec![Step::Internal(wait), c.print(&["\"heard \"", "X"])])
    });
    let impatient = achieve("impatient", |c| {
        let wait = InternalCall { name: "wait".into(), args: vec![event(c), c.t("10")] };
        (vec![], vec![Step::Internal(wait), c.print(&["\"unreached\""])])
    });
    let mut c = Clause::default();
    let goal = c.t("impatient");
    let gave_up = c.plan(
        TriggerOp::Del,
        goal,
        vec![],
        vec![Step::Internal(InternalCall {
            name: "print".into(),
            args: vec![syntax::Term::Str("timed out".into())],
        })],
    );
    assert_eq!(
        prints(&program(&[], vec![start, listen, impatient, gave_up])),
        ["timed out", "heard 7"]
    );
}

#[test]
fn beliefs_know_their_source() {
    let start = achieve("start", |c| {
        let seen = Literal::Belief(c.ann("b(X)", &["source(S)"]));
        (vec![seen], vec![c.print(&["X", "\" from \"", "S"])])
    });
    let p = program(&["b(1)"], vec![start.clone()]);
    assert_eq!(prints(&p), ["1 from self"]);
    // A perceived belief is `source(percept)`.
    let mut agent = Agent::new(&program(&[], vec![start])).unwrap();
    let b2 = Term::structure(agent.knowledge.symbols.intern("b"), vec![Term::Int(2)]);
    agent.perceive(b2);
    let printed = cycles(&mut agent, 20);
    assert_eq!(printed, ["2 from percept"]);
}

#[test]
fn removing_one_source_keeps_a_belief_held_for_another() {
    let start = achieve("start", |c| {
        let body = vec![
            Step::AddBelief(c.ann("b(1)", &["source(radio)"])),
            Step::DelBelief(c.ann("b(1)", &["source(self)"])),
            Step::Internal(c.ia("count", &["b(_)", "N"])),
            Step::Test(c.ann("b(1)", &["source(W)"])),
            Step::DelBelief(c.ann("b(1)", &["source(radio)"])),
            Step::Internal(c.ia("count", &["b(_)", "M"])),
            c.print(&["N", "W", "M"]),
        ];
        (vec![], body)
    });
    assert_eq!(prints(&program(&["b(1)"], vec![start])), ["1radio0"]);
}

#[test]
fn failure_events_say_what_failed() {
    let failing = |goal: &str, step: Step| achieve(goal, |_| (vec![], vec![step]));
    let mut c = Clause::default();
    let a = failing("a", Step::Act { action: 0, args: vec![] });
    let b = failing("b", Step::Internal(c.ia("fail", &[])));
    let start = achieve("start", |c| {
        (
            vec![],
            vec![Step::Achieve(c.t("a")), Step::Achieve(c.t("b")), Step::Achieve(c.t("nothing"))],
        )
    });
    let handler = |goal: &str| {
        let mut c = Clause::default();
        let trigger = c.ann(goal, &["error(E)"]);
        let print = Step::Internal(InternalCall {
            name: "print".into(),
            args: vec![c.t(goal), c.t("\" \""), c.t("E")],
        });
        c.plan(TriggerOp::Del, trigger, vec![], vec![print])
    };
    let mut p = program(&[], vec![start, a, b, handler("a"), handler("b"), handler("nothing")]);
    p.actions.push(syntax::ActionDecl { name: "fails".into(), arity: 0, rust: false });
    assert_eq!(prints(&p), ["a action_failed", "b ia_failed", "nothing no_relevant"]);
}

#[test]
fn a_trigger_can_ask_for_the_source() {
    let mut c = Clause::default();
    let trigger = c.ann("seen(X)", &["source(percept)"]);
    let react = c.plan(
        TriggerOp::Add,
        trigger,
        vec![],
        vec![Step::Internal(InternalCall {
            name: "print".into(),
            args: vec![syntax::Term::Var(0)],
        })],
    );
    let mut react = react;
    react.trigger.kind = TriggerKind::Belief;
    let start = achieve("start", |c| (vec![], vec![Step::AddBelief(c.t("seen(self_made)"))]));
    let mut agent = Agent::new(&program(&[], vec![start, react])).unwrap();
    let seen = agent.knowledge.symbols.intern("seen");
    let eye = Term::Atom(agent.knowledge.symbols.intern("eye"));
    agent.perceive(Term::structure(seen, vec![eye]));
    let printed = cycles(&mut agent, 20);
    assert_eq!(printed, ["eye"]);
}

/// Runs the last applicable plan and always the newest runnable intention.
struct Contrary;

impl profeta_engine::Selection for Contrary {
    fn option(&mut self, plans: &[usize]) -> usize {
        plans.len() - 1
    }
    fn chooses_options(&self) -> bool {
        true
    }
    fn intention(&mut self, runnable: &[u64]) -> usize {
        runnable.len() - 1
    }
}

#[test]
fn selection_functions_can_be_replaced_from_rust() {
    let first = achieve("start", |c| (vec![], vec![c.print(&["first"])]));
    let second = achieve("start", |c| (vec![], vec![c.print(&["second"])]));
    let p = program(&[], vec![first, second]);
    assert_eq!(prints(&p), ["first"], "Jason's default: the first applicable plan");
    let mut agent = Agent::new(&p).unwrap();
    agent.set_selection(Box::new(Contrary));
    let printed = cycles(&mut agent, 20);
    assert_eq!(printed, ["second"]);
}

#[test]
fn expressions_in_a_belief_pattern_are_evaluated_first() {
    let plan = achieve("start", |c| {
        let n = c.t("N");
        let context = vec![
            Literal::Relation(syntax::Term::compound("=", vec![n, c.t("7")])),
            c.belief("fact(N mod 5, V)"),
        ];
        (context, vec![c.print(&["V"])])
    });
    assert_eq!(prints(&program(&["fact(2, two)", "fact(7, seven)"], vec![plan])), ["two"]);
}

#[test]
fn findall_and_count_answer_through_internal_queries_such_as_intend() {
    // The query of `.findall` and `.count` is a term: an internal action in it (`.intend`,
    // `.member`) is asked as in a context, not looked up as a belief named `.intend`.
    let source = r#"
        !start.
        +!start <- !!hold(1); !!hold(2); .print(wait); .print(wait);
            .findall(X, .intend(hold(X)), L); .count(.intend(hold(_)), N);
            .findall(Y, .member(Y, [a, b, c]) & Y \== a, M); .print(L, N, M); .stopMAS.
        +!hold(X) <- .wait(100000).
    "#;
    let program = syntax::parse_agent(source).expect("parses");
    let (printed, _) = run(&program);
    assert_eq!(printed, ["wait", "wait", "[1,2]2[b,c]"]);
}

#[test]
fn a_goal_with_annotations_returns_to_its_caller_when_achieved() {
    // `!g(1)[foo]` posts `+!g(1)[foo, source(self)]`, which the annotated plan takes; once it
    // is achieved the caller goes on, its variables bound by the goal's formula.
    let source = r#"
        !start.
        +!start <- !g(1)[foo]; !h(X)[foo]; .print(after(X)).
        +!g(X)[foo] <- .print(got(X)).
        +!g(X) <- .print(plain(X)).
        +!h(2)[foo] <- .print(h).
    "#;
    let program = syntax::parse_agent(source).expect("parses");
    let (printed, _) = run(&program);
    assert_eq!(printed, ["got(1)", "h", "after(2)"]);
}
