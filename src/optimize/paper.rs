//! Wang, Fujisawa and Mikawa's porosity optimization as their own implementation runs it
//! (GitHub RaymondMcGuire/Kiri2D: `MultiSizedSampler2D` in
//! `hdv_toolkit/sampler/ms_sampler2.h`, driven by `demos/ms_sampler2d`). Where the
//! paper's text and their code disagree, the code is followed; the README lists every
//! such reading.
//!
//! One iteration (their `compute()`):
//! 1. **Appending.** When more than 20 porosity values are recorded and the least-squares
//!    slope of the last 20 has `|slope| < 1e-6`, as many sites as there are are added at
//!    random points of the domain, with targets drawn from the distribution and weight 0.
//!    The site count never passes the cap `2.5 A / (pi m^2)` (see [`authors_cap`]); the
//!    append that would pass it adds up to the cap and appending stops for good.
//! 2. If sites were appended, the diagram is recomputed and nothing else moves.
//!    Otherwise:
//!    - **Lloyd step:** each site moves to its cell's centroid, or, if the centroid is
//!      outside the domain, to a random point of its own cell;
//!    - **shape errors** ([`State::shape_errors`]) and **weights**
//!      ([`State::adapt_weights`]) from the cells before the move, the distances after it;
//!    - the diagram is recomputed.
//! 3. **Removal:** sites whose cell is empty, or whose centroid is outside the domain, are
//!    removed, and the diagram is recomputed if any were.
//! 4. **Porosity** of the cells' maximum inscribed circles (MICs), at full radius.
//!
//! The diagram is ours: exact restricted power cells (split pieces kept apart, where their
//! code merges them into one polygon), certified MICs (theirs is a straight-skeleton
//! estimate), and hidden sites have no cell (theirs keep the last one). Like theirs, the
//! triangulation has four sites of weight 0 at the corners of the domain's bounding box
//! grown by its size on every side, and neighbours are the triangulation's, without
//! those four.
//!
//! **The freeze.** Once the weights have grown, an append's new sites (weight 0) all have
//! empty cells and are removed in the same iteration. That iteration skipped the Lloyd
//! step and the weights, so nothing moved: the porosity repeats exactly, the slope test
//! passes again, and the next iteration appends and removes again. Their runs spend most
//! of their iterations like this. An iteration that appended sites and removed exactly
//! those is *null*: the sites, weights and cells after it are those before it. After
//! [`FREEZE_WINDOW`] null iterations in a row the run stops (unless told not to) and
//! reports where the streak began: every later iteration would only draw more random
//! sites for the same removal.

use super::metrics::HistoryRow;
use super::packing::BoundaryIndex;
use super::packing::Particle;
use super::psd::Psd;
use super::shared::{cell_mic, interior_point_by};
use crate::polygon::{Containment, Domain};
use crate::power::{crosses_odd_approx, RegularTriangulation, RestrictedCell};
use crate::predicates::{InputError, Point2, WeightedPoint};
use crate::skeleton::Circle;
use rand::Rng;
use rayon::prelude::*;

/// Porosity values the appending slope is fitted to (their `entity_num`).
pub const SLOPE_WINDOW: usize = 20;
/// Appending happens when the slope's magnitude is below this.
pub const SLOPE_THRESHOLD: f64 = 1e-6;
/// Sites the authors' driver starts with.
pub const AUTHORS_INITIAL_SITES: usize = 250;
/// Null iterations in a row after which a run counts as frozen.
pub const FREEZE_WINDOW: usize = 20;
/// Each cell's certified maximum inscribed circle, by site.
pub(crate) type Mics = Vec<Option<Circle>>;
/// The corner sites of their diagram, first in the triangulation's input.
const CORNERS: usize = 4;

/// How a paper run goes.
#[derive(Clone, Copy, Debug)]
pub(super) struct PaperSettings {
    pub initial: usize,
    pub iterations: usize,
    pub stop_when_frozen: bool,
}

