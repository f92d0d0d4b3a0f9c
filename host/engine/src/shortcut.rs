//! Plans that can run straight from their event: a trigger of distinct variables and
//! constants, a context of integer comparisons over the trigger's variables, and a body of one
//! goal built from them (`+!count(I) : I < N <- !count(I + 1).`, `+!g_7 <- !g_8.`). Selecting
//! such a plan and running its one step binds nothing that outlives the step, so the cycle
//! can check the context and build the next goal from the event's own arguments: when the
//! plan's intention runs next, the event becomes the goal's event in place
//! (`Agent::handle_by_shortcut`); when it waits its turn, the goal is kept on it instead of
//! a frame (`agent/deferred.rs`). No bindings, no frame pushed and popped.
//!
//! Everything here is compiled with the plan's variables renumbered to the positions of the
//! trigger's arguments, and read from the event's arguments through [`Values`](crate::template::Values) for `[Term]`.

use crate::program::{Literal, Plan, Step};
use crate::symbol::{Sym, op};
use crate::template::{Comparison, Template};
use crate::term::{Args, Formula, Term};
use crate::unify::Bindings;

/// A plan's shortcut; see the module documentation.
#[derive(Debug, Clone)]
pub(crate) struct Shortcut {
    trigger: Trigger,
    /// The context, every literal a comparison.
    comparisons: Box<[Comparison]>,
}

/// A trigger of distinct variables and constants, matched against a ground event's
/// arguments without unification.
#[derive(Debug, Clone)]
pub(crate) struct Trigger {
    /// One per trigger argument.
    args: Box<[TriggerArg]>,
    /// Whether any of them is a constant (when none is, every event matches).
    constants: bool,
}

#[derive(Debug, Clone)]
enum TriggerArg {
    /// A variable seen nowhere else in the trigger, the plan's slot given: any argument
    /// matches.
    Open(u32),
    /// A constant: the argument must be the same.
    Constant(Term),
}

/// A goal a plan posts, built from values read by position (`template::Values`).
#[derive(Debug, Clone)]
pub(crate) enum Goal {
    /// The trigger's own arguments with the integer at `at` increased by `by`
    /// ([`Template::step_at`]): what a loop posts most (`!count(I + 1)` for `+!count(I)`,
    /// `!cnt(I, K + 1)` for `+!cnt(I, K)`), written with one addition.
    Step { functor: Sym, arity: usize, at: usize, by: i64 },
    /// A formula with arguments to fill in; `lone` is the one argument that changes when
    /// the goal is built from the trigger's own arguments, if only one does
    /// ([`Template::lone_change`]).
    Template { template: Template, lone: Option<usize> },
    /// A formula of constants.
    Constant { functor: Sym, args: Args },
}

impl Shortcut {
    /// `plan`'s shortcut, if it has the shape (its goal is the plan's
    /// [`kept_goal`](Plan::kept_goal), compiled first).
    pub(crate) fn compile(plan: &Plan) -> Option<Shortcut> {
        if plan.atomic || !plan.plain_context || plan.kept_goal.is_none() {
            return None;
        }
        let (trigger, position) = Trigger::compile(plan)?;
        let comparisons = (plan.context.iter())
            .map(|literal| match literal {
                Literal::Relation(expr) => Comparison::compile(&renamed(expr, &position)?),
                _ => None,
            })
            .collect::<Option<_>>()?;
        let [Step::Achieve(_)] = &plan.body[..] else { return None };
        Some(Shortcut { trigger, comparisons })
    }

    /// Whether the plan applies to an event with arguments `args` (its functor and arity are
    /// the trigger's): `None` when that takes more than comparing constants and integers
    /// (an argument that is a variable, a number of the other kind, a comparison of
    /// anything but integers), which the general selection decides.
    #[inline(always)]
    pub(crate) fn applies(&self, args: &[Term]) -> Option<bool> {
        if !self.trigger.matches(args)? {
            return Some(false);
        }
        for comparison in &self.comparisons {
            if !comparison.holds(args)? {
                return Some(false);
            }
        }
        Some(true)
    }

    /// Binds the trigger's variables to the event's arguments `args` in `env` (the plan's
    /// bindings, all unbound): what unifying the trigger with a ground event binds.
    #[inline]
    pub(crate) fn bind(&self, args: &[Term], env: &mut Bindings) {
        self.trigger.bind(args, env)
    }
}

impl Trigger {
    /// `plan`'s trigger, if it is distinct variables and constants and asks for no
    /// annotations; and where each of the plan's variables is among its arguments.
    pub(crate) fn compile(plan: &Plan) -> Option<(Trigger, Vec<Option<u32>>)> {
        if !plan.trigger_annots.is_empty() {
            return None;
        }
        let mut position: Vec<Option<u32>> = vec![None; plan.vars as usize];
        let mut args = Vec::new();
        for (i, arg) in plan.trigger.args().iter().enumerate() {
            args.push(match arg {
                Term::Var(v) if position.get(*v as usize) == Some(&None) => {
                    position[*v as usize] = Some(i as u32);
                    TriggerArg::Open(*v)
                }
                c if c.is_constant() => TriggerArg::Constant(c.clone()),
                _ => return None,
            });
        }
        let constants = args.iter().any(|arg| matches!(arg, TriggerArg::Constant(_)));
        Some((Trigger { args: args.into(), constants }, position))
    }

