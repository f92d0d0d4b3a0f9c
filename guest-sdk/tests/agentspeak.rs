//! `agentspeak!` against the operator builder: both must build the same program.

use profeta_sdk::prelude::*;
use profeta_sdk::syntax::Term;
use profeta_sdk::{Expr, IntoExpr, agentspeak};

profeta_sdk::declare! {
    // The paper's Figure 2.
    belief object_seen(kind, x, y);
    belief arm_deployed(t);
    goal prepare_arm(t);
    goal reach_object(x, y);
    goal pick_object(t);
    action retract_arm(t);
    action deploy_arm(t);
    action orientate_towards(x, y);
    action go_to(x, y);
    action activate_arm(t);
    // More vocabulary for the other constructs.
    belief count(n);
    belief holding(item);
    belief seen(items);
    belief pair(a, b);
    belief goal at(place);
    goal go;
    goal start;
    goal step(n);
    goal count_to(n);
    action say(text);
    action wait;
    action log_count(n: i64) => log;
    guard many(n: i64) => more_than_one;
}

fn log(n: i64) -> Result<(), String> {
    if n < 0 { Err(format!("negative count {n}")) } else { Ok(()) }
}

fn more_than_one(n: i64) -> bool {
    n > 1
}

/// A number as an `Expr`, so builder arithmetic can start with a constant.
fn num(n: i64) -> Expr {
    n.into_expr()
}

/// Asserts that both strategies compile to the same program, and gives its source.
fn same(from_macro: Strategy, from_builder: Strategy) -> String {
    let (m, b) = (from_macro.compile(), from_builder.compile());
    assert_eq!(m.program, b.program, "macro:\n{}builder:\n{}", m.to_source(), b.to_source());
    m.to_source()
}

#[test]
fn figure_2_matches_the_builder() {
    let from_macro = agentspeak! {
        +object_seen(Type, X, Y) : true <- !prepare_arm(Type); !reach_object(X, Y); !pick_object(Type).
        +!prepare_arm(ball) : arm_deployed(cylinder) <- retract_arm(cylinder); deploy_arm(ball).
        +!prepare_arm(cylinder) : arm_deployed(ball) <- retract_arm(ball); deploy_arm(cylinder).
        +!prepare_arm(X) : arm_deployed(X) <- true.
        +!reach_object(X, Y) : true <- orientate_towards(X, Y); go_to(X, Y).
        +!pick_object(X) : true <- activate_arm(X).
    };
    let (ty, x, y) = (var("Type"), var("X"), var("Y"));
    let (ball, cylinder) = (|| atom("ball"), || atom("cylinder"));
    let from_builder = Strategy::new()
        .plan(object_seen(ty, x, y) >> (!prepare_arm(ty), !reach_object(x, y), !pick_object(ty)))
        .plan(
            (!prepare_arm(ball()) | arm_deployed(cylinder()))
                >> (retract_arm(cylinder()), deploy_arm(ball())),
        )
        .plan(
            (!prepare_arm(cylinder()) | arm_deployed(ball()))
                >> (retract_arm(ball()), deploy_arm(cylinder())),
        )
        .plan((!prepare_arm(x) | arm_deployed(x)) >> ())
        .plan(!reach_object(x, y) >> (orientate_towards(x, y), go_to(x, y)))
        .plan(!pick_object(x) >> (activate_arm(x),));
    assert_eq!(
        same(from_macro, from_builder),
        "\
+object_seen(Type,X,Y) <- !prepare_arm(Type); !reach_object(X,Y); !pick_object(Type).
+!prepare_arm(ball) : arm_deployed(cylinder) <- retract_arm(cylinder); deploy_arm(ball).
+!prepare_arm(cylinder) : arm_deployed(ball) <- retract_arm(ball); deploy_arm(cylinder).
+!prepare_arm(X) : arm_deployed(X) <- true.
+!reach_object(X,Y) <- orientate_towards(X,Y); go_to(X,Y).
+!pick_object(X) <- activate_arm(X).
"
    );
}

