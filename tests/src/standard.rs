//! The Co-Simulation state machine of FMI 2.0.5 (§4.2.4) as a table, transcribed from
//! the standard's text independently of the FMUs' own implementation
//! (`fmi_export::instance::Call::allowed_in`), for the conformance suite and the
//! fuzzer's oracle.

/// The states an instance of these FMUs can be in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum St {
    /// `instantiated`.
    Instantiated,
    /// `Initialization Mode`.
    InitializationMode,
    /// `stepComplete`.
    StepComplete,
    /// `terminated`.
    Terminated,
    /// `error`.
    Error,
}

/// The states in the order of the table's columns.
pub const STATES: [St; 5] = [
    St::Instantiated,
    St::InitializationMode,
    St::StepComplete,
    St::Terminated,
    St::Error,
];

/// FMI 2.0.5 §4.2.4, columns instantiated, Initialization Mode, stepComplete,
/// terminated, error ("x" and the numbered conditions count as allowed), and whether
/// every FMU here supports the function (capability flags false: input/output
/// derivatives, asynchronous steps; directional derivatives where the FMU's description
/// declares them, which the conformance suite reads; Model Exchange is not offered in
/// Co-Simulation).
pub const TABLE: [(&str, [u8; 5], bool); 43] = {
    const ALL: [u8; 5] = [1, 1, 1, 1, 1];
    const NONE: [u8; 5] = [0, 0, 0, 0, 0];
    const GET: [u8; 5] = [0, 1, 1, 1, 1];
    const SET: [u8; 5] = [1, 1, 1, 0, 0];
    const STATUS: [u8; 5] = [0, 0, 1, 1, 0];
    [
        ("fmi2GetTypesPlatform", ALL, true),
        ("fmi2GetVersion", ALL, true),
        ("fmi2SetDebugLogging", ALL, true),
        ("fmi2FreeInstance", ALL, true),
        ("fmi2SetupExperiment", [1, 0, 0, 0, 0], true),
        ("fmi2EnterInitializationMode", [1, 0, 0, 0, 0], true),
        ("fmi2ExitInitializationMode", [0, 1, 0, 0, 0], true),
        ("fmi2Terminate", [0, 0, 1, 0, 0], true),
        ("fmi2Reset", ALL, true),
        ("fmi2GetReal", GET, true),
        ("fmi2GetInteger", GET, true),
        ("fmi2GetBoolean", GET, true),
        ("fmi2GetString", GET, true),
        ("fmi2SetReal", SET, true),
        ("fmi2SetInteger", SET, true),
        ("fmi2SetBoolean", SET, true),
        ("fmi2SetString", SET, true),
        ("fmi2GetFMUstate", ALL, true),
        ("fmi2SetFMUstate", ALL, true),
        ("fmi2FreeFMUstate", ALL, true),
        ("fmi2SerializedFMUstateSize", ALL, true),
        ("fmi2SerializeFMUstate", ALL, true),
        ("fmi2DeSerializeFMUstate", ALL, true),
        ("fmi2GetDirectionalDerivative", GET, false),
        ("fmi2SetRealInputDerivatives", SET, false),
        ("fmi2GetRealOutputDerivatives", [0, 0, 1, 1, 1], false),
        ("fmi2DoStep", [0, 0, 1, 0, 0], true),
        ("fmi2CancelStep", NONE, false),
        ("fmi2GetStatus", STATUS, true),
        ("fmi2GetRealStatus", STATUS, true),
        ("fmi2GetIntegerStatus", STATUS, true),
        ("fmi2GetBooleanStatus", STATUS, true),
        ("fmi2GetStringStatus", STATUS, true),
        ("fmi2EnterEventMode", NONE, false),
        ("fmi2NewDiscreteStates", NONE, false),
        ("fmi2EnterContinuousTimeMode", NONE, false),
        ("fmi2CompletedIntegratorStep", NONE, false),
        ("fmi2SetTime", NONE, false),
        ("fmi2SetContinuousStates", NONE, false),
        ("fmi2GetDerivatives", NONE, false),
        ("fmi2GetEventIndicators", NONE, false),
        ("fmi2GetContinuousStates", NONE, false),
        ("fmi2GetNominalsOfContinuousStates", NONE, false),
    ]
};

impl St {
    /// The column of this state in [`TABLE`].
    pub fn column(self) -> usize {
        STATES.iter().position(|&s| s == self).unwrap_or(0)
    }
}

/// Whether `function` is allowed in `state` and supported by these FMUs.
pub fn allowed(function: &str, state: St) -> bool {
    TABLE
        .iter()
        .any(|(f, row, supported)| *f == function && *supported && row[state.column()] == 1)
}
