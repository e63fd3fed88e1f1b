//! Sampling designs: where sample number `i` of `n` sits, as a pure function of `(seed, i, n)`.
//!
//! Nothing is stored per sample, so memory does not grow with `n`, and any thread or shard
//! computes the same sample `i`. Each sample has its own ChaCha8 stream (key from the seed,
//! stream number = the sample index): a counter-based generator, no shared state.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::Distribution as _;
use serde::{Deserialize, Serialize};

/// How the samples are placed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// Independent draws (rand_distr samplers).
    MonteCarlo,
    /// Latin hypercube: each input's range cut into `n` equiprobable strata, one sample in each,
    /// strata paired across inputs by independent random permutations.
    LatinHypercube,
    /// Owen-scrambled Sobol sequence (Burley 2020), mapped through each input's inverse CDF.
    Sobol,
}

impl Sampling {
    /// The name users type.
    pub fn name(self) -> &'static str {
        match self {
            Sampling::MonteCarlo => "monte-carlo",
            Sampling::LatinHypercube => "latin-hypercube",
            Sampling::Sobol => "sobol",
        }
    }
}

/// Largest number of inputs a Sobol design takes: twice this (the Sobol indices' second
/// matrix) must stay within the sequence's 256 dimensions.
pub const MAX_SOBOL_INPUTS: usize = (sobol_burley::NUM_DIMENSIONS / 2) as usize;

/// Samples per scrambled Sobol block: the crate supports 2^16 indices per seed, so longer
/// designs are consecutive blocks, each independently scrambled (randomised QMC replicates).
const SOBOL_BLOCK: u64 = 1 << 16;

/// The random stream of sample `index` (stream `index` of the key derived from `seed`).
pub fn stream(seed: u64, index: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    rng
}

/// A 32-bit key for a dimension or block, mixed from the seed (SplitMix64 finaliser).
fn key(seed: u64, salt: u64) -> u32 {
    let mut z = seed
        .wrapping_add(0x9e37_79b9_7f4a_7c15)
        .wrapping_add(salt.wrapping_mul(0xbf58_476d_1ce4_e5b9));
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    (z ^ (z >> 31)) as u32
}

/// A random permutation of `0..len` evaluated at `i` without storing it (Kensler 2013,
/// "Correlated Multi-Jittered Sampling", hash-based permutation with cycle walking). Each round
/// is a bijection of `0..=w` (`w + 1` the next power of two), so walking the cycle from `i < len`
/// meets a value below `len` within `w + 1` steps: the loop is bounded.
pub fn permute(i: u32, len: u32, p: u32) -> u32 {
    debug_assert!(i < len);
    let mut w = len.wrapping_sub(1);
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    let mut x = i;
    for _ in 0..=(w as u64) {
        x ^= p;
        x = x.wrapping_mul(0xe170_893d);
        x ^= p >> 16;
        x ^= (x & w) >> 4;
        x ^= p >> 8;
        x = x.wrapping_mul(0x0929_eb3f);
        x ^= p >> 23;
        x ^= (x & w) >> 1;
        x = x.wrapping_mul(1 | p >> 27);
        x = x.wrapping_mul(0x6935_fa69);
        x ^= (x & w) >> 11;
        x = x.wrapping_mul(0x74dc_b303);
        x ^= (x & w) >> 2;
        x = x.wrapping_mul(0x9e50_1cc3);
        x ^= (x & w) >> 2;
        x = x.wrapping_mul(0xc860_a3df);
        x &= w;
        x ^= x >> 5;
        if x < len {
            break;
        }
    }
    ((x as u64 + p as u64) % len as u64) as u32
}

/// Unit numbers in (0, 1) of sample `index` of `n`, dimensions `first..first + count`
/// (a stratified design: Latin hypercube or Sobol). `rng` is the sample's stream (jitter).
pub fn unit_point<R: Rng>(
    method: Sampling,
    seed: u64,
    n: u64,
    index: u64,
    first: usize,
    count: usize,
    rng: &mut R,
) -> Vec<f64> {
    let jitter = |rng: &mut R| -> f64 { rand_distr::StandardUniform.sample(rng) };
    let open = |u: f64| u.clamp(f64::MIN_POSITIVE, 1.0 - f64::EPSILON / 2.0);
    (first..first + count)
        .map(|d| match method {
            Sampling::LatinHypercube => {
                let len = n.min(u32::MAX as u64) as u32;
                let stratum = permute(index as u32, len, key(seed, d as u64 + 1));
                open((stratum as f64 + jitter(rng)) / len as f64)
            }
            Sampling::Sobol => {
                let block = index / SOBOL_BLOCK;
                let i = (index % SOBOL_BLOCK) as u32;
                let scramble = key(seed, (block << 16) ^ 0x5_0b01);
                let u = sobol_burley::sample(i, d as u32, scramble) as f64;
                // The crate's values are multiples of 2^-24: a uniform jitter inside that cell
                // keeps the stratification and gives full double precision (and no exact 0).
                open(u + jitter(rng) * (1.0 / (1u64 << 24) as f64))
            }
            Sampling::MonteCarlo => open(jitter(rng)),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permute_is_a_permutation() {
        for len in [1u32, 2, 7, 64, 1000] {
            let mut seen = vec![false; len as usize];
            for i in 0..len {
                let j = permute(i, len, 0xdead_beef) as usize;
                assert!(!seen[j]);
                seen[j] = true;
            }
        }
    }

    #[test]
    fn latin_hypercube_fills_every_stratum_once() {
        let n = 500u64;
        let mut seen = vec![0u32; n as usize];
        for i in 0..n {
            let mut rng = stream(7, i);
            let u = unit_point(Sampling::LatinHypercube, 7, n, i, 0, 2, &mut rng);
            seen[(u[1] * n as f64) as usize] += 1;
        }
        assert!(seen.iter().all(|&c| c == 1));
    }

    #[test]
    fn streams_depend_only_on_seed_and_index() {
        let a: f64 = rand_distr::StandardUniform.sample(&mut stream(1, 5));
        let b: f64 = rand_distr::StandardUniform.sample(&mut stream(1, 5));
        let c: f64 = rand_distr::StandardUniform.sample(&mut stream(1, 6));
        assert_eq!(a, b);
        assert_ne!(a, c);
    }
}
