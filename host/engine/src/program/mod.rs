//! The plan library, compiled once when the agent is made: every plan's trigger, context and
//! body, and every rule, in the instruction set of [`code`]; plans indexed by triggering event
//! (operation, kind, functor, arity, then the trigger's first argument), each list in source
//! order; rules by their head's signature.

pub mod code;
pub(crate) mod compile;

use rustc_hash::FxHashMap as HashMap;
use std::ops::Range;

use profeta_syntax::{self as syntax, ActionDecl, GuardDecl, TriggerKind, TriggerOp};

use crate::belief_base::Signature;
use crate::symbol::{BySymbol, Symbols};
use crate::term::{ArgKey, Term};
pub use code::{ArgMatch, Body, Ia, Op, Operand, Query, Step, Template};

/// The index key of a triggering event.
pub type TriggerKey = (TriggerOp, TriggerKind, Signature);

/// A plan ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The trigger's operation and kind.
    pub op: TriggerOp,
    /// Belief, achievement or test.
    pub kind: TriggerKind,
    /// The trigger's atomic formula.
    pub trigger: Term,
    /// How each of the trigger's arguments matches the event's.
    pub head: Box<[ArgMatch]>,
    /// The annotations the trigger asks of the event (`-!g[error(E)]`).
    pub trigger_annots: Box<[Term]>,
    /// The context's block of logic code, if it has one.
    pub context: Option<u32>,
    /// The body.
    pub body: Body,
    /// How many variable slots the plan uses.
    pub vars: u32,
    /// Whether the plan is `@label[atomic]`: its intention runs alone until the plan ends.
    pub atomic: bool,
    /// The plan in AgentSpeak syntax, for traces and messages.
    pub source: String,
}

/// A rule ready to use.
#[derive(Debug, Clone)]
pub struct Rule {
    /// The head.
    pub head: Term,
    /// The body's block of logic code.
    pub body: u32,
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
    /// Rules in source order.
    pub rules: Vec<Rule>,
    /// Every block of logic code: contexts, conditions, rule bodies, queries.
    pub code: Vec<Op>,
    /// The relevant plans by trigger: by the trigger's functor, then the whole key.
    index: BySymbol<TriggerKey, Relevant>,
    /// Rule numbers by head signature, each list in source order.
    rules_by_head: HashMap<Signature, Vec<u32>>,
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
    /// Every list of relevant plans (see `Relevant`), one after the other.
    lists: Vec<u32>,
}

impl Program {
    /// Compiles a validated agent (call [`syntax::Agent::validate`] first).
    pub fn compile(agent: &syntax::Agent, symbols: &mut Symbols) -> Program {
        let mut program = compile::compile(agent, symbols);
        let mut by_key: HashMap<TriggerKey, Vec<u32>> = HashMap::default();
        for (id, plan) in program.plans.iter().enumerate() {
            let sig = crate::belief_base::signature(&plan.trigger).expect("validated");
            by_key.entry((plan.op, plan.kind, sig)).or_default().push(id as u32);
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
        program.has_atomic = program.plans.iter().any(|p| p.atomic);
        program
    }

    /// The plans relevant to an event, in source order.
    pub fn relevant(&self, key: &TriggerKey) -> &[u32] {
        self.relevant_of(key).map_or(&[], |r| &self.lists[r.all.clone()])
    }

    /// Whether any plan is relevant to an event.
    #[inline]
    pub fn has_relevant(&self, key: &TriggerKey) -> bool {
        self.relevant_of(key).is_some_and(|r| !r.all.is_empty())
    }

    /// Whether any plan reacts to a belief of signature `sig` being added or removed.
    #[inline]
    pub fn reacts_to_belief(&self, sig: Signature) -> bool {
        self.has_relevant(&(TriggerOp::Add, TriggerKind::Belief, sig))
            || self.has_relevant(&(TriggerOp::Del, TriggerKind::Belief, sig))
    }

    /// The relevant plans that could unify with an event whose atom has `first` as its first
    /// argument (in source order): all of them unless it is a constant.
    #[inline]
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

    #[inline]
    fn relevant_of(&self, key: &TriggerKey) -> Option<&Relevant> {
        self.index.get(key.2.0, key)
    }

    /// The rules whose head has signature `sig`, in source order.
    #[inline]
    pub fn rules_for(&self, sig: Signature) -> &[u32] {
        // Most programs have none: no need to hash.
        if self.rules_by_head.is_empty() {
            return &[];
        }
        self.rules_by_head.get(&sig).map_or(&[], Vec::as_slice)
    }
}
