//! The plan library, compiled from a strategy's [`syntax::Agent`]: interned, with plans indexed
//! by triggering event (operation, kind, functor, arity), each index entry in source order, and
//! rules indexed by their head's signature. Plan bodies are compiled to a flat list of
//! instructions: `if`, `while` and `for` blocks become jumps, so an intention's place in its
//! plan is one number.

use rustc_hash::FxHashMap as HashMap;
use std::ops::Range;
use std::sync::Arc;

use profeta_syntax::{self as syntax, ActionDecl, GuardDecl, TriggerKind, TriggerOp};

use crate::belief_base::{Signature, signature};
use crate::context::BeliefContext;
use crate::counter::CounterStep;
use crate::shortcut::{Goal, Shortcut};
use crate::symbol::{BySymbol, Symbols};
use crate::template::{Comparison, Pattern, Template};
use crate::term::{ArgKey, Term};

/// The index key of a triggering event.
pub type TriggerKey = (TriggerOp, TriggerKind, Signature);

/// A conjunction of literals, shared (contexts are solved often and never change).
pub type Conjunction = Arc<[Literal]>;

/// A context literal.
#[derive(Debug, Clone)]
pub enum Literal {
    /// A belief that must be held (or a rule's head that must follow).
    Belief(Term),
    /// A belief that must not be held.
    NotBelief(Term),
    /// A relational expression.
    Relation(Term),
    /// A Rust guard, with the variables it receives.
    Guard {
        /// Guard id.
        id: u32,
        /// Variable slots passed to the guard.
        args: Box<[u32]>,
    },
    /// An internal action used as a condition (`.member(X, L)`).
    Internal {
        /// Its name, without the dot.
        name: Arc<str>,
        /// Its arguments.
        args: Box<[Term]>,
    },
    /// `not (..)`.
    Not(Conjunction),
    /// `(.. | ..)`.
    Or(Box<[Conjunction]>),
}

/// One instruction of a compiled plan body.
#[derive(Debug, Clone)]
pub enum Step {
    /// Action `id` with arguments.
    Act {
        /// Action id.
        id: u32,
        /// Arguments.
        args: Box<[Term]>,
    },
    /// `!g`.
    Achieve(Compiled),
    /// `!!g`.
    AchieveNew(Term),
    /// `?b`.
    Test(Term),
    /// `+b` (`last`: `+>b`).
    AddBelief {
        /// The belief.
        belief: Compiled,
        /// Whether it goes after the others.
        last: bool,
    },
    /// `-b`.
    DelBelief(Term),
    /// `-+b`.
    ReplaceBelief(Compiled),
    /// A relation that must hold.
    Check(Term),
    /// An internal action.
    Internal {
        /// Its name, without the dot.
        name: Arc<str>,
        /// Its arguments.
        args: Box<[Term]>,
    },
    /// `if`/`elif`: when the condition has a solution, bind it and go on; else jump to
    /// `otherwise`.
    Branch {
        /// The condition.
        condition: Conjunction,
        /// Where the next branch (or the end of the `if`) starts.
        otherwise: usize,
    },
    /// Go on at instruction `to`.
    Jump(usize),
    /// Enter a loop: keep the bindings as they are now, for every iteration to start from.
    LoopEnter,
    /// A `while` test: back to the loop's bindings, then the condition; with no solution,
    /// jump to `exit`.
    WhileTest {
        /// The condition.
        condition: Conjunction,
        /// The loop's `LoopExit`.
        exit: usize,
    },
    /// A `for`: every solution of the condition, computed once, after the `LoopEnter`.
    ForSolve(Conjunction),
    /// The next solution of the enclosing `for`; with none left, jump to `exit`.
    ForNext {
        /// The loop's `LoopExit`.
        exit: usize,
    },
    /// Leave a loop: the bindings go back to what they were when it was entered.
    LoopExit,
}

/// The formula a step builds (a goal, a belief) as written, and its [`Template`] if it has
/// one.
#[derive(Debug, Clone)]
pub struct Compiled {
    /// The formula.
    pub term: Term,
    /// Its template, for the usual formula of constants, variables and integer arithmetic.
    pub template: Option<Template>,
}