#[test]
fn initial_beliefs_and_goals() {
    let from_macro = agentspeak! {
        count(0).
        arm_deployed(ball).
        pair("a", -2.5).
        !start.
        !count_to(10).
    };
    let from_builder = Strategy::new()
        .belief(count(0))
        .belief(arm_deployed(atom("ball")))
        .belief(pair("a", -2.5))
        .goal(start())
        .goal(count_to(10));
    assert_eq!(
        same(from_macro, from_builder),
        "count(0).\narm_deployed(ball).\npair(\"a\",-2.5).\n!start.\n!count_to(10).\n"
    );
}

#[test]
fn not_and_relations_in_contexts() {
    let from_macro = agentspeak! {
        +!go : not holding(_) & count(N) & N > 1 & N <= 10 & N != 5 <- wait.
        +!go : count(N) & N >= 2 * 3 & N < -1 & N == 0 & N = M <- say(M).
    };
    let (n, m) = (var("N"), var("M"));
    let from_builder = Strategy::new()
        .plan(
            (!go() | not(holding(var("_"))) & count(n) & n.gt(1) & n.le(10) & n.differs(5))
                >> (wait(),),
        )
        .plan(
            (!go() | count(n) & n.ge(num(2) * 3) & n.lt(-1) & n.equals(0) & n.unify(m))
                >> (say(m),),
        );
    assert_eq!(
        same(from_macro, from_builder),
        "\
+!go : not holding(_0) & count(N) & N > 1 & N <= 10 & N \\== 5 <- wait.
+!go : count(N) & N >= (2 * 3) & N < -1 & N == 0 & N = M <- say(M).
"
    );
}

#[test]
fn arithmetic_in_arguments() {
    let from_macro = agentspeak! {
        +!count_to(N) : count(C) & C < N <- -count(C); +count(C + 1); !count_to(N).
        +!step(N) <- !step(N + 1); !step(1 + N * 2); !step((N + 1) * 2); !step(N mod 3 - N / 2).
    };
    let (n, c) = (var("N"), var("C"));
    let from_builder = Strategy::new()
        .plan((!count_to(n) | count(c) & c.lt(n)) >> (-count(c), count(c + 1), !count_to(n)))
        .plan(
            !step(n)
                >> (!step(n + 1), !step(num(1) + n * 2), !step((n + 1) * 2), !step(n % 3 - n / 2)),
        );
    assert_eq!(
        same(from_macro, from_builder),
        "\
+!count_to(N) : count(C) & C < N <- -count(C); +count(C + 1); !count_to(N).
+!step(N) <- !step(N + 1); !step(1 + (N * 2)); !step((N + 1) * 2); !step((N mod 3) - (N / 2)).
"
    );
}

#[test]
fn named_guards_and_rust_actions() {
    let from_macro = agentspeak! {
        +count(N) : many(N) <- log_count(N); say("many").
    };
    let n = var("N");
    let from_builder = Strategy::new().plan((count(n) | many(n)) >> (log_count(n), say("many")));
    let compiled = from_macro.compile();
    assert_eq!(compiled.program, from_builder.compile().program);
    assert_eq!(compiled.to_source(), "+count(N) : many(N) <- log_count(N); say(\"many\").\n");
    assert!(compiled.guard(0, &[Term::Int(2)]));
    assert!(!compiled.guard(0, &[Term::Int(1)]));
    assert!(compiled.program.actions[0].rust);
    assert!(!compiled.program.actions[1].rust);
    assert_eq!(compiled.act(0, &[Term::Int(3)]), Ok(()));
    assert!(compiled.act(0, &[Term::Int(-1)]).is_err());
}

#[test]
fn failure_deletion_and_test_triggers() {
    let from_macro = agentspeak! {
        -!go <- say("failed"); !go.
        -holding(X) <- say(X).
        +?at(P) <- ?count(P).
        +!start <- ?holding(_); -holding(ball).
    };
    let (x, p) = (var("X"), var("P"));
    let from_builder = Strategy::new()
        .plan(-!go() >> (say("failed"), !go()))
        .plan(-holding(x) >> (say(x),))
        .plan(test(at(p)) >> (test(count(p)),))
        .plan(!start() >> (test(holding(var("_"))), -holding(atom("ball"))));
    assert_eq!(
        same(from_macro, from_builder),
        "\
-!go <- say(\"failed\"); !go.
-holding(X) <- say(X).
+?at(P) <- ?count(P).
+!start <- ?holding(_0); -holding(ball).
"
    );
}

