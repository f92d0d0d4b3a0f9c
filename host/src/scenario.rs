//! A scripted world for `profeta run`: what the agent perceives, when, and what each action
//! does. Read from JSON; see `docs/scenarios.md` for the format.

use std::path::Path;

use profeta_engine::unify::{Bindings, instantiate, unify};
use profeta_engine::{Knowledge, Outcome, Term};
use profeta_syntax::{self as syntax, parse_term};
use serde::Deserialize;

/// A scenario as written in its JSON file.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// A short title, shown in the summary.
    #[serde(default)]
    pub name: String,
    /// Free text for humans.
    #[serde(default)]
    pub description: String,
    /// Beliefs perceived before the first cycle.
    #[serde(default)]
    pub beliefs: Vec<String>,
    /// Achievement goals posted from outside before the first cycle (after `beliefs`).
    #[serde(default)]
    pub goals: Vec<String>,
    /// Perceptions injected at given reasoning cycles.
    #[serde(default)]
    pub perceptions: Vec<PerceptionFile>,
    /// What actions do, tried in order; the first whose `action` pattern matches applies.
    /// Actions no rule matches succeed with no effect.
    #[serde(default)]
    pub actions: Vec<RuleFile>,
    /// Stop after this many reasoning cycles (default 10,000).
    pub max_cycles: Option<u64>,
    /// Match time per reasoning cycle, in milliseconds (default 10).
    pub ms_per_cycle: Option<u64>,
}

/// Perceptions at one cycle.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerceptionFile {
    /// The reasoning cycle (0 is the first) before which they arrive.
    pub cycle: u64,
    /// Beliefs that appear.
    #[serde(default)]
    pub add: Vec<String>,
    /// Beliefs that disappear (patterns: the first match is removed).
    #[serde(default)]
    pub remove: Vec<String>,
    /// External goals posted.
    #[serde(default)]
    pub goals: Vec<String>,
}

/// The effect of actions matching a pattern.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleFile {
    /// An action pattern such as `pick_corn` or `reach_corn(C)`.
    pub action: String,
    /// Belief patterns removed when the action succeeds (binding their variables).
    #[serde(default)]
    pub remove: Vec<String>,
    /// Beliefs added when it succeeds; may use variables bound by `action` and `remove`, and
    /// arithmetic (`corns_in_robot(N + 1)`).
    #[serde(default)]
    pub add: Vec<String>,
    /// If set, the action fails with this reason (and has no effect).
    pub fail: Option<String>,
}

/// A scenario, parsed and interned for one agent.
pub struct Scenario {
    /// Title for the summary.
    pub name: String,
    /// Initial perceptions.
    pub beliefs: Vec<Term>,
    /// Initial external goals.
    pub goals: Vec<Term>,
    /// Perceptions by cycle, in file order.
    pub perceptions: Vec<Perception>,
    rules: Vec<Rule>,
    /// Cycle limit.
    pub max_cycles: u64,
    /// Match time per cycle.
    pub ms_per_cycle: u64,
}

/// Perceptions at one cycle.
pub struct Perception {
    /// When.
    pub cycle: u64,
    /// Beliefs added.
    pub add: Vec<Term>,
    /// Belief patterns removed.
    pub remove: Vec<Term>,
    /// Goals posted.
    pub goals: Vec<Term>,
}

struct Rule {
    pattern: Term,
    remove: Vec<Term>,
    add: Vec<Term>,
    fail: Option<String>,
    vars: usize,
    source: String,
}

/// Why a scenario could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        source: crate::files::FileError,
    },
    /// The JSON is malformed or has unknown fields.
    #[error("scenario {path} does not parse: {message}")]
    Json {
        /// The path.
        path: String,
        /// serde's explanation, with line and column.
        message: String,
    },
    /// A term in it is not valid AgentSpeak.
    #[error("scenario {path}: in {place}, `{text}`: {error}")]
    Term {
        /// The path.
        path: String,
        /// Which field.
        place: String,
        /// The text.
        text: String,
        /// What is wrong.
        error: String,
    },
}

impl ScenarioFile {
    /// Reads and parses a scenario file.
    pub fn read(path: &Path) -> Result<ScenarioFile, ScenarioError> {
        let shown = path.display().to_string();
        let text = crate::files::read_text(path)
            .map_err(|source| ScenarioError::Io { path: shown.clone(), source })?;
        serde_json::from_str(&text)
            .map_err(|e| ScenarioError::Json { path: shown, message: e.to_string() })
    }

