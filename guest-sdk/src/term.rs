//! Terms as the builder writes them: variables by name (late binding), constants, and
//! arithmetic or relational expressions over them.

use std::ops::{Add, Div, Mul, Neg, Rem, Sub};

use profeta_syntax::Term;

/// A logic variable, named as in AgentSpeak (`X`, `Count`). It has no value when the plan is
/// written; the engine binds it when the plan runs. Copy it freely: every use in one plan
/// refers to the same variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Var(pub(crate) &'static str);

/// A variable named `name`; use upper-case names as AgentSpeak does. `var("_")` is
/// anonymous: a fresh variable at each use, as `_` is in AgentSpeak.
pub fn var(name: &'static str) -> Var {
    Var(name)
}

/// A term as written in a plan, before its variables are numbered.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A constant term with no variables.
    Const(Term),
    /// A variable, by name.
    Var(&'static str),
    /// `functor(args)`, including operators such as `+` and `>`.
    Compound(String, Vec<Expr>),
    /// `[items]`.
    List(Vec<Expr>),
    /// `[items | tail]`: at least one item, then the rest of the list.
    Cons(Vec<Expr>, Box<Expr>),
    /// `term[annots]`: a formula with Jason annotations, such as `b(X)[source(S)]`.
    Annotated(Box<Expr>, Vec<Expr>),
}

/// An atom constant such as `ball` (strings like `"c0"` are string terms, not atoms).
pub fn atom(name: &str) -> Expr {
    Expr::Const(Term::Atom(name.to_string()))
}

/// A list term `[a, b, ...]`.
pub fn list<T: IntoExpr>(items: impl IntoIterator<Item = T>) -> Expr {
    Expr::List(items.into_iter().map(IntoExpr::into_expr).collect())
}

/// A compound term `functor(args)` that is data, not a declared belief or goal, such as
/// `pos(1, 2)` or the annotation `source(S)`; `args` is one argument or a tuple of them.
pub fn compound(functor: &str, args: impl IntoArgs) -> Expr {
    Expr::Compound(functor.to_string(), args.into_args())
}

/// The annotation `source(s)`: where a belief came from (`self`, `percept`, or a variable).
pub fn source(s: impl IntoExpr) -> Expr {
    compound("source", s)
}

/// A list with a tail, `[items | tail]`; `items` is one item or a tuple of them.
///
/// # Panics
///
/// If `items` is empty: `[ | T]` is not a list.
pub fn cons(items: impl IntoArgs, tail: impl IntoExpr) -> Expr {
    let items = items.into_args();
    assert!(!items.is_empty(), "cons: a list with a tail needs at least one item");
    Expr::Cons(items, Box::new(tail.into_expr()))
}

/// Anything that can stand as an argument: numbers, strings, variables, expressions.
pub trait IntoExpr {
    /// Converts into a plan term.
    fn into_expr(self) -> Expr;
}

/// A list of arguments: nothing `()`, one argument, a tuple of them, or a `Vec<Expr>`. Used
/// where Jason takes any number of arguments (`.print(..)`, annotations).
pub trait IntoArgs {
    /// Converts into the arguments, in order.
    fn into_args(self) -> Vec<Expr>;
}

impl<T: IntoExpr> IntoArgs for T {
    fn into_args(self) -> Vec<Expr> {
        vec![self.into_expr()]
    }
}

impl IntoArgs for Vec<Expr> {
    fn into_args(self) -> Vec<Expr> {
        self
    }
}

/// Calls macro `$m` with the tuple shapes the builder takes (from `()` to twelve elements),
/// each as `(TypeParam index, ...)`.
macro_rules! with_tuples {
    ($m:ident) => {
        $m!(
            ()
            (A 0)
            (A 0, B 1)
            (A 0, B 1, C 2)
            (A 0, B 1, C 2, D 3)
            (A 0, B 1, C 2, D 3, E 4)
            (A 0, B 1, C 2, D 3, E 4, F 5)
            (A 0, B 1, C 2, D 3, E 4, F 5, G 6)
            (A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7)
            (A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7, I 8)
            (A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7, I 8, J 9)
            (A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7, I 8, J 9, K 10)
            (A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7, I 8, J 9, K 10, L 11)
        );
    };
}
pub(crate) use with_tuples;