impl Compiled {
    fn new(term: Term) -> Compiled {
        let template = Template::compile(&term);
        Compiled { term, template }
    }
}

/// A plan ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The trigger's operation and kind.
    pub op: TriggerOp,
    /// Belief, achievement or test.
    pub kind: TriggerKind,
    /// The trigger's atomic formula.
    pub trigger: Term,
    /// The annotations the trigger asks of the event (`-!g[error(E)]`).
    pub trigger_annots: Box<[Term]>,
    /// The context, a conjunction.
    pub context: Conjunction,
    /// The body, compiled (shared: an intention holds on to it while it runs a step).
    pub body: Arc<[Step]>,
    /// How many variable slots the plan uses.
    pub vars: u32,
    /// Whether the plan is `@label[atomic]`: its intention runs alone until the plan ends.
    pub atomic: bool,
    /// The plan in AgentSpeak syntax, for traces and messages.
    pub source: String,
    /// When the trigger's arguments are distinct variables and it asks for no annotations
    /// (`+!count(I)`), their slots: a ground event then matches by binding them in order,
    /// without unification.
    pub open_trigger: Option<Box<[u32]>>,
    /// Whether the context is only comparisons (`I < 10 & J != I`, no belief, no rule, no
    /// `=`): it binds nothing, so it is checked in place, without the solver.
    pub plain_context: bool,
    /// Whether the context is beliefs no rule defines and comparisons only (`counter(C) &
    /// C < 10`), which the solver's own loop solves without the general search; set when the
    /// agent is made, since it depends on the rules.
    pub loop_context: bool,
    /// The context's comparisons compiled ([`Comparison`]), one entry per literal: `None` for
    /// a literal that is not a comparison of variables and integers.
    pub comparisons: Box<[Option<Comparison>]>,
    /// The context's belief literals compiled ([`Pattern`]), one entry per literal: `None`
    /// for a literal that is not a belief of variables and constants.
    pub patterns: Box<[Option<Pattern>]>,
    /// The goal of the last step read from the trigger's arguments by position, for a plan
    /// kept on its intention in place of its frame until that step (`agent/deferred.rs`):
    /// set for a plan with a shortcut or a [`Plan::rewrite_then_goal`] one.
    pub(crate) kept_goal: Option<Goal>,
    /// The first plan relevant to the kept goal's event (`+!count(I)` itself for `!count(I +
    /// 1)`, `+!g_8` for `!g_8`), one more than its index: an event the kept goal posts is
    /// tried on it first, without looking its plans up (if it applies, it is the first
    /// candidate that does).
    pub(crate) goal_first: Option<std::num::NonZeroU32>,
    /// The plan compiled to run straight from its event, if it has the shape
    /// (`crate::shortcut`).
    pub(crate) shortcut: Option<Shortcut>,
    /// The context compiled, when it is one belief the plan binds, then comparisons
    /// (`crate::context`); set with `loop_context`.
    pub(crate) belief_context: Option<BeliefContext>,
    /// Whether the body is a `-+b` with a template, then one goal over the trigger's
    /// variables (`-+counter(C + 1); !churn`), the trigger distinct variables: once the first
    /// step is made, the plan can be kept on the intention in place of the frame
    /// (`agent/deferred.rs`).
    pub(crate) rewrite_then_goal: bool,
    /// The plan compiled to make its first step straight from its event, if it is a counter
    /// loop (`crate::counter`); set with `belief_context`.
    pub(crate) counter: Option<CounterStep>,
}

/// A rule ready to use.
#[derive(Debug, Clone)]
pub struct Rule {
    /// The head.
    pub head: Term,
    /// The body.
    pub body: Conjunction,
    /// How many variable slots the rule uses.
    pub vars: u32,
}

/// The plans relevant to one triggering event, in source order: all of them, and the same
/// split by the trigger's first argument, so that selection for `+!h(42)` tries only the
/// plans for `+!h(42)` and those whose first argument is open (`+!h(X)`), not every `+!h`.
/// Each list is a range of [`Program`]'s `lists`.
#[derive(Debug, Clone, Default)]
struct Relevant {
    all: Range<usize>,
    by_first: HashMap<ArgKey, Range<usize>>,
    open: Range<usize>,
}

