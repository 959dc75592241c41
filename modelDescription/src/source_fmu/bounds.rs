//! Fewer bounds checks in the module's C, each removal proved by the packer line by line.
//!
//! wasm2c's C checks every load and store of the linear memory (the runtime has no guard
//! pages: no mmap, no signals), `addr + sizeof(t) > mem->size → trap`, and reads the
//! memory's `data` and `size` through the instance at every access; C lets a store
//! through the bytes alias them, so after every store both are loaded again. The
//! controller's step makes about 220 such accesses: with their checks it took 1.97× the
//! native step's instructions, 1.19× without any (issue 28). Two rewrites close most of
//! that gap and keep every access inside the memory:
//!
//! 1. **The memory in locals.** Each function that accesses the memory keeps
//!    `crane_mem = instance->w2c_memory.data` and `crane_size = …size` in two locals,
//!    set at its entry and again after every statement that calls anything but a memory
//!    access or a pure helper (the list below). Only `wasm_rt_grow_memory` changes the
//!    two (it may move the block), and it is reached only through such a call: so the
//!    locals equal the instance's fields wherever they are read. A call that does not
//!    fall through to the next line (in an `if`, a `goto`, a `switch`) would break that
//!    argument: the packer refuses the module then.
//! 2. **One check per run.** A run is a sequence of statements of one function with no
//!    label, no branch, no brace and no call (the list below): once its first statement
//!    executes, every one of them executes, unless a trap ends the call. Within a run,
//!    the accesses at `(u64)(v) + c` through variables that hold the same value (`v` not
//!    assigned in between, or a copy `a = b;` made in the run) are checked once, at the
//!    first of them, for the largest `c + sizeof(t)`; the rest are not checked. If that
//!    check fails, one of the run's later accesses would have trapped: the call traps
//!    earlier, before stores to a memory that no one reads again (a trapped instance
//!    is only freed) and with no call in between, so the host sees the same: an error,
//!    and the instance refusing all but being freed. Memory never shrinks, and nothing
//!    in a run grows it.
//!
//! A statement the pass does not recognise (it must be one assignment `w2c_x = e;`,
//! `w2c_x op= e;`, `instance->w2c_gN = e;` or one store, with one access at most) ends
//! the run and keeps its checks.

/// Names the generated C calls that neither grow the memory nor call out of the
/// function: the memory accesses, the reinterpretations, wasm2c's arithmetic helpers
/// (some trap, which ends the call) and the math functions. Any other call refreshes
/// the locals and ends a run.
const PURE: &[&str] = &[
    "i64_reinterpret_f64",
    "f64_reinterpret_i64",
    "i32_reinterpret_f32",
    "f32_reinterpret_i32",
    "DIV_S",
    "DIV_U",
    "REM_S",
    "REM_U",
    "I32_DIV_S",
    "I64_DIV_S",
    "I32_REM_S",
    "I64_REM_S",
    "I32_CLZ",
    "I64_CLZ",
    "I32_CTZ",
    "I64_CTZ",
    "I32_POPCNT",
    "I64_POPCNT",
    "I32_ROTL",
    "I32_ROTR",
    "I64_ROTL",
    "I64_ROTR",
    "I32_TRUNC_SAT_S_F64",
    "I32_TRUNC_SAT_U_F64",
    "I64_TRUNC_SAT_S_F64",
    "I64_TRUNC_SAT_U_F64",
    "I32_TRUNC_SAT_S_F32",
    "I32_TRUNC_SAT_U_F32",
    "I64_TRUNC_SAT_S_F32",
    "I64_TRUNC_SAT_U_F32",
    "wasm_fabs",
    "wasm_fabsf",
    "wasm_trunc",
    "wasm_truncf",
    "wasm_sqrt",
    "wasm_sqrtf",
    "wasm_ceil",
    "wasm_ceilf",
    "wasm_floor",
    "wasm_floorf",
    "wasm_nearbyint",
    "wasm_nearbyintf",
    "wasm_quiet",
    "wasm_quietf",
    "copysign",
    "copysignf",
];

