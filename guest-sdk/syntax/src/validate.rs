//! Checks that an [`Agent`]'s internal references hold, so the host can refuse malformed plan
//! data with a message instead of tripping over it mid-match.

use std::fmt;

use crate::{Agent, Branch, Literal, Plan, Rule, Step, Term};

/// Where in an agent a broken reference is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// The initial beliefs and goals.
    Initial,
    /// A plan, by index in source order.
    Plan(usize),
    /// A rule, by index in source order.
    Rule(usize),
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::Initial => f.write_str("initial beliefs and goals"),
            Place::Plan(i) => write!(f, "plan {i}"),
            Place::Rule(i) => write!(f, "rule {i}"),
        }
    }
}

/// The first broken reference found in an agent, with the plan or rule it is in.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ValidationError {
    /// A `Term::Var` index past the plan's variable table.
    #[error("{at}: variable #{var} but the {} has {count} variable(s)", .at.noun())]
    BadVariable {
        /// The plan or rule.
        at: Place,
        /// The offending index.
        var: u32,
        /// How many variables the plan declares.
        count: usize,
    },
    /// An action id past the action table.
    #[error("{at}: unknown action id {action} (the agent declares {count})")]
    UnknownAction {
        /// The plan.
        at: Place,
        /// The offending id.
        action: u32,
        /// Table size.
        count: usize,
    },
    /// A guard id past the guard table.
    #[error("{at}: unknown guard id {guard} (the agent declares {count})")]
    UnknownGuard {
        /// The plan or rule.
        at: Place,
        /// The offending id.
        guard: u32,
        /// Table size.
        count: usize,
    },
    /// An action or guard called with the wrong number of arguments.
    #[error("{at}: `{name}` takes {expected} argument(s), given {given}")]
    Arity {
        /// The plan or rule.
        at: Place,
        /// Action or guard name.
        name: String,
        /// Declared arity.
        expected: u32,
        /// Arguments supplied.
        given: usize,
    },
    /// A trigger, goal or belief update that is not an atomic formula.
    #[error("{at}: `{term}` is not an atomic formula (atom or compound)")]
    NotAtomic {
        /// Where.
        at: Place,
        /// The term, printed.
        term: String,
    },
    /// An initial belief or goal with variables in it.
    #[error("initial {what} `{term}` must be ground")]
    NotGround {
        /// "belief" or "goal".
        what: &'static str,
        /// The term, printed.
        term: String,
    },
    /// A disjunction with no alternatives, or an `if` with no branch.
    #[error("{at}: an empty {what}")]
    Empty {
        /// The plan or rule.
        at: Place,
        /// "disjunction" or "if".
        what: &'static str,
    },
}

impl Place {
    fn noun(&self) -> &'static str {
        match self {
            Place::Initial => "initial belief",
            Place::Plan(_) => "plan",
            Place::Rule(_) => "rule",
        }
    }
}

impl Agent {
    /// Checks every variable, action and guard reference, and the shape of every trigger,
    /// goal, belief update and rule head.
    pub fn validate(&self) -> Result<(), ValidationError> {
        for (what, terms) in [("belief", &self.beliefs), ("goal", &self.goals)] {
            for term in terms {
                atomic(Place::Initial, term)?;
                if has_var(term) {
                    let term = term.to_string();
                    return Err(ValidationError::NotGround { what, term });
                }
            }
        }
        for (i, rule) in self.rules.iter().enumerate() {
            self.validate_rule(i, rule)?;
        }
        self.plans.iter().enumerate().try_for_each(|(i, plan)| self.validate_plan(i, plan))
    }

    fn validate_rule(&self, rule: usize, r: &Rule) -> Result<(), ValidationError> {
        let check = Checker { agent: self, at: Place::Rule(rule), vars: r.var_names.len() };
        atomic(check.at, &r.head)?;
        check.term(&r.head)?;
        check.conjunction(&r.body)
    }

    fn validate_plan(&self, plan: usize, p: &Plan) -> Result<(), ValidationError> {
        let check = Checker { agent: self, at: Place::Plan(plan), vars: p.var_names.len() };
        atomic(check.at, &p.trigger.atom)?;
        check.term(&p.trigger.atom)?;
        p.annots.iter().try_for_each(|t| check.term(t))?;
        check.conjunction(&p.context)?;
        check.body(&p.body)
    }
}

