//! Deterministic rsqrt vs sqrt/div in the Jacobi rotation chain: accuracy, cross-path bits, speed.
//! `cargo run --release` (optionally `-- quick` for a short run, `-- acc` accuracy only, `-- bench` speed only).
mod kernel;
mod lanes;
use kernel::*;
use lanes::*;
use std::time::Instant;

// ----------------------------------------------------------------- path wrappers
type RunFn = unsafe fn(&[f64], usize, &mut [f64], usize);
type BatchFn = unsafe fn(&[f64], &mut [f64]);

#[inline(never)]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,fma")]
unsafe fn run512<const V: u8, const NS: usize, const NM: usize>(p: &[f64], it: usize, s: &mut [f64], sw: usize) {
    run::<F8, V, NS, NM, false>(p, it, s, sw)
}
#[inline(never)]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,fma")]
unsafe fn run512u<const V: u8, const NS: usize, const NM: usize>(p: &[f64], it: usize, s: &mut [f64], sw: usize) {
    run::<F8, V, NS, NM, true>(p, it, s, sw)
}
#[inline(never)]
#[target_feature(enable = "avx2,fma")]
unsafe fn run256<const V: u8, const NS: usize, const NM: usize>(p: &[f64], it: usize, s: &mut [f64], sw: usize) {
    run::<F4, V, NS, NM, false>(p, it, s, sw)
}
#[inline(never)]
#[target_feature(enable = "avx2,fma")]
unsafe fn run256u<const V: u8, const NS: usize, const NM: usize>(p: &[f64], it: usize, s: &mut [f64], sw: usize) {
    run::<F4, V, NS, NM, true>(p, it, s, sw)
}
/// portable: no extra target features (baseline x86-64 / SSE2); FMA = f64::mul_add = libm call
#[inline(never)]
unsafe fn runp<const V: u8, const NS: usize, const NM: usize>(p: &[f64], it: usize, s: &mut [f64], sw: usize) {
    run::<P4, V, NS, NM, false>(p, it, s, sw)
}
#[inline(never)]

unsafe fn runpu<const V: u8, const NS: usize, const NM: usize>(p: &[f64], it: usize, s: &mut [f64], sw: usize) {
    run::<P4, V, NS, NM, true>(p, it, s, sw)
}
#[inline(never)]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,fma")]
unsafe fn batch512<const M: u8, const NS: usize>(x: &[f64], o: &mut [f64]) {
    batch::<F8, M, NS>(x, o)
}
#[inline(never)]
#[target_feature(enable = "avx2,fma")]
unsafe fn batch256<const M: u8, const NS: usize>(x: &[f64], o: &mut [f64]) {
    batch::<F4, M, NS>(x, o)
}
#[inline(never)]
unsafe fn batchp<const M: u8, const NS: usize>(x: &[f64], o: &mut [f64]) {
    batch::<P4, M, NS>(x, o)
}

// ----------------------------------------------------------------- helpers
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

fn ulp(y: f64) -> f64 {
    let e = ((y.abs().to_bits() >> 52) & 0x7ff) as i32;
    if e == 0 { f64::from_bits(1) } else { 2f64.powi(e - 1023 - 52) }
}

/// |y - x^{-1/2}| in ulps of the exact value, evaluated in double-double (FMA exact products).
#[target_feature(enable = "fma")]
unsafe fn rsqrt_err(x: f64, y: f64) -> f64 {
    let yy = y * y;
    let yy_lo = y.mul_add(y, -yy);
    let p = x * yy;
    let p_lo = x.mul_add(yy, -p);
    let e = (p - 1.0) + (p_lo + x * yy_lo); // x*y^2 - 1
    let err = y * (0.5 * e - 0.375 * e * e); // y - y*  (y = y* sqrt(1+e))
    err.abs() / ulp(y - err)
}
/// |r - sqrt(x)| in ulps of the exact value.
#[target_feature(enable = "fma")]
unsafe fn sqrt_err(x: f64, r: f64) -> f64 {
    let rr = r * r;
    let rr_lo = r.mul_add(r, -rr);
    let e = ((rr - x) + rr_lo) / x; // r^2/x - 1
    let err = r * (0.5 * e - 0.125 * e * e);
    err.abs() / ulp(r - err)
}

