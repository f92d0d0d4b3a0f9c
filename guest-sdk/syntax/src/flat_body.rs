//! Contexts and bodies as flat lists, the shape in which they cross the wasm boundary (WIT has
//! no recursive types). As with terms, a node that groups others (`not (..)`, `a | b`, an `if`
//! block) announces how many of the following nodes are its children, in pre-order.

use crate::flat::FlatError;
use crate::{Branch, InternalCall, Literal, Step, Term};

/// One node of a flattened context; mirrors the WIT `literal` variant.
#[derive(Clone, Debug, PartialEq)]
pub enum LiteralNode {
    /// A belief (or rule) that must hold.
    Belief(Term),
    /// `not b`.
    NotBelief(Term),
    /// A relational expression.
    Relation(Term),
    /// A Rust guard.
    Guard {
        /// Guard id.
        guard: u32,
        /// Variables passed.
        args: Vec<u32>,
    },
    /// An internal action as a condition.
    Internal(InternalCall),
    /// `not (..)`: the next `n` literals, negated together.
    Negation(u32),
    /// `(.. | ..)`: the next `n` literals are the alternatives (a group of several is a
    /// [`LiteralNode::Conjunction`]).
    Disjunction(u32),
    /// The next `n` literals, together: one alternative of a disjunction.
    Conjunction(u32),
}

/// One node of a flattened body; mirrors the WIT `step` variant.
#[derive(Clone, Debug, PartialEq)]
pub enum StepNode {
    /// A step with no children.
    Simple(Step),
    /// `if (condition)`: the next `steps` steps are its body; `elif` and `else` nodes right
    /// after it continue the same `if`.
    If {
        /// The condition, flattened.
        condition: Vec<LiteralNode>,
        /// How many steps follow as its body.
        steps: u32,
    },
    /// `elif (condition)`, continuing the `if` before it.
    Elif {
        /// The condition, flattened.
        condition: Vec<LiteralNode>,
        /// How many steps follow as its body.
        steps: u32,
    },
    /// `else`: the next `n` steps, ending the `if` before it.
    Else(u32),
    /// `while (condition)`, then `steps` steps.
    While {
        /// The condition, flattened.
        condition: Vec<LiteralNode>,
        /// How many steps follow as its body.
        steps: u32,
    },
    /// `for (condition)`, then `steps` steps.
    For {
        /// The condition, flattened.
        condition: Vec<LiteralNode>,
        /// How many steps follow as its body.
        steps: u32,
    },
}

/// Flattens a conjunction (a context, a rule body, a condition).
pub fn flatten_conjunction(literals: &[Literal]) -> Vec<LiteralNode> {
    let mut out = Vec::new();
    literals.iter().for_each(|l| flatten_literal(l, &mut out));
    out
}

fn flatten_literal(literal: &Literal, out: &mut Vec<LiteralNode>) {
    match literal {
        Literal::Belief(t) => out.push(LiteralNode::Belief(t.clone())),
        Literal::NotBelief(t) => out.push(LiteralNode::NotBelief(t.clone())),
        Literal::Relation(t) => out.push(LiteralNode::Relation(t.clone())),
        Literal::Guard { guard, args } => {
            out.push(LiteralNode::Guard { guard: *guard, args: args.clone() });
        }
        Literal::Internal(call) => out.push(LiteralNode::Internal(call.clone())),
        Literal::Not(literals) => {
            out.push(LiteralNode::Negation(literals.len() as u32));
            literals.iter().for_each(|l| flatten_literal(l, out));
        }
        Literal::Or(alternatives) => {
            out.push(LiteralNode::Disjunction(alternatives.len() as u32));
            for conjunction in alternatives {
                out.push(LiteralNode::Conjunction(conjunction.len() as u32));
                conjunction.iter().for_each(|l| flatten_literal(l, out));
            }
        }
    }
}

/// Rebuilds a conjunction, refusing counts that run past the end and nesting deeper than
/// `max_depth`.
pub fn unflatten_conjunction(
    nodes: &[LiteralNode],
    max_depth: usize,
) -> Result<Vec<Literal>, FlatError> {
    let mut rest = nodes.iter();
    let mut out = Vec::new();
    while rest.len() > 0 {
        out.push(read_literal(&mut rest, 0, max_depth)?);
    }
    Ok(out)
}

