//! Exact event decisions of the straight skeleton.
//!
//! Every wavefront edge lies on the offset line of one input edge `i`:
//! `N_i . x = C_i + w_i L_i t`, with `D_i = q_i - p_i`, `N_i = (-D_i.y, D_i.x)` (the
//! inward normal, not normalised), `C_i = N_i . p_i`, the weight `w_i` and the length
//! `L_i = sqrt(D_i . D_i)`. Every event of the wavefront is where three of these lines
//! meet, so its time is `t = T / D` with (Cramer, rows `(N_i.x, N_i.y, -w_i L_i)`)
//!
//! - `T = sum_cyc C_i cross(N_j, N_k)`, an integer polynomial of the input, and
//! - `D = -sum_cyc w_i L_i cross(N_j, N_k)`, linear in the three square roots.
//!
//! Comparing two event times, the sign of `D` (do the lines meet at all), and the side
//! of a fourth line on which an event lies are signs of sums `sum_k c_k prod sqrt(m_k)`
//! with integer `c_k` and integer radicands `m_k` (all inputs of one skeleton are scaled
//! by one power of two to integers, the weights by another; every expression is
//! homogeneous, so the scaling does not change a sign). Each sign is first evaluated in
//! floats with a rigorous error bound ([`Ef`]); when that cannot decide, it is decided
//! exactly in [`Alg`] by eliminating one square root at a time:
//! `sign(P + Q sqrt(m))` follows from `sign(P)`, `sign(Q)` and `sign(P^2 - Q^2 m)`, each
//! with one radical fewer. Exact ties are therefore found as ties.

use super::exact::{Ef, Int};
use crate::predicates::{decompose, Point2};
use std::cell::{Cell, OnceCell, RefCell};
use std::cmp::Ordering;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A multiply-rotate hasher for the memo tables: their keys are a few small line
/// indices, for which SipHash costs more than the float filters it saves.
#[derive(Default)]
struct IdxHasher(u64);

impl Hasher for IdxHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(u64::from(i));
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64);
    }
}

type Memo<K, V> = HashMap<K, V, BuildHasherDefault<IdxHasher>>;

const U: f64 = f64::EPSILON / 2.0;

/// The ring operations shared by the float filter and the exact evaluation, so that each
/// formula is written once.
pub(crate) trait Num: Clone {
    fn add(&self, o: &Self) -> Self;
    fn sub(&self, o: &Self) -> Self;
    fn mul(&self, o: &Self) -> Self;
    fn neg(&self) -> Self;
}

impl Num for Ef {
    fn add(&self, o: &Self) -> Self {
        Ef::add(*self, *o)
    }
    fn sub(&self, o: &Self) -> Self {
        Ef::sub(*self, *o)
    }
    fn mul(&self, o: &Self) -> Self {
        Ef::mul(*self, *o)
    }
    fn neg(&self) -> Self {
        Ef {
            v: -self.v,
            e: self.e,
        }
    }
}

/// `sqrt` of a bounded value, with a bound: the true root lies between the roots of the
/// certified lower and upper bounds (each rounded by at most an ulp).
fn ef_sqrt(m: Ef) -> Ef {
    let hi = m.upper();
    let lo = m.lower().max(0.0);
    let s = m.v.max(0.0).sqrt();
    let up = hi.sqrt() * (1.0 + 4.0 * U) - s;
    let down = s - lo.sqrt() * (1.0 - 4.0 * U);
    Ef {
        v: s,
        e: up.max(down).max(0.0) + 4.0 * U * s,
    }
}

/// A double-double value `hi + lo` with a rigorous bound `e` on its distance to the exact
/// value: the second filter, for near-ties (rounded regular polygons put event times
/// within an ulp of each other). Relative error bounds of the double-word operations
/// after Joldes, Muller and Popescu (2017), taken with margin: addition `3u^2`,
/// multiplication `7u^2` (cross terms without fma), both bounded here by `8u^2`; one
/// Newton step for `sqrt`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Dd {
    hi: f64,
    lo: f64,
    e: f64,
}

const U2: f64 = U * U;
/// Covers underflow of the double-word steps (a few subnormal roundings).
const DD_TINY: f64 = f64::MIN_POSITIVE * 64.0;

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `a b = p + e` exactly (barring overflow, which makes the filter decline): the fused
/// multiply-add where the target has it, Dekker's product otherwise (a software `fma`
/// call is much slower).
#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    #[cfg(target_feature = "fma")]
    {
        (p, a.mul_add(b, -p))
    }
    #[cfg(not(target_feature = "fma"))]
    {
        const SPLIT: f64 = 134_217_729.0; // 2^27 + 1
        let split = |x: f64| {
            let c = SPLIT * x;
            let hi = c - (c - x);
            (hi, x - hi)
        };
        let ((ah, al), (bh, bl)) = (split(a), split(b));
        (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
    }
}

fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

impl Dd {
    fn exact(v: f64) -> Dd {
        Dd {
            hi: v,
            lo: 0.0,
            e: 0.0,
        }
    }

    /// `a - b` of two floats, exactly.
    fn diff(a: f64, b: f64) -> Dd {
        let (hi, lo) = two_sum(a, -b);
        Dd { hi, lo, e: 0.0 }
    }

    fn mag(&self) -> f64 {
        self.hi.abs() * (1.0 + 4.0 * U)
    }

    fn sqrt(self) -> Dd {
        let lower = self.hi - (self.lo.abs() + self.e) * (1.0 + 4.0 * U);
        if !(lower > 0.0 && self.hi.is_finite()) {
            return Dd {
                hi: f64::NAN,
                lo: 0.0,
                e: f64::INFINITY,
            };
        }
        let s0 = self.hi.sqrt();
        let (p, pe) = two_prod(s0, s0);
        if self.is_exact_float() && p == self.hi && pe == 0.0 {
            // A perfect square.
            return Dd::exact(s0);
        }
        let r = ((self.hi - p) - pe) + self.lo;
        let (hi, lo) = fast_two_sum(s0, r / (2.0 * s0));
        // Propagated: |sqrt(x) - sqrt(y)| <= |x - y| / (2 sqrt(min)).
        let prop = self.e / (2.0 * (lower * (1.0 - 4.0 * U)).sqrt()) * (1.0 + 8.0 * U);
        Dd {
            hi,
            lo,
            e: prop + 16.0 * U2 * hi.abs() + DD_TINY,
        }
    }

    /// The certified sign, or `None`.
    fn sign(&self) -> Option<Ordering> {
        if !(self.hi.is_finite() && self.lo.is_finite() && self.e.is_finite()) {
            return None;
        }
        let margin = (self.lo.abs() + self.e) * (1.0 + 4.0 * U);
        if self.hi > 0.0 && self.hi - margin > 0.0 {
            Some(Ordering::Greater)
        } else if self.hi < 0.0 && self.hi + margin < 0.0 {
            Some(Ordering::Less)
        } else if self.hi == 0.0 && self.lo == 0.0 && self.e == 0.0 {
            Some(Ordering::Equal)
        } else {
            None
        }
    }
}

impl Dd {
    /// A single float known exactly: double-word operations on two of these are exact
    /// (two_sum, two_prod), which lets integer inputs reach exact ties.
    fn is_exact_float(&self) -> bool {
        self.lo == 0.0 && self.e == 0.0
    }
}

impl Num for Dd {
    fn add(&self, o: &Self) -> Self {
        if self.is_exact_float() && o.is_exact_float() {
            let (hi, lo) = two_sum(self.hi, o.hi);
            if hi.is_finite() {
                return Dd { hi, lo, e: 0.0 };
            }
        }
        let (s, e1) = two_sum(self.hi, o.hi);
        let (t, e2) = two_sum(self.lo, o.lo);
        let (s, e1) = fast_two_sum(s, e1 + t);
        let (hi, lo) = fast_two_sum(s, e1 + e2);
        Dd {
            hi,
            lo,
            e: self.e + o.e + 8.0 * U2 * (self.mag() + o.mag()) + DD_TINY,
        }
    }
    fn sub(&self, o: &Self) -> Self {
        self.add(&o.neg())
    }
    fn mul(&self, o: &Self) -> Self {
        if self.is_exact_float() && o.is_exact_float() {
            let (hi, lo) = two_prod(self.hi, o.hi);
            // Exact unless the product underflows (or overflows).
            let zero = self.hi == 0.0 || o.hi == 0.0;
            if hi.is_finite() && (zero || hi.abs() > f64::MIN_POSITIVE * 2f64.powi(54)) {
                return Dd { hi, lo, e: 0.0 };
            }
        }
        let (ch, cl1) = two_prod(self.hi, o.hi);
        let tl = self.hi * o.lo + self.lo * o.hi;
        let (hi, lo) = fast_two_sum(ch, cl1 + tl);
        let (ma, mb) = (self.mag(), o.mag());
        Dd {
            hi,
            lo,
            e: ma * o.e + mb * self.e + self.e * o.e + 8.0 * U2 * ma * mb + DD_TINY,
        }
    }
    fn neg(&self) -> Self {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
            e: self.e,
        }
    }
}

/// The radicands of one skeleton: the distinct, non-square `D_i . D_i`.
#[derive(Debug, Default)]
pub(crate) struct Radicands {
    m: Vec<Int>,
    root: Vec<Ef>,
}

