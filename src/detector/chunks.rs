//! The records' readback split into chunks, each copied in a submission of its own, so the host
//! converts one chunk while the GPU copies the next: at millions of records the copy over PCIe
//! takes about as long as the conversion (H200, Newton's two sheets in one submission: a 16.2 ms
//! wait, of which the frame alone 5.2, then 16.0 ms converting; README).

use super::readback::{Lens, RECORD_BYTES};

/// Chunks a split readback takes: each costs a submission and a wait.
pub const READBACK_CHUNKS: usize = 8;

/// Which records of each list every chunk holds: chunk `k` of list `i` holds records
/// `[k * per[i], min((k + 1) * per[i], lens[i]))`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Split {
    pub chunks: usize,
    per: Lens,
    lens: Lens,
}

impl Split {
    /// Every record in one chunk.
    pub fn one(lens: Lens) -> Self {
        Self {
            chunks: 1,
            per: lens,
            lens,
        }
    }

    /// [`READBACK_CHUNKS`] chunks when the records are more than `above` bytes, else one.
    pub fn new(lens: Lens, above: Option<u64>) -> Self {
        let bytes: u64 = lens.iter().zip(RECORD_BYTES).map(|(n, b)| n * b).sum();
        if above.is_none_or(|a| bytes <= a) {
            return Self::one(lens);
        }
        let chunks = READBACK_CHUNKS as u64;
        Self {
            chunks: chunks as usize,
            per: lens.map(|n| n.div_ceil(chunks)),
            lens,
        }
    }

    /// First record of each list in chunk `k`, and how many it holds.
    pub fn chunk(&self, k: usize) -> (Lens, Lens) {
        let k = k as u64;
        let start: Lens = std::array::from_fn(|i| (k * self.per[i]).min(self.lens[i]));
        let len = std::array::from_fn(|i| ((k + 1) * self.per[i]).min(self.lens[i]) - start[i]);
        (start, len)
    }

    /// [`Split::chunk`]'s counts cut to the first `need` records of each list (what the caller
    /// reads of chunk `k`).
    pub fn wanted(&self, k: usize, need: &Lens) -> Lens {
        let (start, len) = self.chunk(k);
        std::array::from_fn(|i| len[i].min(need[i].saturating_sub(start[i])))
    }

    /// Whether chunk `k` holds none of the first `need` records.
    pub fn past(&self, k: usize, need: &Lens) -> bool {
        self.wanted(k, need).iter().all(|&n| n == 0)
    }
}

#[cfg(test)]
mod tests {
    use super::super::readback::LISTS;
    use super::*;

    #[test]
    fn chunks_cover_every_record_once_in_order() {
        let mut lens = [0u64; LISTS];
        lens[1] = 1_000_003;
        lens[2] = 2_500_001;
        lens[7] = 17;
        let split = Split::new(lens, Some(8 << 20));
        assert_eq!(split.chunks, READBACK_CHUNKS);
        let mut next = [0u64; LISTS];
        for k in 0..split.chunks {
            let (start, len) = split.chunk(k);
            assert_eq!(start, next, "chunk {k} starts where the last ended");
            for i in 0..LISTS {
                next[i] += len[i];
            }
        }
        assert_eq!(next, lens);
        let need = lens.map(|n| n / 3);
        let wanted: u64 = (0..split.chunks).map(|k| split.wanted(k, &need)[2]).sum();
        assert_eq!(wanted, need[2]);
        assert!(split.past(READBACK_CHUNKS - 1, &need));
        assert_eq!(Split::new(lens, None), Split::one(lens));
        assert_eq!(Split::new(lens, Some(200 << 20)), Split::one(lens));
        assert_eq!(Split::new([64; LISTS], Some(0)).chunks, READBACK_CHUNKS);
    }
}