macro_rules! args_tuples {
    ($(($($t:ident $i:tt),*))*) => {$(
        impl<$($t: IntoExpr),*> IntoArgs for ($($t,)*) {
            fn into_args(self) -> Vec<Expr> {
                vec![$(self.$i.into_expr()),*]
            }
        }
    )*};
}
with_tuples!(args_tuples);

impl IntoExpr for Expr {
    fn into_expr(self) -> Expr {
        self
    }
}

impl IntoExpr for Var {
    fn into_expr(self) -> Expr {
        Expr::Var(self.0)
    }
}

impl IntoExpr for &str {
    fn into_expr(self) -> Expr {
        Expr::Const(Term::Str(self.to_string()))
    }
}

impl IntoExpr for String {
    fn into_expr(self) -> Expr {
        Expr::Const(Term::Str(self))
    }
}

impl IntoExpr for f64 {
    fn into_expr(self) -> Expr {
        Expr::Const(Term::Float(self))
    }
}

impl IntoExpr for Term {
    fn into_expr(self) -> Expr {
        Expr::Const(self)
    }
}

macro_rules! int_into_expr {
    ($($t:ty),*) => {$(
        impl IntoExpr for $t {
            fn into_expr(self) -> Expr {
                Expr::Const(Term::Int(self as i64))
            }
        }
    )*};
}
int_into_expr!(i32, i64, u32, u8, i8, u16, i16);

impl Expr {
    fn op(functor: &str, lhs: impl IntoExpr, rhs: impl IntoExpr) -> Expr {
        Expr::Compound(functor.to_string(), vec![lhs.into_expr(), rhs.into_expr()])
    }

    /// This term with Jason annotations: `b[source(percept)]`; `annots` is one annotation or
    /// a tuple of them. No annotations leave the term as it is.
    pub fn annotated(self, annots: impl IntoArgs) -> Expr {
        let annots = annots.into_args();
        if annots.is_empty() { self } else { Expr::Annotated(Box::new(self), annots) }
    }

    /// Numbers the variables of this expression through `vars`, giving a syntax term.
    pub(crate) fn to_term(&self, vars: &mut VarTable) -> Term {
        match self {
            Expr::Const(t) => t.clone(),
            Expr::Var(name) => Term::Var(vars.index(name)),
            Expr::Compound(f, args) => Term::compound(f.clone(), to_terms(args, vars)),
            Expr::List(items) => Term::List(to_terms(items, vars)),
            Expr::Cons(items, tail) => {
                let items = to_terms(items, vars);
                Term::Cons { items, tail: Box::new(tail.to_term(vars)) }
            }
            Expr::Annotated(term, annots) => {
                let term = Box::new(term.to_term(vars));
                Term::Annotated { term, annots: to_terms(annots, vars) }
            }
        }
    }
}

/// Numbers the variables of `exprs` in order.
pub(crate) fn to_terms(exprs: &[Expr], vars: &mut VarTable) -> Vec<Term> {
    exprs.iter().map(|e| e.to_term(vars)).collect()
}

/// The variables of one plan or rule, numbered in order of first appearance; `None` for
/// each anonymous `_`.
#[derive(Default)]
pub(crate) struct VarTable(Vec<Option<String>>);

impl VarTable {
    /// The number of variable `name`; `_` is a fresh variable at each use.
    pub(crate) fn index(&mut self, name: &str) -> u32 {
        let found = self.0.iter().position(|n| name != "_" && n.as_deref() == Some(name));
        let i = found.unwrap_or_else(|| {
            self.0.push(Some(name).filter(|n| *n != "_").map(str::to_string));
            self.0.len() - 1
        });
        i as u32
    }

    /// The names, with each `_` named as the parser names it.
    pub(crate) fn names(self) -> Vec<String> {
        profeta_syntax::var_names(&self.0)
    }
}

/// Arithmetic between variables and numbers: `n + 1` is the term `N + 1`, evaluated by the
/// engine when the step runs.
macro_rules! arithmetic {
    ($($trait:ident $method:ident $op:literal),*) => {$(
        impl<R: IntoExpr> $trait<R> for Var {
            type Output = Expr;
            fn $method(self, rhs: R) -> Expr {
                Expr::op($op, self, rhs)
            }
        }
        impl<R: IntoExpr> $trait<R> for Expr {
            type Output = Expr;
            fn $method(self, rhs: R) -> Expr {
                Expr::op($op, self, rhs)
            }
        }
    )*};
}
arithmetic!(Add add "+", Sub sub "-", Mul mul "*", Div div "/", Rem rem "mod");

