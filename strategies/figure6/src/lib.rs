//! The Eurobot 2010 strategy of the PROFETA paper (its Figure 6), written with the operator
//! builder, the paper's own method, for scripted scenarios (`profeta run --scenario`): its
//! actions (`detect_configuration`, `reach_corn(C)`, `open_tank`, ..) are the paper's, and a
//! scenario file says what each one does to the beliefs. `strategies/corn2010` is the same
//! strategy ported to the simulated table's robot vocabulary (`docs/robot.md`).
//!
//! Ears c0, c3 and c6 lie near the start area and at least two of them are black in every
//! field configuration, so after trying them the robot deposits only if it holds more than one
//! ear; otherwise it fetches c11, c12 and c13 first. The second part of the game, which the
//! paper leaves out, sweeps the remaining white ears on our half of the table (positions from
//! [`EARS`]) and unloads once more.

use profeta_sdk::prelude::*;

/// Ear codes and positions in millimetres, in the scripted scenarios' own numbering (x along
/// the 3 m side); only x matters here, to tell our half of the table. The simulated table's
/// grid differs: see `corn2010`.
pub const EARS: [(&str, i32, i32); 18] = [
    ("c0", 150, 128),
    ("c1", 150, 378),
    ("c2", 150, 628),
    ("c3", 600, 128),
    ("c4", 600, 378),
    ("c5", 600, 628),
    ("c6", 1050, 128),
    ("c7", 1050, 378),
    ("c8", 1050, 628),
    ("c9", 1500, 128),
    ("c10", 1500, 378),
    ("c11", 1500, 628),
    ("c12", 1950, 128),
    ("c13", 1950, 378),
    ("c14", 1950, 628),
    ("c15", 2400, 128),
    ("c16", 2400, 378),
    ("c17", 2400, 628),
];

/// Our half of the table: x below the centre line.
pub fn on_our_half(ear: String) -> bool {
    EARS.iter().any(|(code, x, _)| *code == ear && *x < 1500)
}

profeta_sdk::declare! {
    belief white_corn(c);
    belief black_corn(c);
    belief corns_in_robot(n);
    belief no_more_corns;
    belief picked(c);
    goal go;
    goal grab_corn(c);
    goal deposit_corns;
    goal sweep;
    action detect_configuration;
    action reach_corn(c);
    action pick_corn;
    action reach_deposit_zone;
    action open_tank;
    guard ours(c: String) => on_our_half;
}

/// The strategy: Figure 6, plus the second part of the game.
pub fn strategy() -> Strategy {
    let (x, c) = (var("X"), var("C"));
    Strategy::new().belief(corns_in_robot(0)).goal(go()).plans([
        !go()
            >> (
                detect_configuration(),
                !grab_corn("c0"),
                !grab_corn("c3"),
                !grab_corn("c6"),
                !deposit_corns(),
            ),
        (!grab_corn(x) | white_corn(x) & not(picked(x))) >> (reach_corn(x), pick_corn(), picked(x)),
        (!grab_corn(x) | white_corn(x)) >> (),
        (!grab_corn(x) | black_corn(x)) >> (),
        (!deposit_corns() | corns_in_robot(x) & x.gt(1))
            >> (reach_deposit_zone(), open_tank(), !deposit_corns()),
        (!deposit_corns() | corns_in_robot(x) & x.le(1) & no_more_corns()) >> (!sweep(),),
        (!deposit_corns() | corns_in_robot(x) & x.le(1))
            >> (
                !grab_corn("c11"),
                !grab_corn("c12"),
                !grab_corn("c13"),
                no_more_corns(),
                !deposit_corns(),
            ),
        // The second part: every white ear left on our half, then unload what we hold.
        (!sweep() | white_corn(c) & not(picked(c)) & ours(c)) >> (!grab_corn(c), !sweep()),
        (!sweep() | corns_in_robot(x) & x.gt(0)) >> (reach_deposit_zone(), open_tank()),
        !sweep() >> (),
    ])
}

profeta_sdk::export_strategy!(strategy);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_program_reads_as_figure_6() {
        let source = strategy().compile().to_source();
        let first = "+!go <- detect_configuration; !grab_corn(\"c0\"); !grab_corn(\"c3\"); \
                     !grab_corn(\"c6\"); !deposit_corns.";
        assert!(source.contains(first), "{source}");
        assert!(source.contains("+!deposit_corns : corns_in_robot(X) & X > 1 <- reach_deposit_zone; open_tank; !deposit_corns."));
        assert_eq!(source.lines().count(), 12); // one belief, one goal, ten plans
    }

    #[test]
    fn the_macro_form_is_the_same_program() {
        let written = profeta_sdk::agentspeak! {
            corns_in_robot(0).
            !go.
            +!go <- detect_configuration; !grab_corn("c0"); !grab_corn("c3"); !grab_corn("c6"); !deposit_corns.
            +!grab_corn(X) : white_corn(X) & not picked(X) <- reach_corn(X); pick_corn; +picked(X).
            +!grab_corn(X) : white_corn(X) <- true.
            +!grab_corn(X) : black_corn(X) <- true.
            +!deposit_corns : corns_in_robot(X) & X > 1 <- reach_deposit_zone; open_tank; !deposit_corns.
            +!deposit_corns : corns_in_robot(X) & X <= 1 & no_more_corns <- !sweep.
            +!deposit_corns : corns_in_robot(X) & X <= 1
                <- !grab_corn("c11"); !grab_corn("c12"); !grab_corn("c13"); +no_more_corns; !deposit_corns.
            +!sweep : white_corn(C) & not picked(C) & ours(C) <- !grab_corn(C); !sweep.
            +!sweep : corns_in_robot(X) & X > 0 <- reach_deposit_zone; open_tank.
            +!sweep <- true.
        };
        let (written, built) = (written.compile(), strategy().compile());
        assert_eq!(written.program, built.program);
        // The guard tables match too, so the same id runs the same code.
        assert!(written.guard(0, &[profeta_sdk::syntax::Term::Str("c4".into())]));
        assert!(!built.guard(0, &[profeta_sdk::syntax::Term::Str("c9".into())]));
    }

    #[test]
    fn only_ears_left_of_the_centre_line_are_ours() {
        assert!(on_our_half("c8".into()));
        assert!(!on_our_half("c9".into()));
        assert!(!on_our_half("c99".into()));
    }
}