type Terms = Vec<(Vec<u32>, Int)>;

/// An exact element of `Z[sqrt m_0, sqrt m_1, ...]`: terms `c * prod_{r in set} sqrt m_r`,
/// sorted by set, no zero coefficient, no repeated radical within a set.
#[derive(Clone, Debug)]
pub(crate) struct Alg<'a> {
    rads: &'a Radicands,
    terms: Vec<(Vec<u32>, Int)>,
}

impl<'a> Alg<'a> {
    fn int(rads: &'a Radicands, c: Int) -> Self {
        let terms = if c.is_zero() {
            Vec::new()
        } else {
            vec![(Vec::new(), c)]
        };
        Alg { rads, terms }
    }

    fn root(rads: &'a Radicands, r: u32) -> Self {
        Alg {
            rads,
            terms: vec![(vec![r], Int::from_f64_scaled(1.0, 0))],
        }
    }

    fn normalized(rads: &'a Radicands, mut terms: Vec<(Vec<u32>, Int)>) -> Self {
        terms.sort_by(|a, b| a.0.cmp(&b.0));
        let mut out: Vec<(Vec<u32>, Int)> = Vec::with_capacity(terms.len());
        for (set, c) in terms {
            match out.last_mut() {
                Some(last) if last.0 == set => last.1 = last.1.add(&c),
                _ => out.push((set, c)),
            }
        }
        out.retain(|t| !t.1.is_zero());
        Alg { rads, terms: out }
    }

    /// The certified sign by the float filter, or `None`.
    fn filtered(&self) -> Option<Ordering> {
        let mut sum = Ef::exact(0.0);
        for (set, c) in &self.terms {
            let (v, e) = c.to_f64_bounded();
            let mut t = Ef { v, e };
            for &r in set {
                t = t.mul(self.rads.root[r as usize]);
            }
            sum = sum.add(t);
        }
        sum.sign()
    }

    /// The exact sign.
    pub(crate) fn sign(&self) -> Ordering {
        match self.terms.len() {
            0 => return Ordering::Equal,
            // Radicals are positive.
            1 => return self.terms[0].1.signum(),
            _ => {}
        }
        if let Some(s) = self.filtered() {
            return s;
        }
        let r = self
            .terms
            .iter()
            .filter_map(|t| t.0.last().copied())
            .max()
            .expect("two distinct terms involve a radical");
        let (mut p, mut q) = (Vec::new(), Vec::new());
        for (set, c) in &self.terms {
            if set.last() == Some(&r) {
                q.push((set[..set.len() - 1].to_vec(), c.clone()));
            } else {
                p.push((set.clone(), c.clone()));
            }
        }
        let p = Alg::normalized(self.rads, p);
        let q = Alg::normalized(self.rads, q);
        let (sp, sq) = (p.sign(), q.sign());
        if sq == Ordering::Equal || sp == sq {
            return sp;
        }
        if sp == Ordering::Equal {
            return sq;
        }
        // Opposite signs: compare P^2 with Q^2 m.
        let m = Alg::int(self.rads, self.rads.m[r as usize].clone());
        match p.mul(&p).sub(&q.mul(&q).mul(&m)).sign() {
            Ordering::Greater => sp,
            Ordering::Less => sq,
            Ordering::Equal => Ordering::Equal,
        }
    }
}

impl Num for Alg<'_> {
    fn add(&self, o: &Self) -> Self {
        let mut t = self.terms.clone();
        t.extend(o.terms.iter().cloned());
        Alg::normalized(self.rads, t)
    }
    fn sub(&self, o: &Self) -> Self {
        self.add(&o.neg())
    }
    fn mul(&self, o: &Self) -> Self {
        let mut out = Vec::with_capacity(self.terms.len() * o.terms.len());
        for (sa, ca) in &self.terms {
            for (sb, cb) in &o.terms {
                let mut c = ca.mul(cb);
                let mut set = Vec::with_capacity(sa.len() + sb.len());
                let (mut i, mut j) = (0, 0);
                while i < sa.len() || j < sb.len() {
                    match (sa.get(i), sb.get(j)) {
                        (Some(x), Some(y)) if x == y => {
                            c = c.mul(&self.rads.m[*x as usize]);
                            i += 1;
                            j += 1;
                        }
                        (Some(x), Some(y)) if x < y => {
                            set.push(*x);
                            i += 1;
                        }
                        (Some(x), None) => {
                            set.push(*x);
                            i += 1;
                        }
                        (_, Some(y)) => {
                            set.push(*y);
                            j += 1;
                        }
                        (None, None) => unreachable!(),
                    }
                }
                out.push((set, c));
            }
        }
        Alg::normalized(self.rads, out)
    }
    fn neg(&self) -> Self {
        Alg {
            rads: self.rads,
            terms: self
                .terms
                .iter()
                .map(|(s, c)| (s.clone(), c.clone().negated()))
                .collect(),
        }
    }
}

/// One offset line: `nx x + ny y = c + wl t`.
#[derive(Clone, Debug)]
struct Line<R> {
    nx: R,
    ny: R,
    c: R,
    wl: R,
}

fn cross<R: Num>(a: &Line<R>, b: &Line<R>) -> R {
    a.nx.mul(&b.ny).sub(&a.ny.mul(&b.nx))
}

fn det3<R: Num>(m: [[&R; 3]; 3]) -> R {
    let minor =
        |a: usize, b: usize, i: usize, j: usize| m[a][i].mul(m[b][j]).sub(&m[a][j].mul(m[b][i]));
    m[0][0]
        .mul(&minor(1, 2, 1, 2))
        .sub(&m[0][1].mul(&minor(1, 2, 0, 2)))
        .add(&m[0][2].mul(&minor(1, 2, 0, 1)))
}

/// `(T, D)` of three lines: they meet at time `T / D`.
fn time_of<R: Num>(l: [&Line<R>; 3]) -> (R, R) {
    let (x12, x20, x01) = (cross(l[1], l[2]), cross(l[2], l[0]), cross(l[0], l[1]));
    let t = l[0]
        .c
        .mul(&x12)
        .add(&l[1].c.mul(&x20))
        .add(&l[2].c.mul(&x01));
    let d = l[0]
        .wl
        .mul(&x12)
        .add(&l[1].wl.mul(&x20))
        .add(&l[2].wl.mul(&x01))
        .neg();
    (t, d)
}

/// `D (n_4 . P - c_4 - wl_4 t)` at the point `P` and time `t` where the three lines meet:
/// its sign times `sign(D)` says on which side of the fourth line the event lies
/// (positive: ahead of it, on its inner side).
fn side_of<R: Num>(l: [&Line<R>; 3], f: &Line<R>) -> R {
    let (t, d) = time_of(l);
    let (xn, yn) = point_of(l);
    f.nx.mul(&xn)
        .add(&f.ny.mul(&yn))
        .sub(&f.wl.mul(&t))
        .sub(&f.c.mul(&d))
}

/// `D P`, for the point `P` where the three lines meet.
fn point_of<R: Num>(l: [&Line<R>; 3]) -> (R, R) {
    let m: Vec<R> = l.iter().map(|x| x.wl.neg()).collect();
    let xn = det3([
        [&l[0].c, &l[0].ny, &m[0]],
        [&l[1].c, &l[1].ny, &m[1]],
        [&l[2].c, &l[2].ny, &m[2]],
    ]);
    let yn = det3([
        [&l[0].nx, &l[0].c, &m[0]],
        [&l[1].nx, &l[1].c, &m[1]],
        [&l[2].nx, &l[2].c, &m[2]],
    ]);
    (xn, yn)
}

/// The wall through the point `(xn / w, yn / w)`, perpendicular to line `e` (normal
/// `-+D_e`, as [`Wall`]), scaled by `|w|` to stay in the ring (`wsign` is the exact sign
/// of `w`).
fn wall_at<R: Num>(xn: &R, yn: &R, w: &R, e: &Line<R>, up: bool, wsign: Ordering) -> Line<R> {
    // D_e = (ny, -nx); N = -D_e when up.
    let flip = up != (wsign == Ordering::Less);
    let (gx, gy) = if flip {
        (e.ny.neg(), e.nx.clone())
    } else {
        (e.ny.clone(), e.nx.neg())
    };
    Line {
        nx: gx.mul(w),
        ny: gy.mul(w),
        c: gx.mul(xn).add(&gy.mul(yn)),
        wl: e.nx.sub(&e.nx),
    }
}

/// The wall through the point where the three lines meet, perpendicular to line `e`,
/// scaled by `|D|` (see [`wall_at`]).
fn wall_through<R: Num>(l: [&Line<R>; 3], e: &Line<R>, up: bool, dsign: Ordering) -> Line<R> {
    let (_, d) = time_of(l);
    let (xn, yn) = point_of(l);
    wall_at(&xn, &yn, &d, e, up, dsign)
}

