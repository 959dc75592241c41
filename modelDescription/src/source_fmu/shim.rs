//! The FMI shim of a source-code FMU, generated from the standard's own header
//! (`modelDescription/headers/fmi{2,3}FunctionTypes.h`): one C function per
//! `typedef … fmiXxxTYPE(…)`, with the standard's name and signature (the importer's
//! `fmi2Functions.h` / `fmi3Functions.h` declares them, so its compiler checks every one,
//! and `FMI2_FUNCTION_PREFIX` / `FMI3_FUNCTION_PREFIX` rename them), that calls the
//! same function of the module (the shipped Rust, through wasm32 and wasm2c).
//!
//! Each function copies every argument into the module's memory (a scratch buffer the
//! module hands out, `crane_scratch`) and the results back: value arrays element by
//! element where the module's type differs from the host's (`size_t` is 32-bit in the
//! module, a C `bool` is converted to 0 or 1), strings with their NUL, serialized states
//! as bytes. An FMU state is the host's token of the module's handle, looked up in its
//! instance's list before it is read: each instance has its own memory, where two
//! instances' handles can be equal, so a token of another instance, or a freed one, goes
//! in as a handle that is never live, and the module refuses it in its own words. A NULL
//! array or pointer goes in as the module's NULL, so the module refuses it with its own
//! message, as the native library does. `FreeInstance` looks the instance up in the
//! live ones first (a second free is ignored, unread). Around every call into the module
//! a trap (a panic, an out-of-bounds access) lands back here: the call returns `…Error`
//! with one log line (the call's name and the panic's message) and the instance refuses
//! every later call but being freed.
//!
//! Which `size_t` gives an array's length: the parameter right after it if that is a
//! `size_t`, else the nearest one before it, else the first after it, except where
//! [`LENGTHS`] says otherwise.

use std::fmt::Write as _;

/// The two standards' function-type headers, as shipped with the standards.
pub const FMI2_TYPES_H: &str = include_str!("../../headers/fmi2FunctionTypes.h");
/// FMI 3.0's.
pub const FMI3_TYPES_H: &str = include_str!("../../headers/fmi3FunctionTypes.h");

/// The arrays whose length is not the one the rule finds: (function, array, length).
const LENGTHS: &[(&str, &str, &str)] = &[
    ("fmi2GetDirectionalDerivative", "dvUnknown", "nUnknown"),
    ("fmi3GetBinary", "valueSizes", "nValues"),
    ("fmi3SetBinary", "valueSizes", "nValues"),
];

/// One C function type of the header.
#[derive(Debug, Clone, PartialEq)]
pub struct Function {
    /// `fmi2DoStep`.
    pub name: String,
    /// `fmi2Status`, `const char*`, `void`, `fmi2Component`…
    pub returns: String,
    /// The parameters in order.
    pub params: Vec<Param>,
}

/// One parameter: its C type as written (`const fmi2ValueReference`, `size_t*`…),
/// whether it is an array (`name[]`), and its name.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The type, `const` included, `*` attached.
    pub ty: String,
    /// `vr`.
    pub name: String,
    /// Declared `name[]`.
    pub array: bool,
}

/// The function types of a header: every `typedef R NameTYPE(params);`.
pub fn parse(header: &str) -> Result<Vec<Function>, String> {
    let text = strip_comments(header);
    let mut out = Vec::new();
    let mut rest = text.as_str();
    while let Some(at) = rest.find("typedef") {
        rest = &rest[at + "typedef".len()..];
        let end = rest.find(';').ok_or("a typedef without ';'")?;
        let decl = rest[..end]
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .replace(" (", "(")
            .replace("( ", "(")
            .replace(" )", ")");
        rest = &rest[end + 1..];
        let Some(open) = decl.find("TYPE(") else {
            continue;
        };
        let head = &decl[..open];
        let (returns, name) = head
            .rsplit_once(' ')
            .ok_or_else(|| format!("cannot read the typedef {decl:?}"))?;
        let name = name.trim_start_matches('*');
        let returns = if head.contains('*') && !returns.ends_with('*') {
            format!("{returns}*")
        } else {
            returns.to_string()
        };
        let params = decl[open + "TYPE(".len()..]
            .strip_suffix(')')
            .ok_or_else(|| format!("cannot read the parameters of {name}"))?;
        let params = if params.trim() == "void" {
            Vec::new()
        } else {
            params
                .split(',')
                .map(|p| param(p.trim()))
                .collect::<Result<_, _>>()?
        };
        out.push(Function {
            name: name.to_string(),
            returns: returns.trim().replace(" *", "*"),
            params,
        });
    }
    if out.is_empty() {
        return Err("the header declares no function type".into());
    }
    Ok(out)
}

fn strip_comments(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    loop {
        let block = rest.find("/*");
        let line = rest.find("//");
        match (block, line) {
            (Some(b), l) if l.is_none_or(|l| b < l) => {
                out.push_str(&rest[..b]);
                let end = rest[b..].find("*/").map_or(rest.len(), |e| b + e + 2);
                rest = &rest[end..];
            }
            (_, Some(l)) => {
                out.push_str(&rest[..l]);
                let end = rest[l..].find('\n').map_or(rest.len(), |e| l + e);
                rest = &rest[end..];
            }
            _ => {
                out.push_str(rest);
                return out;
            }
        }
    }
}

