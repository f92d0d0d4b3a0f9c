//! Jason's language beyond AgentSpeak(L), written in Rust: most of the program with
//! `agentspeak!`, the rest with the operator builder, both on the names declared here. It
//! runs under `profeta run` with no scenario and only prints (`tests/tests/jason_dsl.rs`
//! checks the output): rules with recursion, `.findall`, `for`, `while`, `if`/`elif`/`else`,
//! recursion on a list's tail, `div` and `**`, strong negation, `not (..)` and `|`, an
//! atomic plan, `!!`, `.wait` on an event, and a trigger's annotations.

use profeta_sdk::prelude::*;

profeta_sdk::declare! {
    belief parent(a, b);
    belief ancestor(a, b);
    belief count(n);
    belief done(n);
    belief raining;
    goal start;
    goal total(items, sum);
    goal notify;
}

/// The whole strategy: the macro's clauses, then the builder's.
pub fn strategy() -> Strategy {
    family_and_loops().rule(ancestor(var("X"), var("Y")), parent(var("X"), var("Y"))).plans([
        // `+!total([], Acc)` and `+!total([H|T], Acc)`: the sum of a list, by its tail.
        !total(list(Vec::<profeta_sdk::Expr>::new()), var("Acc"))
            >> (ia::print(("total ", var("Acc"))),),
        !total(cons(var("H"), var("T")), var("Acc")) >> (!total(var("T"), var("Acc") + var("H")),),
        // Annotations in a trigger bind where the belief came from.
        done(var("N")).annotated(source(var("S")))
            >> (ia::print(("done ", var("N"), " from ", var("S"))),),
    ])
}

/// The family, the counters and the main plan, in AgentSpeak.
fn family_and_loops() -> Strategy {
    profeta_sdk::agentspeak! {
        parent(ann, bob). parent(bob, cy). parent(cy, dee).
        ancestor(X, Y) :- parent(X, Z) & ancestor(Z, Y).
        count(0).
        ~raining.
        !start.

        +!start <-
            .findall(Y, ancestor(ann, Y), L);
            .length(L, N);
            .print("ann has ", N, " descendants: ", L);
            for (.member(D, L)) { .print("- ", D) };
            !total([3, 4, 5], 0);
            while (count(C) & C < 3) { -+count(C + 1) };
            ?count(Count);
            if (Count > 5) { .print("big") } elif (Count > 2) { .print("medium") } else { .print("small") };
            Half = 7 div 2; Cube = 2 ** 3;
            .print(Half, " ", Cube);
            if (~raining | not (count(3) & parent(ann, cy))) { .print("dry, or the facts disagree") };
            !!notify;
            .wait({+done(_)});
            .print("notified").

        @n[atomic] +!notify <- +done(1).
    }
}

profeta_sdk::export_strategy!(strategy);

#[cfg(test)]
mod tests {
    #[test]
    fn the_rules_and_plans_are_in_source_order() {
        let compiled = super::strategy().compile();
        let rules: Vec<String> =
            compiled.program.rules.iter().map(|r| r.to_source(&compiled.program)).collect();
        assert_eq!(
            rules,
            ["ancestor(X,Y) :- parent(X,Z) & ancestor(Z,Y).", "ancestor(X,Y) :- parent(X,Y)."]
        );
        let triggers: Vec<String> =
            compiled.program.plans.iter().map(|p| p.trigger.atom.to_string()).collect();
        assert_eq!(triggers.len(), 5, "{triggers:?}");
        assert_eq!(
            compiled.program.plans[1].annots,
            [profeta_sdk::syntax::Term::Atom("atomic".into())]
        );
    }
}
