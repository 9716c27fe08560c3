//! The sensor and what it holds: the camera, the film and its filter, the sampler.

use super::*;

impl<'r> Mapper<'r> {
    pub(super) fn sensor(&mut self, o: &Obj) -> Result<(), Error> {
        let mut p = Props::new(o, "sensor");
        if !["perspective", "thinlens", "orthographic"].contains(&o.kind.as_str()) {
            return Err(self.unsupported(
                o,
                "sensor",
                &format!("sensor `{}` is not supported; supported: perspective, thinlens, orthographic", o.kind),
            ));
        }
        let mut cam = object(&o.kind, p.here());
        p.pass("to_world", "to_world", &mut cam)?;
        p.pass("near_clip", "near_clip", &mut cam)?;
        p.pass("far_clip", "far_clip", &mut cam)?;
        if o.kind != "orthographic" {
            p.pass("fov", "fov", &mut cam)?;
            p.pass("fov_axis", "fov_axis", &mut cam)?;
            focal_length(&mut p, &mut cam)?;
            p.pass("principal_point_offset_x", "principal_point_offset_x", &mut cam)?;
            p.pass("principal_point_offset_y", "principal_point_offset_y", &mut cam)?;
        }
        if o.kind == "thinlens" {
            p.pass("aperture_radius", "aperture_radius", &mut cam)?;
            p.pass("focus_distance", "focus_distance", &mut cam)?;
        } else {
            // a pinhole has no focus; Mitsuba's perspective camera takes it and ignores it
            p.ignore("focus_distance");
        }
        for k in ["shutter_open", "shutter_close"] {
            if let Some((t, line)) = p.number(k)? {
                if t != 0.0 {
                    return Err(p.err(line, k, "motion blur is not supported: the shutter must stay at 0"));
                }
            }
        }
        self.desc.camera = cam;
        let (mut film, mut sampler) = (None, None);
        for n in p.children() {
            match &n.prop {
                Prop::Object(c) if c.tag == "film" && film.is_none() => film = Some(self.film(c)?),
                Prop::Object(c) if c.tag == "sampler" && sampler.is_none() => sampler = Some(self.sampler(c)?),
                Prop::Object(c) => {
                    return Err(c.error_at(c.line, "sensor", format!("unexpected {} in <sensor> (one film and one sampler)", c.shown())))
                }
                _ => return Err(p.err(n.line, "sensor", "unexpected reference in <sensor>")),
            }
        }
        p.finish(self)?;
        // Mitsuba's defaults: a 768 x 576 hdrfilm with a gaussian filter, 4 independent samples
        self.desc.film = Some(match film {
            Some(f) => f,
            None => {
                let mut f = object("hdrfilm", Origin { field: "sensor.film".into(), ..self.desc.camera.origin.clone() });
                f.kind = None;
                param(&mut f, "width", Value::Int(768));
                param(&mut f, "height", Value::Int(576));
                param(&mut f, "filter", Value::Str("gaussian".into()));
                f
            }
        });
        self.desc.sampler = Some(match sampler {
            Some(s) => s,
            None => {
                let mut s = object("independent", Origin { field: "sensor.sampler".into(), ..self.desc.camera.origin.clone() });
                param(&mut s, "spp", Value::Int(4));
                s
            }
        });
        Ok(())
    }