/// What a paper run returns.
#[derive(Clone, Debug)]
pub(super) struct PaperRun {
    pub particles: Vec<Particle>,
    pub history: Vec<HistoryRow>,
    pub appended: usize,
    pub removed: usize,
    /// Sites moved to a random point of their cell because the centroid was outside.
    pub rescued: usize,
    /// The first iteration of the null streak that stopped the run (or that lasted to the
    /// end of it).
    pub frozen_at: Option<usize>,
    /// `progress` stopped the run.
    pub cancelled: bool,
}

/// Least-squares slope of `ys` against 0, 1, 2, ..., as their `lineFitLeastSquares`
/// computes it (its denominator carries a `DBL_EPSILON`).
fn slope(ys: &[f64]) -> f64 {
    let (mut a, mut b, mut c, mut d) = (0.0, 0.0, 0.0, 0.0);
    for (i, &y) in ys.iter().enumerate() {
        let x = i as f64;
        a += x * x;
        b += x;
        c += x * y;
        d += y;
    }
    let n = ys.len() as f64;
    (n * c - b * d) / (n * a - b * b + f64::EPSILON)
}

/// The authors' site cap: `2.5 A / (pi m^2)`, truncated, where `m` is their driver's
/// estimate of the mean radius: the area under the polyline through `(lo_0, 0)` and each
/// bin's probability at its upper edge (42.5 for the paper's eq. 10, whose mean radius is
/// 46).
pub fn authors_cap(domain_area: f64, psd: &Psd) -> usize {
    let bins = psd.bins();
    let total: f64 = bins.iter().map(|b| b.2).sum();
    let mut previous = 0.0;
    let mut m = 0.0;
    for &(lo, hi, p) in &bins {
        let p = p / total;
        m += 0.5 * (previous + p) * (hi - lo);
        previous = p;
    }
    if m.is_nan() || m <= 0.0 {
        return usize::MAX;
    }
    (2.5 * domain_area / (std::f64::consts::PI * m * m)) as usize
}

/// A random point strictly inside the domain (their `rndInnerPoint`), by the index's
/// exact containment.
fn interior_point(domain: &Domain, index: &BoundaryIndex, rng: &mut impl Rng) -> Point2 {
    interior_point_by(domain, |q| index.contains(q), rng)
}

/// Drops the entries of `v` whose flag in `gone` is set.
fn retain_by<T>(v: &mut Vec<T>, gone: &[bool]) {
    let mut k = 0;
    v.retain(|_| {
        k += 1;
        !gone[k - 1]
    });
}

/// Euclidean distance (a construction).
fn distance_approx(a: Point2, b: Point2) -> f64 {
    ((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y)).sqrt()
}

/// A random point inside a cell's rings (even-odd over all of them), by rejection from
/// its bounding box: a float construction for a relocation, not a decision. `None` if
/// 256 tries miss (a sliver).
fn point_in_cell(cell: &RestrictedCell, rng: &mut impl Rng) -> Option<Point2> {
    let (mut lo, mut hi) = (
        Point2::new(f64::INFINITY, f64::INFINITY),
        Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for p in cell.rings_approx.iter().flatten() {
        lo = Point2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    if !(lo.x < hi.x && lo.y < hi.y) {
        return None;
    }
    // Even-odd over all rings: inside a piece and outside its holes.
    let inside = |q: Point2| {
        cell.rings_approx
            .iter()
            .filter(|ring| crosses_odd_approx(q, ring))
            .count()
            % 2
            == 1
    };
    (0..256)
        .map(|_| Point2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y)))
        .find(|&q| inside(q))
}

/// Per-site shape errors (their `computeWeightsError`): signed and absolute, and the sum
/// of the absolute ones.
#[derive(Clone, Debug, Default)]
pub(crate) struct ShapeErrors {
    pub signed: Vec<f64>,
    pub absolute: Vec<f64>,
    pub total: f64,
}

/// The optimizer between iterations: the sites and the diagram of them.
pub(crate) struct State<'a> {
    domain: &'a Domain,
    /// Exact containment, faster than the domain's own on large boundaries.
    index: BoundaryIndex,
    area: f64,
    pub pos: Vec<Point2>,
    pub w: Vec<f64>,
    /// Target radii.
    pub r: Vec<f64>,
    cap: usize,
    pub cap_reached: bool,
    pub porosity: Vec<f64>,
    /// The restricted cells of the last diagram, by site.
    pub cells: Vec<Option<RestrictedCell>>,
    /// Triangulation neighbours of each site in the last diagram (the four corner sites
    /// left out).
    pub neighbours: Vec<Vec<usize>>,
    /// The last sum of absolute shape errors (the loss of their Fig. 5(b)).
    pub shape_error: f64,
}

