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

pub const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "cornell",
        summary: "Mitsuba 3's cornell_box(): diffuse box, rectangular area light, path tracer with max_depth 8",
        toml: include_str!("../../../../scenes/cornell.toml"),
    },
    Builtin {
        name: "cornell-point",
        summary: "cornell lit by a point light below the ceiling: only light sampling finds it (implicit is black)",
        toml: include_str!("../../../../scenes/cornell-point.toml"),
    },
    Builtin {
        name: "cornell-small-light",
        summary: "cornell with a light 1/10 as wide and deep, same power: BSDF sampling rarely hits it",
        toml: include_str!("../../../../scenes/cornell-small-light.toml"),
    },
    Builtin {
        name: "cornell-large-light",
        summary: "cornell with a light over 70% of the ceiling, same power: BSDF sampling hits it often",
        toml: include_str!("../../../../scenes/cornell-large-light.toml"),
    },
    Builtin {
        name: "cornell-background",
        summary: "cornell without light or ceiling, lit by a constant sky: BSDF sampling beats light sampling",
        toml: include_str!("../../../../scenes/cornell-background.toml"),
    },
    Builtin {
        name: "cornell-spheres",
        summary: "cornell with a mirror sphere and a glass sphere instead of the boxes: specular paths, a caustic",
        toml: include_str!("../../../../scenes/cornell-spheres.toml"),
    },
    Builtin {
        name: "cornell-glossy",
        summary: "cornell with a glossy floor and back wall under the large light: light sampling is noisy in the highlight",
        toml: include_str!("../../../../scenes/cornell-glossy.toml"),
    },
    Builtin {
        name: "veach-mis",
        summary: "Veach's MIS scene: four glossy plates, four sphere lights of equal power, direct lighting with MIS",
        toml: include_str!("../../../../scenes/veach-mis.toml"),
    },
];

pub fn find(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}

pub fn names() -> Vec<&'static str> {
    BUILTINS.iter().map(|b| b.name).collect()
}
