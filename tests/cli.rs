//! The `printready` command line, run as a user runs it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn printready(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_printready")).args(args).output().unwrap()
}

fn asset(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models").join(name).display().to_string()
}

fn sample() -> String {
    asset("seesaw.obj")
}

fn schema() -> jsonschema::Validator {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("schema/report.schema.json");
    let schema: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    jsonschema::validator_for(&schema).unwrap()
}

fn assert_valid(json: &serde_json::Value) {
    let validator = schema();
    let errors: Vec<String> = validator.iter_errors(json).map(|e| format!("{e} at {}", e.instance_path)).collect();
    assert!(errors.is_empty(), "report does not match the schema:\n{}\n{json:#}", errors.join("\n"));
}

fn stdout_json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)))
}

#[test]
fn check_json_matches_the_schema_and_the_model() {
    let out = printready(&["check", "--json", &sample()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let json = stdout_json(&out);
    assert_valid(&json);
    let m = &json["models"][0]["model"];
    assert_eq!(m["triangles"], 24);
    assert_eq!(m["vertices"], 16);
    assert_eq!(m["parts"], 2);
    assert_eq!(m["closed"], true);
    assert_eq!(m["size_mm"], serde_json::json!([100.0, 34.0, 24.0]));
    assert_eq!(json["models"][0]["approved"], true);
    // The same file gives the same report on every run.
    assert_eq!(printready(&["check", "--json", &sample()]).stdout, out.stdout);
}

#[test]
fn a_model_in_two_pieces_is_rejected_and_says_where() {
    let out =
        printready(&["check", "--json", "--size-mm", "60", &asset("edge-towers.obj"), &asset("floating-roof.obj")]);
    assert_eq!(out.status.code(), Some(1));
    let json = stdout_json(&out);
    assert_valid(&json);
    let towers = &json["models"][0]["connectedness"];
    assert_eq!((towers["groups_modelled"].as_u64(), towers["groups"].as_u64()), (Some(1), Some(2)));
    assert_eq!(towers["weak_joints"][0]["kind"], "edge");
    assert_eq!(towers["weak_joints"][0]["position_mm"], serde_json::json!([30.0, 30.0, 30.0]));
    assert_eq!(json["models"][1]["connectedness"]["floating_groups"], 1);

    let text = String::from_utf8_lossy(&printready(&["check", &asset("edge-towers.obj")]).stdout).into_owned();
    assert!(
        text.contains("connectedness: It prints as 2 pieces: one comes loose from the main one")
            && text.contains("They meet only at an edge, at (50.1, 50.1, 50.1) mm."),
        "{text}"
    );
}

#[test]
fn check_lang_nl_says_the_summaries_in_dutch_with_the_singular_for_one_and_decimal_commas() {
    let out = printready(&["check", "--lang", "nl", "--size-mm", "60", &asset("floating-roof.obj")]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("floating-roof.obj: afgekeurd, "), "{text}");
    assert!(
        text.contains("  samenhang: Het wordt geprint als 2 stukken: één zit los van het hoofddeel, op ("),
        "{text}"
    );
    assert!(text.contains(" mm. Daarvan zweeft er één in de lucht.\n"), "{text}");
    // At 60 mm it falls at a touch: the tilt it takes, in degrees with a decimal comma.
    let balance = text.lines().find(|l| l.starts_with("  evenwicht: Het valt om bij een tikje: ")).expect(&text);
    let degrees = balance.split(" graden kantelen is al genoeg.").next().unwrap().rsplit(' ').next().unwrap();
    assert!(degrees.contains(',') && degrees.replace(',', ".").parse::<f64>().is_ok(), "{balance}");
    // Over one of its long sides on the build plate: the frame is symmetric, so which one is a tie.
    let long_sides = ["(0,0; 0,0; 0,0) mm tot (51,4; 0,0; 0,0) mm.", "(51,4; 0,0; 5,1) mm tot (0,0; 0,0; 5,1) mm."];
    assert!(
        long_sides.iter().any(|side| balance.contains(&format!(" Het kantelt over de rand van {side}"))),
        "{balance}"
    );
    assert!(balance.ends_with(" Nodig is een kanteling van minstens 5,0 graden."), "{balance}");
    // The same check in English, and the JSON document the same in either language.
    let english = String::from_utf8_lossy(
        &printready(&["check", "--lang", "en", "--size-mm", "60", &asset("floating-roof.obj")]).stdout,
    )
    .into_owned();
    assert!(english.contains(" mm. One of them floats in the air.\n"), "{english}");
    let json = |lang| printready(&["check", "--json", "--lang", lang, &asset("floating-roof.obj")]).stdout;
    assert_eq!(json("nl"), json("en"));
}

#[test]
fn a_model_that_falls_is_rejected_with_the_edge_it_tips_over() {
    let out = printready(&["check", "--json", "--size-mm", "150", &asset("leaning-tower.obj")]);
    assert_eq!(out.status.code(), Some(1));
    let json = stdout_json(&out);
    assert_valid(&json);
    let balance = &json["models"][0]["balance"];
    assert_eq!(balance["approved"], false);
    assert!(balance["margin_mm"].as_f64().unwrap() < 0.0);
    // Five 30 mm cubes, each 12 mm further: the centre of mass is at x = 39, over the foot's edge x = 30.
    assert_eq!(balance["com_solid_mm"][0], 39.0);
    assert_eq!(balance["tip_edge_mm"][0][0], 30.0);
    let text = String::from_utf8_lossy(&printready(&["check", "--size-mm", "150", &asset("leaning-tower.obj")]).stdout)
        .into_owned();
    assert!(text.contains("balance: It falls over: its weight is 9.0 mm past the edge it stands on. It tips over the edge from (30.0, "), "{text}");
}

#[test]
fn check_suggest_lists_fixes_in_the_schema() {
    let models = [asset("floating-roof.obj"), asset("leaning-tower.obj"), asset("thin-wall.obj")];
    let out = printready(&["check", "--json", "--suggest", &models[0], &models[1], &models[2]]);
    let json = stdout_json(&out);
    assert_valid(&json);
    assert_eq!(json["models"][0]["suggestions"][0]["kind"], "strut");
    assert_eq!(json["models"][1]["suggestions"][0]["kind"], "pedestal");
    assert_eq!(json["models"][2]["suggestions"][0]["kind"], "thicken");
    let text =
        String::from_utf8_lossy(&printready(&["check", "--suggest", &asset("floating-roof.obj")]).stdout).into_owned();
    assert!(text.contains("suggestion: Join piece 2 to the rest with a "), "{text}");
}

#[test]
fn check_timings_gives_each_stage_and_the_peak_memory_on_stderr_and_leaves_the_report_alone() {
    let plain = printready(&["check", "--json", "--suggest", &sample()]);
    let timed = printready(&["check", "--json", "--suggest", "--timings", &sample()]);
    assert_eq!(timed.status.code(), Some(0));
    assert_eq!(stdout_json(&timed), stdout_json(&plain), "the same report");
    let stderr = String::from_utf8_lossy(&timed.stderr);
    assert!(stderr.contains("seesaw.obj: ") && stderr.contains(" s in all, peak memory "), "{stderr}");
    for stage in [
        "read",
        "weld and clean",
        "solid",
        "connectedness",
        "print density",
        "balance",
        "thickness",
        "sections",
        "section loads",
        "finite elements",
        "buckling",
        "thesis baseline",
        "suggestions",
    ] {
        assert!(stderr.lines().any(|l| l.trim_start().starts_with(stage) && l.ends_with(" s")), "{stage}: {stderr}");
    }
    assert!(plain.stderr.is_empty(), "no timings unless asked: {}", String::from_utf8_lossy(&plain.stderr));
}

#[test]
fn fix_auto_makes_the_test_models_printable() {
    let dir = tempfile::tempdir().unwrap();
    // The roof's shortest strut joins it at one corner, where it would snap in a drop: a thicker
    // strut through that place follows.
    for (name, corrections) in [
        ("leaning-tower.obj", &["pedestal"][..]),
        ("overhang.obj", &["pedestal"]),
        ("floating-roof.obj", &["joins it to the main one", "would break in a drop"]),
        ("thin-wall.obj", &["thickening it"]),
    ] {
        let out_path = dir.path().join(name.replace(".obj", ".stl")).display().to_string();
        let out = printready(&["fix", &asset(name), "--auto", "-o", &out_path]);
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        assert_eq!(out.status.code(), Some(0), "{name}: {text}{}", String::from_utf8_lossy(&out.stderr));
        assert!(corrections.iter().all(|c| text.contains(c)) && text.contains(": approved"), "{name}: {text}");
        let check = printready(&["check", "--json", &out_path]);
        let json = stdout_json(&check);
        let model = &json["models"][0];
        assert_eq!(
            (&model["connectedness"]["approved"], &model["balance"]["approved"], &model["strength"]["approved"]),
            (&true.into(), &true.into(), &true.into()),
            "{name}"
        );
        assert_slicer_needs_no_repair(&out_path);
    }
}

/// A Blocks model of the shared corpus beside the project, or `None` (said) when it is absent.
fn blocks_model(relative: &str) -> Option<PathBuf> {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/corpus");
    if corpus.is_dir() {
        return Some(corpus.join("blocks/icosa-foundation__open-blocks/Assets").join(relative));
    }
    assert!(std::env::var("CI").is_err(), "corpus missing at {} under CI", corpus.display());
    eprintln!("corpus absent at {}: skipped", corpus.display());
    None
}

/// Runs a tool that checks meshes, or `None` (said) when it is not installed; `.ci/run` installs both.
fn outside_tool(program: &str, args: &[&str]) -> Option<String> {
    match Command::new(program).args(args).output() {
        Ok(out) => Some(String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr)),
        Err(_) => {
            assert!(std::env::var("CI").is_err(), "{program} missing under CI");
            eprintln!("{program} not installed: its check skipped");
            None
        }
    }
}

/// admesh finds nothing to repair in the STL file and PrusaSlicer reads one manifold part.
fn assert_slicer_needs_no_repair(stl: &str) {
    if let Some(report) = outside_tool("admesh", &[stl]) {
        let figure = |label: &str| -> Option<u64> {
            let line = report.lines().find(|l| l.trim_start().starts_with(label))?;
            line.split(':').nth(1)?.split_whitespace().next()?.parse().ok()
        };
        for label in [
            "Degenerate facets",
            "Edges fixed",
            "Facets removed",
            "Facets added",
            "Facets reversed",
            "Backwards edges",
            "Normals fixed",
        ] {
            assert_eq!(figure(label), Some(0), "{stl}: admesh {label}\n{report}");
        }
        assert_eq!(figure("Number of parts"), Some(1), "{stl}\n{report}");
    }
    if let Some(info) = outside_tool("prusa-slicer", &["--info", stl]) {
        let value = |key: &str| info.lines().find_map(|l| l.strip_prefix(key)?.trim().strip_prefix('=').map(str::trim));
        assert_eq!((value("manifold"), value("number_of_parts")), (Some("yes"), Some("1")), "{stl}\n{info}");
    }
}

#[test]
fn export_solid_of_blocks_models_leaves_the_slicer_nothing_to_repair() {
    let dir = tempfile::tempdir().unwrap();
    for model in [
        "Mogwai/Design/Models/poly-robopup/poly-robopup.obj",
        "Mogwai/Design/Models/poly-gameboy/poly-gameboy.obj",
        "Resources/Tutorial/TutorialBillboard/sign.obj",
    ] {
        let Some(path) = blocks_model(model) else { return };
        let stl = dir.path().join(path.file_name().unwrap()).with_extension("stl").display().to_string();
        let out = printready(&["export", "--solid", "--force", &path.display().to_string(), "-o", &stl]);
        assert_eq!(out.status.code(), Some(0), "{model}: {}", String::from_utf8_lossy(&out.stderr));
        assert_slicer_needs_no_repair(&stl);
    }
}

#[test]
fn unreadable_inputs_are_reported_and_the_rest_still_checked() {
    let dir = tempfile::tempdir().unwrap();
    let broken = dir.path().join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    let missing = dir.path().join("missing.stl");
    let (broken, missing) = (broken.display().to_string(), missing.display().to_string());

    let out = printready(&["check", "--json", &broken, &sample(), &missing]);
    assert_eq!(out.status.code(), Some(2));
    let json = stdout_json(&out);
    assert_valid(&json);
    let models = json["models"].as_array().unwrap();
    assert_eq!(models.len(), 3);
    assert_eq!(models[0]["error"]["line"], 4);
    assert_eq!(models[1]["approved"], true);
    assert!(models[2]["error"]["message"].as_str().unwrap().contains("cannot open"));

    let out = printready(&["check", &broken]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("broken.obj: cannot be read: line 4: a face refers to vertex 9, but the file has 3"),
        "{text}"
    );
}

#[test]
fn size_and_up_options_apply() {
    let out = printready(&["check", "--json", "--size-mm", "50", "--up", "z", &sample()]);
    let json = stdout_json(&out);
    assert_valid(&json);
    // Read as Z up the file's axes stay as written; only the print scale changes.
    assert_eq!(json["models"][0]["model"]["size_mm"], serde_json::json!([50.0, 17.0, 12.0]));
}

#[test]
fn a_bad_profile_names_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let profile = dir.path().join("p.toml");
    std::fs::write(&profile, "nozzle_mm = 0.4\ninfil = 0.3\n").unwrap();
    let out = printready(&["check", "--profile", &profile.display().to_string(), &sample()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("infil"), "{err}");
}

#[test]
fn export_writes_the_file_and_says_so_in_the_language_asked_for() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("seesaw.3mf").display().to_string();
    let out = printready(&["export", &sample(), "-o", &out_path, "--size-mm", "150", "--lang", "en"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("24 triangles, 150.0 x 36.0 x 51.0 mm"), "{text}");
    assert!(Path::new(&out_path).is_file());
    let dutch = printready(&["export", &sample(), "-o", &out_path, "--size-mm", "150", "--lang", "nl"]);
    let text = String::from_utf8_lossy(&dutch.stdout);
    assert!(text.contains(" geschreven: 24 driehoeken, 150,0 x 36,0 x 51,0 mm"), "{text}");
    let refused = printready(&["export", &asset("leaning-tower.obj"), "-o", &out_path, "--lang", "nl"]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&refused.stdout).contains("leaning-tower.obj: afgekeurd, "));
    let said = String::from_utf8_lossy(&refused.stderr);
    assert!(said.contains("niet opgeslagen omdat de controles het model afkeuren"), "{said}");

    let bad = printready(&["export", &sample(), "-o", &dir.path().join("x.gcode").display().to_string()]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains(".stl, .3mf or .obj"));
}