type Nodes<'a, T> = std::slice::Iter<'a, T>;

fn read_literals(
    nodes: &mut Nodes<'_, LiteralNode>,
    n: u32,
    depth: usize,
    max_depth: usize,
) -> Result<Vec<Literal>, FlatError> {
    let mut out = Vec::with_capacity((n as usize).min(nodes.len()));
    for _ in 0..n {
        out.push(read_literal(nodes, depth + 1, max_depth)?);
    }
    Ok(out)
}

fn read_literal(
    nodes: &mut Nodes<'_, LiteralNode>,
    depth: usize,
    max_depth: usize,
) -> Result<Literal, FlatError> {
    if depth > max_depth {
        return Err(FlatError::TooDeep(max_depth));
    }
    Ok(match nodes.next().ok_or(FlatError::Truncated)? {
        LiteralNode::Belief(t) => Literal::Belief(t.clone()),
        LiteralNode::NotBelief(t) => Literal::NotBelief(t.clone()),
        LiteralNode::Relation(t) => Literal::Relation(t.clone()),
        LiteralNode::Guard { guard, args } => Literal::Guard { guard: *guard, args: args.clone() },
        LiteralNode::Internal(call) => Literal::Internal(call.clone()),
        LiteralNode::Negation(n) => Literal::Not(read_literals(nodes, *n, depth, max_depth)?),
        LiteralNode::Disjunction(0) => return Err(FlatError::Empty("a disjunction")),
        LiteralNode::Disjunction(n) => {
            let alternatives = read_literals(nodes, *n, depth, max_depth)?;
            let conjunction = |l: Literal| match l {
                Literal::Or(mut inner) if inner.len() == 1 => inner.pop().expect("one"),
                other => vec![other],
            };
            Literal::Or(alternatives.into_iter().map(conjunction).collect())
        }
        // A group on its own is the disjunction of one conjunction; a disjunction unwraps it.
        LiteralNode::Conjunction(n) => {
            Literal::Or(vec![read_literals(nodes, *n, depth, max_depth)?])
        }
    })
}

/// Flattens a plan body.
pub fn flatten_body(steps: &[Step]) -> Vec<StepNode> {
    let mut out = Vec::new();
    steps.iter().for_each(|s| flatten_step(s, &mut out));
    out
}

fn flatten_block(branch: &Branch, out: &mut Vec<StepNode>, node: StepNode) {
    out.push(node);
    branch.body.iter().for_each(|s| flatten_step(s, out));
}

fn flatten_step(step: &Step, out: &mut Vec<StepNode>) {
    let head = |b: &Branch| (flatten_conjunction(&b.condition), b.body.len() as u32);
    match step {
        Step::If { branches, otherwise } => {
            for (i, branch) in branches.iter().enumerate() {
                let (condition, steps) = head(branch);
                let node = if i == 0 {
                    StepNode::If { condition, steps }
                } else {
                    StepNode::Elif { condition, steps }
                };
                flatten_block(branch, out, node);
            }
            if !otherwise.is_empty() {
                out.push(StepNode::Else(otherwise.len() as u32));
                otherwise.iter().for_each(|s| flatten_step(s, out));
            }
        }
        Step::While(branch) => {
            let (condition, steps) = head(branch);
            flatten_block(branch, out, StepNode::While { condition, steps });
        }
        Step::For(branch) => {
            let (condition, steps) = head(branch);
            flatten_block(branch, out, StepNode::For { condition, steps });
        }
        simple => out.push(StepNode::Simple(simple.clone())),
    }
}

/// Rebuilds a plan body, refusing counts that run past the end, `elif` or `else` with no
/// `if` before them, and nesting deeper than `max_depth`.
pub fn unflatten_body(nodes: &[StepNode], max_depth: usize) -> Result<Vec<Step>, FlatError> {
    let mut rest = nodes.iter().peekable();
    let mut out = Vec::new();
    while rest.peek().is_some() {
        out.push(read_step(&mut rest, 0, max_depth)?);
    }
    Ok(out)
}

