//! The energy-over-time picture of one or more checks (like the paper's Fig. 10):
//! top, the energy change `(E(t) - E(0)) / E_ref`, with the explosion threshold; below,
//! the kinetic energy (translation + rotation) `/ E_ref` on a log scale.

use super::DemReport;
use std::fmt::Write as _;

const COLOURS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
];

/// Ticks `1, 2, 5 x 10^k` covering `[lo, hi]`, about `count` of them.
fn ticks(lo: f64, hi: f64, count: usize) -> (f64, f64, Vec<f64>) {
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 1.0, lo + 1.0)
    };
    let raw = (hi - lo) / count as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let (a, b) = ((lo / step).floor(), (hi / step).ceil());
    let ts = (a as i64..=b as i64).map(|k| k as f64 * step).collect();
    (a * step, b * step, ts)
}

fn label(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// One panel: axes at `(left, top, w, h)`, data series `(x, y)` per run.
#[allow(clippy::too_many_arguments)]
fn panel(
    out: &mut String,
    (left, top, w, h): (f64, f64, f64, f64),
    (x0, x1, xt): &(f64, f64, Vec<f64>),
    (y0, y1, yt): &(f64, f64, Vec<f64>),
    ylabel: &str,
    ytick: &dyn Fn(f64) -> String,
    data: &[Vec<(f64, f64)>],
    guides: &[(f64, &str)],
) {
    let sx = |x: f64| left + (x - x0) / (x1 - x0) * w;
    let sy = |y: f64| top + h - (y.clamp(*y0, *y1) - y0) / (y1 - y0) * h;
    let _ = writeln!(
        out,
        "<rect x=\"{left}\" y=\"{top}\" width=\"{w}\" height=\"{h}\" fill=\"none\" stroke=\"#333\"/>"
    );
    for &x in xt {
        let p = sx(x);
        let _ = writeln!(
            out,
            "<line x1=\"{p:.1}\" y1=\"{b}\" x2=\"{p:.1}\" y2=\"{b5}\" stroke=\"#333\"/>\
             <text x=\"{p:.1}\" y=\"{bl}\" text-anchor=\"middle\">{}</text>",
            label(x),
            b = top + h,
            b5 = top + h + 5.0,
            bl = top + h + 18.0
        );
    }
    for &y in yt {
        let p = sy(y);
        let _ = writeln!(
            out,
            "<line x1=\"{l5}\" y1=\"{p:.1}\" x2=\"{left}\" y2=\"{p:.1}\" stroke=\"#333\"/>\
             <text x=\"{lt}\" y=\"{py:.1}\" text-anchor=\"end\">{}</text>",
            ytick(y),
            l5 = left - 5.0,
            lt = left - 8.0,
            py = p + 4.0
        );
    }
    let (cx, cy) = (left - 58.0, top + 0.5 * h);
    let _ = writeln!(
        out,
        "<text x=\"{cx}\" y=\"{cy}\" text-anchor=\"middle\" transform=\"rotate(-90 {cx} {cy})\">{ylabel}</text>"
    );
    for &(g, name) in guides {
        if g >= *y0 && g <= *y1 {
            let p = sy(g);
            let _ = writeln!(
                out,
                "<line x1=\"{left}\" y1=\"{p:.1}\" x2=\"{r}\" y2=\"{p:.1}\" stroke=\"#888\" stroke-dasharray=\"5 4\"/>\
                 <text x=\"{tx}\" y=\"{ty:.1}\" text-anchor=\"end\" fill=\"#666\">{name}</text>",
                r = left + w,
                tx = left + w - 4.0,
                ty = p - 4.0
            );
        }
    }
    for (k, pts) in data.iter().enumerate() {
        let mut d = String::new();
        for (x, y) in pts {
            let _ = write!(d, "{:.1},{:.1} ", sx(*x), sy(*y));
        }
        let _ = writeln!(
            out,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\"/>",
            d.trim_end(),
            COLOURS[k % COLOURS.len()]
        );
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Energy over time of labelled runs, one colour each, verdicts in the legend.
pub fn energy_svg(runs: &[(&str, &DemReport)]) -> String {
    let (left, w, h, top, gap) = (90.0, 620.0, 220.0, 40.0, 70.0);
    // Room on the right for long legend lines.
    let width = left + w + 150.0;
    let legend_h = 18.0 * runs.len() as f64;
    let height = top + 2.0 * h + gap + 50.0 + legend_h;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" \
         viewBox=\"0 0 {width} {height}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect x=\"0\" y=\"0\" width=\"{width}\" height=\"{height}\" fill=\"white\"/>"
    );
    let _ = writeln!(
        out,
        "<text x=\"{}\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">LIGGGHTS settling: energy over time (E_ref = M g r_mean)</text>",
        left + 0.5 * w
    );
    let t1 = runs
        .iter()
        .flat_map(|(_, r)| r.series.last().map(|s| s.t))
        .fold(0.0, f64::max);
    let xs = ticks(0.0, t1.max(1e-9), 8);
    // Top panel: (E - E0) / E_ref.
    let delta: Vec<Vec<(f64, f64)>> = runs
        .iter()
        .map(|(_, r)| r.series.iter().map(|s| (s.t, s.delta / r.e_ref)).collect())
        .collect();
    let (lo, hi) = delta
        .iter()
        .flatten()
        .fold((0.0f64, 1.5f64), |(a, b), (_, v)| (a.min(*v), b.max(*v)));
    let ys = ticks(lo, hi, 6);
    panel(
        &mut out,
        (left, top, w, h),
        &xs,
        &ys,
        "(E(t) - E(0)) / E_ref",
        &|v| label(v),
        &delta,
        &[(0.0, ""), (super::EXPLOSION_THRESHOLD, "EXPLODES above")],
    );
    // Bottom panel: log10 kinetic energy / E_ref, from 1e-6 up.
    let floor = 1e-6;
    let kinetic: Vec<Vec<(f64, f64)>> = runs
        .iter()
        .map(|(_, r)| {
            r.series
                .iter()
                .map(|s| (s.t, ((s.ke + s.ke_rot) / r.e_ref).max(floor).log10()))
                .collect()
        })
        .collect();
    // Free fall of every disc, M g^2 t^2 / 2, over E_ref = M g r_mean (first run's r_mean).
    let free_fall: Vec<(f64, f64)> = runs
        .first()
        .map(|(_, r)| {
            let r_mean = r.e_ref / (r.mass * super::G);
            r.series
                .iter()
                .map(|s| {
                    (
                        s.t,
                        (super::G * s.t * s.t / (2.0 * r_mean)).max(floor).log10(),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    let khi = kinetic
        .iter()
        .flatten()
        .fold(0.0f64, |a, (_, v)| a.max(*v))
        .ceil();
    let ks = (
        floor.log10(),
        khi,
        (floor.log10() as i64..=khi as i64)
            .map(|k| k as f64)
            .collect(),
    );
    let btop = top + h + gap;
    panel(
        &mut out,
        (left, btop, w, h),
        &xs,
        &ks,
        "kinetic energy / E_ref",
        &|v| format!("1e{v}"),
        &kinetic,
        &[],
    );
    let sx = |x: f64| left + (x - xs.0) / (xs.1 - xs.0) * w;
    let sy = |y: f64| btop + h - (y.clamp(ks.0, ks.1) - ks.0) / (ks.1 - ks.0) * h;
    let mut d = String::new();
    for (x, y) in &free_fall {
        let _ = write!(d, "{:.1},{:.1} ", sx(*x), sy(*y));
    }
    let _ = writeln!(
        out,
        "<polyline points=\"{}\" fill=\"none\" stroke=\"#888\" stroke-width=\"1.2\" stroke-dasharray=\"5 4\"/>\
         <text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#666\">dashed: free fall of every disc</text>",
        d.trim_end(),
        left + w - 8.0,
        btop + h - 8.0
    );
    let _ = writeln!(
        out,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">time (s)</text>",
        left + 0.5 * w,
        btop + h + 36.0
    );
    for (k, (name, r)) in runs.iter().enumerate() {
        let y = btop + h + 56.0 + 18.0 * k as f64;
        let _ = writeln!(
            out,
            "<line x1=\"{left}\" y1=\"{y}\" x2=\"{l2}\" y2=\"{y}\" stroke=\"{c}\" stroke-width=\"3\"/>\
             <text x=\"{l3}\" y=\"{ty}\">{} — {}: released {:.3} E_ref, max speed {:.2} m/s</text>",
            escape(name),
            r.verdict,
            r.released_rel,
            r.max_speed,
            l2 = left + 24.0,
            l3 = left + 30.0,
            ty = y + 4.0,
            c = COLOURS[k % COLOURS.len()]
        );
    }
    out.push_str("</svg>\n");
    out
}