    /// Parses every term, interning names into `kb`'s table.
    pub fn compile(&self, path: &str, kb: &mut Knowledge) -> Result<Scenario, ScenarioError> {
        let mut reader = Reader { path, kb };
        let perceptions = self.perceptions.iter().enumerate().map(|(i, p)| {
            let place = format!("perceptions[{i}]");
            Ok(Perception {
                cycle: p.cycle,
                add: reader.ground_all(&p.add, &place)?,
                remove: reader.patterns(&p.remove, &place)?,
                goals: reader.ground_all(&p.goals, &place)?,
            })
        });
        let perceptions = perceptions.collect::<Result<_, ScenarioError>>()?;
        let rules = self.actions.iter().enumerate().map(|(i, r)| reader.rule(i, r));
        let rules = rules.collect::<Result<_, ScenarioError>>()?;
        Ok(Scenario {
            name: self.name.clone(),
            beliefs: reader.ground_all(&self.beliefs, "beliefs")?,
            goals: reader.ground_all(&self.goals, "goals")?,
            perceptions,
            rules,
            max_cycles: self.max_cycles.unwrap_or(10_000),
            ms_per_cycle: self.ms_per_cycle.unwrap_or(10),
        })
    }
}

struct Reader<'a> {
    path: &'a str,
    kb: &'a mut Knowledge,
}

impl Reader<'_> {
    fn error(&self, place: &str, text: &str, error: impl ToString) -> ScenarioError {
        let (path, place, text) = (self.path.into(), place.into(), text.into());
        ScenarioError::Term { path, place, text, error: error.to_string() }
    }

    /// Parses `text`, numbering its variables in `names` (shared across one rule).
    fn term(
        &mut self,
        text: &str,
        place: &str,
        names: &mut Vec<String>,
    ) -> Result<Term, ScenarioError> {
        let parsed = parse_term(text).map_err(|e| self.error(place, text, e))?;
        let mut renumber = |v: u32| {
            let name = &parsed.vars[v as usize];
            let i = names.iter().position(|n| n == name).unwrap_or_else(|| {
                names.push(name.clone());
                names.len() - 1
            });
            syntax::Term::Var(i as u32)
        };
        let term = parsed.term.map_vars(&mut renumber);
        if term.signature().is_none() {
            return Err(self.error(place, text, "not an atomic formula"));
        }
        Ok(Term::from_syntax(&term, &mut self.kb.symbols))
    }

    fn ground_all(&mut self, texts: &[String], place: &str) -> Result<Vec<Term>, ScenarioError> {
        let read = |text: &String| {
            let term = self.term(text, place, &mut Vec::new())?;
            match term.is_ground() {
                true => Ok(term),
                false => Err(self.error(place, text, "must be ground (no variables)")),
            }
        };
        texts.iter().map(read).collect()
    }

    fn patterns(&mut self, texts: &[String], place: &str) -> Result<Vec<Term>, ScenarioError> {
        texts.iter().map(|t| self.term(t, place, &mut Vec::new())).collect()
    }

    fn rule(&mut self, i: usize, r: &RuleFile) -> Result<Rule, ScenarioError> {
        let place = format!("actions[{i}]");
        let mut names = Vec::new();
        let pattern = self.term(&r.action, &place, &mut names)?;
        let remove = r.remove.iter().map(|t| self.term(t, &place, &mut names));
        let remove = remove.collect::<Result<_, _>>()?;
        let add = r.add.iter().map(|t| self.term(t, &place, &mut names));
        let add = add.collect::<Result<_, _>>()?;
        let (fail, vars, source) = (r.fail.clone(), names.len(), r.action.clone());
        Ok(Rule { pattern, remove, add, fail, vars, source })
    }
}

impl Scenario {
    /// Performs `action` in the scripted world: the first matching rule's effects, or success.
    /// An error is a scenario mistake (an effect left with an unbound variable).
    pub fn perform(&self, kb: &mut Knowledge, action: &Term) -> Result<Outcome, String> {
        for rule in &self.rules {
            let mut env: Bindings = vec![None; rule.vars];
            if !unify(&rule.pattern, action, &mut env, &mut Vec::new()) {
                continue;
            }
            if let Some(reason) = &rule.fail {
                return Ok(Outcome::Failed(reason.clone()));
            }
            for pattern in &rule.remove {
                let pattern = instantiate(pattern, &env);
                kb.remove_matching(&pattern, &mut env);
            }
            for belief in &rule.add {
                let belief = instantiate(belief, &env);
                if !belief.is_ground() {
                    let shown = belief.show(&kb.symbols);
                    return Err(format!(
                        "scenario rule `{}` adds `{shown}` with an unbound variable",
                        rule.source
                    ));
                }
                kb.add_from(belief, profeta_engine::Source::Percept);
            }
            return Ok(Outcome::Done);
        }
        Ok(Outcome::Done)
    }
}
