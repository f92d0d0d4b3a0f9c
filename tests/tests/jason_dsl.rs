//! A strategy written in Rust with Jason's language beyond AgentSpeak(L) (`strategies/jason-dsl`,
//! half `agentspeak!`, half builder) runs end to end through `profeta run` with no scenario.

use profeta_tests::{component, profeta};

#[test]
fn the_rust_strategy_prints_what_jason_semantics_say() {
    let wasm = component("jason-dsl");
    let out = profeta(&["run", wasm.to_str().unwrap()]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert_eq!(
        out.stdout,
        "\
ann has 3 descendants: [dee,cy,bob]
- dee
- cy
- bob
total 12
medium
3 8
dry, or the facts disagree
done 1 from self
notified
"
    );
    assert_eq!(out.stderr, "");
}
