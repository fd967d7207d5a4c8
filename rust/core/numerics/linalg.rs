//! Small dense linear algebra written over [`Real`], branch-free so that it
//! runs lane-parallel: 4×4 inverses (the adjugate, and elimination with
//! partial pivoting), the 1-norm, and a one-sided Jacobi singular value
//! decomposition of a 3×C matrix (3×4, and 3×5 for a machine with a fifth
//! input).

use super::real::{Mask, Real};

/// A row-major 4×4 matrix of the kernels: `m[row][col]`.
pub type M4<T> = [[T; 4]; 4];
/// A row-major 3×4 matrix of the kernels.
pub type M34<T> = [[T; 4]; 3];
/// A row-major 3×C matrix of the kernels.
pub type M3C<T, const C: usize> = [[T; C]; 3];

/// Inverse of a 4×4 matrix by the adjugate (Laplace expansion in 2×2
/// minors), with its determinant. Entries are inf or NaN when `det == 0`;
/// callers decide singularity from [`rcond1`].
#[inline(always)]
pub fn inverse4<T: Real>(m: &M4<T>) -> (M4<T>, T) {
    let s0 = m[0][0] * m[1][1] - m[1][0] * m[0][1];
    let s1 = m[0][0] * m[1][2] - m[1][0] * m[0][2];
    let s2 = m[0][0] * m[1][3] - m[1][0] * m[0][3];
    let s3 = m[0][1] * m[1][2] - m[1][1] * m[0][2];
    let s4 = m[0][1] * m[1][3] - m[1][1] * m[0][3];
    let s5 = m[0][2] * m[1][3] - m[1][2] * m[0][3];
    let c5 = m[2][2] * m[3][3] - m[3][2] * m[2][3];
    let c4 = m[2][1] * m[3][3] - m[3][1] * m[2][3];
    let c3 = m[2][1] * m[3][2] - m[3][1] * m[2][2];
    let c2 = m[2][0] * m[3][3] - m[3][0] * m[2][3];
    let c1 = m[2][0] * m[3][2] - m[3][0] * m[2][2];
    let c0 = m[2][0] * m[3][1] - m[3][0] * m[2][1];
    let det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
    let k = T::splat(1.0) / det;
    let inv = [
        [
            (m[1][1] * c5 - m[1][2] * c4 + m[1][3] * c3) * k,
            (-m[0][1] * c5 + m[0][2] * c4 - m[0][3] * c3) * k,
            (m[3][1] * s5 - m[3][2] * s4 + m[3][3] * s3) * k,
            (-m[2][1] * s5 + m[2][2] * s4 - m[2][3] * s3) * k,
        ],
        [
            (-m[1][0] * c5 + m[1][2] * c2 - m[1][3] * c1) * k,
            (m[0][0] * c5 - m[0][2] * c2 + m[0][3] * c1) * k,
            (-m[3][0] * s5 + m[3][2] * s2 - m[3][3] * s1) * k,
            (m[2][0] * s5 - m[2][2] * s2 + m[2][3] * s1) * k,
        ],
        [
            (m[1][0] * c4 - m[1][1] * c2 + m[1][3] * c0) * k,
            (-m[0][0] * c4 + m[0][1] * c2 - m[0][3] * c0) * k,
            (m[3][0] * s4 - m[3][1] * s2 + m[3][3] * s0) * k,
            (-m[2][0] * s4 + m[2][1] * s2 - m[2][3] * s0) * k,
        ],
        [
            (-m[1][0] * c3 + m[1][1] * c1 - m[1][2] * c0) * k,
            (m[0][0] * c3 - m[0][1] * c1 + m[0][2] * c0) * k,
            (-m[3][0] * s3 + m[3][1] * s1 - m[3][2] * s0) * k,
            (m[2][0] * s3 - m[2][1] * s1 + m[2][2] * s0) * k,
        ],
    ];
    (inv, det)
}

