//! Seeded random polynomial systems for the benchmarks and the scaling table: `x' = A x +
//! B u + (all quadratic monomials in x) + (x_i³ terms) + (x_i u_j terms)`, `Q = I`, `R = I`.

use nalgebra::DMatrix;
use pamkit_hjb::PolySystem;
use pamkit_poly::Poly;

/// Splitmix64 in `[-1, 1)`.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}

/// A random `n`-state, `m`-input problem (stabilisable with probability one).
pub fn random_system(n: usize, m: usize, seed: u64) -> PolySystem {
    let mut rng = Rng(seed);
    let total = n + m;
    let unit = |k: usize, j: usize| {
        let mut e = vec![0u32; total];
        e[k] += 1;
        e[j] += 1;
        e
    };
    let dynamics = (0..n)
        .map(|_| {
            let mut terms = Vec::new();
            for j in 0..total {
                let mut e = vec![0u32; total];
                e[j] = 1;
                terms.push((e, rng.next()));
            }
            for j in 0..n {
                for k in j..n {
                    terms.push((unit(j, k), 0.3 * rng.next()));
                }
                let mut e = vec![0u32; total];
                e[j] = 3;
                terms.push((e, 0.1 * rng.next()));
                for k in 0..m {
                    terms.push((unit(j, n + k), 0.1 * rng.next()));
                }
            }
            Poly::from_terms(total, terms).expect("valid exponents")
        })
        .collect();
    PolySystem::new(
        m,
        dynamics,
        DMatrix::identity(n, n),
        DMatrix::identity(m, m),
        None,
        None,
    )
    .expect("valid random system")
}
