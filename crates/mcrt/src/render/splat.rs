//! The colour pass of a film with a wide reconstruction filter (tent, gaussian): every
//! sample is splatted into each pixel its filter reaches, weighted by the filter at the
//! offset of the sample from that pixel's centre (Mitsuba's image block does the same; its
//! film then divides by the sum of the weights, as [`PixelSums::mean`] does).
//!
//! A band of rows writes into a buffer of its own that covers the band and the rows its
//! samples reach beyond it ([`Filter::margin`]). The buffers are added to the film in band
//! order, whatever order the threads finish them in, so the film does not depend on the
//! number of threads. Such a pass is always one sample per pixel: a pixel's sums then take
//! their terms in an order fixed by the sample index (pass), band and pixel, whichever way a
//! render is split into runs, so a render resumed from a checkpoint ends bit for bit where
//! an uninterrupted one does.

use super::{keep_first_bad, BadSample, ColourBand, Pass, RenderControl, SampleAt, Samples, Workers, ROWS_PER_TASK};
use crate::film::{Filter, PixelSums};
use crate::integrator::Integrator;
use crate::math::Vec2;
use crate::sampling::Sampler;
use crate::scene::Scene;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// The film being built: band buffers are added in band order.
struct Merge {
    next: usize,
    pending: BTreeMap<usize, SplatBand>,
    film: Vec<PixelSums>,
}

pub(crate) struct SplatBand {
    tally: ColourBand,
    band: usize,
    /// The first row the buffer covers, and its rows (`width` pixels each).
    row0: u32,
    buf: Vec<PixelSums>,
}

struct SplatPass<'a> {
    scene: &'a Scene,
    integrator: &'a Integrator,
    filter: Filter,
    width: u32,
    height: u32,
    this: u32,
    control: &'a RenderControl,
    rays: AtomicU64,
    bad: AtomicU64,
    first_bad: Mutex<Vec<BadSample>>,
    merge: Mutex<Merge>,
}

/// What a whole pass gave: the new film, rays traced, bad samples and the first of them.
pub(crate) type PassResult = (Vec<PixelSums>, u64, u64, Vec<BadSample>);

/// One splatting pass of `samples` (one sample per pixel) over `film`; `None` when
/// cancelled.
pub(crate) fn run(
    workers: &Workers,
    scene: &Scene,
    integrator: &Integrator,
    samples: Samples<'_>,
    control: &RenderControl,
    film: &[PixelSums],
) -> Option<PassResult> {
    let pass = SplatPass {
        scene,
        integrator,
        filter: scene.filter,
        width: scene.width,
        height: scene.height,
        this: samples.range.len() as u32,
        control,
        rays: AtomicU64::new(0),
        bad: AtomicU64::new(0),
        first_bad: Mutex::new(Vec::new()),
        merge: Mutex::new(Merge { next: 0, pending: BTreeMap::new(), film: film.to_vec() }),
    };
    let mut units = vec![(); film.len()];
    if !super::run_pass(workers, scene, samples, &control.cancel, &pass, &mut units) {
        return None;
    }
    let merge = pass.merge.into_inner().ok()?;
    debug_assert!(merge.pending.is_empty());
    Some((merge.film, pass.rays.into_inner(), pass.bad.into_inner(), pass.first_bad.into_inner().unwrap_or_default()))
}

impl SplatPass<'_> {
    /// Adds sample value `l` at crop position `pos` to the band's buffer.
    #[inline]
    fn splat(&self, band: &mut SplatBand, pos: Vec2, l: [f64; 3], hit: f64) {
        let r = self.filter.radius();
        // the pixels whose centres lie within the radius: |i + 0.5 − pos| ≤ r
        let lo = |p: f32| (p - 0.5 - r).ceil().max(0.0) as u32;
        let hi = |p: f32, n: u32| ((p - 0.5 + r).floor() as i64).min(n as i64 - 1);
        let (x0, x1) = (lo(pos.x), hi(pos.x, self.width));
        let rows_end = band.row0 as i64 + (band.buf.len() / self.width as usize) as i64 - 1;
        let (y0, y1) = (lo(pos.y).max(band.row0), hi(pos.y, self.height).min(rows_end));
        if x1 < x0 as i64 || y1 < y0 as i64 {
            return;
        }
        let mut wx = [0f32; 64];
        let nx = (x1 - x0 as i64 + 1) as usize;
        for (i, w) in wx.iter_mut().enumerate().take(nx) {
            *w = self.filter.eval(x0 as f32 + i as f32 + 0.5 - pos.x);
        }
        for y in y0..=y1 as u32 {
            let wy = self.filter.eval(y as f32 + 0.5 - pos.y);
            if wy == 0.0 {
                continue;
            }
            let row = (y - band.row0) as usize * self.width as usize;
            for (i, &w) in wx.iter().enumerate().take(nx) {
                if w != 0.0 {
                    band.buf[row + x0 as usize + i].add_weighted(l, (w * wy) as f64, hit);
                }
            }
        }
    }
}

impl Pass for SplatPass<'_> {
    type Pixel = ();
    type Band = SplatBand;

    fn start_band(&self, rows: std::ops::Range<u32>) -> SplatBand {
        let m = self.filter.margin();
        let row0 = rows.start.saturating_sub(m);
        let row1 = (rows.end + m).min(self.height);
        let buf = vec![PixelSums::default(); (row1 - row0) as usize * self.width as usize];
        SplatBand { tally: ColourBand::default(), band: rows.start as usize / ROWS_PER_TASK, row0, buf }
    }

    fn start_pixel(&self, _: usize) {}

    fn sample(&self, band: &mut SplatBand, smp: &mut Sampler, _: &mut (), at: SampleAt) {
        let l = self.integrator.li(self.scene, at.ray, smp, &mut band.tally.ts);
        let l = if l.is_valid_sample() {
            [l.r as f64, l.g as f64, l.b as f64]
        } else {
            band.tally.bad += 1;
            keep_first_bad(&mut band.tally.first_bad, BadSample { x: at.x, y: at.y, index: at.index });
            [0.0; 3]
        };
        let hit = if self.scene.alpha { super::alpha_of(self.scene, &at) } else { 0.0 };
        let (ox, oy) = self.scene.crop_offset;
        let pos = Vec2::new(at.film.x - ox as f32, at.film.y - oy as f32);
        self.splat(band, pos, l, hit);
        let own = (at.y - band.row0) as usize * self.width as usize + at.x as usize;
        band.buf[own].count += 1;
    }

    fn end_band(&self, band: SplatBand, pixels: usize) {
        let SplatBand { tally, band: index, row0, buf } = band;
        self.control.samples_done.fetch_add(self.this as u64 * pixels as u64, Ordering::Relaxed);
        self.rays.fetch_add(tally.ts.rays, Ordering::Relaxed);
        if tally.bad > 0 {
            self.bad.fetch_add(tally.bad, Ordering::Relaxed);
            if let Ok(mut v) = self.first_bad.lock() {
                for b in tally.first_bad {
                    keep_first_bad(&mut v, b);
                }
            }
        }
        let Ok(mut guard) = self.merge.lock() else { return };
        let m = &mut *guard;
        m.pending.insert(index, SplatBand { tally: ColourBand::default(), band: index, row0, buf });
        while let Some(b) = m.pending.remove(&m.next) {
            let start = b.row0 as usize * self.width as usize;
            for (dst, src) in m.film[start..start + b.buf.len()].iter_mut().zip(&b.buf) {
                dst.merge(src);
            }
            m.next += 1;
        }
    }
}
