//! The `agentspeak!` macro: AgentSpeak(L) source expanded into profeta's operator builder.
//!
//! The macro parses its input into a small AST (module `ast`) and generates ordinary builder calls
//! on the functions the strategy declared with `profeta_sdk::declare!` (module `expand`), so the Rust
//! type checker does the semantic checks: names, arities, and what each functor may be used as.

mod asl;
mod expand;
mod tokens;

use proc_macro::TokenStream;

/// Writes a strategy in AgentSpeak(L) (the Jason dialect) and evaluates to a
/// `profeta_sdk::Strategy`.
///
/// The names are the functions declared with `profeta_sdk::declare!`: the macro expands into the
/// operator builder, so an undeclared belief, goal or action, a wrong number of arguments, or a
/// goal used where a belief belongs is a compile error at the name.
///
/// ```
/// profeta_sdk::declare! {
///     belief corns(n);
///     belief goal at(place);
///     goal collect;
///     action pick;
///     action go_to(place);
/// }
///
/// let strategy = profeta_sdk::agentspeak! {
///     corns(0).
///     !collect.
///
///     @full +!collect : corns(N) & N >= 3 <- !at(depot).
///     +!collect : corns(N) <- pick; -corns(N); +corns(N + 1); !collect.
///     +!at(P) : at(P) <- true.
///     +!at(P) <- go_to(P); +at(P).
/// };
/// assert_eq!(strategy.compile().to_source(), "\
/// corns(0).
/// !collect.
/// @full +!collect : corns(N) & N >= 3 <- !at(depot).
/// +!collect : corns(N) <- pick; -corns(N); +corns(N + 1); !collect.
/// +!at(P) : at(P) <- true.
/// +!at(P) <- go_to(P); +at(P).
/// ");
/// ```
///
/// # Grammar
///
/// The macro reads its input with the same parser as `include_asl!` (`profeta_syntax::parser`,
/// fed Rust tokens with their spans), then expands the constructs the operator builder has:
///
/// | clause                                   | expands to                            |
/// |------------------------------------------|---------------------------------------|
/// | `b(args).` (initial belief, ground)      | `.belief(b(args))`                    |
/// | `!g(args).` (initial goal, ground)       | `.goal(g(args))`                      |
/// | `[@label] trigger [: context] [<- body].`| `.plan(...)`, `Plan::label` if any    |
///
/// - **trigger**: `+!g(args)`, `-!g(args)` (failure), `+b(args)`, `-b(args)`, `+?b(args)`.
/// - **context**: `true`, or literals joined by `&`: a belief `b(args)`, a declared guard
///   `g(Vars)`, `not b(args)`, or a relation `E op E` with `op` one of `>`, `>=`, `<`, `<=`,
///   `==`, `!=` (AgentSpeak's `\==`, which Rust cannot tokenize) and `=` (unification).
/// - **body**: `true`, or steps joined by `;`: `!g(args)` (subgoal), `?b(args)` (test goal),
///   `+b(args)` / `-b(args)` (belief update), `act(args)` (action), or a relation (`X = N + 1`).
/// - **terms**: variables (`X`, `_Tmp`; `_` is a fresh variable at each occurrence), atoms
///   (`ball`, `true`), integers and floats (`-1`, `2.5`), strings (`"c0"`), lists (`[a, 1]`),
///   compound terms (`pos(1, 2)`), and arithmetic with `+ - * / mod` and parentheses.
///
/// A functor without arguments may drop its parentheses (`+!go`). A plan's variables are its
/// own. Write `X < -1` with a space: `<-` always starts the body (Rust joins `<` and `-`).
///
/// The rest of Jason's language parses but is a compile error here, because the builder has no
/// operator for it: rules, annotations, strong negation, `|` and `not (..)` in contexts,
/// internal actions (`.print`), `!!g`, `-+b`, `+>b`, `-?g` triggers, `if`/`while`/`for`, list
/// tails `[H|T]`, `div` and `**`, trigger terms. Rust's tokenizer cannot express quoted atoms
/// (`'Big'` is a char literal) nor `\==`. Write such programs in an `.asl` file and use
/// [`include_asl!`].
#[proc_macro]
pub fn agentspeak(input: TokenStream) -> TokenStream {
    expand::expand(input.into()).into()
}

/// Includes a strategy written in an `.asl` file (Jason's dialect of AgentSpeak), parsed at
/// compile time, and evaluates to a `profeta_sdk::Strategy`.
///
/// The path is relative to the crate's `CARGO_MANIFEST_DIR` (else to the directory of the
/// file calling the macro). A syntax error is a compile error naming `file:line:column`; the
/// file is tracked, so cargo rebuilds the crate when it changes. The parsed agent is written
/// out as Rust code, so the component does no parsing at load: the program the host gets is
/// exactly the parsed one. Every action the file calls that is not internal (`.print`) is an
/// environment action, unless the strategy gives it Rust code with
/// `Strategy::rust_action`:
///
/// ```ignore
/// fn strategy() -> profeta_sdk::Strategy {
///     profeta_sdk::include_asl!("hello.asl")
///         .rust_action("log_count", 1, |args| Ok(profeta_sdk::host::info(&format!("{args:?}"))))
/// }
/// ```
///
/// Unlike `agentspeak!`, names are not checked against `declare!`: the file is plain
/// AgentSpeak, and it may use all of it (rules, annotations, `if`/`while`/`for`, internal
/// actions, `!!`, `-+`, strong negation, quoted atoms).
#[proc_macro]
pub fn include_asl(input: TokenStream) -> TokenStream {
    asl::expand(input.into()).into()
}
