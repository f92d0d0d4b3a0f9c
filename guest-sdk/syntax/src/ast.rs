//! The parse tree: AgentSpeak clauses as written, every part with the span `S` where it starts.
//!
//! The parser builds it from [`crate::lex::Token`]s; [`crate::parse_agent`] lowers it into an
//! [`crate::Agent`] (numbering variables and actions), and `agentspeak!` expands it into builder
//! calls on the user's declared names, with their Rust spans. Contexts, rule bodies and
//! conditions are expressions (`&`, `|` and `not` are operators), lowered to literals later.

use crate::{TriggerKind, TriggerOp};

/// An expression: a term, or a formula built with operators.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr<S> {
    /// What the expression is.
    pub kind: ExprKind<S>,
    /// Where it starts.
    pub span: S,
}

/// The kinds of [`Expr`].
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind<S> {
    /// A named variable, such as `X` or `_Tmp`.
    Var(String),
    /// `_`: a fresh variable at each occurrence.
    Anon,
    /// An atom written as a name (`ball`, `true`, `~seen`).
    Atom(String),
    /// An atom written in quotes (`'Big'`).
    Quoted(String),
    /// An integer (unsigned as written; `-1` is a [`ExprKind::Unary`]).
    Int(i64),
    /// A float.
    Float(f64),
    /// A string.
    Str(String),
    /// `f(args)`; the functor carries `~` when strongly negated.
    Compound {
        /// The functor.
        functor: String,
        /// The arguments.
        args: Vec<Expr<S>>,
        /// Where the parentheses are.
        parens: S,
    },
    /// `.name(args)`: an internal action.
    Internal {
        /// The name without its dot.
        name: String,
        /// The arguments.
        args: Vec<Expr<S>>,
    },
    /// `[a, b]` or `[a, b | T]`.
    List {
        /// The items.
        items: Vec<Expr<S>>,
        /// The tail after `|`, if any.
        tail: Option<Box<Expr<S>>>,
    },
    /// `b(1)[source(percept)]`.
    Annotated {
        /// The annotated atom or compound.
        term: Box<Expr<S>>,
        /// The annotations.
        annots: Vec<Expr<S>>,
    },
    /// A prefix operator: `-` or `not`.
    Unary {
        /// The operator.
        op: &'static str,
        /// Its operand.
        arg: Box<Expr<S>>,
    },
    /// An infix operator: arithmetic, a relation, `&` or `|`.
    Binary {
        /// The operator as AgentSpeak spells it (`\==`, not Rust's `!=`).
        op: &'static str,
        /// Where the operator is.
        op_span: S,
        /// The left operand.
        lhs: Box<Expr<S>>,
        /// The right operand.
        rhs: Box<Expr<S>>,
    },
    /// A trigger written as a term, `{+!g}`.
    Trigger {
        /// Addition or deletion.
        op: TriggerOp,
        /// Belief, achievement or test.
        kind: TriggerKind,
        /// The atom.
        atom: Box<Expr<S>>,
    },
}

/// The relational operators.
pub const RELATIONS: &[&str] = &["<", "<=", ">", ">=", "==", "\\==", "=", "=.."];

impl<S> Expr<S> {
    /// The `&`-joined parts of a conjunction (the expression itself if it is not one).
    pub fn conjuncts(&self) -> Vec<&Expr<S>> {
        match &self.kind {
            ExprKind::Binary { op: "&", lhs, rhs, .. } => {
                let mut all = lhs.conjuncts();
                all.extend(rhs.conjuncts());
                all
            }
            _ => vec![self],
        }
    }

    /// Whether this is the atom `true` (an empty context or body).
    pub fn is_true(&self) -> bool {
        matches!(&self.kind, ExprKind::Atom(name) if name == "true")
    }
}

/// The prefix of a body step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Prefix {
    /// `!g`.
    Achieve,
    /// `!!g`.
    AchieveNew,
    /// `?g`.
    Test,
    /// `+b` or `+<b`.
    Add,
    /// `+>b`.
    AddLast,
    /// `-b`.
    Del,
    /// `-+b`.
    Replace,
}

/// One step of a body.
#[derive(Clone, Debug, PartialEq)]
pub enum Step<S> {
    /// A goal or belief update: its prefix, where it is, and its atom.
    Prefixed(Prefix, S, Expr<S>),
    /// An action, an internal action, a relation or `true`.
    Expr(Expr<S>),
    /// `if (c) { .. } elif (c) { .. } else { .. }`.
    If {
        /// The `if` and `elif` blocks.
        branches: Vec<Block<S>>,
        /// The `else` body, if any.
        otherwise: Option<Vec<Step<S>>>,
        /// Where the `if` is.
        span: S,
    },
    /// `while (c) { .. }`, and where the `while` is.
    While(Block<S>, S),
    /// `for (c) { .. }`, and where the `for` is.
    For(Block<S>, S),
}

/// A condition and the body it guards.
#[derive(Clone, Debug, PartialEq)]
pub struct Block<S> {
    /// The condition.
    pub condition: Expr<S>,
    /// The steps in braces.
    pub body: Vec<Step<S>>,
}

/// A plan as written.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan<S> {
    /// `@label`, with where it is.
    pub label: Option<(String, S)>,
    /// The label's annotations (`@l[atomic]`).
    pub annots: Vec<Expr<S>>,
    /// The trigger's `+` or `-`.
    pub op: TriggerOp,
    /// Belief, achievement or test.
    pub kind: TriggerKind,
    /// Where the trigger starts.
    pub trigger_span: S,
    /// The trigger's atom.
    pub atom: Expr<S>,
    /// The context after `:`, if any.
    pub context: Option<Expr<S>>,
    /// Where the `<-` is, if there is a body.
    pub arrow: Option<S>,
    /// The body steps.
    pub body: Vec<Step<S>>,
}

/// One clause of a program, in source order.
#[derive(Clone, Debug, PartialEq)]
pub enum Clause<S> {
    /// `b(args).`: an initial belief.
    InitialBelief(Expr<S>),
    /// `head :- body.`
    Rule {
        /// The head.
        head: Expr<S>,
        /// The body.
        body: Expr<S>,
    },
    /// `!g.`: an initial goal.
    InitialGoal(Expr<S>),
    /// A plan.
    Plan(Plan<S>),
}
