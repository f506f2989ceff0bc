//! The words in English and Dutch: Project Fluent catalogues, `assets/lang/{en,nl}.ftl`, with
//! each language's plural rules and its way of writing numbers. The language is the one `--lang`
//! names, or the system's (`LC_ALL`, `LC_MESSAGES`, `LANG`), English otherwise.

use bevy::prelude::*;
use fluent_bundle::concurrent::FluentBundle;
use fluent_bundle::types::{FluentNumber, FluentNumberOptions};
use fluent_bundle::{FluentArgs, FluentResource, FluentValue};
use std::sync::Arc;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Language {
    #[default]
    En,
    Nl,
}

impl Language {
    /// The system's language, if printready speaks it; English otherwise.
    pub fn of_system() -> Language {
        let locale =
            ["LC_ALL", "LC_MESSAGES", "LANG"].iter().find_map(|k| std::env::var(k).ok().filter(|v| !v.is_empty()));
        match locale {
            Some(l) if l.starts_with("nl") => Language::Nl,
            _ => Language::En,
        }
    }

    /// The name `--lang` takes, and the language's code (BCP 47).
    pub fn key(self) -> &'static str {
        match self {
            Language::En => "en",
            Language::Nl => "nl",
        }
    }

    fn catalogue(self) -> &'static str {
        match self {
            Language::En => include_str!("../../assets/lang/en.ftl"),
            Language::Nl => include_str!("../../assets/lang/nl.ftl"),
        }
    }

    /// How the language writes a number: its decimal sign and the sign between thousands.
    fn number_signs(self) -> (char, char) {
        match self {
            Language::En => ('.', ','),
            Language::Nl => (',', '.'),
        }
    }

    fn bundle(self) -> FluentBundle<FluentResource> {
        // The catalogues are part of the program: one that does not parse is a bug a test catches.
        let resource = FluentResource::try_new(self.catalogue().to_owned())
            .unwrap_or_else(|(_, errors)| panic!("{}.ftl is not valid Fluent: {errors:?}", self.key()));
        let code = self.key().parse().expect("a language code of printready's is valid");
        let mut bundle = FluentBundle::new_concurrent(vec![code]);
        // The marks Fluent puts around each value for right-to-left scripts would show as boxes
        // in egui and in a terminal; neither language needs them.
        bundle.set_use_isolating(false);
        let formatter: fn(&FluentValue, &_) -> Option<String> = match self {
            Language::En => |value, _| number_in(value, Language::En),
            Language::Nl => |value, _| number_in(value, Language::Nl),
        };
        bundle.set_formatter(Some(formatter));
        bundle.add_resource(resource).unwrap_or_else(|errors| panic!("{}.ftl: {errors:?}", self.key()));
        bundle
    }
}

/// A number as `language` writes it: its decimals as the value asks, and the thousands apart
/// from five digits on (so a year or a 4-digit count stays whole, as both languages' style
/// guides prefer).
fn number_in(value: &FluentValue, language: Language) -> Option<String> {
    let FluentValue::Number(number) = value else { return None };
    let (decimal_sign, thousands_sign) = language.number_signs();
    let decimals = number.options.minimum_fraction_digits.unwrap_or(0);
    let text = format!("{:.*}", decimals, number.value);
    let (whole, fraction) = text.split_once('.').map_or((text.as_str(), None), |(w, f)| (w, Some(f)));
    let (sign, digits) = whole.strip_prefix('-').map_or(("", whole), |d| ("-", d));
    let mut out = sign.to_owned();
    for (i, digit) in digits.chars().enumerate() {
        if digits.len() >= 5 && i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(thousands_sign);
        }
        out.push(digit);
    }
    if let Some(fraction) = fraction {
        out.push(decimal_sign);
        out += fraction;
    }
    Some(out)
}

/// What a message is filled with: a whole number (a count chooses the plural by it), a figure with
/// its number of decimals (written with the language's decimal sign; 1.0 is plural, as both
/// languages say it), or words.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Integer(i64),
    Figure { value: f64, decimals: usize },
    Words(String),
}

/// `value` rounded to `decimals` decimals.
pub fn figure(value: f64, decimals: usize) -> Value {
    Value::Figure { value, decimals }
}

impl From<usize> for Value {
    fn from(n: usize) -> Value {
        Value::Integer(n as i64)
    }
}

impl From<u64> for Value {
    fn from(n: u64) -> Value {
        Value::Integer(n as i64)
    }
}

impl From<u32> for Value {
    fn from(n: u32) -> Value {
        Value::Integer(n.into())
    }
}

impl From<i64> for Value {
    fn from(n: i64) -> Value {
        Value::Integer(n)
    }
}

impl From<String> for Value {
    fn from(words: String) -> Value {
        Value::Words(words)
    }
}

impl From<&str> for Value {
    fn from(words: &str) -> Value {
        Value::Words(words.to_owned())
    }
}

