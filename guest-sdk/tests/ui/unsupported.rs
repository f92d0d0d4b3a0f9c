profeta_sdk::declare! {
    belief at(place);
    goal go;
    action wait;
}

fn main() {
    let _ = profeta_sdk::agentspeak! {
        near(X) :- at(X).
        +!go <- .print("going"); !!go; if (at(home)) { wait }.
        +!go : at(home) | at(work) <- -+at(home).
    };
}
