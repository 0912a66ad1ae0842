//! Pictures and plots as hand-written SVG text (no dependency), deterministic byte for
//! byte:
//!
//! - [`packing_svg`]: the domain and its discs, coloured by radius on a viridis-like
//!   ramp, with a colour legend (the paper's Fig. 7);
//! - [`history_svg`]: porosity, loss and particle count against iteration, one panel
//!   each, the iterations that appended sites marked (Fig. 5); [`history_csv`]: the
//!   same rows as CSV;
//! - [`psd_svg`]: the target CDF against the achieved empirical CDF of radii (Fig. 8).
//!
//! World y points up: every picture flips it. Only particles are drawn as `<circle>`
//! elements, so a picture of `n` particles has exactly `n` of them.

use std::fmt::Write as _;

use crate::optimize::{Packing, Psd};
use crate::polygon::Domain;
use crate::predicates::Point2;

pub use crate::optimize::HistoryRow;

/// The viridis ramp sampled at nine evenly spaced points, as `(r, g, b)`.
const RAMP: [(u8, u8, u8); 9] = [
    (0x44, 0x01, 0x54),
    (0x47, 0x2d, 0x7b),
    (0x3b, 0x52, 0x8b),
    (0x2c, 0x72, 0x8e),
    (0x21, 0x91, 0x8c),
    (0x28, 0xae, 0x80),
    (0x5e, 0xc9, 0x62),
    (0xad, 0xdc, 0x30),
    (0xfd, 0xe7, 0x25),
];

/// The ramp colour at `t` in `[0, 1]` (clamped; NaN is the low end), as `#rrggbb`.
pub fn ramp_colour(t: f64) -> String {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (RAMP.len() - 1) as f64;
    let k = (x.floor() as usize).min(RAMP.len() - 2);
    let f = x - k as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (RAMP[k], RAMP[k + 1]);
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// A coordinate in pixels, two decimals, no trailing zeros.
fn px(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// An axis: its data range and its ticks `(value, label)`.
struct Axis {
    lo: f64,
    hi: f64,
    ticks: Vec<(f64, String)>,
}

/// A linear axis covering `[lo, hi]` with readable ticks: steps of 1, 2 or 5 times a
/// power of ten, about `count` of them; with `snap` the range is widened to whole
/// steps. Degenerate or non-finite ranges are widened first.
fn linear_axis(lo: f64, hi: f64, count: usize, snap: bool) -> Axis {
    let (mut lo, mut hi) = if lo.is_finite() && hi.is_finite() && lo <= hi {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    if hi - lo <= f64::EPSILON * hi.abs().max(lo.abs()).max(1e-300) {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        lo -= pad;
        hi += pad;
    }
    let raw = (hi - lo) / count.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    if snap {
        lo = (lo / step).floor() * step;
        hi = (hi / step).ceil() * step;
    }
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let ticks = (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            (v, format!("{v:.decimals$}"))
        })
        .collect();
    Axis { lo, hi, ticks }
}

/// A logarithmic axis in `log10` units over `[lo, hi]` (both `> 0`), widened to whole
/// decades, ticks at the powers of ten labelled `1e-3` and so on.
fn log_axis(lo: f64, hi: f64) -> Axis {
    let (a, b) = (
        lo.log10().floor(),
        hi.log10().ceil().max(lo.log10().floor() + 1.0),
    );
    let stride = ((b - a) / 6.0).ceil().max(1.0) as i64;
    let ticks = (a as i64..=b as i64)
        .filter(|k| (k - a as i64) % stride == 0)
        .map(|k| (k as f64, format!("1e{k}")))
        .collect();
    Axis {
        lo: a,
        hi: b,
        ticks,
    }
}

/// A linear map from `[d0, d1]` to `[p0, p1]`.
#[derive(Clone, Copy)]
struct Scale {
    d0: f64,
    d1: f64,
    p0: f64,
    p1: f64,
}

impl Scale {
    fn at(&self, v: f64) -> f64 {
        self.p0 + (v - self.d0) / (self.d1 - self.d0) * (self.p1 - self.p0)
    }
}

fn svg_open(out: &mut String, width: f64, height: f64) {
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">",
        w = px(width),
        h = px(height)
    );
    let _ = writeln!(
        out,
        "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"white\"/>",
        px(width),
        px(height)
    );
}

/// SVG path data for closed rings, one `M ... Z` subpath per ring, through `tx`.
fn rings_path<'a>(
    rings: impl Iterator<Item = &'a [Point2]>,
    tx: &impl Fn(&Point2) -> (f64, f64),
) -> String {
    let mut d = String::new();
    for ring in rings {
        for (k, v) in ring.iter().enumerate() {
            let (x, y) = tx(v);
            let _ = write!(d, "{}{},{} ", if k == 0 { "M" } else { "L" }, px(x), px(y));
        }
        d.push_str("Z ");
    }
    d
}