fn param(text: &str) -> Result<Param, String> {
    let array = text.ends_with("[]");
    let text = text.trim_end_matches("[]").trim();
    let (ty, name) = text
        .rsplit_once([' ', '*'])
        .ok_or_else(|| format!("cannot read the parameter {text:?}"))?;
    let star = text[ty.len()..].starts_with('*');
    let ty = format!("{}{}", ty.trim(), if star { "*" } else { "" });
    Ok(Param {
        ty: ty.replace(" *", "*"),
        name: name.trim().to_string(),
        array,
    })
}

/// The standard a shim is for, and its names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

/// How an element of an array (or the target of an output pointer) crosses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Elem {
    /// The same bytes on both sides (little-endian two's complement and IEEE 754): the
    /// module's size.
    Plain(u32),
    /// A C `bool` (`fmi3Boolean`, `fmi3Clock`): one byte, 0 or 1 in the module.
    Bool,
    /// `size_t`: 32 bits in the module.
    Size,
    /// A string: the module's address of its first byte.
    Str,
    /// `fmi3Binary`: the module's address of its first byte (its length beside it).
    Binary,
}

impl Elem {
    fn module_size(self) -> u32 {
        match self {
            Elem::Plain(n) => n,
            Elem::Bool => 1,
            Elem::Size | Elem::Str | Elem::Binary => 4,
        }
    }
}

/// The bytes of scratch a parameter of fixed size takes (8-aligned): one value out, an
/// FMU state's handle, `fmi2EventInfo` (five `int`s and a `double`), the callbacks'
/// five placeholders.
fn slot(k: &Kind) -> Option<u32> {
    match k {
        Kind::Out(_) | Kind::StateInOut => Some(8),
        Kind::EventInfo => Some(32),
        Kind::Callbacks => Some(24),
        _ => None,
    }
}

fn elem(ty: &str) -> Result<Elem, String> {
    let base = ty.trim_start_matches("const ").trim_end_matches('*');
    Ok(match base {
        "fmi2Real" | "fmi3Float64" | "fmi3Int64" | "fmi3UInt64" => Elem::Plain(8),
        "fmi2Integer"
        | "fmi2Boolean"
        | "fmi2ValueReference"
        | "fmi2Status"
        | "fmi3Float32"
        | "fmi3Int32"
        | "fmi3UInt32"
        | "fmi3ValueReference"
        | "fmi3IntervalQualifier"
        | "fmi3DependencyKind"
        | "fmi3Status" => Elem::Plain(4),
        "fmi3Int16" | "fmi3UInt16" => Elem::Plain(2),
        "fmi2Byte" | "fmi3Byte" | "fmi3Int8" | "fmi3UInt8" => Elem::Plain(1),
        "fmi3Boolean" | "fmi3Clock" => Elem::Bool,
        "size_t" => Elem::Size,
        "fmi2String" | "fmi3String" => Elem::Str,
        "fmi3Binary" => Elem::Binary,
        other => return Err(format!("no rule for the element type {other}")),
    })
}

/// What the shim does with one parameter.
#[derive(Clone, Debug, PartialEq)]
enum Kind {
    /// The instance (`fmi2Component`, `fmi3Instance`): the module's own.
    Instance,
    /// A number or code by value, in the module's type (`u32`, `u64`, `f32`, `f64`).
    Value(&'static str),
    /// `size_t` by value: refused above 32 bits.
    Size,
    /// A string in.
    Str,
    /// An array in (`const T x[]`) or out (`T x[]`), with its length's parameter.
    Array {
        elem: Elem,
        input: bool,
        length: String,
    },
    /// `T* x`: one value out.
    Out(Elem),
    /// An FMU state by value.
    State,
    /// `fmiXFMUState*`: an FMU state in and out.
    StateInOut,
    /// `fmi2EventInfo*`.
    EventInfo,
    /// `const fmi2CallbackFunctions*`: kept by the shim; the module gets placeholders.
    Callbacks,
    /// A callback (FMI 3.0): kept by the shim when it is the logger; the module gets a
    /// placeholder, non-NULL where the host's is.
    Callback,
    /// `fmi3InstanceEnvironment`: kept by the shim.
    Environment,
}

fn kind(f: &Function, i: usize) -> Result<Kind, String> {
    let p = &f.params[i];
    let ty = p.ty.as_str();
    let base = ty.trim_start_matches("const ");
    if p.array {
        let length = LENGTHS
            .iter()
            .find(|(func, array, _)| *func == f.name && *array == p.name)
            .map(|(_, _, n)| n.to_string())
            .or_else(|| {
                let next = f.params.get(i + 1).filter(|q| q.ty == "size_t" && !q.array);
                let scalar = |q: &&Param| q.ty == "size_t" && !q.array;
                next.or_else(|| f.params[..i].iter().rev().find(scalar))
                    .or_else(|| f.params[i..].iter().find(scalar))
                    .map(|q| q.name.clone())
            })
            .ok_or_else(|| format!("{}: no length for {}[]", f.name, p.name))?;
        return Ok(Kind::Array {
            elem: elem(base)?,
            input: ty.starts_with("const "),
            length,
        });
    }
    Ok(match base {
        "fmi2Component" | "fmi3Instance" if i == 0 => Kind::Instance,
        "fmi2CallbackFunctions*" => Kind::Callbacks,
        "fmi2FMUstate*" | "fmi3FMUState*" => Kind::StateInOut,
        "fmi2FMUstate" | "fmi3FMUState" => Kind::State,
        "fmi2EventInfo*" => Kind::EventInfo,
        "fmi2String" | "fmi3String" => Kind::Str,
        "size_t" => Kind::Size,
        "fmi3InstanceEnvironment" => Kind::Environment,
        b if b.starts_with("fmi3") && b.ends_with("Callback") => Kind::Callback,
        b if b.ends_with('*') => Kind::Out(elem(b)?),
        "fmi2Real" | "fmi3Float64" => Kind::Value("f64"),
        "fmi3Float32" => Kind::Value("f32"),
        "fmi3Int64" | "fmi3UInt64" => Kind::Value("u64"),
        "fmi2Boolean" | "fmi2Integer" | "fmi2Type" | "fmi2StatusKind" | "fmi3Boolean"
        | "fmi3ValueReference" | "fmi3Int32" | "fmi3UInt32" | "fmi3Clock" => Kind::Value("u32"),
        other => {
            return Err(format!(
                "{}: no rule for the parameter type {other}",
                f.name
            ));
        }
    })
}

/// The module's C parameter types of `f` after its instance (`u32`, `f64`…), as wasm2c
/// declares the export.
fn module_params(f: &Function) -> Result<Vec<&'static str>, String> {
    (0..f.params.len())
        .map(|i| {
            Ok(match kind(f, i)? {
                Kind::Value(t) => t,
                _ => "u32",
            })
        })
        .collect()
}

