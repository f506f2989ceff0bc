//! Whether a window really opens and draws here: the doctor runs this binary again with the
//! hidden `--window-check`, which opens a small window, draws a few frames and exits; a display
//! named in the environment that nothing answers on, or no graphics to draw with, fails it.

use super::window_display;
use bevy::prelude::*;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Frames drawn before the check says the window works.
const FRAMES: u32 = 3;
/// Longer than a window takes to open with software rendering.
const WAIT: Duration = Duration::from_secs(60);

/// `--window-check`: a small window, a few frames, exit 0.
pub(super) fn open_one_window() -> u8 {
    let window = Window { title: "printready: window check".into(), resolution: (64, 64).into(), ..default() };
    let plugins = DefaultPlugins.set(WindowPlugin { primary_window: Some(window), ..default() });
    let exit = App::new()
        .add_plugins(plugins)
        .add_systems(Startup, |mut commands: Commands| {
            commands.spawn(Camera2d);
        })
        .add_systems(Update, |mut frames: Local<u32>, mut exit: MessageWriter<AppExit>| {
            *frames += 1;
            if *frames == FRAMES {
                exit.write(AppExit::Success);
            }
        })
        .run();
    crate::exit_status(exit)
}

/// The display a window opened and drew on, or why none did.
pub(super) fn window_opens() -> Result<String, String> {
    let display = window_display()?;
    let exe = std::env::current_exe().map_err(|e| format!("cannot find printready itself: {e}"))?;
    let mut child = Command::new(exe)
        .arg("--window-check")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start a window check: {e}"))?;
    let started = Instant::now();
    while child.try_wait().map_err(|e| e.to_string())?.is_none() {
        if started.elapsed() > WAIT {
            let _ = child.kill();
            return Err(format!("a window on the {display} did not open within {} s", WAIT.as_secs()));
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let output = child.wait_with_output().map_err(|e| e.to_string())?;
    if output.status.success() {
        return Ok(display);
    }
    let said = String::from_utf8_lossy(&output.stderr);
    let why = said.lines().rfind(|l| l.contains("panicked") || l.contains("rror")).unwrap_or("no reason given");
    Err(format!("a window on the {display} did not open ({})", why.trim()))
}