/// `(D X x, D X y, D X)` for the point `(x, y)` where lines `a` and `b` meet at time
/// `T / D`, with `X = cross(N_a, N_b)` (Cramer on `N . x = C + wl T / D`, times `D`).
fn point_of_lines<R: Num>(a: &Line<R>, b: &Line<R>, t: &R, d: &R) -> (R, R, R) {
    let ca = a.c.mul(d).add(&a.wl.mul(t));
    let cb = b.c.mul(d).add(&b.wl.mul(t));
    let xn = ca.mul(&b.ny).sub(&cb.mul(&a.ny));
    let yn = a.nx.mul(&cb).sub(&b.nx.mul(&ca));
    (xn, yn, cross(a, b).mul(d))
}

/// The wall through the point where lines `a` and `b` meet at time `T / D`,
/// perpendicular to line `e`, scaled by `|D X|` (see [`point_of_lines`], [`wall_at`]);
/// `wsign` is the exact sign of `D X`.
#[allow(clippy::too_many_arguments)]
fn wall_through_lines<R: Num>(
    a: &Line<R>,
    b: &Line<R>,
    t: &R,
    d: &R,
    e: &Line<R>,
    up: bool,
    wsign: Ordering,
) -> Line<R> {
    let (xn, yn, w) = point_of_lines(a, b, t, d);
    wall_at(&xn, &yn, &w, e, up, wsign)
}

/// How the length of an edge is represented exactly.
#[derive(Clone, Debug)]
enum Length {
    /// An integer (axis-parallel edges, Pythagorean lengths).
    Int(Int),
    /// `sqrt(m_r)`.
    Root(u32),
}

/// What an event time is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum KeyDef {
    /// Time zero: the input polygon.
    Zero,
    /// The time three offset lines meet (edge indices in the order `D` was taken).
    Triple([u32; 3]),
    /// A float time: events of vertices between parallel edges without a wall (see
    /// `straight.rs`).
    Float,
}

/// An event time: its exact definition, the float filter values of `T` and `D`, the
/// exact sign of `D` and a float approximation (a construction).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Key {
    pub(crate) def: KeyDef,
    t: Ef,
    d: Ef,
    dsign: Ordering,
    /// The time as a float construction.
    pub(crate) approx: f64,
    /// Taken over from another event at the same time: the triple gives the time but not
    /// the position.
    pub(crate) borrowed: bool,
    /// `approx` is known to be within a relative `2^-38` of the time (see
    /// [`EventKernel::refined`]).
    rounded: bool,
}

impl Key {
    pub(crate) fn zero() -> Key {
        Key {
            def: KeyDef::Zero,
            t: Ef::exact(0.0),
            d: Ef::exact(1.0),
            dsign: Ordering::Greater,
            approx: 0.0,
            borrowed: false,
            rounded: true,
        }
    }

    pub(crate) fn float(t: f64) -> Key {
        Key {
            def: KeyDef::Float,
            t: Ef::exact(t),
            d: Ef::exact(1.0),
            dsign: Ordering::Greater,
            approx: t,
            borrowed: false,
            rounded: false,
        }
    }

    /// The same exact time with another float construction of its value.
    pub(crate) fn with_approx(mut self, t: f64) -> Key {
        if self.def != KeyDef::Zero && self.approx != t {
            self.approx = t;
            self.rounded = false;
        }
        self
    }

    /// This time for another event at the same instant, at another place.
    pub(crate) fn borrowed_at(mut self, t: f64) -> Key {
        self = self.with_approx(t);
        self.borrowed = true;
        self
    }

    /// The exact sign of the denominator `D` of a triple key.
    pub(crate) fn dsign(&self) -> Ordering {
        self.dsign
    }
}

type TriplePair = ([u32; 3], [u32; 3]);

/// A line of speed 0 through input vertex `vertex`, perpendicular to input edge `edge`:
/// the wall of the wavefront step between two collinear edges of different weights. Its
/// inward normal is `-D_edge` when `up` (the step rises into the polygon), `D_edge`
/// otherwise; it is line `n + k` for the `k`-th wall of `n` input edges.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Wall {
    pub(crate) vertex: usize,
    pub(crate) edge: usize,
    pub(crate) up: bool,
}

/// The point of an event that a wall passes through, exactly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum WallAt {
    /// Where three lines meet (in the order `D` was taken, and the sign of `D`).
    Triple([u32; 3], Ordering),
    /// Where two lines that turn (`turn` is the sign of `cross(N_a, N_b)`) meet at
    /// another time: the time of a triple (its lines and the sign of its `D`), or zero.
    /// The point of an event whose key is borrowed (the time of another event at the
    /// same instant) or whose three lines meet at all times.
    Lines {
        a: u32,
        b: u32,
        turn: Ordering,
        time: Option<([u32; 3], Ordering)>,
    },
}

/// A wall through an event point: the point, the line it is perpendicular to and `up`
/// (as [`Wall`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct DerivedWall {
    pub(crate) at: WallAt,
    pub(crate) edge: usize,
    pub(crate) up: bool,
}

/// Exact event predicates of one skeleton's input (edges in global numbering, then the
/// walls).
#[derive(Debug)]
pub(crate) struct EventKernel {
    ef: Vec<Line<Ef>>,
    dd: Vec<Line<Dd>>,
    pts: Vec<Point2>,
    next: Vec<usize>,
    /// One per line: the input edges' weights, then 0 for every wall.
    weights: Vec<f64>,
    walls: Vec<Wall>,
    /// Walls through event points (lines after the input edges and `walls`): the
    /// event's lines and sign of `D`, the edge and `up`.
    derived: Vec<DerivedWall>,
    /// The integer data, built on the first undecided filter only.
    exact: OnceCell<ExactData>,
    /// Results of the exact path, which the event scan asks for again and again (it
    /// rescans every candidate at every event): comparisons by sorted triple pairs,
    /// side tests by sorted triple and edge.
    cmp_memo: RefCell<Memo<TriplePair, Ordering>>,
    side_memo: RefCell<Memo<([u32; 3], u32), Ordering>>,
    /// Exact signs of `(D, T)` by ordered triple (parallel edges give `D = 0`, which no
    /// filter can certify).
    td_memo: RefCell<Memo<[u32; 3], (Ordering, Ordering)>>,
    /// Double-double `(T, D)` by ordered triple.
    dd_memo: RefCell<Memo<[u32; 3], (Dd, Dd)>>,
    /// `cross(N_a, N_b)` filter values of the input lines and walls, row-major.
    xtab: Vec<Cell<Option<Ef>>>,
    /// Exact `(T, D)` by ordered triple (the comparisons of many simultaneous events
    /// need them again and again).
    alg_memo: RefCell<Memo<[u32; 3], (Terms, Terms)>>,
    /// Exact turns that needed the integer path, by edge pair.
    turn_memo: RefCell<Memo<(u32, u32), Ordering>>,
    /// Event points and times rounded from the exact values (see [`Self::point_exact`]).
    point_memo: RefCell<PointMemo>,
    time_memo: RefCell<Memo<[u32; 3], f64>>,
}

type PointMemo = HashMap<([u32; 3], Option<(usize, usize)>), Option<[f64; 2]>>;

/// The scaled integers of every edge and the radicands.
#[derive(Debug)]
struct ExactData {
    /// The powers of two that made the coordinates and the weights integers: a scaled
    /// point is the input's times `2^cs`, a scaled time the input's times `2^(cs - ws)`.
    cs: i32,
    ws: i32,
    nx: Vec<Int>,
    ny: Vec<Int>,
    c: Vec<Int>,
    w: Vec<Int>,
    len: Vec<Length>,
    rads: Radicands,
}

/// One common power-of-two shift making every value an integer.
fn shift_of(vals: impl Iterator<Item = f64>) -> i32 {
    vals.filter(|v| *v != 0.0)
        .map(|v| -decompose(v).1)
        .max()
        .unwrap_or(0)
}

/// `f64` values in their order as integers (both zeros at 0), for bisecting over floats.
fn float_rank(x: f64) -> i64 {
    let b = x.to_bits() as i64;
    if b < 0 {
        -(b & i64::MAX)
    } else {
        b
    }
}

fn float_of_rank(r: i64) -> f64 {
    if r < 0 {
        -f64::from_bits(r.unsigned_abs())
    } else {
        f64::from_bits(r as u64)
    }
}

/// The sign of `num / den - (q_1 + q_2 + ...) 2^k` for floats `q_i` (`dsign` is the
/// sign of `den`).
fn ratio_cmp(num: &Alg<'_>, den: &Alg<'_>, dsign: Ordering, qs: &[f64], k: i32) -> Ordering {
    let r = num.rads;
    // q 2^k = m 2^(e + k); scale both sides by 2^sh to keep every integer exact.
    let sh = qs
        .iter()
        .filter(|q| **q != 0.0)
        .map(|q| -(decompose(*q).1 + k))
        .fold(0, i32::max);
    let q = qs.iter().fold(Int::zero(), |acc, q| {
        acc.add(&Int::from_f64_scaled(*q, k + sh))
    });
    let lhs = num.mul(&Alg::int(r, Int::from_f64_scaled(1.0, sh)));
    let rhs = den.mul(&Alg::int(r, q));
    mul_sign(lhs.sub(&rhs).sign(), dsign)
}

