//! The rotation chain, generic over the lane type, with the variants under test.
use crate::lanes::Lane;

pub type Mat<T> = [[T; 4]; 3];
pub const TOL2: f64 = (4.0 * f64::EPSILON) * (4.0 * f64::EPSILON);
/// matrices per pool (a multiple of 2 and 4); small enough to stay in L1/L2
pub const POOL: usize = 32;

/// Newton step forms: 0 = y*(1.5 - (hx*y)*y) (no FMA, 4 ops),
/// 1 = t=hx*y; e=fma(-t,y,0.5); y=fma(y,e,y) (3 ops), 2 = y + y*(0.5 - (hx*y)*y) (no FMA, 5 ops)
#[inline(always)]
pub fn nr_step<T: Lane, const FORM: u8>(hx: T, y: T) -> T {
    match FORM {
        0 => y * (T::splat(1.5) - (hx * y) * y),
        1 => {
            let t = hx * y;
            let e = (-t).fma(y, T::splat(0.5));
            y.fma(e, y)
        }
        _ => y + y * (T::splat(0.5) - (hx * y) * y),
    }
}

/// Deterministic 1/sqrt(x): magic-constant seed and NS Newton steps (IEEE basic ops [+FMA] only).
#[inline(always)]
pub fn rsqrt_nr<T: Lane, const FORM: u8, const NS: usize>(x: T) -> T {
    let hx = T::splat(0.5) * x;
    let mut y = x.seed();
    for _ in 0..NS {
        y = nr_step::<T, FORM>(hx, y);
    }
    y
}

/// As `rsqrt_nr` with FORM 1 (FMA), plus a guard for subnormal x (x < 2^-1022): such x are
/// scaled by 2^108 (exact) before the seed and the result by 2^54 after (exact), so they get the
/// same accuracy as normal x. Costs 1 compare, 2 multiplies, 2 selects.
#[inline(always)]
pub fn rsqrt_nr_guarded<T: Lane, const NS: usize>(x: T) -> T {
    let small = x.lt(T::splat(f64::MIN_POSITIVE));
    let xs = T::sel(small, x * T::splat(2f64.powi(108)), x);
    let y = rsqrt_nr::<T, 1, NS>(xs);
    T::sel(small, y * T::splat(2f64.powi(54)), y)
}

/// vrsqrt14pd + 2 FMA Newton steps (information only; not reproducible across paths)
#[inline(always)]
pub fn rsqrt14_nr<T: Lane>(x: T) -> T {
    let hx = T::splat(0.5) * x;
    let mut y = x.rsqrt14();
    for _ in 0..2 {
        y = nr_step::<T, 1>(hx, y);
    }
    y
}

#[inline(always)]
fn dot<T: Lane>(a: &[T; 4], b: &[T; 4], f: bool) -> T {
    let mut s = a[0] * b[0];
    for k in 1..4 {
        s = if f { a[k].fma(b[k], s) } else { s + a[k] * b[k] };
    }
    s
}

/// Variants: 0 = (a) sqrt, sqrt, div;  1 = (b) rsqrt NR no FMA;  2 = (c) rsqrt NR with FMA everywhere;
/// 3 = (d) rsqrt14 + 2 NR, FMA everywhere;  4 = (a') sqrt, sqrt, div with FMA in dots/updates;
/// 5 = (e) hybrid: r = sqrt (hardware, exact), k = rsqrt NR with FMA, FMA everywhere;
/// 6 = (c) with the subnormal guard on both rsqrt; 7 = (e) with the subnormal guard on k.
pub const fn uses_fma(v: u8) -> bool {
    matches!(v, 2 | 3 | 4 | 5 | 6 | 7)
}

