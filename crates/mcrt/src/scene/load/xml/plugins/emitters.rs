//! Emitters: area lights on shapes, point, spot and directional lights, the environment.

use super::*;

impl<'r> Mapper<'r> {
    /// An area emitter on a shape, as the inline table of the shape's `emitter`.
    pub(super) fn area(&mut self, o: &Obj, field: &str) -> Result<Option<Value>, Error> {
        if o.kind != "area" {
            return self.lenient_emitter(o, field, &format!("emitter `{}` on a shape is not supported; area is", o.kind)).map(|_| None);
        }
        let mut p = Props::new(o, field);
        let mut entries = vec![("type".to_string(), Item { value: Value::Str("area".into()), line: o.line })];
        let Some(n) = p.get("radiance") else { return Err(p.err(o.line, "radiance", "an area emitter needs `radiance`")) };
        let value = self.tex_value(&p, n, "radiance")?;
        entries.push(("radiance".into(), Item { value, line: n.line }));
        p.finish(self)?;
        Ok(Some(Value::Table(entries)))
    }

    pub(super) fn lenient_emitter(&mut self, o: &Obj, field: &str, why: &str) -> Result<(), Error> {
        if !self.lenient {
            return Err(o.error_at(o.line, field.to_string(), format!("{}: {why}", o.shown())));
        }
        self.warnings.insert(format!("{}: {why}; left out", o.shown()));
        Ok(())
    }

