//! The checks every stress case and fuzz target ends with. Combinatorial claims are
//! checked exactly; sums of constructed areas are compared with a relative tolerance
//! (they are float constructions, and no topology depends on them).

use crate::optimize::psd::Psd;
use crate::polygon::Domain;
use crate::power::{RegularTriangulation, RestrictedCell, RestrictedDiagram};
use crate::predicates::{power_compare, Point2, Sign, WeightedPoint};
use crate::skeleton::{
    convex_mic, convex_mic_naive, disc_inside_convex, disc_inside_polygon, polygon_mic_naive_with,
    polygon_mic_with, Circle, MicError, MicOptions,
};

/// Relative tolerance of the area partition (a construction).
pub const AREA_REL_TOLERANCE: f64 = 1e-9;

/// `v > 0`, NaN excluded.
fn positive(v: f64) -> bool {
    v > 0.0
}

/// What the MIC checks saw besides failures.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MicTally {
    /// MICs computed and certified.
    pub certified: usize,
    /// Typed refusals (e.g. a cell too thin for `f64`): not failures.
    pub declined: usize,
    /// Discs that failed the inside check, by how far out: [`OVERSHOOT_BUCKETS`].
    pub overshoot: [usize; 4],
}

/// How a disc that fails the inside check is binned: it passes once its radius is
/// lowered by 1 ulp, by 16 ulps, by 2^20 ulps, or not even then (or its radius or
/// centre is not finite).
pub const OVERSHOOT_BUCKETS: [&str; 4] = ["1 ulp", "≤ 16 ulps", "≤ 2^20 ulps", "more"];

/// The [`OVERSHOOT_BUCKETS`] index of a disc that fails `inside`. The inside check is
/// monotone in the radius, so three checks suffice.
fn overshoot_bucket(c: &Circle, inside: impl Fn(&Circle) -> bool) -> usize {
    if !(positive(c.radius) && c.radius.is_finite()) {
        return 3;
    }
    for (bucket, ulps) in [(0, 1u64), (1, 16), (2, 1 << 20)] {
        let r = f64::from_bits(c.radius.to_bits().saturating_sub(ulps));
        if inside(&Circle { radius: r, ..*c }) {
            return bucket;
        }
    }
    3
}

/// The triangulation's exact `validate()`, plus the site accounting.
pub fn check_triangulation(t: &RegularTriangulation, n: usize) -> Result<(), String> {
    t.validate().map_err(|e| e.to_string())?;
    if t.num_sites() != n || t.vertices().len() + t.hidden().len() != n {
        return Err(format!(
            "site accounting: {} sites, {} vertices, {} hidden, {n} given",
            t.num_sites(),
            t.vertices().len(),
            t.hidden().len()
        ));
    }
    Ok(())
}

