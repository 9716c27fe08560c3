//! `--debug-sample X,Y,I`: sample `I` of pixel `(X, Y)` computed again, alone, from the same
//! stream of numbers as in a render with the same seed and sampler, with its path printed
//! vertex by vertex.
//!
//! The path tracer reports what it does to a [`PathObserver`]. A render passes
//! [`NoObserver`](crate::integrator::NoObserver), whose methods are empty and always inlined,
//! so the render's code is the same as without the hooks; `--debug-sample` passes a
//! [`PathPrinter`].

use crate::bsdf::{BsdfSample, SurfaceBsdf};
use crate::error::{Error, Setting};
use crate::geometry::SurfaceInteraction;
use crate::integrator::lighting::{DirectSample, Emission};
use crate::integrator::{Integrator, PathObserver, TraceStats};
use crate::math::{Rgb, Vec3};
use crate::render::{camera_sample, planned_spp, sampler_for, RenderSettings};
use crate::scene::Scene;
use std::fmt::Write;

fn v3(v: Vec3) -> String {
    format!("({:?}, {:?}, {:?})", v.x, v.y, v.z)
}

fn rgb(c: Rgb) -> String {
    format!("({:?}, {:?}, {:?})", c.r, c.g, c.b)
}

/// Writes each event of a path as a line of text, keeping the running throughput so that
/// each contribution to the pixel is shown as it is added.
pub struct PathPrinter<'a> {
    scene: &'a Scene,
    pub out: String,
    beta: Rgb,
    total: Rgb,
    /// The emission a ray found, shown after the vertex where the ray ends (the tracer
    /// reports it first).
    pending: String,
}

impl<'a> PathPrinter<'a> {
    pub fn new(scene: &'a Scene) -> Self {
        PathPrinter { scene, out: String::new(), beta: Rgb::WHITE, total: Rgb::BLACK, pending: String::new() }
    }

    fn flush(&mut self) {
        self.out += &std::mem::take(&mut self.pending);
    }
}

impl PathObserver for PathPrinter<'_> {
    fn vertex(&mut self, depth: i64, si: &SurfaceInteraction) {
        let shape = self.scene.shapes.get(si.shape as usize).map(|s| s.name.as_str()).unwrap_or("?");
        let _ = writeln!(
            self.out,
            "vertex {depth}: shape {} `{shape}`, p = {}, shading normal = {}, geometric normal = {}, t = {:?}",
            si.shape,
            v3(si.p),
            v3(si.frame.n),
            v3(si.ng),
            si.t
        );
        self.flush();
    }

    fn scattering(&mut self, bsdf: &SurfaceBsdf, wo: Vec3, turned: bool) {
        let _ = writeln!(
            self.out,
            "  bsdf: {:?}{}{}, viewer (local) = {}",
            bsdf.bsdf,
            if bsdf.tilt.is_some() { ", tilted by a normal or bump map" } else { "" },
            if turned { ", two-sided and seen from behind: the frame turned over" } else { "" },
            v3(wo)
        );
    }

    fn emission(&mut self, e: &Emission, weight: f32, beta: Rgb) {
        let c = beta * e.le * weight;
        self.total += c;
        let _ = writeln!(
            self.pending,
            "  emission of light {}: Le = {}, MIS weight = {:?}, throughput = {}, contribution = {}, L so far = {}",
            e.light,
            rgb(e.le),
            weight,
            rgb(beta),
            rgb(c),
            rgb(self.total)
        );
    }

    fn no_light_sample(&mut self) {
        let _ = writeln!(self.out, "  light sample: none (no light chosen, zero radiance or density, or occluded)");
    }

    fn light_sample(&mut self, ds: &DirectSample, weight: f32, value: Rgb) {
        let c = self.beta * value;
        self.total += c;
        let _ = writeln!(
            self.out,
            "  light sample: direction = {}, Li = {}, pdf = {:?}{}, MIS weight = {:?}, f Li cos w / pdf = {}, throughput = {}, \
             contribution = {}, L so far = {}",
            v3(ds.wi),
            rgb(ds.li),
            ds.pdf,
            if ds.is_delta { " (delta light: choice probability)" } else { " (solid angle, with the choice probability)" },
            weight,
            rgb(value),
            rgb(self.beta),
            rgb(c),
            rgb(self.total)
        );
    }

    fn bsdf_sample(&mut self, bs: &BsdfSample, q: f32, beta: Rgb) {
        self.beta = beta;
        let _ = writeln!(
            self.out,
            "  bsdf sample: lobe {:?}, direction (local) = {}, f = {}, pdf = {:?}{}, weight f cos / pdf = {}, eta = {:?}, \
             roulette q = {:?}, throughput = {}",
            bs.lobe,
            v3(bs.wi),
            rgb(bs.f),
            bs.pdf,
            if bs.is_delta() { " (delta)" } else { "" },
            rgb(bs.weight),
            bs.eta,
            q,
            rgb(beta)
        );
    }

    fn end(&mut self, why: &'static str) {
        if !self.pending.is_empty() {
            // the emission of the environment, found by a ray that left the scene
            self.out += "environment:\n";
            self.flush();
        }
        let _ = writeln!(self.out, "path ends: {why}");
    }
}

/// Recomputes sample `index` of pixel `(x, y)` of a render of `scene` with `settings` and
/// describes it: the camera ray, for the path tracer every vertex, light sample, BSDF sample
/// and contribution, and the value the render adds to the film. Returns the text and the
/// sample's value.
pub fn debug_sample(
    scene: &Scene,
    integrator: &Integrator,
    settings: &RenderSettings,
    x: u32,
    y: u32,
    index: u32,
) -> Result<(String, Rgb), Error> {
    if x >= scene.width || y >= scene.height {
        return Err(Error::setting(Setting::DebugSample, format!("pixel ({x}, {y}) is outside the {}x{} film", scene.width, scene.height)));
    }
    let plan = planned_spp(settings.budget);
    if index >= plan {
        return Err(Error::setting(
            Setting::DebugSample,
            format!("sample index {index} is not below the {plan} samples per pixel of this render (indices start at 0)"),
        ));
    }
    let mut smp = sampler_for(settings);
    let (film_pos, ray) = camera_sample(scene, &mut smp, x, y, index);
    let mut out = String::new();
    let kind = format!("{:?}", settings.sampler).to_lowercase();
    let _ = writeln!(out, "sample {index} of pixel ({x}, {y}) of {}, seed {}, {kind} sampler", scene.name, settings.seed);
    let _ = writeln!(
        out,
        "camera ray through film position ({:?}, {:?}): origin = {}, direction = {}",
        film_pos.x,
        film_pos.y,
        v3(ray.o),
        v3(ray.d)
    );
    let mut ts = TraceStats::default();
    let l = match integrator {
        Integrator::Path(p) => {
            let mut printer = PathPrinter::new(scene);
            let l = p.li_observed(scene, ray, &mut smp, &mut ts, &mut printer);
            out += &printer.out;
            l
        }
        other => {
            let _ = writeln!(out, "(vertex by vertex only for the path integrator)");
            other.li(scene, ray, &mut smp, &mut ts)
        }
    };
    let _ = writeln!(out, "rays traced: {}", ts.rays);
    if l.is_valid_sample() {
        let _ = writeln!(out, "L = {} (added to the film)", rgb(l));
    } else {
        let _ = writeln!(out, "L = {} is a bad sample (NaN, infinite or negative): the film gets 0 instead", rgb(l));
    }
    Ok((out, l))
}
