//! A plan body's usual formulas compiled once, at load, for the instantiation every step does:
//! `!count(I + 1)`, `!cnt(I, K + 1)`, `-+counter(C + 1)`. Each argument is a constant, a
//! variable, or integer arithmetic over a variable and a constant, so building the formula is
//! one pass over its parts, with no walk over the term's shape. A context's comparisons of
//! variables and integers (`I < 100000`) and its beliefs of variables and constants
//! (`counter(C)`) are compiled the same way.

use crate::symbol::{Sym, op};
use crate::term::{Args, Term, overwrite};
use crate::unify::{Bindings, deref, int_arithmetic, undo, unify};

/// A formula `functor(parts...)` with at least one part to fill in from the bindings (a
/// formula of constants is used as it is, shared, and has no template).
#[derive(Debug, Clone)]
pub struct Template {
    functor: Sym,
    parts: Box<[Part]>,
}

#[derive(Debug, Clone)]
enum Part {
    Constant(Term),
    Slot(u32),
    Arithmetic { functor: Sym, lhs: Operand, rhs: Operand },
}

#[derive(Debug, Clone, Copy)]
enum Operand {
    Slot(u32),
    Int(i64),
}

impl Template {
    /// `term`'s template, if it is a formula (not an expression) whose arguments are all
    /// simple and one at least is not a constant.
    pub fn compile(term: &Term) -> Option<Template> {
        let Term::Struct(s) = term else { return None };
        if op::is_arithmetic(s.functor) {
            return None;
        }
        let parts: Box<[Part]> = s.args.iter().map(Part::compile).collect::<Option<_>>()?;
        let fills = parts.iter().any(|p| !matches!(p, Part::Constant(_)));
        fills.then_some(Template { functor: s.functor, parts })
    }

    /// The functor.
    pub fn functor(&self) -> Sym {
        self.functor
    }

    /// How many arguments the formula has.
    pub fn arity(&self) -> usize {
        self.parts.len()
    }

    /// The formula's functor and arity.
    pub fn signature(&self) -> (Sym, u32) {
        (self.functor, self.parts.len() as u32)
    }

    /// The arguments instantiated in `env`, each a constant: what the engine's general flat
    /// instantiation (`unify::instantiate_flat_args`) builds for the formula. `None` where it
    /// gives up too: a variable bound to a compound term or unbound, arithmetic over anything
    /// but integers, or with no integer value.
    #[inline]
    pub fn args<V: Values + ?Sized>(&self, env: &V) -> Option<Args> {
        // The usual one or two arguments, written straight into the inline buffer.
        let none = || Term::Int(0);
        match &self.parts[..] {
            [a] => return Some(Args::from_buf_and_len([a.value(env)?, none(), none()], 1)),
            [a, b] => {
                let (a, b) = (a.value(env)?, b.value(env)?);
                return Some(Args::from_buf_and_len([a, b, none()], 2));
            }
            _ => {}
        }
        let mut args = Args::new();
        for part in &self.parts {
            args.push(part.value(env)?);
        }
        Some(args)
    }

    /// The `i`th of [`Template::args`], alone.
    #[inline(always)]
    pub fn arg<V: Values + ?Sized>(&self, i: usize, env: &V) -> Option<Term> {
        self.parts.get(i)?.value(env)
    }

    /// [`Template::args`] written over `args`, the arguments of a formula of the same functor
    /// and arity: true if written, false (`args` as they were) where `args` would give `None`.
    #[inline(always)]
    pub fn rewrite<V: Values + ?Sized>(&self, env: &V, args: &mut [Term]) -> bool {
        match (&self.parts[..], args) {
            // The usual counter, `-+counter(C + 1)`: nothing built, one term written.
            ([part], [arg]) => match part.value(env) {
                Some(value) => {
                    overwrite(arg, value);
                    true
                }
                None => false,
            },
            (parts, args) if parts.len() == args.len() => match self.args(env) {
                Some(new) => {
                    args.clone_from_slice(&new);
                    true
                }
                None => false,
            },
            _ => false,
        }
    }

    /// The one position whose part is not a slot reading its own position, if there is
    /// exactly one: the argument that changes when the formula is built from the arguments
    /// of one of its own functor and arity (`cnt(I, K + 1)` from `cnt(I, K)`, slot `i`
    /// being argument `i`: position 1).
    pub fn lone_change(&self) -> Option<usize> {
        let stays = |(i, part): &(usize, &Part)| matches!(part, Part::Slot(s) if *s as usize == *i);
        let mut changes = self.parts.iter().enumerate().filter(|p| !stays(p));
        let (at, _) = changes.next()?;
        changes.next().is_none().then_some(at)
    }