#[test]
fn xr_without_a_runtime_is_an_error_and_says_why() {
    // The OpenXR loader takes the runtime this names over any the system has.
    let out = Command::new(env!("CARGO_BIN_EXE_printready"))
        .args(["--xr", &sample()])
        .env("XR_RUNTIME_JSON", "/nonexistent/openxr_runtime.json")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--xr needs an OpenXR runtime"), "{err}");
}

#[test]
fn a_print_size_out_of_range_is_refused_with_the_range() {
    for size in ["1e308", "0", "nan"] {
        let out = printready(&["check", "--size-mm", size, &sample()]);
        assert_eq!(out.status.code(), Some(2), "{size}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--size-mm: target_size_mm must be from 1 to 2000"), "{size}: {err}");
    }
}

#[test]
fn simulate_json_says_what_falls_over_which_edge_in_the_schema() {
    let broken = tempfile::NamedTempFile::with_suffix(".obj").unwrap();
    std::fs::write(broken.path(), "v 0 0 nan\nf 1 2 3\n").unwrap();
    let out =
        printready(&["simulate", "--json", &asset("leaning-tower.obj"), &sample(), broken.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "an unreadable model is an error");
    let json = stdout_json(&out);
    assert_valid(&json);
    let [tower, seesaw, broken] = json["models"].as_array().unwrap().as_slice() else { panic!("{json:#}") };
    assert_eq!(tower["fell"], true);
    assert!(tower["final_tilt_deg"].as_f64().unwrap() > 45.0);
    assert!(tower["margin_mm"].as_f64().unwrap() < 0.0);
    assert_eq!(tower["tip_edge_mm"], serde_json::json!([[20.0, 0.0, 0.0], [20.0, 0.0, 20.0]]));
    assert!(tower["rest_seconds"].as_f64().unwrap() < 3.0);
    assert_eq!(seesaw["fell"], false);
    assert!(seesaw["final_tilt_deg"].as_f64().unwrap() < 1.0);
    assert_eq!(seesaw["tip_edge_mm"], serde_json::Value::Null);
    assert!(broken["error"].as_str().unwrap().contains("cannot be read"), "{broken}");

    let out = printready(&["simulate", &sample(), "--nudge"]);
    assert_eq!(out.status.code(), Some(0), "a nudged seesaw stands back up");
    assert!(String::from_utf8_lossy(&out.stdout).contains("stands"));
}

#[test]
fn simulate_refuses_seconds_it_cannot_be_asked_for() {
    for seconds in ["1e9", "61", "0", "nan"] {
        let out = printready(&["simulate", &sample(), "--seconds", seconds]);
        assert_eq!(out.status.code(), Some(2), "--seconds {seconds}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--seconds must be more than 0 and at most 60"), "{seconds}: {err}");
    }
}