fn text(out: &mut String, x: f64, y: f64, anchor: &str, body: &str) {
    let _ = writeln!(
        out,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"{anchor}\">{}</text>",
        px(x),
        px(y),
        escape(body)
    );
}

fn polyline(out: &mut String, pts: &[(f64, f64)], colour: &str, width: f64, dash: bool) {
    if pts.is_empty() {
        return;
    }
    let mut d = String::new();
    for (k, (x, y)) in pts.iter().enumerate() {
        if k > 0 {
            d.push(' ');
        }
        let _ = write!(d, "{},{}", px(*x), px(*y));
    }
    let dash = if dash {
        " stroke-dasharray=\"6 4\""
    } else {
        ""
    };
    let _ = writeln!(
        out,
        "<polyline points=\"{d}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{}\"{dash}/>",
        px(width)
    );
}

/// Axes frame with ticks and labels: `x` and `y` map data to pixels.
fn axes(
    out: &mut String,
    x: (Scale, &[(f64, String)]),
    y: (Scale, &[(f64, String)]),
    labels: (&str, &str),
) {
    let (sx, xt) = x;
    let (sy, yt) = y;
    let (left, right, top, bottom) = (sx.p0, sx.p1, sy.p1, sy.p0);
    let _ = writeln!(
        out,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>",
        px(left),
        px(top),
        px(right - left),
        px(bottom - top)
    );
    for (v, label) in xt {
        let p = sx.at(*v);
        let _ = writeln!(
            out,
            "<line x1=\"{p}\" y1=\"{b}\" x2=\"{p}\" y2=\"{b5}\" stroke=\"#333\"/>",
            p = px(p),
            b = px(bottom),
            b5 = px(bottom + 5.0)
        );
        text(out, p, bottom + 18.0, "middle", label);
    }
    for (v, label) in yt {
        let p = sy.at(*v);
        let _ = writeln!(
            out,
            "<line x1=\"{l5}\" y1=\"{p}\" x2=\"{l}\" y2=\"{p}\" stroke=\"#333\"/>",
            p = px(p),
            l = px(left),
            l5 = px(left - 5.0)
        );
        text(out, left - 8.0, p + 4.0, "end", label);
    }
    let (xl, yl) = labels;
    if !xl.is_empty() {
        text(out, 0.5 * (left + right), bottom + 36.0, "middle", xl);
    }
    let (cx, cy) = (left - 58.0, 0.5 * (top + bottom));
    let _ = writeln!(
        out,
        "<text x=\"{x}\" y=\"{y}\" text-anchor=\"middle\" transform=\"rotate(-90 {x} {y})\">{}</text>",
        escape(yl),
        x = px(cx),
        y = px(cy)
    );
}

