//! Whole programs through the parser: the benchmark programs of `../shared/bench` (copied in
//! the workspace's `bench/programs`) and programs covering every construct, each read back from its printed
//! form into the same agent.

use std::path::Path;

use profeta_syntax::{Agent, Literal, Step, Term, TriggerKind, TriggerOp, parse_agent};

fn read(path: &Path) -> Agent {
    let text = std::fs::read_to_string(path).unwrap();
    parse_agent(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `parse(to_source(parse(text))) == parse(text)`.
fn round_trip(agent: &Agent, what: &str) {
    let source = agent.to_source();
    let again =
        parse_agent(&source).unwrap_or_else(|e| panic!("{what} printed as:\n{source}\n{e}"));
    assert_eq!(&again, agent, "{what} printed as:\n{source}");
}

/// The `.asl` files in `dir` (relative to this crate), sorted.
fn asl_files(dir: &str) -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.retain(|p| p.extension().is_some_and(|e| e == "asl"));
    files.sort();
    files
}

#[test]
fn every_program_reads_back_from_its_printed_form() {
    let files: Vec<_> =
        asl_files("../../bench/programs").into_iter().chain(asl_files("tests/asl")).collect();
    assert!(files.len() >= 7, "{files:?}");
    for path in files {
        round_trip(&read(&path), &path.display().to_string());
    }
}

fn bench(name: &str) -> Agent {
    read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench/programs").join(name))
}

#[test]
fn benchmark_programs_parse_as_written() {
    let count = bench("count.asl");
    assert_eq!(count.goals, [Term::Atom("start".into())]);
    assert_eq!(count.plans.len(), 3);
    assert!(count.actions.is_empty(), "only internal actions: {:?}", count.actions);
    assert_eq!(
        count.plans[2].to_source(&count),
        "+!count(I) : t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1 - T0)); \
         .print(done(count,I)); .stopMAS."
    );
    let plans = bench("plans.asl");
    assert_eq!(plans.plans.len(), 1003);
    assert_eq!(plans.plans[1002].body, []);
    let concurrent = bench("concurrent.asl");
    let check = &concurrent.plans[4];
    assert_eq!(check.var_names, ["_0", "_1", "T0", "T1", "K", "_5", "L"]);
    assert!(matches!(&check.context[0], Literal::Internal(c) if c.name == "count"));
    assert!(matches!(&check.context[2], Literal::NotBelief(Term::Atom(a)) if a == "reported"));
    let start = &concurrent.plans[0];
    assert_eq!(start.body.iter().filter(|s| matches!(s, Step::AchieveNew(_))).count(), 10);
}

fn constructs() -> Agent {
    read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/asl/constructs.asl"))
}

#[test]
fn constructs_parse_into_the_syntax_they_mean() {
    let agent = constructs();
    assert_eq!(agent.beliefs[1].to_string(), "at(home)[source(self),certainty(0.9)]");
    assert_eq!(agent.beliefs[2], Term::Atom("~door_open".into()));
    assert_eq!(agent.beliefs[3].to_string(), r#"name('Big Robot',"say \"hi\"\n\ttab")"#);
    assert_eq!(agent.beliefs[4].to_string(), "limits([1,2.5,-3],[a|[b,c]])");
    assert_eq!(agent.rules.len(), 6);
    assert_eq!(
        agent.rules[2].to_source(&agent),
        "lonely(X) :- person(X) & not friend(X,_1) & not (busy(X) & tired(X))."
    );
    assert!(matches!(&agent.rules[3].body[0], Literal::Or(alts) if alts.len() == 2));
    let first = &agent.plans[0];
    assert_eq!(first.label.as_deref(), Some("first"));
    assert_eq!(first.annots.len(), 2);
    let triggers: Vec<(TriggerOp, TriggerKind)> =
        agent.plans.iter().map(|p| (p.trigger.op, p.trigger.kind)).collect();
    assert_eq!(
        &triggers[2..6],
        [
            (TriggerOp::Add, TriggerKind::Achieve),
            (TriggerOp::Del, TriggerKind::Achieve),
            (TriggerOp::Add, TriggerKind::Test),
            (TriggerOp::Del, TriggerKind::Test)
        ]
    );
    assert_eq!(agent.plans[8].trigger.atom, Term::Atom("~door_open".into()));
    let go = &agent.plans[2];
    assert!(matches!(
        &go.body[..],
        [
            Step::Act { .. },
            Step::ReplaceBelief(_),
            Step::AddBeliefLast(_),
            Step::AddBelief(_),
            Step::DelBelief(_)
        ]
    ));
    let names: Vec<(&str, u32)> =
        agent.actions.iter().map(|a| (a.name.as_str(), a.arity)).collect();
    assert_eq!(names, [("move", 1), ("stop", 0), ("unify_step", 2), ("Quoted Action", 1)]);
    assert!(agent.actions.iter().all(|a| !a.rust));
}

#[test]
fn bodies_hold_blocks_and_formula_arguments() {
    let agent = constructs();
    let lp = agent.plans.iter().find(|p| p.trigger.atom.to_string().starts_with("loop")).unwrap();
    let kinds: Vec<&str> = lp.body.iter().map(kind).collect();
    assert_eq!(
        kinds,
        [
            "check", "check", "internal", "internal", "if", "while", "for", "internal", "internal",
            "internal", "internal", "internal", "internal", "internal", "act", "check", "check",
            "check", "achieve"
        ]
    );
    let Step::If { branches, otherwise } = &lp.body[4] else { panic!() };
    assert_eq!((branches.len(), branches[1].condition.len(), otherwise.len()), (3 - 1, 2, 1));
    let Step::Internal(findall) = &lp.body[7] else { panic!() };
    assert_eq!(findall.args[1].named(&lp.var_names).to_string(), "finished(_5,K) & (K > 1)");
    let Step::Internal(wait) = &lp.body[3] else { panic!() };
    assert_eq!(wait.args[0].as_trigger().map(|t| t.prefix()), Some("+"));
    let Step::Check(cons) = &lp.body[16] else { panic!() };
    assert_eq!(
        cons.named(&lp.var_names).to_string(),
        "Z = [f(H)[a]|_16]".replace("_16", &lp.var_names[16])
    );
}

fn kind(step: &Step) -> &'static str {
    match step {
        Step::Act { .. } => "act",
        Step::Check(_) => "check",
        Step::Internal(_) => "internal",
        Step::If { .. } => "if",
        Step::While(_) => "while",
        Step::For(_) => "for",
        Step::Achieve(_) => "achieve",
        _ => "other",
    }
}