use std::collections::HashMap;

const MEMORY: &str = "&instance->w2c_memory, ";
const REFRESH: &str =
    "  crane_mem = instance->w2c_memory.data; crane_size = instance->w2c_memory.size;";

/// A memory access helper of the module (`DEFINE_LOAD` / `DEFINE_STORE`): its name, the
/// type in memory, and for a load the two conversions, for a store the value's type.
struct Helper {
    name: String,
    args: Vec<String>,
    load: bool,
}

impl Helper {
    fn width(&self) -> Result<u64, String> {
        Ok(match self.args[0].as_str() {
            "u8" | "s8" => 1,
            "u16" | "s16" => 2,
            "u32" | "s32" | "f32" => 4,
            "u64" | "s64" | "f64" => 8,
            t => return Err(format!("{}: a memory type of unknown size {t}", self.name)),
        })
    }

    /// `NAME_m(mem, size, addr…)`, checked, and `NAME_nc(…)`, not, over the locals
    /// (`CRANE_AT`: the byte of the address, as wasm2c's own helpers place it).
    fn definitions(&self) -> String {
        let (name, t1) = (&self.name, &self.args[0]);
        let check = format!("  if (UNLIKELY(addr + sizeof({t1}) > size)) TRAP(OOB);\n");
        let mut out = String::new();
        for (suffix, check) in [("_m", check.as_str()), ("_nc", "")] {
            out.push_str(&if self.load {
                let (t2, t3) = (&self.args[1], &self.args[2]);
                format!(
                    "static inline {t3} {name}{suffix}(u8* mem, u64 size, u64 addr) {{\n{check}  \
                     {t1} result;\n  wasm_rt_memcpy(&result, &mem[CRANE_AT({t1})], sizeof({t1}));\n  \
                     wasm_asm(\"\" ::\"r\"(result));\n  return ({t3})({t2})result;\n}}\n"
                )
            } else {
                let t2 = &self.args[1];
                format!(
                    "static inline void {name}{suffix}(u8* mem, u64 size, u64 addr, {t2} value) {{\n{check}  \
                     {t1} wrapped = ({t1})value;\n  wasm_rt_memcpy(&mem[CRANE_AT({t1})], &wrapped, sizeof({t1}));\n}}\n"
                )
            });
        }
        out
    }
}

/// The module's helpers, from its `DEFINE_LOAD(name, t1, t2, t3)` and
/// `DEFINE_STORE(name, t1, t2)` lines.
fn helpers(c: &str) -> Result<Vec<Helper>, String> {
    let mut out = Vec::new();
    for line in c.lines() {
        for (prefix, load, n) in [("DEFINE_LOAD(", true, 4), ("DEFINE_STORE(", false, 3)] {
            let Some(rest) = line.strip_prefix(prefix).and_then(|r| r.strip_suffix(')')) else {
                continue;
            };
            let parts: Vec<String> = rest.split(',').map(|s| s.trim().to_string()).collect();
            if parts.len() != n || parts.iter().any(|p| !is_ident(p)) {
                return Err(format!("cannot read the helper {line}"));
            }
            let helper = Helper {
                name: parts[0].clone(),
                args: parts[1..].to_vec(),
                load,
            };
            helper.width()?;
            out.push(helper);
        }
    }
    if !out.iter().any(|h| h.load) || !out.iter().any(|h| !h.load) {
        return Err("the module defines no DEFINE_LOAD or no DEFINE_STORE helper".into());
    }
    Ok(out)
}

fn is_ident(s: &str) -> bool {
    !s.is_empty()
        && !s.starts_with(|c: char| c.is_ascii_digit())
        && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Every identifier followed by `(` in `s` (calls, macros and function-like casts).
fn called(s: &str) -> Vec<&str> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_alphabetic() || b[i] == b'_' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            if b.get(i) == Some(&b'(') {
                out.push(&s[start..i]);
            }
        } else {
            i += 1;
        }
    }
    out
}

