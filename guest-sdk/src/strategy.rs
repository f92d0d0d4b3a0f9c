//! A whole strategy: initial beliefs and goals plus the plan library, and its compiled form.

use profeta_syntax as syntax;
use syntax::{ActionDecl, GuardDecl, Term};

use crate::plan::{ActionFn, Atom, GuardFn, Plan, ground, kind};

/// An agent under construction. Both the operator builder and `agentspeak!` produce one.
#[derive(Default)]
pub struct Strategy {
    beliefs: Vec<Term>,
    goals: Vec<Term>,
    plans: Vec<Plan>,
}

impl Strategy {
    /// An empty strategy.
    pub fn new() -> Strategy {
        Strategy::default()
    }

    /// Adds an initial belief (ground: no variables).
    pub fn belief<K: kind::IsBelief>(mut self, belief: Atom<K>) -> Strategy {
        self.beliefs.push(ground(belief));
        self
    }

    /// Adds an initial achievement goal, posted when the agent starts (`!go.` in Jason).
    pub fn goal<K: kind::IsGoal>(mut self, goal: Atom<K>) -> Strategy {
        self.goals.push(ground(goal));
        self
    }

    /// Appends a plan; plans are tried in the order they are added.
    pub fn plan(mut self, plan: Plan) -> Strategy {
        self.plans.push(plan);
        self
    }

    /// Appends several plans, in order.
    pub fn plans(mut self, plans: impl IntoIterator<Item = Plan>) -> Strategy {
        self.plans.extend(plans);
        self
    }

    /// Numbers everything: the program as data, and the code its guards and actions run.
    pub fn compile(self) -> Compiled {
        let mut tables = Tables::default();
        let plans = self.plans.into_iter().map(|p| p.compile(&mut tables)).collect();
        let program = syntax::Agent {
            beliefs: self.beliefs,
            rules: Vec::new(),
            goals: self.goals,
            plans,
            actions: tables.actions,
            guards: tables.guards,
        };
        Compiled { program, guards: tables.guard_code, actions: tables.action_code }
    }
}

/// A compiled strategy: the program the host runs, and the Rust code it calls back.
pub struct Compiled {
    /// The agent as plain data (what crosses to the host once, at load).
    pub program: syntax::Agent,
    guards: Vec<GuardFn>,
    actions: Vec<Option<ActionFn>>,
}

impl Compiled {
    /// Runs guard `id` on `args`; false for an unknown id.
    pub fn guard(&self, id: u32, args: &[Term]) -> bool {
        self.guards.get(id as usize).is_some_and(|g| g(args))
    }

    /// Runs Rust action `id` on `args`.
    pub fn act(&self, id: u32, args: &[Term]) -> Result<(), String> {
        match self.actions.get(id as usize) {
            Some(Some(code)) => code(args),
            Some(None) => Err(format!("action #{id} is not implemented in Rust")),
            None => Err(format!("no action #{id}")),
        }
    }

    /// The program in AgentSpeak syntax, one plan per line (for docs, tests and logs).
    pub fn to_source(&self) -> String {
        let p = &self.program;
        let mut out = String::new();
        for b in &p.beliefs {
            out.push_str(&format!("{b}.\n"));
        }
        for g in &p.goals {
            out.push_str(&format!("!{g}.\n"));
        }
        for plan in &p.plans {
            out.push_str(&plan.to_source(p));
            out.push('\n');
        }
        out
    }
}

/// The action and guard tables being filled while plans compile.
#[derive(Default)]
pub(crate) struct Tables {
    actions: Vec<ActionDecl>,
    action_code: Vec<Option<ActionFn>>,
    guards: Vec<GuardDecl>,
    guard_code: Vec<GuardFn>,
}

impl Tables {
    /// The id of action `name/arity`, registering it on first use.
    pub(crate) fn action(&mut self, name: &str, arity: u32, code: Option<ActionFn>) -> u32 {
        let same = |a: &ActionDecl| a.name == name && a.arity == arity;
        if let Some(i) = self.actions.iter().position(same) {
            return i as u32;
        }
        let rust = code.is_some();
        self.actions.push(ActionDecl { name: name.to_string(), arity, rust });
        self.action_code.push(code);
        (self.actions.len() - 1) as u32
    }

    /// The id of a guard; closures are never merged, named guards are by name.
    pub(crate) fn guard(&mut self, name: String, arity: u32, code: GuardFn) -> u32 {
        let closure = name == crate::plan::CLOSURE_GUARD;
        if !closure && let Some(i) = self.guards.iter().position(|g| g.name == name) {
            return i as u32;
        }
        let id = self.guards.len() as u32;
        let name = if closure { format!("guard#{id}") } else { name };
        self.guards.push(GuardDecl { name, arity });
        self.guard_code.push(code);
        id
    }
}