/// The float nearest to the exact `num / den 2^-k`, a construction: bisection over the
/// floats with exact signs, starting from `guess +- err` (any bracket works; a good one
/// saves steps). Values beyond the float range end at `+-f64::MAX`.
fn round_ratio(num: &Alg<'_>, den: &Alg<'_>, dsign: Ordering, k: i32, guess: f64, err: f64) -> f64 {
    let cmp = |r: i64| ratio_cmp(num, den, dsign, &[float_of_rank(r)], k);
    let (min, max) = (float_rank(-f64::MAX), float_rank(f64::MAX));
    let ends = if guess.is_finite() && err.is_finite() {
        (
            float_rank(guess - err).max(min),
            float_rank(guess + err).min(max),
        )
    } else {
        (min, max)
    };
    let mut lo = if cmp(ends.0) == Ordering::Less {
        min
    } else {
        ends.0
    };
    let mut hi = if cmp(ends.1) == Ordering::Greater {
        max
    } else {
        ends.1
    };
    for end in [lo, hi] {
        if cmp(end) == Ordering::Equal {
            return float_of_rank(end);
        }
    }
    // The value lies strictly between lo and hi; the ranks span more than an i64 holds
    // as a difference.
    while (hi as i128) - (lo as i128) > 1 {
        let mid = ((lo as i128 + hi as i128) / 2) as i64;
        match cmp(mid) {
            Ordering::Equal => return float_of_rank(mid),
            Ordering::Greater => lo = mid,
            Ordering::Less => hi = mid,
        }
    }
    let (a, b) = (float_of_rank(lo), float_of_rank(hi));
    // The nearer of the two neighbours: compare with their midpoint (ties to even).
    match ratio_cmp(num, den, dsign, &[a, b], k - 1) {
        Ordering::Less => a,
        Ordering::Greater => b,
        Ordering::Equal if lo % 2 == 0 => a,
        Ordering::Equal => b,
    }
}

/// A bound on the error of the double-double quotient `n / d` rounded to a float
/// (infinite where `d` may be zero).
fn dd_quotient_err(n: &Dd, d: &Dd) -> f64 {
    let dv = (d.hi + d.lo).abs() - d.e;
    let q = ((n.hi + n.lo) / (d.hi + d.lo)).abs();
    // Three roundings: hi + lo of each operand, and the division.
    let err = (n.e + q * d.e) / dv * (1.0 + 8.0 * U) + 3.0 * U * q;
    if dv > 0.0 && err.is_finite() {
        err
    } else {
        f64::INFINITY
    }
}

/// A float quotient's error this small (relative to `scale`) keeps it; above, it is
/// rounded from the exact values.
const QUOTIENT_REL: f64 = 1.0 / (1u64 << 38) as f64;

fn mul_sign(a: Ordering, b: Ordering) -> Ordering {
    match (a, b) {
        (Ordering::Equal, _) | (_, Ordering::Equal) => Ordering::Equal,
        (x, y) if x == y => Ordering::Greater,
        _ => Ordering::Less,
    }
}

impl EventKernel {
    /// `pts`: the global vertex list; edge `i` runs from `pts[i]` to `pts[next[i]]`.
    pub(crate) fn new(
        pts: &[Point2],
        next: &[usize],
        weights: &[f64],
        walls: &[Wall],
    ) -> EventKernel {
        let mut all_w = weights.to_vec();
        all_w.extend(walls.iter().map(|_| 0.0));
        let mut k = EventKernel {
            ef: Vec::with_capacity(pts.len() + walls.len()),
            dd: Vec::with_capacity(pts.len() + walls.len()),
            pts: pts.to_vec(),
            next: next.to_vec(),
            weights: all_w,
            walls: walls.to_vec(),
            derived: Vec::new(),
            exact: OnceCell::new(),
            cmp_memo: RefCell::new(Memo::default()),
            side_memo: RefCell::new(Memo::default()),
            td_memo: RefCell::new(Memo::default()),
            dd_memo: RefCell::new(Memo::default()),
            turn_memo: RefCell::new(Memo::default()),
            point_memo: RefCell::new(PointMemo::default()),
            time_memo: RefCell::new(Memo::default()),
            alg_memo: RefCell::new(Memo::default()),
            xtab: Vec::new(),
        };
        for (i, p) in pts.iter().enumerate() {
            let q = pts[next[i]];
            // Float filter values, from the unscaled inputs.
            let e = Ef::exact;
            let fdx = e(q.x).sub(e(p.x));
            let fdy = e(q.y).sub(e(p.y));
            let fnx = Num::neg(&fdy);
            let fny = fdx;
            let fl = ef_sqrt(fdx.mul(fdx).add(fdy.mul(fdy)));
            k.ef.push(Line {
                nx: fnx,
                ny: fny,
                c: fnx.mul(e(p.x)).add(fny.mul(e(p.y))),
                wl: e(weights[i]).mul(fl),
            });
            let (ddx, ddy) = (Dd::diff(q.x, p.x), Dd::diff(q.y, p.y));
            let dnx = ddy.neg();
            let dl = ddx.mul(&ddx).add(&ddy.mul(&ddy)).sqrt();
            k.dd.push(Line {
                nx: dnx,
                ny: ddx,
                c: dnx.mul(&Dd::exact(p.x)).add(&ddx.mul(&Dd::exact(p.y))),
                wl: Dd::exact(weights[i]).mul(&dl),
            });
        }
        for w in walls {
            let p = pts[w.vertex];
            // N = -+D_edge: exact negations of the edge's difference values.
            let s = if w.up { -1.0 } else { 1.0 };
            let (fx, fy) = (k.ef[w.edge].ny, Num::neg(&k.ef[w.edge].nx));
            let (fnx, fny) = (
                Ef {
                    v: s * fx.v,
                    e: fx.e,
                },
                Ef {
                    v: s * fy.v,
                    e: fy.e,
                },
            );
            let ex = Ef::exact;
            k.ef.push(Line {
                nx: fnx,
                ny: fny,
                c: fnx.mul(ex(p.x)).add(fny.mul(ex(p.y))),
                wl: ex(0.0),
            });
            let (dx, dy) = (k.dd[w.edge].ny, k.dd[w.edge].nx.neg());
            let (dnx, dny) = if w.up { (dx.neg(), dy.neg()) } else { (dx, dy) };
            k.dd.push(Line {
                nx: dnx,
                ny: dny,
                c: dnx.mul(&Dd::exact(p.x)).add(&dny.mul(&Dd::exact(p.y))),
                wl: Dd::exact(0.0),
            });
        }
        let nb = k.ef.len();
        k.xtab = vec![Cell::new(None); nb * nb];
        k
    }

    fn exact(&self) -> &ExactData {
        self.exact
            .get_or_init(|| ExactData::new(&self.pts, &self.next, &self.weights, &self.walls))
    }

    /// Adds the wall through the point of the (not borrowed, triple) event `k`,
    /// perpendicular to line `e` (as [`Wall`]); returns its line index.
    pub(crate) fn add_wall_at(&mut self, k: &Key, e: usize, up: bool) -> usize {
        let KeyDef::Triple(s) = k.def else {
            panic!("add_wall_at() needs a triple key; this is a bug")
        };
        self.add_derived(DerivedWall {
            at: WallAt::Triple(s, k.dsign),
            edge: e,
            up,
        })
    }

    /// Adds the wall through the point where lines `a` and `b` (not parallel) meet at
    /// the time of `k` (a triple key, borrowed or not, or time zero), perpendicular to
    /// line `e` (as [`Wall`]); returns its line index.
    pub(crate) fn add_wall_lines(
        &mut self,
        a: usize,
        b: usize,
        k: &Key,
        e: usize,
        up: bool,
    ) -> usize {
        let time = match k.def {
            KeyDef::Triple(s) => Some((s, k.dsign)),
            KeyDef::Zero => None,
            KeyDef::Float => panic!("add_wall_lines() needs an exact time; this is a bug"),
        };
        let turn = self.turn(a, b);
        assert!(
            turn != Ordering::Equal,
            "parallel lines have no point; this is a bug"
        );
        self.add_derived(DerivedWall {
            at: WallAt::Lines {
                a: a as u32,
                b: b as u32,
                turn,
                time,
            },
            edge: e,
            up,
        })
    }

    /// The walls added by [`EventKernel::add_wall_at`] and
    /// [`EventKernel::add_wall_lines`], to add again in this order.
    pub(crate) fn derived_walls(&self) -> Vec<DerivedWall> {
        self.derived.clone()
    }

    /// Adds a wall of [`EventKernel::derived_walls`] (again); returns its line index.
    pub(crate) fn add_derived(&mut self, d: DerivedWall) -> usize {
        let (e, up) = (d.edge, d.up);
        let (f, g) = match d.at {
            WallAt::Triple(s, dsign) => {
                let l = s.map(|i| &self.ef[i as usize]);
                let f = wall_through(l, &self.ef[e], up, dsign);
                let l = s.map(|i| &self.dd[i as usize]);
                (f, wall_through(l, &self.dd[e], up, dsign))
            }
            WallAt::Lines { a, b, turn, time } => {
                let (a, b) = (a as usize, b as usize);
                let ((tf, df), (tg, dg), dsign) = match time {
                    Some((s, dsign)) => (
                        time_of(s.map(|i| &self.ef[i as usize])),
                        self.dd_td(&s),
                        dsign,
                    ),
                    None => (
                        (Ef::exact(0.0), Ef::exact(1.0)),
                        (Dd::exact(0.0), Dd::exact(1.0)),
                        Ordering::Greater,
                    ),
                };
                let wsign = mul_sign(dsign, turn);
                let f =
                    wall_through_lines(&self.ef[a], &self.ef[b], &tf, &df, &self.ef[e], up, wsign);
                let g =
                    wall_through_lines(&self.dd[a], &self.dd[b], &tg, &dg, &self.dd[e], up, wsign);
                (f, g)
            }
        };
        self.ef.push(Line {
            wl: Ef::exact(0.0),
            ..f
        });
        self.dd.push(Line {
            wl: Dd::exact(0.0),
            ..g
        });
        self.weights.push(0.0);
        self.derived.push(d);
        self.ef.len() - 1
    }

