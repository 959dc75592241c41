//! The fuzzer's engine ([`super`] says what it checks): the draws, the live instances and
//! their shadows, the oracle, the twin check and the tally, over any standard's side
//! ([`Api`]).

use std::collections::{BTreeMap, BTreeSet};
use std::ffi::c_void;

/// SplitMix64: small, fast, and the same sequence for the same seed everywhere.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    pub(crate) fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }
    pub(crate) fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())]
    }
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The shadowed states of every interface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum St {
    /// Instantiated.
    Instantiated,
    /// Initialization Mode.
    Init,
    /// Step Mode (FMI 3.0) or stepComplete (FMI 2.0).
    Step,
    /// Event Mode.
    Event,
    /// Continuous-Time Mode.
    Continuous,
    /// Terminated.
    Terminated,
    /// FMI 2.0's error.
    Error,
}

/// The interface under test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// FMI 2.0 Co-Simulation.
    Fmi2Cs,
    /// FMI 2.0 Model Exchange.
    Fmi2Me,
    /// FMI 3.0 Co-Simulation.
    Fmi3Cs,
    /// FMI 3.0 Model Exchange.
    Fmi3Me,
}

impl Kind {
    /// The states of the interface's table.
    pub fn states(self) -> &'static [St] {
        use St::*;
        match self {
            Kind::Fmi2Cs => &[Instantiated, Init, Step, Terminated, Error],
            Kind::Fmi2Me => &[Instantiated, Init, Event, Continuous, Terminated, Error],
            Kind::Fmi3Cs => &[Instantiated, Init, Step, Terminated],
            Kind::Fmi3Me => &[Instantiated, Init, Event, Continuous, Terminated],
        }
    }

    /// The state an Error leaves: FMI 2.0's error state; FMI 3.0 has none, an error
    /// ends the instance's simulation (Terminated: only freeing or a reset moves on).
    pub fn after_error(self) -> St {
        match self {
            Kind::Fmi2Cs | Kind::Fmi2Me => St::Error,
            Kind::Fmi3Cs | Kind::Fmi3Me => St::Terminated,
        }
    }
}

/// The statuses, with FMI 2.0's and FMI 3.0's codes (the same numbers).
pub(crate) const OK: i32 = 0;
pub(crate) const DISCARD: i32 = 2;
pub(crate) const ERROR: i32 = 3;

/// What the oracle knows of one instance or FMU state: the shadowed (state, time,
/// stop); `None` where it cannot know (a foreign or corrupted state was set).
pub(crate) type Shadow = Option<(St, f64, Option<f64>)>;

/// One live instance and its shadow, with the FMU states and serialized states it made.
pub(crate) struct Inst {
    pub(crate) c: *mut c_void,
    pub(crate) name: String,
    pub(crate) shadow: Shadow,
    pub(crate) states: Vec<(*mut c_void, Shadow)>,
    pub(crate) stale_states: Vec<*mut c_void>,
    pub(crate) bytes: Vec<(Vec<u8>, Shadow)>,
}

/// A call's result beside its status: the shadow after an OK status (`None`: the call
/// leaves the state as it is) and the values an OK read returned (they must be finite).
#[derive(Default)]
pub(crate) struct Called {
    pub(crate) update: Option<Shadow>,
    pub(crate) values: Option<Vec<f64>>,
}

/// One standard's side of the fuzzer: its table, its calls, and the calls of a twin
/// check.
pub(crate) trait Api {
    /// The interface.
    fn kind(&self) -> Kind;
    /// The functions of its table, as the fuzzer names them.
    fn functions(&self) -> &'static [&'static str];
    /// Whether the standard's table allows `function` in `state`.
    fn allowed(&self, function: &str, state: St) -> bool;
    /// The calls that move the state machine on from `state` with valid arguments.
    fn progress(&self, state: St) -> Vec<&'static str>;
    /// The share of calls (percent) that are those.
    fn careful_percent(&self) -> usize;
    /// Whether an OK `function` gives a known shadow even from an unknown one.
    fn recovers(&self, function: &str) -> bool;
    /// A new instance named `name`; NULL on refusal.
    fn instantiate(&self, name: &str) -> *mut c_void;
    /// Frees instance `c` (live, or freed before: then ignored).
    fn free(&self, c: *mut c_void);
    /// What the FMU logged for instance `name` since the last call of this.
    fn take_log(&self, name: &str) -> Vec<String>;
    /// Calls `function` on `live[i]` with arguments the fuzzer draws.
    fn invoke(&self, fz: &mut Fuzzer, live: &mut [Inst], i: usize, function: &str)
    -> (i32, Called);
    /// Co-Simulation: instance `c`'s state serialized.
    fn serialize(&self, c: *mut c_void) -> Vec<u8>;
    /// Co-Simulation: `bytes` deserialized and set into instance `c`.
    fn restore(&self, c: *mut c_void, bytes: &[u8]);
    /// Co-Simulation: a step of `h` from `t`; the status.
    fn step(&self, c: *mut c_void, t: f64, h: f64) -> i32;
    /// Co-Simulation: the bits of every output, and after an OK step of the last
    /// successful time.
    fn outputs(&self, c: *mut c_void, after_ok_step: bool) -> Vec<u64>;
}