    pub(super) fn emitter(&mut self, o: &Obj, field: &str) -> Result<(), Error> {
        let mut p = Props::new(o, field);
        match o.kind.as_str() {
            "point" => {
                let mut out = object("point", p.here());
                let pos = p.get("position");
                let tw = p.transform("to_world")?;
                let (v, line) = match (pos, tw) {
                    (Some(_), Some((_, line))) => return Err(p.err(line, "to_world", "give `position` or `to_world`, not both")),
                    (Some(Named { prop: Prop::Vec3(v), line, .. }), None) => (*v, *line),
                    (Some(n), None) => return Err(p.err(n.line, "position", format!("expected a <point>, got <{}>", n.prop.kind()))),
                    (None, Some((m, line))) => (apply(&m, [0.0; 3], 1.0), line),
                    (None, None) => ([0.0; 3], o.line),
                };
                out.params.push(Param { name: "position".into(), value: vec3(v, line), origin: p.origin("position", line) });
                match p.get("intensity") {
                    Some(n) => {
                        let v = p.value(n)?;
                        out.params.push(Param { name: "intensity".into(), value: v, origin: p.origin("intensity", n.line) });
                    }
                    None => param(&mut out, "intensity", Value::Float(1.0)),
                }
                p.finish(self)?;
                self.desc.lights.push(out);
            }
            "spot" => {
                let mut out = object("spot", p.here());
                // the light sits at the origin of its to_world, shining along its +z (whose
                // x and y orient a texture)
                let (m, line) = p.transform("to_world")?.unwrap_or((super::super::props::IDENTITY, o.line));
                out.params.push(Param { name: "to_world".into(), value: matrix_value(&m, line), origin: p.origin("to_world", line) });
                match p.get("intensity") {
                    Some(n) => {
                        let v = p.value(n)?;
                        out.params.push(Param { name: "intensity".into(), value: v, origin: p.origin("intensity", n.line) });
                    }
                    None => param(&mut out, "intensity", Value::Float(1.0)),
                }
                self.pass_tex(&mut p, "texture", "texture", &mut out)?;
                p.pass("cutoff_angle", "cutoff_angle", &mut out)?;
                p.pass("beam_width", "beam_width", &mut out)?;
                p.finish(self)?;
                self.desc.lights.push(out);
            }
            "projector" => {
                let mut out = object("projector", p.here());
                let (m, line) = p.transform("to_world")?.unwrap_or((super::super::props::IDENTITY, o.line));
                out.params.push(Param { name: "to_world".into(), value: matrix_value(&m, line), origin: p.origin("to_world", line) });
                if p.get("irradiance").is_none() {
                    return Err(p.err(o.line, "irradiance", "a projector needs an `irradiance` texture"));
                }
                self.pass_tex(&mut p, "irradiance", "irradiance", &mut out)?;
                p.pass("scale", "scale", &mut out)?;
                p.pass("fov", "fov", &mut out)?;
                p.pass("fov_axis", "fov_axis", &mut out)?;
                super::sensor::focal_length(&mut p, &mut out)?;
                p.finish(self)?;
                self.desc.lights.push(out);
            }
            "directional" => {
                let mut out = object("directional", p.here());
                let dir = p.get("direction");
                let tw = p.transform("to_world")?;
                let (v, line) = match (dir, tw) {
                    (Some(_), Some((_, line))) => return Err(p.err(line, "to_world", "give `direction` or `to_world`, not both")),
                    (Some(Named { prop: Prop::Vec3(v), line, .. }), None) => (*v, *line),
                    (Some(n), None) => return Err(p.err(n.line, "direction", format!("expected a <vector>, got <{}>", n.prop.kind()))),
                    (None, Some((m, line))) => (apply(&m, [0.0, 0.0, 1.0], 0.0), line),
                    (None, None) => ([0.0, 0.0, 1.0], o.line),
                };
                out.params.push(Param { name: "direction".into(), value: vec3(v, line), origin: p.origin("direction", line) });
                match p.get("irradiance") {
                    Some(n) => {
                        let v = p.value(n)?;
                        out.params.push(Param { name: "irradiance".into(), value: v, origin: p.origin("irradiance", n.line) });
                    }
                    None => param(&mut out, "irradiance", Value::Float(1.0)),
                }
                p.finish(self)?;
                self.desc.lights.push(out);
            }
            "constant" | "envmap" => {
                if self.desc.background.is_some() {
                    return Err(p.err(o.line, field, "mcrt takes one environment emitter (constant or envmap); the scene has several"));
                }
                let mut out = object(&o.kind, p.here());
                if o.kind == "constant" {
                    match p.get("radiance") {
                        Some(n) => {
                            let v = p.value(n)?;
                            out.params.push(Param { name: "radiance".into(), value: v, origin: p.origin("radiance", n.line) });
                        }
                        None => param(&mut out, "radiance", Value::Float(1.0)),
                    }
                } else {
                    let Some((file, line)) = p.string("filename")? else {
                        return Err(p.err(o.line, "filename", "an envmap needs a `filename`"));
                    };
                    let path = self.reader.resolve(&file).map_err(|why| p.err(line, "filename", why))?;
                    out.params.push(Param {
                        name: "file".into(),
                        value: Value::Str(path.display().to_string()),
                        origin: p.origin("filename", line),
                    });
                    p.pass("scale", "scale", &mut out)?;
                    // Mitsuba looks a direction up at u = atan2(x, -z) / 2π, half a turn
                    // from mcrt's u = 1/2 + atan2(x, -z) / 2π: turning the map by 180°
                    // about y first gives Mitsuba's image
                    let (m, line) = p.transform("to_world")?.unwrap_or((super::super::props::IDENTITY, o.line));
                    let half_turn = [[-1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
                    let m = super::super::props::mul(&m, &half_turn);
                    out.params.push(Param { name: "to_world".into(), value: matrix_value(&m, line), origin: p.origin("to_world", line) });
                    param(&mut out, "filter", Value::Str("bilinear".into()));
                }
                p.finish(self)?;
                self.desc.background = Some(out);
            }
            k => self.lenient_emitter(
                o,
                field,
                &format!("emitter `{k}` is not supported yet; supported: point, spot, projector, directional, constant, envmap, and area on shapes"),
            )?,
        }
        Ok(())
    }
}
