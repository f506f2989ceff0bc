//! The text layer: the app's words in English and Dutch, and the one place that turns the core's
//! figures into sentences for the panel, the class report and the command line.

pub mod lang;
pub mod problems;
pub mod summary;
pub mod words;

#[cfg(test)]
mod every_message;
#[cfg(test)]
mod every_sentence;
