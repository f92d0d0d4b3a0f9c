//! From the parse tree to the abstract syntax: variables numbered per clause in order of first
//! appearance, environment actions numbered per agent in order of first use, formulas turned
//! into literals.

use crate::ast::{self, Clause, Expr, ExprKind, Prefix, RELATIONS};
use crate::parser::SyntaxError;
use crate::{ActionDecl, Agent, Branch, InternalCall, Literal, Plan, Rule, Step, Term, Trigger};

type PResult<T, S> = Result<T, SyntaxError<S>>;

fn error<T, S>(message: &str, span: S) -> PResult<T, S> {
    Err(SyntaxError { message: message.to_string(), span })
}

/// The variables of one clause (or one term given as data).
pub(crate) struct Scope<S> {
    /// Names in order of first appearance; `None` for each `_`.
    vars: Vec<Option<String>>,
    /// Where the first variable is (ground clauses must have none).
    first: Option<S>,
}

impl<S> Default for Scope<S> {
    fn default() -> Self {
        Scope { vars: Vec::new(), first: None }
    }
}

impl<S: Copy> Scope<S> {
    fn var(&mut self, name: Option<&str>, span: S) -> Term {
        self.first.get_or_insert(span);
        let known = name.and_then(|n| self.vars.iter().position(|v| v.as_deref() == Some(n)));
        let index = known.unwrap_or_else(|| {
            self.vars.push(name.map(str::to_string));
            self.vars.len() - 1
        });
        Term::Var(index as u32)
    }

    /// The variable names (see [`var_names`]).
    pub(crate) fn names(self) -> Vec<String> {
        var_names(&self.vars)
    }
}

/// The names of a clause's variables, given in order of first appearance with `None` for
/// each `_`: each `_` is named `_N` after its index, avoiding the written names. The builder
/// names its anonymous variables the same way, so every front end gives the same program.
pub fn var_names(vars: &[Option<String>]) -> Vec<String> {
    let written: Vec<&str> = vars.iter().flatten().map(String::as_str).collect();
    let fresh = |i: usize| {
        let mut name = format!("_{i}");
        while written.contains(&name.as_str()) {
            name.insert(0, '_');
        }
        name
    };
    vars.iter().enumerate().map(|(i, v)| v.clone().unwrap_or_else(|| fresh(i))).collect()
}

/// Lowers a whole program.
pub(crate) fn agent<S: Copy>(clauses: &[Clause<S>]) -> PResult<Agent, S> {
    let mut lower = Lower { agent: Agent::default() };
    for clause in clauses {
        lower.clause(clause)?;
    }
    Ok(lower.agent)
}

struct Lower {
    agent: Agent,
}

impl Lower {
    fn clause<S: Copy>(&mut self, clause: &Clause<S>) -> PResult<(), S> {
        match clause {
            Clause::InitialBelief(b) => {
                let belief = ground(b, "initial beliefs")?;
                self.agent.beliefs.push(belief);
            }
            Clause::InitialGoal(g) => {
                let goal = ground(g, "initial goals")?;
                self.agent.goals.push(goal);
            }
            Clause::Rule { head, body } => {
                let mut scope = Scope::default();
                let head = term(head, &mut scope)?;
                let body = conjunction(body, &mut scope)?;
                self.agent.rules.push(Rule { head, body, var_names: scope.names() });
            }
            Clause::Plan(plan) => {
                let plan = self.plan(plan)?;
                self.agent.plans.push(plan);
            }
        }
        Ok(())
    }

    fn plan<S: Copy>(&mut self, plan: &ast::Plan<S>) -> PResult<Plan, S> {
        let mut scope = Scope::default();
        let annots = terms(&plan.annots, &mut scope)?;
        let atom = term(&plan.atom, &mut scope)?;
        let trigger = Trigger { op: plan.op, kind: plan.kind, atom };
        let context = match &plan.context {
            Some(c) => conjunction(c, &mut scope)?,
            None => Vec::new(),
        };
        let body = self.steps(&plan.body, &mut scope)?;
        let label = plan.label.as_ref().map(|(name, _)| name.clone());
        Ok(Plan { label, annots, trigger, context, body, var_names: scope.names() })
    }