/// The module's C return type of `f`.
fn module_returns(f: &Function) -> &'static str {
    if f.returns == "void" { "void" } else { "u32" }
}

/// Checks every function of `functions` against the module's header (wasm2c's
/// `<id>.h`): each is exported, with the parameter types the shim passes.
pub fn check_module(functions: &[Function], id: &str, module_h: &str) -> Result<(), String> {
    for f in functions.iter().filter(|f| !f.params.is_empty()) {
        let name = format!("Z_{id}Z_{}(", f.name);
        let at = module_h
            .find(&name)
            .ok_or_else(|| format!("the module does not export {}", f.name))?;
        let line_start = module_h[..at].rfind('\n').map_or(0, |n| n + 1);
        let returns = module_h[line_start..at].trim();
        let end = module_h[at..]
            .find(')')
            .ok_or_else(|| format!("cannot read the module's {}", f.name))?;
        let args: Vec<&str> = module_h[at + name.len()..at + end]
            .split(',')
            .map(str::trim)
            .skip(1)
            .collect();
        let expected = module_params(f)?;
        if args != expected || returns != module_returns(f) {
            return Err(format!(
                "the module's {} is {returns} ({}), the shim expects {} ({})",
                f.name,
                args.join(", "),
                module_returns(f),
                expected.join(", ")
            ));
        }
    }
    Ok(())
}

/// The shim of model `id` for `standard` (C99): every function of `functions`.
pub fn render(standard: Standard, id: &str, functions: &[Function]) -> Result<String, String> {
    let mut c = String::new();
    let (fmi, header) = match standard {
        Standard::Fmi2 => ("fmi2", "fmi2FunctionTypes.h (FMI 2.0.5)"),
        Standard::Fmi3 => ("fmi3", "fmi3FunctionTypes.h (FMI 3.0.2)"),
    };
    let _ = write!(
        c,
        "/* The {} functions of {id}, over its module ({id}.c: the shipped Rust through\n \
         * wasm32 and wasm2c). Generated by crane-fmu's packer from {header}; do not edit.\n \
         * modelDescription/src/source_fmu/shim.rs says what each function does. */\n",
        if standard == Standard::Fmi2 {
            "FMI 2.0"
        } else {
            "FMI 3.0"
        }
    );
    c.push_str(
        &PRELUDE
            .replace("@FMI@", fmi)
            .replace("@ID@", id)
            .replace("@HOST@", host_fields(standard)),
    );
    c.push_str(match standard {
        Standard::Fmi2 => FMI2_HOST,
        Standard::Fmi3 => FMI3_HOST,
    });
    for f in functions {
        function(&mut c, standard, id, f)?;
    }
    Ok(c)
}

/// What every shim has: the instance, the log import, the checks and the scratch
/// arithmetic.
const PRELUDE: &str = r#"#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "@FMI@Functions.h"
#include "@ID@.h"

/* The host's types have the module's sizes where the shim copies their bytes. */
typedef char crane_check_sizes[(sizeof(double) == 8 && sizeof(float) == 4 && sizeof(int) == 4) ? 1 : -1];

#define CRANE_MAGIC 0x63726e65u
/* The scratch a call may ask for, at most (the module's memory is 64 MiB at most). */
#define CRANE_MAX_SCRATCH 0x3FFFFFFFu

/* One FMI instance: one module instance, its memory its own. */
struct Z_crane_instance_t {
  uint32_t magic;
  /* The module trapped: every call but the free is refused. */
  int trapped;
  Z_@ID@_instance_t module;
  /* The module's instance handle. */
  uint32_t component;
  char* name;
  crane_rt_target target;
  @HOST@
  /* The FMU states handed to the host: each its token of a module handle. */
  struct crane_state** states;
  size_t n_states, cap_states;
  /* The message of a panic in the call under way (import crane.panic), for the trap's
   * log line. */
  char panic[400];
  /* The next live instance (the registry FreeInstance looks in). */
  struct Z_crane_instance_t* next;
  /* The module's scratch buffer (crane_scratch): where it is and how large, asked again
   * only when a call needs more (it moves only when it grows). */
  uint32_t scratch_at, scratch_size;
};
typedef struct Z_crane_instance_t crane_instance;

/* What the host holds for an FMU state: the module's handle. The host's token is the
 * address of one of these, looked up in its instance's list before it is read, so a
 * freed token or another instance's is refused (by the module, with its own message:
 * the shim passes CRANE_UNKNOWN_STATE, which is never a live handle). */
