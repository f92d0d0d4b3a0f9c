//! The instruction set a program is compiled to.
//!
//! Two kinds of code, both addressing a frame's variables as slots from the frame's base:
//!
//! - [`Step`]s, a plan body's instructions, run one per reasoning cycle by the intention
//!   interpreter (`agent/step.rs`); `if`, `while` and `for` are jumps between them.
//! - [`Op`]s, logic code run by the solver (`agent/solve.rs`) with backtracking: plan contexts,
//!   conditions, rule bodies and the queries of `.findall` and `.count`. A block of ops ends
//!   with [`Op::Return`].
//!
//! The formulas a step builds are [`Template`]s: each argument an [`Operand`] that says how to
//! get its value (a constant, a slot, integer arithmetic over those), so that building
//! `count(I + 1)` is one pass over its arguments.

use std::sync::Arc;

use crate::belief_base::Signature;
use crate::symbol::{Sym, op};
use crate::term::{Args, Term};
use crate::unify::{Bindings, Work, arithmetic, deref_at, instantiate_at, number};

/// How to get one value of a formula being built, read at a frame's base.
#[derive(Debug, Clone)]
pub enum Operand {
    /// An integer.
    Int(i64),
    /// A ground term with nothing to evaluate.
    Const(Term),
    /// A variable's slot: its value, or the variable itself when unbound.
    Slot(u32),
    /// Arithmetic over two operands (`I + 1`); `term` is the expression as written, built
    /// when an operand is not a number.
    Arith {
        /// The operator.
        op: Sym,
        /// The operands.
        args: Box<[Operand; 2]>,
        /// The expression.
        term: Term,
    },
    /// Anything else, instantiated as written.
    Term(Term),
}

impl Operand {
    /// The operand for `term`, a term of compiled code.
    pub fn compile(term: &Term) -> Operand {
        match term {
            Term::Var(v) => Operand::Slot(*v),
            Term::Int(i) => Operand::Int(*i),
            t if t.meta().ground && !t.meta().arith => Operand::Const(t.clone()),
            // Arithmetic over constants (`-1`, `2 * 3`) is worked out once, at load.
            t if t.meta().ground => match instantiate_at(t, 0, &Vec::new(), &mut Work::unlimited())
            {
                Term::Int(i) => Operand::Int(i),
                value if !value.meta().arith => Operand::Const(value),
                _ => Operand::Term(t.clone()),
            },
            Term::Struct(s) if s.args().len() == 2 && op::is_arithmetic(s.functor) => {
                let [x, y] = s.args() else { unreachable!("two arguments") };
                let args = Box::new([Operand::compile(x), Operand::compile(y)]);
                if args.iter().all(Operand::is_simple) {
                    return Operand::Arith { op: s.functor, args, term: term.clone() };
                }
                Operand::Term(term.clone())
            }
            t => Operand::Term(t.clone()),
        }
    }

    fn is_simple(&self) -> bool {
        matches!(
            self,
            Operand::Int(_) | Operand::Const(_) | Operand::Slot(_) | Operand::Arith { .. }
        )
    }

    /// The operand's value if it is an integer, read without building a term: the usual
    /// loop bound and counter.
    #[inline(always)]
    pub fn int(&self, base: u32, cells: &Bindings) -> Option<i64> {
        match self {
            Operand::Int(i) => Some(*i),
            Operand::Slot(v) => match cells.get((base + v) as usize) {
                Some(Some(Term::Int(i))) => Some(*i),
                Some(Some(Term::Var(_))) => slot_int(*v, base, cells),
                _ => None,
            },
            Operand::Arith { op, args, .. } => arith_int(*op, args, base, cells),
            _ => None,
        }
    }

