//! Interned names. Every functor and atom is a [`Sym`], so comparing names is comparing
//! integers. A table belongs to one agent: ids are dense, in first-seen order, and never
//! depend on hashing, threads or other agents.

use std::collections::HashMap;

/// An interned name; valid only with the [`Symbols`] table that made it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Sym(pub(crate) u32);

/// Names every table interns first, so the engine can test for them by constant.
const BUILTIN: &[&str] = &[
    "+",
    "-",
    "*",
    "/",
    "div",
    "mod",
    "**",
    ">",
    ">=",
    "<",
    "<=",
    "==",
    "\\==",
    "=",
    "true",
    "false",
    "&",
    "|",
    "not",
    "=..",
    "source",
    "self",
    "percept",
    "error",
    "error_msg",
];

/// Symbols of the operators and constants the engine evaluates itself.
#[allow(missing_docs)]
pub mod op {
    use super::Sym;
    pub const ADD: Sym = Sym(0);
    pub const SUB: Sym = Sym(1);
    pub const MUL: Sym = Sym(2);
    pub const DIV: Sym = Sym(3);
    pub const INT_DIV: Sym = Sym(4);
    pub const MOD: Sym = Sym(5);
    pub const POW: Sym = Sym(6);
    pub const GT: Sym = Sym(7);
    pub const GE: Sym = Sym(8);
    pub const LT: Sym = Sym(9);
    pub const LE: Sym = Sym(10);
    pub const EQ: Sym = Sym(11);
    pub const NE: Sym = Sym(12);
    pub const UNIFY: Sym = Sym(13);
    pub const TRUE: Sym = Sym(14);
    pub const FALSE: Sym = Sym(15);
    pub const AND: Sym = Sym(16);
    pub const OR: Sym = Sym(17);
    pub const NOT: Sym = Sym(18);
    pub const UNIV: Sym = Sym(19);
    pub const SOURCE: Sym = Sym(20);
    pub const SELF: Sym = Sym(21);
    pub const PERCEPT: Sym = Sym(22);
    pub const ERROR: Sym = Sym(23);
    pub const ERROR_MSG: Sym = Sym(24);

    /// Whether `f` is an arithmetic operator (`+`, `-`, `*`, `/`, `div`, `mod`, `**`).
    pub fn is_arithmetic(f: Sym) -> bool {
        (ADD.0..=POW.0).contains(&f.0)
    }

    /// Whether `f` is a relational operator the engine evaluates (`<`, `==`, `=`, ...).
    pub fn is_relation(f: Sym) -> bool {
        (GT.0..=UNIFY.0).contains(&f.0) || f == UNIV
    }

    /// Whether `f` compares without binding (`<`, `==`, `\==`, ...; not `=`).
    pub fn is_comparison(f: Sym) -> bool {
        (GT.0..=NE.0).contains(&f.0)
    }
}

/// Values found by a symbol and a small key beside it (an arity, a trigger): symbols are
/// dense numbers, so a vector indexed by symbol, then a short list, where a hash map would
/// hash the key at every lookup. Looked up only, never iterated.
#[derive(Debug, Clone)]
pub(crate) struct BySymbol<K, V> {
    slots: Vec<Vec<(K, V)>>,
}

impl<K, V> Default for BySymbol<K, V> {
    fn default() -> Self {
        BySymbol { slots: Vec::new() }
    }
}

impl<K: PartialEq, V> BySymbol<K, V> {
    /// The value under `symbol` and `key`, if there is one.
    #[inline]
    pub fn get(&self, symbol: Sym, key: &K) -> Option<&V> {
        let slot = self.slots.get(symbol.0 as usize)?;
        slot.iter().find(|(k, _)| k == key).map(|(_, value)| value)
    }

    /// Puts `value` under `symbol` and `key`, which hold none yet.
    pub fn insert(&mut self, symbol: Sym, key: K, value: V) {
        let at = symbol.0 as usize;
        if self.slots.len() <= at {
            self.slots.resize_with(at + 1, Vec::new);
        }
        self.slots[at].push((key, value));
    }
}

/// A name table.
#[derive(Debug, Clone)]
pub struct Symbols {
    names: Vec<Box<str>>,
    /// Whether each name prints as it is spelt (no quotes), decided once when interned:
    /// printing a trace writes the same names over and over.
    plain: Vec<bool>,
    // Looked up, never iterated: hash order cannot leak into behaviour.
    ids: HashMap<Box<str>, Sym>,
}

impl Default for Symbols {
    fn default() -> Self {
        let mut symbols = Symbols { names: Vec::new(), plain: Vec::new(), ids: HashMap::new() };
        BUILTIN.iter().for_each(|name| {
            symbols.intern(name);
        });
        symbols
    }
}

impl Symbols {
    /// The symbol for `name`, interning it on first sight.
    pub fn intern(&mut self, name: &str) -> Sym {
        if let Some(sym) = self.ids.get(name) {
            return *sym;
        }
        let sym = Sym(self.names.len() as u32);
        self.names.push(name.into());
        self.plain.push(crate::term::prints_plain(name));
        self.ids.insert(name.into(), sym);
        sym
    }

    /// The symbol for `name` if it was ever interned.
    pub fn get(&self, name: &str) -> Option<Sym> {
        self.ids.get(name).copied()
    }

    /// The name behind `sym`.
    pub fn name(&self, sym: Sym) -> &str {
        &self.names[sym.0 as usize]
    }

    /// Whether `sym` prints as its name is spelt, without quotes.
    pub(crate) fn prints_plain(&self, sym: Sym) -> bool {
        self.plain[sym.0 as usize]
    }
}