/// Tallies of one run.
#[derive(Clone, Debug, Default)]
pub struct Tally {
    /// FMI calls made.
    pub calls: u64,
    /// Calls that returned OK.
    pub ok: u64,
    /// Calls that returned Discard.
    pub discard: u64,
    /// Calls that returned Error.
    pub error: u64,
    /// Steps that returned OK.
    pub steps_ok: u64,
    /// Instances made.
    pub instances: u64,
    /// Calls made in each shadowed state.
    pub visits: BTreeMap<St, u64>,
    /// (function, state) pairs visited.
    pub pairs: BTreeSet<(&'static str, St)>,
    /// Calls refused because the table forbids them in the shadowed state.
    pub refused_by_table: u64,
    /// Steps the shadow said must be refused (wrong time, `h ≤ 0`, past the stop time),
    /// and were.
    pub predicted_refusals: u64,
    /// Of those, steps refused for passing the shadowed stop time.
    pub past_stop: u64,
    /// Twin checks: a deserialized twin and the original took the same step alike.
    pub twins: u64,
}

impl std::fmt::Display for Tally {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} calls ({} OK, {} Discard, {} Error; {} refused by the table), {} OK steps, \
             {} instances; calls per state: {:?}; {} (function, state) pairs; {} refusals \
             predicted by the shadow ({} past the stop time), {} twin checks",
            self.calls,
            self.ok,
            self.discard,
            self.error,
            self.refused_by_table,
            self.steps_ok,
            self.instances,
            self.visits,
            self.pairs.len(),
            self.predicted_refusals,
            self.past_stop,
            self.twins
        )
    }
}

/// The draws of a run, and its tally.
pub(crate) struct Fuzzer {
    pub(crate) rng: Rng,
    pub(crate) tally: Tally,
    /// Valid arguments only (for the calls that move the state machine on).
    pub(crate) careful: bool,
}

impl Fuzzer {
    /// A real: tame when careful, else mostly spread over 1e-3 … 1e3 and sometimes
    /// hostile.
    pub(crate) fn value(&mut self) -> f64 {
        if self.careful {
            return (self.rng.unit() - 0.5) * 10.0;
        }
        match self.rng.below(20) {
            0..=1 => self.rng.pick(&crate::host::HOSTILE),
            2..=16 => (self.rng.unit() - 0.5) * 10f64.powi(self.rng.below(7) as i32 - 3),
            _ => self.rng.below(5) as f64,
        }
    }

    /// A value reference: one of `known`, or now and then an unknown one.
    pub(crate) fn vr(&mut self, known: &[u32]) -> u32 {
        match self.rng.below(20) {
            _ if self.careful && !known.is_empty() => self.rng.pick(known),
            0 => self.rng.next() as u32,
            1 => 9999,
            _ if known.is_empty() => 0,
            _ => self.rng.pick(known),
        }
    }

    /// A communication point: usually the expected one.
    pub(crate) fn time(&mut self, expected: f64) -> f64 {
        match self.rng.below(50) {
            _ if self.careful => expected,
            0 => self.value(),
            1 => expected + 1e-3,
            _ => expected,
        }
    }

    /// A step size: log-uniform 1e-7 … 0.2 s, sometimes hostile.
    pub(crate) fn step(&mut self) -> f64 {
        if !self.careful && self.rng.chance(3) {
            self.value()
        } else {
            10f64.powf(-7.0 + 6.3 * self.rng.unit())
        }
    }