    /// The integer the part at position `at` adds to the argument at that same position
    /// (`K + 1`, `1 + K`, `K - 1` at `K`'s position), if it is such a sum.
    pub fn step_at(&self, at: usize) -> Option<i64> {
        let Part::Arithmetic { functor, lhs, rhs } = self.parts.get(at)? else { return None };
        let own = |operand: &Operand| matches!(operand, Operand::Slot(s) if *s as usize == at);
        match (*functor, lhs, rhs) {
            (op::ADD, x, Operand::Int(by)) | (op::ADD, Operand::Int(by), x) if own(x) => Some(*by),
            (op::SUB, x, Operand::Int(by)) if own(x) => by.checked_neg(),
            _ => None,
        }
    }

    /// [`Template::args`] read from `args` themselves ([`Values`] for `[Term]`) and written
    /// over them, when only position `at` changes ([`Template::lone_change`]): that one
    /// argument written, nothing built. False, with `args` as they were, where the part at
    /// `at` gives `None`.
    ///
    /// The arguments that stay are not checked to be constants, as [`Template::args`] would
    /// check them: a compound among them was already within the size quota in the formula
    /// rewritten (every formula an intention posts is checked), and the one written, a
    /// constant, can only shrink it. The formula is the one the general path would post.
    #[inline(always)]
    pub fn rewrite_lone(&self, at: usize, args: &mut [Term]) -> bool {
        match self.parts[at].value(&*args) {
            Some(value) => {
                overwrite(&mut args[at], value);
                true
            }
            None => false,
        }
    }
}

/// A comparison of a context (`I < 10`, `K >= N`) between variables and integers, compiled
/// so that two integers are compared without looking at the expression's shape.
#[derive(Debug, Clone)]
pub struct Comparison {
    order: Order,
    lhs: Operand,
    rhs: Operand,
}

/// Which comparison: decided once, at load, rather than by the functor at every check.
#[derive(Debug, Clone, Copy)]
enum Order {
    Less,
    LessOrEqual,
    Greater,
    GreaterOrEqual,
    Equal,
    NotEqual,
}

impl Comparison {
    /// `expr`'s comparison, if it is one (`<`, `=<`, `>`, `>=`, `==`, `\==`) of two operands
    /// that are each a variable or an integer.
    pub fn compile(expr: &Term) -> Option<Comparison> {
        let Term::Struct(s) = expr else { return None };
        let [lhs, rhs] = &s.args[..] else { return None };
        let order = match s.functor {
            op::LT => Order::Less,
            op::LE => Order::LessOrEqual,
            op::GT => Order::Greater,
            op::GE => Order::GreaterOrEqual,
            op::EQ => Order::Equal,
            op::NE => Order::NotEqual,
            _ => return None,
        };
        let (lhs, rhs) = (Operand::compile(lhs)?, Operand::compile(rhs)?);
        Some(Comparison { order, lhs, rhs })
    }

    /// Whether it holds, when both operands are integers in `env` (`None` otherwise: the
    /// general evaluation decides).
    #[inline]
    pub fn holds<V: Values + ?Sized>(&self, env: &V) -> Option<bool> {
        let (x, y) = (self.lhs.int(env)?, self.rhs.int(env)?);
        Some(match self.order {
            Order::Less => x < y,
            Order::LessOrEqual => x <= y,
            Order::Greater => x > y,
            Order::GreaterOrEqual => x >= y,
            Order::Equal => x == y,
            Order::NotEqual => x != y,
        })
    }
}

/// A context's belief literal (`counter(C)`, `fact(K, V)`) compiled: each argument a slot or
/// a constant, so that a candidate belief is matched argument by argument, an unbound slot
/// bound directly, without general unification's walk over the pattern's shape.
#[derive(Debug, Clone)]
pub struct Pattern {
    parts: Box<[PatternArg]>,
}

#[derive(Debug, Clone)]
enum PatternArg {
    Slot(u32),
    Constant(Term),
}

impl Pattern {
    /// `literal`'s pattern, if it is a formula (no annotations, not an expression) whose
    /// arguments are variables and constants, one at least a variable.
    pub fn compile(literal: &Term) -> Option<Pattern> {
        let Term::Struct(s) = literal else { return None };
        if op::is_arithmetic(s.functor) || op::is_relation(s.functor) {
            return None;
        }
        let part = |arg: &Term| match arg {
            Term::Var(v) => Some(PatternArg::Slot(*v)),
            c if c.is_constant() => Some(PatternArg::Constant(c.clone())),
            _ => None,
        };
        let parts: Box<[PatternArg]> = s.args.iter().map(part).collect::<Option<_>>()?;
        parts.iter().any(|p| matches!(p, PatternArg::Slot(_))).then_some(Pattern { parts })
    }

