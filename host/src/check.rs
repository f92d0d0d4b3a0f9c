//! `profeta check`: what can be said about a strategy without running it.
//!
//! Goals, beliefs and test goals are matched by functor and arity ([`Term::signature`]); terms
//! without one (a variable goal `!G`) are skipped. The program data cannot tell what Rust
//! actions and guards do with `host::add_belief` / `host::remove_belief`, so findings about
//! beliefs say so when the strategy has any Rust code.

use std::collections::BTreeSet;

use profeta_syntax::{Agent, Literal, Plan, Step, Term, TriggerKind, TriggerOp};

/// One finding about a program.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// A short stable name for the kind of finding, e.g. `goal-without-plan`.
    pub kind: &'static str,
    /// The finding, in one line.
    pub message: String,
}

/// An achievement goal is posted (initial goal or `!g` step) but no `+!g` plan handles it.
pub const GOAL_WITHOUT_PLAN: &str = "goal-without-plan";
/// A test goal `?b` on a belief never initial nor added, with no `+?b` plan.
pub const TEST_NEVER_SATISFIED: &str = "test-never-satisfied";
/// A belief used in a context or test goal that is never initial nor added by a plan.
pub const BELIEF_NEVER_ADDED: &str = "belief-never-added";
/// A plan whose triggering event nothing in the program produces.
pub const TRIGGER_NEVER_PRODUCED: &str = "trigger-never-produced";
/// An action declared in the table but performed by no plan.
pub const UNUSED_ACTION: &str = "unused-action";
/// A guard declared in the table but used by no plan.
pub const UNUSED_GUARD: &str = "unused-guard";
/// An action the host's environment performs (information, not a mistake).
pub const ENVIRONMENT_ACTION: &str = "environment-action";

/// Every kind, in the order [`check`] reports them (likely mistakes first, information last).
pub const KINDS: [&str; 7] = [
    GOAL_WITHOUT_PLAN,
    TEST_NEVER_SATISFIED,
    BELIEF_NEVER_ADDED,
    TRIGGER_NEVER_PRODUCED,
    UNUSED_ACTION,
    UNUSED_GUARD,
    ENVIRONMENT_ACTION,
];

/// Looks for likely mistakes in a program.
///
/// Warnings come grouped by kind in the order of [`KINDS`], each group in source order
/// (initial goals, then plans, then the action and guard tables); a finding repeated at the
/// same place is reported once.
pub fn check(program: &Agent) -> Vec<Warning> {
    let facts = Facts::of(program);
    let mut out: Vec<Warning> =
        uses(program).into_iter().filter_map(|(site, used)| facts.on_use(site, used)).collect();
    out.extend(program.plans.iter().enumerate().filter_map(|(i, p)| facts.on_trigger(i, p)));
    out.extend(facts.on_tables());
    out.sort_by_key(|w| KINDS.iter().position(|k| *k == w.kind));
    let mut seen = BTreeSet::new();
    out.retain(|w| seen.insert((w.kind, w.message.clone())));
    out
}

/// A functor and arity.
type Sig<'a> = (&'a str, usize);

/// `name/arity`.
/// Whether the host keeps beliefs `sig` up to date from the robot's sensors in a match.
fn perceived(sig: Sig) -> bool {
    crate::arena::perception::PERCEPTS.contains(&sig)
}

fn show((name, arity): Sig) -> String {
    format!("{name}/{arity}")
}

/// ` (NOTE `name/n`, ...)` for the other arities of `sig`'s name in `among`, or nothing.
fn near<'s>(among: impl Iterator<Item = Sig<'s>>, sig: Sig, note: &str) -> String {
    let others: Vec<String> =
        among.filter(|s| s.0 == sig.0 && s.1 != sig.1).map(|s| format!("`{}`", show(s))).collect();
    if others.is_empty() { String::new() } else { format!(" ({note} {})", others.join(", ")) }
}

/// A finding, ready to `extend` or return.
fn warning(kind: &'static str, message: String) -> Option<Warning> {
    Some(Warning { kind, message })
}

/// Where a goal or belief is used.
#[derive(Clone, Copy)]
enum Site<'a> {
    /// An initial goal.
    Initial(&'a Term),
    /// A plan, by index in source order.
    Plan(usize),
}