/// The domain (outer ring and holes, even-odd fill) and every disc, coloured by radius
/// from the smallest to the largest in the packing, with a colour bar. About 800 px
/// along the domain's longer side; y flipped so the picture is upright.
pub fn packing_svg(domain: &Domain, packing: &Packing) -> String {
    let (lo, hi) = domain.bbox();
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    let s = 800.0 / w.max(h);
    let m = 20.0;
    let legend = 150.0;
    let (pw, ph) = (w * s + 2.0 * m + legend, (h * s + 2.0 * m).max(260.0));
    let tx = |p: &Point2| (m + (p.x - lo.x) * s, m + (hi.y - p.y) * s);
    let mut out = String::new();
    svg_open(&mut out, pw, ph);
    if let Some(name) = domain.name() {
        let _ = writeln!(out, "<title>{}</title>", escape(name));
    }
    let d = rings_path(domain.rings(), &tx);
    let _ = writeln!(
        out,
        "<path d=\"{}\" fill=\"#f2f2f2\" fill-rule=\"evenodd\" stroke=\"#222\" stroke-width=\"1.2\"/>",
        d.trim_end()
    );
    let (rmin, rmax) = packing
        .particles
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.r), b.max(p.r))
        });
    let t_of = |r: f64| {
        if rmax > rmin {
            (r - rmin) / (rmax - rmin)
        } else {
            0.5
        }
    };
    out.push_str("<g stroke=\"#1a1a1a\" stroke-width=\"0.3\">\n");
    for p in &packing.particles {
        let (x, y) = tx(&p.centre());
        let _ = writeln!(
            out,
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\"/>",
            px(x),
            px(y),
            px(p.r * s),
            ramp_colour(t_of(p.r))
        );
    }
    out.push_str("</g>\n");
    // Colour bar: 32 bands from the smallest radius (bottom) to the largest (top).
    let (bx, by, bw, bh) = (w * s + 2.0 * m + 20.0, m + 20.0, 18.0, 200.0);
    text(&mut out, bx, m + 8.0, "start", "radius");
    let bands = 32;
    for k in 0..bands {
        let t = (k as f64 + 0.5) / bands as f64;
        let y = by + bh * (1.0 - (k + 1) as f64 / bands as f64);
        let _ = writeln!(
            out,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>",
            px(bx),
            px(y),
            px(bw),
            px(bh / bands as f64 + 0.3),
            ramp_colour(t)
        );
    }
    let _ = writeln!(
        out,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>",
        px(bx),
        px(by),
        px(bw),
        px(bh)
    );
    if packing.particles.is_empty() {
        text(&mut out, bx, by + bh + 20.0, "start", "no particles");
    } else {
        let (d0, d1) = if rmax > rmin {
            (rmin, rmax)
        } else {
            (rmin - 0.5, rmin + 0.5)
        };
        let axis = linear_axis(d0, d1, 5, false);
        let sy = Scale {
            d0,
            d1,
            p0: by + bh,
            p1: by,
        };
        for (v, label) in axis.ticks.iter().filter(|(v, _)| (d0..=d1).contains(v)) {
            let y = sy.at(*v);
            let _ = writeln!(
                out,
                "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#333\"/>",
                px(bx + bw),
                px(bx + bw + 4.0),
                y = px(y)
            );
            text(&mut out, bx + bw + 7.0, y + 4.0, "start", label);
        }
        text(
            &mut out,
            bx,
            by + bh + 20.0,
            "start",
            &format!("{} particles", packing.particles.len()),
        );
    }
    out.push_str("</svg>\n");
    out
}