impl Relevant {
    /// The lists for `ids` (in source order), appended to `lists`.
    fn new(plans: &[Plan], ids: &[u32], lists: &mut Vec<u32>) -> Relevant {
        let mut append = |ids: &[u32]| {
            let start = lists.len();
            lists.extend_from_slice(ids);
            start..lists.len()
        };
        let all = append(ids);
        let key = |id: &u32| plans[*id as usize].trigger.args().first().and_then(ArgKey::of);
        let open: Vec<u32> = ids.iter().copied().filter(|id| key(id).is_none()).collect();
        let open = append(&open);
        // Keys in the order their first plan appears, so the lists are laid out the same
        // way every time (the maps themselves are only looked up).
        let (mut order, mut same): (Vec<ArgKey>, HashMap<ArgKey, Vec<u32>>) = Default::default();
        for id in ids {
            let Some(k) = key(id) else { continue };
            let plans = same.entry(k).or_default();
            if plans.is_empty() {
                order.push(k);
            }
            plans.push(*id);
        }
        let by_first = order.into_iter().map(|k| (k, append(&same[&k]))).collect();
        Relevant { all, by_first, open }
    }
}

/// The plans to try for an event, in source order: two sorted lists (ranges of the program's
/// `lists`) merged. Read with [`Candidates::next`], which borrows the program only for the
/// moment, so the caller may use the agent between two plans.
#[derive(Debug, Clone)]
pub struct Candidates {
    keyed: Range<usize>,
    open: Range<usize>,
}

impl Candidates {
    /// The next plan to try.
    #[inline]
    pub fn next(&mut self, program: &Program) -> Option<u32> {
        let lists = &program.lists;
        let a = self.keyed.clone().next().map(|i| lists[i]);
        let b = self.open.clone().next().map(|i| lists[i]);
        match (a, b) {
            (Some(x), Some(y)) if y < x => {
                self.open.start += 1;
                Some(y)
            }
            (Some(x), _) => {
                self.keyed.start += 1;
                Some(x)
            }
            (None, Some(y)) => {
                self.open.start += 1;
                Some(y)
            }
            (None, None) => None,
        }
    }
}

/// A compiled agent program.
#[derive(Debug, Clone, Default)]
pub struct Program {
    /// Plans in source order.
    pub plans: Vec<Plan>,
    /// The relevant plans by trigger: by the trigger's functor, then the whole key.
    index: BySymbol<TriggerKey, Relevant>,
    /// Rules by head signature, each list in source order.
    rules: HashMap<Signature, Vec<Rule>>,
    /// The action table.
    pub actions: Vec<ActionDecl>,
    /// The guard table.
    pub guards: Vec<GuardDecl>,
    /// Initial beliefs.
    pub beliefs: Vec<Term>,
    /// Initial goals.
    pub goals: Vec<Term>,
    /// Whether any plan is atomic (when none is, no cycle looks for one running).
    pub has_atomic: bool,
    /// Whether any plan has a shortcut (when none has, no cycle tries one).
    pub(crate) has_shortcuts: bool,
    /// Whether any plan has a counter step (`crate::counter`).
    pub(crate) has_counters: bool,
    /// Every list of relevant plans (see `Relevant`), one after the other.
    lists: Vec<u32>,
}