type StepNodes<'a> = std::iter::Peekable<Nodes<'a, StepNode>>;

fn read_steps(
    nodes: &mut StepNodes<'_>,
    n: u32,
    depth: usize,
    max_depth: usize,
) -> Result<Vec<Step>, FlatError> {
    let mut out = Vec::new();
    for _ in 0..n {
        out.push(read_step(nodes, depth + 1, max_depth)?);
    }
    Ok(out)
}

fn read_branch(
    nodes: &mut StepNodes<'_>,
    condition: &[LiteralNode],
    steps: u32,
    depth: usize,
    max_depth: usize,
) -> Result<Branch, FlatError> {
    let condition = unflatten_conjunction(condition, max_depth.saturating_sub(depth))?;
    Ok(Branch { condition, body: read_steps(nodes, steps, depth, max_depth)? })
}

fn read_step(nodes: &mut StepNodes<'_>, depth: usize, max_depth: usize) -> Result<Step, FlatError> {
    if depth > max_depth {
        return Err(FlatError::TooDeep(max_depth));
    }
    Ok(match nodes.next().ok_or(FlatError::Truncated)? {
        StepNode::Simple(step) => step.clone(),
        StepNode::If { condition, steps } => {
            let mut branches = vec![read_branch(nodes, condition, *steps, depth, max_depth)?];
            while let Some(StepNode::Elif { condition, steps }) = nodes.peek() {
                nodes.next();
                branches.push(read_branch(nodes, condition, *steps, depth, max_depth)?);
            }
            let mut otherwise = Vec::new();
            if let Some(StepNode::Else(n)) = nodes.peek() {
                let n = *n;
                nodes.next();
                otherwise = read_steps(nodes, n, depth, max_depth)?;
            }
            Step::If { branches, otherwise }
        }
        StepNode::Elif { .. } | StepNode::Else(_) => return Err(FlatError::Orphan),
        StepNode::While { condition, steps } => {
            Step::While(read_branch(nodes, condition, *steps, depth, max_depth)?)
        }
        StepNode::For { condition, steps } => {
            Step::For(read_branch(nodes, condition, *steps, depth, max_depth)?)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn atom(name: &str) -> Term {
        Term::Atom(name.into())
    }

    fn nested_context() -> Vec<Literal> {
        vec![
            Literal::Belief(atom("a")),
            Literal::Or(vec![
                vec![Literal::Belief(atom("b"))],
                vec![Literal::Belief(atom("c")), Literal::NotBelief(atom("d"))],
            ]),
            Literal::Not(vec![Literal::Belief(atom("e")), Literal::Belief(atom("f"))]),
        ]
    }

    #[test]
    fn contexts_round_trip() {
        let nodes = flatten_conjunction(&nested_context());
        assert_eq!(nodes.len(), 10);
        assert_eq!(unflatten_conjunction(&nodes, 8), Ok(nested_context()));
        assert_eq!(unflatten_conjunction(&nodes[..8], 8), Err(FlatError::Truncated));
        assert_eq!(unflatten_conjunction(&nodes, 0), Err(FlatError::TooDeep(0)));
    }

    #[test]
    fn bodies_round_trip() {
        let act = |name: &str| Step::AddBelief(atom(name));
        let body = vec![
            Step::If {
                branches: vec![
                    Branch { condition: nested_context(), body: vec![act("x")] },
                    Branch { condition: vec![], body: vec![act("y"), act("z")] },
                ],
                otherwise: vec![Step::While(Branch { condition: vec![], body: vec![act("w")] })],
            },
            Step::For(Branch { condition: vec![Literal::Belief(atom("a"))], body: vec![] }),
            act("end"),
        ];
        let nodes = flatten_body(&body);
        assert_eq!(unflatten_body(&nodes, 8), Ok(body));
        assert_eq!(unflatten_body(&nodes[..1], 8), Err(FlatError::Truncated));
        assert_eq!(unflatten_body(&nodes[1..], 8), Err(FlatError::Orphan));
        assert_eq!(unflatten_body(&[StepNode::Else(0)], 8), Err(FlatError::Orphan));
    }
}