/// One access in a line: its helper, the byte where the helper's name starts, and
/// when the address has the form `(u64)(w2c_v) + N`, the variable and `N + sizeof(t)`.
struct Access {
    helper: usize,
    at: usize,
    base: Option<(String, u64)>,
}

/// The line's accesses `NAME(&instance->w2c_memory, …` through the module's helpers.
fn accesses(line: &str, helpers: &[Helper]) -> Result<Vec<Access>, String> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(found) = line[from..].find(MEMORY) {
        let open = from + found;
        from = open + MEMORY.len();
        if open == 0 || line.as_bytes()[open - 1] != b'(' {
            continue; // memory_copy's second memory: a call
        }
        let at = line[..open - 1]
            .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .map_or(0, |i| i + 1);
        let Some(helper) = helpers.iter().position(|h| h.name == line[at..open - 1]) else {
            continue; // memory_fill, memory_copy, wasm_rt_grow_memory…: a call
        };
        let width = helpers[helper].width()?;
        let base = line[from..].strip_prefix("(u64)(").and_then(|r| {
            let (var, after) = r.split_once(')')?;
            if !(var.starts_with("w2c_") && is_ident(var)) {
                return None;
            }
            let (offset, tail) = match after.strip_prefix(" + ") {
                Some(t) => {
                    let digits = t.find(|c: char| !c.is_ascii_digit()).unwrap_or(t.len());
                    let tail = &t[digits..];
                    (
                        t[..digits].parse::<u64>().ok()?,
                        tail.strip_prefix('u').unwrap_or(tail),
                    )
                }
                None => (0, after),
            };
            // The address ends here: the load's `)` or the store's `, value`.
            (tail.starts_with(')') || tail.starts_with(", "))
                .then(|| (var.to_string(), offset + width))
        });
        out.push(Access { helper, at, base });
    }
    Ok(out)
}

/// What a statement that may stand in a run assigns: `Some((target, copy))` for an
/// assignment to a local (`copy`: the source of `w2c_a = w2c_b;`), `Some(("", None))` for
/// a global's or a store; `None` for any other statement, which ends the run.
fn assigned(s: &str, store: bool) -> Option<(&str, Option<&str>)> {
    let body = s.strip_suffix(';')?;
    if body.contains(';') || body.contains("++") || body.contains("--") {
        return None;
    }
    if store {
        return (!has_assignment(body)).then_some(("", None));
    }
    let (lhs, op_rhs) = body.split_once(' ')?;
    let (op, rhs) = op_rhs.split_once(' ')?;
    const OPS: [&str; 11] = [
        "=", "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "<<=", ">>=",
    ];
    if !OPS.contains(&op) || has_assignment(rhs) {
        return None;
    }
    if let Some(global) = lhs.strip_prefix("instance->")
        && global.starts_with("w2c_g")
        && is_ident(global)
    {
        return Some(("", None));
    }
    if !(lhs.starts_with("w2c_") && is_ident(lhs)) {
        return None;
    }
    let copy = (op == "=" && rhs.starts_with("w2c_") && is_ident(rhs)).then_some(rhs);
    Some((lhs, copy))
}

/// Whether `s` holds an assignment operator (an `=` not part of `==`, `!=`, `<=`, `>=`).
fn has_assignment(s: &str) -> bool {
    let b = s.as_bytes();
    (0..b.len()).any(|i| {
        b[i] == b'='
            && b.get(i + 1) != Some(&b'=')
            && !(i > 0 && matches!(b[i - 1], b'=' | b'!' | b'<' | b'>'))
    })
}