impl Program {
    /// Compiles a validated agent (call [`syntax::Agent::validate`] first).
    pub fn compile(agent: &syntax::Agent, symbols: &mut Symbols) -> Program {
        let mut program = Program {
            actions: agent.actions.clone(),
            guards: agent.guards.clone(),
            ..Program::default()
        };
        let mut compiler = Compiler { symbols };
        program.beliefs = agent.beliefs.iter().map(|t| compiler.term(t)).collect();
        program.goals = agent.goals.iter().map(|t| compiler.term(t)).collect();
        for rule in &agent.rules {
            let head = compiler.term(&rule.head);
            let sig = signature(&head).expect("validated");
            let body = compiler.conjunction(&rule.body);
            let vars = rule.var_names.len() as u32;
            program.rules.entry(sig).or_default().push(Rule { head, body, vars });
        }
        let mut by_key: HashMap<TriggerKey, Vec<u32>> = HashMap::default();
        for plan in &agent.plans {
            let compiled = compiler.plan(plan, agent);
            let key =
                (compiled.op, compiled.kind, signature(&compiled.trigger).expect("validated"));
            by_key.entry(key).or_default().push(program.plans.len() as u32);
            program.has_atomic |= compiled.atomic;
            program.has_shortcuts |= compiled.shortcut.is_some();
            program.plans.push(compiled);
        }
        // Keys in the order their first plan appears, so `lists` is laid out the same way
        // on every run (the index itself is only looked up).
        let mut keys: Vec<(u32, TriggerKey)> =
            by_key.iter().map(|(key, ids)| (ids[0], *key)).collect();
        keys.sort_unstable_by_key(|(first, _)| *first);
        for (_, key) in keys {
            let relevant = Relevant::new(&program.plans, &by_key[&key], &mut program.lists);
            program.index.insert(key.2.0, key, relevant);
        }
        for id in 0..program.plans.len() {
            program.plans[id].goal_first = program.goal_first(id);
        }
        program
    }

    /// What [`Plan::goal_first`] says for plan `id`: the first candidate for a goal of
    /// constants (`!h(5)` among `+!h(0)` .. `+!h(999)`: `+!h(5)`); for a goal built from the
    /// event, the first relevant plan when none is keyed by a constant first argument (else
    /// which comes first depends on the argument).
    fn goal_first(&self, id: usize) -> Option<std::num::NonZeroU32> {
        let goal = self.plans[id].kept_goal.as_ref()?;
        let key = (TriggerOp::Add, TriggerKind::Achieve, (goal.functor(), goal.arity() as u32));
        let first = match goal {
            Goal::Constant { args, .. } => self.candidates(&key, args.first()).next(self)?,
            _ => {
                let relevant = self.relevant_of(&key)?;
                if !relevant.by_first.is_empty() {
                    return None;
                }
                *self.lists.get(relevant.all.start)?
            }
        };
        std::num::NonZeroU32::new(first + 1)
    }

    /// Takes the kept goal from every plan `forget` names, and with it the shortcut, the
    /// counter step and [`Plan::rewrite_then_goal`] that rely on it.
    pub(crate) fn forget_kept_goals(&mut self, forget: impl Fn(usize) -> bool) {
        for (id, plan) in self.plans.iter_mut().enumerate() {
            if plan.kept_goal.is_some() && forget(id) {
                (plan.kept_goal, plan.shortcut, plan.counter) = (None, None, None);
                (plan.rewrite_then_goal, plan.goal_first) = (false, None);
            }
        }
        self.has_shortcuts = self.plans.iter().any(|plan| plan.shortcut.is_some());
        self.has_counters = self.plans.iter().any(|plan| plan.counter.is_some());
    }

    /// The plans relevant to an event, in source order.
    pub fn relevant(&self, key: &TriggerKey) -> &[u32] {
        self.relevant_of(key).map_or(&[], |r| &self.lists[r.all.clone()])
    }

    /// Whether any plan reacts to a belief of signature `sig` being added or removed.
    pub fn reacts_to_belief(&self, sig: Signature) -> bool {
        let relevant = |op| !self.relevant(&(op, TriggerKind::Belief, sig)).is_empty();
        relevant(TriggerOp::Add) || relevant(TriggerOp::Del)
    }

    /// The relevant plans that could unify with an event whose atom has `first` as its first
    /// argument (in source order): all of them unless it is a constant.
    #[inline(always)]
    pub fn candidates(&self, key: &TriggerKey, first: Option<&Term>) -> Candidates {
        let Some(relevant) = self.relevant_of(key) else {
            return Candidates { keyed: 0..0, open: 0..0 };
        };
        // With no plan keyed by a constant first argument, every relevant plan is open.
        let first = first.filter(|_| !relevant.by_first.is_empty());
        match first.and_then(ArgKey::of) {
            Some(arg) => {
                let keyed = relevant.by_first.get(&arg).cloned().unwrap_or(0..0);
                Candidates { keyed, open: relevant.open.clone() }
            }
            None => Candidates { keyed: relevant.all.clone(), open: 0..0 },
        }
    }

