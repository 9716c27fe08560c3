//! A scene description written back as mcrt's TOML format (`mcrt convert`): whatever front
//! end read it, the file written here reads into the same description, and so builds the
//! same scene and renders the same image bit for bit. Numbers are written in their shortest
//! form that reads back exactly; file names inside `dir` are written relative to it.

use super::desc::{Item, Object, SceneDesc, Value};
use std::path::Path;
use toml::{Table, Value as T};

/// The TOML text of `d`, for a file in the folder `dir` (absolute, as canonicalised).
pub fn to_toml(d: &SceneDesc, dir: &Path) -> String {
    let mut root = Table::new();
    if let Some(n) = &d.name {
        root.insert("name".into(), T::String(n.clone()));
    }
    root.insert("camera".into(), T::Table(object(&d.camera, dir)));
    for (key, o) in [("film", &d.film), ("sampler", &d.sampler), ("integrator", &d.integrator)] {
        if let Some(o) = o {
            root.insert(key.into(), T::Table(object(o, dir)));
        }
    }
    if !d.materials.is_empty() {
        let mut m = Table::new();
        for o in &d.materials {
            m.insert(o.id.clone().unwrap_or_default(), T::Table(object(o, dir)));
        }
        root.insert("materials".into(), T::Table(m));
    }
    if !d.groups.is_empty() {
        let mut g = Table::new();
        for o in &d.groups {
            g.insert(o.id.clone().unwrap_or_default(), T::Table(object(o, dir)));
        }
        root.insert("groups".into(), T::Table(g));
    }
    for (key, list) in [("shapes", &d.shapes), ("lights", &d.lights)] {
        if !list.is_empty() {
            root.insert(key.into(), T::Array(list.iter().map(|o| T::Table(object(o, dir))).collect()));
        }
    }
    if let Some(b) = &d.background {
        root.insert("background".into(), T::Table(object(b, dir)));
    }
    let body = toml::to_string(&root).unwrap_or_default();
    format!("# Written by `mcrt convert`: the same scene in mcrt's TOML format.\n\n{body}")
}

fn object(o: &Object, dir: &Path) -> Table {
    let mut t = Table::new();
    if let Some(k) = &o.kind {
        t.insert("type".into(), T::String(k.name.clone()));
    }
    for p in &o.params {
        t.insert(p.name.clone(), entry(&p.name, &p.value, dir));
    }
    t
}

/// The value of an entry `key`; a `file` (also inside a nested table: a texture) relative to
/// `dir`.
fn entry(key: &str, v: &Value, dir: &Path) -> T {
    match v {
        _ if key == "file" => relative(v, dir),
        Value::Table(entries) => T::Table(entries.iter().map(|(k, i)| (k.clone(), entry(k, &i.value, dir))).collect()),
        // (the shapes of a group: tables in a list)
        Value::List(items) => T::Array(items.iter().map(|i| entry("", &i.value, dir)).collect()),
        other => value(other),
    }
}

fn relative(v: &Value, dir: &Path) -> T {
    match v {
        Value::Str(s) => {
            let p = std::fs::canonicalize(s).unwrap_or_else(|_| Path::new(s).to_path_buf());
            let shown = match p.strip_prefix(dir) {
                Ok(rel) if !dir.as_os_str().is_empty() => rel.display().to_string(),
                _ => p.display().to_string(),
            };
            T::String(shown)
        }
        other => value(other),
    }
}

fn value(v: &Value) -> T {
    match v {
        Value::Bool(b) => T::Boolean(*b),
        Value::Int(i) => T::Integer(*i),
        Value::Float(f) => T::Float(*f),
        Value::Str(s) | Value::Ref(s) => T::String(s.clone()),
        Value::List(l) => T::Array(l.iter().map(|i: &Item| value(&i.value)).collect()),
        Value::Table(entries) => T::Table(entries.iter().map(|(k, i)| (k.clone(), value(&i.value))).collect()),
    }
}