typedef struct crane_state {
  uint32_t handle;
} crane_state;
#define CRANE_UNKNOWN_STATE 0xFFFFFFF0u

/* The live instances, for FreeInstance: a second free, or a pointer not made here, is
 * ignored without being read. Guarded by a spin lock where the compiler has atomics. */
static crane_instance* crane_live = NULL;
#if defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L && !defined(__STDC_NO_ATOMICS__)
#include <stdatomic.h>
static atomic_flag crane_live_lock = ATOMIC_FLAG_INIT;
#define CRANE_LOCK() while (atomic_flag_test_and_set(&crane_live_lock)) {}
#define CRANE_UNLOCK() atomic_flag_clear(&crane_live_lock)
#elif defined(__GNUC__) || defined(__clang__)
static volatile int crane_live_lock = 0;
#define CRANE_LOCK() while (__sync_lock_test_and_set(&crane_live_lock, 1)) {}
#define CRANE_UNLOCK() __sync_lock_release(&crane_live_lock)
#else
#define CRANE_LOCK()
#define CRANE_UNLOCK()
#endif

static void crane_register(crane_instance* in) {
  CRANE_LOCK();
  in->next = crane_live;
  crane_live = in;
  CRANE_UNLOCK();
}

/* Takes `c` out of the live instances; 0 when it is not one. */
static int crane_unregister(void* c) {
  crane_instance** at;
  int found = 0;
  CRANE_LOCK();
  for (at = &crane_live; *at != NULL; at = &(*at)->next) {
    if ((void*)*at == c) {
      *at = (*at)->next;
      found = 1;
      break;
    }
  }
  CRANE_UNLOCK();
  return found;
}

static void crane_log(crane_instance* in, int status, const char* category, const char* message);

static void crane_logf(crane_instance* in, const char* format, ...) {
  char message[512];
  va_list args;
  va_start(args, format);
  vsnprintf(message, sizeof message, format, args);
  va_end(args);
  crane_log(in, 3, "logStatusError", message);
}

/* The string at the module's address `at`, or NULL when it is not a NUL-terminated
 * string inside the module's memory. */
static const char* crane_string(crane_instance* in, uint32_t at) {
  const wasm_rt_memory_t* memory = &in->module.w2c_memory;
  if (at == 0 || at >= memory->size || memchr(memory->data + at, 0, memory->size - at) == NULL) {
    return NULL;
  }
  return (const char*)memory->data + at;
}

/* The module's import: a message of this instance for the host's logger. */
void Z_craneZ_log(struct Z_crane_instance_t* in, u32 status, u32 category, u32 message) {
  const char* c = crane_string(in, category);
  const char* m = crane_string(in, message);
  crane_log(in, (int)status, c != NULL ? c : "logStatusError", m != NULL ? m : "(a message outside the module's memory)");
}

/* The module's import: the message of a panic, kept for the trap's log line. */
void Z_craneZ_panic(struct Z_crane_instance_t* in, u32 message) {
  const char* m = crane_string(in, message);
  size_t n = m != NULL ? strlen(m) : 0;
  if (n >= sizeof in->panic) {
    n = sizeof in->panic - 1;
  }
  if (n > 0) {
    memcpy(in->panic, m, n);
  }
  in->panic[n] = '\0';
}

/* The module handle of the host's token `token`: 0 for NULL, CRANE_UNKNOWN_STATE for a
 * token that is not a live state of this instance (never read). */
static uint32_t crane_state_handle(crane_instance* in, void* token) {
  size_t i;
  if (token == NULL) {
    return 0;
  }
  for (i = 0; i < in->n_states; i++) {
    if ((void*)in->states[i] == token) {
      return in->states[i]->handle;
    }
  }
  return CRANE_UNKNOWN_STATE;
}

static void crane_state_forget(crane_instance* in, void* token) {
  size_t i;
  for (i = 0; i < in->n_states; i++) {
    if ((void*)in->states[i] == token) {
      free(in->states[i]);
      in->states[i] = in->states[--in->n_states];
      return;
    }
  }
}

/* The host's token after a call that was given `before` (module handle `given`) and left
 * the module's `handle`: unchanged where the handle is, NULL where the module freed it,
 * else a new token (when none can be allocated: NULL, logged, and *result an error). */
static void* crane_state_after(crane_instance* in, void* before, uint32_t given, uint32_t handle, u32* result) {
  crane_state* token;
  if (handle == given) {
    return before;
  }
  if (handle == 0) {
    crane_state_forget(in, before);
    return NULL;
  }
  if (in->n_states == in->cap_states) {
    size_t cap = in->cap_states == 0 ? 4 : 2 * in->cap_states;
    crane_state** grown = (crane_state**)realloc(in->states, cap * sizeof *grown);
    if (grown == NULL) {
      crane_logf(in, "out of memory for an FMU state's handle");
      *result = 3;
      return NULL;
    }
    in->states = grown;
    in->cap_states = cap;
  }
  token = (crane_state*)malloc(sizeof *token);
  if (token == NULL) {
    crane_logf(in, "out of memory for an FMU state's handle");
    *result = 3;
    return NULL;
  }
  token->handle = handle;
  in->states[in->n_states++] = token;
  return token;
}

static int crane_module_ready = 0;

