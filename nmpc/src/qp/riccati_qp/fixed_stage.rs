//! One stage of the backward Riccati sweep at compile-time sizes (`FixedDims<NX, NU>`, no
//! rate weights, so the augmented state is `dx`): the recursion of the module docs of
//! [`super`] on `nalgebra` matrices of fixed size, which unroll, where
//! [`RiccatiQp::sweep_stage_any`] loops over run-time sizes.
//!
//! The fixed inputs `W` are eliminated as in the run-time kernel, `h_F <- h_F + H_uu[F, W]
//! du_W` and `h_s <- h_s + H_us[W, :]^T du_W`. `H_FF` is then factored in place of the whole
//! `H_uu` with the rows and columns of `W` replaced by the identity and the right-hand sides
//! of `W` by zero: its Cholesky factor is that of `H_FF` with unit rows for `W` (no product
//! couples a fixed row with a free one), so the solution holds `K_F`, `k_F` on the free rows
//! and zeros on the fixed ones.

use super::{FixedDims, RiccatiQp};
use crate::qp::Bound;
use nalgebra::{SMatrix, SVector};

/// Stage `i` of the sweep; `false` if `H_FF` is not positive definite.
pub(super) fn sweep_stage<const NX: usize, const NU: usize>(
    s: &mut RiccatiQp<FixedDims<NX, NU>>,
    i: usize,
    x: &[f64],
) -> bool {
    let (nn, nm) = (NX * NX, NX * NU);
    let p = SMatrix::<f64, NX, NX>::from_row_slice(&s.pm[(i + 1) * nn..(i + 2) * nn]);
    let pvec = SVector::<f64, NX>::from_column_slice(&s.pv[(i + 1) * NX..(i + 2) * NX]);
    let a = SMatrix::<f64, NX, NX>::from_row_slice(&s.aa[i * nn..(i + 1) * nn]);
    let b = SMatrix::<f64, NX, NU>::from_row_slice(&s.ba[i * nm..(i + 1) * nm]);
    let pa = p * a;
    let bt = b.transpose();
    let huu = SMatrix::<f64, NU, NU>::from_row_slice(&s.ra[i * NU * NU..(i + 1) * NU * NU])
        + bt * (p * b);
    let hus = SMatrix::<f64, NU, NX>::from_row_slice(&s.sa[i * nm..(i + 1) * nm]) + bt * pa;
    let mut hu = SVector::<f64, NU>::from_column_slice(&s.rv[i * NU..(i + 1) * NU]) + bt * pvec;
    let mut p_i =
        SMatrix::<f64, NX, NX>::from_row_slice(&s.qa[i * nn..(i + 1) * nn]) + a.transpose() * pa;
    let mut pv_i =
        SVector::<f64, NX>::from_column_slice(&s.qv[i * NX..(i + 1) * NX]) + a.transpose() * pvec;
    for j in 0..NU {
        s.curvature = s.curvature.max(huu[(j, j)].abs());
    }
    // Fixed inputs as known terms, then masked out of the factorisation.
    let working = &s.working[i * NU..(i + 1) * NU];
    let stage_x = &x[i * NU..(i + 1) * NU];
    let mut h_ff = huu;
    let mut rhs = hus;
    for j in (0..NU).filter(|&j| working[j] != Bound::Free) {
        hu += huu.column(j) * stage_x[j];
        pv_i += hus.row(j).transpose() * stage_x[j];
    }
    let mut rhs_u = hu;
    for j in (0..NU).filter(|&j| working[j] != Bound::Free) {
        h_ff.row_mut(j).fill(0.0);
        h_ff.column_mut(j).fill(0.0);
        h_ff[(j, j)] = 1.0;
        rhs.row_mut(j).fill(0.0);
        rhs_u[j] = 0.0;
    }
    let Some(chol) = h_ff.cholesky() else {
        return false;
    };
    let gain = -chol.solve(&rhs);
    let feed = -chol.solve(&rhs_u);
    // P <- H_ss + H_us[F, :]^T K_F, p <- h_s + H_us[F, :]^T k_F (K, k are zero on W).
    p_i += hus.transpose() * gain;
    pv_i += hus.transpose() * feed;
    for r in 0..NX {
        for c in 0..NX {
            s.pm[i * nn + r * NX + c] = p_i[(r, c)];
        }
        s.pv[i * NX + r] = pv_i[r];
    }
    for j in 0..NU {
        for c in 0..NX {
            s.gain[(i * NU + j) * NX + c] = gain[(j, c)];
        }
        s.feed[i * NU + j] = if working[j] == Bound::Free {
            feed[j]
        } else {
            stage_x[j]
        };
    }
    true
}
