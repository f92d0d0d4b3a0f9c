profeta_sdk::declare! {
    belief at(place);
    goal go;
    action wait;
}

// What `agentspeak!` refuses now that it expands the whole language: internal actions outside
// the engine's library, a wrong number of arguments to one, and an action as a condition.
fn main() {
    let _ = profeta_sdk::agentspeak! {
        +!go <- .send(bob, tell, at(home)); !!go.
        +!go : .member(X) <- wait.
        +!go : at(X) & .print(X) <- -+at(home).
    };
}