static crane_instance* crane_new(const char* name) {
  crane_instance* in;
  size_t n;
  const uint16_t one = 1;
  if (*(const uint8_t*)&one != 1) {
    return NULL; /* the shim copies little-endian values */
  }
  in = (crane_instance*)calloc(1, sizeof *in);
  if (in == NULL) {
    return NULL;
  }
  in->magic = CRANE_MAGIC;
  n = name != NULL ? strlen(name) : 0;
  in->name = (char*)malloc(n + 1);
  if (in->name == NULL) {
    free(in);
    return NULL;
  }
  if (n > 0) {
    memcpy(in->name, name, n);
  }
  in->name[n] = '\0';
  return in;
}

static void crane_delete(crane_instance* in) {
  size_t i;
  Z_@ID@_free(&in->module);
  in->magic = 0;
  for (i = 0; i < in->n_states; i++) {
    free(in->states[i]);
  }
  free(in->states);
  free(in->name);
  free(in);
}

/* The live instance behind `c`, or NULL (logged where the instance can log). */
static crane_instance* crane_get(void* c, const char* function) {
  crane_instance* in = (crane_instance*)c;
  if (in == NULL || in->magic != CRANE_MAGIC) {
    return NULL;
  }
  if (in->trapped) {
    crane_logf(in, "%s: refused: this instance trapped in an earlier call; it can only be freed", function);
    return NULL;
  }
  return in;
}

/* After a trap: the log line, and the instance refuses everything but being freed. */
static void crane_trapped(crane_instance* in, const char* function) {
  in->trapped = 1;
  if (in->panic[0] != '\0') {
    crane_logf(in, "%s: internal error (panic): %s; the FMU's code trapped, and this instance refuses every call but being freed",
               function, in->panic);
  } else {
    crane_logf(in, "%s: internal error: the FMU's code trapped (%s); this instance refuses every call but being freed",
               function, crane_rt_trap_message(in->target.trap));
  }
}

/* Adds `count` elements of `size` bytes, 8-aligned, to `total`; 0 when too large. */
static int crane_reserve(size_t* total, size_t count, size_t size) {
  size_t bytes;
  if (count > CRANE_MAX_SCRATCH / (size == 0 ? 1 : size)) {
    return 0;
  }
  bytes = (count * size + 7u) & ~(size_t)7u;
  if (bytes > CRANE_MAX_SCRATCH - *total) {
    return 0;
  }
  *total += bytes;
  return 1;
}

/* The module's address of `total` bytes of scratch (inside a trap target: it may trap
 * when the module's memory cannot grow). */
static uint32_t crane_scratch(crane_instance* in, size_t total) {
  if (total > in->scratch_size || in->scratch_at == 0) {
    in->scratch_at = Z_@ID@Z_crane_scratch(&in->module, (u32)(total == 0 ? 8 : total));
    in->scratch_size = (uint32_t)(total == 0 ? 8 : total);
  }
  return in->scratch_at;
}

static uint8_t* crane_memory(crane_instance* in) {
  return in->module.w2c_memory.data;
}

static uint32_t crane_u32(crane_instance* in, uint32_t at) {
  uint32_t v;
  memcpy(&v, crane_memory(in) + at, 4);
  return v;
}

static void crane_put_u32(crane_instance* in, uint32_t at, uint32_t v) {
  memcpy(crane_memory(in) + at, &v, 4);
}

/* Copies `s` (with its NUL) to the module's `*at`, advancing it; its address, or 0 for
 * NULL. */
static uint32_t crane_put_string(crane_instance* in, uint32_t* at, const char* s) {
  uint32_t here = *at;
  size_t n;
  if (s == NULL) {
    return 0;
  }
  n = strlen(s) + 1;
  memcpy(crane_memory(in) + here, s, n);
  *at += (uint32_t)((n + 7u) & ~(size_t)7u);
  return here;
}

static void crane_init_module(void) {
  if (!crane_module_ready) {
    Z_@ID@_init_module();
    crane_module_ready = 1;
  }
}

"#;

const FMI2_HOST: &str = r#"/* FMI 2.0: the host's logger and its environment. */
static void crane_log(crane_instance* in, int status, const char* category, const char* message) {
  if (in->logger != NULL) {
    in->logger(in->environment, in->name, (fmi2Status)status, category, "%s", message);
  }
}

"#;

const FMI3_HOST: &str = r#"/* FMI 3.0: the host's logMessage (NULL: no logging) and its environment. */
static void crane_log(crane_instance* in, int status, const char* category, const char* message) {
  if (in->log_message != NULL) {
    in->log_message(in->environment, (fmi3Status)status, category, message);
  }
}

"#;

/// The fields the shim keeps of the host, per standard.
fn host_fields(standard: Standard) -> &'static str {
    match standard {
        Standard::Fmi2 => "fmi2CallbackLogger logger; fmi2ComponentEnvironment environment;",
        Standard::Fmi3 => {
            "fmi3LogMessageCallback log_message; fmi3InstanceEnvironment environment;"
        }
    }
}