fn layout(poses: &[[f64; 12]], w: usize) -> Vec<f64> {
    let slots = poses.len() / w;
    let mut v = vec![0.0; slots * 12 * w];
    for s in 0..slots {
        for e in 0..12 {
            for l in 0..w {
                v[(s * 12 + e) * w + l] = poses[s * w + l][e];
            }
        }
    }
    v
}
fn unlayout(v: &[f64], w: usize) -> Vec<[f64; 12]> {
    let slots = v.len() / (12 * w);
    let mut p = vec![[0.0; 12]; slots * w];
    for s in 0..slots {
        for e in 0..12 {
            for l in 0..w {
                p[s * w + l][e] = v[(s * 12 + e) * w + l];
            }
        }
    }
    p
}
fn random_poses(rng: &mut Rng, n: usize) -> Vec<[f64; 12]> {
    (0..n).map(|_| std::array::from_fn(|_| 2.0 * rng.unit() - 1.0)).collect()
}

// ----------------------------------------------------------------- accuracy
fn accuracy(n: usize) {
    let mut rng = Rng(12345);
    // log-uniform over [2^-996, 2^996] ~ [1.5e-300, 6.7e299], random 52-bit mantissa
    let xs: Vec<f64> = (0..n)
        .map(|_| {
            let e = (rng.next() % 1993) as i64 - 996;
            let m = rng.next() >> 12;
            f64::from_bits((((e + 1023) as u64) << 52) | m)
        })
        .collect();
    let mut out = vec![0.0; n];
    let mut o2 = vec![0.0; n];
    let mut o3 = vec![0.0; n];
    let mut cur = vec![0.0; n];
    unsafe { batch512::<9, 0>(&xs, &mut cur) };
    let modes: Vec<(&str, bool, BatchFn, BatchFn, BatchFn)> = vec![
        ("1/x.sqrt() (current k)", false, batch512::<9, 0>, batch256::<9, 0>, batchp::<9, 0>),
        ("NR form0 no-FMA y*(1.5-hx*y*y), 3 steps", true, batch512::<0, 3>, batch256::<0, 3>, batchp::<0, 3>),
        ("NR form0 no-FMA y*(1.5-hx*y*y), 4 steps", true, batch512::<0, 4>, batch256::<0, 4>, batchp::<0, 4>),
        ("NR form0 no-FMA y*(1.5-hx*y*y), 5 steps", true, batch512::<0, 5>, batch256::<0, 5>, batchp::<0, 5>),
        ("NR form2 no-FMA y+y*(0.5-hx*y*y), 4 steps", true, batch512::<2, 4>, batch256::<2, 4>, batchp::<2, 4>),
        ("NR form1 FMA y=fma(y,fma(-hx*y,y,.5),y), 3 steps", true, batch512::<1, 3>, batch256::<1, 3>, batchp::<1, 3>),
        ("NR form1 FMA, 4 steps", true, batch512::<1, 4>, batch256::<1, 4>, batchp::<1, 4>),
        ("NR form1 FMA, 4 steps + subnormal guard", true, batch512::<3, 4>, batch256::<3, 4>, batchp::<3, 4>),
        ("NR form1 FMA, 5 steps", true, batch512::<1, 5>, batch256::<1, 5>, batchp::<1, 5>),
        ("vrsqrt14pd + 2 FMA NR (AVX-512 only)", false, batch512::<7, 0>, batch512::<7, 0>, batch512::<7, 0>),
    ];
    println!("\n## Accuracy of 1/sqrt(x), {} log-uniform x in [1.5e-300, 6.7e299]\n", n);
    println!("| method | max ulp | mean ulp | % within 0.5 ulp (correctly rounded) | % bitwise == 1/x.sqrt() | max ulp of r = x*y vs sqrt(x) | % r == x.sqrt() | mismatches AVX-512/AVX2/portable |");
    println!("|---|---|---|---|---|---|---|---|");
    for (name, det, f8, f4, fp) in modes {
        let t = Instant::now();
        unsafe { f8(&xs, &mut out) };
        let mism = if det {
            unsafe {
                f4(&xs, &mut o2);
                fp(&xs, &mut o3)
            };
            let m = (0..n).filter(|&i| out[i].to_bits() != o2[i].to_bits() || out[i].to_bits() != o3[i].to_bits()).count();
            format!("{m}")
        } else if name.starts_with("1/x") {
            unsafe {
                f4(&xs, &mut o2);
                fp(&xs, &mut o3)
            };
            let m = (0..n).filter(|&i| out[i].to_bits() != o2[i].to_bits() || out[i].to_bits() != o3[i].to_bits()).count();
            format!("{m}")
        } else {
            "n/a".into()
        };
        let (mut mx, mut sum, mut cr, mut same, mut rmx, mut rsame) = (0f64, 0f64, 0usize, 0usize, 0f64, 0usize);
        for i in 0..n {
            let e = unsafe { rsqrt_err(xs[i], out[i]) };
            mx = mx.max(e);
            sum += e;
            cr += (e < 0.5) as usize;
            same += (out[i].to_bits() == cur[i].to_bits()) as usize;
            let r = xs[i] * out[i];
            let re = unsafe { sqrt_err(xs[i], r) };
            rmx = rmx.max(re);
            rsame += (r == xs[i].sqrt()) as usize;
        }
        let pct = |c: usize| 100.0 * c as f64 / n as f64;
        println!(
            "| {name} | {mx:.3} | {:.3} | {:.2} | {:.2} | {rmx:.3} | {:.2} | {mism} |",
            sum / n as f64,
            pct(cr),
            pct(same),
            pct(rsame)
        );
        eprintln!("  ({name}: {:.1}s)", t.elapsed().as_secs_f64());
    }
    // seed accuracy alone
    let mut mx = 0f64;
    for &x in xs.iter().take(n.min(2_000_000)) {
        let y0 = f64::from_bits(MAGIC - (x.to_bits() >> 1));
        let t = 1.0 / x.sqrt();
        mx = mx.max(((y0 - t) / t).abs());
    }
    println!("\nSeed `from_bits(0x5FE6EB50C7B537A9 - (bits>>1))` alone: max relative error {mx:.4e}.");

    // edge cases
    let edges: Vec<(&str, f64)> = vec![
        ("+0", 0.0),
        ("-0", -0.0),
        ("min subnormal 4.9e-324", f64::from_bits(1)),
        ("subnormal 1e-310", 1e-310),
        ("subnormal 2.2e-308 - ulp (max subnormal)", f64::from_bits(0x000F_FFFF_FFFF_FFFF)),
        ("MIN_POSITIVE 2.2e-308", f64::MIN_POSITIVE),
        ("1e-300", 1e-300),
        ("2^-400", 2f64.powi(-400)),
        ("1", 1.0),
        ("2", 2.0),
        ("4", 4.0),
        ("1e300", 1e300),
        ("MAX 1.8e308", f64::MAX),
        ("+inf", f64::INFINITY),
        ("NaN", f64::NAN),
        ("-1", -1.0),
    ];
    println!("\n## Edge cases (identical on all three paths: {})\n", {
        let xs: Vec<f64> = edges.iter().map(|e| e.1).chain(std::iter::repeat(1.0)).take(16).collect();
        let mut a = vec![0.0; 16];
        let mut b = vec![0.0; 16];
        let mut c = vec![0.0; 16];
        let mut ok = true;
        unsafe {
            for (f8, f4, fp) in [
                (batch512::<0, 4> as BatchFn, batch256::<0, 4> as BatchFn, batchp::<0, 4> as BatchFn),
                (batch512::<1, 4>, batch256::<1, 4>, batchp::<1, 4>),
                (batch512::<3, 4>, batch256::<3, 4>, batchp::<3, 4>),
            ] {
                f8(&xs, &mut a);
                f4(&xs, &mut b);
                fp(&xs, &mut c);
                ok &= (0..16).all(|i| a[i].to_bits() == b[i].to_bits() && a[i].to_bits() == c[i].to_bits());
            }
        }
        ok
    });
    println!("| x | 1/x.sqrt() | NR no-FMA 4 | NR FMA 4 | x.sqrt() | r = x*NR_FMA(x) | error of NR FMA | NR FMA 4 + guard | r = x*guarded | error of guarded |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (name, x) in edges {
        let xs = [x; 8];
        let mut a = [0.0; 8];
        let mut b = [0.0; 8];
        let mut g = [0.0; 8];
        unsafe {
            batchp::<0, 4>(&xs, &mut a);
            batchp::<1, 4>(&xs, &mut b);
            batchp::<3, 4>(&xs, &mut g);
        }
        let eg = if x > 0.0 && x.is_finite() { format!("rel. err {:.2e}", (g[0] - 1.0 / x.sqrt()).abs() * x.sqrt()) } else { "-".into() };
        let e = if x >= f64::MIN_POSITIVE && x.is_finite() {
            format!("{:.3e} ulp", unsafe { rsqrt_err(x, b[0]) })
        } else if x > 0.0 && x.is_finite() {
            format!("rel. err {:.2e}", (b[0] * x.sqrt() - 1.0).abs())
        } else {
            "-".into()
        };
        println!(
            "| {name} | {:e} | {:e} | {:e} | {:e} | {:e} | {e} | {:e} | {:e} | {eg} |",
            1.0 / x.sqrt(),
            a[0],
            b[0],
            x.sqrt(),
            x * b[0],
            g[0],
            x * g[0]
        );
    }
}