impl Site<'_> {
    fn describe(self, program: &Agent) -> String {
        match self {
            Site::Initial(goal) => format!("the initial goal `!{goal}`"),
            Site::Plan(i) => format!("plan {i}: `{}`", program.plans[i].to_source(program)),
        }
    }
}

/// What a site does with a signature.
#[derive(Clone, Copy)]
enum Use<'a> {
    /// Posts an achievement goal.
    Goal(Sig<'a>),
    /// Asks a test goal.
    Test(Sig<'a>),
    /// Reads a belief in a context (`b` or `not b`).
    Belief(Sig<'a>),
}

/// Every step of `plan`'s body, those in its blocks included, in pre-order.
fn steps_of(plan: &Plan) -> Vec<&Step> {
    let mut steps = Vec::new();
    plan.body.iter().for_each(|s| s.visit(&mut |s| steps.push(s)));
    steps
}

/// Every literal of `plan`'s context and of its blocks' conditions, nested ones included.
fn literals_of(plan: &Plan) -> Vec<&Literal> {
    let conditions = steps_of(plan).into_iter().flat_map(|s| s.conditions());
    let mut literals = Vec::new();
    for literal in [plan.context.as_slice()].into_iter().chain(conditions).flatten() {
        literal.visit(&mut |l| literals.push(l));
    }
    literals
}

/// Every use of a goal or belief, in source order: initial goals, then each plan's context
/// and body.
fn uses(program: &Agent) -> Vec<(Site<'_>, Use<'_>)> {
    let initial =
        program.goals.iter().filter_map(|g| Some((Site::Initial(g), Use::Goal(g.signature()?))));
    let in_plans = program.plans.iter().enumerate().flat_map(|(i, plan)| {
        let context = literals_of(plan).into_iter().filter_map(|l| match l {
            Literal::Belief(t) | Literal::NotBelief(t) => Some(Use::Belief(t.signature()?)),
            _ => None,
        });
        let body = steps_of(plan).into_iter().filter_map(|s| match s {
            Step::Achieve(t) | Step::AchieveNew(t) => Some(Use::Goal(t.signature()?)),
            Step::Test(t) => Some(Use::Test(t.signature()?)),
            _ => None,
        });
        context.chain(body).map(move |used| (Site::Plan(i), used))
    });
    initial.chain(in_plans).collect()
}

/// What the program produces and handles, by signature.
struct Facts<'a> {
    program: &'a Agent,
    /// Achievement goals posted: initial goals and `!g` steps.
    posted: BTreeSet<Sig<'a>>,
    /// Test goals asked by `?b` steps.
    asked: BTreeSet<Sig<'a>>,
    /// Initial beliefs.
    initial: BTreeSet<Sig<'a>>,
    /// Beliefs added by `+b` steps.
    added: BTreeSet<Sig<'a>>,
    /// Beliefs removed by `-b` steps.
    removed: BTreeSet<Sig<'a>>,
    /// Plan triggers, as (prefix such as `+!`, signature).
    handled: BTreeSet<(&'static str, Sig<'a>)>,
    /// Action ids performed by some plan.
    actions: BTreeSet<u32>,
    /// Guard ids used by some plan.
    guards: BTreeSet<u32>,
}

impl<'a> Facts<'a> {
    fn of(program: &'a Agent) -> Facts<'a> {
        let mut facts = Facts {
            program,
            posted: program.goals.iter().filter_map(Term::signature).collect(),
            asked: BTreeSet::new(),
            // A rule's head is as good as a belief.
            initial: (program.beliefs.iter().chain(program.rules.iter().map(|r| &r.head)))
                .filter_map(Term::signature)
                .collect(),
            added: BTreeSet::new(),
            removed: BTreeSet::new(),
            handled: BTreeSet::new(),
            actions: BTreeSet::new(),
            guards: BTreeSet::new(),
        };
        for plan in &program.plans {
            let trigger = &plan.trigger;
            facts.handled.extend(trigger.atom.signature().map(|s| (trigger.prefix(), s)));
            for literal in literals_of(plan) {
                if let Literal::Guard { guard, .. } = literal {
                    facts.guards.insert(*guard);
                }
            }
            steps_of(plan).into_iter().for_each(|step| facts.record(step));
        }
        facts
    }

    fn record(&mut self, step: &'a Step) {
        let (set, term) = match step {
            Step::Act { action, .. } => {
                self.actions.insert(*action);
                return;
            }
            Step::Achieve(t) | Step::AchieveNew(t) => (&mut self.posted, t),
            Step::Test(t) => (&mut self.asked, t),
            Step::AddBelief(t) | Step::AddBeliefLast(t) => (&mut self.added, t),
            Step::ReplaceBelief(t) => {
                self.removed.extend(t.signature());
                (&mut self.added, t)
            }
            Step::DelBelief(t) => (&mut self.removed, t),
            Step::Check(_) | Step::Internal(_) => return,
            Step::If { .. } | Step::While(_) | Step::For(_) => return,
        };
        set.extend(term.signature());
    }

    /// Whether the program itself can make `sig` a belief.
    fn believed(&self, sig: Sig) -> bool {
        self.initial.contains(&sig) || self.added.contains(&sig) || perceived(sig)
    }

    /// Who besides the program's plans can change beliefs; `call` is the host function.
    fn outsiders(&self, call: &str) -> String {
        let rust = self.program.actions.iter().any(|a| a.rust) || !self.program.guards.is_empty();
        if rust {
            format!("perception or the strategy's Rust code (`host::{call}`)")
        } else {
            "perception".to_string()
        }
    }

    fn on_use(&self, site: Site, used: Use) -> Option<Warning> {
        let at = || site.describe(self.program);
        match used {
            Use::Goal(sig) if !self.handled.contains(&("+!", sig)) => {
                let plans = self.handled.iter().filter(|(p, _)| *p == "+!").map(|(_, s)| *s);
                let near = near(plans, sig, "there are `+!` plans for");
                let what =
                    format!("goal `{}` has no `+!` plan{near}, so posting it fails", show(sig));
                warning(GOAL_WITHOUT_PLAN, format!("{what}; posted by {}", at()))
            }
            Use::Test(sig) if !self.believed(sig) && !self.handled.contains(&("+?", sig)) => {
                let what = format!(
                    "test goal `{0}` has no `+?` plan and `{0}` is neither an initial belief nor \
                     added by a plan, so only {1} can satisfy it",
                    show(sig),
                    self.outsiders("add_belief")
                );
                warning(TEST_NEVER_SATISFIED, format!("{what}; asked by {}", at()))
            }
            Use::Test(sig) | Use::Belief(sig) if !self.believed(sig) => {
                let near = near(self.initial.iter().chain(&self.added).copied(), sig, "but");
                let what = format!(
                    "belief `{}` is neither an initial belief nor added by a plan{near}, so only \
                     {} can provide it",
                    show(sig),
                    self.outsiders("add_belief")
                );
                warning(BELIEF_NEVER_ADDED, format!("{what}; used by {}", at()))
            }
            _ => None,
        }
    }

    fn on_trigger(&self, i: usize, plan: &Plan) -> Option<Warning> {
        let sig = plan.trigger.atom.signature()?;
        let at = Site::Plan(i).describe(self.program);
        let (name, initial) = (show(sig), self.initial.contains(&sig));
        let message = match (plan.trigger.kind, plan.trigger.op) {
            (TriggerKind::Achieve, _) if !self.posted.contains(&sig) => format!(
                "goal `{name}` is never posted by the program, so unless it is posted from outside \
                 (e.g. by a scenario) nothing triggers {at}"
            ),
            (TriggerKind::Belief, _) if perceived(sig) => return None,
            (TriggerKind::Belief, TriggerOp::Add) if !self.added.contains(&sig) => {
                let note = if initial { " (an initial belief raises no `+` event)" } else { "" };
                let who = self.outsiders("add_belief");
                format!(
                    "belief `{name}` is never added by a plan{note}, so only {who} can trigger {at}"
                )
            }
            (TriggerKind::Belief, TriggerOp::Del) if !self.removed.contains(&sig) => {
                let who = self.outsiders("remove_belief");
                format!(
                    "belief `{name}` is never removed by a plan, so only {who} can trigger {at}"
                )
            }
            (TriggerKind::Test, _) if !self.asked.contains(&sig) => {
                format!("test goal `{name}` is never asked by a plan, so nothing triggers {at}")
            }
            _ => return None,
        };
        warning(TRIGGER_NEVER_PRODUCED, message)
    }

    /// Unused actions and guards, and actions the environment performs, in table order.
    fn on_tables(&self) -> Vec<Warning> {
        let mut out = Vec::new();
        for (id, a) in (0..).zip(&self.program.actions) {
            let name = show((&a.name, a.arity as usize));
            if !self.actions.contains(&id) {
                let what = if a.rust { "Rust action" } else { "action" };
                out.extend(warning(
                    UNUSED_ACTION,
                    format!("{what} `{name}` is declared but no plan performs it"),
                ));
            }
            if !a.rust && !crate::arena::actuators::is_actuator(&a.name, a.arity) {
                let message = format!(
                    "`{name}` is neither a Rust action nor one of the robot's actuators \
                     (docs/robot.md), so `profeta match` refuses the strategy; in `profeta run` \
                     only the scenario's script provides it"
                );
                out.extend(warning(ENVIRONMENT_ACTION, message));
            }
        }
        for (id, g) in (0..).zip(&self.program.guards) {
            if !self.guards.contains(&id) {
                let name = show((&g.name, g.arity as usize));
                out.extend(warning(
                    UNUSED_GUARD,
                    format!("guard `{name}` is declared but no plan's context uses it"),
                ));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use profeta_syntax::{ActionDecl, GuardDecl, Trigger};

    fn t(name: &str, args: Vec<Term>) -> Term {
        Term::compound(name, args)
    }

    fn a(name: &str) -> Term {
        Term::Atom(name.into())
    }

    const X: Term = Term::Var(0);

    /// A plan with trigger `prefix atom` (prefix as AgentSpeak writes it: `+`, `-!`, `+?`...).
    fn plan(prefix: &str, atom: Term, context: Vec<Literal>, body: Vec<Step>) -> Plan {
        let op = if prefix.starts_with('+') { TriggerOp::Add } else { TriggerOp::Del };
        let kind = match &prefix[1..] {
            "!" => TriggerKind::Achieve,
            "?" => TriggerKind::Test,
            _ => TriggerKind::Belief,
        };
        let trigger = Trigger { op, kind, atom };
        Plan {
            label: None,
            annots: Vec::new(),
            trigger,
            context,
            body,
            var_names: vec!["X".into()],
        }
    }

    fn action(name: &str, arity: u32, rust: bool) -> ActionDecl {
        ActionDecl { name: name.into(), arity, rust }
    }

    fn act(action: u32, args: Vec<Term>) -> Step {
        Step::Act { action, args }
    }

    fn agent(beliefs: Vec<Term>, goals: Vec<Term>, plans: Vec<Plan>) -> Agent {
        Agent { beliefs, goals, plans, ..Agent::default() }
    }

    fn kinds(warnings: &[Warning]) -> Vec<&str> {
        warnings.iter().map(|w| w.kind).collect()
    }

    fn messages(program: &Agent, kind: &str) -> Vec<String> {
        check(program).into_iter().filter(|w| w.kind == kind).map(|w| w.message).collect()
    }

    /// Every event is produced, every goal handled, every belief provided, every entry used.
    fn clean() -> Agent {
        let body = vec![
            act(0, vec![X]),
            act(1, vec![]),
            Step::AddBelief(a("done")),
            Step::Test(a("done")),
            Step::DelBelief(t("count", vec![X])),
            Step::Achieve(a("finish")),
            Step::Achieve(Term::Var(0)), // a variable goal has no signature: skipped
        ];
        let context = vec![
            Literal::Belief(t("count", vec![X])),
            Literal::NotBelief(a("done")),
            Literal::Relation(t(">", vec![X, Term::Int(0)])),
            Literal::Guard { guard: 0, args: vec![0] },
        ];
        Agent {
            actions: vec![action("move", 1, false), action("note", 0, true)],
            guards: vec![GuardDecl { name: "ok".into(), arity: 1 }],
            ..agent(
                vec![t("count", vec![Term::Int(0)])],
                vec![a("go")],
                vec![
                    plan("+!", a("go"), context, body),
                    plan("+!", a("finish"), vec![], vec![]),
                    plan("-!", a("go"), vec![], vec![]),
                    plan("+", a("done"), vec![], vec![]),
                    plan("-", t("count", vec![X]), vec![], vec![]),
                ],
            )
        }
    }

    #[test]
    fn robot_actuators_and_percepts_need_no_script() {
        let mut program = Agent {
            actions: vec![action("go_to", 2, false)],
            plans: vec![plan(
                "+",
                t("pose", vec![X, X, X]),
                vec![Literal::Belief(t("seen", vec![X, X, X, X]))],
                vec![act(0, vec![X, X])],
            )],
            ..Agent::default()
        };
        assert!(check(&program).is_empty(), "{:?}", check(&program));
        program.actions[0].name = "goto".into();
        assert_eq!(kinds(&check(&program)), [ENVIRONMENT_ACTION]);
    }

    #[test]
    fn a_clean_program_only_hears_about_environment_actions() {
        let warnings = check(&clean());
        let expected = "`move/1` is neither a Rust action nor one of the robot's actuators \
                        (docs/robot.md), so `profeta match` refuses the strategy; in `profeta \
                        run` only the scenario's script provides it";
        assert_eq!(warnings, vec![Warning { kind: ENVIRONMENT_ACTION, message: expected.into() }]);
        assert!(check(&Agent::default()).is_empty());
    }

    #[test]
    fn goals_posted_with_no_plan() {
        let program = agent(
            vec![],
            vec![a("start")],
            vec![
                plan("+!", t("h", vec![X, X]), vec![], vec![Step::Achieve(t("h", vec![X]))]),
                plan("-!", a("start"), vec![], vec![]), // a failure plan does not handle `+!`
            ],
        );
        assert_eq!(
            messages(&program, GOAL_WITHOUT_PLAN),
            [
                "goal `start/0` has no `+!` plan, so posting it fails; posted by the initial goal \
                 `!start`",
                "goal `h/1` has no `+!` plan (there are `+!` plans for `h/2`), so posting it \
                 fails; posted by plan 0: `+!h(X,X) <- !h(X).`",
            ]
        );
    }

    #[test]
    fn test_goals_never_satisfied() {
        let body = vec![Step::Test(t("b", vec![X])), Step::Test(a("c")), Step::Test(a("d"))];
        let program = agent(
            vec![a("d")],
            vec![a("go")],
            vec![plan("+!", a("go"), vec![], body), plan("+?", a("c"), vec![], vec![])],
        );
        let warnings = check(&program);
        assert_eq!(kinds(&warnings), [TEST_NEVER_SATISFIED, BELIEF_NEVER_ADDED]);
        assert_eq!(
            warnings[0].message,
            "test goal `b/1` has no `+?` plan and `b/1` is neither an initial belief nor added by \
             a plan, so only perception can satisfy it; asked by plan 0: `+!go <- ?b(X); ?c; ?d.`"
        );
        // `?c` is answered by its `+?c` plan, but no plan or initial belief provides `c`.
        assert!(warnings[1].message.starts_with("belief `c/0` is neither"), "{warnings:?}");
    }

    #[test]
    fn beliefs_read_but_never_added() {
        let context = vec![
            Literal::NotBelief(t("seen", vec![X])),
            Literal::Belief(t("seen", vec![X])), // the same finding at the same place: once
            Literal::Belief(t("at", vec![X])),
        ];
        let program = agent(
            vec![t("at", vec![Term::Int(1), Term::Int(2)])],
            vec![a("go")],
            vec![plan("+!", a("go"), context, vec![Step::AddBelief(a("seen"))])],
        );
        assert_eq!(
            messages(&program, BELIEF_NEVER_ADDED),
            [
                "belief `seen/1` is neither an initial belief nor added by a plan (but `seen/0`), \
                 so only perception can provide it; used by plan 0: `+!go : not seen(X) & \
                 seen(X) & at(X) <- +seen.`",
                "belief `at/1` is neither an initial belief nor added by a plan (but `at/2`), so \
                 only perception can provide it; used by plan 0: `+!go : not seen(X) & seen(X) & \
                 at(X) <- +seen.`",
            ]
        );
    }

    #[test]
    fn rust_code_may_provide_beliefs() {
        let program = Agent {
            actions: vec![action("note", 0, true)],
            ..agent(
                vec![],
                vec![a("go")],
                vec![
                    plan("+!", a("go"), vec![Literal::Belief(a("p"))], vec![act(0, vec![])]),
                    plan("-", a("p"), vec![], vec![]),
                ],
            )
        };
        let warnings = check(&program);
        assert_eq!(kinds(&warnings), [BELIEF_NEVER_ADDED, TRIGGER_NEVER_PRODUCED]);
        let provide = "only perception or the strategy's Rust code (`host::add_belief`) can \
                       provide it";
        assert!(warnings[0].message.contains(provide), "{}", warnings[0].message);
        let trigger = "only perception or the strategy's Rust code (`host::remove_belief`) can \
                       trigger plan 1: `-p <- true.`";
        assert!(warnings[1].message.contains(trigger), "{}", warnings[1].message);
    }

    #[test]
    fn triggers_nothing_produces() {
        let program = agent(
            vec![a("init")],
            vec![],
            vec![
                plan("+!", a("orphan"), vec![], vec![]),
                plan("-!", t("lost", vec![X]), vec![], vec![]),
                plan("+", t("seen", vec![X]), vec![], vec![]),
                plan("-", a("init"), vec![], vec![]),
                plan("+", a("init"), vec![], vec![]),
                plan("+?", a("where"), vec![], vec![]),
            ],
        );
        assert_eq!(
            messages(&program, TRIGGER_NEVER_PRODUCED),
            [
                "goal `orphan/0` is never posted by the program, so unless it is posted from \
                 outside (e.g. by a scenario) nothing triggers plan 0: `+!orphan <- true.`",
                "goal `lost/1` is never posted by the program, so unless it is posted from \
                 outside (e.g. by a scenario) nothing triggers plan 1: `-!lost(X) <- true.`",
                "belief `seen/1` is never added by a plan, so only perception can trigger plan 2: \
                 `+seen(X) <- true.`",
                "belief `init/0` is never removed by a plan, so only perception can trigger plan \
                 3: `-init <- true.`",
                "belief `init/0` is never added by a plan (an initial belief raises no `+` \
                 event), so only perception can trigger plan 4: `+init <- true.`",
                "test goal `where/0` is never asked by a plan, so nothing triggers plan 5: \
                 `+?where <- true.`",
            ]
        );
    }

    #[test]
    fn unused_table_entries() {
        let program = Agent {
            actions: vec![
                action("used", 0, true),
                action("idle", 2, true),
                action("far", 0, false),
            ],
            guards: vec![GuardDecl { name: "never".into(), arity: 1 }],
            ..agent(vec![], vec![a("go")], vec![plan("+!", a("go"), vec![], vec![act(0, vec![])])])
        };
        let warnings = check(&program);
        assert_eq!(
            kinds(&warnings),
            [UNUSED_ACTION, UNUSED_ACTION, UNUSED_GUARD, ENVIRONMENT_ACTION]
        );
        assert_eq!(warnings[0].message, "Rust action `idle/2` is declared but no plan performs it");
        assert_eq!(warnings[1].message, "action `far/0` is declared but no plan performs it");
        assert_eq!(
            warnings[2].message,
            "guard `never/1` is declared but no plan's context uses it"
        );
        assert!(warnings[3].message.starts_with("`far/0` is neither a Rust action nor"));
    }

    #[test]
    fn warnings_are_grouped_by_kind_in_source_order() {
        let program = Agent {
            actions: vec![action("goto", 2, false)],
            ..agent(
                vec![],
                vec![a("missing")],
                vec![
                    plan("+", a("seen"), vec![Literal::Belief(a("p"))], vec![]),
                    plan("+!", a("g"), vec![], vec![Step::Achieve(a("h")), Step::Achieve(a("h"))]),
                ],
            )
        };
        let warnings = check(&program);
        assert_eq!(
            kinds(&warnings),
            [
                GOAL_WITHOUT_PLAN,
                GOAL_WITHOUT_PLAN,
                BELIEF_NEVER_ADDED,
                TRIGGER_NEVER_PRODUCED,
                TRIGGER_NEVER_PRODUCED,
                UNUSED_ACTION,
                ENVIRONMENT_ACTION,
            ]
        );
        assert!(
            warnings[0].message.contains("`missing/0`") && warnings[1].message.contains("`h/0`")
        );
        assert!(warnings[3].message.contains("plan 0") && warnings[4].message.contains("plan 1"));
        assert_eq!(check(&program), warnings);
    }
}
