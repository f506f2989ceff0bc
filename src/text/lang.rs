//! The words in English and Dutch, from `assets/lang/{en,nl}.toml`: the language `--lang`
//! names, or the system's (`LC_ALL`, `LC_MESSAGES`, `LANG`), English otherwise.

use bevy::prelude::*;
use std::collections::HashMap;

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

    /// The name `--lang` takes.
    pub fn key(self) -> &'static str {
        match self {
            Language::En => "en",
            Language::Nl => "nl",
        }
    }

    fn file(self) -> &'static str {
        match self {
            Language::En => include_str!("../../assets/lang/en.toml"),
            Language::Nl => include_str!("../../assets/lang/nl.toml"),
        }
    }
}

/// The words of one language; a key it lacks falls back to English.
#[derive(Resource, Clone, Debug)]
pub struct Texts {
    words: HashMap<String, String>,
    english: HashMap<String, String>,
}

impl Default for Texts {
    fn default() -> Self {
        Texts::of(Language::En)
    }
}

fn parse(file: &str) -> HashMap<String, String> {
    // The files are part of the program: one that does not parse is a bug a test catches.
    toml::from_str(file).expect("a language file of printready's is valid TOML")
}

impl Texts {
    pub fn of(language: Language) -> Texts {
        Texts { words: parse(language.file()), english: parse(Language::En.file()) }
    }

    /// The words for `key`.
    pub fn get<'a>(&'a self, key: &'a str) -> &'a str {
        self.words.get(key).or_else(|| self.english.get(key)).map_or(key, String::as_str)
    }

    /// The words for `key` with each `{name}` replaced by its value.
    pub fn fill(&self, key: &str, values: &[(&str, String)]) -> String {
        values.iter().fold(self.get(key).to_owned(), |text, (name, value)| text.replace(&format!("{{{name}}}"), value))
    }

    /// The keys of a language, and the placeholders of each: every language must have English's.
    pub fn placeholders(language: Language) -> Vec<(String, Vec<String>)> {
        let mut keys: Vec<(String, Vec<String>)> = parse(language.file())
            .into_iter()
            .map(|(key, text)| {
                let mut names: Vec<String> =
                    text.split('{').skip(1).filter_map(|s| s.split_once('}')).map(|(n, _)| n.to_owned()).collect();
                names.sort();
                (key, names)
            })
            .collect();
        keys.sort();
        keys
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dutch_has_every_english_key_with_the_same_placeholders() {
        assert_eq!(Texts::placeholders(Language::Nl), Texts::placeholders(Language::En));
    }

    #[test]
    fn placeholders_are_filled() {
        let texts = Texts::of(Language::Nl);
        assert_eq!(texts.fill("minutes_ago", &[("n", "5".to_owned())]), "5 min geleden");
        assert_eq!(texts.get("no such key"), "no such key");
    }
}
