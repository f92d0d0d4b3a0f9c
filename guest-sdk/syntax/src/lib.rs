//! The abstract syntax of an AgentSpeak(L) agent, as data.
//!
//! This is the one vocabulary both sides of the wasm boundary agree on: the guest SDK builds an
//! [`Agent`] (from the operator builder or the `agentspeak!` macro), flattens it into the WIT
//! records, and the host rebuilds the same [`Agent`] and compiles it into its engine.
//!
//! Variables are numbered per plan (`Term::Var(i)` indexes [`Plan::var_names`]); actions and Rust
//! guards are numbered per agent (indexes into [`Agent::actions`] and [`Agent::guards`]).
//! [`Agent::validate`] checks every such index, so a host never trusts a guest's numbering.

#![forbid(unsafe_code)]

pub mod ast;
mod display;
mod flat;
mod flat_body;
pub mod lex;
mod lower;
mod parse;
pub mod parser;
mod validate;

pub use flat::{FlatError, Node, flatten, unflatten};
pub use flat_body::{
    LiteralNode, StepNode, flatten_body, flatten_conjunction, unflatten_body, unflatten_conjunction,
};

/// The prefix of a strongly negated functor: `~b(X)` is the compound `~b` with argument `X`,
/// so `b` and `~b` are different beliefs with different triggers (`+~b`), as in Jason.
pub const STRONG_NEGATION: char = '~';
pub use lower::var_names;
pub use parse::{ParseError, Parsed, Pos, parse_agent, parse_term};
pub use validate::{Place, ValidationError};

/// A logical term.
///
/// Arithmetic and relational expressions (`N + 1`, `X > 1`) are compound terms whose functor is
/// the operator; the engine evaluates them where AgentSpeak does (arguments of body steps,
/// relational literals in contexts).
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    /// A constant such as `ball` or `c0` (lower-case identifier).
    Atom(String),
    /// A 64-bit integer.
    Int(i64),
    /// A 64-bit float.
    Float(f64),
    /// A string literal such as `"c0"`.
    Str(String),
    /// A plan-local variable, by index into [`Plan::var_names`].
    Var(u32),
    /// `functor(arg, ...)` with at least one argument.
    Compound {
        /// The functor name, or an operator such as `+` or `>`.
        functor: String,
        /// The arguments, in order.
        args: Vec<Term>,
    },
    /// A list `[a, b, c]`.
    List(Vec<Term>),
    /// A list with a tail, `[a, b | T]`: at least one item, then the rest of the list
    /// (usually a variable).
    Cons {
        /// The first items.
        items: Vec<Term>,
        /// The rest of the list.
        tail: Box<Term>,
    },
    /// An atomic formula with Jason annotations, such as `b(1)[source(percept)]`. A pattern's
    /// annotations must be a subset of a belief's for the two to match.
    Annotated {
        /// The atom or compound term annotated.
        term: Box<Term>,
        /// The annotations, in order.
        annots: Vec<Term>,
    },
}

impl Term {
    /// A compound term, or an atom when `args` is empty (`go()` and `go` are the same goal).
    pub fn compound(functor: impl Into<String>, args: Vec<Term>) -> Term {
        let functor = functor.into();
        if args.is_empty() { Term::Atom(functor) } else { Term::Compound { functor, args } }
    }

    /// The same term with every variable index mapped through `f`.
    pub fn map_vars(&self, f: &mut impl FnMut(u32) -> Term) -> Term {
        match self {
            Term::Var(v) => f(*v),
            Term::Compound { functor, args } => Term::Compound {
                functor: functor.clone(),
                args: args.iter().map(|a| a.map_vars(f)).collect(),
            },
            Term::List(items) => Term::List(items.iter().map(|a| a.map_vars(f)).collect()),
            Term::Cons { items, tail } => Term::Cons {
                items: items.iter().map(|a| a.map_vars(f)).collect(),
                tail: Box::new(tail.map_vars(f)),
            },
            Term::Annotated { term, annots } => Term::Annotated {
                term: Box::new(term.map_vars(f)),
                annots: annots.iter().map(|a| a.map_vars(f)).collect(),
            },
            other => other.clone(),
        }
    }

    /// The functor and arity of an atomic formula (atoms have arity 0, annotations do not
    /// count), or `None` for numbers, strings, variables and lists, which cannot be beliefs
    /// or goals. A strongly negated formula `~b(X)` has the functor `~b`.
    pub fn signature(&self) -> Option<(&str, usize)> {
        match self {
            Term::Atom(name) => Some((name, 0)),
            Term::Compound { functor, args } => Some((functor, args.len())),
            Term::Annotated { term, .. } => term.signature(),
            _ => None,
        }
    }