/// What one iteration did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Step {
    pub appended: usize,
    pub removed: usize,
    pub rescued: usize,
    /// Sites were appended and exactly those were removed: nothing changed.
    pub null: bool,
}

impl<'a> State<'a> {
    /// Sites at `pos` with targets `r`, all of weight 0, and their diagram.
    pub fn new(
        domain: &'a Domain,
        pos: Vec<Point2>,
        r: Vec<f64>,
        cap: usize,
    ) -> Result<Self, InputError> {
        let n = pos.len();
        let mut s = State {
            domain,
            index: BoundaryIndex::new(domain),
            area: domain.area(),
            pos,
            w: vec![0.0; n],
            r,
            cap,
            cap_reached: false,
            porosity: Vec::new(),
            cells: Vec::new(),
            neighbours: Vec::new(),
            shape_error: 0.0,
        };
        s.recompute()?;
        Ok(s)
    }

    /// The four weight-0 corner sites of their diagram.
    fn corner_sites(&self) -> [WeightedPoint; 4] {
        let (lo, hi) = self.domain.bbox();
        let (w, h) = (hi.x - lo.x, hi.y - lo.y);
        [
            WeightedPoint::new(lo.x - w, lo.y - h, 0.0),
            WeightedPoint::new(lo.x + 2.0 * w, lo.y - h, 0.0),
            WeightedPoint::new(lo.x + 2.0 * w, lo.y + 2.0 * h, 0.0),
            WeightedPoint::new(lo.x - w, lo.y + 2.0 * h, 0.0),
        ]
    }

    /// The triangulation of the corner sites (input indices 0 to 3) and the sites (site
    /// `i` at index `i + 4`). Sites keep their order, so appended sites come last and a
    /// hidden one leaves the triangulation of the others as it was, symbolic
    /// perturbation (by index) included.
    fn triangulate(&self) -> Result<RegularTriangulation, InputError> {
        let mut sites: Vec<WeightedPoint> = self.corner_sites().to_vec();
        sites.extend(
            (0..self.pos.len())
                .map(|i| WeightedPoint::new(self.pos[i].x, self.pos[i].y, self.w[i])),
        );
        RegularTriangulation::from_points(sites)
    }

    /// Takes the cells and neighbours from `tri`, the triangulation of the current sites.
    fn restrict(&mut self, tri: &RegularTriangulation) {
        let n = self.pos.len();
        let mut diagram = tri.restricted_to(self.domain);
        self.cells = diagram.cells.split_off(CORNERS);
        self.neighbours = (0..n)
            .map(|i| {
                tri.vertex_neighbours(i + CORNERS)
                    .into_iter()
                    .filter_map(|j| j.checked_sub(CORNERS))
                    .collect()
            })
            .collect();
    }

    /// Rebuilds the diagram of the current sites.
    pub fn recompute(&mut self) -> Result<(), InputError> {
        let tri = self.triangulate()?;
        self.restrict(&tri);
        Ok(())
    }

    fn centroid_inside(&self, cell: &RestrictedCell) -> bool {
        self.index.contains(&cell.centroid_approx) == Containment::Inside
    }

    /// Their `move2Centroid`: returns how many sites went to a random point of their cell.
    pub fn lloyd_step(&mut self, rng: &mut impl Rng) -> usize {
        let mut rescued = 0;
        for i in 0..self.pos.len() {
            let Some(cell) = &self.cells[i] else { continue };
            if self.centroid_inside(cell) {
                self.pos[i] = cell.centroid_approx;
            } else if let Some(q) = point_in_cell(cell, rng) {
                self.pos[i] = q;
                rescued += 1;
            }
        }
        rescued
    }

