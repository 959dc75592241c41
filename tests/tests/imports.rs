//! The house has no import cycles: no two source files of a workspace crate name each
//! other, directly or through others.
//!
//! A file names another when its code (not its comments, not its `#[cfg(test)]` part)
//! holds a path into the other's module: `crate::a::b…`, `super::…`, `self::…`, or a
//! child module's name (`child::item`). The path is taken to the deepest module it
//! reaches; `mod child;` alone is a declaration, not a use. Binaries (`src/bin/`) are
//! leaves and are left out.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

type Module = Vec<String>;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "bin") {
                rust_files(&path, out);
            }
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module a file under `src` holds (`lib.rs`, `a/mod.rs`: their directory's).
fn module_of(src: &Path, file: &Path) -> Module {
    let relative = file.strip_prefix(src).expect("a file under src");
    let mut parts: Module = relative
        .with_extension("")
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("lib" | "main" | "mod")
    ) {
        parts.pop();
    }
    parts
}

/// The code of a file without comments and without its `#[cfg(test)]` items: the item
/// after each such line, one line (`mod test_model;`) or a braced block (`mod tests { … }`)
/// to the brace that closes it.
fn code(text: &str) -> String {
    let mut out = String::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        let line = line.split_once("//").map_or(line, |(code, _)| code);
        if line.trim() == "#[cfg(test)]" {
            let mut depth = 0i64;
            for item in lines.by_ref() {
                let item = item.split_once("//").map_or(item, |(code, _)| code);
                depth += item.matches('{').count() as i64 - item.matches('}').count() as i64;
                if depth <= 0 && (item.contains('}') || item.trim_end().ends_with(';')) {
                    break;
                }
            }
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// The `a::b::c` paths that start at each `head` (`crate`, `super`, …) in `code`, a
/// brace group (`head::{a::b, c}`) giving one path per entry.
fn paths_after(code: &str, head: &str) -> Vec<Vec<String>> {
    let mut found = Vec::new();
    let pattern = format!("{head}::");
    let mut from = 0;
    while let Some(at) = code[from..].find(&pattern) {
        let start = from + at;
        from = start + pattern.len();
        if code[..start].chars().next_back().is_some_and(is_ident) {
            continue;
        }
        let rest = &code[from..];
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            for entry in group[..end].split(',') {
                found.push(segments(entry.trim()));
            }
        } else {
            let path = segments(rest);
            let len =
                path.iter().map(String::len).sum::<usize>() + 2 * path.len().saturating_sub(1);
            // `$crate::name!`: an exported macro, at the root by `#[macro_export]` wherever
            // it is written; invoking it names the file that defines it, not the root.
            if !rest[len..].starts_with('!') {
                found.push(path);
            }
        }
    }
    found
}

/// The leading `a::b::c` of `text`.
fn segments(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    loop {
        let len = rest.find(|c: char| !is_ident(c)).unwrap_or(rest.len());
        if len == 0 {
            break;
        }
        out.push(rest[..len].to_string());
        match rest[len..].strip_prefix("::") {
            Some(next) => rest = next,
            None => break,
        }
    }
    out
}

/// The deepest module of `modules` that `base` + `path` reaches.
fn reached(modules: &BTreeSet<Module>, base: &[String], path: &[String]) -> Module {
    (0..=path.len())
        .rev()
        .map(|n| [base, &path[..n]].concat())
        .find(|m| modules.contains(m))
        .unwrap_or_else(|| base.to_vec())
}

/// Each module of the crate at `src` and the modules it names.
fn imports(src: &Path) -> BTreeMap<Module, BTreeSet<Module>> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let modules: BTreeSet<Module> = files.iter().map(|f| module_of(src, f)).collect();
    let mut graph = BTreeMap::new();
    for file in &files {
        let module = module_of(src, file);
        let text = code(&std::fs::read_to_string(file).expect("a source file"));
        let mut named = BTreeSet::new();
        for path in paths_after(&text, "crate") {
            named.insert(reached(&modules, &[], &path));
        }
        let parent = &module[..module.len().saturating_sub(1)];
        for path in paths_after(&text, "super") {
            named.insert(reached(&modules, parent, &path));
        }
        for path in paths_after(&text, "self") {
            named.insert(reached(&modules, &module, &path));
        }
        // A child module named by its own name (`child::item`, `use child::…`).
        for child in modules.iter().filter(|m| m.len() == module.len() + 1) {
            let name = child.last().expect("a child has a name");
            if child.starts_with(&module)
                && paths_after(&text, name)
                    .iter()
                    .any(|p| !p.is_empty() || text.contains(&format!("{name}::{{")))
            {
                named.insert(child.clone());
            }
        }
        named.remove(&module);
        graph.insert(module, named);
    }
    graph
}

