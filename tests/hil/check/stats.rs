//! Small statistics for the report.

/// Nearest-rank percentile `p` (0..=1) of `v`, sorted in place; `None` when empty.
pub fn percentile(v: &mut [u64], p: f64) -> Option<u64> {
    if v.is_empty() {
        return None;
    }
    v.sort_unstable();
    let idx = ((p * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1;
    Some(v[idx])
}

/// The median spacing of consecutive times, µs; `None` with fewer than two.
pub fn median_spacing(times: &[u64]) -> Option<u64> {
    let mut d: Vec<u64> = times
        .windows(2)
        .map(|w| w[1].saturating_sub(w[0]))
        .collect();
    percentile(&mut d, 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank() {
        let mut v = vec![5, 1, 4, 2, 3];
        assert_eq!(percentile(&mut v, 0.5), Some(3));
        assert_eq!(percentile(&mut v, 1.0), Some(5));
        assert_eq!(percentile(&mut [], 0.5), None);
        assert_eq!(median_spacing(&[0, 70, 142, 214]), Some(72));
    }
}