/// Inverse of a 4×4 matrix by Gaussian elimination with partial pivoting
/// (as LAPACK's `dgesv` on the identity), with its determinant. Branch-free:
/// each pivot is chosen by compare-and-swap selects down the column, so every
/// lane runs the same operations. Entries are inf or NaN when a pivot is 0.
/// Accurate to about `κ·ε` relative also where several singular values are
/// small, where [`inverse4`] loses up to a factor `σ1/σ2` more; about 10 ns
/// per pose dearer than it in the grid's kernel, hence [`inverse4_rcond`].
#[inline(always)]
pub fn inverse4_pivoted<T: Real>(m: &M4<T>) -> (M4<T>, T) {
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let mut a = *m;
    let mut b = [
        [one, zero, zero, zero],
        [zero, one, zero, zero],
        [zero, zero, one, zero],
        [zero, zero, zero, one],
    ];
    let mut det = one;
    let mut recip = [one; 4];
    for k in 0..4 {
        for i in k + 1..4 {
            let swap = a[k][k].abs().lt(a[i][k].abs());
            // Columns left of k are no longer read (eliminated below the
            // diagonal), so only the rest of `a` is swapped.
            let (ak, ai) = two_rows(&mut a, k, i);
            swap_where(swap, &mut ak[k..], &mut ai[k..]);
            let (bk, bi) = two_rows(&mut b, k, i);
            swap_where(swap, bk, bi);
            det = T::select(swap, -det, det);
        }
        det = det * a[k][k];
        recip[k] = one / a[k][k];
        for i in k + 1..4 {
            let (ak, ai) = two_rows(&mut a, k, i);
            let f = ai[k] * recip[k];
            subtract_scaled(&mut ai[k + 1..], f, &ak[k + 1..]);
            let (bk, bi) = two_rows(&mut b, k, i);
            subtract_scaled(bi, f, bk);
        }
    }
    // Back substitution, U·X = b, a row at a time from the last.
    let mut x = b;
    for k in (0..4).rev() {
        for j in 0..4 {
            let mut s = b[k][j];
            for l in k + 1..4 {
                s = s - a[k][l] * x[l][j];
            }
            x[k][j] = s * recip[k];
        }
    }
    (x, det)
}

/// Rows `k < i` of `m`, both writable.
#[inline(always)]
fn two_rows<T>(m: &mut [[T; 4]; 4], k: usize, i: usize) -> (&mut [T; 4], &mut [T; 4]) {
    let (top, bottom) = m.split_at_mut(i);
    (&mut top[k], &mut bottom[0])
}

/// Exchanges `x` and `y` entry by entry in the lanes of `swap`.
#[inline(always)]
fn swap_where<T: Real>(swap: T::Mask, x: &mut [T], y: &mut [T]) {
    for (p, q) in x.iter_mut().zip(y.iter_mut()) {
        let (a, b) = (*p, *q);
        *p = T::select(swap, b, a);
        *q = T::select(swap, a, b);
    }
}

/// `y ← y − f·x`, entry by entry.
#[inline(always)]
fn subtract_scaled<T: Real>(y: &mut [T], f: T, x: &[T]) {
    for (p, &q) in y.iter_mut().zip(x) {
        *p = *p - f * q;
    }
}

/// Lanes whose Hadamard ratio `|det m| / Π_j max_i |m_ij|` is below this
/// take the pivoted inverse in [`inverse4_rcond`]. The ratio is at most 16,
/// and small where the matrix with its columns scaled to unit size is nearly
/// singular, quadratically so where two singular values are small. Scaling a
/// column by a power of two leaves it bitwise unchanged (the determinant and
/// the column's largest entry scale alike, exactly), so the choice does not
/// depend on the machine's size or on the units of `J_ω`'s columns (m and
/// m²).
pub const PIVOTED_BELOW_HADAMARD: f64 = 1e-3;

/// `Π_j max_i |m_ij|`, the Hadamard ratio's denominator.
#[inline(always)]
fn column_maxima_product<T: Real>(m: &M4<T>) -> T {
    let [r0, r1, r2, r3] = m;
    let mut product = T::splat(1.0);
    for (((a, b), c), d) in r0.iter().zip(r1).zip(r2).zip(r3) {
        product = product * a.abs().max(b.abs()).max(c.abs()).max(d.abs());
    }
    product
}

/// `J⁻¹` and its `rcond` ([`rcond1`]) for the kernels: the adjugate
/// ([`inverse4`]) where the Hadamard ratio is at least `10⁻³` (every pose
/// of the default workspace: 0.9 to 4.2), [`inverse4_pivoted`] (and its
/// `rcond`) elsewhere. The choice is each lane's own, so the bits do not
/// depend on the lanes beside it, and it is the same for a geometry scaled
/// by a power of two; a block pays for the elimination only when one of
/// its lanes needs it. Both inverses are within `4·κ·ε` of exact rational
/// inverses in the tests, near-singular poses included.
#[inline(always)]
pub fn inverse4_rcond<T: Real>(m: &M4<T>) -> (M4<T>, T) {
    let (adjugate, det) = inverse4(m);
    let rcond = rcond1(m, &adjugate);
    // The ratio's test without its division (the divider is the kernel's
    // bottleneck); NaN lanes count as ill.
    let bound = T::splat(PIVOTED_BELOW_HADAMARD) * column_maxima_product(m);
    let ill = !bound.le(det.abs());
    if !ill.any() {
        return (adjugate, rcond);
    }
    let (pivoted, _) = inverse4_pivoted(m);
    let mut inv = adjugate;
    for (row, p_row) in inv.iter_mut().zip(&pivoted) {
        for (x, &p) in row.iter_mut().zip(p_row) {
            *x = T::select(ill, p, *x);
        }
    }
    (inv, T::select(ill, rcond1(m, &pivoted), rcond))
}

/// The matrix 1-norm: the largest column sum of absolute values.
#[inline(always)]
pub fn norm1<T: Real, const R: usize, const C: usize>(m: &[[T; C]; R]) -> T {
    let mut best = T::splat(0.0);
    for j in 0..C {
        let mut sum = T::splat(0.0);
        for row in m {
            sum = sum + row[j].abs();
        }
        best = best.max(sum);
    }
    best
}