    /// Whether a belief of the pattern's functor and arity, with arguments `args`, matches it,
    /// binding its variables in `env` (recorded in `trail`) as unification would; `env` is left
    /// as it was if not.
    #[inline]
    pub fn matches(&self, args: &[Term], env: &mut Bindings, trail: &mut Vec<u32>) -> bool {
        let mark = trail.len();
        for (part, arg) in self.parts.iter().zip(args) {
            let matched = match part {
                // An unbound slot takes the belief's (ground) argument: what binding it in
                // unification does, without its occurs check, which a ground term passes.
                PatternArg::Slot(slot) if matches!(env.get(*slot as usize), Some(None)) => {
                    env[*slot as usize] = Some(arg.clone());
                    trail.push(*slot);
                    true
                }
                PatternArg::Slot(slot) => unify(&Term::Var(*slot), arg, env, trail),
                PatternArg::Constant(c) => unify(c, arg, env, trail),
            };
            if !matched {
                undo(env, trail, mark);
                return false;
            }
        }
        true
    }
}

impl Part {
    /// The part instantiated in `env`, a constant; see [`Template::args`].
    #[inline(always)]
    fn value<V: Values + ?Sized>(&self, env: &V) -> Option<Term> {
        Some(match self {
            Part::Constant(c) => c.clone(),
            Part::Slot(slot) => match env.value(*slot) {
                Some(c) if c.is_constant() => c.clone(),
                _ => return None,
            },
            Part::Arithmetic { functor, lhs, rhs } => {
                let (x, y) = (lhs.int(env)?, rhs.int(env)?);
                // The usual `I + 1` without the general dispatch (same result).
                match (*functor, x.checked_add(y)) {
                    (op::ADD, Some(sum)) => Term::Int(sum),
                    _ => int_arithmetic(*functor, x, y)?,
                }
            }
        })
    }

    fn compile(arg: &Term) -> Option<Part> {
        Some(match arg {
            Term::Var(v) => Part::Slot(*v),
            Term::Struct(e) if e.args.len() == 2 && op::is_arithmetic(e.functor) => {
                let (lhs, rhs) = (Operand::compile(&e.args[0])?, Operand::compile(&e.args[1])?);
                Part::Arithmetic { functor: e.functor, lhs, rhs }
            }
            c if c.is_constant() => Part::Constant(c.clone()),
            _ => return None,
        })
    }
}

impl Operand {
    fn compile(arg: &Term) -> Option<Operand> {
        match arg {
            Term::Var(v) => Some(Operand::Slot(*v)),
            Term::Int(i) => Some(Operand::Int(*i)),
            _ => None,
        }
    }

    #[inline]
    fn int<V: Values + ?Sized>(self, env: &V) -> Option<i64> {
        match self {
            Operand::Int(i) => Some(i),
            Operand::Slot(slot) => match env.value(slot) {
                Some(Term::Int(i)) => Some(*i),
                _ => None,
            },
        }
    }
}

/// Where a compiled formula or comparison reads its slots: a frame's [`Bindings`], or, for a
/// plan run straight from its event (`crate::shortcut`), the event's arguments, slot `i`
/// being argument `i`.
pub trait Values {
    /// What slot `slot` holds, if it holds anything but an unbound variable.
    fn value(&self, slot: u32) -> Option<&Term>;
}

impl Values for Bindings {
    /// What the slot is bound to, to the end of its chain of bindings.
    #[inline]
    fn value(&self, slot: u32) -> Option<&Term> {
        match self.get(slot as usize) {
            Some(Some(bound)) => Some(deref(bound, self)),
            _ => None,
        }
    }
}

