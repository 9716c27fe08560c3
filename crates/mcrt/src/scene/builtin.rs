//! Built-in scenes by name. Each is the TOML text of a file in `scenes/`, compiled in, and
//! goes through exactly the same parser and builder as a file, so `mcrt render cornell` and
//! `mcrt render scenes/cornell.toml` produce the same image bit for bit.

/// A named scene.
pub struct Builtin {
    pub name: &'static str,
    pub summary: &'static str,
    pub toml: &'static str,
}

pub const BUILTINS: &[Builtin] = &[Builtin {
    name: "cornell",
    summary: "Mitsuba 3's cornell_box(): diffuse box, rectangular area light, path tracer with max_depth 8",
    toml: include_str!("../../../../scenes/cornell.toml"),
}];

pub fn find(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}

pub fn names() -> Vec<&'static str> {
    BUILTINS.iter().map(|b| b.name).collect()
}