/// Reciprocal condition number in the 1-norm, `1 / (‖A‖₁ ‖A⁻¹‖₁)`, from an
/// already computed inverse; 0 where the inverse is not finite (an exactly
/// singular `A` gives `0·inf = NaN` entries, which a max would skip).
#[inline(always)]
pub fn rcond1<T: Real>(a: &M4<T>, inv: &M4<T>) -> T {
    let mut total = T::splat(0.0);
    for x in inv.iter().flatten() {
        total = total + x.abs();
    }
    let r = T::splat(1.0) / (norm1(a) * norm1(inv));
    T::select(total.is_finite() & r.is_finite(), r, T::splat(0.0))
}

/// Relative off-diagonal tolerance of the Jacobi sweeps: a pair of columns
/// counts as orthogonal when `|a_p·a_q| <= JACOBI_TOL·|a_p||a_q|`.
pub const JACOBI_TOL: f64 = 4.0 * f64::EPSILON;

/// Upper bound on Jacobi sweeps; 3×3 problems converge in 3–6.
pub const JACOBI_MAX_SWEEPS: usize = 16;

/// Singular values (descending) of a 3×4 matrix `J`, and optionally its left
/// singular vectors (the columns of the returned `U`, in the same order).
/// [`svd3`] with four columns.
#[inline(always)]
pub fn svd34<T: Real, const VECTORS: bool>(j: &M34<T>) -> ([T; 3], [[T; 3]; 3]) {
    svd3::<T, 4, VECTORS>(j)
}

/// [`svd3_many`] with four columns.
#[inline(always)]
pub fn svd34_many<T: Real, const N: usize, const VECTORS: bool>(
    j: [M34<T>; N],
) -> [([T; 3], [[T; 3]; 3]); N] {
    svd3_many::<T, 4, N, VECTORS>(j)
}

/// Singular values (descending) of a 3×C matrix `J`, and optionally its left
/// singular vectors (the columns of the returned `U`, in the same order).
///
/// With vectors, one-sided (Hestenes) Jacobi on the three columns of `Jᵀ`:
/// backward stable, so even the smallest singular value is accurate to
/// about `ε·σ_max` absolute, unlike the eigenvalues of `J Jᵀ` alone. A lane
/// stops changing once a sweep makes no rotation, so its result does not
/// depend on which other lanes share the call.
#[inline(always)]
pub fn svd3<T: Real, const C: usize, const VECTORS: bool>(j: &M3C<T, C>) -> ([T; 3], [[T; 3]; 3]) {
    let [r] = svd3_many::<T, C, 1, VECTORS>([*j]);
    r
}

/// [`svd3`] of `N` independent matrices at once. Each Jacobi rotation is a
/// long chain of dependent divisions and square roots; interleaving
/// independent matrices keeps the divider busy. Results are bitwise those of
/// [`svd3`] on each matrix alone.
#[inline(always)]
pub fn svd3_many<T: Real, const C: usize, const N: usize, const VECTORS: bool>(
    j: [M3C<T, C>; N],
) -> [([T; 3], [[T; 3]; 3]); N] {
    let scaled = svd3_scaled_many::<T, C, N, VECTORS>(j);
    let mut out = [([T::splat(0.0); 3], [[T::splat(0.0); 3]; 3]); N];
    for (o, (s, u, f)) in out.iter_mut().zip(scaled) {
        *o = ([s[0] * f, s[1] * f, s[2] * f], u);
    }
    out
}

/// Lanes whose rows' largest squared norm lies in `[SAFE_NORM2_MIN,
/// SAFE_NORM2_MAX)` are decomposed as given: no sum of squares or product of
/// two of them in the sweeps can then overflow or lose precision to
/// underflow (entries up to 2¹⁰⁰, products of four up to about 2⁴⁰⁴).
const SAFE_NORM2_MIN: f64 = pow2(-200);
const SAFE_NORM2_MAX: f64 = pow2(200);

