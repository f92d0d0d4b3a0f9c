//! Terms as flat node lists, the shape in which they cross the wasm boundary (WIT has no
//! recursive types). A term is its nodes in pre-order: a compound or list node is followed by
//! its children, so no node refers to another by index and no index can dangle.

use crate::Term;

/// One node of a flattened term; mirrors the WIT `node` variant.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    /// An atom.
    Atom(String),
    /// An integer.
    Int(i64),
    /// A float.
    Float(f64),
    /// A string.
    Str(String),
    /// A plan-local variable.
    Var(u32),
    /// A compound term; the next `arity` terms are its arguments.
    Compound(String, u32),
    /// A list; the next `len` terms are its items.
    List(u32),
    /// A list with a tail; the next `len` terms are its items, and the one after them its tail.
    Cons(u32),
    /// Annotations; the next term is the atomic formula annotated, and the `len` after it are
    /// its annotations.
    Annotated(u32),
}

/// Why a node list is not one well-formed term.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum FlatError {
    /// The list ended while children were still expected.
    #[error("term ends early: a compound or list node announces more children than follow")]
    Truncated,
    /// Nodes remain after the first complete term.
    #[error("{0} node(s) left over after a complete term")]
    Trailing(usize),
    /// A compound node announced zero arguments (atoms are `Atom` nodes).
    #[error("compound `{0}` with no arguments (atoms are atom nodes)")]
    EmptyCompound(String),
    /// A list with a tail but no items, or annotations with nothing to annotate.
    #[error("{0} with no items (plain lists and terms are their own nodes)")]
    Empty(&'static str),
    /// An `elif` or `else` node with no `if` before it.
    #[error("an `elif` or `else` block with no `if` before it")]
    Orphan,
    /// Deeper than the caller allows.
    #[error("term nested deeper than {0} levels")]
    TooDeep(usize),
}

/// Appends `term`'s nodes to `out` in pre-order.
pub fn flatten(term: &Term, out: &mut Vec<Node>) {
    match term {
        Term::Atom(a) => out.push(Node::Atom(a.clone())),
        Term::Int(i) => out.push(Node::Int(*i)),
        Term::Float(x) => out.push(Node::Float(*x)),
        Term::Str(s) => out.push(Node::Str(s.clone())),
        Term::Var(v) => out.push(Node::Var(*v)),
        Term::Compound { functor, args } => {
            out.push(Node::Compound(functor.clone(), args.len() as u32));
            args.iter().for_each(|a| flatten(a, out));
        }
        Term::List(items) => {
            out.push(Node::List(items.len() as u32));
            items.iter().for_each(|a| flatten(a, out));
        }
        Term::Cons { items, tail } => {
            out.push(Node::Cons(items.len() as u32));
            items.iter().chain([tail.as_ref()]).for_each(|a| flatten(a, out));
        }
        Term::Annotated { term, annots } => {
            out.push(Node::Annotated(annots.len() as u32));
            [term.as_ref()].into_iter().chain(annots).for_each(|a| flatten(a, out));
        }
    }
}

/// Rebuilds the one term that `nodes` encode, refusing anything malformed or nested deeper
/// than `max_depth`.
pub fn unflatten(nodes: &[Node], max_depth: usize) -> Result<Term, FlatError> {
    let mut rest = nodes.iter();
    let term = read(&mut rest, 0, max_depth)?;
    match rest.len() {
        0 => Ok(term),
        n => Err(FlatError::Trailing(n)),
    }
}

fn read(
    nodes: &mut std::slice::Iter<'_, Node>,
    depth: usize,
    max_depth: usize,
) -> Result<Term, FlatError> {
    if depth > max_depth {
        return Err(FlatError::TooDeep(max_depth));
    }
    let node = nodes.next().ok_or(FlatError::Truncated)?;
    let mut children = |n: u32| -> Result<Vec<Term>, FlatError> {
        // `n` comes from the guest: never preallocate more than the nodes that remain.
        let mut out = Vec::with_capacity((n as usize).min(nodes.len()));
        for _ in 0..n {
            out.push(read(nodes, depth + 1, max_depth)?);
        }
        Ok(out)
    };
    Ok(match node {
        Node::Atom(a) => Term::Atom(a.clone()),
        Node::Int(i) => Term::Int(*i),
        Node::Float(x) => Term::Float(*x),
        Node::Str(s) => Term::Str(s.clone()),
        Node::Var(v) => Term::Var(*v),
        Node::Compound(f, 0) => return Err(FlatError::EmptyCompound(f.clone())),
        Node::Compound(f, n) => Term::Compound { functor: f.clone(), args: children(*n)? },
        Node::List(n) => Term::List(children(*n)?),
        Node::Cons(0) => return Err(FlatError::Empty("a list with a tail")),
        Node::Cons(n) => {
            let mut items = children(n.saturating_add(1))?;
            let tail = Box::new(items.pop().expect("n + 1 children"));
            Term::Cons { items, tail }
        }
        Node::Annotated(0) => return Err(FlatError::Empty("annotations")),
        Node::Annotated(n) => {
            let mut parts = children(n.saturating_add(1))?.into_iter();
            let term = Box::new(parts.next().expect("n + 1 children"));
            Term::Annotated { term, annots: parts.collect() }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Term {
        Term::compound(
            "seen",
            vec![
                Term::Atom("ball".into()),
                Term::List(vec![Term::Int(1), Term::Float(0.5)]),
                Term::compound("+", vec![Term::Var(2), Term::Str("s".into())]),
            ],
        )
    }

    #[test]
    fn round_trip_preserves_the_term() {
        let mut nodes = Vec::new();
        flatten(&sample(), &mut nodes);
        assert_eq!(nodes.len(), 8);
        assert_eq!(unflatten(&nodes, 16), Ok(sample()));
    }

    #[test]
    fn malformed_lists_are_refused() {
        let mut nodes = Vec::new();
        flatten(&sample(), &mut nodes);
        assert_eq!(unflatten(&nodes[..5], 16), Err(FlatError::Truncated));
        nodes.push(Node::Int(3));
        assert_eq!(unflatten(&nodes, 16), Err(FlatError::Trailing(1)));
        assert_eq!(unflatten(&nodes[..8], 1), Err(FlatError::TooDeep(1)));
        let empty = [Node::Compound("f".into(), 0)];
        assert_eq!(unflatten(&empty, 4), Err(FlatError::EmptyCompound("f".into())));
        let huge = [Node::List(u32::MAX)];
        assert_eq!(unflatten(&huge, 4), Err(FlatError::Truncated));
        let cons = [Node::Cons(u32::MAX), Node::Int(1)];
        assert_eq!(unflatten(&cons, 4), Err(FlatError::Truncated));
        assert_eq!(
            unflatten(&[Node::Cons(0), Node::Int(1)], 4),
            Err(FlatError::Empty("a list with a tail"))
        );
    }

    #[test]
    fn tails_and_annotations_round_trip() {
        let tail =
            Term::Cons { items: vec![Term::Int(1), Term::Int(2)], tail: Box::new(Term::Var(0)) };
        let source = Term::compound("source", vec![Term::Atom("self".into())]);
        let term = Term::Annotated {
            term: Box::new(Term::compound("b", vec![tail])),
            annots: vec![source],
        };
        let mut nodes = Vec::new();
        flatten(&term, &mut nodes);
        assert_eq!(nodes[0], Node::Annotated(1));
        assert_eq!(unflatten(&nodes, 16), Ok(term));
    }
}
