//! `to_world`: a 4x4 row-major matrix, or a list of steps applied last first. A bad row or
//! step is reported at its own line.
//!
//! ```toml
//! to_world = [{ translate = [0, 1, 0] }, { rotate = { axis = [1, 0, 0], angle = 90 } }, { scale = 2 }]
//! to_world = [[1, 0, 0, 0], [0, 1, 0, 2], [0, 0, 1, 0], [0, 0, 0, 1]]
//! ```

use crate::error::Error;
use crate::math::{Transform, Vec3};
use crate::scene::desc::{Item, Origin, Value};

fn num(v: &Value) -> Option<f32> {
    v.number().map(|x| x as f32)
}

fn vec3_of(v: &Value) -> Option<Vec3> {
    match v {
        Value::List(a) if a.len() == 3 => Some(Vec3::new(num(&a[0].value)?, num(&a[1].value)?, num(&a[2].value)?)),
        _ => None,
    }
}

fn entry<'a>(t: &'a [(String, Item)], key: &str) -> Option<&'a Value> {
    t.iter().find(|(k, _)| k == key).map(|(_, i)| &i.value)
}

/// The transform written as `list` at `at`.
pub fn transform(list: &[Item], at: &Origin) -> Result<Transform, Error> {
    let is_matrix = !list.is_empty() && list.iter().all(|r| matches!(r.value, Value::List(_)));
    if is_matrix {
        return matrix(list, at);
    }
    let mut t = Transform::IDENTITY;
    for (i, step) in list.iter().enumerate() {
        let here = Origin { file: at.file.clone(), line: step.line, field: format!("{}[{i}]", at.field) };
        t = t.then_after(&self::step(&step.value).map_err(|why| here.error(why))?);
    }
    // the product of valid steps can still be numerically singular
    Transform::from_matrix(t.m).ok_or_else(|| at.error("the steps give a singular transform"))
}

fn matrix(rows: &[Item], at: &Origin) -> Result<Transform, Error> {
    if rows.len() != 4 {
        return Err(at.error(format!("a matrix needs 4 rows, got {}", rows.len())));
    }
    let mut m = [[0f32; 4]; 4];
    for (i, r) in rows.iter().enumerate() {
        let nums = match &r.value {
            Value::List(r) => r.iter().map(|x| num(&x.value)).collect::<Option<Vec<f32>>>(),
            _ => None,
        };
        match nums {
            Some(n) if n.len() == 4 => m[i].copy_from_slice(&n),
            _ => return Err(Origin { line: r.line, ..at.clone() }.error(format!("row {i} must be 4 numbers"))),
        }
    }
    Transform::from_rows(m).ok_or_else(|| at.error("singular, non-finite or non-affine matrix (last row must be [0, 0, 0, 1])"))
}

/// One step `{ translate | rotate | scale = … }`, or what is wrong with it.
fn step(v: &Value) -> Result<Transform, String> {
    let Value::Table(tab) = v else { return Err("expected a table such as { translate = [x, y, z] }".into()) };
    if tab.len() != 1 {
        return Err(format!("a step has exactly one of translate, rotate, scale; got {} keys", tab.len()));
    }
    let (k, val) = (&tab[0].0, &tab[0].1.value);
    match k.as_str() {
        "translate" => {
            vec3_of(val).filter(|v| v.is_finite()).map(Transform::translate).ok_or("translate needs [x, y, z] (finite numbers)".into())
        }
        "rotate" => {
            let Value::Table(r) = val else { return Err("rotate needs { axis = [x, y, z], angle = degrees }".into()) };
            if let Some((x, _)) = r.iter().find(|(k, _)| k != "axis" && k != "angle") {
                return Err(format!("rotate: unknown key `{x}`; allowed: axis, angle"));
            }
            match (entry(r, "axis").and_then(vec3_of), entry(r, "angle").and_then(num)) {
                (Some(a), Some(g)) if a.is_finite() && g.is_finite() => {
                    Transform::rotate(a, g).ok_or("rotate: the axis must not be zero".into())
                }
                _ => Err("rotate needs { axis = [x, y, z], angle = degrees }".into()),
            }
        }
        "scale" => {
            let s = match val {
                Value::List(_) => vec3_of(val),
                x => num(x).map(Vec3::splat),
            };
            s.and_then(Transform::scale).ok_or("scale needs a non-zero finite number or [x, y, z]".into())
        }
        other => Err(format!("unknown step `{other}`; allowed: translate, rotate, scale")),
    }
}
