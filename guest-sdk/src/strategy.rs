//! A whole strategy: initial beliefs and goals plus the plan library, and its compiled form.

use profeta_syntax as syntax;
use syntax::{ActionDecl, GuardDecl, Term};

use crate::compile;
use crate::context::{Context, IntoContext};
use crate::plan::{ActionFn, Atom, GuardFn, Plan, ground, kind};
use crate::term::Expr;

/// An agent under construction. The operator builder, `agentspeak!` and `include_asl!` all
/// produce one.
#[derive(Default)]
pub struct Strategy {
    /// A program given whole (`include_asl!`); the builder's clauses come after it.
    base: syntax::Agent,
    /// Rust code for actions the program calls, by name and arity.
    rust_actions: Vec<(String, u32, ActionFn)>,
    beliefs: Vec<Term>,
    rules: Vec<(Expr, Context)>,
    goals: Vec<Term>,
    plans: Vec<Plan>,
}

impl Strategy {
    /// An empty strategy.
    pub fn new() -> Strategy {
        Strategy::default()
    }

    /// A strategy starting from a whole program, such as one parsed by `include_asl!`: its
    /// beliefs, rules, goals, plans and actions are kept as they are, and whatever the builder
    /// adds comes after them.
    ///
    /// # Panics
    ///
    /// If the agent declares guards: their Rust code cannot come with plain data.
    pub fn from_agent(agent: syntax::Agent) -> Strategy {
        assert!(
            agent.guards.is_empty(),
            "Strategy::from_agent: an agent given as data has no guard code"
        );
        Strategy { base: agent, ..Strategy::default() }
    }

    /// Implements action `name/arity` in Rust: the program's steps calling it run `code` in
    /// the strategy instead of asking the environment. `code` gets the evaluated arguments and
    /// fails the action with `Err(reason)`.
    ///
    /// [`Strategy::compile`] panics if no plan calls `name` with `arity` arguments, so a
    /// misspelt name is caught at load (and by a native test calling `compile`).
    pub fn rust_action(
        mut self,
        name: &str,
        arity: u32,
        code: impl Fn(&[Term]) -> Result<(), String> + 'static,
    ) -> Strategy {
        self.rust_actions.push((name.to_string(), arity, std::rc::Rc::new(code)));
        self
    }

    /// Adds an initial belief (ground: no variables).
    pub fn belief<K: kind::IsBelief>(mut self, belief: Atom<K>) -> Strategy {
        self.beliefs.push(ground(belief));
        self
    }

    /// Adds a rule, `head :- body.`: `head` holds for every solution of `body` (a context,
    /// `()` for `true`). Rules are tried after the beliefs of the same functor, in the order
    /// they are added, wherever a belief is looked up (contexts, conditions, test goals).
    pub fn rule<K: kind::IsBelief>(mut self, head: Atom<K>, body: impl IntoContext) -> Strategy {
        self.rules.push((head.expr(), body.into_context()));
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
    ///
    /// # Panics
    ///
    /// If a [`Strategy::rust_action`] names an action no plan calls.
    pub fn compile(self) -> Compiled {
        let mut program = self.base;
        let mut tables = Tables::with_actions(std::mem::take(&mut program.actions));
        let rules = self.rules.into_iter();
        program.rules.extend(rules.map(|(head, body)| compile::rule(head, body, &mut tables)));
        program.plans.extend(self.plans.into_iter().map(|p| compile::plan(p, &mut tables)));
        for (name, arity, code) in self.rust_actions {
            if !tables.implement(&name, arity, code) {
                panic!("rust_action: no plan calls the action `{name}` with {arity} argument(s)");
            }
        }
        program.beliefs.extend(self.beliefs);
        program.goals.extend(self.goals);
        program.actions = tables.actions;
        program.guards = tables.guards;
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

    /// The program in AgentSpeak syntax, one clause per line (for docs, tests and logs).
    pub fn to_source(&self) -> String {
        self.program.to_source()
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
    /// Tables starting with the environment actions of a program given whole.
    fn with_actions(actions: Vec<ActionDecl>) -> Tables {
        let action_code = actions.iter().map(|_| None).collect();
        Tables { actions, action_code, ..Tables::default() }
    }

    /// Gives action `name/arity` Rust code; false if the program has no such action.
    fn implement(&mut self, name: &str, arity: u32, code: ActionFn) -> bool {
        let same = |a: &ActionDecl| a.name == name && a.arity == arity;
        let Some(i) = self.actions.iter().position(same) else { return false };
        self.actions[i].rust = true;
        self.action_code[i] = Some(code);
        true
    }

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