/// Checks the parts of one plan or rule.
struct Checker<'a> {
    agent: &'a Agent,
    at: Place,
    vars: usize,
}

impl Checker<'_> {
    fn term(&self, term: &Term) -> Result<(), ValidationError> {
        match term {
            Term::Var(v) if *v as usize >= self.vars => {
                Err(ValidationError::BadVariable { at: self.at, var: *v, count: self.vars })
            }
            _ => term.children().into_iter().try_for_each(|t| self.term(t)),
        }
    }

    fn atomic(&self, term: &Term) -> Result<(), ValidationError> {
        atomic(self.at, term)?;
        self.term(term)
    }

    fn conjunction(&self, literals: &[Literal]) -> Result<(), ValidationError> {
        literals.iter().try_for_each(|l| self.literal(l))
    }

    fn literal(&self, literal: &Literal) -> Result<(), ValidationError> {
        match literal {
            Literal::Belief(t) | Literal::NotBelief(t) => self.atomic(t),
            Literal::Relation(t) => self.term(t),
            Literal::Guard { guard, args } => {
                let decl = self.agent.guards.get(*guard as usize).ok_or(
                    ValidationError::UnknownGuard {
                        at: self.at,
                        guard: *guard,
                        count: self.agent.guards.len(),
                    },
                )?;
                arity(self.at, &decl.name, decl.arity, args.len())?;
                args.iter().try_for_each(|v| self.term(&Term::Var(*v)))
            }
            Literal::Internal(call) => call.args.iter().try_for_each(|t| self.term(t)),
            Literal::Not(literals) => self.conjunction(literals),
            Literal::Or(alternatives) if alternatives.is_empty() => {
                Err(ValidationError::Empty { at: self.at, what: "disjunction" })
            }
            Literal::Or(alternatives) => alternatives.iter().try_for_each(|c| self.conjunction(c)),
        }
    }

    fn body(&self, steps: &[Step]) -> Result<(), ValidationError> {
        steps.iter().try_for_each(|s| self.step(s))
    }

    fn branch(&self, branch: &Branch) -> Result<(), ValidationError> {
        self.conjunction(&branch.condition)?;
        self.body(&branch.body)
    }

    fn step(&self, step: &Step) -> Result<(), ValidationError> {
        match step {
            Step::Act { action, args } => {
                let decl = self.agent.actions.get(*action as usize).ok_or(
                    ValidationError::UnknownAction {
                        at: self.at,
                        action: *action,
                        count: self.agent.actions.len(),
                    },
                )?;
                arity(self.at, &decl.name, decl.arity, args.len())?;
                args.iter().try_for_each(|t| self.term(t))
            }
            Step::Achieve(t)
            | Step::AchieveNew(t)
            | Step::Test(t)
            | Step::AddBelief(t)
            | Step::AddBeliefLast(t)
            | Step::DelBelief(t)
            | Step::ReplaceBelief(t) => self.atomic(t),
            Step::Check(t) => self.term(t),
            Step::Internal(call) => call.args.iter().try_for_each(|t| self.term(t)),
            Step::If { branches, .. } if branches.is_empty() => {
                Err(ValidationError::Empty { at: self.at, what: "if" })
            }
            Step::If { branches, otherwise } => {
                branches.iter().try_for_each(|b| self.branch(b))?;
                self.body(otherwise)
            }
            Step::While(branch) | Step::For(branch) => self.branch(branch),
        }
    }
}

fn atomic(at: Place, term: &Term) -> Result<(), ValidationError> {
    match term.signature() {
        Some(_) => Ok(()),
        None => Err(ValidationError::NotAtomic { at, term: term.to_string() }),
    }
}

fn arity(at: Place, name: &str, expected: u32, given: usize) -> Result<(), ValidationError> {
    if expected as usize == given {
        Ok(())
    } else {
        Err(ValidationError::Arity { at, name: name.to_string(), expected, given })
    }
}

fn has_var(term: &Term) -> bool {
    matches!(term, Term::Var(_)) || term.children().into_iter().any(has_var)
}
