//! Cross-checks inside the core: the closed-form 3-DOF model against the
//! link-by-link six-axis model with a massless wrist, the design residuals
//! against the model's coefficients, the Christoffel Coriolis matrix
//! against finite differences of D, and the batch driver.

use nalgebra::{Matrix3, Matrix6};

use super::batch::{evaluate, Model, Quantity};
use super::design::{balance3, balance6, residuals3, residuals6, Given};
use super::*;
use crate::core::error::Error;

/// A small deterministic generator (SplitMix64), uniform in `[lo, hi)`.
pub(super) struct Rng(pub(super) u64);
impl Rng {
    pub(super) fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn link(&mut self) -> [f64; 6] {
        [
            self.next(0.5, 3.0),
            self.next(0.5, 3.0),
            self.next(0.5, 3.0),
            self.next(1.0, 30.0),
            self.next(-0.4, 0.4),
            self.next(0.2, 0.9),
        ]
    }
    pub(super) fn angles<const N: usize>(&mut self) -> [f64; N] {
        [0.0; N].map(|_| self.next(-3.2, 3.2))
    }
}

pub(super) fn random_arm3(rng: &mut Rng) -> Arm3 {
    let mut table = [[0.0; 6]; 4];
    for row in table.iter_mut() {
        *row = rng.link();
    }
    table[2][5] = table[0][5];
    Arm3::new(Params::new(table, rng.next(0.5, 3.0), STANDARD_GRAVITY).unwrap())
}