/// `printready doctor --json` with no OpenXR runtime to find, under `xvfb-run` when it is given.
fn doctor(display: &str, under_xvfb: bool) -> (Output, serde_json::Value) {
    let models = asset("");
    let doctor = [env!("CARGO_BIN_EXE_printready"), "doctor", "--json", "--models", &models, "--lang", "nl"];
    let mut command = if under_xvfb { Command::new("xvfb-run") } else { Command::new(doctor[0]) };
    if under_xvfb {
        command.args(["-a", doctor[0]]);
    }
    let out = command
        .args(&doctor[1..])
        .env("DISPLAY", display)
        .env("WGPU_BACKEND", "vulkan")
        .env("XR_RUNTIME_JSON", "/nonexistent/openxr_runtime.json")
        .output()
        .unwrap();
    let json = stdout_json(&out);
    assert_valid(&json);
    (out, json)
}

#[test]
fn doctor_without_a_runtime_says_the_flat_screen_only_in_the_schema() {
    // A display named that nothing answers on: no window opens, so there is nowhere to draw.
    let (out, json) = doctor(":97", false);
    let window = &json["doctor"]["window"];
    assert_eq!(out.status.code(), Some(2), "{window:#}");
    assert!(window["problem"].as_str().unwrap().contains("did not open"), "{window:#}");
    if outside_tool("xvfb-run", &["--help"]).is_some() {
        let (out, json) = doctor(":97", true);
        let doctor = &json["doctor"];
        assert!(doctor["window"]["display"].as_str().unwrap().starts_with("X display :"), "{doctor:#}");
        if doctor["headset"]["runtime"].is_null() {
            assert_eq!(out.status.code(), Some(1), "flat screen only: {doctor:#}");
            assert_eq!(doctor["ready"], "flat_screen");
            assert!(doctor["headset"]["problem"].as_str().unwrap().contains("OpenXR"));
        }
    }
    let doctor = &json["doctor"];
    assert!(doctor["blocks"]["models"].as_u64().unwrap() >= 11, "the bundled models: {doctor:#}");
    assert_eq!(doctor["language"], "nl");

    let out = Command::new(env!("CARGO_BIN_EXE_printready"))
        .args(["doctor"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "nowhere to draw");
    assert!(String::from_utf8_lossy(&out.stdout).contains("neither DISPLAY nor WAYLAND_DISPLAY"));
}

#[test]
fn the_app_without_a_display_says_so_instead_of_panicking() {
    let out = Command::new(env!("CARGO_BIN_EXE_printready"))
        .args(["--flat", &sample()])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no display to open a window on"));
}

/// `printready report CLASS -o PAGE` with no estimates and no display: these tests are about the
/// page; .ci/run looks at it with the pictures.
fn report_without_pictures(class: &Path, page: &Path, more: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_printready"))
        .args(["report", class.to_str().unwrap(), "-o", page.to_str().unwrap(), "--estimates", "0"])
        .args(more)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap()
}

#[test]
fn report_has_a_row_per_model_the_unreadable_first_and_no_autosaves() {
    let class = tempfile::tempdir().unwrap();
    for name in ["seesaw", "leaning-tower"] {
        for ext in ["obj", "mtl"] {
            std::fs::copy(asset(&format!("{name}.{ext}")), class.path().join(format!("{name}.{ext}"))).unwrap();
        }
    }
    std::fs::write(class.path().join("broken.obj"), "v 0 0 0\nv 1 nan 0\nf 1 2 3\n").unwrap();
    std::fs::create_dir(class.path().join(".printready")).unwrap();
    std::fs::copy(asset("seesaw.obj"), class.path().join(".printready/seesaw.obj")).unwrap();
    let page = class.path().join("report.html");
    let out = report_without_pictures(class.path(), &page, &[]);
    assert_eq!(out.status.code(), Some(2), "a file could not be read: {}", String::from_utf8_lossy(&out.stderr));
    let html = std::fs::read_to_string(&page).unwrap();
    let rows: Vec<&str> = html.split("<tr class=\"model").skip(1).collect();
    assert_eq!(rows.len(), 3, "one row per model, the autosave left out");
    assert!(rows[0].contains("broken.obj") && rows[0].contains("cannot be read") && rows[0].contains("nan"));
    assert!(rows[1].contains("leaning-tower.obj") && rows[1].contains("falls over"), "then what needs attention");
    assert!(rows[2].contains("seesaw.obj") && rows[2].contains("Ready to print"));
    assert!(html.contains("the pictures are left out"));
    assert!(
        String::from_utf8_lossy(&out.stdout).contains(": 1 needs attention, 1 could not be read, 1 ready to print")
    );

    let out = report_without_pictures(class.path(), &page, &["--lang", "nl"]);
    let html = std::fs::read_to_string(&page).unwrap();
    let rows: Vec<&str> = html.split("<tr class=\"model").skip(1).collect();
    assert!(html.contains("<html lang=\"nl\">") && html.contains("3 modellen uit "), "{html}");
    assert!(html.contains("1 heeft aandacht van het kind nodig, 1 kon niet gelezen worden, 1 is klaar om te printen."));
    assert!(rows[0].contains("Dit bestand kan niet gelezen worden: regel 2: een hoekpunt heeft de coördinaat 'nan'"));
    assert!(
        rows[1].contains("Het valt om: het gewicht zit ") && rows[1].contains(" mm voorbij de rand"),
        "{}",
        rows[1]
    );
    assert!(rows[2].contains("Klaar om te printen.") && rows[2].contains(" driehoeken"), "{}", rows[2]);
    assert!(html.contains("Geen scherm om op te tekenen"));
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        said.contains(" geschreven: 1 heeft aandacht nodig, 1 kon niet gelezen worden, 1 klaar om te printen"),
        "{said}"
    );
}