/// A label, a branch, a brace or a `return`: what ends a run.
fn is_control(s: &str) -> bool {
    s.ends_with(":;")
        || s.contains(['{', '}'])
        || s.contains("goto ")
        || [
            "if ", "if(", "switch", "case ", "default", "while", "for ", "do ", "return",
        ]
        .iter()
        .any(|k| s.starts_with(k))
}

/// The module's C with the two rewrites; the helpers' `_m`/`_nc` forms are defined
/// after its last `DEFINE_STORE` line.
pub fn rewrite(c: &str) -> Result<String, String> {
    let helpers = helpers(c)?;
    let last_store = c
        .lines()
        .rfind(|l| l.starts_with("DEFINE_STORE("))
        .ok_or("no DEFINE_STORE")?;
    let mut out = String::with_capacity(c.len() + c.len() / 8);
    let mut lines = c.lines();
    let mut defined = false;
    while let Some(line) = lines.next() {
        out.push_str(line);
        out.push('\n');
        if line == last_store && !defined {
            out.push_str(
                "/* crane-fmu: the accesses over the memory kept in two locals \
                 (modelDescription/src/source_fmu/bounds.rs). */\n\
                 #if WABT_BIG_ENDIAN\n#define CRANE_AT(t) (size - addr - sizeof(t))\n\
                 #else\n#define CRANE_AT(t) (addr)\n#endif\n",
            );
            for h in &helpers {
                out.push_str(&h.definitions());
            }
            defined = true;
        }
        if line.starts_with([' ', '#']) || !line.contains("_instance_t* instance") {
            continue;
        }
        // A long parameter list goes on over indented lines (a declaration ends `);`).
        let mut header = line;
        while header.ends_with(", ") || header.ends_with(',') {
            let Some(next) = lines.next() else { break };
            out.push_str(next);
            out.push('\n');
            header = next;
        }
        if header.ends_with(") {") {
            if !defined {
                return Err(format!("{line}…: a function before the memory's helpers"));
            }
            let body: Vec<&str> = lines.by_ref().take_while(|l| *l != "}").collect();
            function(&body, &helpers, &mut out).map_err(|e| format!("{line}…: {e}"))?;
            out.push_str("}\n");
        }
    }
    Ok(out)
}

/// The value of a variable within a run: the variable that holds it and the count of
/// that variable's assignments before.
type Value = (String, u32);

/// A run's accesses of known base, and the copies made in it.
#[derive(Default)]
struct Run<'a> {
    accesses: Vec<(Value, usize, usize, String, u64)>,
    copies: HashMap<&'a str, Value>,
}

/// What the pass does to each line of a function.
#[derive(Clone, Default)]
struct Edit {
    /// The bytes of the accesses not to check.
    unchecked: Vec<usize>,
    /// The checks before the line.
    checks: Vec<String>,
    /// The locals set again after it.
    refresh: bool,
}

impl Run<'_> {
    /// The run ends: one check per value accessed twice or more, at its first access.
    fn end(&mut self, edits: &mut [Edit]) {
        let mut done: Vec<&Value> = Vec::new();
        for (value, line, _, var, _) in &self.accesses {
            if done.contains(&value) {
                continue;
            }
            done.push(value);
            let group: Vec<_> = self.accesses.iter().filter(|a| a.0 == *value).collect();
            if group.len() < 2 {
                continue;
            }
            let end = group.iter().map(|a| a.4).max().unwrap_or(0);
            edits[*line].checks.push(format!(
                "  if (UNLIKELY((u64)({var}) + {end}u > crane_size)) TRAP(OOB);"
            ));
            for a in group {
                edits[a.1].unchecked.push(a.2);
            }
        }
        self.accesses.clear();
        self.copies.clear();
    }
}

