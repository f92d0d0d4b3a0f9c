//! Helpers for hostile components that hand the host plan data the SDK would never produce:
//! they build WIT records directly, and [`raw_strategy!`] exports them with a hand-written
//! `Guest` whose guards are false and whose actions succeed unless told otherwise.

pub use profeta_sdk::bindings::profeta::strategy::types::{
    ActionCall, ActionDecl, Functor, Node, Plan, Program, Step, Term, Trigger, TriggerKind,
    TriggerOp, Value,
};

/// The atom `name` as a flat term.
pub fn atom(name: &str) -> Term {
    vec![Node::Atom(name.into())]
}

/// `+!trigger <- body.` with the given variable names.
pub fn achieve(trigger: Term, body: Vec<Step>, var_names: &[&str]) -> Plan {
    Plan {
        label: None,
        annots: Vec::new(),
        trigger: Trigger { op: TriggerOp::Add, kind: TriggerKind::Achieve, atom: trigger },
        context: Vec::new(),
        body,
        var_names: var_names.iter().map(|n| n.to_string()).collect(),
    }
}

/// A call of action `action` with `args`.
pub fn act(action: u32, args: Vec<Term>) -> Step {
    Step::Act(ActionCall { action, args })
}

/// An action the environment performs (`rust: false`).
pub fn environment_action(name: &str, arity: u32) -> ActionDecl {
    ActionDecl { name: name.into(), arity, rust: false }
}

/// A program with no initial beliefs and no guards.
pub fn program(goals: Vec<Term>, plans: Vec<Plan>, actions: Vec<ActionDecl>) -> Program {
    Program { beliefs: Vec::new(), rules: Vec::new(), goals, plans, actions, guards: Vec::new() }
}

/// Exports `$load: fn() -> Program` as a strategy component, with actions that succeed (or
/// `$act: fn(u32, Vec<Value>) -> Result<(), String>`) and guards that are false.
#[macro_export]
macro_rules! raw_strategy {
    ($load:path) => {
        $crate::raw_strategy!($load, |_id: u32, _args: ::std::vec::Vec<$crate::Value>| Ok(()));
    };
    ($load:path, $act:expr) => {
        struct RawStrategy;

        impl ::profeta_sdk::bindings::exports::profeta::strategy::agent::Guest for RawStrategy {
            fn load() -> $crate::Program {
                $load()
            }

            fn guard(_id: u32, _args: ::std::vec::Vec<$crate::Value>) -> bool {
                false
            }

            fn act(id: u32, args: ::std::vec::Vec<$crate::Value>) -> Result<(), String> {
                let act: fn(u32, ::std::vec::Vec<$crate::Value>) -> Result<(), String> = $act;
                act(id, args)
            }
        }

        ::profeta_sdk::bindings::export_world!(RawStrategy with_types_in ::profeta_sdk::bindings);
    };
}