    fn base_lines(&self) -> usize {
        self.pts.len() + self.walls.len()
    }

    fn alg_line(&self, i: usize) -> Line<Alg<'_>> {
        let x = self.exact();
        let r = &x.rads;
        if i >= self.base_lines() {
            let d = self.derived[i - self.base_lines()];
            let e = self.alg_line(d.edge);
            let f = match d.at {
                WallAt::Triple(s, dsign) => {
                    let l = s.map(|j| self.alg_line(j as usize));
                    wall_through([&l[0], &l[1], &l[2]], &e, d.up, dsign)
                }
                WallAt::Lines { a, b, turn, time } => {
                    let (t, dd, dsign) = match time {
                        Some((s, dsign)) => {
                            let (t, dd) = self.exact_td(&s);
                            (t, dd, dsign)
                        }
                        None => (
                            Alg::int(r, Int::zero()),
                            Alg::int(r, Int::from_f64_scaled(1.0, 0)),
                            Ordering::Greater,
                        ),
                    };
                    let (la, lb) = (self.alg_line(a as usize), self.alg_line(b as usize));
                    wall_through_lines(&la, &lb, &t, &dd, &e, d.up, mul_sign(dsign, turn))
                }
            };
            return Line {
                wl: Alg::int(r, Int::zero()),
                ..f
            };
        }
        let len = match &x.len[i] {
            Length::Int(v) => Alg::int(r, v.clone()),
            Length::Root(id) => Alg::root(r, *id),
        };
        Line {
            nx: Alg::int(r, x.nx[i].clone()),
            ny: Alg::int(r, x.ny[i].clone()),
            c: Alg::int(r, x.c[i].clone()),
            wl: Alg::int(r, x.w[i].clone()).mul(&len),
        }
    }

    /// Exact sign of `cross(D_a, D_b)`: positive when edge `b` turns left from `a`.
    pub(crate) fn turn(&self, a: usize, b: usize) -> Ordering {
        if let Some(s) = self.xef(a, b).sign() {
            return s;
        }
        let key = (a as u32, b as u32);
        if let Some(r) = self.turn_memo.borrow().get(&key) {
            return *r;
        }
        let r = if a.max(b) >= self.base_lines() {
            cross(&self.alg_line(a), &self.alg_line(b)).sign()
        } else {
            let x = self.exact();
            x.nx[a].mul(&x.ny[b]).sub(&x.ny[a].mul(&x.nx[b])).signum()
        };
        self.turn_memo.borrow_mut().insert(key, r);
        r
    }

    /// Whether edges `a` and `b` are exactly antiparallel (their offset lines approach
    /// each other and coincide at one time).
    pub(crate) fn antiparallel(&self, a: usize, b: usize) -> bool {
        if self.turn(a, b) != Ordering::Equal {
            return false;
        }
        let (x, y) = (&self.ef[a], &self.ef[b]);
        match x.nx.mul(y.nx).add(x.ny.mul(y.ny)).sign() {
            Some(s) => s == Ordering::Less,
            None if a.max(b) >= self.base_lines() => {
                let (x, y) = (self.alg_line(a), self.alg_line(b));
                x.nx.mul(&y.nx).add(&x.ny.mul(&y.ny)).sign() == Ordering::Less
            }
            None => {
                let x = self.exact();
                x.nx[a].mul(&x.nx[b]).add(&x.ny[a].mul(&x.ny[b])).signum() == Ordering::Less
            }
        }
    }

    /// The time the offset lines of edges `a`, `b`, `c` meet, or `None` when they never
    /// meet at a single time (`D = 0` exactly: parallel edges, or a repeated edge).
    pub(crate) fn triple(&self, a: usize, b: usize, c: usize) -> Option<Key> {
        self.triple_impl(a, b, c, false).ok()
    }

    /// As [`EventKernel::triple`], but `None` early when the float filter shows that
    /// the sign of `D` is not `want` (the scan of split events rejects most pairs so).
    pub(crate) fn triple_if(&self, a: usize, b: usize, c: usize, want: Ordering) -> Option<Key> {
        let (x12, x20, x01) = (self.xef(b, c), self.xef(c, a), self.xef(a, b));
        let (la, lb, lc) = (&self.ef[a], &self.ef[b], &self.ef[c]);
        let d = la.wl.mul(x12).add(lb.wl.mul(x20)).add(lc.wl.mul(x01));
        // `D` is minus this sum.
        if d.sign().is_some_and(|s| s.reverse() != want) {
            return None;
        }
        self.triple(a, b, c)
    }

    /// The exact sign of the offset-line function of line `g` (positive ahead of it) at
    /// the point where lines `a` and `b` (`tab` the sign of their turn, not zero) meet
    /// at the (exact) time of `now`: that point crosses `g` at the time of the lines
    /// `a`, `b`, `g`, and `(D t - T) / cross(N_a, N_b)` is that function.
    pub(crate) fn side_lines(
        &self,
        a: usize,
        b: usize,
        tab: Ordering,
        g: usize,
        now: &Key,
    ) -> Ordering {
        if a == g || b == g {
            return Ordering::Equal;
        }
        match self.triple(a, b, g) {
            Some(key) => mul_sign(mul_sign(key.dsign(), self.cmp(now, &key)), tab),
            None => mul_sign(self.t_sign(a, b, g).reverse(), tab),
        }
    }

    /// The exact sign of `T` of lines `a`, `b`, `c` (in this order).
    pub(crate) fn t_sign(&self, a: usize, b: usize, c: usize) -> Ordering {
        let (x12, x20, x01) = (self.xef(b, c), self.xef(c, a), self.xef(a, b));
        let (la, lb, lc) = (&self.ef[a], &self.ef[b], &self.ef[c]);
        let t = la.c.mul(x12).add(lb.c.mul(x20)).add(lc.c.mul(x01));
        let s = [a as u32, b as u32, c as u32];
        t.sign()
            .or_else(|| self.dd_td(&s).0.sign())
            .unwrap_or_else(|| self.exact_td(&s).0.sign())
    }

    /// The float filter of `cross(N_a, N_b)`, from the table for input lines and walls.
    fn xef(&self, a: usize, b: usize) -> Ef {
        let nb = self.base_lines();
        if a < nb && b < nb {
            let c = &self.xtab[a * nb + b];
            c.get().unwrap_or_else(|| {
                let x = cross(&self.ef[a], &self.ef[b]);
                c.set(Some(x));
                x
            })
        } else {
            cross(&self.ef[a], &self.ef[b])
        }
    }

    /// As [`EventKernel::triple`], with `Err(true)` when the lines meet at all times
    /// (`D = T = 0`) and `Err(false)` when never.
    pub(crate) fn triple_or_always(&self, a: usize, b: usize, c: usize) -> Result<Key, bool> {
        self.triple_impl(a, b, c, true)
    }

    fn triple_impl(&self, a: usize, b: usize, c: usize, need_t: bool) -> Result<Key, bool> {
        // In the caller's order: the sign of `D` (and `T`) depends on it.
        let s = [a as u32, b as u32, c as u32];
        // `time_of` on the float filter, with the cross products from the table.
        let (x12, x20, x01) = (self.xef(b, c), self.xef(c, a), self.xef(a, b));
        let (la, lb, lc) = (&self.ef[a], &self.ef[b], &self.ef[c]);
        let t = la.c.mul(x12).add(lb.c.mul(x20)).add(lc.c.mul(x01));
        let d = Num::neg(&la.wl.mul(x12).add(lb.wl.mul(x20)).add(lc.wl.mul(x01)));
        let exact = || {
            if let Some(r) = self.td_memo.borrow().get(&s) {
                if r.0 != Ordering::Equal || !need_t || r.1 != Ordering::Equal {
                    return *r;
                }
            }
            // `D = 0` without the radicals: two edges of the same direction and weight,
            // or all three parallel (then `D` is a multiple of a zero cross product).
            let [a, b, c] = s.map(|i| i as usize);
            let par = |i: usize, j: usize| i == j || self.turn(i, j) == Ordering::Equal;
            let same = |i: usize, j: usize| {
                i == j
                    || (par(i, j) && !self.antiparallel(i, j) && self.weights[i] == self.weights[j])
            };
            let d_zero =
                (par(a, b) && par(b, c) && par(a, c)) || same(a, b) || same(b, c) || same(a, c);
            let dsign = if d_zero {
                Ordering::Equal
            } else {
                self.exact_td(&s).1.sign()
            };
            // `T` matters only when `D = 0`, and only to edge events.
            let tsign = if dsign == Ordering::Equal && need_t {
                self.exact_td(&s).0.sign()
            } else {
                Ordering::Equal
            };
            let r = (dsign, tsign);
            self.td_memo.borrow_mut().insert(s, r);
            r
        };
        let dsign = match d.sign().or_else(|| self.dd_td(&s).1.sign()) {
            Some(x) => x,
            None => exact().0,
        };
        if dsign == Ordering::Equal {
            if !need_t {
                return Err(false);
            }
            let tsign = match t.sign().or_else(|| self.dd_td(&s).0.sign()) {
                Some(x) => x,
                None => exact().1,
            };
            return Err(tsign == Ordering::Equal);
        }
        // The time as a construction: `T / D` in f64, or in double-double when the f64
        // bounds say it lost digits (three nearly parallel lines).
        let loose = |x: &Ef| {
            !matches!(
                x.e.partial_cmp(&(1e-12 * x.v.abs())),
                Some(Ordering::Less | Ordering::Equal)
            )
        };
        let (approx, rounded) = if loose(&t) || loose(&d) {
            let (tt, dd) = self.dd_td(&s);
            let q = (tt.hi + tt.lo) / (dd.hi + dd.lo);
            (q, dd_quotient_err(&tt, &dd) <= QUOTIENT_REL * q.abs())
        } else {
            // Each operand within 1e-12 keeps the quotient within 2^-38 (3.6e-12).
            (t.v / d.v, true)
        };
        Ok(Key {
            def: KeyDef::Triple(s),
            t,
            d,
            dsign,
            approx,
            borrowed: false,
            rounded,
        })
    }

    fn dd_td(&self, s: &[u32; 3]) -> (Dd, Dd) {
        if let Some(r) = self.dd_memo.borrow().get(s) {
            return *r;
        }
        let r = time_of(s.map(|i| &self.dd[i as usize]));
        self.dd_memo.borrow_mut().insert(*s, r);
        r
    }

    /// The float point of an event, a construction: for a triple's own time, `D P / D`
    /// of its three lines; for a borrowed time, where lines `through` meet then. Evaluated
    /// in double-double where that is accurate to a relative `2^-38` (a solve in f64
    /// loses all digits where the lines are nearly parallel), else rounded from the exact
    /// values by bisection. `None` for a float time, without lines, or when the lines do
    /// not meet in one point.
    pub(crate) fn point_approx(
        &self,
        k: &Key,
        through: Option<(usize, usize)>,
    ) -> Option<[f64; 2]> {
        let KeyDef::Triple(s) = k.def else {
            return None;
        };
        let (xn, yn, w) = if k.borrowed {
            let (a, b) = through?;
            let (t, d) = self.dd_key(k);
            point_of_lines(&self.dd[a], &self.dd[b], &t, &d)
        } else {
            let (xn, yn) = point_of(s.map(|i| &self.dd[i as usize]));
            (xn, yn, self.dd_td(&s).1)
        };
        let value = |x: &Dd| x.hi + x.lo;
        let guess = [value(&xn) / value(&w), value(&yn) / value(&w)];
        let err = [dd_quotient_err(&xn, &w), dd_quotient_err(&yn, &w)];
        let scale = guess[0].abs().max(guess[1].abs());
        if err.iter().all(|e| *e <= QUOTIENT_REL * scale) {
            return Some(guess);
        }
        self.point_exact(k, s, through, guess, err)
    }

    /// [`Self::point_approx`] from the exact values.
    fn point_exact(
        &self,
        k: &Key,
        s: [u32; 3],
        through: Option<(usize, usize)>,
        guess: [f64; 2],
        err: [f64; 2],
    ) -> Option<[f64; 2]> {
        let memo_key = (s, through.filter(|_| k.borrowed));
        if let Some(p) = self.point_memo.borrow().get(&memo_key) {
            return *p;
        }
        let (xn, yn, w) = if k.borrowed {
            let (a, b) = through?;
            let (t, d) = self.exact_key(k);
            point_of_lines(&self.alg_line(a), &self.alg_line(b), &t, &d)
        } else {
            let l = s.map(|i| self.alg_line(i as usize));
            let (xn, yn) = point_of([&l[0], &l[1], &l[2]]);
            (xn, yn, self.exact_td(&s).1)
        };
        let wsign = w.sign();
        let cs = self.exact().cs;
        let p = (wsign != Ordering::Equal).then(|| {
            [
                round_ratio(&xn, &w, wsign, cs, guess[0], err[0]),
                round_ratio(&yn, &w, wsign, cs, guess[1], err[1]),
            ]
        });
        self.point_memo.borrow_mut().insert(memo_key, p);
        p
    }

    /// The key with its float time accurate to a relative `2^-38`: `T / D` as the filter
    /// or double-double gives it where their bounds allow, else rounded from the exact
    /// values by bisection (three nearly parallel lines). For the events that become
    /// nodes; the event scan keeps the cheaper approximation.
    pub(crate) fn refined(&self, k: Key) -> Key {
        let KeyDef::Triple(s) = k.def else {
            return k;
        };
        if k.borrowed || k.rounded {
            return k;
        }
        let (tt, dd) = self.dd_td(&s);
        let guess = (tt.hi + tt.lo) / (dd.hi + dd.lo);
        let err = dd_quotient_err(&tt, &dd);
        if err <= QUOTIENT_REL * guess.abs() {
            return Key {
                rounded: true,
                ..k.with_approx(guess)
            };
        }
        if let Some(t) = self.time_memo.borrow().get(&s) {
            return Key {
                rounded: true,
                ..k.with_approx(*t)
            };
        }
        let (t, d) = self.exact_td(&s);
        let x = self.exact();
        let r = round_ratio(&t, &d, k.dsign, x.cs - x.ws, guess, err);
        self.time_memo.borrow_mut().insert(s, r);
        Key {
            rounded: true,
            ..k.with_approx(r)
        }
    }

    fn dd_key(&self, k: &Key) -> (Dd, Dd) {
        match k.def {
            KeyDef::Triple(s) => self.dd_td(&s),
            _ => (Dd::exact(k.t.v), Dd::exact(k.d.v)),
        }
    }

    fn exact_td(&self, s: &[u32; 3]) -> (Alg<'_>, Alg<'_>) {
        let rads = &self.exact().rads;
        if let Some((t, d)) = self.alg_memo.borrow().get(s) {
            let wrap = |terms: &Terms| Alg {
                rads,
                terms: terms.clone(),
            };
            return (wrap(t), wrap(d));
        }
        let l = s.map(|i| self.alg_line(i as usize));
        let (t, d) = time_of([&l[0], &l[1], &l[2]]);
        self.alg_memo
            .borrow_mut()
            .insert(*s, (t.terms.clone(), d.terms.clone()));
        (t, d)
    }

    fn exact_key(&self, k: &Key) -> (Alg<'_>, Alg<'_>) {
        let one = Int::from_f64_scaled(1.0, 0);
        match k.def {
            KeyDef::Triple(s) => self.exact_td(&s),
            _ => {
                let r = &self.exact().rads;
                (Alg::int(r, Int::zero()), Alg::int(r, one))
            }
        }
    }

    /// Exact comparison of two event times. `Float` keys (and only they) compare by
    /// their float values.
    pub(crate) fn cmp(&self, a: &Key, b: &Key) -> Ordering {
        match (a.def, b.def) {
            (KeyDef::Float, _) | (_, KeyDef::Float) => return a.approx.total_cmp(&b.approx),
            (KeyDef::Zero, KeyDef::Zero) => return Ordering::Equal,
            (KeyDef::Triple(mut x), KeyDef::Triple(mut y)) => {
                x.sort_unstable();
                y.sort_unstable();
                if x == y {
                    return Ordering::Equal;
                }
            }
            _ => {}
        }
        let s = mul_sign(a.dsign, b.dsign);
        // sign(T_a / D_a - T_b / D_b) = sign(T_a D_b - T_b D_a) sign(D_a D_b).
        if let Some(v) = a.t.mul(b.d).sub(b.t.mul(a.d)).sign() {
            return mul_sign(v, s);
        }
        let ((ta, da), (tb, db)) = (self.dd_key(a), self.dd_key(b));
        if let Some(v) = ta.mul(&db).sub(&tb.mul(&da)).sign() {
            return mul_sign(v, s);
        }
        let sorted = |k: &Key| match k.def {
            KeyDef::Triple(mut x) => {
                x.sort_unstable();
                x
            }
            _ => [u32::MAX; 3],
        };
        let memo = (sorted(a), sorted(b));
        if let Some(r) = self.cmp_memo.borrow().get(&memo) {
            return *r;
        }
        let (ta, da) = self.exact_key(a);
        let (tb, db) = self.exact_key(b);
        let r = mul_sign(ta.mul(&db).sub(&tb.mul(&da)).sign(), s);
        let mut m = self.cmp_memo.borrow_mut();
        m.insert(memo, r);
        m.insert((memo.1, memo.0), r.reverse());
        r
    }

    /// [`EventKernel::cmp`] by the exact evaluation alone (the independent check of
    /// the filters in tests).
    #[cfg(test)]
    fn cmp_exact(&self, a: &Key, b: &Key) -> Ordering {
        let (ta, da) = self.exact_key(a);
        let (tb, db) = self.exact_key(b);
        mul_sign(
            ta.mul(&db).sub(&tb.mul(&da)).sign(),
            mul_sign(da.sign(), db.sign()),
        )
    }

    /// [`EventKernel::side`] by the exact evaluation alone.
    #[cfg(test)]
    fn side_exact(&self, k: &Key, f: usize) -> Ordering {
        let KeyDef::Triple(s) = k.def else { panic!() };
        let l = s.map(|i| self.alg_line(i as usize));
        let (_, d) = self.exact_td(&s);
        mul_sign(
            side_of([&l[0], &l[1], &l[2]], &self.alg_line(f)).sign(),
            d.sign(),
        )
    }

    /// Whether the event of a (not borrowed) triple key lies on the offset line of
    /// edge `f` at its time, exactly.
    pub(crate) fn on_line(&self, k: &Key, f: usize) -> Option<bool> {
        match k.def {
            KeyDef::Triple(_) if !k.borrowed => Some(self.side(k, f) == Ordering::Equal),
            _ => None,
        }
    }

    /// For a triple key, on which side of the offset line of edge `f` the event lies at
    /// its time: `Greater` ahead of it (inside), `Equal` on it.
    pub(crate) fn side(&self, k: &Key, f: usize) -> Ordering {
        let KeyDef::Triple(s) = k.def else {
            panic!("side() needs a triple key; this is a bug")
        };
        if s.contains(&(f as u32)) {
            return Ordering::Equal;
        }
        let v = side_of(
            [
                &self.ef[s[0] as usize],
                &self.ef[s[1] as usize],
                &self.ef[s[2] as usize],
            ],
            &self.ef[f],
        );
        let dd = || {
            let l = s.map(|i| &self.dd[i as usize]);
            side_of(l, &self.dd[f]).sign()
        };
        if let Some(sv) = v.sign().or_else(dd) {
            return mul_sign(sv, k.dsign);
        }
        let mut sorted = s;
        sorted.sort_unstable();
        if let Some(r) = self.side_memo.borrow().get(&(sorted, f as u32)) {
            return *r;
        }
        let l = s.map(|i| self.alg_line(i as usize));
        let r = mul_sign(
            side_of([&l[0], &l[1], &l[2]], &self.alg_line(f)).sign(),
            k.dsign,
        );
        self.side_memo.borrow_mut().insert((sorted, f as u32), r);
        r
    }
}