// ----------------------------------------------------------------- kernel-level checks
fn kernel_checks(tiny: bool) {
    let mut rng = Rng(777);
    let mut poses = random_poses(&mut rng, 8 * 256);
    if tiny {
        // rows 1 and 2 scaled by 1e-80: their d^2 + 4 gamma^2 (~1e-320) is subnormal, and they rotate
        for p in poses.iter_mut() {
            for e in 4..12 {
                p[e] *= 1e-80;
            }
        }
    }
    let p8 = layout(&poses, 8);
    let p4 = layout(&poses, 4);
    println!(
        "\n## Kernel-level check: {} random 3x4 matrices (entries in [-1,1]{}), 4 sweeps\n",
        poses.len(),
        if tiny { ", rows 1 and 2 scaled by 1e-80" } else { "" }
    );
    println!("| variant | bitwise identical AVX-512 / AVX2 / portable | max abs diff vs (a) | max |γ|/sqrt(αβ) after 4 sweeps |");
    println!("|---|---|---|---|");
    type Trio = (&'static str, RunFn, Option<RunFn>, Option<RunFn>);
    let vs: Vec<Trio> = vec![
        ("(a) sqrt,sqrt,div", run512::<0, 4, 2>, Some(run256::<0, 4, 2>), Some(runp::<0, 4, 2>)),
        ("(a') sqrt,sqrt,div + FMA dots/updates", run512::<4, 4, 2>, Some(run256::<4, 4, 2>), Some(runp::<4, 4, 2>)),
        ("(b) NR no-FMA, 4 steps", run512::<1, 4, 2>, Some(run256::<1, 4, 2>), Some(runp::<1, 4, 2>)),
        ("(c) NR FMA, 4 steps, FMA everywhere", run512::<2, 4, 2>, Some(run256::<2, 4, 2>), Some(runp::<2, 4, 2>)),
        ("(e) hybrid sqrt r + NR FMA k", run512::<5, 4, 2>, Some(run256::<5, 4, 2>), Some(runp::<5, 4, 2>)),
        ("(c+g) = (c) + subnormal guard", run512::<6, 4, 2>, Some(run256::<6, 4, 2>), Some(runp::<6, 4, 2>)),
        ("(e+g) = (e) + subnormal guard", run512::<7, 4, 2>, Some(run256::<7, 4, 2>), Some(runp::<7, 4, 2>)),
        ("(d) rsqrt14 + 2 NR (AVX-512 only)", run512::<3, 4, 2>, None, None),
    ];
    let mut ref0: Option<Vec<[f64; 12]>> = None;
    for (name, f8, f4, fp) in vs {
        let mut s8 = vec![0.0; p8.len()];
        unsafe { f8(&p8, p8.len() / (96 * 2), &mut s8, 4) };
        let ident = match (f4, fp) {
            (Some(f4), Some(fp)) => {
                let mut s4 = vec![0.0; p4.len()];
                let mut sp = vec![0.0; p4.len()];
                unsafe {
                    f4(&p4, p4.len() / (48 * 2), &mut s4, 4);
                    fp(&p4, p4.len() / (48 * 2), &mut sp, 4);
                }
                let (a, b, c) = (unlayout(&s8, 8), unlayout(&s4, 4), unlayout(&sp, 4));
                let bad = (0..a.len()).filter(|&i| (0..12).any(|e| a[i][e].to_bits() != b[i][e].to_bits() || a[i][e].to_bits() != c[i][e].to_bits())).count();
                format!("{} of {} matrices differ", bad, a.len())
            }
            _ => "n/a".into(),
        };
        let res = unlayout(&s8, 8);
        let r0 = ref0.get_or_insert_with(|| res.clone());
        let mut md = 0f64;
        let mut off = 0f64;
        for (a, b) in res.iter().zip(r0.iter()) {
            for e in 0..12 {
                let sc = if e >= 4 && tiny { 1e80 } else { 1.0 };
                md = md.max((a[e] - b[e]).abs() * sc);
            }
            let mut sa = *a;
            if tiny {
                for e in 4..12 {
                    sa[e] *= 1e80;
                }
            }
            let row = |i: usize| sa[i * 4..i * 4 + 4].to_vec();
            let dotp = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(u, v)| u * v).sum::<f64>();
            for (p, q) in [(0, 1), (0, 2), (1, 2)] {
                let g = dotp(&row(p), &row(q)).abs() / (dotp(&row(p), &row(p)) * dotp(&row(q), &row(q))).sqrt();
                off = off.max(g);
            }
        }
        println!("| {name} | {ident} | {md:.2e} | {off:.2e} |");
    }
}