pub(super) fn random_six(rng: &mut Rng) -> SixAxisArm {
    let mut table = [[0.0; 6]; 7];
    for row in table.iter_mut() {
        *row = rng.link();
    }
    table[2][5] = table[0][5];
    SixAxisArm::new(Params::new(table, rng.next(0.5, 3.0), STANDARD_GRAVITY).unwrap())
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn closed_form_matches_the_six_axis_model_with_a_massless_wrist() {
    let mut rng = Rng(1);
    for _ in 0..50 {
        let arm = random_arm3(&mut rng);
        let mut table = [[0.0; 6]; 7];
        table[..4].copy_from_slice(&arm.params().table());
        let six = SixAxisArm::new(Params::new(table, arm.params().i1a, arm.params().g).unwrap());
        let q3: [f64; 3] = rng.angles();
        let qd3: [f64; 3] = rng.angles();
        let qdd3: [f64; 3] = rng.angles();
        let mut q = rng.angles::<6>();
        let mut qd = rng.angles::<6>();
        let mut qdd = rng.angles::<6>();
        q[..3].copy_from_slice(&q3);
        qd[..3].copy_from_slice(&qd3);
        qdd[..3].copy_from_slice(&qdd3);
        let (d, d6) = (arm.mass_matrix(&q3), six.mass_matrix(&q));
        let (c, c6) = (arm.coriolis(&q3, &qd3), six.coriolis(&q, &qd));
        let (g, g6) = (arm.gravity(&q3), six.gravity(&q));
        let tau = arm.inverse_dynamics(&q3, &qd3, &qdd3);
        let tau6 = six.inverse_dynamics(&q, &qd, &qdd);
        for i in 0..3 {
            for j in 0..3 {
                assert!(close(d[(i, j)], d6[(i, j)], 1e-13), "D{i}{j}");
                assert!(close(c[(i, j)], c6[(i, j)], 1e-13), "C{i}{j}");
            }
            assert!(close(g[i], g6[i], 1e-13), "g{i}");
            assert!(close(tau[i], tau6[i], 1e-12), "tau{i}");
        }
        let p = arm.potential_energy(&q3);
        assert!(close(p, six.potential_energy(&q), 1e-13));
    }
}

#[test]
fn design_residuals_are_the_model_coefficients() {
    let mut rng = Rng(2);
    for _ in 0..20 {
        let arm = random_arm3(&mut rng);
        let k = arm.coefficients();
        let r = residuals3(arm.params());
        let by = |name: &str| r.iter().find(|x| x.name == name).unwrap().value;
        assert!(close(by("eq9"), k.a23, 1e-14));
        assert!(close(-2.0 * by("eq9"), k.d11_x, 1e-14));
        assert!(close(by("eq11"), k.d11_s2, 1e-14));
        assert!(close(by("eq12"), k.d11_c3, 1e-14));
        assert!(close(by("eq14"), k.p2, 1e-14));
        assert!(close(by("eq15"), k.p3, 1e-14));
    }
}

/// `Ṁ − 2C` is skew-symmetric: Ṁ by central differences of D along q̇
/// (step 1e-6 rad: truncation ~1e-12·|D'''|, rounding ~1e-16·|D|/1e-6).
fn check_skew<const N: usize, M: Model<N>>(model: &M, q: [f64; N], qd: [f64; N]) {
    let h = 1e-6;
    let shifted = |s: f64| {
        let mut x = q;
        for (xi, wi) in x.iter_mut().zip(qd) {
            *xi += s * wi;
        }
        model.mass_matrix(&x)
    };
    let mdot = (shifted(h) - shifted(-h)) / (2.0 * h);
    let n = mdot - 2.0 * model.coriolis(&q, &qd);
    let scale = model.mass_matrix(&q).abs().max() * qd.iter().map(|x| x.abs()).fold(0.0, f64::max);
    let sym = n + n.transpose();
    assert!(sym.abs().max() <= 1e-7 * scale, "{sym}");
}

#[test]
fn mdot_minus_2c_is_skew_symmetric() {
    let mut rng = Rng(3);
    for _ in 0..20 {
        let arm = random_arm3(&mut rng);
        check_skew(&arm, rng.angles(), rng.angles());
        let six = random_six(&mut rng);
        check_skew(&six, rng.angles(), rng.angles());
    }
}

#[test]
fn mass_matrices_are_symmetric_positive_definite() {
    let mut rng = Rng(4);
    for _ in 0..50 {
        let d: Matrix3<f64> = random_arm3(&mut rng).mass_matrix(&rng.angles());
        assert_eq!(d, d.transpose());
        assert!(d.cholesky().is_some());
        let d6: Matrix6<f64> = random_six(&mut rng).mass_matrix(&rng.angles());
        assert_eq!(d6, d6.transpose());
        assert!(d6.cholesky().is_some());
    }
}

#[test]
fn table1_warns_about_links_2_3_and_4() {
    let issues = table1().params().non_physical_links();
    let links: Vec<&str> = issues.iter().map(|s| &s[..6]).collect();
    assert_eq!(links, ["link 2", "link 3", "link 4"], "{issues:?}");
    assert!(issues[2].contains("I_a = 2.4500 > I_t1 + I_t2 = 1.0000"));
}

#[test]
fn balancing_zeroes_the_mass_conditions() {
    let mut rng = Rng(5);
    for _ in 0..20 {
        let arm = random_arm3(&mut rng);
        for given in [
            Given::Rho5(rng.next(-0.3, 0.3)),
            Given::Rho4(rng.next(-0.3, 0.3)),
        ] {
            let b = Arm3::new(balance3(arm.params(), given).unwrap());
            for r in residuals3(b.params()) {
                if ["eq9", "eq14", "eq15"].contains(&r.name) {
                    assert!(r.value.abs() < 1e-12, "{r:?}");
                }
            }
            assert!(b.gravity(&rng.angles()).abs().max() < 1e-11);
        }
        let six = random_six(&mut rng);
        let b = SixAxisArm::new(balance6(six.params(), Given::Rho5(0.1)).unwrap());
        for r in residuals6(b.params()) {
            if ["eq23", "eq24", "eq25", "eq26", "eq27", "eq28"].contains(&r.name) {
                assert!(r.value.abs() < 1e-12, "{r:?}");
            }
        }
        assert!(b.gravity(&rng.angles()).abs().max() < 1e-11);
    }
}

#[test]
fn bad_parameters_name_the_column_and_link() {
    let mut t = TABLE1;
    t[1][3] = -15.0;
    let e = Params::new(t, 1.0, 9.8).unwrap_err();
    assert!(
        e.to_string().starts_with("m: element 1 (link 3) is -15"),
        "{e}"
    );
    t = TABLE1;
    t[3][0] = f64::NAN;
    match Params::new(t, 1.0, 9.8) {
        Err(Error::NonFinite {
            argument: "I_a",
            index: 3,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    t = TABLE1;
    t[2][5] = 0.5;
    assert!(Params::new(t, 1.0, 9.8)
        .unwrap_err()
        .to_string()
        .contains("a4 = a2"));
    assert!(Params::new(TABLE1, -1.0, 9.8).is_err());
    assert!(Params::new(TABLE1, 1.0, f64::INFINITY).is_err());
    let no_m3 = {
        let mut t = TABLE1;
        t[1][3] = 0.0;
        Params::new(t, 1.0, 9.8).unwrap()
    };
    assert!(balance3(&no_m3, Given::Rho5(0.0)).is_err());
    assert!(balance3(table1().params(), Given::Rho5(f64::NAN)).is_err());
}

#[test]
fn batches_do_not_depend_on_the_chunk_and_report_the_first_bad_row() {
    let arm = table1();
    let mut rng = Rng(6);
    let q: Vec<[f64; 3]> = (0..1000).map(|_| rng.angles()).collect();
    let qd: Vec<[f64; 3]> = (0..1000).map(|_| rng.angles()).collect();
    let qdd: Vec<[f64; 3]> = (0..1000).map(|_| rng.angles()).collect();
    let run = |chunk: usize, q: &[[f64; 3]]| {
        let mut out = vec![0.0; 3 * q.len()];
        evaluate(
            &arm,
            Quantity::InverseDynamics,
            &[q, &qd, &qdd],
            &mut out,
            chunk,
        )
        .map(|()| out)
    };
    let a = run(7, &q).unwrap();
    assert_eq!(a, run(4096, &q).unwrap());
    for (i, row) in a.chunks_exact(3).enumerate() {
        assert_eq!(row, arm.inverse_dynamics(&q[i], &qd[i], &qdd[i]));
    }
    let mut bad = q.clone();
    bad[700][2] = f64::NAN;
    bad[300][1] = f64::INFINITY;
    match run(7, &bad) {
        Err(Error::NonFinite {
            argument, index, ..
        }) => {
            assert_eq!((argument, index), ("q", 3 * 300 + 1));
        }
        other => panic!("{other:?}"),
    }
    let mut out = vec![0.0; 5];
    assert!(evaluate(&arm, Quantity::Gravity, &[&q], &mut out, 7).is_err());
}

/// A six-axis arm satisfying (19)–(28) and `I8t1 = I8t2`: balanced, then
/// the axial moments of links 8, 6, 2 and 3 solved from (19)–(22).
fn designed_six(rng: &mut Rng) -> SixAxisArm {
    let six = random_six(rng);
    let mut p = balance6(six.params(), Given::Rho5(rng.next(-0.2, 0.2))).unwrap();
    let l = &mut p.links;
    l[6].it2 = l[6].it1;
    l[5].ia = 0.1;
    l[6].ia = l[5].it2 + l[6].it2 - l[5].ia;
    let (m6, m7, m8) = (l[4].m, l[5].m, l[6].m);
    l[4].ia =
        l[4].it2 + l[5].it1 + l[6].it1 + m6 * l[4].rho * l[4].rho + (m7 + m8) * l[4].a * l[4].a
            - l[5].ia
            - l[6].ia;
    let (m4, m5) = (l[2].m, l[3].m);
    let (a2, a3, a5) = (l[0].a, l[1].a, l[3].a);
    l[0].ia =
        l[0].it2 + l[2].it2 + m4 * l[2].rho * l[2].rho + (m5 + m6 + m7 + m8) * a2 * a2 - l[2].ia;
    l[1].ia =
        l[1].it2 + l[3].it2 + m4 * a3 * a3 + m5 * l[3].rho * l[3].rho + (m6 + m7 + m8) * a5 * a5
            - l[3].ia;
    SixAxisArm::new(Params::new(p.table(), p.i1a, p.g).unwrap())
}

#[test]
fn designed_six_axis_arm_has_the_corrected_eq29() {
    let mut rng = Rng(7);
    for _ in 0..20 {
        let arm = designed_six(&mut rng);
        for r in residuals6(arm.params()) {
            assert!(r.value.abs() < 1e-12, "{r:?}");
        }
        let lin = design::linearized6(arm.params());
        let p = arm.params();
        let (i7t1, i8t1, i8a) = (p.link(7).it1, p.link(8).it1, p.link(8).ia);
        for _ in 0..20 {
            let q: [f64; 6] = rng.angles();
            let d = arm.mass_matrix(&q);
            let phi = q[2] + q[3];
            let mut want = Matrix6::from_diagonal(&nalgebra::Vector6::from_row_slice(&lin));
            want[(2, 3)] = lin[3];
            want[(0, 4)] = -(i7t1 + i8t1) * phi.cos();
            want[(0, 5)] = -i8a * phi.sin() * q[4].cos();
            want[(2, 5)] = -i8a * q[4].sin();
            want[(3, 5)] = -i8a * q[4].sin();
            want.fill_lower_triangle_with_upper_triangle();
            assert!((d - want).abs().max() < 1e-12, "{}", d - want);
            assert!(arm.gravity(&q).abs().max() < 1e-11);
        }
    }
}

#[test]
fn blocks_of_lanes_equal_one_sample_at_a_time_bitwise() {
    let arm = table1();
    let mut rng = Rng(8);
    let mut q: Vec<[f64; 3]> = (0..37).map(|_| rng.angles()).collect();
    q[3][1] = 2e6; // beyond the polynomial reduction: the standard library
    q[4][2] = -1e300;
    let qd: Vec<[f64; 3]> = (0..37).map(|_| rng.angles()).collect();
    let qdd: Vec<[f64; 3]> = (0..37).map(|_| rng.angles()).collect();
    let mut out = vec![0.0; 3 * 37];
    arm.inverse_dynamics_rows(&q, &qd, &qdd, &mut out);
    for (i, row) in out.chunks_exact(3).enumerate() {
        let one = arm.inverse_dynamics(&q[i], &qd[i], &qdd[i]);
        assert_eq!(
            row.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            one.map(f64::to_bits)
        );
    }
}

#[test]
fn the_first_bad_value_wins_whatever_the_chunk() {
    let arm = table1();
    let q = vec![[0.1; 3]; 100];
    let mut qd = q.clone();
    let mut qdd = q.clone();
    qd[40][2] = f64::NAN;
    qdd[40][0] = f64::NAN;
    qdd[10][1] = f64::INFINITY;
    for chunk in [1, 7, 64, 4096] {
        let mut out = vec![0.0; 300];
        match evaluate(
            &arm,
            Quantity::InverseDynamics,
            &[&q, &qd, &qdd],
            &mut out,
            chunk,
        ) {
            Err(Error::NonFinite {
                argument, index, ..
            }) => {
                assert_eq!((argument, index), ("qdd", 31), "chunk {chunk}")
            }
            other => panic!("{other:?}"),
        }
    }
    qdd[10][1] = 0.0;
    let mut out = vec![0.0; 300];
    match evaluate(
        &arm,
        Quantity::InverseDynamics,
        &[&q, &qd, &qdd],
        &mut out,
        7,
    ) {
        Err(Error::NonFinite {
            argument, index, ..
        }) => assert_eq!((argument, index), ("qd", 122)),
        other => panic!("{other:?}"),
    }
}