fn function(c: &mut String, standard: Standard, id: &str, f: &Function) -> Result<(), String> {
    let name = &f.name;
    let signature = if f.params.is_empty() {
        "void".to_string()
    } else {
        f.params
            .iter()
            .map(|p| format!("{} {}{}", p.ty, p.name, if p.array { "[]" } else { "" }))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(c, "{} {name}({signature}) {{", f.returns);
    if f.params.is_empty() {
        // GetVersion, GetTypesPlatform: the importer's header's own strings.
        let value = match name.as_str() {
            "fmi2GetVersion" => "fmi2Version",
            "fmi2GetTypesPlatform" => "fmi2TypesPlatform",
            "fmi3GetVersion" => "fmi3Version",
            other => return Err(format!("{other}: no rule for a function without arguments")),
        };
        let _ = writeln!(c, "  return {value};\n}}\n");
        return Ok(());
    }
    let kinds: Vec<Kind> = (0..f.params.len())
        .map(|i| kind(f, i))
        .collect::<Result<_, _>>()?;
    let creates = matches!(f.returns.as_str(), "fmi2Component" | "fmi3Instance");
    let frees = name.ends_with("FreeInstance");
    let error = match standard {
        Standard::Fmi2 => "fmi2Error",
        Standard::Fmi3 => "fmi3Error",
    };
    let fail = if creates {
        "NULL"
    } else if frees {
        ""
    } else {
        error
    };
    let ret = |v: &str| {
        if frees {
            "return;".to_string()
        } else {
            format!("return {v};")
        }
    };
    let scratch = kinds.iter().any(|k| {
        !matches!(
            k,
            Kind::Instance
                | Kind::Value(_)
                | Kind::Size
                | Kind::State
                | Kind::Callback
                | Kind::Environment
        )
    });
    let loops = kinds
        .iter()
        .any(|k| matches!(k, Kind::Array { elem, .. } if !matches!(elem, Elem::Plain(_))));
    // Declarations.
    c.push_str("  crane_instance* in;\n");
    if scratch {
        c.push_str("  size_t total = 0;\n  uint32_t at;\n");
    }
    if !frees {
        let _ = writeln!(c, "  u32 result;");
    }
    for (p, k) in f.params.iter().zip(&kinds) {
        if !matches!(k, Kind::Instance | Kind::Value(_)) {
            let _ = writeln!(c, "  uint32_t m_{} = 0;", p.name);
        }
        if *k == Kind::StateInOut {
            let _ = writeln!(c, "  uint32_t given_{} = 0;", p.name);
        }
    }
    if loops {
        c.push_str("  size_t i;\n");
    }
    let instance = &f.params[0].name;
    // The instance.
    if creates {
        let instance_name = &f.params[0].name;
        let _ = writeln!(c, "  in = crane_new({instance_name});");
        let _ = writeln!(c, "  if (in == NULL) {{\n    return NULL;\n  }}");
        for (p, k) in f.params.iter().zip(&kinds) {
            match (k, standard) {
                (Kind::Callbacks, _) => {
                    let _ = writeln!(
                        c,
                        "  if ({0} != NULL) {{\n    in->logger = {0}->logger;\n    in->environment = {0}->componentEnvironment;\n  }}",
                        p.name
                    );
                }
                (Kind::Environment, _) => {
                    let _ = writeln!(c, "  in->environment = {};", p.name);
                }
                (Kind::Callback, _) if p.name == "logMessage" => {
                    let _ = writeln!(c, "  in->log_message = {};", p.name);
                }
                _ => {}
            }
        }
    } else if frees {
        let _ = writeln!(
            c,
            "  if (!crane_unregister({instance})) {{\n    return;\n  }}\n  in = (crane_instance*){instance};\n  if (in->trapped) {{\n    crane_delete(in);\n    return;\n  }}"
        );
    } else {
        let _ = writeln!(
            c,
            "  in = crane_get({instance}, \"{name}\");\n  if (in == NULL) {{\n    {}\n  }}",
            ret(fail)
        );
    }
    // Sizes.
    let too_many = format!(
        "{{\n    crane_logf(in, \"{name}: the arguments do not fit the FMU's memory\");\n    {}\n  }}",
        if creates {
            "crane_delete(in);\n    return NULL;".to_string()
        } else {
            ret(fail)
        }
    );
    for (p, k) in f.params.iter().zip(&kinds) {
        let n = &p.name;
        match k {
            Kind::Size => {
                let _ = writeln!(c, "  if ({n} > 0xFFFFFFFFu) {too_many}");
            }
            Kind::Str => {
                let _ = writeln!(
                    c,
                    "  if ({n} != NULL && !crane_reserve(&total, strlen({n}) + 1, 1)) {too_many}"
                );
            }
            Kind::Array {
                elem,
                input,
                length,
            } => {
                let _ = writeln!(
                    c,
                    "  if ({n} != NULL && !crane_reserve(&total, {length}, {})) {too_many}",
                    elem.module_size()
                );
                if *input && matches!(elem, Elem::Str) {
                    let _ = writeln!(
                        c,
                        "  for (i = 0; {n} != NULL && i < {length}; i++) {{\n    if ({n}[i] != NULL && !crane_reserve(&total, strlen({n}[i]) + 1, 1)) {too_many}\n  }}"
                    );
                }
                if *input && matches!(elem, Elem::Binary) {
                    let _ = writeln!(
                        c,
                        "  for (i = 0; {n} != NULL && valueSizes != NULL && i < {length}; i++) {{\n    if ({n}[i] != NULL && !crane_reserve(&total, valueSizes[i], 1)) {too_many}\n  }}"
                    );
                }
            }
            k => {
                if let Some(bytes) = slot(k) {
                    let _ = writeln!(c, "  if (!crane_reserve(&total, 1, {bytes})) {too_many}");
                }
            }
        }
    }
    // Into the module.
    let _ = writeln!(
        c,
        "  crane_rt_enter(&in->target);\n  if (setjmp(in->target.jump) != 0) {{\n    crane_trapped(in, \"{name}\");\n    {}\n  }}",
        if creates {
            "crane_delete(in);\n    return NULL;".to_string()
        } else if frees {
            "crane_delete(in);\n    return;".to_string()
        } else {
            ret(fail)
        }
    );
    if creates {
        c.push_str("  crane_init_module();\n");
        let _ = writeln!(c, "  Z_{id}_instantiate(&in->module, in);");
    }
    if scratch {
        let _ = writeln!(c, "  at = crane_scratch(in, total);");
    }
    for (p, k) in f.params.iter().zip(&kinds) {
        copy_in(c, p, k);
    }
    // The call.
    let args: Vec<String> = f
        .params
        .iter()
        .zip(&kinds)
        .map(|(p, k)| match k {
            Kind::Instance => "in->component".to_string(),
            Kind::Value(t) => format!("({t}){}", p.name),
            _ => format!("m_{}", p.name),
        })
        .collect();
    let call = format!("Z_{id}Z_{name}(&in->module, {})", args.join(", "));
    if frees {
        let _ = writeln!(
            c,
            "  {call};\n  crane_rt_leave(&in->target);\n  crane_delete(in);\n}}\n"
        );
        return Ok(());
    }
    let _ = writeln!(c, "  result = {call};\n  crane_rt_leave(&in->target);");
    for (p, k) in f.params.iter().zip(&kinds) {
        copy_out(c, p, k);
    }
    if creates {
        let _ = writeln!(
            c,
            "  if (result == 0) {{\n    crane_delete(in);\n    return NULL;\n  }}\n  in->component = result;\n  crane_register(in);\n  return in;\n}}\n"
        );
    } else {
        let status = if standard == Standard::Fmi2 {
            "fmi2Status"
        } else {
            "fmi3Status"
        };
        let _ = writeln!(c, "  return ({status})result;\n}}\n");
    }
    Ok(())
}

/// The C that writes one element `src` (a host lvalue) at module address `dst`.
fn put_elem(e: Elem, dst: &str, src: &str) -> String {
    match e {
        Elem::Plain(n) => format!("memcpy(crane_memory(in) + {dst}, &{src}, {n});"),
        Elem::Bool => format!("crane_memory(in)[{dst}] = (uint8_t)({src} ? 1 : 0);"),
        Elem::Size => format!("crane_put_u32(in, {dst}, (uint32_t){src});"),
        // Strings and binaries are copied by their own loops.
        Elem::Str | Elem::Binary => String::new(),
    }
}

/// The C that reads one element at module address `src` into host lvalue `dst`.
fn get_elem(e: Elem, dst: &str, src: &str) -> String {
    match e {
        Elem::Plain(n) => format!("memcpy(&{dst}, crane_memory(in) + {src}, {n});"),
        Elem::Bool => format!("{dst} = crane_memory(in)[{src}] != 0;"),
        Elem::Size => format!("{dst} = (size_t)crane_u32(in, {src});"),
        Elem::Str => format!("{dst} = crane_string(in, crane_u32(in, {src}));"),
        Elem::Binary => format!(
            "{dst} = crane_u32(in, {src}) != 0 && crane_u32(in, {src}) < in->module.w2c_memory.size ? crane_memory(in) + crane_u32(in, {src}) : NULL;"
        ),
    }
}

fn copy_in(c: &mut String, p: &Param, k: &Kind) {
    let n = &p.name;
    if let Some(bytes) = slot(k) {
        let _ = writeln!(
            c,
            "  if ({n} != NULL) {{\n    m_{n} = at;\n    at += {bytes};"
        );
        match k {
            Kind::StateInOut => {
                let _ = writeln!(
                    c,
                    "    given_{n} = crane_state_handle(in, *{n});\n    crane_put_u32(in, m_{n}, given_{n});"
                );
            }
            Kind::Callbacks => {
                // logger, allocateMemory, freeMemory, stepFinished, componentEnvironment:
                // 1 where the host's is not NULL (the module never calls them).
                let _ = writeln!(
                    c,
                    "    crane_put_u32(in, m_{n}, {n}->logger != NULL);\n    crane_put_u32(in, m_{n} + 4, {n}->allocateMemory != NULL);\n    crane_put_u32(in, m_{n} + 8, {n}->freeMemory != NULL);\n    crane_put_u32(in, m_{n} + 12, {n}->stepFinished != NULL);\n    crane_put_u32(in, m_{n} + 16, 0);"
                );
            }
            _ => {}
        }
        c.push_str("  }\n");
        return;
    }
    match k {
        Kind::Size => {
            let _ = writeln!(c, "  m_{n} = (uint32_t){n};");
        }
        Kind::Str => {
            let _ = writeln!(c, "  m_{n} = crane_put_string(in, &at, {n});");
        }
        Kind::Array {
            elem,
            input,
            length,
        } => {
            let size = elem.module_size();
            let _ = writeln!(
                c,
                "  if ({n} != NULL) {{\n    m_{n} = at;\n    at += (uint32_t)((({length}) * {size}u + 7u) & ~(size_t)7u);"
            );
            if *input {
                match elem {
                    Elem::Str => {
                        let _ = writeln!(
                            c,
                            "    for (i = 0; i < {length}; i++) {{\n      crane_put_u32(in, m_{n} + (uint32_t)(4 * i), crane_put_string(in, &at, {n}[i]));\n    }}"
                        );
                    }
                    Elem::Binary => {
                        let _ = writeln!(
                            c,
                            "    for (i = 0; i < {length}; i++) {{\n      uint32_t here = 0;\n      if ({n}[i] != NULL && valueSizes != NULL) {{\n        here = at;\n        memcpy(crane_memory(in) + at, {n}[i], valueSizes[i]);\n        at += (uint32_t)((valueSizes[i] + 7u) & ~(size_t)7u);\n      }}\n      crane_put_u32(in, m_{n} + (uint32_t)(4 * i), here);\n    }}"
                        );
                    }
                    Elem::Plain(_) => {
                        let _ = writeln!(
                            c,
                            "    memcpy(crane_memory(in) + m_{n}, {n}, ({length}) * {size}u);"
                        );
                    }
                    e => {
                        let _ = writeln!(
                            c,
                            "    for (i = 0; i < {length}; i++) {{\n      {}\n    }}",
                            put_elem(
                                *e,
                                &format!("m_{n} + (uint32_t)({size} * i)"),
                                &format!("{n}[i]")
                            )
                        );
                    }
                }
            }
            c.push_str("  }\n");
        }
        Kind::State => {
            let _ = writeln!(c, "  m_{n} = crane_state_handle(in, {n});");
        }
        Kind::Callback => {
            let _ = writeln!(c, "  m_{n} = {n} != NULL;");
        }
        _ => {}
    }
}

fn copy_out(c: &mut String, p: &Param, k: &Kind) {
    let n = &p.name;
    match k {
        Kind::Array {
            elem,
            input: false,
            length,
        } => {
            let size = elem.module_size();
            let body = match elem {
                Elem::Plain(_) => {
                    format!("memcpy({n}, crane_memory(in) + m_{n}, ({length}) * {size}u);")
                }
                e => format!(
                    "for (i = 0; i < {length}; i++) {{\n      {}\n    }}",
                    get_elem(
                        *e,
                        &format!("{n}[i]"),
                        &format!("m_{n} + (uint32_t)({size} * i)")
                    )
                ),
            };
            let _ = writeln!(c, "  if ({n} != NULL) {{\n    {body}\n  }}");
        }
        Kind::Out(e) => {
            let _ = writeln!(
                c,
                "  if ({n} != NULL) {{\n    {}\n  }}",
                get_elem(*e, &format!("*{n}"), &format!("m_{n}"))
            );
        }
        Kind::StateInOut => {
            let _ = writeln!(
                c,
                "  if ({n} != NULL) {{\n    *{n} = crane_state_after(in, *{n}, given_{n}, crane_u32(in, m_{n}), &result);\n  }}"
            );
        }
        Kind::EventInfo => {
            let _ = writeln!(
                c,
                "  if ({n} != NULL) {{\n    {n}->newDiscreteStatesNeeded = (fmi2Boolean)crane_u32(in, m_{n});\n    {n}->terminateSimulation = (fmi2Boolean)crane_u32(in, m_{n} + 4);\n    {n}->nominalsOfContinuousStatesChanged = (fmi2Boolean)crane_u32(in, m_{n} + 8);\n    {n}->valuesOfContinuousStatesChanged = (fmi2Boolean)crane_u32(in, m_{n} + 12);\n    {n}->nextEventTimeDefined = (fmi2Boolean)crane_u32(in, m_{n} + 16);\n    memcpy(&{n}->nextEventTime, crane_memory(in) + m_{n} + 24, 8);\n  }}"
            );
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_headers_parse_into_every_function_of_the_standard() {
        let two = parse(FMI2_TYPES_H).unwrap();
        let three = parse(FMI3_TYPES_H).unwrap();
        // FMI 2.0: 44 functions (fmi2Functions.h), FMI 3.0: 75 (fmi3FunctionTypes.h).
        assert_eq!(
            two.len(),
            44,
            "{:?}",
            two.iter().map(|f| &f.name).collect::<Vec<_>>()
        );
        assert_eq!(three.len(), 75);
        let step = two.iter().find(|f| f.name == "fmi2GetReal").unwrap();
        assert_eq!(step.returns, "fmi2Status");
        assert_eq!(
            step.params,
            vec![
                Param {
                    ty: "fmi2Component".into(),
                    name: "c".into(),
                    array: false
                },
                Param {
                    ty: "const fmi2ValueReference".into(),
                    name: "vr".into(),
                    array: true
                },
                Param {
                    ty: "size_t".into(),
                    name: "nvr".into(),
                    array: false
                },
                Param {
                    ty: "fmi2Real".into(),
                    name: "value".into(),
                    array: true
                },
            ]
        );
        let version = two.iter().find(|f| f.name == "fmi2GetVersion").unwrap();
        assert_eq!(version.returns, "const char*");
    }

    #[test]
    fn every_parameter_of_both_standards_has_a_rule_and_every_array_its_length() {
        for header in [FMI2_TYPES_H, FMI3_TYPES_H] {
            for f in parse(header).unwrap() {
                for i in 0..f.params.len() {
                    let k = kind(&f, i).unwrap_or_else(|e| panic!("{e}"));
                    if let Kind::Array { length, .. } = k {
                        assert!(
                            f.params
                                .iter()
                                .any(|p| p.name == length && p.ty == "size_t")
                        );
                    }
                }
            }
        }
        let f = parse(FMI2_TYPES_H).unwrap();
        let dd = f
            .iter()
            .find(|f| f.name == "fmi2GetDirectionalDerivative")
            .unwrap();
        let lengths: Vec<String> = (0..dd.params.len())
            .filter_map(|i| match kind(dd, i).unwrap() {
                Kind::Array { length, .. } => Some(length),
                _ => None,
            })
            .collect();
        assert_eq!(lengths, ["nUnknown", "nKnown", "nKnown", "nUnknown"]);
    }
}