// ----------------------------------------------------------------- speed
struct Cfg {
    path: &'static str,
    name: &'static str,
    nm: usize,
    w: usize,
    f: RunFn,
    iters: usize,
    times: Vec<f64>,
}

fn bench(target_ms: f64, reps: usize) {
    let mut rng = Rng(4242);
    let poses = random_poses(&mut rng, 8 * POOL);
    let p8 = layout(&poses, 8);
    let p4 = layout(&poses[..4 * POOL], 4);
    let mut cfgs: Vec<Cfg> = Vec::new();
    macro_rules! add {
        ($path:expr, $w:expr, $name:expr, $f2:expr, $f4:expr) => {
            cfgs.push(Cfg { path: $path, name: $name, nm: 2, w: $w, f: $f2, iters: 0, times: vec![] });
            cfgs.push(Cfg { path: $path, name: $name, nm: 4, w: $w, f: $f4, iters: 0, times: vec![] });
        };
    }
    add!("AVX-512", 8, "(a) sqrt,sqrt,div", run512::<0, 4, 2>, run512::<0, 4, 4>);
    add!("AVX-512", 8, "(a') sqrt,sqrt,div + FMA elsewhere", run512::<4, 4, 2>, run512::<4, 4, 4>);
    add!("AVX-512", 8, "(b) NR4 no-FMA", run512::<1, 4, 2>, run512::<1, 4, 4>);
    add!("AVX-512", 8, "(c) NR4 FMA everywhere", run512::<2, 4, 2>, run512::<2, 4, 4>);
    add!("AVX-512", 8, "(c3) NR3 FMA (too inaccurate; info)", run512::<2, 3, 2>, run512::<2, 3, 4>);
    add!("AVX-512", 8, "(e) hybrid: sqrt r, NR4-FMA k", run512::<5, 4, 2>, run512::<5, 4, 4>);
    add!("AVX-512", 8, "(c+g) (c) + subnormal guard", run512::<6, 4, 2>, run512::<6, 4, 4>);
    add!("AVX-512", 8, "(e+g) (e) + subnormal guard", run512::<7, 4, 2>, run512::<7, 4, 4>);
    add!("AVX-512", 8, "(d) rsqrt14+2NR (not deterministic)", run512::<3, 4, 2>, run512::<3, 4, 4>);
    add!("AVX-512 +u", 8, "(a) sqrt,sqrt,div", run512u::<0, 4, 2>, run512u::<0, 4, 4>);
    add!("AVX-512 +u", 8, "(a') sqrt,sqrt,div + FMA elsewhere", run512u::<4, 4, 2>, run512u::<4, 4, 4>);
    add!("AVX-512 +u", 8, "(c) NR4 FMA everywhere", run512u::<2, 4, 2>, run512u::<2, 4, 4>);
    add!("AVX-512 +u", 8, "(e) hybrid: sqrt r, NR4-FMA k", run512u::<5, 4, 2>, run512u::<5, 4, 4>);
    add!("AVX-512 +u", 8, "(e+g) (e) + subnormal guard", run512u::<7, 4, 2>, run512u::<7, 4, 4>);
    add!("AVX2", 4, "(a) sqrt,sqrt,div", run256::<0, 4, 2>, run256::<0, 4, 4>);
    add!("AVX2", 4, "(a') sqrt,sqrt,div + FMA elsewhere", run256::<4, 4, 2>, run256::<4, 4, 4>);
    add!("AVX2", 4, "(b) NR4 no-FMA", run256::<1, 4, 2>, run256::<1, 4, 4>);
    add!("AVX2", 4, "(c) NR4 FMA everywhere", run256::<2, 4, 2>, run256::<2, 4, 4>);
    add!("AVX2", 4, "(e) hybrid: sqrt r, NR4-FMA k", run256::<5, 4, 2>, run256::<5, 4, 4>);
    add!("AVX2 +u", 4, "(a) sqrt,sqrt,div", run256u::<0, 4, 2>, run256u::<0, 4, 4>);
    add!("AVX2 +u", 4, "(a') sqrt,sqrt,div + FMA elsewhere", run256u::<4, 4, 2>, run256u::<4, 4, 4>);
    add!("AVX2 +u", 4, "(c) NR4 FMA everywhere", run256u::<2, 4, 2>, run256u::<2, 4, 4>);
    add!("AVX2 +u", 4, "(e) hybrid: sqrt r, NR4-FMA k", run256u::<5, 4, 2>, run256u::<5, 4, 4>);
    add!("portable", 4, "(a) sqrt,sqrt,div", runp::<0, 4, 2>, runp::<0, 4, 4>);
    add!("portable", 4, "(a') sqrt,sqrt,div + FMA(libm) elsewhere", runp::<4, 4, 2>, runp::<4, 4, 4>);
    add!("portable", 4, "(b) NR4 no-FMA", runp::<1, 4, 2>, runp::<1, 4, 4>);
    add!("portable", 4, "(c) NR4 FMA(libm) everywhere", runp::<2, 4, 2>, runp::<2, 4, 4>);
    add!("portable", 4, "(e) hybrid: sqrt r, NR4-FMA(libm) k", runp::<5, 4, 2>, runp::<5, 4, 4>);
    let mut s8 = vec![0.0; p8.len()];
    let mut s4 = vec![0.0; p4.len()];
    // calibrate
    for c in cfgs.iter_mut() {
        let (pool, sink) = if c.w == 8 { (&p8, &mut s8) } else { (&p4, &mut s4) };
        let mut it = 64;
        loop {
            let t = Instant::now();
            unsafe { (c.f)(pool, it, sink, 4) };
            let dt = t.elapsed().as_secs_f64() * 1e3;
            if dt > 20.0 {
                c.iters = ((it as f64) * target_ms / dt).max(1.0) as usize;
                break;
            }
            it *= 4;
        }
    }
    for rep in 0..reps {
        let n = cfgs.len();
        for j in 0..n {
            let c = &mut cfgs[(j + rep * 5) % n];
            let (pool, sink) = if c.w == 8 { (&p8, &mut s8) } else { (&p4, &mut s4) };
            let t = Instant::now();
            unsafe { (c.f)(pool, c.iters, sink, 4) };
            let dt = t.elapsed().as_secs_f64();
            let rot_lanes = (c.iters * c.nm * 12 * c.w) as f64;
            c.times.push(dt * 1e9 / rot_lanes);
        }
        eprintln!("  rep {rep} done");
    }
    println!("\n## Speed: ns per rotation per lane (4 sweeps x 3 pairs on NM interleaved matrices; best / median of {reps})\n");
    println!("| path | variant | NM=2 best | NM=2 median | NM=4 best | NM=4 median | NM=4 median vs (a) |");
    println!("|---|---|---|---|---|---|---|");
    let stats = |v: &Vec<f64>| {
        let mut s = v.clone();
        s.sort_by(|a, b| a.partial_cmp(b).unwrap());
        (s[0], s[s.len() / 2])
    };
    let mut base4 = 0.0;
    for pair in cfgs.chunks(2) {
        let (b2, m2) = stats(&pair[0].times);
        let (b4, m4) = stats(&pair[1].times);
        if pair[0].name.starts_with("(a) ") {  // baseline = (a) of the same path block
            base4 = m4;
        }
        println!(
            "| {} | {} | {b2:.3} | {m2:.3} | {b4:.3} | {m4:.3} | {:+.1}% |",
            pair[0].path,
            pair[0].name,
            100.0 * (m4 / base4 - 1.0)
        );
    }
}

fn main() {
    assert!(is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512dq") && is_x86_feature_detected!("avx512vl"));
    assert!(is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"));
    let arg = std::env::args().nth(1).unwrap_or_default();
    let quick = arg == "quick";
    if arg != "bench" {
        accuracy(if quick { 1_000_000 } else { 10_000_000 });
        kernel_checks(false);
        kernel_checks(true);
    }
    if arg != "acc" {
        bench(if quick { 60.0 } else { 250.0 }, if quick { 3 } else { 7 });
    }
}
