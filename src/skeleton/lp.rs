//! Seidel's randomized incremental linear program, specialised to the Chebyshev centre:
//! maximise `r` subject to `u_i . x - b_i >= r` for unit normals `u_i`, with `x` in a box
//! and `r <= r_max`. The box and the radius cap make every sub-problem bounded, so no
//! unboundedness case exists. Expected time is linear in the number of lines.
//!
//! This is a float construction: it finds a centre, and the caller certifies the disc
//! with exact arithmetic (see `mic.rs`).

/// The half-plane `u . x - b >= r`, `u` a unit vector (the disc of radius `r` centred
/// at `x` lies on the positive side of the line `u . x = b`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Line {
    pub(crate) u: [f64; 2],
    pub(crate) b: f64,
}

/// The search box and radius cap of one problem.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    pub(crate) lo: [f64; 2],
    pub(crate) hi: [f64; 2],
    pub(crate) r_max: f64,
}

/// A 2D half-plane `g . x <= d` of the sub-problem on one constraint plane.
#[derive(Clone, Copy, Debug)]
struct Half {
    g: [f64; 2],
    d: f64,
}

#[inline]
fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// A deterministic shuffle (fixed seed): Seidel's expected bound needs a random order,
/// byte-identical output needs a reproducible one.
pub(crate) fn shuffled(n: usize, order: &mut Vec<usize>) {
    order.clear();
    order.extend(0..n);
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15 ^ n as u64;
    for i in (1..n).rev() {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        let j = (s % (i as u64 + 1)) as usize;
        order.swap(i, j);
    }
}

/// Maximises `r`; returns `(x, r)`. `order` is the processing order of `lines`.
pub(crate) fn chebyshev(
    lines: &[Line],
    order: &[usize],
    bounds: &Bounds,
    scratch: &mut Vec<[f64; 3]>,
) -> ([f64; 2], f64) {
    let mid = [
        0.5 * (bounds.lo[0] + bounds.hi[0]),
        0.5 * (bounds.lo[1] + bounds.hi[1]),
    ];
    let mut x = mid;
    let mut r = bounds.r_max;
    for (pos, &k) in order.iter().enumerate() {
        let lk = lines[k];
        if dot(lk.u, x) - lk.b >= r {
            continue;
        }
        // The new optimum touches line k: r = u_k . x - b_k. Every earlier constraint i
        // becomes (u_k - u_i) . x <= b_k - b_i (x on line k's side of their bisector).
        scratch.clear();
        scratch.push([lk.u[0], lk.u[1], bounds.r_max + lk.b]);
        for &i in &order[..pos] {
            let li = lines[i];
            scratch.push([lk.u[0] - li.u[0], lk.u[1] - li.u[1], lk.b - li.b]);
        }
        x = plane_lp(lk.u, scratch, bounds, mid);
        r = dot(lk.u, x) - lk.b;
    }
    (x, r)
}

/// Maximise `c . x` over the box and the half-planes `h`.
fn plane_lp(c: [f64; 2], h: &[[f64; 3]], bounds: &Bounds, mid: [f64; 2]) -> [f64; 2] {
    let pick = |ci: f64, axis: usize| {
        if ci > 0.0 {
            bounds.hi[axis]
        } else if ci < 0.0 {
            bounds.lo[axis]
        } else {
            mid[axis]
        }
    };
    let mut x = [pick(c[0], 0), pick(c[1], 1)];
    for j in 0..h.len() {
        let hj = Half {
            g: [h[j][0], h[j][1]],
            d: h[j][2],
        };
        if dot(hj.g, x) <= hj.d {
            continue;
        }
        x = line_lp(c, hj, &h[..j], bounds, x);
    }
    x
}

/// Maximise `c . x` on the line `g . x = d` within the box and the half-planes `h`.
fn line_lp(c: [f64; 2], line: Half, h: &[[f64; 3]], bounds: &Bounds, keep: [f64; 2]) -> [f64; 2] {
    let n2 = dot(line.g, line.g);
    if n2 == 0.0 {
        // 0 . x <= d: a constraint with no line (two identical input lines).
        return keep;
    }
    let p0 = [line.g[0] * line.d / n2, line.g[1] * line.d / n2];
    let dir = [-line.g[1], line.g[0]];
    let mut lo = f64::NEG_INFINITY;
    let mut hi = f64::INFINITY;
    for axis in 0..2 {
        if dir[axis] != 0.0 {
            let a = (bounds.lo[axis] - p0[axis]) / dir[axis];
            let b = (bounds.hi[axis] - p0[axis]) / dir[axis];
            lo = lo.max(a.min(b));
            hi = hi.min(a.max(b));
        }
    }
    for hi_row in h {
        let g = [hi_row[0], hi_row[1]];
        let den = dot(g, dir);
        let num = hi_row[2] - dot(g, p0);
        if den > 0.0 {
            hi = hi.min(num / den);
        } else if den < 0.0 {
            lo = lo.max(num / den);
        }
    }
    let slope = dot(c, dir);
    let t = if lo > hi {
        // Empty only through rounding (the exact sub-problem is feasible): split the gap.
        0.5 * (lo + hi)
    } else if slope > 0.0 {
        hi
    } else if slope < 0.0 {
        lo
    } else {
        0.5 * (lo + hi)
    };
    [p0[0] + t * dir[0], p0[1] + t * dir[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_square() {
        let lines = [
            Line {
                u: [0.0, 1.0],
                b: 0.0,
            },
            Line {
                u: [-1.0, 0.0],
                b: -1.0,
            },
            Line {
                u: [0.0, -1.0],
                b: -1.0,
            },
            Line {
                u: [1.0, 0.0],
                b: 0.0,
            },
        ];
        let mut order = Vec::new();
        shuffled(4, &mut order);
        let bounds = Bounds {
            lo: [0.0, 0.0],
            hi: [1.0, 1.0],
            r_max: 2.0,
        };
        let (x, r) = chebyshev(&lines, &order, &bounds, &mut Vec::new());
        assert!((r - 0.5).abs() < 1e-15, "{r}");
        assert!((x[0] - 0.5).abs() < 1e-15 && (x[1] - 0.5).abs() < 1e-15);
    }
}