    pub(super) fn film(&mut self, o: &Obj) -> Result<Object, Error> {
        let mut p = Props::new(o, "sensor.film");
        if o.kind != "hdrfilm" {
            return Err(self.unsupported(o, "sensor.film", &format!("film `{}` is not supported; supported: hdrfilm", o.kind)));
        }
        let mut f = object("hdrfilm", p.here());
        f.kind = None;
        for (name, default) in [("width", 768), ("height", 576)] {
            match p.get(name) {
                Some(n) => {
                    let v = p.value(n)?;
                    f.params.push(Param { name: name.into(), value: v, origin: p.origin(name, n.line) });
                }
                None => param(&mut f, name, Value::Int(default)),
            }
        }
        // the output format is chosen by the output file's name
        for k in ["file_format", "component_format", "banner", "compensate"] {
            p.ignore(k);
        }
        for k in ["crop_offset_x", "crop_offset_y", "crop_width", "crop_height", "pixel_format"] {
            p.pass(k, k, &mut f)?;
        }
        if let Some(Named { prop: Prop::Bool(true), line, .. }) = p.get("sample_border") {
            return Err(p.err(*line, "sample_border", "sample_border = true is not supported"));
        }
        let mut filter = None;
        for n in p.children() {
            match &n.prop {
                Prop::Object(c) if c.tag == "rfilter" && filter.is_none() => filter = Some(self.rfilter(c)?),
                _ => return Err(p.err(n.line, "film", "unexpected object in <film> (one rfilter)")),
            }
        }
        let filter = filter.unwrap_or(Value::Str("gaussian".into()));
        param(&mut f, "filter", filter);
        p.finish(self)?;
        Ok(f)
    }

    pub(super) fn rfilter(&mut self, o: &Obj) -> Result<Value, Error> {
        let mut p = Props::new(o, "sensor.film.rfilter");
        let v = match o.kind.as_str() {
            "box" => Value::Str(o.kind.clone()),
            "tent" => match p.number("radius")? {
                None => Value::Str("tent".into()),
                Some((r, line)) => Value::Table(vec![
                    ("type".into(), Item { value: Value::Str("tent".into()), line: o.line }),
                    ("radius".into(), Item { value: Value::Float(r), line }),
                ]),
            },
            "gaussian" => match p.number("stddev")? {
                None => Value::Str("gaussian".into()),
                Some((s, line)) => Value::Table(vec![
                    ("type".into(), Item { value: Value::Str("gaussian".into()), line: o.line }),
                    ("stddev".into(), Item { value: Value::Float(s), line }),
                ]),
            },
            k => return Err(self.unsupported(o, "rfilter", &format!("filter `{k}` is not supported; supported: box, tent, gaussian"))),
        };
        p.finish(self)?;
        Ok(v)
    }

    pub(super) fn sampler(&mut self, o: &Obj) -> Result<Object, Error> {
        let mut p = Props::new(o, "sensor.sampler");
        let (n, line) = p.integer("sample_count")?.unwrap_or((4, o.line));
        // the seed shifts the noise only; mcrt's comes from the command line
        p.ignore("seed");
        p.ignore("jitter");
        // each kind renders the count Mitsuba 3 rounds it to
        let kind = match o.kind.as_str() {
            "independent" => "independent",
            "stratified" => "stratified",
            // Mitsuba's low-discrepancy samplers: mcrt's own of the same family
            "ldsampler" => "sobol",
            "multijitter" | "orthogonal" => "pmj",
            k => {
                return Err(self.unsupported(
                    o,
                    "sampler",
                    &format!("sampler `{k}` is not supported; supported: independent, stratified, multijitter, ldsampler, orthogonal"),
                ));
            }
        };
        let n = mitsuba_sample_count(&o.kind, n.max(1));
        p.ignore("scramble_seed");
        p.ignore("strength");
        let mut s = object(kind, p.here());
        s.params.push(Param { name: "spp".into(), value: Value::Int(n), origin: p.origin("sample_count", line) });
        p.finish(self)?;
        Ok(s)
    }
}

/// `focal_length`, which Mitsuba writes as a string with its unit ("35mm") or as a number,
/// as a number of millimetres (a camera's, a projector's).
pub(super) fn focal_length(p: &mut Props, out: &mut Object) -> Result<(), Error> {
    let Some(n) = p.get("focal_length") else { return Ok(()) };
    let mm = match &n.prop {
        Prop::Str(s) => s.trim().trim_end_matches("mm").trim().parse::<f64>().ok(),
        Prop::Float(x) => Some(*x),
        Prop::Int(i) => Some(*i as f64),
        _ => None,
    };
    let Some(mm) = mm else {
        return Err(p.err(n.line, "focal_length", "expected a length in millimetres such as \"50mm\""));
    };
    out.params.push(Param { name: "focal_length".into(), value: Value::Float(mm), origin: p.origin("focal_length", n.line) });
    Ok(())
}