impl Value {
    fn fluent(&self) -> FluentValue<'_> {
        match self {
            Value::Integer(n) => FluentValue::Number(FluentNumber::new(*n as f64, FluentNumberOptions::default())),
            Value::Figure { value, decimals } => {
                let options = FluentNumberOptions {
                    minimum_fraction_digits: Some(*decimals),
                    maximum_fraction_digits: Some(*decimals),
                    ..FluentNumberOptions::default()
                };
                // Rounded here so that the plural is chosen by the figure as written.
                let scale = 10f64.powi(*decimals as i32);
                FluentValue::Number(FluentNumber::new((value * scale).round() / scale, options))
            }
            Value::Words(words) => FluentValue::String(words.as_str().into()),
        }
    }
}

/// The words of one language; a message it lacks is said in English.
#[derive(Resource, Clone)]
pub struct Texts {
    language: Language,
    words: Arc<FluentBundle<FluentResource>>,
    english: Arc<FluentBundle<FluentResource>>,
}

impl Default for Texts {
    fn default() -> Self {
        Texts::of(Language::En)
    }
}

impl std::fmt::Debug for Texts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Texts").field("language", &self.language).finish_non_exhaustive()
    }
}

impl Texts {
    pub fn of(language: Language) -> Texts {
        Texts { language, words: Arc::new(language.bundle()), english: Arc::new(Language::En.bundle()) }
    }

    /// The message `key`, which has no variables.
    pub fn get(&self, key: &str) -> String {
        self.fill(key, &[])
    }

    /// The message `key` with its variables filled; the key itself where no catalogue has it.
    pub fn fill(&self, key: &str, values: &[(&str, Value)]) -> String {
        let Some((bundle, pattern)) = [&self.words, &self.english]
            .into_iter()
            .find_map(|bundle| Some((bundle, bundle.get_message(key)?.value()?)))
        else {
            return key.to_owned();
        };
        let mut args = FluentArgs::with_capacity(values.len());
        for (name, value) in values {
            args.set(*name, value.fluent());
        }
        // A variable left out is written as `{$name}`, which the catalogue test looks for.
        let mut errors = Vec::new();
        bundle.format_pattern(pattern, Some(&args), &mut errors).into_owned()
    }
}

#[cfg(test)]
pub(crate) mod catalogue {
    //! The messages of a catalogue and the variables each one uses, from its syntax tree.

    use super::Language;
    use fluent_syntax::ast::{Entry, Expression, InlineExpression, Pattern, PatternElement};
    use std::collections::BTreeSet;

    /// Each message's name and the names of its variables, sorted.
    pub(crate) fn messages(language: Language) -> Vec<(String, Vec<String>)> {
        let resource = fluent_syntax::parser::parse(language.catalogue()).expect("the catalogue parses");
        let mut messages: Vec<(String, Vec<String>)> = resource
            .body
            .iter()
            .filter_map(|entry| match entry {
                Entry::Message(message) => {
                    let mut names = BTreeSet::new();
                    message.value.iter().for_each(|pattern| variables_of_pattern(pattern, &mut names));
                    Some((message.id.name.to_owned(), names.into_iter().collect()))
                }
                _ => None,
            })
            .collect();
        messages.sort();
        messages
    }

    fn variables_of_pattern(pattern: &Pattern<&str>, names: &mut BTreeSet<String>) {
        for element in &pattern.elements {
            if let PatternElement::Placeable { expression } = element {
                variables_of_expression(expression, names);
            }
        }
    }

    fn variables_of_expression(expression: &Expression<&str>, names: &mut BTreeSet<String>) {
        match expression {
            Expression::Inline(inline) => variables_of_inline(inline, names),
            Expression::Select { selector, variants } => {
                variables_of_inline(selector, names);
                variants.iter().for_each(|variant| variables_of_pattern(&variant.value, names));
            }
        }
    }

    fn variables_of_inline(inline: &InlineExpression<&str>, names: &mut BTreeSet<String>) {
        match inline {
            InlineExpression::VariableReference { id } => {
                names.insert(id.name.to_owned());
            }
            InlineExpression::Placeable { expression } => variables_of_expression(expression, names),
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dutch_has_every_english_message_with_the_same_variables() {
        assert_eq!(catalogue::messages(Language::Nl), catalogue::messages(Language::En));
    }

    #[test]
    fn variables_are_filled_and_a_missing_message_is_its_key() {
        let texts = Texts::of(Language::Nl);
        assert_eq!(texts.fill("minutes_ago", &[("minutes", 5usize.into())]), "5 min geleden");
        assert_eq!(texts.get("no such key"), "no such key");
    }

    #[test]
    fn each_language_writes_numbers_its_own_way() {
        let [en, nl] = [Language::En, Language::Nl];
        let written = |language, value: Value| number_in(&value.fluent(), language).unwrap();
        assert_eq!(written(en, figure(1.25, 1)), "1.3");
        assert_eq!(written(nl, figure(1.5, 1)), "1,5");
        assert_eq!(written(nl, figure(-0.25, 2)), "-0,25");
        assert_eq!(written(en, 1234usize.into()), "1234");
        assert_eq!(written(en, 16448usize.into()), "16,448");
        assert_eq!(written(nl, 1234567usize.into()), "1.234.567");
        assert_eq!(written(nl, figure(12345.678, 1)), "12.345,7");
    }
}
