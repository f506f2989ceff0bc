//! Every message of both catalogues filled with the counts 0, 1, 2 and 5 and with a decimal:
//! none leaves a variable unfilled; and where a message says a count, its singular and its plural
//! are the grammatical forms of each language (a table written by hand). That both catalogues have
//! the same messages and variables is `lang`'s test.

use super::lang::{Language, Texts, Value, catalogue, figure};

#[test]
fn every_message_fills_every_variable_with_any_count_or_a_decimal() {
    for language in [Language::En, Language::Nl] {
        let t = Texts::of(language);
        for (key, names) in catalogue::messages(language) {
            for value in [Value::Integer(0), Value::Integer(1), Value::Integer(2), Value::Integer(5), figure(1.5, 1)] {
                let values: Vec<(&str, Value)> = names.iter().map(|n| (n.as_str(), value.clone())).collect();
                let said = t.fill(&key, &values);
                assert!(
                    !said.contains(['{', '}', '$']) && !said.trim().is_empty(),
                    "{language:?} {key} with {value:?}: \"{said}\""
                );
            }
        }
    }
}

#[test]
fn counts_are_said_in_the_singular_for_one_and_the_plural_otherwise_in_both_languages() {
    use Language::{En, Nl};
    let n = |count: usize| Value::Integer(count as i64);
    let summary = |models, attention, unreadable, ready| {
        vec![
            ("models", n(models)),
            ("folders", "klas".into()),
            ("size_mm", n(120)),
            ("attention", n(attention)),
            ("unreadable", n(unreadable)),
            ("ready", n(ready)),
        ]
    };
    // The language, the message, its variables, and the sentence it must be.
    type Case<'a> = (Language, &'a str, Vec<(&'a str, Value)>, &'a str);
    let cases: Vec<Case> = vec![
        (En, "pieces_floating", vec![("floating", n(1))], "One of them floats in the air."),
        (En, "pieces_floating", vec![("floating", n(2))], "2 of them float in the air."),
        (Nl, "pieces_floating", vec![("floating", n(1))], "Daarvan zweeft er één in de lucht."),
        (Nl, "pieces_floating", vec![("floating", n(2))], "Daarvan zweven er 2 in de lucht."),
        (Nl, "pieces_floating", vec![("floating", n(5))], "Daarvan zweven er 5 in de lucht."),
        (
            En,
            "too_thin",
            vec![("places", n(1)), ("thinnest_mm", figure(0.35, 2))],
            "One place is too thin to print: 0.35 mm (the orange dot).",
        ),
        (
            Nl,
            "too_thin",
            vec![("places", n(3)), ("thinnest_mm", figure(0.35, 2))],
            "3 plekken zijn te dun om te printen, de dunste 0,35 mm (oranje stippen).",
        ),
        (En, "stands", vec![("degrees", n(1))], "It stands: you must tilt it 1 degree before it falls over."),
        (
            En,
            "stands",
            vec![("degrees", figure(1.0, 1))],
            "It stands: you must tilt it 1.0 degrees before it falls over.",
        ),
        (Nl, "sim_fell", vec![("degrees", n(1))], "Het viel om en ligt 1 graad scheef."),
        (Nl, "sim_fell", vec![("degrees", figure(12.46, 1))], "Het viel om en ligt 12,5 graden scheef."),
        (En, "hours_ago", vec![("hours", n(1))], "1 hour ago"),
        (Nl, "days_ago", vec![("days", n(1))], "1 dag geleden"),
        (Nl, "days_ago", vec![("days", n(3))], "3 dagen geleden"),
        (
            En,
            "report_summary",
            summary(1, 1, 0, 0),
            "1 model from klas, printed 120 mm long: 1 needs the child's attention, 0 could not be read, 0 are ready to print.",
        ),
        (
            Nl,
            "report_summary",
            summary(5, 1, 1, 3),
            "5 modellen uit klas, geprint op 120 mm lang: 1 heeft aandacht van het kind nodig, 1 kon niet gelezen worden, 3 zijn klaar om te printen.",
        ),
        (
            Nl,
            "restore_text",
            vec![("corrections", n(1)), ("when", "zojuist".into())],
            "printready bewaarde 1 verbetering aan dit model toen het laatst sloot (zojuist).",
        ),
        (En, "cleaned_degenerate", vec![("triangles", n(1))], "1 triangle whose corners weld together ignored"),
        (
            En,
            "summary_model",
            vec![
                ("file", "a.obj".into()),
                ("verdict", "ok".into()),
                ("triangles", n(1)),
                ("vertices", n(1)),
                ("parts", n(2)),
                ("x_mm", figure(1.0, 1)),
                ("y_mm", figure(2.0, 1)),
                ("z_mm", figure(16448.0, 1)),
            ],
            "a.obj: ok, 1 triangle, 1 vertex, 2 parts, 1.0 x 2.0 x 16,448.0 mm",
        ),
        (Nl, "repaired_gaps", vec![("pairs", n(1))], "1 paar stukken dat een haar uit elkaar stond vastgemaakt"),
        (Nl, "problem_too_short", vec![("bytes", n(1))], "te kort voor een STL-bestand (1 byte)"),
    ];
    let wrong: Vec<String> = cases
        .iter()
        .filter_map(|(language, key, values, expected)| {
            let said = Texts::of(*language).fill(key, values);
            (said != *expected).then(|| format!("{language:?} {key}: \"{said}\", not \"{expected}\""))
        })
        .collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