    /// Whether an event with arguments `args` (of the trigger's functor and arity) matches:
    /// `None` when comparing constants does not decide it (a variable, a number of the
    /// other kind).
    #[inline(always)]
    pub(crate) fn matches(&self, args: &[Term]) -> Option<bool> {
        if !self.constants {
            return Some(true);
        }
        for (wanted, arg) in self.args.iter().zip(args) {
            let TriggerArg::Constant(c) = wanted else { continue };
            if !same_constant(c, arg)? {
                return Some(false);
            }
        }
        Some(true)
    }

    /// Binds the trigger's variables to the event's arguments `args` in `env`.
    #[inline]
    pub(crate) fn bind(&self, args: &[Term], env: &mut Bindings) {
        for (wanted, arg) in self.args.iter().zip(args) {
            if let TriggerArg::Open(slot) = wanted {
                env[*slot as usize] = Some(arg.clone());
            }
        }
    }
}

impl Goal {
    /// The goal `term` with the plan's variables read at `position`, if it is a formula of
    /// constants and of variables that all have one, or a template of them.
    pub(crate) fn compile(term: &Term, position: &[Option<u32>]) -> Option<Goal> {
        let goal = renamed(term, position)?;
        Some(match &goal {
            Term::Atom(functor) => Goal::Constant { functor: *functor, args: Args::new() },
            Term::Struct(s) if !op::is_arithmetic(s.functor) => match Template::compile(&goal) {
                Some(template) => Goal::Template { template, lone: None },
                None if s.args.iter().all(Term::is_constant) => {
                    Goal::Constant { functor: s.functor, args: s.args.clone() }
                }
                None => return None,
            },
            _ => return None,
        })
    }

    /// The goal of `plan`'s last step with its variables read from the trigger's arguments
    /// by position, if the trigger is distinct variables and constants and the goal reads
    /// no other variable: what the plan posts from its event alone ([`Plan::kept_goal`]).
    pub(crate) fn of_last_step(plan: &Plan) -> Option<Goal> {
        let (_, position) = Trigger::compile(plan)?;
        let Some(Step::Achieve(goal)) = plan.body.last() else { return None };
        let mut goal = Goal::compile(&goal.term, &position)?;
        if let Goal::Template { template, lone } = &mut goal
            && template.arity() == plan.trigger.args().len()
        {
            *lone = template.lone_change();
            if let Some(at) = *lone
                && let Some(by) = template.step_at(at)
            {
                let (functor, arity) = (template.functor(), template.arity());
                goal = Goal::Step { functor, arity, at, by };
            }
        }
        Some(goal)
    }

    /// How many arguments the goal has.
    #[inline]
    pub(crate) fn arity(&self) -> usize {
        match self {
            Goal::Template { template, .. } => template.arity(),
            Goal::Step { arity, .. } => *arity,
            Goal::Constant { args, .. } => args.len(),
        }
    }

    /// Turns `atom`, the formula of the event the plan was selected for, into the goal, its
    /// values read from the event's own arguments, and written over them where only one
    /// changes (`cnt(I, K)` to `cnt(I, K + 1)`: one argument written, nothing built). False,
    /// with `atom` as it was, where the general instantiation would not give a formula of
    /// constants either.
    #[inline(always)]
    pub(crate) fn rewrite(&self, atom: &mut Formula) -> bool {
        let args = match self {
            // An integer argument that overflows, or is none, leaves the general path to say.
            Goal::Step { functor, at, by, .. } => {
                let Some(Term::Int(k)) = atom.args.get_mut(*at) else { return false };
                let Some(next) = k.checked_add(*by) else { return false };
                *k = next;
                atom.functor = *functor;
                return true;
            }
            Goal::Template { template, lone: Some(at) } if template.arity() == atom.args.len() => {
                if !template.rewrite_lone(*at, &mut atom.args) {
                    return false;
                }
                atom.functor = template.functor();
                return true;
            }
            Goal::Template { template, .. } => match template.args(&atom.args[..]) {
                Some(args) => args,
                None => return false,
            },
            // The usual `!churn` after `!churn`: nothing to write but the functor.
            Goal::Constant { functor, args } if args.is_empty() && atom.args.is_empty() => {
                atom.functor = *functor;
                return true;
            }
            Goal::Constant { args, .. } => crate::term::copy_args(args),
        };
        atom.functor = self.functor();
        crate::term::discard(std::mem::replace(&mut atom.args, args));
        true
    }

    /// The goal's functor.
    pub(crate) fn functor(&self) -> Sym {
        match self {
            Goal::Template { template, .. } => template.functor(),
            Goal::Step { functor, .. } => *functor,
            Goal::Constant { functor, .. } => *functor,
        }
    }
}