    /// The term's direct children: arguments, list items (and tail), or the annotated term
    /// and its annotations.
    pub fn children(&self) -> Vec<&Term> {
        match self {
            Term::Compound { args, .. } | Term::List(args) => args.iter().collect(),
            Term::Cons { items, tail } => items.iter().chain([tail.as_ref()]).collect(),
            Term::Annotated { term, annots } => [term.as_ref()].into_iter().chain(annots).collect(),
            _ => Vec::new(),
        }
    }
}

impl Term {
    /// A trigger written as a term, `{+!g}`: the compound whose functor is the trigger's
    /// prefix in braces (`{+}`, `{-}`, `{+!}`, `{-!}`, `{+?}`, `{-?}`) and whose argument is
    /// its atom. Internal actions such as `.wait({+b}, 100)` take these.
    pub fn trigger(op: TriggerOp, kind: TriggerKind, atom: Term) -> Term {
        let trigger = Trigger { op, kind, atom };
        Term::compound(format!("{{{}}}", trigger.prefix()), vec![trigger.atom])
    }

    /// The trigger a term written `{+!g}` stands for (see [`Term::trigger`]).
    pub fn as_trigger(&self) -> Option<Trigger> {
        let Term::Compound { functor, args } = self else { return None };
        let [atom] = args.as_slice() else { return None };
        let (op, kind) = trigger_functor(functor)?;
        Some(Trigger { op, kind, atom: atom.clone() })
    }
}

/// The trigger a `{+!}`-style functor (see [`Term::trigger`]) stands for.
pub fn trigger_functor(functor: &str) -> Option<(TriggerOp, TriggerKind)> {
    Some(match functor {
        "{+}" => (TriggerOp::Add, TriggerKind::Belief),
        "{-}" => (TriggerOp::Del, TriggerKind::Belief),
        "{+!}" => (TriggerOp::Add, TriggerKind::Achieve),
        "{-!}" => (TriggerOp::Del, TriggerKind::Achieve),
        "{+?}" => (TriggerOp::Add, TriggerKind::Test),
        "{-?}" => (TriggerOp::Del, TriggerKind::Test),
        _ => return None,
    })
}

/// Whether a triggering event adds or deletes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TriggerOp {
    /// `+`: a belief was added, or a goal was adopted.
    Add,
    /// `-`: a belief was removed, or a goal failed (`-!g`).
    Del,
}

/// What a triggering event is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TriggerKind {
    /// A belief: `+b`, `-b`.
    Belief,
    /// An achievement goal: `+!g`, `-!g`.
    Achieve,
    /// A test goal: `+?g`, `-?g`.
    Test,
}

/// A plan's triggering event, such as `+!grab_corn(X)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Trigger {
    /// Addition or deletion.
    pub op: TriggerOp,
    /// Belief, achievement goal or test goal.
    pub kind: TriggerKind,
    /// The atomic formula, possibly with variables.
    pub atom: Term,
}

/// One literal of a plan's context (the paper's "condition").
#[derive(Clone, Debug, PartialEq)]
pub enum Literal {
    /// The belief base holds a belief unifying with this atom.
    Belief(Term),
    /// `not b`: no belief unifies with this atom (negation as failure).
    NotBelief(Term),
    /// A relational expression evaluated by the engine, such as `X > 1` or `X == Y`.
    Relation(Term),
    /// A Rust guard in the strategy, called with the current values of `args` (variable indexes).
    Guard {
        /// Index into [`Agent::guards`].
        guard: u32,
        /// The plan variables whose values the guard receives, in order.
        args: Vec<u32>,
    },
    /// An internal action of Jason's standard library used as a condition, such as
    /// `.member(X, L)` or `.count(b(_), 3)`; it may bind variables and have several solutions.
    Internal(InternalCall),
    /// `not (a & b)`: the conjunction has no solution (negation as failure).
    Not(Vec<Literal>),
    /// `a | (b & c)`: the solutions of each conjunction in turn.
    Or(Vec<Vec<Literal>>),
}

/// A call of an internal action: `.name(args)`.
#[derive(Clone, Debug, PartialEq)]
pub struct InternalCall {
    /// The name without the leading dot, e.g. `print` or `findall`.
    pub name: String,
    /// The arguments; a goal or belief pattern passed as an argument (`.findall(X, p(X), L)`)
    /// is a term, a conjunction `p(X) & q(X)` the compound `&`, a trigger `{+!g}` the
    /// compound `{+!}` (see [`Term::trigger`]).
    pub args: Vec<Term>,
}