impl ExactData {
    fn new(pts: &[Point2], next: &[usize], weights: &[f64], walls: &[Wall]) -> ExactData {
        let cs = shift_of(pts.iter().flat_map(|p| [p.x, p.y]));
        let ws = shift_of(weights.iter().copied());
        let int = |v: f64, s: i32| Int::from_f64_scaled(v, s);
        let mut k = ExactData {
            cs,
            ws,
            nx: Vec::new(),
            ny: Vec::new(),
            c: Vec::new(),
            w: Vec::new(),
            len: Vec::new(),
            rads: Radicands::default(),
        };
        let mut seen: HashMap<Int, u32> = HashMap::new();
        for (i, p) in pts.iter().enumerate() {
            let q = pts[next[i]];
            // Exact integers.
            let (px, py) = (int(p.x, cs), int(p.y, cs));
            let dx = int(q.x, cs).sub(&px);
            let dy = int(q.y, cs).sub(&py);
            let nx = dy.clone().negated();
            let ny = dx.clone();
            let c = nx.mul(&px).add(&ny.mul(&py));
            let m = dx.mul(&dx).add(&dy.mul(&dy));
            let abs = |v: &Int| {
                if v.signum() == Ordering::Less {
                    v.clone().negated()
                } else {
                    v.clone()
                }
            };
            let len = if dx.is_zero() {
                Length::Int(abs(&dy))
            } else if dy.is_zero() {
                Length::Int(abs(&dx))
            } else {
                let (mv, me) = m.to_f64_bounded();
                let s = mv.sqrt().round();
                let square = (me == 0.0 || mv < 2f64.powi(100))
                    && s < 2f64.powi(52)
                    && int(s, 0).mul(&int(s, 0)) == m;
                if square {
                    Length::Int(int(s, 0))
                } else {
                    let next_id = k.rads.m.len() as u32;
                    let id = *seen.entry(m.clone()).or_insert(next_id);
                    if id == next_id {
                        let (v, e) = m.to_f64_bounded();
                        k.rads.root.push(ef_sqrt(Ef { v, e }));
                        k.rads.m.push(m);
                    }
                    Length::Root(id)
                }
            };
            k.nx.push(nx);
            k.ny.push(ny);
            k.c.push(c);
            k.w.push(int(weights[i], ws));
            k.len.push(len);
        }
        for w in walls {
            let p = pts[w.vertex];
            let (px, py) = (int(p.x, cs), int(p.y, cs));
            // N = -+D_edge, and D_edge = (ny, -nx) of the edge.
            let (mut nx, mut ny) = (k.ny[w.edge].clone(), k.nx[w.edge].clone().negated());
            if w.up {
                nx = nx.negated();
                ny = ny.negated();
            }
            let c = nx.mul(&px).add(&ny.mul(&py));
            k.nx.push(nx);
            k.ny.push(ny);
            k.c.push(c);
            k.w.push(Int::zero());
            k.len.push(Length::Int(int(1.0, 0)));
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(v: &[(f64, f64)]) -> (Vec<Point2>, Vec<usize>) {
        let pts: Vec<Point2> = v.iter().map(|&(x, y)| Point2::new(x, y)).collect();
        let n = pts.len();
        (pts, (0..n).map(|i| (i + 1) % n).collect())
    }

    #[test]
    fn radical_sign_by_elimination() {
        let mut rads = Radicands::default();
        for m in [2.0, 3.0, 8.0] {
            let m = Int::from_f64_scaled(m, 0);
            let (v, e) = m.to_f64_bounded();
            rads.root.push(ef_sqrt(Ef { v, e }));
            rads.m.push(m);
        }
        let i = |v: f64| Alg::int(&rads, Int::from_f64_scaled(v, 0));
        let r = |k: u32| Alg::root(&rads, k);
        // 2 sqrt 2 - sqrt 8 = 0, exactly, although the filter cannot see it.
        assert_eq!(i(2.0).mul(&r(0)).sub(&r(2)).sign(), Ordering::Equal);
        // sqrt 2 + sqrt 3 vs sqrt(5 + 2 sqrt 6) = sqrt 2 + sqrt 3: (sqrt2 + sqrt3)^2 = 5 + 2 sqrt 6.
        let s = r(0).add(&r(1));
        let sq = s.mul(&s);
        assert_eq!(
            sq.sub(&i(5.0)).sub(&i(2.0).mul(&r(0)).mul(&r(1))).sign(),
            Ordering::Equal
        );
        // 1351/780 > sqrt 3 by about 2.5e-7; 2 sqrt 2 > sqrt 8 - 1e-30 style ties.
        assert_eq!(
            i(1351.0).sub(&i(780.0).mul(&r(1))).sign(),
            Ordering::Greater
        );
        assert_eq!(i(1350.0).sub(&i(780.0).mul(&r(1))).sign(), Ordering::Less);
        // (3 - 2 sqrt 2)^30 = x - y sqrt 2 ~ 1e-23 with x, y ~ 1e22: a near-tie far below
        // the float resolution, decided exactly (and its conjugate product is 1).
        let (mut a, mut b) = (i(1.0), i(1.0));
        for _ in 0..30 {
            a = a.mul(&i(3.0).sub(&i(2.0).mul(&r(0))));
            b = b.mul(&i(3.0).add(&i(2.0).mul(&r(0))));
        }
        assert!(a.filtered().is_none());
        assert_eq!(a.sign(), Ordering::Greater);
        assert_eq!(a.neg().sign(), Ordering::Less);
        assert_eq!(a.mul(&b).sub(&i(1.0)).sign(), Ordering::Equal);
    }

    #[test]
    fn square_events_tie_exactly() {
        let (pts, next) = ring(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]);
        let k = EventKernel::new(&pts, &next, &[1.0; 4], &[]);
        let a = k.triple(3, 0, 1).unwrap();
        let b = k.triple(0, 1, 2).unwrap();
        assert_eq!(k.cmp(&a, &b), Ordering::Equal);
        assert!((a.approx - 1.0).abs() < 1e-15);
        assert_eq!(k.cmp(&Key::zero(), &a), Ordering::Less);
        // Opposite sides never meet at one time with the third.
        assert!(k.triple(0, 2, 0).is_none());
        // The centre is on every line at t = 1.
        for f in 0..4 {
            assert_eq!(k.side(&a, f), Ordering::Equal);
        }
    }

    #[test]
    fn rhombus_with_irrational_lengths_ties() {
        // All four sides have length sqrt 5 and distance 2 / sqrt 5 from the origin.
        let (pts, next) = ring(&[(2.0, 0.0), (0.0, 1.0), (-2.0, 0.0), (0.0, -1.0)]);
        let k = EventKernel::new(&pts, &next, &[1.0; 4], &[]);
        let a = k.triple(0, 1, 2).unwrap();
        let b = k.triple(1, 2, 3).unwrap();
        let c = k.triple(2, 3, 0).unwrap();
        assert_eq!(k.cmp(&a, &b), Ordering::Equal);
        assert_eq!(k.cmp(&b, &c), Ordering::Equal);
        assert!((a.approx - 2.0 / 5f64.sqrt()).abs() < 1e-15);
        // Opposite sides are parallel: every triple holds one such pair and its time is
        // when that pair's lines coincide. A weight 1 + 2^-40 on side 1 makes the pair
        // (1, 3) meet earlier, by about 1e-12, and leaves the pair (0, 2) alone.
        let k = EventKernel::new(&pts, &next, &[1.0, 1.0 + 2f64.powi(-40), 1.0, 1.0], &[]);
        let a = k.triple(0, 1, 2).unwrap();
        let c = k.triple(2, 3, 0).unwrap();
        let b = k.triple(1, 2, 3).unwrap();
        assert_eq!(k.cmp(&a, &c), Ordering::Equal);
        assert_eq!(k.cmp(&b, &a), Ordering::Less);
    }

    #[test]
    fn walls_through_two_lines_at_a_time() {
        // All four sides have irrational lengths sqrt 5; a weight off 1 on side 1 makes
        // the events of the triples (0, 1, 2) and (1, 2, 3) two different instants.
        let (pts, next) = ring(&[(2.0, 0.0), (0.0, 1.0), (-2.0, 0.0), (0.0, -1.0)]);
        let w = [1.0, 1.0 + 2f64.powi(-30), 1.0, 1.0];
        let mut k = EventKernel::new(&pts, &next, &w, &[]);
        let key = k.triple(0, 1, 2).unwrap();
        let other = k.triple(1, 2, 3).unwrap();
        // Through the triple's point, and through lines 0 and 1 at the triple's time
        // (the same point), and at the time of another triple (borrowed: elsewhere).
        let wt = k.add_wall_at(&key, 0, true);
        let wl = k.add_wall_lines(0, 1, &key, 0, true);
        let wb = k.add_wall_lines(0, 1, &other.borrowed_at(other.approx), 0, true);
        assert_eq!(k.turn(wt, wl), Ordering::Equal);
        assert!(!k.antiparallel(wt, wl));
        for g in [wt, wl] {
            assert_eq!(k.side(&key, g), Ordering::Equal);
            assert_eq!(k.side_exact(&key, g), Ordering::Equal);
        }
        // Lines 0 and 1 cross the wall through their point at `other`'s time then.
        let at = k.triple(0, 1, wb).unwrap();
        assert_eq!(k.cmp(&at, &other), Ordering::Equal);
        assert_eq!(k.cmp_exact(&at, &other), Ordering::Equal);
        assert_ne!(k.cmp(&at, &key), Ordering::Equal);
        // At time zero: the wall through input vertex 1, perpendicular to edge 0.
        let w0 = k.add_wall_lines(0, 1, &Key::zero(), 0, false);
        let at = k.triple(0, 1, w0).unwrap();
        assert_eq!(k.cmp(&at, &Key::zero()), Ordering::Equal);
        assert_eq!(k.turn(w0, wt), Ordering::Equal);
        assert!(k.antiparallel(w0, wt));
        // A wall through a point on another such wall, again (nested definitions), and
        // the same kernel rebuilt from the definitions decides the same.
        let key2 = k.triple(wb, 2, 3).unwrap();
        let wn = k.add_wall_lines(wb, 2, &key2, 2, true);
        assert_eq!(k.side(&key2, wn), Ordering::Equal);
        assert_eq!(k.side_exact(&key2, wn), Ordering::Equal);
        let mut k2 = EventKernel::new(&pts, &next, &w, &[]);
        for d in k.derived_walls() {
            k2.add_derived(d);
        }
        for f in 0..k.ef.len() {
            assert_eq!(k.side(&key2, f), k2.side_exact(&key2, f));
            assert_eq!(k.side(&key, f), k2.side_exact(&key, f));
        }
    }

    #[test]
    fn exact_quotients_round_to_the_nearest_float() {
        let int = |v: f64| Int::from_f64_scaled(v, 0);
        let rads = Radicands {
            m: vec![int(2.0)],
            root: vec![ef_sqrt(Ef::exact(2.0))],
        };
        let (one, three) = (Alg::int(&rads, int(1.0)), Alg::int(&rads, int(3.0)));
        let neg_three = Alg::int(&rads, int(-3.0));
        let root2 = Alg::root(&rads, 0);
        let (gt, lt) = (Ordering::Greater, Ordering::Less);
        // Good, bad and useless brackets all end at the nearest float.
        for (guess, err) in [
            (0.3333, 1e-3),
            (0.5, 1e-3),
            (f64::NAN, 1.0),
            (0.0, f64::INFINITY),
        ] {
            assert_eq!(round_ratio(&one, &three, gt, 0, guess, err), 1.0 / 3.0);
        }
        assert_eq!(round_ratio(&one, &neg_three, lt, 0, 0.0, 1.0), -1.0 / 3.0);
        // The value is `num / den 2^-k`.
        assert_eq!(round_ratio(&one, &three, gt, 2, 1.0, 1.0), 1.0 / 12.0);
        assert_eq!(round_ratio(&one, &three, gt, -3, 1.0, 1.0), 8.0 / 3.0);
        assert_eq!(
            round_ratio(&root2, &one, gt, 0, 1.0, 1.0),
            std::f64::consts::SQRT_2
        );
        assert_eq!(round_ratio(&three, &three, gt, 0, 7.0, 1.0), 1.0);
        // Ranks are monotone across zero and the extremes.
        let xs = [
            -f64::MAX,
            -1.0,
            -f64::MIN_POSITIVE,
            -0.0,
            5e-324,
            1.0,
            f64::MAX,
        ];
        for w in xs.windows(2) {
            assert!(float_rank(w[0]) < float_rank(w[1]));
            assert_eq!(float_of_rank(float_rank(w[1])), w[1]);
        }
    }

    #[test]
    fn tiny_time_differences_are_decided() {
        // Two triangles whose incircle radii differ far below the float resolution of
        // their T / D: the filter declines and the exact path decides.
        let (pts, next) = ring(&[(0.0, 0.0), (3.0, 0.0), (0.0, 4.0)]);
        let k = EventKernel::new(&pts, &next, &[1.0; 3], &[]);
        let t = k.triple(0, 1, 2).unwrap();
        assert!((t.approx - 1.0).abs() < 1e-15);
        let eps = 2f64.powi(-50);
        let (pts2, _) = ring(&[(0.0, 0.0), (3.0, 0.0), (0.0, 4.0 + eps)]);
        let mut all = pts.clone();
        all.extend(pts2);
        let next2: Vec<usize> = (0..6)
            .map(|i| if i % 3 == 2 { i - 2 } else { i + 1 })
            .collect();
        let k = EventKernel::new(&all, &next2, &[1.0; 6], &[]);
        let a = k.triple(0, 1, 2).unwrap();
        let b = k.triple(3, 4, 5).unwrap();
        assert_eq!(k.cmp(&a, &b), Ordering::Less);
        assert_eq!(k.cmp(&b, &a), Ordering::Greater);
        assert_eq!(k.cmp(&a, &a), Ordering::Equal);
    }

    #[test]
    fn filters_agree_with_the_exact_signs() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(17);
        let mut decided_late = 0;
        for trial in 0..24 {
            // Rounded regular polygons (near-ties at the ulp level), some with random
            // weights, and random star-shaped rings.
            let n = rng.gen_range(3..24);
            let pts: Vec<Point2> = (0..n)
                .map(|i| {
                    let a = 0.1 * trial as f64 + i as f64 * std::f64::consts::TAU / n as f64;
                    let r = if trial % 4 == 3 {
                        rng.gen_range(0.5..1.0)
                    } else {
                        5.0
                    };
                    Point2::new(1e3 + r * a.cos(), -3.0 + r * a.sin())
                })
                .collect();
            let next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
            let w: Vec<f64> = (0..n)
                .map(|_| {
                    if trial % 4 == 2 {
                        rng.gen_range(0.5..2.0)
                    } else {
                        1.0
                    }
                })
                .collect();
            let k = EventKernel::new(&pts, &next, &w, &[]);
            let mut keys = Vec::new();
            for _ in 0..30 {
                let (a, b, c) = (
                    rng.gen_range(0..n),
                    rng.gen_range(0..n),
                    rng.gen_range(0..n),
                );
                if let Some(key) = k.triple(a, b, c) {
                    keys.push(key);
                }
            }
            for e in 0..n {
                if let Some(key) = k.triple((e + n - 1) % n, e, (e + 1) % n) {
                    keys.push(key);
                }
            }
            for a in &keys {
                for b in &keys {
                    let exact = k.cmp_exact(a, b);
                    assert_eq!(k.cmp(a, b), exact, "trial {trial}");
                    if a.t.mul(b.d).sub(b.t.mul(a.d)).sign().is_none() {
                        decided_late += 1;
                    }
                }
                for f in 0..n {
                    assert_eq!(k.side(a, f), k.side_exact(a, f), "trial {trial}");
                }
            }
        }
        assert!(
            decided_late > 1000,
            "the near-tie paths were exercised: {decided_late}"
        );
    }
}