/// `-X`: the negation of a variable or an expression, evaluated by the engine.
macro_rules! negation {
    ($($t:ty),*) => {$(
        impl Neg for $t {
            type Output = Expr;
            fn neg(self) -> Expr {
                Expr::Compound("-".to_string(), vec![self.into_expr()])
            }
        }
    )*};
}
negation!(Var, Expr);

/// The arithmetic AgentSpeak has and Rust has no operator for.
pub trait Arith: IntoExpr + Sized {
    /// `self div rhs`: integer division.
    fn int_div(self, rhs: impl IntoExpr) -> Expr {
        Expr::op("div", self, rhs)
    }
    /// `self ** rhs`: `self` to the power `rhs`.
    fn pow(self, rhs: impl IntoExpr) -> Expr {
        Expr::op("**", self, rhs)
    }
}

impl Arith for Var {}
impl Arith for Expr {}

/// A relational expression (`X > 1`) evaluated by the engine itself, without calling the
/// strategy: the cheap way to write a numeric guard.
#[derive(Clone, Debug, PartialEq)]
pub struct Relation(pub(crate) Expr);

/// Relational operators on variables and expressions. In a context they are conditions; in a
/// body they are checks that fail the plan when false (`eq` unifies, as AgentSpeak's `=`).
pub trait Relate: IntoExpr + Sized {
    /// `self > rhs`.
    fn gt(self, rhs: impl IntoExpr) -> Relation {
        Relation(Expr::op(">", self, rhs))
    }
    /// `self >= rhs`.
    fn ge(self, rhs: impl IntoExpr) -> Relation {
        Relation(Expr::op(">=", self, rhs))
    }
    /// `self < rhs`.
    fn lt(self, rhs: impl IntoExpr) -> Relation {
        Relation(Expr::op("<", self, rhs))
    }
    /// `self <= rhs`.
    fn le(self, rhs: impl IntoExpr) -> Relation {
        Relation(Expr::op("<=", self, rhs))
    }
    /// `self == rhs`: equal values.
    fn equals(self, rhs: impl IntoExpr) -> Relation {
        Relation(Expr::op("==", self, rhs))
    }
    /// `self \== rhs`: different values.
    fn differs(self, rhs: impl IntoExpr) -> Relation {
        Relation(Expr::op("\\==", self, rhs))
    }
    /// `self = rhs`: unification, binding whichever side is an unbound variable.
    fn unify(self, rhs: impl IntoExpr) -> Relation {
        Relation(Expr::op("=", self, rhs))
    }
    /// `self =.. rhs` ("univ"): `rhs` is the list `[functor, [args], [annots]]` of `self`.
    fn univ(self, rhs: impl IntoExpr) -> Relation {
        Relation(Expr::op("=..", self, rhs))
    }
}

impl Relate for Var {}
impl Relate for Expr {}

/// Reading a bound value back in Rust, for guards and Rust actions.
pub trait FromTerm: Sized {
    /// Converts, or says why the term does not fit.
    fn from_term(term: &Term) -> Result<Self, String>;
}

impl FromTerm for Term {
    fn from_term(term: &Term) -> Result<Self, String> {
        Ok(term.clone())
    }
}

impl FromTerm for i64 {
    fn from_term(term: &Term) -> Result<Self, String> {
        match term {
            Term::Int(i) => Ok(*i),
            Term::Float(x) if x.fract() == 0.0 => Ok(*x as i64),
            other => Err(format!("expected an integer, got `{other}`")),
        }
    }
}

impl FromTerm for f64 {
    fn from_term(term: &Term) -> Result<Self, String> {
        match term {
            Term::Int(i) => Ok(*i as f64),
            Term::Float(x) => Ok(*x),
            other => Err(format!("expected a number, got `{other}`")),
        }
    }
}

impl FromTerm for String {
    fn from_term(term: &Term) -> Result<Self, String> {
        match term {
            Term::Str(s) | Term::Atom(s) => Ok(s.clone()),
            other => Err(format!("expected a string or atom, got `{other}`")),
        }
    }
}

impl FromTerm for bool {
    fn from_term(term: &Term) -> Result<Self, String> {
        match term {
            Term::Atom(a) if a == "true" => Ok(true),
            Term::Atom(a) if a == "false" => Ok(false),
            other => Err(format!("expected true or false, got `{other}`")),
        }
    }
}
