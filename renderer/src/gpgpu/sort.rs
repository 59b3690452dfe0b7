//! Bitonic sort (Batcher): the compare-exchange network the sort kernels run, on the CPU, with
//! the same index arithmetic as `shaders-glsl/ch17/sort-local.comp` and `sort-global.comp`, so the schedule can be tested
//! without a GPU. The input is padded to a power of two with `u32::MAX` (sorted to the end).

/// The padded length: the next power of two ≥ `n` (1 for n = 0).
pub fn padded_len(n: usize) -> usize {
    n.max(1).next_power_of_two()
}

/// The (k, j) stages of the network for `len` (a power of two) elements: for k = 2, 4, …,
/// len, j = k/2, k/4, …, 1.
pub fn stages(len: usize) -> Vec<(usize, usize)> {
    let mut s = Vec::new();
    let mut k = 2;
    while k <= len {
        let mut j = k / 2;
        while j >= 1 {
            s.push((k, j));
            j /= 2;
        }
        k *= 2;
    }
    s
}

/// Invocation `t` of stage (k, j) compares elements `lo` and `lo + j`, ascending when
/// `lo & k == 0`: the pair index t is split around bit j.
pub fn pair(t: usize, j: usize) -> usize {
    2 * j * (t / j) + t % j
}

/// Sorts `keys` ascending by the network (padding internally).
pub fn bitonic_sort(keys: &[u32]) -> Vec<u32> {
    let len = padded_len(keys.len());
    let mut v = keys.to_vec();
    v.resize(len, u32::MAX);
    for (k, j) in stages(len) {
        for t in 0..len / 2 {
            let lo = pair(t, j);
            let hi = lo + j;
            let ascending = lo & k == 0;
            if (v[lo] > v[hi]) == ascending {
                v.swap(lo, hi);
            }
        }
    }
    v.truncate(keys.len());
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpgpu::{keys, Pattern};

    #[test]
    fn the_network_sorts_every_pattern_and_odd_length() {
        for n in [0usize, 1, 2, 3, 7, 64, 1000, 1025] {
            for p in [
                Pattern::Random,
                Pattern::Equal,
                Pattern::Sorted,
                Pattern::Reverse,
            ] {
                let k = keys(n, p, 1 << 32, 7);
                let mut want = k.clone();
                want.sort_unstable();
                assert_eq!(bitonic_sort(&k), want, "n={n} {p:?}");
            }
        }
    }

    #[test]
    fn stage_count_is_log_squared() {
        // log2(len)·(log2(len)+1)/2 stages.
        assert_eq!(stages(1024).len(), 55);
        assert!(stages(1).is_empty());
        assert_eq!(pair(5, 4), 9);
    }
}