    /// The operand's value in `cells`, read at `base`; `work` counts the nodes built.
    #[inline]
    pub fn value(&self, base: u32, cells: &Bindings, work: &mut Work) -> Term {
        match self {
            Operand::Int(i) => Term::Int(*i),
            Operand::Const(t) => t.clone(),
            Operand::Slot(v) => match deref_at(&Term::Var(*v), base, cells) {
                (Term::Var(cell), at) => Term::Var(at + cell),
                (value, 0) if value.meta().ground && !value.meta().arith => value.clone(),
                (value, at) => instantiate_at(value, at, cells, work),
            },
            Operand::Arith { op, args, term } => {
                if let Some(value) = self.int(base, cells) {
                    return Term::Int(value);
                }
                let (x, y) = (args[0].value(base, cells, work), args[1].value(base, cells, work));
                if let (Term::Int(a), Term::Int(b)) = (&x, &y)
                    && let Some(value) = crate::unify::int_arithmetic(*op, *a, *b)
                {
                    return value;
                }
                // Numbers with no value (`mod 0`, `div 0`) stay an unevaluated term, as
                // everywhere else a division by zero is met.
                if number(&x).is_some()
                    && number(&y).is_some()
                    && let Some(value) = arithmetic(*op, &[x, y])
                {
                    return value;
                }
                instantiate_at(term, base, cells, work)
            }
            Operand::Term(t) => instantiate_at(t, base, cells, work),
        }
    }
}

/// An integer slot bound through other variables.
#[inline(never)]
fn slot_int(v: u32, base: u32, cells: &Bindings) -> Option<i64> {
    match deref_at(&Term::Var(v), base, cells).0 {
        Term::Int(i) => Some(*i),
        _ => None,
    }
}

/// Integer arithmetic over two operands, when both are integers and it stays one.
#[inline]
fn arith_int(op: Sym, args: &[Operand; 2], base: u32, cells: &Bindings) -> Option<i64> {
    let (x, y) = (args[0].int(base, cells)?, args[1].int(base, cells)?);
    match op {
        op::ADD => x.checked_add(y),
        op::SUB => x.checked_sub(y),
        op::MUL => x.checked_mul(y),
        // Truncated, as Java's `%` and `/`; by zero, no value (see `int_arithmetic`).
        op::MOD => x.checked_rem(y),
        op::INT_DIV => x.checked_div(y),
        _ => None,
    }
}

/// A formula a step builds: its functor and an operand per argument, or, for anything that
/// is not a plain formula (annotations, a variable standing for a goal), the term itself.
#[derive(Debug, Clone)]
pub enum Template {
    /// `functor(args)`.
    Formula {
        /// Functor.
        functor: Sym,
        /// One operand per argument.
        args: Box<[Operand]>,
    },
    /// Anything else, instantiated as written.
    Term(Term),
}

impl Template {
    /// The template for `term`, a term of compiled code.
    pub fn compile(term: &Term) -> Template {
        match term {
            Term::Atom(functor) => Template::Formula { functor: *functor, args: Box::new([]) },
            Term::Struct(s) if !op::is_arithmetic(s.functor) => Template::Formula {
                functor: s.functor,
                args: s.args().iter().map(Operand::compile).collect(),
            },
            t => Template::Term(t.clone()),
        }
    }

    /// The formula built in `cells` at `base`.
    #[inline]
    pub fn build(&self, base: u32, cells: &Bindings, work: &mut Work) -> Term {
        match self {
            Template::Formula { functor, args } => {
                work.add(1 + args.len() as u64);
                let mut built = Args::new();
                for arg in args.iter() {
                    built.push(arg.value(base, cells, work));
                }
                Term::compound(*functor, built)
            }
            Template::Term(t) => instantiate_at(t, base, cells, work),
        }
    }

    /// The formula built in `cells` at `base` as its functor and arguments, without a term
    /// around them; the term itself when the template is not a plain formula.
    #[inline]
    pub fn formula(
        &self,
        base: u32,
        cells: &Bindings,
        work: &mut Work,
    ) -> Result<(Sym, Args), Term> {
        match self {
            Template::Formula { functor, args } => {
                work.add(1 + args.len() as u64);
                let mut built = Args::new();
                for arg in args.iter() {
                    built.push(arg.value(base, cells, work));
                }
                Ok((*functor, built))
            }
            Template::Term(t) => Err(instantiate_at(t, base, cells, work)),
        }
    }

    /// The signature of the formula it builds, when known at load.
    pub fn signature(&self) -> Option<Signature> {
        match self {
            Template::Formula { functor, args } => Some((*functor, args.len() as u32)),
            Template::Term(_) => None,
        }
    }
}