/// Checks of the restricted diagram:
/// - one entry per site, and no cell for a hidden site or a duplicate;
/// - the cell areas sum to the domain area ([`AREA_REL_TOLERANCE`]);
/// - exact ownership: at each domain vertex (but the tips of needles too thin for any
///   float area), one of the sites nearest in power distance (decided exactly against
///   every site) has a non-empty cell, or a site with a cell is as near up to rounding
///   (the share of the nearest one is then a strip too thin for any float area).
pub fn check_restricted(
    t: &RegularTriangulation,
    domain: &Domain,
    d: &RestrictedDiagram,
) -> Result<(), String> {
    let n = t.num_sites();
    if d.cells.len() != n {
        return Err(format!("{} cells for {n} sites", d.cells.len()));
    }
    for (i, c) in d.cells.iter().enumerate() {
        if let Some(c) = c {
            if !t.is_vertex(i) {
                return Err(format!("site {i} is {:?} but has a cell", t.status(i)));
            }
            if c.site != i || !positive(c.area) {
                return Err(format!("cell {i}: site {} area {}", c.site, c.area));
            }
        }
    }
    let vertices = t.vertices();
    if vertices.is_empty() {
        return if d.cells.iter().all(Option::is_none) {
            Ok(())
        } else {
            Err("cells without vertices".into())
        };
    }
    let area = domain.area();
    let total: f64 = d.cells.iter().flatten().map(|c| c.area).sum();
    // Below a normal area the float sums mean nothing; the exact check still runs.
    if area > f64::MIN_POSITIVE * 1e6 {
        let rel = (total - area).abs() / area;
        if rel.is_nan() || rel > AREA_REL_TOLERANCE {
            return Err(format!(
                "cell areas sum to {total:e}, the domain's is {area:e} (relative error {rel:e})"
            ));
        }
    }
    let sites: Vec<WeightedPoint> = t.sites();
    // A nearest site whose share is a strip below rounding (a site one ulp from another)
    // may have no cell: accepted when a site that has one is as near up to rounding.
    let pow = |q: &Point2, s: &WeightedPoint| (q.x - s.x).powi(2) + (q.y - s.y).powi(2) - s.w;
    let (lo, hi) = domain.bbox();
    let diag2 = (hi.x - lo.x).powi(2) + (hi.y - lo.y).powi(2);
    let owner_within_rounding = |q: &Point2, best: &[usize]| {
        let b = &sites[best[0]];
        let scale = diag2 + b.w.abs();
        let near = vertices
            .iter()
            .filter(|&&j| d.cells[j].is_some())
            .map(|&j| pow(q, &sites[j]))
            .fold(f64::INFINITY, f64::min);
        near - pow(q, b) <= AREA_REL_TOLERANCE * scale
    };
    for ring in domain.rings() {
        let n = ring.len();
        for (m, q) in ring.iter().enumerate() {
            // At the tip of a needle the owner's share can be far below rounding
            // (one-ulp-wide spikes): a cell whose true area no float sum can see may be
            // missing. Such tips (wedge triangle below the area tolerance) are skipped.
            let (p, r) = (ring[(m + n - 1) % n], ring[(m + 1) % n]);
            let wedge = ((p.x - q.x) * (r.y - q.y) - (p.y - q.y) * (r.x - q.x)).abs() / 2.0;
            if wedge <= AREA_REL_TOLERANCE * area {
                continue;
            }
            // The exact minimum of the power distance over the vertex sites.
            let mut best = vec![vertices[0]];
            for &j in &vertices[1..] {
                match power_compare(q, &sites[j], &sites[best[0]]) {
                    Sign::Negative => best = vec![j],
                    Sign::Zero => best.push(j),
                    Sign::Positive => {}
                }
            }
            if !best.iter().any(|&j| d.cells[j].is_some()) && !owner_within_rounding(q, &best) {
                return Err(format!(
                    "domain vertex ({:e}, {:e}) is nearest to sites {best:?}, none of which has a cell",
                    q.x, q.y
                ));
            }
        }
    }
    Ok(())
}

/// Options for MICs in stress runs: certification is what is checked, so a coarser
/// optimality target keeps cases fast.
pub fn stress_mic_options() -> MicOptions {
    MicOptions::default()
        .with_rel_tolerance(1e-4)
        .with_max_cells(2_000)
}

/// A MIC result judged: a certified disc must pass the exact inside check; only a typed
/// refusal other than a failed certification is acceptable instead.
fn judge(
    result: Result<Circle, MicError>,
    inside: impl Fn(&Circle) -> bool,
    tally: &mut MicTally,
    what: &str,
) -> Result<(), String> {
    match result {
        Ok(c) => {
            // (A non-finite centre can only come from the naive variant.)
            let finite = c.center_approx.x.is_finite() && c.center_approx.y.is_finite();
            if !positive(c.radius) || !finite || !inside(&c) {
                let bucket = if finite {
                    overshoot_bucket(&c, &inside)
                } else {
                    3
                };
                tally.overshoot[bucket] += 1;
                return Err(format!(
                    "{what}: MIC ({:e}, {:e}) r {:e} fails the exact inside check",
                    c.center_approx.x, c.center_approx.y, c.radius
                ));
            }
            tally.certified += 1;
            Ok(())
        }
        Err(e @ MicError::CertificationFailed { .. }) => Err(format!("{what}: {e}")),
        Err(_) => {
            tally.declined += 1;
            Ok(())
        }
    }
}

/// The MIC functions the checks call: ours ([`MicFns::OURS`]) or the naive variant
/// ([`MicFns::NAIVE`]: float orientations, no certification), judged alike.
#[derive(Clone, Copy)]
pub struct MicFns {
    pub convex: fn(&[Point2]) -> Result<Circle, MicError>,
    pub polygon: PolygonMicFn,
}

/// The signature of [`polygon_mic_with`].
pub type PolygonMicFn = fn(&[Point2], &[Vec<Point2>], &MicOptions) -> Result<Circle, MicError>;

impl MicFns {
    pub const OURS: MicFns = MicFns {
        convex: convex_mic,
        polygon: polygon_mic_with,
    };
    pub const NAIVE: MicFns = MicFns {
        convex: convex_mic_naive,
        polygon: polygon_mic_naive_with,
    };
}

/// The MIC of a validated domain: must succeed (or decline as too thin) and be inside.
pub fn check_domain_mic(domain: &Domain, tally: &mut MicTally) -> Result<(), String> {
    check_domain_mic_with(MicFns::OURS, domain, tally)
}