    fn steps<S: Copy>(
        &mut self,
        steps: &[ast::Step<S>],
        scope: &mut Scope<S>,
    ) -> PResult<Vec<Step>, S> {
        let mut out = Vec::new();
        for step in steps {
            out.extend(self.step(step, scope)?);
        }
        Ok(out)
    }

    /// One step; `None` for `true`.
    fn step<S: Copy>(
        &mut self,
        step: &ast::Step<S>,
        scope: &mut Scope<S>,
    ) -> PResult<Option<Step>, S> {
        Ok(Some(match step {
            ast::Step::Prefixed(prefix, _, atom) => prefixed(*prefix, term(atom, scope)?),
            ast::Step::Expr(e) if e.is_true() => return Ok(None),
            ast::Step::Expr(e) => self.action(e, scope)?,
            ast::Step::If { branches, otherwise, .. } => {
                let branches = branches.iter().map(|b| self.branch(b, scope));
                let branches = branches.collect::<PResult<_, S>>()?;
                let otherwise = match otherwise {
                    Some(body) => self.steps(body, scope)?,
                    None => Vec::new(),
                };
                Step::If { branches, otherwise }
            }
            ast::Step::While(block, _) => Step::While(self.branch(block, scope)?),
            ast::Step::For(block, _) => Step::For(self.branch(block, scope)?),
        }))
    }

    fn branch<S: Copy>(
        &mut self,
        block: &ast::Block<S>,
        scope: &mut Scope<S>,
    ) -> PResult<Branch, S> {
        let condition = conjunction(&block.condition, scope)?;
        Ok(Branch { condition, body: self.steps(&block.body, scope)? })
    }

    /// A step without a prefix: an action, an internal action or a relation.
    fn action<S: Copy>(&mut self, e: &Expr<S>, scope: &mut Scope<S>) -> PResult<Step, S> {
        match &e.kind {
            ExprKind::Internal { name, args } => {
                Ok(Step::Internal(InternalCall { name: name.clone(), args: terms(args, scope)? }))
            }
            ExprKind::Binary { op, .. } if RELATIONS.contains(op) => {
                Ok(Step::Check(term(e, scope)?))
            }
            ExprKind::Atom(name) | ExprKind::Quoted(name) if !name.starts_with('~') => {
                Ok(Step::Act { action: self.action_id(name, 0), args: Vec::new() })
            }
            ExprKind::Compound { functor, args, .. } if !functor.starts_with('~') => {
                let args = terms(args, scope)?;
                Ok(Step::Act { action: self.action_id(functor, args.len()), args })
            }
            _ => error(
                "expected a body step (`!g`, `!!g`, `?g`, `+b`, `-b`, `-+b`, an action, an \
                 internal action `.name(..)`, a relation, `if`, `while` or `for`)",
                e.span,
            ),
        }
    }

    /// The id of environment action `name/arity`, registering it on first use.
    fn action_id(&mut self, name: &str, arity: usize) -> u32 {
        let arity = arity as u32;
        let actions = &mut self.agent.actions;
        let found = actions.iter().position(|a| a.name == name && a.arity == arity);
        let index = found.unwrap_or_else(|| {
            actions.push(ActionDecl { name: name.to_string(), arity, rust: false });
            actions.len() - 1
        });
        index as u32
    }
}

fn prefixed(prefix: Prefix, atom: Term) -> Step {
    match prefix {
        Prefix::Achieve => Step::Achieve(atom),
        Prefix::AchieveNew => Step::AchieveNew(atom),
        Prefix::Test => Step::Test(atom),
        Prefix::Add => Step::AddBelief(atom),
        Prefix::AddLast => Step::AddBeliefLast(atom),
        Prefix::Del => Step::DelBelief(atom),
        Prefix::Replace => Step::ReplaceBelief(atom),
    }
}

/// An initial belief or goal: an atomic formula without variables.
fn ground<S: Copy>(e: &Expr<S>, what: &str) -> PResult<Term, S> {
    let mut scope = Scope::default();
    let t = term(e, &mut scope)?;
    if let Some(span) = scope.first {
        return error(&format!("{what} must be ground: no variables"), span);
    }
    Ok(t)
}

/// Whether an expression is an atomic formula (a belief or goal pattern).
fn is_atomic<S>(e: &Expr<S>) -> bool {
    matches!(
        e.kind,
        ExprKind::Atom(_)
            | ExprKind::Quoted(_)
            | ExprKind::Compound { .. }
            | ExprKind::Annotated { .. }
    )
}