/// How a trigger's argument matches the event's.
#[derive(Debug, Clone)]
pub enum ArgMatch {
    /// The first occurrence of a variable: its slot takes the event's argument.
    Bind(u32),
    /// Anything else: unified with the event's argument.
    Unify(Term),
}

/// Jason's internal actions that the engine runs, by name and arity class.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Ia {
    Print,
    Println,
    StopMas,
    Wait,
    Fail,
    DropIntention,
    SucceedGoal,
    FailGoal,
    Abolish,
    Member,
    Length,
    Concat,
    Nth,
    Min,
    Max,
    Sort,
    Count,
    Findall,
    MyName,
    Random,
    Time,
    NanoTime,
    Intend,
    Desire,
}

/// The library: each internal action's name, whether it acts on the agent (bodies only), and
/// the numbers of arguments it takes (empty: any).
pub const LIBRARY: &[(&str, Ia, bool, &[usize])] = &[
    ("print", Ia::Print, true, &[]),
    ("println", Ia::Println, true, &[]),
    ("stopMAS", Ia::StopMas, true, &[0]),
    ("wait", Ia::Wait, true, &[1, 2, 3]),
    ("fail", Ia::Fail, true, &[0]),
    ("drop_intention", Ia::DropIntention, true, &[0, 1]),
    ("succeed_goal", Ia::SucceedGoal, true, &[1]),
    ("fail_goal", Ia::FailGoal, true, &[1]),
    ("abolish", Ia::Abolish, true, &[1]),
    ("member", Ia::Member, false, &[2]),
    ("length", Ia::Length, false, &[2]),
    ("concat", Ia::Concat, false, &[]),
    ("nth", Ia::Nth, false, &[3]),
    ("min", Ia::Min, false, &[2]),
    ("max", Ia::Max, false, &[2]),
    ("sort", Ia::Sort, false, &[2]),
    ("count", Ia::Count, false, &[2]),
    ("findall", Ia::Findall, false, &[3]),
    ("my_name", Ia::MyName, false, &[1]),
    ("random", Ia::Random, false, &[1]),
    ("time", Ia::Time, false, &[3, 4]),
    ("nano_time", Ia::NanoTime, false, &[1]),
    ("intend", Ia::Intend, false, &[1]),
    ("desire", Ia::Desire, false, &[1]),
];

impl Ia {
    /// The internal action `.name` with `arity` arguments, if the library has it (the acting
    /// ones only `in_body`).
    pub fn lookup(name: &str, arity: usize, in_body: bool) -> Option<Ia> {
        LIBRARY.iter().find_map(|(n, ia, acting, arities)| {
            let fits = arities.is_empty() || arities.contains(&arity);
            (*n == name && fits && (in_body || !acting)).then_some(*ia)
        })
    }

    /// Its name, without the dot.
    pub fn name(self) -> &'static str {
        LIBRARY.iter().find(|(_, ia, ..)| *ia == self).map(|(n, ..)| *n).expect("listed")
    }

    /// Whether it acts on the agent rather than answering a question.
    pub fn acts(self) -> bool {
        LIBRARY.iter().any(|(_, ia, acting, _)| *ia == self && *acting)
    }
}

/// The query of `.findall` or `.count`: compiled at load when written out, or a term to
/// compile when it runs (a variable standing for a formula).
#[derive(Debug, Clone)]
pub enum Query {
    /// The block of ops that solves it.
    Block(u32),
    /// A term read at the frame's base.
    Term(Term),
}

