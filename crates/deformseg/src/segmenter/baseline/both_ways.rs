//! Lin et al. (2011): Barbič's PCA method run forwards and on the reversed sequence, the two
//! sets of cuts united, cuts closer than the tolerance merged into their (rounded) mean.

use super::Features;
use super::pca::{self, PcaParams};

/// Boundaries (sorted, starting with 0) of PCA forwards ∪ PCA backwards.
pub fn segment(features: &Features, params: &PcaParams, tolerance: usize) -> Vec<usize> {
    let frames = features.frames();
    let forward = pca::segment(features, params);
    // A segment starting at c in the reversed sequence ends at frame M − 1 − c forwards, so
    // the forward segment after it starts at M − c.
    let backward = pca::segment(&features.reversed(), params)
        .into_iter()
        .filter(|&c| c > 0)
        .map(|c| frames - c);
    let mut all: Vec<usize> = forward.into_iter().chain(backward).collect();
    all.sort_unstable();
    merge_close(&all, tolerance)
}

/// Clusters of boundaries each within `tolerance` of the previous, replaced by their mean;
/// a cluster holding 0 stays at 0.
pub fn merge_close(sorted: &[usize], tolerance: usize) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    let mut cluster: Vec<usize> = Vec::new();
    let flush = |cluster: &mut Vec<usize>, out: &mut Vec<usize>| {
        if let Some(&first) = cluster.first() {
            let mean = (cluster.iter().sum::<usize>() as f64 / cluster.len() as f64).round();
            out.push(if first == 0 { 0 } else { mean as usize });
            cluster.clear();
        }
    };
    for &b in sorted {
        if cluster.last().is_some_and(|&last| b - last > tolerance) {
            flush(&mut cluster, &mut out);
        }
        cluster.push(b);
    }
    flush(&mut cluster, &mut out);
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_cuts_merge_into_their_mean() {
        assert_eq!(merge_close(&[0, 2, 30, 32, 34, 50], 3), vec![0, 32, 50]);
        assert_eq!(merge_close(&[0, 10], 3), vec![0, 10]);
    }
}
