//! Jason's language beyond AgentSpeak(L), construct by construct: the operator builder,
//! `agentspeak!` and the parser (`parse_agent`, what `include_asl!` uses) must give the same
//! program for the same agent.

use profeta_sdk::prelude::*;
use profeta_sdk::syntax::parse_agent;
use profeta_sdk::{Expr, IntoExpr, agentspeak, strong_not};

profeta_sdk::declare! {
    belief at(place);
    belief count(n);
    belief seen(items);
    belief parent(a, b);
    belief ancestor(a, b);
    belief ok;
    goal go;
    goal run(n);
    goal report;
    goal ask;
    action wait;
    action say(text);
}

/// Asserts that the three front ends agree, and gives the program's source.
fn agree(from_builder: Strategy, from_macro: Strategy, jason: &str) -> String {
    let (b, m) = (from_builder.compile(), from_macro.compile());
    let parsed = parse_agent(jason).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(b.program, parsed, "builder:\n{}parser:\n{}", b.to_source(), parsed.to_source());
    assert_eq!(m.program, parsed, "macro:\n{}parser:\n{}", m.to_source(), parsed.to_source());
    b.to_source()
}

fn num(n: i64) -> Expr {
    n.into_expr()
}

#[test]
fn rules() {
    let (x, y, z) = (var("X"), var("Y"), var("Z"));
    let from_builder = Strategy::new()
        .rule(ancestor(x, y), parent(x, y))
        .rule(ancestor(x, y), parent(x, z) & ancestor(z, y))
        .rule(ok(), ());
    let from_macro = agentspeak! {
        ancestor(X, Y) :- parent(X, Y).
        ancestor(X, Y) :- parent(X, Z) & ancestor(Z, Y).
        ok :- true.
    };
    let jason = "ancestor(X, Y) :- parent(X, Y).
        ancestor(X, Y) :- parent(X, Z) & ancestor(Z, Y).
        ok :- true.";
    assert_eq!(
        agree(from_builder, from_macro, jason),
        "ancestor(X,Y) :- parent(X,Y).\nancestor(X,Y) :- parent(X,Z) & ancestor(Z,Y).\nok.\n"
    );
}