/// Porosity, loss and particle count against iteration, three stacked panels sharing
/// the iteration axis, with ticks and labels. Non-finite values are left out of a
/// curve.
pub fn history_svg(rows: &[HistoryRow]) -> String {
    let (left, width, panel, gap, top) = (80.0, 640.0, 170.0, 60.0, 30.0);
    let total_h = top + 3.0 * panel + 3.0 * gap;
    let mut out = String::new();
    svg_open(&mut out, left + width + 30.0, total_h);
    text(
        &mut out,
        left + 0.5 * width,
        18.0,
        "middle",
        "optimization history",
    );
    let (i0, i1) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            let i = r.iteration as f64;
            (a.min(i), b.max(i))
        });
    let xa = linear_axis(i0, i1, 8, true);
    type Get = fn(&HistoryRow) -> f64;
    let series: [(&str, Get, &str); 3] = [
        ("porosity", |r| r.porosity, "#1f77b4"),
        ("loss", |r| r.loss, "#d62728"),
        ("particles", |r| r.particles as f64, "#2ca02c"),
    ];
    for (k, (label, get, colour)) in series.into_iter().enumerate() {
        let ptop = top + k as f64 * (panel + gap);
        let values: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| (r.iteration as f64, get(r)))
            .filter(|(_, v)| v.is_finite())
            .collect();
        let (v0, v1) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, v)| {
                (a.min(*v), b.max(*v))
            });
        // A positive series spanning more than two decades (a loss, typically) is
        // drawn on a log scale.
        let log = v0 > 0.0 && v1 / v0 > 100.0;
        let ya = if log {
            log_axis(v0, v1)
        } else {
            linear_axis(v0, v1, 5, true)
        };
        let sx = Scale {
            d0: xa.lo,
            d1: xa.hi,
            p0: left,
            p1: left + width,
        };
        let sy = Scale {
            d0: ya.lo,
            d1: ya.hi,
            p0: ptop + panel,
            p1: ptop,
        };
        let name = if log {
            format!("{label} (log scale)")
        } else {
            label.to_string()
        };
        axes(
            &mut out,
            (sx, &xa.ticks),
            (sy, &ya.ticks),
            ("iteration", &name),
        );
        let pts: Vec<(f64, f64)> = values
            .iter()
            .map(|&(i, v)| (sx.at(i), sy.at(if log { v.log10() } else { v })))
            .collect();
        // The iterations that appended sites (the paper's Fig. 5), as grey dashed lines.
        for r in rows.iter().filter(|r| r.appended > 0) {
            let x = px(sx.at(r.iteration as f64));
            let _ = writeln!(
                out,
                "<line class=\"append\" x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" \
                 stroke=\"#999\" stroke-dasharray=\"3 3\"><title>iteration {}: {} sites \
                 appended</title></line>",
                px(ptop),
                px(ptop + panel),
                r.iteration,
                r.appended
            );
        }
        polyline(&mut out, &pts, colour, 1.5, false);
    }
    if rows.iter().any(|r| r.appended > 0) {
        text(
            &mut out,
            left + width,
            18.0,
            "end",
            "dashed: sites appended",
        );
    }
    out.push_str("</svg>\n");
    out
}

/// The history as CSV: header `iteration,porosity,loss,particles,appended`, shortest
/// round-trip decimals.
pub fn history_csv(rows: &[HistoryRow]) -> String {
    let mut s = String::from("iteration,porosity,loss,particles,appended\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{},{:?},{:?},{},{}",
            r.iteration, r.porosity, r.loss, r.particles, r.appended
        );
    }
    s
}

