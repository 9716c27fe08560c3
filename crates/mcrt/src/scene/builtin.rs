//! Built-in scenes by name. Each is the TOML text of a file in `scenes/`, compiled in, and
//! goes through exactly the same parser and builder as a file, so `mcrt render cornell` and
//! `mcrt render scenes/cornell.toml` produce the same image bit for bit. Besides the Cornell
//! box, they are the scenes that show each estimator at its best and its worst
//! (docs/estimators.md, "Which estimator where").

/// A named scene.
pub struct Builtin {
    pub name: &'static str,
    pub summary: &'static str,
    pub toml: &'static str,
}

/// A built-in whose text is `scenes/NAME.toml`: the file name is derived from the name, so the
/// two cannot drift apart.
macro_rules! builtin {
    ($name:literal, $summary:literal) => {
        Builtin { name: $name, summary: $summary, toml: include_str!(concat!("../../../../scenes/", $name, ".toml")) }
    };
}

pub const BUILTINS: &[Builtin] = &[
    builtin!("cornell", "Mitsuba 3's cornell_box(): diffuse box, rectangular area light, path tracer with max_depth 8"),
    builtin!("cornell-point", "cornell lit by a point light below the ceiling: only light sampling finds it (implicit is black)"),
    builtin!("cornell-small-light", "cornell with a light 1/10 as wide and deep, same power: BSDF sampling rarely hits it"),
    builtin!("cornell-large-light", "cornell with a light over 70% of the ceiling, same power: BSDF sampling hits it often"),
    builtin!("cornell-background", "cornell without light or ceiling, lit by a constant sky: BSDF sampling beats light sampling"),
    builtin!("cornell-spheres", "cornell with a mirror sphere and a glass sphere instead of the boxes: specular paths, a caustic"),
    builtin!("cornell-glossy", "cornell with a glossy floor and back wall under the large light: light sampling is noisy in the highlight"),
    builtin!("veach-mis", "Veach's MIS scene: four glossy plates, four sphere lights of equal power, direct lighting with MIS"),
    builtin!(
        "materials",
        "one sphere per BSDF: diffuse, phong, mirror, metals smooth and rough, glass smooth and frosted, plastics, a thin film"
    ),
    builtin!(
        "room",
        "a textured room: tiled floor, striped walls (a blend), a table, principled, metal and glass, a mirror, a cut-out plant"
    ),
];

pub fn find(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}

pub fn names() -> Vec<&'static str> {
    BUILTINS.iter().map(|b| b.name).collect()
}