/// One function's body, rewritten (as it is when it accesses no memory).
fn function(body: &[&str], helpers: &[Helper], out: &mut String) -> Result<(), String> {
    let mut edits = vec![Edit::default(); body.len()];
    let mut version: HashMap<&str, u32> = HashMap::new();
    let mut run = Run::default();
    let mut found = Vec::with_capacity(body.len());
    for (i, line) in body.iter().enumerate() {
        let s = line.trim();
        let here = accesses(line, helpers)?;
        let calls: Vec<&str> = called(s)
            .into_iter()
            .filter(|n| !PURE.contains(n) && !helpers.iter().any(|h| h.name == *n))
            .collect();
        let control = is_control(s);
        if !calls.is_empty() {
            if control && !s.starts_with("return ") {
                return Err(format!(
                    "a call ({}) in a statement that may not fall through: {s}",
                    calls.join(", ")
                ));
            }
            edits[i].refresh = !s.starts_with("return ");
        }
        let store = here.len() == 1
            && !helpers[here[0].helper].load
            && s.starts_with(helpers[here[0].helper].name.as_str());
        let statement = if control || !calls.is_empty() || here.len() > 1 {
            None
        } else {
            assigned(s, store)
        };
        let value = |v: &str, run: &Run| {
            run.copies
                .get(v)
                .cloned()
                .unwrap_or_else(|| (v.to_string(), version.get(v).copied().unwrap_or(0)))
        };
        match statement {
            None => run.end(&mut edits),
            Some((target, copy)) => {
                if let Some(Access {
                    at,
                    base: Some((var, end)),
                    ..
                }) = here.first()
                {
                    let v = value(var, &run);
                    run.accesses.push((v, i, *at, var.clone(), *end));
                }
                if !target.is_empty() {
                    let source = copy.map(|src| value(src, &run));
                    *version.entry(target).or_insert(0) += 1;
                    match source {
                        Some(v) => run.copies.insert(target, v),
                        None => run.copies.remove(target),
                    };
                }
            }
        }
        found.push(here);
    }
    run.end(&mut edits);
    if found.iter().all(Vec::is_empty) {
        for l in body {
            out.push_str(l);
            out.push('\n');
        }
        return Ok(());
    }
    out.push_str("  u8* crane_mem = instance->w2c_memory.data; u64 crane_size = instance->w2c_memory.size;\n");
    for ((line, here), edit) in body.iter().zip(&found).zip(&edits) {
        for check in &edit.checks {
            out.push_str(check);
            out.push('\n');
        }
        let mut from = 0;
        for a in here {
            let name = &helpers[a.helper].name;
            out.push_str(&line[from..a.at]);
            out.push_str(name);
            out.push_str(if edit.unchecked.contains(&a.at) {
                "_nc("
            } else {
                "_m("
            });
            out.push_str("crane_mem, crane_size, ");
            from = a.at + name.len() + 1 + MEMORY.len();
        }
        out.push_str(&line[from..]);
        out.push('\n');
        if edit.refresh {
            out.push_str(REFRESH);
            out.push('\n');
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const PRELUDE: &str = "DEFINE_LOAD(i32_load, u32, u32, u32)\nDEFINE_LOAD(i64_load, u64, u64, u64)\n\
                           DEFINE_STORE(i64_store, u64, u64)\nDEFINE_STORE(i32_store8, u8, u32)\n";

    /// The rewritten body of `static void w2c_f1(…) { BODY }`.
    fn body(lines: &str) -> String {
        let c = format!(
            "{PRELUDE}static void w2c_f1(Z_m_instance_t* instance, u32 w2c_p0) {{\n{lines}}}\n"
        );
        let out = rewrite(&c).unwrap();
        let start = out.find("u32 w2c_p0) {\n").unwrap() + "u32 w2c_p0) {\n".len();
        out[start..].to_string()
    }

    #[test]
    fn one_check_for_a_runs_accesses_from_one_value_at_the_first() {
        let out = body(
            "  w2c_i0 = w2c_p0;\n  w2c_j1 = i64_load(&instance->w2c_memory, (u64)(w2c_i0) + 16u);\n  \
             i64_store(&instance->w2c_memory, (u64)(w2c_p0) + 8, w2c_j1);\n  \
             w2c_i1 = i32_load8_u(&instance->w2c_memory, (u64)(w2c_i1));\n",
        );
        assert!(
            out.contains(
                "  w2c_i0 = w2c_p0;\n  if (UNLIKELY((u64)(w2c_i0) + 24u > crane_size)) TRAP(OOB);\n  \
                 w2c_j1 = i64_load_nc(crane_mem, crane_size, (u64)(w2c_i0) + 16u);\n  \
                 i64_store_nc(crane_mem, crane_size, (u64)(w2c_p0) + 8, w2c_j1);\n"
            ),
            "{out}"
        );
        // A helper the module does not define is left alone; one access alone keeps its check.
        assert!(
            out.contains("i32_load8_u(&instance->w2c_memory, (u64)(w2c_i1));"),
            "{out}"
        );
        assert!(
            out.starts_with("  u8* crane_mem = instance->w2c_memory.data;"),
            "{out}"
        );
    }

    #[test]
    fn a_label_a_branch_an_assignment_or_a_call_between_keeps_both_checks() {
        let load = "  w2c_j1 = i64_load(&instance->w2c_memory, (u64)(w2c_p0) + 16u);\n";
        for between in [
            "  w2c_B1:;\n",
            "  if (w2c_i0) {goto w2c_B2;}\n",
            "  w2c_p0 += w2c_i1;\n",
            "  w2c_p0 = w2c_i1;\n",
            "  w2c_p0++;\n",
            "  w2c_i0 = w2c_i1; w2c_p0 = w2c_i2;\n",
            "  w2c_f2(instance, w2c_i0);\n",
            "  w2c_i0 = w2c_f2(instance);\n",
            "  FUNC_EPILOGUE;\n",
            // What writes w2c_p0 unseen, or a statement the pass does not know.
            "  w2c_i0 = w2c_i1; w2c_p0++;\n",
            "  w2c_i0 = w2c_p0++;\n",
            "  w2c_i0 = w2c_p0--;\n",
            "  w2c_i0 = w2c_p0 = w2c_i1;\n",
            "  i64_store(&instance->w2c_memory, (u64)(w2c_i0), w2c_p0 = w2c_i1);\n",
            "  w2c_i0 < w2c_i1;\n",
            "  instance->w2c_T0 = w2c_i1;\n",
            "  x = w2c_i1;\n",
            "  w2c_j1 = i64_load(&instance->w2c_memory, (u64)(w2c_i0)) + i64_load(&instance->w2c_memory, (u64)(w2c_i1));\n",
        ] {
            let out = body(&format!("{load}{between}{load}"));
            assert_eq!(
                out.matches("i64_load_m(crane_mem, crane_size, (u64)(w2c_p0) + 16u)")
                    .count(),
                2,
                "{between}: {out}"
            );
            assert!(
                !out.contains("_nc(") && !out.contains("TRAP(OOB)"),
                "{between}: {out}"
            );
        }
    }

    #[test]
    fn what_the_pass_cannot_read_is_no_value_it_merges() {
        // A compound assignment is no copy; a base that is no local of wasm2c's, or an
        // address of another form, keeps its check.
        for (first, between, second) in [
            (
                "(u64)(w2c_i1) + 16u",
                "  w2c_p0 += w2c_i1;\n",
                "(u64)(w2c_p0) + 16u",
            ),
            ("(u64)(crane_x)", "", "(u64)(crane_x) + 8u"),
            ("(u64)(w2c_p0) * 2u", "", "(u64)(w2c_p0) * 2u"),
            ("(u64)(w2c_p0 + 1)", "", "(u64)(w2c_p0 + 1)"),
        ] {
            let load = |addr| format!("  w2c_j1 = i64_load(&instance->w2c_memory, {addr});\n");
            let out = body(&format!("{}{between}{}", load(first), load(second)));
            assert!(!out.contains("_nc("), "{first} … {second}: {out}");
        }
        // A global's assignment and a store are statements of a run.
        let load = "  w2c_j1 = i64_load(&instance->w2c_memory, (u64)(w2c_p0) + 16u);\n";
        let out = body(&format!(
            "{load}  instance->w2c_g0 = w2c_i1;\n  i64_store(&instance->w2c_memory, (u64)(w2c_p0), w2c_j1);\n{load}"
        ));
        assert_eq!(out.matches("_nc(crane_mem").count(), 3, "{out}");
    }

    #[test]
    fn the_readers_of_names_and_assignments() {
        for (s, is) in [
            ("a = b", true),
            ("=b", true),
            ("a += b", true),
            ("a == b", false),
            ("a != b", false),
            ("a <= b", false),
            ("a >= b", false),
            ("a ? b : c", false),
        ] {
            assert_eq!(has_assignment(s), is, "{s}");
        }
        for (s, is) in [
            ("w2c_i0", true),
            ("_x1", true),
            ("", false),
            ("1a", false),
            ("a-b", false),
        ] {
            assert_eq!(is_ident(s), is, "{s}");
        }
        assert_eq!(called("x = f(g(1)) + (u64)(y) + w2c_f1"), ["f", "g"]);
        assert_eq!(called("h(x, w2c_f12("), ["h", "w2c_f12"]);
        let known = helpers(PRELUDE).unwrap();
        assert!(
            accesses("&instance->w2c_memory, x", &known)
                .unwrap()
                .is_empty()
        );
        let a = accesses(
            "  f(&instance->w2c_memory, &instance->w2c_memory, 1);",
            &known,
        )
        .unwrap();
        assert!(a.is_empty());
        let both = "DEFINE_LOAD(i64_load, u64, u64, u64)\nDEFINE_STORE(i64_store, u64, u64)\n";
        assert_eq!(helpers(both).unwrap().len(), 2);
        for bad in [
            "DEFINE_LOAD(i32_load, u32, u32)",
            "DEFINE_LOAD(i32 load, u32, u32, u32)",
            "DEFINE_STORE(i32_store, u32, u32, u32)",
        ] {
            assert!(helpers(&format!("{bad}\n{both}")).is_err(), "{bad}");
        }
        assert!(
            helpers("DEFINE_LOAD(i32_load, u32, u32, u32)\n").is_err(),
            "no store"
        );
        assert!(
            helpers("DEFINE_STORE(i32_store, u32, u32)\n").is_err(),
            "no load"
        );
    }

    #[test]
    fn a_copy_made_before_the_run_is_not_the_same_value_in_it() {
        // After the label another path may have set w2c_i0: it is not w2c_p0's copy.
        let out = body(
            "  w2c_i0 = w2c_p0;\n  w2c_B1:;\n  w2c_j1 = i64_load(&instance->w2c_memory, (u64)(w2c_i0));\n  \
             w2c_j1 = i64_load(&instance->w2c_memory, (u64)(w2c_p0) + 8u);\n",
        );
        assert_eq!(out.matches("i64_load_m(").count(), 2, "{out}");
    }

    #[test]
    fn the_locals_are_set_again_after_every_call_and_a_call_that_may_branch_is_refused() {
        let out = body(
            "  w2c_i0 = w2c_f2(instance, w2c_p0);\n  w2c_j1 = i64_load(&instance->w2c_memory, (u64)(w2c_i0));\n  \
             memory_fill(&instance->w2c_memory, w2c_i0, w2c_i1, w2c_i2);\n  \
             w2c_d0 = f64_reinterpret_i64(w2c_j1);\n  return w2c_f3(instance);\n",
        );
        assert_eq!(out.matches(REFRESH).count(), 2, "{out}");
        assert!(
            out.contains(&format!("w2c_f2(instance, w2c_p0);\n{REFRESH}\n")),
            "{out}"
        );
        assert!(out.contains(&format!("w2c_i2);\n{REFRESH}\n")), "{out}");
        let c = format!(
            "{PRELUDE}static void w2c_f1(Z_m_instance_t* instance, u32 w2c_p0) {{\n  \
             w2c_j1 = i64_load(&instance->w2c_memory, (u64)(w2c_p0));\n  if (w2c_f2(instance)) {{goto w2c_B1;}}\n}}\n"
        );
        assert!(rewrite(&c).unwrap_err().contains("may not fall through"));
        for line in [
            "  w2c_f2(instance); w2c_B1:;",
            "  w2c_f2(instance);}",
            "  w2c_f2(instance); goto w2c_B1;",
            "  while (w2c_f2(instance)) w2c_i0 = 1;",
        ] {
            let c = format!(
                "{PRELUDE}static void w2c_f1(Z_m_instance_t* instance, u32 w2c_p0) {{\n  \
                 w2c_j1 = i64_load(&instance->w2c_memory, (u64)(w2c_p0));\n{line}\n}}\n"
            );
            assert!(
                rewrite(&c).unwrap_err().contains("may not fall through"),
                "{line}"
            );
        }
    }

    #[test]
    fn a_long_parameter_list_over_two_lines_is_one_function_and_a_declaration_none() {
        let load = "  w2c_j1 = i64_load(&instance->w2c_memory, (u64)(w2c_p0) + 16u);\n";
        let c = format!(
            "{PRELUDE}static void w2c_f1(Z_m_instance_t* instance, u32 w2c_p0, \n    u32 w2c_p1);\n\
             static void w2c_f1(Z_m_instance_t* instance, u32 w2c_p0, \n    u32 w2c_p1) {{\n{load}{load}}}\n"
        );
        let out = rewrite(&c).unwrap();
        assert!(
            out.contains("    u32 w2c_p1);\nstatic void w2c_f1("),
            "{out}"
        );
        // An indented line is no function's head.
        let indented =
            format!("{PRELUDE} static void w2c_f1(Z_m_instance_t* instance) {{\n{load}{load}}}\n");
        assert!(!rewrite(&indented).unwrap().contains("crane_mem"));
        assert!(out.contains("    u32 w2c_p1) {\n  u8* crane_mem"), "{out}");
        assert_eq!(out.matches("i64_load_nc(crane_mem").count(), 2, "{out}");
        let early = format!("static void w2c_f1(Z_m_instance_t* instance) {{\n{load}}}\n{PRELUDE}");
        assert!(
            rewrite(&early)
                .unwrap_err()
                .contains("before the memory's helpers")
        );
    }

    #[test]
    fn a_function_without_accesses_and_the_rest_of_the_file_stay_as_they_are() {
        let c = format!(
            "{PRELUDE}static void w2c_f1(Z_m_instance_t* instance, u32 w2c_p0) {{\n  w2c_f2(instance, w2c_p0);\n}}\nint x;\n"
        );
        let out = rewrite(&c).unwrap();
        assert!(out.ends_with("static void w2c_f1(Z_m_instance_t* instance, u32 w2c_p0) {\n  w2c_f2(instance, w2c_p0);\n}\nint x;\n"), "{out}");
        assert!(out.contains("static inline void i32_store8_nc(u8* mem, u64 size, u64 addr, u32 value) {\n  u8 wrapped"), "{out}");
        assert!(out.contains("static inline u64 i64_load_m(u8* mem, u64 size, u64 addr) {\n  if (UNLIKELY(addr + sizeof(u64) > size)) TRAP(OOB);"), "{out}");
        assert!(rewrite("int x;\n").is_err());
        assert!(
            rewrite(&format!(
                "{PRELUDE}DEFINE_LOAD(f128_load, f128, f128, f128)\n"
            ))
            .unwrap_err()
            .contains("unknown size")
        );
    }
}