impl Values for [Term] {
    /// The argument, unless it is a variable (a ground event has none).
    #[inline]
    fn value(&self, slot: u32) -> Option<&Term> {
        self.get(slot as usize).filter(|arg| !matches!(arg, Term::Var(_)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbol::Symbols;
    use crate::unify::instantiate_flat_args;

    /// The functor `f` and the atom `a` of the tests' formulas.
    fn f_and_a() -> (Sym, Term) {
        let mut symbols = Symbols::default();
        (symbols.intern("f"), Term::Atom(symbols.intern("a")))
    }

    fn plus(x: Term, y: Term) -> Term {
        Term::structure(op::ADD, vec![x, y])
    }

    fn modulo(x: Term, y: Term) -> Term {
        Term::structure(op::MOD, vec![x, y])
    }

    /// Every template's arguments against the general flat instantiation, in bindings that
    /// make each part simple or not.
    #[test]
    fn a_template_builds_what_flat_instantiation_builds() {
        let ((f, a), var) = (f_and_a(), Term::Var);
        let formulas = [
            Term::structure(f, vec![plus(var(0), Term::Int(1))]),
            Term::structure(f, vec![var(0), plus(var(1), Term::Int(1)), a.clone()]),
            Term::structure(f, vec![modulo(var(1), var(0)), var(2)]),
            Term::structure(f, vec![plus(Term::Int(i64::MAX), var(1))]),
        ];
        let bindings: [Bindings; 6] = [
            vec![Some(Term::Int(3)), Some(Term::Int(4)), Some(a.clone())],
            vec![Some(Term::Int(0)), Some(Term::Int(7)), Some(Term::Float(2.5))],
            vec![Some(var(1)), Some(Term::Int(9)), Some(Term::string("s"))],
            vec![None, Some(Term::Int(1)), Some(a.clone())],
            vec![Some(Term::Float(1.5)), Some(Term::Int(1)), None],
            vec![Some(Term::structure(f, vec![a.clone()])), Some(Term::Int(2)), Some(a)],
        ];
        let mut compared = 0;
        for formula in &formulas {
            let template = Template::compile(formula).expect("simple formulas");
            let Term::Struct(s) = formula else { unreachable!() };
            for env in &bindings {
                let general = instantiate_flat_args(s, env).map(|args| args.expect("fills"));
                assert_eq!(template.args(env), general, "{formula:?} in {env:?}");
                compared += usize::from(general.is_some());
            }
        }
        assert!(compared >= 10, "most cases instantiate: {compared}");
    }

    /// A formula built from its own arguments in place, where one argument changes: what
    /// building it anew gives, the arguments left as they were where that gives nothing.
    #[test]
    fn a_lone_change_written_in_place_gives_what_building_gives() {
        let ((f, a), var) = (f_and_a(), Term::Var);
        let compiled = |args: Vec<Term>| Template::compile(&Term::structure(f, args)).unwrap();
        let lone = [
            (compiled(vec![plus(var(0), Term::Int(1))]), 0),
            (compiled(vec![var(0), plus(var(1), Term::Int(1))]), 1),
            (compiled(vec![modulo(var(1), var(0)), var(1)]), 0),
            (compiled(vec![var(0), a.clone()]), 1),
            (compiled(vec![var(0), var(0)]), 1),
        ];
        let args: [Vec<Term>; 4] = [
            vec![Term::Int(3), Term::Int(4)],
            vec![Term::Int(0), Term::Int(i64::MAX)],
            vec![Term::Float(1.5), a.clone()],
            vec![Term::Int(5), Term::string("s")],
        ];
        let mut written = 0;
        for (template, at) in &lone {
            assert_eq!(template.lone_change(), Some(*at), "{template:?}");
            for before in &args {
                let before = &before[..template.arity()];
                let mut after = before.to_vec();
                let built = template.args(before);
                assert_eq!(template.rewrite_lone(*at, &mut after), built.is_some());
                assert_eq!(after, built.map_or(before.to_vec(), |b| b.to_vec()), "{template:?}");
                written += usize::from(after != before);
            }
        }
        assert!(written >= 6, "most cases write: {written}");
        // None or two changes: built, not written in place.
        assert_eq!(compiled(vec![var(0), var(1)]).lone_change(), None);
        assert_eq!(compiled(vec![var(1), var(0)]).lone_change(), None);
        assert_eq!(compiled(vec![a, plus(var(1), Term::Int(1))]).lone_change(), None);
    }

    /// Every compiled comparison against the general evaluation, wherever it answers.
    #[test]
    fn a_comparison_decides_what_the_general_evaluation_decides() {
        let symbols = Symbols::default();
        let (x, y) = (Term::Var(0), Term::Var(1));
        let functors = [op::LT, op::LE, op::GT, op::GE, op::EQ, op::NE];
        let operands = [(x.clone(), y.clone()), (x.clone(), Term::Int(3)), (Term::Int(3), y)];
        let bindings: [Bindings; 4] = [
            vec![Some(Term::Int(2)), Some(Term::Int(3))],
            vec![Some(Term::Int(3)), Some(Term::Int(3))],
            vec![Some(Term::Var(1)), Some(Term::Int(-7))],
            vec![Some(Term::Float(3.0)), None],
        ];
        let mut decided = 0;
        for functor in functors {
            for (lhs, rhs) in &operands {
                let expr = Term::structure(functor, vec![lhs.clone(), rhs.clone()]);
                let comparison = Comparison::compile(&expr).expect("a comparison");
                for env in &bindings {
                    let general =
                        crate::unify::relation(&expr, &mut env.clone(), &mut Vec::new(), &symbols);
                    match comparison.holds(env) {
                        Some(holds) => {
                            assert_eq!(Some(holds), general, "{expr:?} in {env:?}");
                            decided += 1;
                        }
                        // Only when an operand is not an integer.
                        None => {
                            let int = |t: &Term| matches!(deref(t, env), Term::Int(_));
                            assert!(!(int(lhs) && int(rhs)), "{expr:?} in {env:?}");
                        }
                    }
                }
            }
        }
        assert!(decided >= 40, "most cases are two integers: {decided}");
        let unify = Term::structure(op::UNIFY, vec![Term::Var(0), Term::Int(1)]);
        assert!(Comparison::compile(&unify).is_none(), "`=` binds: not a comparison");
    }

    /// Every compiled pattern against unification with the belief, in bindings where its
    /// variables are unbound, bound, or bound to another variable: the same answer and the
    /// same bindings.
    #[test]
    fn a_pattern_matches_as_unification_does() {
        let mut symbols = Symbols::default();
        let (p, a, f) = (symbols.intern("p"), symbols.intern("a"), symbols.intern("f"));
        let (x, y) = (Term::Var(0), Term::Var(1));
        let atom = Term::Atom(a);
        let compound = Term::structure(f, vec![Term::Int(1)]);
        let p_of = |args: Vec<Term>| Term::structure(p, args);
        let patterns = [
            p_of(vec![x.clone(), atom.clone()]),
            p_of(vec![x.clone(), x.clone()]),
            p_of(vec![x.clone(), y.clone()]),
            p_of(vec![Term::Int(1), y.clone()]),
        ];
        let beliefs = [
            p_of(vec![Term::Int(1), atom.clone()]),
            p_of(vec![Term::Int(2), Term::Int(2)]),
            p_of(vec![compound.clone(), compound.clone()]),
            p_of(vec![Term::Float(1.0), Term::string("s")]),
        ];
        let bindings: [Bindings; 4] = [
            vec![None, None],
            vec![Some(Term::Int(2)), None],
            vec![Some(Term::Var(1)), None],
            vec![None, Some(compound.clone())],
        ];
        let mut matched = 0;
        for pattern in &patterns {
            let compiled = Pattern::compile(pattern).expect("variables and constants");
            for belief in &beliefs {
                let held = crate::belief_base::Belief { term: belief.clone(), annots: [].into() };
                for env in &bindings {
                    let (mut general, mut trail) = (env.clone(), Vec::new());
                    let expected = held.matches(pattern, &mut general, &mut trail);
                    let (mut fast, mut fast_trail) = (env.clone(), Vec::new());
                    let got = compiled.matches(belief.args(), &mut fast, &mut fast_trail);
                    let (fast, general) = ((got, &fast, &fast_trail), (expected, &general, &trail));
                    assert_eq!(fast, general, "{pattern:?} {belief:?} {env:?}");
                    matched += usize::from(got);
                }
            }
        }
        assert!(matched >= 10, "enough cases match: {matched}");
        let ground = p_of(vec![Term::Int(1), atom]);
        assert!(Pattern::compile(&ground).is_none(), "a ground formula is matched as it is");
        assert!(Pattern::compile(&p_of(vec![compound])).is_none());
    }

    #[test]
    fn only_simple_formulas_with_something_to_fill_have_a_template() {
        let mut symbols = Symbols::default();
        let f = symbols.intern("f");
        let nested = Term::structure(f, vec![Term::structure(f, vec![Term::Var(0)])]);
        let constants = Term::structure(f, vec![Term::Int(1)]);
        let float_sum = Term::structure(
            f,
            vec![Term::structure(op::ADD, vec![Term::Var(0), Term::Float(1.0)])],
        );
        let expression = Term::structure(op::ADD, vec![Term::Var(0), Term::Int(1)]);
        for term in [nested, constants, float_sum, expression, Term::Atom(f)] {
            assert!(Template::compile(&term).is_none(), "{term:?}");
        }
    }
}