/// [`check_domain_mic`] with the given MIC functions.
pub fn check_domain_mic_with(
    mic: MicFns,
    domain: &Domain,
    tally: &mut MicTally,
) -> Result<(), String> {
    let r = (mic.polygon)(domain.outer(), domain.holes(), &stress_mic_options());
    if let Err(e) = &r {
        if !matches!(e, MicError::TooThin) {
            return Err(format!("domain MIC: {e} (the domain is valid)"));
        }
    }
    judge(
        r,
        |c| disc_inside_polygon(domain.outer(), domain.holes(), &c.center_approx, c.radius),
        tally,
        "domain",
    )
}

/// The MIC of up to `limit` cells, as the sampler takes them: the convex path for
/// unclipped cells, the polygon path (largest outer piece with the hole pieces) else.
/// The disc must be inside the cell's constructed rings, exactly.
pub fn check_cell_mics(
    d: &RestrictedDiagram,
    limit: usize,
    tally: &mut MicTally,
) -> Result<(), String> {
    check_cell_mics_with(MicFns::OURS, d, limit, tally)
}

/// [`check_cell_mics`] with the given MIC functions.
pub fn check_cell_mics_with(
    mic: MicFns,
    d: &RestrictedDiagram,
    limit: usize,
    tally: &mut MicTally,
) -> Result<(), String> {
    for c in d.cells.iter().flatten().take(limit) {
        check_cell_mic(mic, c, tally)?;
    }
    Ok(())
}

fn signed_area2(r: &[crate::predicates::Point2]) -> f64 {
    (0..r.len())
        .map(|k| {
            let (a, b) = (r[k], r[(k + 1) % r.len()]);
            a.x * b.y - a.y * b.x
        })
        .sum()
}

fn check_cell_mic(mic: MicFns, c: &RestrictedCell, tally: &mut MicTally) -> Result<(), String> {
    let what = format!("cell {}", c.site);
    if c.boundary_length == 0.0 && c.rings_approx.len() == 1 {
        let ring = &c.rings_approx[0];
        return judge(
            (mic.convex)(ring),
            |m| disc_inside_convex(ring, &m.center_approx, m.radius),
            tally,
            &what,
        );
    }
    let Some(outer) = c
        .rings_approx
        .iter()
        .filter(|r| signed_area2(r) > 0.0)
        .max_by(|a, b| signed_area2(a).total_cmp(&signed_area2(b)))
    else {
        tally.declined += 1;
        return Ok(());
    };
    let holes: Vec<_> = c
        .rings_approx
        .iter()
        .filter(|r| signed_area2(r) < 0.0)
        .cloned()
        .collect();
    judge(
        (mic.polygon)(outer, &holes, &stress_mic_options()),
        |m| disc_inside_polygon(outer, &holes, &m.center_approx, m.radius),
        tally,
        &what,
    )
}

/// Invariants of a parsed PSD: sorted disjoint bins with probabilities summing to 1,
/// quantiles inside the radius range and non-decreasing, the CDF in `[0, 1]`, and its
/// own spec string parses again.
pub fn check_psd(psd: &Psd) -> Result<(), String> {
    let bins = psd.bins();
    if bins.is_empty() {
        return Err("a PSD without bins".into());
    }
    let mut sum = 0.0;
    for (k, &(lo, hi, p)) in bins.iter().enumerate() {
        if !(lo > 0.0 && lo <= hi && hi.is_finite() && (0.0..=1.0 + 1e-9).contains(&p)) {
            return Err(format!("bin {k}: {lo}-{hi} with probability {p}"));
        }
        if k > 0 && bins[k - 1].1 > lo {
            return Err(format!("bins {} and {k} overlap or are unsorted", k - 1));
        }
        sum += p;
    }
    if (sum - 1.0).abs().is_nan() || (sum - 1.0).abs() > 1e-6 {
        return Err(format!("bin probabilities sum to {sum}"));
    }
    let (lo, hi) = (psd.min_radius(), psd.max_radius());
    let mut last = f64::NEG_INFINITY;
    for k in 0..=16 {
        let u = k as f64 / 16.0;
        let r = psd.quantile(u);
        if !(r >= lo && r <= hi && r >= last) {
            return Err(format!(
                "quantile({u}) = {r}, range {lo}-{hi}, previous {last}"
            ));
        }
        last = r;
        let f = psd.cdf(r);
        if !(0.0..=1.0).contains(&f) {
            return Err(format!("cdf({r}) = {f}"));
        }
    }
    Psd::parse(&psd.to_string()).map_err(|e| format!("spec `{psd}` does not parse again: {e}"))?;
    Ok(())
}