#[inline(always)]
pub fn rotate<T: Lane, const V: u8, const NS: usize, const U: bool>(a: &mut Mat<T>, u: &mut [[T; 3]; 3], p: usize, q: usize, tol2: T) {
    let f = uses_fma(V);
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let alpha = dot(&a[p], &a[p], f);
    let beta = dot(&a[q], &a[q], f);
    let gamma = dot(&a[p], &a[q], f);
    let rot = (tol2 * alpha * beta).lt(gamma * gamma);
    let d = beta - alpha;
    let tg = gamma + gamma;
    let x1 = if f { d.fma(d, tg * tg) } else { d * d + tg * tg };
    let r = match V {
        0 | 4 | 5 | 7 => x1.sqrt(),
        6 => x1 * rsqrt_nr_guarded::<T, NS>(x1),
        1 => x1 * rsqrt_nr::<T, 0, NS>(x1),
        2 => x1 * rsqrt_nr::<T, 1, NS>(x1),
        _ => x1 * rsqrt14_nr(x1),
    };
    let m = d.abs() + r;
    let x2 = (r + r) * m;
    let k = match V {
        0 | 4 => one / x2.sqrt(),
        1 => rsqrt_nr::<T, 0, NS>(x2),
        2 | 5 => rsqrt_nr::<T, 1, NS>(x2),
        6 | 7 => rsqrt_nr_guarded::<T, NS>(x2),
        _ => rsqrt14_nr(x2),
    };
    let c = m * k;
    let s = T::sel(zero.le(d), tg, -tg) * k;
    let (ap, aq) = (a[p], a[q]);
    for i in 0..4 {
        let (np, nq) = if f {
            (c.fma(ap[i], -(s * aq[i])), s.fma(ap[i], c * aq[i]))
        } else {
            (c * ap[i] - s * aq[i], s * ap[i] + c * aq[i])
        };
        a[p][i] = T::sel(rot, np, ap[i]);
        a[q][i] = T::sel(rot, nq, aq[i]);
    }
    if U {
        // the kernel's VECTORS=true: accumulate the rotations into u
        for row in u.iter_mut() {
            let (up, uq) = (row[p], row[q]);
            let (np, nq) = if f { (c.fma(up, -(s * uq)), s.fma(up, c * uq)) } else { (c * up - s * uq, s * up + c * uq) };
            row[p] = T::sel(rot, np, up);
            row[q] = T::sel(rot, nq, uq);
        }
    }
}

#[inline(always)]
fn load_mat<T: Lane>(s: &[f64]) -> Mat<T> {
    let w = T::W;
    std::array::from_fn(|r| std::array::from_fn(|c| T::load(&s[(r * 4 + c) * w..])))
}
#[inline(always)]
fn store_mat<T: Lane>(m: &Mat<T>, s: &mut [f64]) {
    let w = T::W;
    for r in 0..3 {
        for c in 0..4 {
            m[r][c].store(&mut s[(r * 4 + c) * w..]);
        }
    }
}

/// `iters` times: load NM matrices from the pool, 4 cyclic sweeps (0,1),(0,2),(1,2) on all
/// NM interleaved, store to `sink`.
#[inline(always)]
pub fn run<T: Lane, const V: u8, const NS: usize, const NM: usize, const U: bool>(pool: &[f64], iters: usize, sink: &mut [f64], sweeps: usize) {
    let tol2 = T::splat(TOL2);
    let msz = 12 * T::W;
    assert!(pool.len() == sink.len() && pool.len() % (msz * NM) == 0);
    let nblocks = pool.len() / (msz * NM);
    for it in 0..iters {
        let b = (it % nblocks) * NM;
        let mut ms: [Mat<T>; NM] = std::array::from_fn(|j| load_mat::<T>(&pool[(b + j) * msz..]));
        let (o, z) = (T::splat(1.0), T::splat(0.0));
        let mut us: [[[T; 3]; 3]; NM] = [[[o, z, z], [z, o, z], [z, z, o]]; NM];
        for _ in 0..sweeps {
            for j in 0..NM {
                rotate::<T, V, NS, U>(&mut ms[j], &mut us[j], 0, 1, tol2);
            }
            for j in 0..NM {
                rotate::<T, V, NS, U>(&mut ms[j], &mut us[j], 0, 2, tol2);
            }
            for j in 0..NM {
                rotate::<T, V, NS, U>(&mut ms[j], &mut us[j], 1, 2, tol2);
            }
        }
        for j in 0..NM {
            store_mat(&ms[j], &mut sink[(b + j) * msz..]);
        }
        if U {
            std::hint::black_box(&mut us);
        }
        std::hint::black_box(&mut *sink);
    }
}

/// rsqrt of a batch (for accuracy and cross-path checks). MODE: 0..=2 = NR form, 9 = 1/sqrt(x) (current), 8 = sqrt (current r)
#[inline(always)]
pub fn batch<T: Lane, const MODE: u8, const NS: usize>(xs: &[f64], out: &mut [f64]) {
    let w = T::W;
    for (x, o) in xs.chunks_exact(w).zip(out.chunks_exact_mut(w)) {
        let x = T::load(x);
        let y = match MODE {
            0 => rsqrt_nr::<T, 0, NS>(x),
            1 => rsqrt_nr::<T, 1, NS>(x),
            2 => rsqrt_nr::<T, 2, NS>(x),
            3 => rsqrt_nr_guarded::<T, NS>(x),
            7 => rsqrt14_nr(x),
            8 => x.sqrt(),
            _ => T::splat(1.0) / x.sqrt(),
        };
        y.store(o);
    }
}