    /// Their `computeWeightsError`, on the current positions and neighbours. For each
    /// neighbour `j` of `i`: if the circles of radius `sqrt(w)` cross
    /// (`|sqrt w_i - sqrt w_j| < d_ij < sqrt w_i + sqrt w_j`), the term is
    /// `mean_k(w_k - r_k^2) - (w_j - r_j^2)` over the neighbours `k`; otherwise (a
    /// negative weight included: its square root is NaN there) it is `d_ij^2 - w_i`.
    pub fn shape_errors(&self) -> ShapeErrors {
        let n = self.pos.len();
        let mut e = ShapeErrors {
            signed: vec![0.0; n],
            absolute: vec![0.0; n],
            total: 0.0,
        };
        let offset = |j: usize| self.w[j] - self.r[j] * self.r[j];
        for i in 0..n {
            let nb = &self.neighbours[i];
            if nb.is_empty() {
                continue;
            }
            let avg = nb.iter().map(|&j| offset(j)).sum::<f64>() / nb.len() as f64;
            let si = self.w[i].sqrt();
            for &j in nb {
                let d = distance_approx(self.pos[i], self.pos[j]);
                let sj = self.w[j].sqrt();
                let term = if d < si + sj && d > (sj - si).abs() {
                    avg - offset(j)
                } else {
                    d * d - self.w[i]
                };
                e.signed[i] += term;
                e.absolute[i] += term.abs();
            }
            e.total += e.absolute[i];
        }
        e
    }

    /// Their `adaptWeights`. The area step is global: the mean neighbour distance times
    /// `1 - (g - 1)^2`, `g = sum |A_ideal - A| / (2 A_domain)` over the sites with more
    /// than two neighbours, `A_ideal = n r^2 tan(pi / n)`. Each such site moves by it
    /// towards its ideal area (down only while its weight is positive; an empty cell
    /// counts as too small). The shape step is `1 - (e - 1)^2` with
    /// `e = |err_i| / sum |err|`, in the direction of the signed error.
    pub fn adapt_weights(&mut self, errors: &ShapeErrors) {
        let n = self.pos.len();
        let ideal = |i: usize| {
            let k = self.neighbours[i].len() as f64;
            k * self.r[i] * self.r[i] * (std::f64::consts::PI / k).tan()
        };
        let area = |i: usize| self.cells[i].as_ref().map_or(0.0, |c| c.area);
        let g: f64 = (0..n)
            .filter(|&i| self.neighbours[i].len() > 2)
            .map(|i| (ideal(i) - area(i)).abs() / (2.0 * self.area))
            .sum();
        let (mut sum, mut count) = (0.0, 0usize);
        for i in 0..n {
            for &j in &self.neighbours[i] {
                sum += distance_approx(self.pos[i], self.pos[j]);
                count += 1;
            }
        }
        let mean_distance = if count > 0 { sum / count as f64 } else { 0.0 };
        let area_step = mean_distance * (1.0 - (g - 1.0) * (g - 1.0));
        let new: Vec<f64> = (0..n)
            .map(|i| {
                let w = self.w[i];
                let mut by_area = 0.0;
                if self.neighbours[i].len() > 2 {
                    let a = area(i);
                    let ratio = if a != 0.0 { ideal(i) / a } else { 2.0 };
                    if ratio < 1.0 - f64::EPSILON && w > 0.0 {
                        by_area = -area_step;
                    } else if ratio > 1.0 + f64::EPSILON {
                        by_area = area_step;
                    }
                }
                let e = errors.absolute[i] / (errors.total + f64::EPSILON);
                let step = 1.0 - (e - 1.0) * (e - 1.0);
                let by_shape = match errors.signed[i] {
                    s if s < 0.0 => -step,
                    s if s > 0.0 => step,
                    _ => 0.0,
                };
                w + by_area + by_shape
            })
            .collect();
        self.w = new;
        self.shape_error = errors.total;
    }