/// `2^k` for `-1022 <= k <= 1023`.
const fn pow2(k: i32) -> f64 {
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// Power-of-two factors `(up, down)`, `up·down = 1`, such that `m·up` lies
/// in `[2⁻⁵², 2)` for any positive finite `m` (subnormals included): a
/// binary search on the exponent with selects, so every lane runs the same
/// operations. Both are 1 where `m` is NaN; multiplying by them is exact.
#[inline(always)]
pub fn pow2_scale<T: Real>(m: T) -> (T, T) {
    let mut t = m;
    let mut up = T::splat(1.0);
    let mut down = T::splat(1.0);
    for k in [512, 256, 128, 64, 32, 16, 8, 4, 2, 1] {
        let (big, small) = (T::splat(pow2(k)), T::splat(pow2(-k)));
        let above = big.le(t);
        t = T::select(above, t * small, t);
        up = T::select(above, up * small, up);
        down = T::select(above, down * big, down);
        let below = t.lt(small);
        t = T::select(below, t * big, t);
        up = T::select(below, up * big, up);
        down = T::select(below, down * small, down);
    }
    (up, down)
}

/// [`svd3_many`] with each matrix first scaled by a power of two where its
/// entries are outside the safe range (as LAPACK's `dgesvd` does), so that
/// the singular values are right over the whole range of `f64`. Returns, per
/// matrix, the singular values of the scaled matrix, `U`, and the factor
/// `f` (a power of two, 1 for matrices within the safe range) such that the
/// singular values of `J` are `f·σ`: a caller can form products of them
/// (volumes) before scaling back.
///
/// The one-sided Jacobi SVD ([`svd3_jacobi_scaled_many`]), with or without
/// vectors. (Singular values from the Gram matrix's eigenvalues and the
/// volume, without sweeps, were measured no faster in the grid's kernel on
/// an AVX2 Zen 1 core and removed; see BENCHMARKS.md.)
#[inline(always)]
pub fn svd3_scaled_many<T: Real, const C: usize, const N: usize, const VECTORS: bool>(
    j: [M3C<T, C>; N],
) -> [([T; 3], [[T; 3]; 3], T); N] {
    svd3_jacobi_scaled_many::<T, C, N, VECTORS>(j)
}

/// The one-sided Jacobi SVD of [`svd3_many`], each matrix first scaled by a
/// power of two where its entries are outside the safe range (returns as
/// [`svd3_scaled_many`]). Matrices within the safe range are decomposed
/// bitwise as without scaling.
#[inline(always)]
pub fn svd3_jacobi_scaled_many<T: Real, const C: usize, const N: usize, const VECTORS: bool>(
    j: [M3C<T, C>; N],
) -> [([T; 3], [[T; 3]; 3], T); N] {
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let identity = [[one, zero, zero], [zero, one, zero], [zero, zero, one]];
    // Columns of Jᵀ are the rows of J; sorting them by decreasing norm first
    // saves about one sweep in twenty.
    let mut a = j;
    let mut u = [identity; N];
    let mut factor = [one; N];
    for ((a, u), f) in a.iter_mut().zip(u.iter_mut()).zip(factor.iter_mut()) {
        let largest = presort::<T, C, VECTORS>(a, u);
        let safe = T::splat(SAFE_NORM2_MIN).le(largest) & largest.lt(T::splat(SAFE_NORM2_MAX));
        if (!safe).any() {
            // Rare: scale the lanes outside by a power of two (exact), and
            // sort again (a no-op for the lanes left alone, already sorted).
            let mut m = zero;
            for x in a.iter().flatten() {
                m = m.max(x.abs());
            }
            let scale = !safe & zero.lt(m);
            let (up, down) = pow2_scale(m);
            let up = T::select(scale, up, one);
            *f = T::select(scale, down, one);
            for x in a.iter_mut().flatten() {
                *x = *x * up;
            }
            presort::<T, C, VECTORS>(a, u);
        }
    }
    let tol2 = T::splat(JACOBI_TOL * JACOBI_TOL);
    // A matrix whose last sweep rotated no lane is finished: further sweeps
    // would leave it bitwise unchanged, so they are skipped.
    let mut active = [true; N];
    for _ in 0..JACOBI_MAX_SWEEPS {
        let mut rotated = [<T::Mask as Mask>::splat(false); N];
        for (p, q) in [(0usize, 1usize), (0, 2), (1, 2)] {
            for i in 0..N {
                if active[i] {
                    let r = rotate_pair::<T, C, VECTORS>(&mut a[i], &mut u[i], p, q, tol2);
                    rotated[i] = rotated[i] | r;
                }
            }
        }
        for (on, r) in active.iter_mut().zip(rotated) {
            *on = *on && r.any();
        }
        if !active.iter().any(|&on| on) {
            break;
        }
    }
    let mut out = [([zero; 3], identity, one); N];
    for (((a, u), o), f) in a.iter().zip(u).zip(out.iter_mut()).zip(factor) {
        let (s, u) = sorted(a, u);
        *o = (s, u, f);
    }
    out
}

/// Orders the rows of `a` by decreasing squared norm (a sorting network of
/// selects), permuting the columns of `u` alike; returns the largest
/// squared norm.
#[inline(always)]
fn presort<T: Real, const C: usize, const VECTORS: bool>(
    a: &mut M3C<T, C>,
    u: &mut [[T; 3]; 3],
) -> T {
    let mut norm = [dot(&a[0], &a[0]), dot(&a[1], &a[1]), dot(&a[2], &a[2])];
    for (p, q) in [(0usize, 1usize), (1, 2), (0, 1)] {
        let swap = norm[p].lt(norm[q]);
        let (np, nq) = (norm[p], norm[q]);
        norm[p] = T::select(swap, nq, np);
        norm[q] = T::select(swap, np, nq);
        let (ap, aq) = (a[p], a[q]);
        for k in 0..C {
            a[p][k] = T::select(swap, aq[k], ap[k]);
            a[q][k] = T::select(swap, ap[k], aq[k]);
        }
        if VECTORS {
            for row in u.iter_mut() {
                let (up, uq) = (row[p], row[q]);
                row[p] = T::select(swap, uq, up);
                row[q] = T::select(swap, up, uq);
            }
        }
    }
    norm[0]
}

/// One Jacobi rotation of columns `p`, `q` of `Jᵀ` (rows of `a`), if they are
/// not yet orthogonal; returns where it rotated.
#[inline(always)]
fn rotate_pair<T: Real, const C: usize, const VECTORS: bool>(
    a: &mut M3C<T, C>,
    u: &mut [[T; 3]; 3],
    p: usize,
    q: usize,
    tol2: T,
) -> T::Mask {
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let alpha = dot(&a[p], &a[p]);
    let beta = dot(&a[q], &a[q]);
    let gamma = dot(&a[p], &a[q]);
    // |γ| > tol·√(αβ), without the square root.
    let mut rotate = (tol2 * alpha * beta).lt(gamma * gamma);
    let d = beta - alpha;
    if !VECTORS {
        // Singular values only: a rotation moves α and β by t·γ ≤ γ²/|d|;
        // where that is below ε·min(α, β) the pair's norms are final to
        // within an ulp of the smaller one (so σ_p, σ_q to half an ulp),
        // and the rotation is skipped. This ends most sweeps one early
        // without loosening the accuracy of σ3 relative to itself.
        // (With vectors the directions would be off by t, so all rotate.)
        let settled = (gamma * gamma).lt(T::splat(f64::EPSILON) * d.abs() * alpha.min(beta));
        rotate = rotate & !settled;
    }
    if !rotate.any() {
        // No lane of the block needs this rotation (about a quarter of them
        // near convergence): its square roots and division are skipped. The
        // lanes would have kept their columns anyway, so no bit changes.
        return rotate;
    }
    // Rutishauser's rotation, t = sign(ζ) / (|ζ| + √(1 + ζ²)) with
    // ζ = (β − α) / 2γ. With r = √(d² + 4γ²), d = β − α and m = |d| + r,
    // t = ±2γ / m and c = 1/√(1 + t²) = m / √(2 r m): two square roots and
    // one division, the rotation's whole cost on the divider. Lanes that need
    // no rotation keep their columns bitwise unchanged (a select).
    let two_gamma = gamma + gamma;
    let r = (d * d + two_gamma * two_gamma).sqrt();
    let m = d.abs() + r;
    let k = one / ((r + r) * m).sqrt();
    let c = m * k;
    let s = T::select(zero.le(d), two_gamma, -two_gamma) * k;
    let (ap, aq) = (a[p], a[q]);
    for k in 0..C {
        a[p][k] = T::select(rotate, c * ap[k] - s * aq[k], ap[k]);
        a[q][k] = T::select(rotate, s * ap[k] + c * aq[k], aq[k]);
    }
    if VECTORS {
        for row in u.iter_mut() {
            let (up, uq) = (row[p], row[q]);
            row[p] = T::select(rotate, c * up - s * uq, up);
            row[q] = T::select(rotate, s * up + c * uq, uq);
        }
    }
    rotate
}

/// Column norms of the converged `Jᵀ`, sorted descending with their vectors.
#[inline(always)]
fn sorted<T: Real, const C: usize>(a: &M3C<T, C>, mut u: [[T; 3]; 3]) -> ([T; 3], [[T; 3]; 3]) {
    let mut sigma = [
        dot(&a[0], &a[0]).sqrt(),
        dot(&a[1], &a[1]).sqrt(),
        dot(&a[2], &a[2]).sqrt(),
    ];
    // Sorting network, descending, carrying the vectors along.
    for (p, q) in [(0usize, 1usize), (1, 2), (0, 1)] {
        let swap = sigma[p].lt(sigma[q]);
        let (sp, sq) = (sigma[p], sigma[q]);
        sigma[p] = T::select(swap, sq, sp);
        sigma[q] = T::select(swap, sp, sq);
        for row in u.iter_mut() {
            let (up, uq) = (row[p], row[q]);
            row[p] = T::select(swap, uq, up);
            row[q] = T::select(swap, up, uq);
        }
    }
    (sigma, u)
}

/// `a · b`, summed left to right (for four entries, exactly
/// `a0·b0 + a1·b1 + a2·b2 + a3·b3`).
#[inline(always)]
fn dot<T: Real, const C: usize>(a: &[T; C], b: &[T; C]) -> T {
    let mut s = a[0] * b[0];
    for k in 1..C {
        s = s + a[k] * b[k];
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::numerics::real::Lanes;

    /// `a · b` for a 4×4 pair.
    fn mul4<T: Real>(a: &M4<T>, b: &M4<T>) -> M4<T> {
        let mut out = [[T::splat(0.0); 4]; 4];
        for (row, a_row) in out.iter_mut().zip(a) {
            for (j, x) in row.iter_mut().enumerate() {
                *x = a_row[0] * b[0][j]
                    + a_row[1] * b[1][j]
                    + a_row[2] * b[2][j]
                    + a_row[3] * b[3][j];
            }
        }
        out
    }

    /// Singular values without vectors skip the rotations that cannot
    /// change a norm by an ulp of the pair's smaller one; they must stay
    /// within a few ulp of the fully rotated ones *relative to each value*,
    /// σ3 of ill-conditioned matrices included (the full rotation being
    /// one-sided Jacobi to 4ε orthogonality).
    #[test]
    fn values_only_are_as_accurate_as_the_full_rotation() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut worst = 0.0f64;
        for k in 0..20_000 {
            let mut j = [[0.0f64; 4]; 3];
            // Rows graded by up to 10^12 (κ up to about that), and some
            // nearly equal singular values (rows of one norm, near-orthogonal).
            let grade = [1.0, 10f64.powi(-(k % 7)), 10f64.powi(-2 * (k % 7))];
            for (r, row) in j.iter_mut().enumerate() {
                for x in row.iter_mut() {
                    *x = rnd() * grade[r];
                }
            }
            if k % 5 == 0 {
                j = [
                    [1.0, 1e-9 * rnd(), 0.0, 0.0],
                    [0.0, 1.0, 1e-9 * rnd(), 0.0],
                    [0.0, 0.0, 1.0, 0.3],
                ];
            }
            let [(fast, _, f1)] = svd3_jacobi_scaled_many::<f64, 4, 1, false>([j]);
            let [(full, _, f2)] = svd3_jacobi_scaled_many::<f64, 4, 1, true>([j]);
            assert_eq!(f1, f2);
            for (a, b) in fast.iter().zip(&full) {
                worst = worst.max((a - b).abs() / b);
            }
        }
        assert!(
            worst <= 4.0 * f64::EPSILON,
            "worst relative difference {worst:e}"
        );
    }

    fn sample() -> M4<f64> {
        [
            [2.0, -1.0, 0.5, 3.0],
            [0.3, 4.0, -2.0, 1.0],
            [1.0, 0.0, 5.0, -1.5],
            [-0.7, 2.2, 1.1, 6.0],
        ]
    }

    #[test]
    fn inverse_times_matrix_is_identity() {
        let a = sample();
        let (inv, det) = inverse4(&a);
        let na = nalgebra::Matrix4::from_fn(|i, j| a[i][j]);
        assert!((det - na.determinant()).abs() < 1e-12 * det.abs());
        let p = mul4(&inv, &a);
        for (i, row) in p.iter().enumerate() {
            for (j, &x) in row.iter().enumerate() {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((x - want).abs() < 1e-14, "({i},{j}) = {x}");
            }
        }
        assert!(rcond1(&a, &inv) > 0.0 && rcond1(&a, &inv) <= 1.0);
    }

    /// The Hadamard ratio of [`PIVOTED_BELOW_HADAMARD`].
    fn hadamard_ratio(m: &M4<f64>, det: f64) -> f64 {
        det.abs() / column_maxima_product(m)
    }

    /// Two small singular values (σ = 2.2, 0.94, 1.9e-4, 4e-5; a degenerate
    /// geometry's `J_ω` that hypothesis found): the pivoted inverse is the
    /// residual-small one, and `inverse4_rcond` takes it there.
    #[test]
    fn pivoted_inverse_where_singular_values_cluster() {
        let a = [
            [
                8.79308047e-01,
                2.31728071e-01,
                -7.75475794e-01,
                -2.63534573e-01,
            ],
            [1.13464997e+00, 2.99019495e-01, 2.89723703e-01, 0.0],
            [
                1.13443588e+00,
                2.99019495e-01,
                2.89931135e-01,
                -5.55111512e-17,
            ],
            [1.13364997e+00, 2.99019495e-01, 2.89723703e-01, 0.0],
        ];
        let residual = |inv: &M4<f64>| {
            let p = mul4(&a, inv);
            let mut worst = 0.0f64;
            for (i, row) in p.iter().enumerate() {
                for (j, &x) in row.iter().enumerate() {
                    worst = worst.max((x - if i == j { 1.0 } else { 0.0 }).abs());
                }
            }
            worst / norm1(inv)
        };
        let (pivoted, det) = inverse4_pivoted(&a);
        let (adjugate, det_adj) = inverse4(&a);
        assert!((det - det_adj).abs() <= 1e-6 * det_adj.abs());
        assert!(residual(&pivoted) < 1e-15, "{:e}", residual(&pivoted));
        assert!(residual(&pivoted) < residual(&adjugate) / 10.0);
        let (inv, rcond) = inverse4_rcond(&a);
        assert!(hadamard_ratio(&a, det_adj) < PIVOTED_BELOW_HADAMARD);
        assert_eq!(inv, pivoted);
        assert_eq!(rcond, rcond1(&a, &pivoted));
        // Well conditioned: the adjugate, and both inverses agree.
        let b = sample();
        let (inv, rcond) = inverse4_rcond(&b);
        assert_eq!((inv, rcond), (inverse4(&b).0, rcond1(&b, &inverse4(&b).0)));
        let (p, _) = inverse4_pivoted(&b);
        for (x, y) in p.iter().flatten().zip(inv.iter().flatten()) {
            assert!((x - y).abs() < 1e-14, "{x} {y}");
        }
        // Singular: rcond 0 either way.
        let mut c = sample();
        c[3] = [2.0 * c[0][0], 2.0 * c[0][1], 2.0 * c[0][2], 2.0 * c[0][3]];
        assert_eq!(inverse4_rcond(&[[0.0; 4]; 4]).1, 0.0);
        assert!(inverse4_rcond(&c).1 < 1e-12);
    }

    /// Each lane takes the inverse its own `rcond` calls for: lanes of a
    /// block that mixes a well- and an ill-conditioned matrix give the bits
    /// of each matrix alone.
    #[test]
    fn inverse_choice_is_per_lane() {
        let well = sample();
        let mut ill = sample();
        ill[3] = [ill[0][0], ill[0][1] * (1.0 + 1e-9), ill[0][2], ill[0][3]];
        let mats = [well, ill, well, ill];
        let mut lanes = [[Lanes([0.0; 4]); 4]; 4];
        for (k, m) in mats.iter().enumerate() {
            for r in 0..4 {
                for c in 0..4 {
                    lanes[r][c].0[k] = m[r][c];
                }
            }
        }
        let (inv, rcond) = inverse4_rcond::<Lanes<4>>(&lanes);
        for (k, m) in mats.iter().enumerate() {
            let (want, want_rcond) = inverse4_rcond(m);
            assert_eq!(rcond.0[k].to_bits(), want_rcond.to_bits());
            for r in 0..4 {
                for c in 0..4 {
                    assert_eq!(inv[r][c].0[k].to_bits(), want[r][c].to_bits());
                }
            }
        }
        let h = |m: &M4<f64>| hadamard_ratio(m, inverse4(m).1);
        assert!(h(&well) >= PIVOTED_BELOW_HADAMARD && h(&ill) < PIVOTED_BELOW_HADAMARD);
        // A column scaled by a power of two: the same ratio, bit for bit.
        let mut scaled = ill;
        for row in scaled.iter_mut() {
            row[2] *= 0.125;
        }
        assert_eq!(h(&scaled).to_bits(), h(&ill).to_bits());
        // An all-well block is the adjugate's bits.
        let (adj, _) = inverse4(&well);
        assert_eq!(inverse4_rcond(&well).0, adj);
    }

    #[test]
    fn exactly_singular_has_zero_rcond() {
        // Small integers: the adjugate is exact and det is exactly 0.
        let a = [
            [2.0, -1.0, 3.0, 1.0],
            [0.0, 4.0, -2.0, 1.0],
            [1.0, 5.0, 0.0, -1.0],
            [2.0, -1.0, 3.0, 1.0],
        ];
        let (inv, det) = inverse4(&a);
        assert_eq!(det, 0.0);
        assert_eq!(rcond1(&a, &inv), 0.0);
        // Nearly singular in floating point: tiny but positive.
        let mut b = sample();
        b[3] = b[0];
        let (inv, _) = inverse4(&b);
        assert!(rcond1(&b, &inv) < 1e-12);
        assert_eq!(rcond1(&[[0.0; 4]; 4], &inverse4(&[[0.0; 4]; 4]).0), 0.0);
    }

    #[test]
    fn svd_matches_nalgebra_and_reconstructs() {
        let j: M34<f64> = [
            [1.0, 2.0, -0.5, 0.25],
            [0.0, -1.5, 3.0, 1.0],
            [2.5, 0.5, 0.5, -2.0],
        ];
        let (s, u) = svd34::<f64, true>(&j);
        let nj = nalgebra::Matrix3x4::from_fn(|r, c| j[r][c]);
        let mut want: Vec<f64> = nj.singular_values().iter().copied().collect();
        want.sort_by(|a, b| b.total_cmp(a));
        for k in 0..3 {
            assert!((s[k] - want[k]).abs() < 1e-14 * want[0], "σ{k}");
        }
        // Uᵀ J has orthogonal rows of norms σ.
        let nu = nalgebra::Matrix3::from_fn(|r, c| u[r][c]);
        assert!(
            (nu.transpose() * nu - nalgebra::Matrix3::identity())
                .abs()
                .max()
                < 1e-14
        );
        let b = nu.transpose() * nj;
        let gram = b * b.transpose();
        for r in 0..3 {
            for c in 0..3 {
                let want = if r == c { s[r] * s[r] } else { 0.0 };
                assert!((gram[(r, c)] - want).abs() < 1e-13 * s[0] * s[0]);
            }
        }
    }

    #[test]
    fn svd_of_scaled_matrices_is_the_scaled_svd() {
        let j: M34<f64> = [
            [1.0, 2.0, -0.5, 0.25],
            [0.0, -1.5, 3.0, 1.0],
            [2.5, 0.5, 0.5, -2.0],
        ];
        let (s, u) = svd34::<f64, true>(&j);
        // Entries from subnormal (2⁻¹⁰⁶⁰) to near overflow (2¹⁰²¹): exactly
        // the scaled singular values, the same vectors.
        for k in [-1060, -1000, -600, -200, -101, 101, 200, 600, 1000, 1021] {
            // x·2^k in two exact steps (2^k alone may not be a normal number).
            let times = |x: f64| x * 2f64.powi(k / 2) * 2f64.powi(k - k / 2);
            let jk = j.map(|row| row.map(times));
            assert!(jk[2][0] != 0.0 && jk[2][0].is_finite());
            let (sk, uk) = svd34::<f64, true>(&jk);
            assert_eq!(s.map(|x| times(x).to_bits()), sk.map(f64::to_bits), "2^{k}");
            assert_eq!(u, uk, "2^{k}");
        }
        // Powers of ten: the same to rounding (10^k is not exact).
        for k in [-300, -170, -77, 77, 100, 300] {
            let f = 10f64.powi(k);
            let (sk, _) = svd34::<f64, false>(&j.map(|row| row.map(|x| x * f)));
            for i in 0..3 {
                assert!((sk[i] / (s[i] * f) - 1.0).abs() < 1e-14, "10^{k}");
            }
        }
        // A zero matrix stays zero; NaN stays NaN.
        assert_eq!(svd34::<f64, false>(&[[0.0; 4]; 3]).0, [0.0; 3]);
        assert!(svd34::<f64, false>(&[[f64::NAN; 4]; 3]).0[0].is_nan());
        for m in [0.0, 1.0, 5e-324, 1e-300, 1e300, f64::MAX] {
            let (up, down) = pow2_scale(m);
            assert_eq!(up * down, 1.0);
            if m > 0.0 {
                assert!((2f64.powi(-52)..2.0).contains(&(m * up)), "{m:e}");
            }
        }
    }

    #[test]
    fn svd_of_three_by_five_matches_nalgebra() {
        let j: M3C<f64, 5> = [
            [1.0, 2.0, -0.5, 0.25, 0.7],
            [0.0, -1.5, 3.0, 1.0, -0.2],
            [2.5, 0.5, 0.5, -2.0, 1.1],
        ];
        let (s, _) = svd3::<f64, 5, false>(&j);
        let nj = nalgebra::SMatrix::<f64, 3, 5>::from_fn(|r, c| j[r][c]);
        let mut want: Vec<f64> = nj.singular_values().iter().copied().collect();
        want.sort_by(|a, b| b.total_cmp(a));
        for k in 0..3 {
            assert!((s[k] - want[k]).abs() < 1e-14 * want[0], "σ{k}");
        }
        // A zero fifth column changes no bit: 3×5 with it is the 3×4 SVD.
        let four: M34<f64> = std::array::from_fn(|r| std::array::from_fn(|c| j[r][c]));
        let padded: M3C<f64, 5> =
            std::array::from_fn(|r| std::array::from_fn(|c| if c < 4 { j[r][c] } else { 0.0 }));
        let (s4, u4) = svd34::<f64, true>(&four);
        let (s5, u5) = svd3::<f64, 5, true>(&padded);
        assert_eq!(s4.map(f64::to_bits), s5.map(f64::to_bits));
        assert_eq!(u4, u5);
    }

    #[test]
    #[allow(clippy::needless_range_loop)] // indices name rows, columns and lanes
    fn lanes_give_the_scalar_bits() {
        let base: M34<f64> = [
            [1.0, 2.0, -0.5, 0.25],
            [0.0, -1.5, 3.0, 1.0],
            [2.5, 0.5, 0.5, -2.0],
        ];
        // Four different matrices, one per lane, including a rank-deficient one.
        let scale = [1.0, 1e-3, 7.0, 0.0];
        let mut lanes = [[Lanes([0.0; 4]); 4]; 3];
        for r in 0..3 {
            for c in 0..4 {
                for k in 0..4 {
                    let v = if k == 3 && r == 2 { 0.0 } else { base[r][c] };
                    lanes[r][c].0[k] = v * (1.0 + scale[k] * (r + c) as f64);
                }
            }
        }
        let (sl, ul) = svd34::<Lanes<4>, true>(&lanes);
        for k in 0..4 {
            let one: M34<f64> = std::array::from_fn(|r| std::array::from_fn(|c| lanes[r][c].0[k]));
            let (s, u) = svd34::<f64, true>(&one);
            for i in 0..3 {
                assert_eq!(s[i].to_bits(), sl[i].0[k].to_bits());
                for j in 0..3 {
                    assert_eq!(u[i][j].to_bits(), ul[i][j].0[k].to_bits());
                }
            }
        }
    }
}