#[test]
fn internal_actions_as_steps_and_conditions() {
    let (x, n, p, l, c) = (var("X"), var("N"), var("P"), var("L"), var("C"));
    let from_builder = Strategy::new().plan(
        (!go() | ia::member(x, list([1, 2])) & ia::length(list([atom("a")]), n))
            >> (
                ia::print(("x = ", x, n)),
                ia::wait(100),
                ia::findall(p, at(p), l),
                ia::count(at(var("_")), c),
                ia::findall(p, compound("&", (at(p), count(p))), l),
                ia::concat((l, l, l)),
                ia::drop_intention(()),
                ia::stopMAS(),
            ),
    );
    let from_macro = agentspeak! {
        +!go : .member(X, [1, 2]) & .length([a], N)
            <- .print("x = ", X, N); .wait(100); .findall(P, at(P), L); .count(at(_), C);
               .findall(P, at(P) & count(P), L); .concat(L, L, L); .drop_intention; .stopMAS.
    };
    let jason = "+!go : .member(X, [1, 2]) & .length([a], N)
        <- .print(\"x = \", X, N); .wait(100); .findall(P, at(P), L); .count(at(_), C);
           .findall(P, at(P) & count(P), L); .concat(L, L, L); .drop_intention; .stopMAS.";
    assert_eq!(
        agree(from_builder, from_macro, jason),
        "+!go : .member(X,[1,2]) & .length([a],N) <- .print(\"x = \",X,N); .wait(100); \
         .findall(P,at(P),L); .count(at(_4),C); .findall(P,at(P) & count(P),L); \
         .concat(L,L,L); .drop_intention; .stopMAS.\n"
    );
}

#[test]
fn new_intentions_belief_updates_and_test_goal_failure() {
    let p = var("P");
    let from_builder = Strategy::new()
        .plan(!go() >> (!!go(), replace(count(1)), add_last(count(2)), count(3)))
        .plan(-test(at(p)) >> (ia::print(p),));
    let from_macro = agentspeak! {
        +!go <- !!go; -+count(1); +>count(2); +<count(3).
        -?at(P) <- .print(P).
    };
    let jason = "+!go <- !!go; -+count(1); +>count(2); +<count(3).\n-?at(P) <- .print(P).";
    assert_eq!(
        agree(from_builder, from_macro, jason),
        "+!go <- !!go; -+count(1); +>count(2); +count(3).\n-?at(P) <- .print(P).\n"
    );
}

#[test]
fn negation_and_disjunction_in_contexts() {
    let n = var("N");
    let from_builder = Strategy::new()
        .plan(
            (!go()
                | not(at(atom("home")) & count(1))
                    & or(or(at(atom("work")), count(n) & n.gt(1)), not(at(atom("x")))))
                >> (wait(),),
        )
        .plan((!go() | at(atom("home")) | at(atom("work")) | n.lt(0)) >> ())
        .plan((!go() | not(ia::member(n, list([1]))) | not(n.gt(1))) >> ());
    let from_macro = agentspeak! {
        +!go : not (at(home) & count(1)) & (at(work) | count(N) & N > 1 | not at(x)) <- wait.
        +!go : at(home) | at(work) | N < 0.
        +!go : not .member(N, [1]) | not (N > 1).
    };
    let jason =
        "+!go : not (at(home) & count(1)) & (at(work) | count(N) & N > 1 | not at(x)) <- wait.
        +!go : at(home) | at(work) | N < 0.
        +!go : not .member(N, [1]) | not (N > 1).";
    assert_eq!(
        agree(from_builder, from_macro, jason),
        "+!go : not (at(home) & count(1)) & (at(work) | (count(N) & N > 1) | not at(x)) <- wait.
+!go : (at(home) | at(work) | N < 0) <- true.
+!go : (not (.member(N,[1])) | not (N > 1)) <- true.
"
    );
}

#[test]
fn if_elif_else_while_and_for() {
    let (n, c, x) = (var("N"), var("C"), var("X"));
    let from_builder = Strategy::new().plan(
        (!go() | count(n))
            >> (
                when(n.gt(5), (ia::print("big"),))
                    .elif(n.gt(1), (ia::print("mid"), wait()))
                    .otherwise((ia::print("small"),)),
                when(at(atom("home")), (wait(),)),
                repeat_while(count(c) & c.lt(10), (replace(count(c + 1)),)),
                for_each(ia::member(x, list([1, 2])), (ia::print(x),)),
                when((), ()),
            ),
    );
    let from_macro = agentspeak! {
        +!go : count(N) <-
            if (N > 5) { .print("big") } elif (N > 1) { .print("mid"); wait } else { .print("small") };
            if (at(home)) { wait };
            while (count(C) & C < 10) { -+count(C + 1) };
            for (.member(X, [1, 2])) { .print(X) };
            if (true) { true }.
    };
    let jason = "+!go : count(N) <-
        if (N > 5) { .print(\"big\") } elif (N > 1) { .print(\"mid\"); wait } else { .print(\"small\") };
        if (at(home)) { wait };
        while (count(C) & C < 10) { -+count(C + 1) };
        for (.member(X, [1, 2])) { .print(X) };
        if (true) { true }.";
    let source = agree(from_builder, from_macro, jason);
    assert!(source.contains("if (N > 5) {"), "{source}");
    assert!(source.contains("for (.member(X,[1,2])) {"), "{source}");
}

#[test]
fn plan_label_annotations() {
    let from_builder = Strategy::new()
        .plan((!go() >> (wait(),)).label("l").atomic())
        .plan((!go() >> ()).label("m").annotated((atom("atomic"), compound("note", 1))));
    let from_macro = agentspeak! {
        @l[atomic] +!go <- wait.
        @m[atomic, note(1)] +!go.
    };
    let jason = "@l[atomic] +!go <- wait.\n@m[atomic, note(1)] +!go.";
    assert_eq!(
        agree(from_builder, from_macro, jason),
        "@l[atomic] +!go <- wait.\n@m[atomic,note(1)] +!go <- true.\n"
    );
}

#[test]
fn annotations_on_beliefs_and_triggers() {
    let (p, s, c) = (var("P"), var("S"), var("C"));
    let from_builder = Strategy::new()
        .belief(count(0).annotated(source(atom("self"))))
        .plan(
            (at(p).annotated(source(s)) | count(var("N")).annotated((source(atom("self")), 1)))
                >> (at(p).annotated(source(atom("self"))), test(count(c).annotated(source(s)))),
        )
        .plan(!run(compound("pos", 1).annotated(atom("x"))) >> ());
    let from_macro = agentspeak! {
        count(0)[source(self)].
        +at(P)[source(S)] : count(N)[source(self), 1] <- +at(P)[source(self)]; ?count(C)[source(S)].
        +!run(pos(1)[x]).
    };
    let jason = "count(0)[source(self)].
        +at(P)[source(S)] : count(N)[source(self), 1] <- +at(P)[source(self)]; ?count(C)[source(S)].
        +!run(pos(1)[x]).";
    assert_eq!(
        agree(from_builder, from_macro, jason),
        "count(0)[source(self)].
+at(P)[source(S)] : count(N)[source(self),1] <- +at(P)[source(self)]; ?count(C)[source(S)].
+!run(pos(1)[x]) <- true.
"
    );
}

#[test]
fn strong_negation() {
    let p = var("P");
    let from_builder = Strategy::new().belief(strong_not(at(atom("home")))).plan(
        (strong_not(at(p)) | not(strong_not(count(1))))
            >> (-strong_not(at(p)), strong_not(count(2)), !run(atom("~seen"))),
    );
    let from_macro = agentspeak! {
        ~at(home).
        +~at(P) : not ~count(1) <- -~at(P); +~count(2); !run(~seen).
    };
    let jason = "~at(home).\n+~at(P) : not ~count(1) <- -~at(P); +~count(2); !run(~seen).";
    assert_eq!(
        agree(from_builder, from_macro, jason),
        "~at(home).\n+~at(P) : not ~count(1) <- -~at(P); +~count(2); !run(~seen).\n"
    );
}

#[test]
fn lists_with_a_tail() {
    let (h, t, r) = (var("H"), var("T"), var("R"));
    let from_builder = Strategy::new().plan(
        (!go() | seen(cons(h, t)) & seen(cons((atom("a"), atom("b")), r)))
            >> (ia::print((h, t, r)),),
    );
    let from_macro = agentspeak! {
        +!go : seen([H|T]) & seen([a, b | R]) <- .print(H, T, R).
    };
    let jason = "+!go : seen([H|T]) & seen([a, b | R]) <- .print(H, T, R).";
    assert_eq!(
        agree(from_builder, from_macro, jason),
        "+!go : seen([H|T]) & seen([a,b|R]) <- .print(H,T,R).\n"
    );
}

#[test]
fn triggers_as_terms() {
    let x = var("X");
    let from_builder = Strategy::new().plan(
        !go()
            >> (
                ia::wait(event(at(atom("home")))),
                ia::wait((event(-!go()), 10)),
                ia::wait(event(test(at(x)))),
                ia::wait(event(-count(x))),
            ),
    );
    let from_macro = agentspeak! {
        +!go <- .wait({+at(home)}); .wait({-!go}, 10); .wait({+?at(X)}); .wait({-count(X)}).
    };
    let jason =
        "+!go <- .wait({+at(home)}); .wait({-!go}, 10); .wait({+?at(X)}); .wait({-count(X)}).";
    assert_eq!(
        agree(from_builder, from_macro, jason),
        "+!go <- .wait({+at(home)}); .wait({-!go},10); .wait({+?at(X)}); .wait({-count(X)}).\n"
    );
}

#[test]
fn operators_rust_lacks() {
    let (n, x) = (var("N"), var("X"));
    let from_builder = Strategy::new().plan(
        (!run(n) | x.univ(list([atom("f"), list([num(1)]), list(Vec::<Expr>::new())])))
            >> (
                x.unify(n.int_div(2)),
                x.unify(n.pow(2)),
                x.unify(-n),
                x.unify(-(n + 1)),
                x.unify(num(2).pow(n).int_div(3)),
            ),
    );
    let from_macro = agentspeak! {
        +!run(N) : X =.. [f, [1], []] <- X = N div 2; X = N ** 2; X = -N; X = -(N + 1); X = 2 ** N div 3.
    };
    let jason = "+!run(N) : X =.. [f, [1], []] <- X = N div 2; X = N ** 2; X = -N; X = -(N + 1); X = 2 ** N div 3.";
    let source = agree(from_builder, from_macro, jason);
    assert!(source.contains("X = (N div 2); X = (N ** 2)"), "{source}");
}

#[test]
fn internal_actions_are_data_inside_terms() {
    let x = var("X");
    let from_builder = Strategy::new()
        .plan(!go() >> (say(compound(".member", (x, list([1])))), say(compound(">", (x, 1)))));
    let from_macro = agentspeak! {
        +!go <- say(.member(X, [1])); say(X > 1).
    };
    let jason = "+!go <- say(.member(X, [1])); say(X > 1).";
    agree(from_builder, from_macro, jason);
}

/// The example of `docs/dsl.md`.
#[test]
fn the_documented_example() {
    let from_macro = agentspeak! {
        ancestor(X, Y) :- parent(X, Y) | parent(X, Z) & ancestor(Z, Y).
        @report[atomic] +!report : .findall(Y, ancestor(ann, Y), L) <-
            for (.member(Y, L)) { .print("- ", Y) };
            if (.length(L, N) & N > 2) { -+count(N) } else { !!ask };
            .wait({+count(_)}, 100).
    };
    let jason = r#"
        ancestor(X, Y) :- parent(X, Y) | parent(X, Z) & ancestor(Z, Y).
        @report[atomic] +!report : .findall(Y, ancestor(ann, Y), L) <-
            for (.member(Y, L)) { .print("- ", Y) };
            if (.length(L, N) & N > 2) { -+count(N) } else { !!ask };
            .wait({+count(_)}, 100).
    "#;
    assert_eq!(from_macro.compile().program, parse_agent(jason).unwrap());
}