    /// The step oracle of the module docs, for a Co-Simulation step from `t` by `h` of an
    /// instance shadowed at `time` with `stop`, which returned `status`.
    pub(crate) fn check_step(&mut self, status: i32, t: f64, h: f64, time: f64, stop: Option<f64>) {
        let off_time = !(t.is_finite() && (t - time).abs() <= tolerance(time));
        let bad_h = !(h.is_finite() && h > 0.0);
        let past_stop = stop.is_some_and(|stop| t + h > stop + tolerance(stop));
        if off_time || bad_h || past_stop {
            assert_eq!(
                status, ERROR,
                "a step from {t} s by {h} s (expected {time} s, stop {stop:?})"
            );
            self.tally.predicted_refusals += 1;
            self.tally.past_stop += u64::from(past_stop && !off_time && !bad_h);
        }
    }

    fn record(&mut self, status: i32, what: &str) {
        self.tally.calls += 1;
        match status {
            OK => self.tally.ok += 1,
            DISCARD => self.tally.discard += 1,
            ERROR => self.tally.error += 1,
            other => panic!("{what} returned status {other}: only OK, Discard or Error"),
        }
    }
}

/// The FMU's tolerance on communication points and the stop time (relative 1e-9).
pub(crate) fn tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// One FMU under one interface: the standard's side and the live instances.
struct Subject {
    id: &'static str,
    api: Box<dyn Api>,
    live: Vec<Inst>,
    freed: Vec<*mut c_void>,
    made: usize,
}

impl Subject {
    fn new(id: &'static str, api: Box<dyn Api>) -> Self {
        Self {
            id,
            api,
            live: Vec::new(),
            freed: Vec::new(),
            made: 0,
        }
    }

    fn name(&mut self, what: &str) -> String {
        self.made += 1;
        format!("{what}-{:?}-{}-{}", self.api.kind(), self.id, self.made - 1)
    }
}

impl Fuzzer {
    /// One random call on subject `s`.
    fn call(&mut self, s: &mut Subject) {
        if s.live.is_empty() || (s.live.len() < 4 && self.rng.chance(2)) {
            let name = s.name("fuzz");
            let c = s.api.instantiate(&name);
            assert!(!c.is_null(), "instantiate: {:?}", s.api.take_log(&name));
            self.tally.calls += 1;
            self.tally.instances += 1;
            s.live.push(Inst {
                c,
                name,
                shadow: Some((St::Instantiated, 0.0, None)),
                states: Vec::new(),
                stale_states: Vec::new(),
                bytes: Vec::new(),
            });
            return;
        }
        if self.rng.chance(1) {
            self.free(s);
            return;
        }
        let i = self.rng.below(s.live.len());
        let before = s.live[i].shadow;
        let kind = s.api.kind();
        if let Some(shadow @ (St::Step, ..)) = before
            && self.rng.chance(2)
        {
            self.twin_check(s, i, shadow);
            return;
        }
        self.careful = before.is_some() && self.rng.chance(s.api.careful_percent());
        let function = match before {
            Some((state, ..)) if self.careful => self.rng.pick(&s.api.progress(state)),
            _ => self.rng.pick(s.api.functions()),
        };
        if let Some((state, ..)) = before {
            *self.tally.visits.entry(state).or_default() += 1;
            self.tally.pairs.insert((function, state));
        }
        if function == "fmi2FreeInstance" {
            self.tally.calls += 1;
            let inst = s.live.swap_remove(i);
            s.api.free(inst.c);
            s.api.take_log(&inst.name);
            s.freed.push(inst.c);
            return;
        }
        s.api.take_log(&s.live[i].name);
        let (status, called) = s.api.invoke(self, &mut s.live, i, function);
        self.record(status, function);
        let lines = s.api.take_log(&s.live[i].name);
        if let Some((state, ..)) = before {
            if !s.api.allowed(function, state) {
                assert_eq!(
                    status, ERROR,
                    "{kind:?} {}: {function} in {state:?} must be refused",
                    s.id
                );
                self.tally.refused_by_table += 1;
            } else if status == ERROR && matches!(kind, Kind::Fmi3Cs | Kind::Fmi3Me) {
                assert!(
                    !lines.iter().any(|l| l.contains("illegal call sequence")),
                    "{kind:?} {}: {function} in {state:?} is allowed: {lines:?}",
                    s.id
                );
            }
        }
        if status == OK
            && let Some(values) = &called.values
        {
            assert!(
                values.iter().all(|v| v.is_finite()),
                "{kind:?} {}: {function} returned {values:?} with OK",
                s.id
            );
        }
        let inst = &mut s.live[i];
        if status == ERROR {
            if let Some(shadow) = &mut inst.shadow {
                shadow.0 = kind.after_error();
            }
        } else if status == OK
            && let Some(update) = called.update
            && (before.is_some() || s.api.recovers(function))
        {
            inst.shadow = update;
        }
    }

