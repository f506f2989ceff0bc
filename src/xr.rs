//! The xr plugin's start: a headset session when an OpenXR runtime is there, the flat screen when
//! not (said once), `--flat` to keep to the flat screen and `--xr` to make a missing runtime an
//! error.

use std::fmt;

/// What the command line asks for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum XrChoice {
    /// A headset if there is one.
    #[default]
    Auto,
    /// The flat screen (`--flat`).
    Flat,
    /// A headset or an error (`--xr`).
    Required,
}

/// Where the app runs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Display {
    /// In a headset, through this OpenXR runtime.
    Headset { runtime: String },
    /// On the flat screen, and why.
    FlatScreen { because: String },
}

impl fmt::Display for Display {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Display::Headset { runtime } => write!(f, "printready: in the headset, through {runtime}"),
            Display::FlatScreen { because } => write!(f, "printready: on the flat screen ({because})"),
        }
    }
}

/// Where to run, given the choice and what `probe` says of the OpenXR runtime (its name, or why
/// there is none). An error only when `--xr` asked for a runtime that is not there.
pub fn choose(choice: XrChoice, probe: impl FnOnce() -> Result<String, String>) -> Result<Display, String> {
    match choice {
        XrChoice::Flat => Ok(Display::FlatScreen { because: "--flat".to_owned() }),
        XrChoice::Auto => Ok(match probe() {
            Ok(runtime) => Display::Headset { runtime },
            Err(why) => Display::FlatScreen { because: why },
        }),
        XrChoice::Required => probe()
            .map(|runtime| Display::Headset { runtime })
            .map_err(|why| format!("--xr needs an OpenXR runtime and a headset: {why}")),
    }
}

/// The OpenXR runtime of this computer, by name and version, or why there is none.
pub fn probe_runtime() -> Result<String, String> {
    // SAFETY: loading the system's OpenXR loader library, as bevy_mod_openxr does itself.
    let entry = unsafe { openxr::Entry::load() }.map_err(|e| format!("no OpenXR loader: {e}"))?;
    let available = entry.enumerate_extensions().map_err(|e| format!("no OpenXR runtime: {e}"))?;
    if !available.khr_vulkan_enable2 {
        return Err("the OpenXR runtime cannot draw with Vulkan (XR_KHR_vulkan_enable2)".to_owned());
    }
    let app = openxr::ApplicationInfo { application_name: "printready", ..Default::default() };
    let instance = entry
        .create_instance(&app, &openxr::ExtensionSet::default(), &[])
        .map_err(|e| format!("the OpenXR runtime does not start: {e}"))?;
    let properties = instance.properties().map_err(|e| format!("the OpenXR runtime does not answer: {e}"))?;
    Ok(format!("{} {}", properties.runtime_name, properties.runtime_version))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_choice_and_the_runtime_decide_where_it_runs() {
        let none = || Err("no OpenXR loader".to_owned());
        let monado = || Ok("Monado 25.0".to_owned());
        assert_eq!(choose(XrChoice::Auto, monado), Ok(Display::Headset { runtime: "Monado 25.0".to_owned() }));
        assert_eq!(choose(XrChoice::Auto, none), Ok(Display::FlatScreen { because: "no OpenXR loader".to_owned() }));
        assert_eq!(choose(XrChoice::Flat, monado), Ok(Display::FlatScreen { because: "--flat".to_owned() }));
        assert_eq!(
            choose(XrChoice::Required, none),
            Err("--xr needs an OpenXR runtime and a headset: no OpenXR loader".to_owned())
        );
    }
}