#[test]
fn labels() {
    let from_macro = agentspeak! {
        @first +!go : at(home) <- wait.
        @second +!go.
    };
    let from_builder = Strategy::new()
        .plan(((!go() | at(atom("home"))) >> (wait(),)).label("first"))
        .plan((!go() >> ()).label("second"));
    assert_eq!(
        same(from_macro, from_builder),
        "@first +!go : at(home) <- wait.\n@second +!go <- true.\n"
    );
}

#[test]
fn lists_and_nested_terms() {
    let from_macro = agentspeak! {
        seen([]).
        +!go <- +seen([a, 1, "s", [X, pos(X, 2.5)], true]); +pair(pos(1, -2), go).
    };
    let x = var("X");
    let pos = |a: Expr, b: Expr| Expr::Compound("pos".to_string(), vec![a, b]);
    let items = vec![
        atom("a"),
        num(1),
        "s".into_expr(),
        list([x.into_expr(), pos(x.into_expr(), 2.5.into_expr())]),
        atom("true"),
    ];
    let from_builder = Strategy::new()
        .belief(seen(list(Vec::<Expr>::new())))
        .plan(!go() >> (seen(list(items)), pair(pos(num(1), num(-2)), atom("go"))));
    assert_eq!(
        same(from_macro, from_builder),
        "seen([]).\n+!go <- +seen([a,1,\"s\",[X,pos(X,2.5)],true]); +pair(pos(1,-2),go).\n"
    );
}

#[test]
fn anonymous_variables_are_fresh() {
    let compiled = agentspeak! {
        +pair(_, _) : pair(_, Y) <- say(Y).
        +pair(_1, _) <- say(_1).
    }
    .compile();
    // Named after their index, as the parser names them, so both give the same program.
    assert_eq!(compiled.program.plans[0].var_names, ["_0", "_1", "_2", "Y"]);
    // A fresh name never captures a variable the plan names itself.
    assert_eq!(compiled.program.plans[1].var_names, ["_1", "__1"]);
    assert_eq!(compiled.program.plans[1].to_source(&compiled.program), "+pair(_1,__1) <- say(_1).");
    let parsed = profeta_sdk::syntax::parse_agent(
        "+pair(_, _) : pair(_, Y) <- say(Y).\n+pair(_1, _) <- say(_1).",
    );
    assert_eq!(compiled.program, parsed.unwrap());
}

#[test]
fn integer_at_the_end_of_a_clause() {
    let from_macro = agentspeak! {
        count(3).
        +!go <- X = 3.
        +!start : count(N) & N > 2.
        +!step(N) <- N = 2.5.
    };
    let (x, n) = (var("X"), var("N"));
    let from_builder = Strategy::new()
        .belief(count(3))
        .plan(!go() >> (x.unify(3),))
        .plan((!start() | count(n) & n.gt(2)) >> ())
        .plan(!step(n) >> (n.unify(2.5),));
    assert_eq!(
        same(from_macro, from_builder),
        "count(3).\n+!go <- X = 3.\n+!start : count(N) & N > 2 <- true.\n+!step(N) <- N = 2.5.\n"
    );
}

#[test]
fn beliefs_in_bodies_and_belief_goals() {
    let from_macro = agentspeak! {
        +!at(P) : at(P).
        +!at(P) <- go_to(P, 0); at(P); +count(1); -at(P); !at(P).
        +at(P) : not at(home) <- !at(home).
    };
    let p = var("P");
    let home = || atom("home");
    let from_builder = Strategy::new()
        .plan((!at(p) | at(p)) >> ())
        .plan(!at(p) >> (go_to(p, 0), at(p), count(1), -at(p), !at(p)))
        .plan((at(p) | not(at(home()))) >> (!at(home()),));
    assert_eq!(
        same(from_macro, from_builder),
        "\
+!at(P) : at(P) <- true.
+!at(P) <- go_to(P,0); +at(P); +count(1); -at(P); !at(P).
+at(P) : not at(home) <- !at(home).
"
    );
}

#[test]
fn empty_program() {
    assert_eq!(agentspeak! {}.compile().to_source(), "");
}