/// One step of a plan body.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// An action, by index into [`Agent::actions`], with its arguments.
    Act {
        /// Index into [`Agent::actions`].
        action: u32,
        /// Arguments; expressions are evaluated before the call.
        args: Vec<Term>,
    },
    /// `!g`: post an achievement goal and wait for it.
    Achieve(Term),
    /// `?g`: query the belief base, else post a test goal.
    Test(Term),
    /// `+b`: add a belief.
    AddBelief(Term),
    /// `-b`: remove the first belief unifying with the pattern.
    DelBelief(Term),
    /// A relational expression or unification (`X = N + 1`) that must hold.
    Check(Term),
    /// `!!g`: post an achievement goal as a new intention, and go on without waiting.
    AchieveNew(Term),
    /// `-+b(X)`: remove the first belief with `b`'s functor and arity (whatever its
    /// arguments), then add `b(X)`.
    ReplaceBelief(Term),
    /// `+>b`: add a belief after all the others (`+b` and `+<b` add it first).
    AddBeliefLast(Term),
    /// `.name(args)`: an internal action, run by the engine.
    Internal(InternalCall),
    /// `if (c) { .. } elif (c) { .. } else { .. }`: the first branch whose condition holds
    /// (with the bindings of its first solution), else `otherwise`.
    If {
        /// The `if` branch, then the `elif` branches, in order.
        branches: Vec<Branch>,
        /// The `else` body; empty when there is none.
        otherwise: Vec<Step>,
    },
    /// `while (c) { .. }`: the body, again and again, while the condition holds.
    While(Branch),
    /// `for (c) { .. }`: the body once for each solution of the condition, in order.
    For(Branch),
}

impl Literal {
    /// Calls `f` on this literal and on every literal nested in it, in pre-order.
    pub fn visit<'a>(&'a self, f: &mut impl FnMut(&'a Literal)) {
        f(self);
        match self {
            Literal::Not(literals) => literals.iter().for_each(|l| l.visit(f)),
            Literal::Or(alternatives) => alternatives.iter().flatten().for_each(|l| l.visit(f)),
            _ => {}
        }
    }
}

impl Step {
    /// Calls `f` on this step and on every step nested in its blocks, in pre-order.
    pub fn visit<'a>(&'a self, f: &mut impl FnMut(&'a Step)) {
        f(self);
        let nested: Vec<&Step> = match self {
            Step::If { branches, otherwise } => {
                branches.iter().flat_map(|b| &b.body).chain(otherwise).collect()
            }
            Step::While(branch) | Step::For(branch) => branch.body.iter().collect(),
            _ => Vec::new(),
        };
        nested.into_iter().for_each(|s| s.visit(f));
    }

    /// The conditions of this step's own blocks (not of blocks nested in them).
    pub fn conditions(&self) -> Vec<&[Literal]> {
        match self {
            Step::If { branches, .. } => branches.iter().map(|b| b.condition.as_slice()).collect(),
            Step::While(branch) | Step::For(branch) => vec![&branch.condition],
            _ => Vec::new(),
        }
    }
}

/// A condition and the body it guards (in `if`, `while`, `for`).
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// The condition, a conjunction as in a plan's context.
    pub condition: Vec<Literal>,
    /// The steps.
    pub body: Vec<Step>,
}

/// A plan: `trigger : context <- body`.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// An optional label (`@name`).
    pub label: Option<String>,
    /// The label's annotations (`@name[atomic]`): `atomic` runs the plan's intention alone
    /// until it finishes.
    pub annots: Vec<Term>,
    /// The triggering event.
    pub trigger: Trigger,
    /// The context, a conjunction; empty means `true`.
    pub context: Vec<Literal>,
    /// The body; empty means `true`.
    pub body: Vec<Step>,
    /// Names of the plan's variables; `Term::Var(i)` is `var_names[i]`.
    pub var_names: Vec<String>,
}

/// A rule: `head :- body.` The head holds for every solution of the body; rules are tried
/// together with the beliefs wherever a belief is looked up (contexts, test goals).
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// The head, an atomic formula.
    pub head: Term,
    /// The body, a conjunction as in a plan's context.
    pub body: Vec<Literal>,
    /// Names of the rule's variables; `Term::Var(i)` is `var_names[i]`.
    pub var_names: Vec<String>,
}

/// An action the strategy may execute.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ActionDecl {
    /// The action's name, e.g. `reach_corn`.
    pub name: String,
    /// Its number of arguments.
    pub arity: u32,
    /// Whether the strategy implements it in Rust (the host calls back into the guest); otherwise
    /// the environment performs it (a scripted world, or the robot's actuators).
    pub rust: bool,
}

/// A Rust guard the strategy provides.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GuardDecl {
    /// A name for messages, e.g. `more_than_one` or `guard#3`.
    pub name: String,
    /// How many values the guard receives.
    pub arity: u32,
}

/// A whole agent: initial beliefs and goals, the plan library in source order, and the tables of
/// actions and guards the plans refer to.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Agent {
    /// Initial beliefs; ground atoms.
    pub beliefs: Vec<Term>,
    /// Rules, in source order.
    pub rules: Vec<Rule>,
    /// Initial achievement goals, posted in order when the agent starts.
    pub goals: Vec<Term>,
    /// Plans in source order (the order in which they are tried).
    pub plans: Vec<Plan>,
    /// Actions referred to by [`Step::Act`].
    pub actions: Vec<ActionDecl>,
    /// Guards referred to by [`Literal::Guard`].
    pub guards: Vec<GuardDecl>,
}