#[test]
fn frames_times_each_scenario_asked_for_in_the_schema() {
    let out = printready(&["frames", "--json", "--scenario", "open the seesaw", "--scenario", "pedestal slider"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let json = stdout_json(&out);
    assert_valid(&json);
    let scenarios = json["frames"]["scenarios"].as_array().unwrap();
    let names: Vec<&str> = scenarios.iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["open the seesaw", "drag the pedestal slider"]);
    for s in scenarios {
        let ms = |key: &str| s[key].as_f64().unwrap();
        // The pedestal's 61 positions at least; the opening until its analyses are all in.
        assert!(s["frames"].as_u64().unwrap() >= 2, "{s}");
        assert!(0.0 < ms("p50_ms") && ms("p50_ms") <= ms("p99_ms") && ms("p99_ms") <= ms("worst_ms"), "{s}");
    }
    assert!(scenarios[1]["frames"].as_u64().unwrap() >= 61);
}

#[test]
fn frames_opens_the_models_of_a_folder_it_is_given() {
    let models = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/models");
    let out = printready(&["frames", "--json", "--models", models.to_str().unwrap(), "--scenario", "open cube.obj"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let json = stdout_json(&out);
    assert_valid(&json);
    let names: Vec<&str> =
        json["frames"]["scenarios"].as_array().unwrap().iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["open cube.obj"]);
}

#[test]
fn a_damaged_recording_to_replay_is_refused_with_its_line_before_any_window() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("damaged.jsonl");
    std::fs::write(&file, "{\"printready_recording\":1}\n{\"head\":null,\"hands\":[]}\nnot json\n").unwrap();
    let out = printready(&["--flat", "--replay", file.to_str().unwrap(), &sample()]);
    let said = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{said}");
    assert!(said.contains("damaged.jsonl: line 3:"), "{said}");
}

/// `from`, every file and folder in it, copied into `to`: the class folder the tests check, so
/// what printready keeps beside the models (`.printready/`) stays out of `assets/`.
fn copy_folder(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap().map(|e| e.unwrap().path()) {
        let target = to.join(entry.file_name().unwrap());
        if entry.is_dir() {
            copy_folder(&entry, &target);
        } else {
            std::fs::copy(&entry, &target).unwrap();
        }
    }
}

fn class_folder() -> tempfile::TempDir {
    let class = tempfile::tempdir().unwrap();
    copy_folder(&Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/class"), class.path());
    class
}

#[test]
fn report_of_a_blocks_class_folder_has_one_row_per_model_named_by_its_folder() {
    let class = class_folder();
    let page = class.path().join("report.html");
    let out = report_without_pictures(class.path(), &page, &[]);
    assert_eq!(out.status.code(), Some(1), "some need attention: {}", String::from_utf8_lossy(&out.stderr));
    let html = std::fs::read_to_string(&page).unwrap();
    let mut names: Vec<&str> = html
        .split("<tr class=\"model")
        .skip(1)
        .map(|row| row.split("<b>").nth(1).unwrap().split("</b>").next().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["Floating roof", "Leaning tower", "Seesaw", "overhang.glb", "slide.gltf", "thin-wall.stl"]);
    // Each model's verdicts are kept beside it for the app's Models window.
    assert!(class.path().join("Seesaw/.printready/checks/model-triangulated.obj.json").is_file());
}

#[test]
fn check_of_a_folder_checks_each_model_the_library_finds_there() {
    let class = class_folder();
    let out = printready(&["check", "--json", class.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let json = stdout_json(&out);
    let mut files: Vec<String> = json["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            let file = PathBuf::from(m["file"].as_str().unwrap());
            file.strip_prefix(class.path()).unwrap().display().to_string()
        })
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "Floating roof/model-triangulated.obj",
            "Leaning tower/model-triangulated.obj",
            "Seesaw/model-triangulated.obj",
            "overhang.glb",
            "slide.gltf",
            "thin-wall.stl"
        ]
    );
    let empty = tempfile::tempdir().unwrap();
    let out = printready(&["check", empty.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no models found in"));
}

#[test]
fn a_gltf_and_a_glb_are_checked_exported_and_fixed_like_an_obj() {
    let gltf = |name: &str| Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/gltf").join(name).display().to_string();
    let out = printready(&["check", &gltf("seesaw.gltf"), &gltf("leaning-tower.glb")]);
    let said = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "the tower falls: {said}");
    assert!(said.contains("seesaw.gltf: ok, 24 triangles") && said.contains("leaning-tower.glb: rejected"), "{said}");
    let dir = tempfile::tempdir().unwrap();
    let print = dir.path().join("seesaw.3mf");
    let out = printready(&["export", &gltf("seesaw.gltf"), "-o", print.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(print.is_file());
    let fixed = dir.path().join("tower.stl");
    let out = printready(&["fix", "--auto", &gltf("leaning-tower.glb"), "-o", fixed.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stdout));
    let out = printready(&["check", fixed.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "the fixed tower stands: {}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn a_table_on_a_slender_leg_is_rejected_for_buckling_in_the_schema() {
    let table = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/shapes/table.obj").display().to_string();
    let out = printready(&["check", "--json", "--size-mm", "64", &table]);
    assert_eq!(out.status.code(), Some(1));
    let json = stdout_json(&out);
    assert_valid(&json);
    let strength = &json["models"][0]["strength"];
    let (deciding, buckling) = (&strength["deciding"], &strength["finite_elements"]["buckling"]);
    assert_eq!((strength["approved"].as_bool(), deciding["by"].as_str()), (Some(false), Some("buckling")));
    assert_eq!(
        (&deciding["load_factor"], &deciding["position_mm"]),
        (&buckling["load_factor"], &buckling["position_mm"])
    );
    assert!(deciding["load_factor"].as_f64().unwrap() < 1.0, "{deciding}");
}