/// Whether `arg` is the constant `wanted`, as far as comparing them decides it: the same
/// constant, down to the sign of a zero (a trigger as it stands is then the event's own
/// formula, which a kept plan shows and a tail call passes back), or two integers or two atoms
/// that differ. `None` for anything else (a number of the other kind, a variable), which
/// unification decides.
#[inline(always)]
pub(crate) fn same_constant(wanted: &Term, arg: &Term) -> Option<bool> {
    let same = match (wanted, arg) {
        (Term::Float(x), Term::Float(y)) => x == y && x.to_bits() == y.to_bits(),
        _ => wanted == arg,
    };
    match (wanted, arg) {
        _ if same => Some(true),
        (Term::Int(_), Term::Int(_)) | (Term::Atom(_), Term::Atom(_)) => Some(false),
        _ => None,
    }
}

/// `term` with each variable `v` renamed `position[v]`, if every one of them has a position.
pub(crate) fn renamed(term: &Term, position: &[Option<u32>]) -> Option<Term> {
    let mut all = true;
    let term = term.map_vars(&mut |v| match position.get(v as usize) {
        Some(Some(i)) => Term::Var(*i),
        _ => {
            all = false;
            Term::Var(v)
        }
    });
    all.then_some(term)
}

#[cfg(test)]
mod tests {
    #[test]
    fn only_a_plan_of_one_goal_over_its_triggers_variables_has_a_shortcut() {
        let source = r#"
            +!count(I) : I < 10 <- !count(I + 1).
            +!g(1, X) <- !g(2, X).
            +!g_1 <- !g_2.
            +!h(X, Y) : X >= Y <- !h(Y, X).
            +!count(I) : t0(T) <- !count(I).
            +!same(X, X) <- !g(X).
            +!free(X) <- !g(Y).
            +!two(X) <- !g(X); !g(X).
            +!act(X) <- .print(X).
            +!annotated(X)[source(self)] <- !g(X).
            @a[atomic] +!atomic(X) <- !g(X).
            +!nested(X) <- !g(f(X)).
        "#;
        let (yes, no) = (true, false);
        let compiled = crate::plans_having(source, |plan| plan.shortcut.is_some());
        assert_eq!(compiled, [yes, yes, yes, yes, no, no, no, no, no, no, no, no]);
    }

    /// A loop's step goal (`!cnt(I, K + 1)` for `+!cnt(I, K)`) is written as one addition,
    /// and gives what building the goal from its template gives; an integer that overflows
    /// or a float gives nothing, for the general path to decide.
    #[test]
    fn a_step_goal_writes_what_its_template_builds() {
        use super::Goal;
        use crate::term::{Formula, Term};
        let source = r#"
            +!cnt(I, K) : K < 10 <- !cnt(I, K + 1).
            +!down(K, I) <- !down(K - 2, I).
            +!up(K) <- !other(3 + K).
            +!swap(I, K) <- !swap(K + 1, I).
        "#;
        let steps = crate::plans_having(source, |plan| match &plan.kept_goal {
            Some(Goal::Step { at, by, .. }) => Some((*at, *by)),
            _ => None,
        });
        assert_eq!(steps, [Some((1, 1)), Some((0, -2)), Some((0, 3)), None]);
        let templates = crate::plans_having(source, |plan| {
            let goal = plan.kept_goal.clone().expect("a shortcut plan");
            let template = match &plan.body[0] {
                crate::program::Step::Achieve(goal) => goal.template.clone(),
                _ => None,
            };
            (goal, template.expect("a template"))
        });
        for (goal, template) in templates.iter().take(3) {
            let Goal::Step { at, by, .. } = goal else { unreachable!("checked above") };
            let mut over = [Term::Int(0), Term::Int(0)];
            over[*at] = Term::Int(if *by > 0 { i64::MAX } else { i64::MIN });
            for (args, fits) in [([Term::Int(4), Term::Int(7)], true), (over, false)] {
                let args = &args[..template.arity()];
                let mut atom = Formula { functor: template.functor(), args: args.into() };
                let written = goal.rewrite(&mut atom);
                // The plan's own template reads its slots from bindings: the trigger's
                // variables are its first slots, in order, here.
                let bindings: crate::unify::Bindings = args.iter().cloned().map(Some).collect();
                match written {
                    true => assert_eq!(Some(atom.args), template.args(&bindings), "{goal:?}"),
                    false => assert_eq!(&atom.args[..], args, "{goal:?}: left as it was"),
                }
                assert_eq!(written, fits, "{goal:?} on {args:?}: written unless it overflows");
            }
            let floats = [Term::Float(1.5), Term::Float(2.5)];
            let args = floats[..template.arity()].into();
            let mut atom = Formula { functor: template.functor(), args };
            assert!(!goal.rewrite(&mut atom), "{goal:?} on floats");
        }
    }
}
