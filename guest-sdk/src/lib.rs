//! Write profeta strategies: AgentSpeak agents (Jason's language) in Rust, compiled to
//! WebAssembly components.
//!
//! A strategy declares its vocabulary with [`declare!`], writes plans with the operator builder
//! (see [`plan`] for the operator table) or with the [`agentspeak!`] macro, and exports itself
//! with [`export_strategy!`]:
//!
//! ```
//! use profeta_sdk::prelude::*;
//!
//! profeta_sdk::declare! {
//!     belief white_corn(c);
//!     goal grab_corn(c);
//!     action reach_corn(c);
//!     action pick_corn;
//! }
//!
//! fn strategy() -> Strategy {
//!     let x = var("X");
//!     Strategy::new().plan((!grab_corn(x) | white_corn(x)) >> (reach_corn(x), pick_corn()))
//! }
//! # assert_eq!(strategy().compile().to_source(),
//! #     "+!grab_corn(X) : white_corn(X) <- reach_corn(X); pick_corn.\n");
//! profeta_sdk::export_strategy!(strategy);
//! ```
//!
//! The host runs the reasoning cycle; the component only hands over its program at load and
//! answers calls to Rust guards and Rust actions.

mod body;
mod compile;
mod context;
pub mod ia;
pub mod plan;
pub mod robot;
mod strategy;
mod term;

#[doc(hidden)]
pub mod glue;

/// Bindings generated from `wit/profeta.wit`.
#[doc(hidden)]
#[allow(missing_docs, clippy::all)]
pub mod bindings {
    wit_bindgen::generate!({
        world: "strategy",
        path: "../wit",
        pub_export_macro: true,
        export_macro_name: "export_world",
        default_bindings_module: "profeta_sdk::bindings",
    });
}

pub use glue::host;
pub use plan::{
    Action, Atom, Guard, Plan, add_last, event, for_each, guard, kind, not, or, repeat_while,
    replace, strong_not, test, when,
};
pub use profeta_macros::{agentspeak, include_asl};
pub use profeta_syntax as syntax;
pub use strategy::{Compiled, Strategy};
pub use term::{
    Arith, Expr, FromTerm, IntoArgs, IntoExpr, Relate, Var, atom, compound, cons, list, source, var,
};

/// Everything a strategy file needs in scope.
pub mod prelude {
    pub use crate::ia;
    pub use crate::plan::{
        add_last, event, for_each, guard, not, or, repeat_while, replace, strong_not, test, when,
    };
    pub use crate::{Arith, Relate, Strategy, atom, compound, cons, list, source, var};
}