/// The PSD's target CDF (solid) against the empirical CDF of the packing's radii
/// (dashed step function), with axes, a legend and the Kolmogorov-Smirnov distance, on
/// the PSD's own basis ([`Psd::basis`]): by mass the fraction of the mass (`r^2` per
/// unit thickness) below each radius, a sieve curve's "% passing".
pub fn psd_svg(psd: &Psd, packing: &Packing) -> String {
    use crate::optimize::Basis;
    let basis = psd.basis();
    let (left, top, width, height) = (80.0, 40.0, 600.0, 360.0);
    let mut out = String::new();
    svg_open(&mut out, left + width + 30.0, top + height + 60.0);
    let mut radii = packing.radii();
    radii.retain(|r| r.is_finite());
    radii.sort_by(f64::total_cmp);
    let lo = radii
        .first()
        .copied()
        .unwrap_or(f64::INFINITY)
        .min(psd.min_radius());
    let hi = radii
        .last()
        .copied()
        .unwrap_or(f64::NEG_INFINITY)
        .max(psd.max_radius());
    let pad = 0.05 * (hi - lo).max(hi.abs() * 0.1);
    let xa = linear_axis((lo - pad).max(0.0), hi + pad, 8, true);
    let ya = linear_axis(0.0, 1.0, 5, false);
    let (x0, x1) = (xa.lo, xa.hi);
    let sx = Scale {
        d0: x0,
        d1: x1,
        p0: left,
        p1: left + width,
    };
    let sy = Scale {
        d0: ya.lo,
        d1: ya.hi,
        p0: top + height,
        p1: top,
    };
    let title = psd.to_string();
    let title = if title.len() > 90 {
        format!(
            "{}...",
            &title[..title.char_indices().nth(87).map_or(title.len(), |(i, _)| i)]
        )
    } else {
        title
    };
    text(
        &mut out,
        left + 0.5 * width,
        20.0,
        "middle",
        &format!("PSD {title} (by {basis})"),
    );
    let y_label = match basis {
        Basis::Count => "cumulative fraction by count",
        Basis::Mass => "cumulative fraction by mass (r^2)",
    };
    axes(
        &mut out,
        (sx, &xa.ticks),
        (sy, &ya.ticks),
        ("radius", y_label),
    );
    let pt = |r: f64, f: f64| (sx.at(r), sy.at(f));
    let mut target = vec![pt(x0, 0.0)];
    // The CDF on its own basis is linear in each bin; on the other it is not, but the
    // plot is on its own basis: three points a bin.
    for (a, b, _) in psd.bins() {
        target.push(pt(a, psd.cdf_left_in(a, basis)));
        target.push(pt(a, psd.cdf_in(a, basis)));
        target.push(pt(b, psd.cdf_in(b, basis)));
    }
    target.push(pt(x1, 1.0));
    polyline(&mut out, &target, "#1f77b4", 2.0, false);
    // The empirical CDF on the basis (each disc weighing 1 or r^2) and its largest
    // distance from the target, at each step's two sides.
    let weight = |r: f64| match basis {
        Basis::Count => 1.0,
        Basis::Mass => r * r,
    };
    let total: f64 = radii.iter().map(|&r| weight(r)).sum();
    let mut ks: f64 = if radii.is_empty() { 1.0 } else { 0.0 };
    if !radii.is_empty() && total > 0.0 {
        let mut emp = vec![pt(x0, 0.0)];
        let mut i = 0;
        let mut acc = 0.0;
        while i < radii.len() {
            let v = radii[i];
            let mut j = i;
            let before = acc / total;
            while j < radii.len() && radii[j] == v {
                acc += weight(radii[j]);
                j += 1;
            }
            let after = if j == radii.len() { 1.0 } else { acc / total };
            ks = ks
                .max((before - psd.cdf_left_in(v, basis)).abs())
                .max((after - psd.cdf_in(v, basis)).abs());
            emp.push(pt(v, before));
            emp.push(pt(v, after));
            i = j;
        }
        emp.push(pt(x1, 1.0));
        polyline(&mut out, &emp, "#d62728", 1.5, true);
    }
    let (lx, ly) = (left + width - 250.0, top + height - 60.0);
    let _ = writeln!(
        out,
        "<rect x=\"{}\" y=\"{}\" width=\"240\" height=\"50\" fill=\"white\" stroke=\"#999\"/>",
        px(lx - 8.0),
        px(ly - 16.0)
    );
    polyline(
        &mut out,
        &[(lx, ly - 4.0), (lx + 30.0, ly - 4.0)],
        "#1f77b4",
        2.0,
        false,
    );
    text(&mut out, lx + 38.0, ly, "start", "target CDF");
    polyline(
        &mut out,
        &[(lx, ly + 16.0), (lx + 30.0, ly + 16.0)],
        "#d62728",
        1.5,
        true,
    );
    let achieved = if radii.is_empty() {
        "achieved (no particles)".to_string()
    } else {
        format!("achieved, n = {}, KS = {ks:.3}", radii.len())
    };
    text(&mut out, lx + 38.0, ly + 20.0, "start", &achieved);
    out.push_str("</svg>\n");
    out
}