    /// Frees a live instance, or again a freed one (ignored).
    fn free(&mut self, s: &mut Subject) {
        self.tally.calls += 1;
        if !s.freed.is_empty() && self.rng.chance(30) {
            let stale = self.rng.pick(&s.freed);
            // The address may have been reused by a live instance: then it is freed.
            if let Some(i) = s.live.iter().position(|inst| inst.c == stale) {
                let inst = s.live.swap_remove(i);
                s.api.take_log(&inst.name);
            }
            s.api.free(stale);
            return;
        }
        if s.live.is_empty() {
            return;
        }
        let inst = s.live.swap_remove(self.rng.below(s.live.len()));
        s.api.free(inst.c);
        s.api.take_log(&inst.name);
        s.freed.push(inst.c);
    }

    /// The twin check of the module docs on instance `i`, shadowed as `shadow` (in Step
    /// Mode): the original takes the step as a call of the run, the twin as the oracle's.
    fn twin_check(&mut self, s: &mut Subject, i: usize, shadow: (St, f64, Option<f64>)) {
        let (_, time, stop) = shadow;
        let c = s.live[i].c;
        let name = s.name("twin");
        // Half the time, where a stop time is set, a step that passes it.
        let h = match stop {
            Some(stop) if self.rng.chance(50) => stop - time + 1e-3 * (1.0 + self.rng.unit()),
            _ => 10f64.powf(-6.0 + 4.0 * self.rng.unit()),
        };
        let api = &s.api;
        let bytes = api.serialize(c);
        let twin = api.instantiate(&name);
        assert!(!twin.is_null(), "twin instantiate");
        api.restore(twin, &bytes);
        let status = api.step(c, time, h);
        let twin_status = api.step(twin, time, h);
        let (ours, theirs) = (
            api.outputs(c, status == OK),
            api.outputs(twin, status == OK),
        );
        api.free(twin);
        api.take_log(&name);
        assert!(
            status == twin_status && ours == theirs,
            "{:?} {}: the deserialized twin and the original differ after a step from {time} s \
             by {h} s (stop {stop:?}): statuses {status}, {twin_status}",
            api.kind(),
            s.id
        );
        if stop.is_some_and(|stop| time + h > stop + tolerance(stop)) {
            assert_eq!(status, ERROR, "a step past the stop time {stop:?}");
            self.tally.predicted_refusals += 1;
            self.tally.past_stop += 1;
        }
        self.record(status, "a twin check's step");
        *self.tally.visits.entry(St::Step).or_default() += 1;
        self.tally.twins += 1;
        s.live[i].shadow = Some(if status == OK {
            self.tally.steps_ok += 1;
            (St::Step, time + h, stop)
        } else {
            (api.kind().after_error(), time, stop)
        });
    }
}

/// Runs `budget` random calls from `seed` over `targets` (each an FMU and its interface,
/// every call on one of them drawn at random); panics at the first broken property.
pub(crate) fn run(targets: Vec<(&'static str, Box<dyn Api>)>, seed: u64, budget: u64) -> Tally {
    let mut subjects: Vec<Subject> = targets
        .into_iter()
        .map(|(id, api)| Subject::new(id, api))
        .collect();
    let mut fuzzer = Fuzzer {
        rng: Rng(seed),
        tally: Tally::default(),
        careful: false,
    };
    while fuzzer.tally.calls < budget {
        let k = fuzzer.rng.below(subjects.len());
        fuzzer.call(&mut subjects[k]);
    }
    for s in &mut subjects {
        for inst in s.live.drain(..) {
            s.api.free(inst.c);
            s.api.take_log(&inst.name);
        }
    }
    fuzzer.tally
}