/// A cycle through `graph`, if there is one (depth-first search).
fn cycle(graph: &BTreeMap<Module, BTreeSet<Module>>) -> Option<Vec<Module>> {
    fn visit(
        m: &Module,
        graph: &BTreeMap<Module, BTreeSet<Module>>,
        path: &mut Vec<Module>,
        done: &mut BTreeSet<Module>,
    ) -> Option<Vec<Module>> {
        if let Some(at) = path.iter().position(|p| p == m) {
            let mut found = path[at..].to_vec();
            found.push(m.clone());
            return Some(found);
        }
        if !done.insert(m.clone()) {
            return None;
        }
        path.push(m.clone());
        for next in graph.get(m).into_iter().flatten() {
            if let Some(found) = visit(next, graph, path, done) {
                return Some(found);
            }
        }
        path.pop();
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|m| visit(m, graph, &mut Vec::new(), &mut done))
}

/// The workspace's crates (the root `Cargo.toml`'s `members`): their directory and `src`.
fn workspace_crates() -> Vec<(String, PathBuf)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).expect("the root Cargo.toml");
    let members = manifest
        .lines()
        .find_map(|l| l.trim().strip_prefix("members = ["))
        .expect("a one-line `members = [...]` in the root Cargo.toml");
    let crates: Vec<(String, PathBuf)> = members
        .split('"')
        .skip(1)
        .step_by(2)
        .map(|c| (c.to_string(), root.join(c).join("src")))
        .collect();
    assert!(crates.len() >= 8, "members: {crates:?}");
    crates
}

#[test]
fn no_two_files_of_a_crate_import_each_other_in_a_loop() {
    let mut cycles = Vec::new();
    for (name, src) in workspace_crates() {
        if let Some(found) = cycle(&imports(&src)) {
            let names: Vec<String> = found
                .iter()
                .map(|m| [name.to_string(), m.join("::")].join("::"))
                .collect();
            cycles.push(names.join(" → "));
        }
    }
    assert!(cycles.is_empty(), "import cycles:\n{}", cycles.join("\n"));
}

/// A crate's `src` of `files` (path, text) in a fresh temporary directory.
fn tree(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let src = std::env::temp_dir()
        .join(format!("imports-{}-{name}", std::process::id()))
        .join("src");
    let _ = std::fs::remove_dir_all(&src);
    for (path, text) in files {
        let path = src.join(path);
        std::fs::create_dir_all(path.parent().expect("a folder")).expect("a folder");
        std::fs::write(path, text).expect("a source file");
    }
    src
}

fn module(path: &[&str]) -> Module {
    path.iter().map(|p| p.to_string()).collect()
}

#[test]
fn the_checker_sees_a_loop_through_super_and_one_through_a_child() {
    // a names b through `crate::`, b names a through `super::`: a → b → a.
    let src = tree(
        "super",
        &[
            ("lib.rs", "mod a;\nmod b;\n"),
            ("a.rs", "use crate::b::f; // crate::a\n"),
            ("b.rs", "pub fn f() { super::a::g() }\n"),
        ],
    );
    let (a, b) = (module(&["a"]), module(&["b"]));
    assert_eq!(cycle(&imports(&src)), Some(vec![a.clone(), b, a]));
    // A parent that calls into its child, whose code names the parent: p → p::c → p.
    let src = tree(
        "child",
        &[
            ("lib.rs", "mod p;\n"),
            ("p/mod.rs", "mod c;\npub fn g() { c::f() }\npub fn h() {}\n"),
            ("p/c.rs", "pub fn f() { super::h() }\n"),
        ],
    );
    let (p, c) = (module(&["p"]), module(&["p", "c"]));
    assert_eq!(cycle(&imports(&src)), Some(vec![p.clone(), c, p]));
    // Code after a test-only item is still code: the root's use of a child after
    // `#[cfg(test)] mod t;`, and the child's of the root: (root) → a → (root).
    let src = tree(
        "after-test-item",
        &[
            (
                "lib.rs",
                "mod a;\n#[cfg(test)]\nmod t;\nuse a::f;\npub fn g() {}\n",
            ),
            ("a.rs", "pub fn f() { crate::g() }\n"),
            ("t.rs", "\n"),
        ],
    );
    assert_eq!(
        cycle(&imports(&src)),
        Some(vec![module(&[]), module(&["a"]), module(&[])])
    );
    // Declarations, comments and test code name nothing: no loop.
    let src = tree(
        "none",
        &[
            ("lib.rs", "mod a;\nmod b;\n"),
            ("a.rs", "use crate::b::f;\n"),
            (
                "b.rs",
                "// super::a\npub fn f() {}\n#[cfg(test)]\nuse super::a;\n",
            ),
        ],
    );
    assert_eq!(cycle(&imports(&src)), None);
    assert_eq!(
        paths_after("use crate::{x::y, z};", "crate"),
        vec![module(&["x", "y"]), module(&["z"])]
    );
    assert_eq!(
        paths_after("$crate::table::f($crate::field!(x))", "crate"),
        vec![module(&["table", "f"])]
    );
}