/// One instruction of logic code. Variables are slots from the base of the code running it
/// (a plan's frame, or a rule's own cells).
#[derive(Debug, Clone)]
pub enum Op {
    /// A belief literal: the beliefs of its signature, newest first, then (when `rules`) the
    /// rules for it in source order, each a choice to come back to.
    Belief {
        /// The pattern, annotations included.
        pattern: Term,
        /// Its signature.
        sig: Signature,
        /// Whether rules define it.
        rules: bool,
        /// Whether an argument is an expression, evaluated before the lookup (as Jason does).
        eval: bool,
    },
    /// `not (..)`: the block has no solution. Binds nothing.
    Not(u32),
    /// `(.. | ..)`: the solutions of each block in turn.
    Or(Box<[u32]>),
    /// A comparison (`<`, `<=`, `>`, `>=`, `==`, `\==`) of two operands.
    Compare {
        /// The operator.
        rel: Sym,
        /// The operands.
        lhs: Operand,
        /// The operands.
        rhs: Operand,
    },
    /// Any other relation (`=`, `=..`), evaluated as written.
    Relation(Term),
    /// A Rust guard called with the values of these slots.
    Guard {
        /// The guard's id.
        id: u32,
        /// Its arguments' slots.
        args: Box<[u32]>,
    },
    /// An internal action answering a question, each of its solutions a choice.
    Internal {
        /// Which.
        ia: Ia,
        /// Its arguments.
        args: Box<[Term]>,
    },
    /// `.findall(T, Q, L)` (`count` false) or `.count(Q, N)`: every solution of the query,
    /// collected, then `result` unified with the list (or its length).
    Collect {
        /// The query.
        query: Query,
        /// What is collected for each solution (`.count`: nothing).
        template: Option<Term>,
        /// `L` or `N`.
        result: Term,
    },
    /// A term standing for a formula (a variable bound to `a & b`, say), compiled when run.
    Call(Term),
    /// The end of a block: back to what called it, or, at the outermost level, a solution.
    Return,
}

/// A compiled plan body's instruction. Each runs in one reasoning cycle, but the jumps
/// (`Jump`, `LoopEnter`, `LoopExit`) that take no cycle in Jason, which expands `if` and
/// `while` into the body as it runs.
#[derive(Debug, Clone)]
pub enum Step {
    /// An action, with its arguments.
    Act {
        /// Action id.
        id: u32,
        /// Arguments.
        args: Box<[Operand]>,
    },
    /// `!g`; `tail` when nothing runs after it in the plan (what Jason's tail recursion
    /// optimisation looks at).
    Achieve {
        /// The goal.
        goal: Template,
        /// Whether it is the plan's last step.
        tail: bool,
    },
    /// `!!g`.
    AchieveNew(Template),
    /// `?b`: the beliefs and rules first (the block of ops that asks), then `+?b` plans.
    Test {
        /// The query.
        pattern: Template,
        /// The block that solves it.
        query: u32,
        /// Whether it is the plan's last step.
        tail: bool,
    },
    /// `+b` (`last`: `+>b`).
    AddBelief {
        /// The belief.
        belief: Template,
        /// Whether it goes after the others.
        last: bool,
    },
    /// `-b`.
    DelBelief(Term),
    /// `-+b`.
    ReplaceBelief(Template),
    /// A relation that must hold (`X > 1`, `X = Y + 1`).
    Check(Term),
    /// An internal action.
    Internal {
        /// Which.
        ia: Ia,
        /// Its arguments.
        args: Box<[Term]>,
        /// For `.findall` and `.count`, the block of ops that runs it.
        block: Option<u32>,
    },
    /// `if`/`elif`: when the block has a solution, bind it and go on; else go to
    /// `otherwise`.
    Branch {
        /// The condition.
        condition: u32,
        /// Where the next branch (or the end of the `if`) starts.
        otherwise: u32,
    },
    /// Go on at instruction `.0`.
    Jump(u32),
    /// Enter a loop: remember the bindings as they are, for every iteration to start from.
    LoopEnter,
    /// A `while` test: back to the loop's bindings, then the condition; with no solution,
    /// on to `exit`.
    WhileTest {
        /// The condition.
        condition: u32,
        /// The loop's `LoopExit`.
        exit: u32,
    },
    /// A `for`: every solution of the condition, computed now, and the first one taken; with
    /// none, on to `exit`.
    ForSolve {
        /// The condition.
        condition: u32,
        /// The loop's `LoopExit`.
        exit: u32,
    },
    /// The next solution of the enclosing `for`; with none left, on to `exit`.
    ForNext {
        /// The loop's `LoopExit`.
        exit: u32,
    },
    /// Leave a loop: the bindings go back to what they were when it was entered.
    LoopExit,
}

impl Step {
    /// Whether the step takes no reasoning cycle of its own.
    pub fn is_jump(&self) -> bool {
        matches!(self, Step::Jump(_) | Step::LoopEnter | Step::LoopExit)
    }
}

/// Shared code: an intention holds on to its plan's body while it runs a step.
pub type Body = Arc<[Step]>;