/// A condition (context, rule body, `if`/`while`/`for`) as a conjunction of literals.
fn conjunction<S: Copy>(e: &Expr<S>, scope: &mut Scope<S>) -> PResult<Vec<Literal>, S> {
    let mut literals = Vec::new();
    for part in e.conjuncts() {
        if !part.is_true() {
            literals.push(literal(part, scope)?);
        }
    }
    Ok(literals)
}

fn literal<S: Copy>(e: &Expr<S>, scope: &mut Scope<S>) -> PResult<Literal, S> {
    Ok(match &e.kind {
        ExprKind::Unary { op: "not", arg } if is_atomic(arg) => {
            Literal::NotBelief(term(arg, scope)?)
        }
        ExprKind::Unary { op: "not", arg } => Literal::Not(conjunction(arg, scope)?),
        ExprKind::Binary { op: "|", .. } => {
            let mut alternatives = Vec::new();
            for alternative in disjuncts(e) {
                alternatives.push(conjunction(alternative, scope)?);
            }
            Literal::Or(alternatives)
        }
        ExprKind::Binary { op, .. } if RELATIONS.contains(op) => Literal::Relation(term(e, scope)?),
        ExprKind::Internal { name, args } => {
            Literal::Internal(InternalCall { name: name.clone(), args: terms(args, scope)? })
        }
        _ if is_atomic(e) => Literal::Belief(term(e, scope)?),
        _ => {
            return error(
                "expected a belief, `not`, a relation or an internal action in the condition",
                e.span,
            );
        }
    })
}

/// The `|`-joined parts of a disjunction.
fn disjuncts<S>(e: &Expr<S>) -> Vec<&Expr<S>> {
    match &e.kind {
        ExprKind::Binary { op: "|", lhs, rhs, .. } => {
            let mut all = disjuncts(lhs);
            all.extend(disjuncts(rhs));
            all
        }
        _ => vec![e],
    }
}

fn terms<S: Copy>(exprs: &[Expr<S>], scope: &mut Scope<S>) -> PResult<Vec<Term>, S> {
    exprs.iter().map(|e| term(e, scope)).collect()
}

/// An expression as a term: operators become compounds named by the operator.
pub(crate) fn term<S: Copy>(e: &Expr<S>, scope: &mut Scope<S>) -> PResult<Term, S> {
    Ok(match &e.kind {
        ExprKind::Var(name) => scope.var(Some(name), e.span),
        ExprKind::Anon => scope.var(None, e.span),
        ExprKind::Atom(name) | ExprKind::Quoted(name) => Term::Atom(name.clone()),
        ExprKind::Int(i) => Term::Int(*i),
        ExprKind::Float(x) => Term::Float(*x),
        ExprKind::Str(s) => Term::Str(s.clone()),
        ExprKind::Compound { functor, args, .. } => Term::compound(functor, terms(args, scope)?),
        // An internal action inside a term (`not .member(X, L)` as an argument).
        ExprKind::Internal { name, args } => {
            Term::compound(format!(".{name}"), terms(args, scope)?)
        }
        ExprKind::List { items, tail: None } => Term::List(terms(items, scope)?),
        ExprKind::List { items, tail: Some(tail) } => {
            let items = terms(items, scope)?;
            Term::Cons { items, tail: Box::new(term(tail, scope)?) }
        }
        ExprKind::Annotated { term: t, annots } => {
            let t = Box::new(term(t, scope)?);
            Term::Annotated { term: t, annots: terms(annots, scope)? }
        }
        ExprKind::Unary { op, arg } => match (*op, term(arg, scope)?) {
            ("-", Term::Int(i)) if i.checked_neg().is_some() => Term::Int(-i),
            ("-", Term::Float(x)) => Term::Float(-x),
            (op, arg) => Term::compound(op, vec![arg]),
        },
        ExprKind::Binary { op, lhs, rhs, .. } => {
            let lhs = term(lhs, scope)?;
            Term::compound(*op, vec![lhs, term(rhs, scope)?])
        }
        ExprKind::Trigger { op, kind, atom } => Term::trigger(*op, *kind, term(atom, scope)?),
    })
}