    fn relevant_of(&self, key: &TriggerKey) -> Option<&Relevant> {
        self.index.get(key.2.0, key)
    }

    /// The rules whose head has signature `sig`, in source order.
    pub fn rules(&self, sig: Signature) -> &[Rule] {
        // Most programs have none: no need to hash.
        if self.rules.is_empty() {
            return &[];
        }
        self.rules.get(&sig).map_or(&[], Vec::as_slice)
    }
}

/// Whether `plan` is what [`Plan::rewrite_then_goal`] says.
fn rewrite_then_goal(plan: &Plan) -> bool {
    let [Step::ReplaceBelief(belief), Step::Achieve(goal)] = &plan.body[..] else { return false };
    let Some(slots) = &plan.open_trigger else { return false };
    let mut over_trigger = true;
    goal.term.map_vars(&mut |v| {
        over_trigger &= slots.contains(&v);
        Term::Var(v)
    });
    !plan.atomic && belief.template.is_some() && over_trigger && plan.kept_goal.is_some()
}

/// The slots of `trigger`'s arguments, if each is a variable of its own.
fn open_slots(trigger: &Term) -> Option<Box<[u32]>> {
    let mut slots = Vec::new();
    for arg in trigger.args() {
        match arg {
            Term::Var(v) if !slots.contains(v) => slots.push(*v),
            _ => return None,
        }
    }
    Some(slots.into())
}

/// Whether `literal` is a comparison, which binds nothing (`=` binds, so it is not one).
fn is_comparison(literal: &Literal) -> bool {
    use crate::symbol::op;
    let Literal::Relation(Term::Struct(s)) = literal else { return false };
    s.args.len() == 2 && op::is_comparison(s.functor)
}

/// Interns and compiles one program's parts.
struct Compiler<'a> {
    symbols: &'a mut Symbols,
}