    /// Their `dynamicAddSites`: appends sites at weight 0 when the porosity has stopped
    /// moving; returns how many.
    pub fn try_append(&mut self, psd: &Psd, rng: &mut impl Rng) -> usize {
        let n = self.pos.len();
        if n >= self.cap {
            self.cap_reached = true;
        }
        if self.cap_reached || self.porosity.len() <= SLOPE_WINDOW {
            return 0;
        }
        let tail = &self.porosity[self.porosity.len() - SLOPE_WINDOW..];
        if slope(tail).abs() >= SLOPE_THRESHOLD {
            return 0;
        }
        let mut count = n;
        if n + count > self.cap {
            self.cap_reached = true;
            count = self.cap - n;
        }
        for _ in 0..count {
            let q = interior_point(self.domain, &self.index, rng);
            self.pos.push(q);
            self.r.push(psd.sample(rng));
            self.w.push(0.0);
        }
        count
    }

    /// Their `checkVoroCell`: removes the sites whose cell is empty or whose centroid is
    /// outside the domain; returns the indices removed (ascending).
    pub fn remove_bad_cells(&mut self) -> Vec<usize> {
        let bad: Vec<usize> = (0..self.pos.len())
            .filter(|&i| match &self.cells[i] {
                Some(c) => !self.centroid_inside(c),
                None => true,
            })
            .collect();
        if bad.is_empty() {
            return bad;
        }
        let mut gone = vec![false; self.pos.len()];
        bad.iter().for_each(|&i| gone[i] = true);
        retain_by(&mut self.pos, &gone);
        retain_by(&mut self.w, &gone);
        retain_by(&mut self.r, &gone);
        bad
    }

    /// The certified MIC of every cell (in parallel).
    pub fn mics(&self) -> Mics {
        self.cells
            .par_iter()
            .map(|c| c.as_ref().and_then(cell_mic))
            .collect()
    }

    /// One iteration (their `compute()`), ending with the porosity of the MICs, which it
    /// records and returns with the MICs (`None` after a null iteration: they are the
    /// previous iteration's).
    pub fn step(
        &mut self,
        psd: &Psd,
        rng: &mut impl Rng,
    ) -> Result<(Step, f64, Option<Mics>), InputError> {
        let before = self.pos.len();
        let mut step = Step {
            appended: self.try_append(psd, rng),
            ..Step::default()
        };
        // An append moves nothing else: if exactly the appended sites go again, the
        // diagram is the one before it (a deterministic function of the sites).
        let previous = (step.appended > 0).then(|| {
            (
                std::mem::take(&mut self.cells),
                std::mem::take(&mut self.neighbours),
            )
        });
        if step.appended == 0 {
            step.rescued = self.lloyd_step(rng);
            let errors = self.shape_errors();
            self.adapt_weights(&errors);
        }
        let tri = self.triangulate()?;
        if step.appended > 0 && (before..self.pos.len()).all(|i| !tri.is_vertex(i + CORNERS)) {
            // Every appended site is hidden, so its cell is empty: the restriction is
            // not needed to know that they all go.
            self.pos.truncate(before);
            self.w.truncate(before);
            self.r.truncate(before);
            step.removed = step.appended;
            step.null = true;
        } else {
            self.restrict(&tri);
            let removed = self.remove_bad_cells();
            step.removed = removed.len();
            step.null = step.appended > 0
                && removed.len() == step.appended
                && removed.iter().all(|&i| i >= before);
        }
        drop(tri);
        if let (true, Some((cells, neighbours))) = (step.null, previous) {
            self.cells = cells;
            self.neighbours = neighbours;
            let porosity = *self
                .porosity
                .last()
                .expect("an append follows a measured step");
            self.porosity.push(porosity);
            return Ok((step, porosity, None));
        }
        if step.removed > 0 {
            self.recompute()?;
        }
        let mics = self.mics();
        let covered: f64 = mics
            .iter()
            .flatten()
            .map(|c| std::f64::consts::PI * c.radius * c.radius)
            .sum();
        let porosity = (self.area - covered) / self.area;
        self.porosity.push(porosity);
        Ok((step, porosity, Some(mics)))
    }
}

