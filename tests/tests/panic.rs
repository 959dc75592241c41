//! Panic safety through a built library: the test-only `fmu_panic` FMU (same generic
//! FMI layer as the shipped ones, see `tests/fmu-panic`) panics inside its model on
//! demand. Each panic must come back as `fmi2Error` with a log line naming the call and
//! the panic message, leave the instance in `error` (where reset still works) and
//! leave the host process running. A source-code FMU's library (`CRANE_FMU_FROM_SOURCES`
//! set: scripts/check-sources.sh runs this suite against the sanitized source builds)
//! traps on a panic instead, and the trapped instance refuses every call but being freed
//! (docs/portability.md, "Source-code FMUs"): that is checked in place of the reset.

use crane_fmu_tests::host::{ERROR, Host, OK, logged};
use std::ptr::null_mut;

const H: f64 = 1e-3;

/// The library under test is built from a source-code FMU's sources.
fn from_sources() -> bool {
    std::env::var_os("CRANE_FMU_FROM_SOURCES").is_some()
}

#[test]
fn a_panic_in_any_model_callback_becomes_an_error_status_and_a_log_line() {
    let host = Host::panic_fmu();
    let lib = &host.lib;
    let trigger = host.vr("trigger");
    let y = host.vr("y");
    // (trigger value, the call that panics, what the log line must contain)
    type Provoke = fn(&Host, *mut std::ffi::c_void) -> u32;
    let cases: [(f64, &str, Provoke); 4] = [
        // SAFETY (every entry): a live instance in step complete at t = 0.
        (1.0, "fmi2DoStep", |h, c| unsafe {
            h.lib.fmi2DoStep(c, 0.0, H, 1)
        }),
        (2.0, "fmi2GetReal", |h, c| unsafe {
            h.lib.fmi2GetReal(c, &h.vr("y"), 1, &mut 0.0)
        }),
        (4.0, "fmi2SetReal", |h, c| unsafe {
            h.lib.fmi2SetReal(c, &h.vr("trigger"), 1, &4.0)
        }),
        (5.0, "fmi2SerializedFMUstateSize", |h, c| unsafe {
            let mut state = null_mut();
            assert_eq!(h.lib.fmi2GetFMUstate(c, &mut state), OK);
            let mut size = 0;
            let status = h.lib.fmi2SerializedFMUstateSize(c, state, &mut size);
            let freed = h.lib.fmi2FreeFMUstate(c, &mut state);
            // A trapped instance refuses it (its states go with the instance).
            assert_eq!(freed, if from_sources() { ERROR } else { OK });
            status
        }),
    ];
    for (value, call, provoke) in cases {
        let name = format!("panic-{call}");
        let c = host.instantiate(&name);
        // SAFETY: live instance; one value per array.
        unsafe {
            assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(lib.fmi2EnterInitializationMode(c), OK);
            assert_eq!(lib.fmi2ExitInitializationMode(c), OK);
            if value != 4.0 {
                assert_eq!(lib.fmi2SetReal(c, &trigger, 1, &value), OK);
            }
        }
        assert_eq!(provoke(&host, c), ERROR, "{call}");
        let lines = logged(&name);
        assert!(
            lines
                .iter()
                .any(|m| m.starts_with(call) && m.contains("internal error (panic): test panic")),
            "{call}: {lines:?}"
        );
        if from_sources() {
            assert!(
                lines
                    .iter()
                    .any(|m| m.contains("this instance refuses every call but being freed")),
                "{call}: {lines:?}"
            );
            // SAFETY: live (trapped) instance, freed once.
            unsafe {
                assert_eq!(lib.fmi2DoStep(c, 0.0, H, 1), ERROR, "{call}: trapped");
                assert_eq!(lib.fmi2Reset(c), ERROR, "{call}: trapped, no reset");
                lib.fmi2FreeInstance(c);
            }
            continue;
        }
        // SAFETY: live instance.
        unsafe {
            assert_eq!(lib.fmi2DoStep(c, 0.0, H, 1), ERROR, "{call}: in error now");
            // Reset brings it back, and it steps again.
            assert_eq!(lib.fmi2Reset(c), OK);
            assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(lib.fmi2EnterInitializationMode(c), OK);
            assert_eq!(lib.fmi2ExitInitializationMode(c), OK);
            assert_eq!(lib.fmi2DoStep(c, 0.0, H, 1), OK);
            let mut steps = 0.0;
            assert_eq!(lib.fmi2GetReal(c, &y, 1, &mut steps), OK);
            assert_eq!(steps, 1.0);
            lib.fmi2FreeInstance(c);
        }
    }

    // A panic while leaving initialisation mode.
    let c = host.instantiate("panic-init");
    // SAFETY: live instance; one value per array.
    unsafe {
        assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(lib.fmi2EnterInitializationMode(c), OK);
        assert_eq!(lib.fmi2SetReal(c, &trigger, 1, &3.0), OK);
        assert_eq!(lib.fmi2ExitInitializationMode(c), ERROR);
        lib.fmi2FreeInstance(c);
    }
    assert!(
        logged("panic-init")
            .iter()
            .any(|m| m.contains("fmi2ExitInitializationMode: internal error (panic)")),
        "{:?}",
        logged("panic-init")
    );
}

/// The library silences its own panic hook: a panic reaches the host as a status and a
/// log line, never as text on the host's stderr. Checked in a child process (this test
/// binary run again for this test alone), whose stderr the parent reads.
#[test]
fn a_panic_prints_nothing_on_the_hosts_stderr() {
    const CHILD: &str = "CRANE_PANIC_STDERR_CHILD";
    if std::env::var_os(CHILD).is_some() {
        let host = Host::panic_fmu();
        let c = host.instantiate("panic-stderr");
        // SAFETY: live instance; one value per array.
        let status = unsafe {
            assert_eq!(host.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(host.lib.fmi2EnterInitializationMode(c), OK);
            assert_eq!(host.lib.fmi2ExitInitializationMode(c), OK);
            assert_eq!(host.lib.fmi2SetReal(c, &host.vr("trigger"), 1, &1.0), OK);
            let status = host.lib.fmi2DoStep(c, 0.0, H, 1);
            host.lib.fmi2FreeInstance(c);
            status
        };
        assert_eq!(status, ERROR);
        println!(
            "child: doStep gave {status}, logged {:?}",
            logged("panic-stderr")
        );
        return;
    }
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "a_panic_prints_nothing_on_the_hosts_stderr",
            "--exact",
            "--nocapture",
        ])
        .env(CHILD, "1")
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "child failed: {stdout}\n{stderr}");
    assert!(
        stdout.contains("child: doStep gave") && stdout.contains("internal error (panic)"),
        "the child's panic did not happen: {stdout}"
    );
    assert!(
        !stderr.contains("panicked") && !stderr.contains("test panic"),
        "the panic reached stderr: {stderr}"
    );
}