impl Compiler<'_> {
    fn term(&mut self, term: &syntax::Term) -> Term {
        Term::from_syntax(term, self.symbols)
    }

    fn terms(&mut self, terms: &[syntax::Term]) -> Box<[Term]> {
        terms.iter().map(|t| self.term(t)).collect()
    }

    fn conjunction(&mut self, literals: &[syntax::Literal]) -> Conjunction {
        literals.iter().map(|l| self.literal(l)).collect()
    }

    fn literal(&mut self, literal: &syntax::Literal) -> Literal {
        match literal {
            syntax::Literal::Belief(t) => Literal::Belief(self.term(t)),
            syntax::Literal::NotBelief(t) => Literal::NotBelief(self.term(t)),
            syntax::Literal::Relation(t) => Literal::Relation(self.term(t)),
            syntax::Literal::Guard { guard, args } => {
                Literal::Guard { id: *guard, args: args.clone().into() }
            }
            syntax::Literal::Internal(call) => {
                Literal::Internal { name: call.name.as_str().into(), args: self.terms(&call.args) }
            }
            syntax::Literal::Not(literals) => Literal::Not(self.conjunction(literals)),
            syntax::Literal::Or(alternatives) => {
                Literal::Or(alternatives.iter().map(|c| self.conjunction(c)).collect())
            }
        }
    }

    fn plan(&mut self, plan: &syntax::Plan, agent: &syntax::Agent) -> Plan {
        let mut body = Vec::new();
        self.body(&plan.body, &mut body);
        let atomic = plan.annots.iter().any(|a| *a == syntax::Term::Atom("atomic".into()));
        let trigger = self.term(&plan.trigger.atom);
        let (trigger, trigger_annots) = trigger.split_annots();
        let (trigger, trigger_annots): (Term, Box<[Term]>) =
            (trigger.clone(), trigger_annots.into());
        let context = self.conjunction(&plan.context);
        let plain_context = context.iter().all(is_comparison);
        let compiled = |literal: &Literal| match literal {
            Literal::Relation(e) => Comparison::compile(e),
            _ => None,
        };
        let comparisons = context.iter().map(compiled).collect();
        let pattern = |literal: &Literal| match literal {
            Literal::Belief(t) => Pattern::compile(t),
            _ => None,
        };
        let patterns = context.iter().map(pattern).collect();
        let mut compiled = Plan {
            open_trigger: open_slots(&trigger).filter(|_| trigger_annots.is_empty()),
            plain_context,
            loop_context: false,
            comparisons,
            patterns,
            op: plan.trigger.op,
            kind: plan.trigger.kind,
            trigger,
            trigger_annots,
            context,
            body: body.into(),
            vars: plan.var_names.len() as u32,
            atomic,
            source: plan.to_source(agent),
            kept_goal: None,
            goal_first: None,
            shortcut: None,
            belief_context: None,
            rewrite_then_goal: false,
            counter: None,
        };
        compiled.kept_goal = Goal::of_last_step(&compiled);
        compiled.shortcut = Shortcut::compile(&compiled);
        compiled.rewrite_then_goal = rewrite_then_goal(&compiled);
        if compiled.shortcut.is_none() && !compiled.rewrite_then_goal {
            compiled.kept_goal = None;
        }
        compiled
    }

    /// Appends `steps` to `out`, blocks as jumps.
    fn body(&mut self, steps: &[syntax::Step], out: &mut Vec<Step>) {
        for step in steps {
            self.step(step, out);
        }
    }

    fn step(&mut self, step: &syntax::Step, out: &mut Vec<Step>) {
        let simple = match step {
            syntax::Step::Act { action, args } => Step::Act { id: *action, args: self.terms(args) },
            syntax::Step::Achieve(t) => Step::Achieve(Compiled::new(self.term(t))),
            syntax::Step::AchieveNew(t) => Step::AchieveNew(self.term(t)),
            syntax::Step::Test(t) => Step::Test(self.term(t)),
            syntax::Step::AddBelief(t) => {
                Step::AddBelief { belief: Compiled::new(self.term(t)), last: false }
            }
            syntax::Step::AddBeliefLast(t) => {
                Step::AddBelief { belief: Compiled::new(self.term(t)), last: true }
            }
            syntax::Step::DelBelief(t) => Step::DelBelief(self.term(t)),
            syntax::Step::ReplaceBelief(t) => Step::ReplaceBelief(Compiled::new(self.term(t))),
            syntax::Step::Check(t) => Step::Check(self.term(t)),
            syntax::Step::Internal(call) => {
                Step::Internal { name: call.name.as_str().into(), args: self.terms(&call.args) }
            }
            syntax::Step::If { branches, otherwise } => {
                return self.if_block(branches, otherwise, out);
            }
            syntax::Step::While(branch) => {
                out.push(Step::LoopEnter);
                let test = out.len();
                let condition = self.conjunction(&branch.condition);
                out.push(Step::WhileTest { condition, exit: usize::MAX });
                self.body(&branch.body, out);
                out.push(Step::Jump(test));
                let exit = out.len();
                if let Step::WhileTest { exit: e, .. } = &mut out[test] {
                    *e = exit;
                }
                out.push(Step::LoopExit);
                return;
            }
            syntax::Step::For(branch) => {
                out.push(Step::LoopEnter);
                out.push(Step::ForSolve(self.conjunction(&branch.condition)));
                let next = out.len();
                out.push(Step::ForNext { exit: usize::MAX });
                self.body(&branch.body, out);
                out.push(Step::Jump(next));
                let exit = out.len();
                out[next] = Step::ForNext { exit };
                out.push(Step::LoopExit);
                return;
            }
        };
        out.push(simple);
    }

    fn if_block(
        &mut self,
        branches: &[syntax::Branch],
        otherwise: &[syntax::Step],
        out: &mut Vec<Step>,
    ) {
        let mut to_end = Vec::new();
        for branch in branches {
            let test = out.len();
            let condition = self.conjunction(&branch.condition);
            out.push(Step::Branch { condition, otherwise: usize::MAX });
            self.body(&branch.body, out);
            to_end.push(out.len());
            out.push(Step::Jump(usize::MAX));
            let next = out.len();
            if let Step::Branch { otherwise, .. } = &mut out[test] {
                *otherwise = next;
            }
        }
        self.body(otherwise, out);
        let end = out.len();
        for jump in to_end {
            out[jump] = Step::Jump(end);
        }
    }
}