/// One run as the authors' driver makes it: `initial` sites at random points, targets
/// from `psd`, weight 0, then up to `iterations` iterations.
pub(super) fn run(
    domain: &Domain,
    psd: &Psd,
    settings: PaperSettings,
    rng: &mut impl Rng,
    mut progress: impl FnMut(&HistoryRow) -> std::ops::ControlFlow<()>,
) -> Result<PaperRun, InputError> {
    let index = BoundaryIndex::new(domain);
    let pos: Vec<Point2> = (0..settings.initial)
        .map(|_| interior_point(domain, &index, rng))
        .collect();
    let r: Vec<f64> = (0..settings.initial).map(|_| psd.sample(rng)).collect();
    let cap = authors_cap(domain.area(), psd).max(settings.initial);
    let mut state = State::new(domain, pos, r, cap)?;
    let mut out = PaperRun {
        particles: Vec::new(),
        history: Vec::new(),
        appended: 0,
        removed: 0,
        rescued: 0,
        frozen_at: None,
        cancelled: false,
    };
    let mut mics = Vec::new();
    let mut null_streak = 0;
    for it in 1..=settings.iterations {
        let (step, porosity, m) = state.step(psd, rng)?;
        if let Some(m) = m {
            mics = m;
        }
        out.appended += step.appended;
        out.removed += step.removed;
        out.rescued += step.rescued;
        null_streak = if step.null { null_streak + 1 } else { 0 };
        if null_streak == 1 {
            out.frozen_at = Some(it);
        } else if null_streak == 0 {
            out.frozen_at = None;
        }
        let row = HistoryRow {
            iteration: it,
            porosity,
            loss: state.shape_error,
            particles: mics.iter().flatten().filter(|c| c.radius > 0.0).count(),
            appended: step.appended,
        };
        let flow = progress(&row);
        out.history.push(row);
        if flow.is_break() {
            out.cancelled = true;
            break;
        }
        if settings.stop_when_frozen && null_streak >= FREEZE_WINDOW {
            break;
        }
    }
    if mics.is_empty() {
        mics = state.mics();
    }
    out.particles = mics
        .iter()
        .zip(&state.r)
        .filter_map(|(c, &t)| {
            c.as_ref().filter(|c| c.radius > 0.0).map(|c| Particle {
                x: c.center_approx.x,
                y: c.center_approx.y,
                r: c.radius,
                target_r: t,
            })
        })
        .collect();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn p(x: f64, y: f64) -> Point2 {
        Point2::new(x, y)
    }

    fn square(side: f64) -> Domain {
        Domain::new(
            vec![p(0.0, 0.0), p(side, 0.0), p(side, side), p(0.0, side)],
            vec![],
        )
        .unwrap()
    }

    fn rng() -> rand_pcg::Pcg64 {
        rand_pcg::Pcg64::seed_from_u64(7)
    }

    #[test]
    fn slope_is_the_least_squares_slope() {
        let ys: Vec<f64> = (0..20).map(|i| 3.0 + 0.5 * i as f64).collect();
        assert!((slope(&ys) - 0.5).abs() < 1e-12);
        assert!(slope(&[0.2; 20]).abs() < 1e-15);
    }

    /// Their driver's mean-radius estimate is 42.5 for eq. 10 (the true mean is 46).
    #[test]
    fn the_cap_uses_the_authors_mean_radius() {
        let psd = Psd::parse("paper").unwrap();
        let area = 4.0e6;
        let m: f64 = 42.5;
        let expected = (2.5 * area / (std::f64::consts::PI * m * m)) as usize;
        assert_eq!(authors_cap(area, &psd), expected);
        assert_eq!(expected, 1762);
    }

    #[test]
    fn weights_start_at_zero_and_appended_sites_too() {
        let domain = square(1000.0);
        let psd = Psd::parse("paper").unwrap();
        let mut r = rng();
        let pos: Vec<Point2> = (0..30).map(|i| p(30.0 * i as f64 + 15.0, 500.0)).collect();
        let mut s = State::new(&domain, pos, vec![25.0; 30], 1000).unwrap();
        assert!(s.w.iter().all(|&w| w == 0.0));
        // Weight 0 everywhere: a plain Voronoi diagram, where no site is hidden.
        assert!(s.cells.iter().all(Option::is_some));
        s.w.iter_mut().for_each(|w| *w = 100.0);
        s.porosity = vec![0.3; SLOPE_WINDOW + 1];
        assert_eq!(s.try_append(&psd, &mut r), 30, "the count doubles");
        assert!(s.w[..30].iter().all(|&w| w == 100.0));
        assert!(s.w[30..].iter().all(|&w| w == 0.0));
        assert!(s.pos[30..]
            .iter()
            .all(|q| domain.contains(q) == Containment::Inside));
    }

    #[test]
    fn appending_waits_for_a_flat_porosity_and_stops_at_the_cap() {
        let domain = square(1000.0);
        let psd = Psd::parse("paper").unwrap();
        let mut r = rng();
        let pos = vec![p(200.0, 200.0), p(800.0, 300.0), p(500.0, 800.0)];
        let mut s = State::new(&domain, pos, vec![25.0; 3], 5).unwrap();
        // Not more than 20 values yet, then a slope of 1e-5: no append.
        s.porosity = vec![0.3; SLOPE_WINDOW];
        assert_eq!(s.try_append(&psd, &mut r), 0);
        s.porosity = (0..=SLOPE_WINDOW).map(|i| 0.3 - 1e-5 * i as f64).collect();
        assert_eq!(s.try_append(&psd, &mut r), 0);
        // Flat: doubling 3 would pass the cap of 5, so 2 are added and appending ends.
        s.porosity = vec![0.3; SLOPE_WINDOW + 1];
        assert_eq!(s.try_append(&psd, &mut r), 2);
        assert!(s.cap_reached);
        assert_eq!(s.pos.len(), 5);
        s.pos.truncate(3);
        s.w.truncate(3);
        s.r.truncate(3);
        assert_eq!(
            s.try_append(&psd, &mut r),
            0,
            "for good, even below the cap"
        );
    }

    /// A site outside the domain below the bottom edge of a square of sites has two
    /// neighbours (the corner sites do not count) and no cell: the area term would raise
    /// it (an empty cell counts as too small), but with two neighbours it gets none. The
    /// centre, with four and a target too large for its cell, gets the global area step.
    /// Weights of 0 are not lowered.
    #[test]
    fn no_area_step_for_two_neighbours_or_fewer() {
        let domain = square(1000.0);
        let pos = vec![
            p(100.0, 100.0),
            p(900.0, 100.0),
            p(900.0, 900.0),
            p(100.0, 900.0),
            p(500.0, 500.0),
            p(500.0, -600.0),
        ];
        let targets = vec![25.0, 25.0, 25.0, 25.0, 400.0, 25.0];
        let mut s = State::new(&domain, pos, targets, 100).unwrap();
        let degrees: Vec<usize> = s.neighbours.iter().map(Vec::len).collect();
        assert_eq!(degrees, vec![4, 4, 3, 3, 4, 2]);
        assert!(s.cells[5].is_none());
        let no_error = ShapeErrors {
            signed: vec![0.0; 6],
            absolute: vec![0.0; 6],
            total: 0.0,
        };
        s.adapt_weights(&no_error);
        assert!(s.w[4] > 0.0, "{:?}", s.w);
        assert_eq!(s.w[5], 0.0, "{:?}", s.w);
        // The square's corners have cells far above their ideal area, and weight 0.
        assert_eq!(&s.w[..4], &[0.0; 4]);
        // Raised, they are lowered by the same global step.
        let step = s.w[4];
        s.w = vec![10.0, 10.0, 10.0, 10.0, 0.0, 0.0];
        s.adapt_weights(&no_error);
        assert!(s.w[..4].iter().all(|&w| w < 10.0), "{:?}", s.w);
        assert!(s.w[4] > 0.0 && s.w[5] == 0.0, "{:?} {step}", s.w);
    }

    /// The shape term's sign and size: `1 - (e - 1)^2` of the site's share of the error.
    #[test]
    fn the_shape_step_follows_the_sign_of_the_error() {
        let domain = square(1000.0);
        let pos = vec![p(200.0, 200.0), p(800.0, 300.0), p(500.0, 800.0)];
        let mut s = State::new(&domain, pos, vec![25.0; 3], 100).unwrap();
        let e = ShapeErrors {
            signed: vec![-3.0, 1.0, 0.0],
            absolute: vec![3.0, 1.0, 0.0],
            total: 4.0,
        };
        s.adapt_weights(&e);
        let step = |e: f64| 1.0 - (e - 1.0) * (e - 1.0);
        assert!((s.w[0] + step(0.75)).abs() < 1e-12, "{}", s.w[0]);
        assert!((s.w[1] - step(0.25)).abs() < 1e-12, "{}", s.w[1]);
        assert_eq!(s.w[2], 0.0);
        // Far apart, weight 0: circles of radius 0 never cross, so each neighbour adds
        // `d^2 - w_i`, positive.
        let errors = s.shape_errors();
        assert!(errors.signed.iter().all(|&x| x > 0.0));
        assert!((errors.total - errors.absolute.iter().sum::<f64>()).abs() < 1e-6);
    }

    /// A U: one site's cell is the whole U, whose centroid is in the notch. The Lloyd step
    /// moves the site to a random point of its cell instead; the centroid is still
    /// outside, so the removal takes the site.
    #[test]
    fn an_outside_centroid_sends_the_site_into_its_cell_then_out() {
        let u = Domain::new(
            vec![
                p(0.0, 0.0),
                p(300.0, 0.0),
                p(300.0, 300.0),
                p(200.0, 300.0),
                p(200.0, 100.0),
                p(100.0, 100.0),
                p(100.0, 300.0),
                p(0.0, 300.0),
            ],
            vec![],
        )
        .unwrap();
        let mut s = State::new(&u, vec![p(50.0, 50.0)], vec![25.0], 100).unwrap();
        let centroid = s.cells[0].as_ref().unwrap().centroid_approx;
        assert_ne!(u.contains(&centroid), Containment::Inside);
        let mut r = rng();
        assert_eq!(s.lloyd_step(&mut r), 1);
        assert_ne!(s.pos[0], centroid);
        assert_ne!(s.pos[0], p(50.0, 50.0), "moved");
        assert_eq!(u.contains(&s.pos[0]), Containment::Inside);
        s.recompute().unwrap();
        assert_eq!(s.remove_bad_cells(), vec![0]);
        assert!(s.pos.is_empty());

        // A centroid inside: the site goes there exactly.
        let small = square(100.0);
        let mut s = State::new(&small, vec![p(10.0, 20.0)], vec![25.0], 100).unwrap();
        assert_eq!(s.lloyd_step(&mut r), 0);
        let c = s.cells[0].as_ref().unwrap().centroid_approx;
        assert_eq!(s.pos[0], c);
        assert!((c.x - 50.0).abs() < 1e-9 && (c.y - 50.0).abs() < 1e-9);
    }

    /// The freeze: with weights whose circles cover the domain, appended sites at weight
    /// 0 are hidden and removed at once. The iteration is null: sites, weights, cells and
    /// porosity are those before it.
    #[test]
    fn a_null_iteration_changes_nothing() {
        let domain = square(1000.0);
        let psd = Psd::parse("paper").unwrap();
        let mut r = rng();
        let pos: Vec<Point2> = (0..25)
            .map(|k| {
                p(
                    100.0 + 200.0 * (k % 5) as f64,
                    100.0 + 200.0 * (k / 5) as f64,
                )
            })
            .collect();
        let mut s = State::new(&domain, pos, vec![80.0; 25], 1000).unwrap();
        s.w = vec![30_000.0; 25];
        s.recompute().unwrap();
        let (first, porosity, mics) = s.step(&psd, &mut r).unwrap();
        assert_eq!(first.appended, 0);
        assert!(mics.is_some());
        s.porosity = vec![porosity; SLOPE_WINDOW + 1];
        let (pos, w, cells) = (s.pos.clone(), s.w.clone(), s.cells.clone());
        let (step, again, mics) = s.step(&psd, &mut r).unwrap();
        assert_eq!(step.appended, 25);
        assert_eq!(step.removed, 25);
        assert!(step.null);
        assert!(mics.is_none());
        assert_eq!(again, porosity);
        assert_eq!((s.pos.clone(), s.w.clone()), (pos, w));
        assert_eq!(s.cells, cells);
    }
}