/// The restricted power diagram over its domain: every cell's clipped rings filled with a
/// colour from its area, the sites as dots, the domain outline on top.
pub fn cells_svg(
    domain: &Domain,
    diagram: &crate::power::RestrictedDiagram,
    sites: &[crate::predicates::WeightedPoint],
) -> String {
    let (lo, hi) = domain.bbox();
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    let s = 800.0 / w.max(h);
    let m = 20.0;
    let tx = |p: &Point2| (m + (p.x - lo.x) * s, m + (hi.y - p.y) * s);
    let mut out = String::new();
    svg_open(&mut out, w * s + 2.0 * m, h * s + 2.0 * m);
    let areas: Vec<f64> = diagram.cells.iter().flatten().map(|c| c.area).collect();
    let (amin, amax) = areas
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    for c in diagram.cells.iter().flatten() {
        let d = rings_path(c.rings_approx.iter().map(|r| r.as_slice()), &tx);
        let t = if amax > amin {
            (c.area - amin) / (amax - amin)
        } else {
            0.5
        };
        let _ = writeln!(
            out,
            "<path d=\"{}\" fill=\"{}\" fill-opacity=\"0.75\" fill-rule=\"evenodd\" stroke=\"#fff\" stroke-width=\"0.6\"/>",
            d.trim_end(),
            ramp_colour(t)
        );
    }
    for (i, p) in sites.iter().enumerate() {
        if diagram.cells.get(i).is_some_and(|c| c.is_some()) {
            let (x, y) = tx(&Point2::new(p.x, p.y));
            let _ = writeln!(
                out,
                "<circle cx=\"{}\" cy=\"{}\" r=\"1.5\" fill=\"#111\"/>",
                px(x),
                px(y)
            );
        }
    }
    let d = rings_path(domain.rings(), &tx);
    let _ = writeln!(
        out,
        "<path d=\"{}\" fill=\"none\" stroke=\"#222\" stroke-width=\"1.2\"/>",
        d.trim_end()
    );
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers() {
        let labels = |a: &Axis| a.ticks.iter().map(|t| t.1.clone()).collect::<Vec<_>>();
        let a = linear_axis(0.0, 1.0, 5, false);
        assert_eq!(labels(&a), ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let a = linear_axis(3.0, 3.0, 5, false);
        assert!(a.lo < 3.0 && a.hi > 3.0 && !a.ticks.is_empty());
        let a = linear_axis(0.0, 3000.0, 8, false);
        assert_eq!(
            labels(&a),
            ["0", "500", "1000", "1500", "2000", "2500", "3000"]
        );
        let a = linear_axis(0.153, 0.648, 5, true);
        assert_eq!((a.lo, a.hi), (0.1, 0.7000000000000001));
        assert_eq!(labels(&a).first().map(String::as_str), Some("0.1"));
        let a = log_axis(2e-4, 1.0);
        assert_eq!((a.lo, a.hi), (-4.0, 0.0));
        assert_eq!(labels(&a), ["1e-4", "1e-3", "1e-2", "1e-1", "1e0"]);
    }

    #[test]
    fn ramp_ends() {
        assert_eq!(ramp_colour(0.0), "#440154");
        assert_eq!(ramp_colour(1.0), "#fde725");
        assert_eq!(ramp_colour(f64::NAN), "#440154");
    }
}