/// Declares a strategy's vocabulary: one function per belief, goal, action and named guard,
/// so that a misspelt name or a wrong number of arguments is a compile error.
///
/// ```
/// profeta_sdk::declare! {
///     belief corns_in_robot(n);          // corns_in_robot(x): a belief
///     goal deposit_corns;                // deposit_corns(): a goal
///     belief goal at(place);             // both: `+!at(P) : at(P)`
///     action reach_corn(c);              // performed by the environment
///     action log_count(n: i64) => log;   // performed by Rust code in the strategy
///     guard many(n: i64) => more_than_one;
/// }
/// fn log(n: i64) -> Result<(), String> { profeta_sdk::host::info(&format!("{n}")); Ok(()) }
/// fn more_than_one(n: i64) -> bool { n > 1 }
/// ```
/// Each generated function takes its arguments as anything [`IntoExpr`] (numbers, strings,
/// [`Var`]s, expressions); guards take [`Var`]s.
#[macro_export]
macro_rules! declare {
    () => {};
    (belief goal $name:ident $(($($a:ident),*))? ; $($rest:tt)*) => {
        $crate::declare!(@atom BeliefGoal $name ($($($a),*)?));
        $crate::declare!($($rest)*);
    };
    (belief $name:ident $(($($a:ident),*))? ; $($rest:tt)*) => {
        $crate::declare!(@atom Belief $name ($($($a),*)?));
        $crate::declare!($($rest)*);
    };
    (goal $name:ident $(($($a:ident),*))? ; $($rest:tt)*) => {
        $crate::declare!(@atom Goal $name ($($($a),*)?));
        $crate::declare!($($rest)*);
    };
    (action $name:ident $(($($a:ident : $t:ty),*))? => $code:path ; $($rest:tt)*) => {
        #[allow(clippy::too_many_arguments)]
        #[doc = concat!("The Rust action `", stringify!($name), "`.")]
        pub fn $name($($($a: impl $crate::IntoExpr),*)?) -> $crate::Action {
            let code = |args: &[$crate::syntax::Term]| -> ::std::result::Result<(), String> {
                let mut args = args.iter();
                $($(let $a: $t = $crate::FromTerm::from_term(args.next().ok_or("missing argument")?)?;)*)?
                $crate::plan::ActionResult::into_result($code($($($a),*)?))
            };
            $crate::Action::rust(stringify!($name), vec![$($($a.into_expr()),*)?], ::std::rc::Rc::new(code))
        }
        $crate::declare!($($rest)*);
    };
    (action $name:ident $(($($a:ident),*))? ; $($rest:tt)*) => {
        #[doc = concat!("The action `", stringify!($name), "`.")]
        pub fn $name($($($a: impl $crate::IntoExpr),*)?) -> $crate::Action {
            #[allow(unused_imports)]
            use $crate::IntoExpr as _;
            $crate::Action::external(stringify!($name), vec![$($($a.into_expr()),*)?])
        }
        $crate::declare!($($rest)*);
    };
    (guard $name:ident ($($a:ident : $t:ty),*) => $code:path ; $($rest:tt)*) => {
        #[doc = concat!("The guard `", stringify!($name), "`.")]
        pub fn $name($($a: $crate::Var),*) -> $crate::Guard {
            let code = |args: &[$crate::syntax::Term]| -> bool {
                let mut args = args.iter();
                $(let Some(Ok($a)) = args.next().map(<$t as $crate::FromTerm>::from_term) else {
                    return false;
                };)*
                $code($($a),*)
            };
            $crate::Guard::new(stringify!($name), vec![$($a),*], ::std::rc::Rc::new(code))
        }
        $crate::declare!($($rest)*);
    };
    (@atom $kind:ident $name:ident ($($a:ident),*)) => {
        #[doc = concat!("`", stringify!($name), "`, a ", stringify!($kind), ".")]
        pub fn $name($($a: impl $crate::IntoExpr),*) -> $crate::Atom<$crate::kind::$kind> {
            #[allow(unused_imports)]
            use $crate::IntoExpr as _;
            $crate::Atom::new(stringify!($name), vec![$($a.into_expr()),*])
        }
    };
}

/// Makes this crate a strategy component: `export_strategy!(build)` where `build` is a
/// `fn() -> Strategy`. Native builds (for `cargo test`) export nothing.
#[macro_export]
macro_rules! export_strategy {
    ($build:path) => {
        #[cfg(target_arch = "wasm32")]
        const _: () = {
            use $crate::bindings::exports::profeta::strategy::agent::Guest;
            use $crate::bindings::profeta::strategy::types as wit;
            struct ProfetaStrategy;
            impl Guest for ProfetaStrategy {
                fn load() -> wit::Program {
                    $crate::glue::load($build)
                }
                fn guard(id: u32, args: ::std::vec::Vec<wit::Value>) -> bool {
                    $crate::glue::guard(id, args)
                }
                fn act(id: u32, args: ::std::vec::Vec<wit::Value>) -> Result<(), String> {
                    $crate::glue::act(id, args)
                }
            }
    $crate::bindings::export_world!(ProfetaStrategy with_types_in $crate::bindings);
        };
    };
}

/// The README's example, compiled and run as a doctest so it cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct ReadmeDoctests;
