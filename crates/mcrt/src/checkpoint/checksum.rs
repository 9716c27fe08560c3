//! The checksum of the checkpoint format.

/// The checksum of the format: four lanes over 8-byte little-endian words, 32 bytes a step,
/// `lane = rotl(lane ^ word · K1, 31) · K2`; the last partial block is padded with zeros;
/// the lanes and the byte length are folded with a 64-bit finaliser. Every step is a
/// bijection of the lane for a fixed word and of the word for a fixed lane, so any change
/// confined to one word is always detected, and a truncation changes the length.
#[derive(Clone, Debug)]
pub struct Checksum {
    lanes: [u64; 4],
    block: [u8; 32],
    fill: usize,
    len: u64,
}

const K1: u64 = 0x9e37_79b9_7f4a_7c15;
const K2: u64 = 0xc2b2_ae3d_27d4_eb4f;

impl Default for Checksum {
    fn default() -> Self {
        Self::new()
    }
}

impl Checksum {
    pub fn new() -> Self {
        Checksum { lanes: [K1, K2, !K1, !K2], block: [0; 32], fill: 0, len: 0 }
    }

    #[inline]
    fn step(lanes: &mut [u64; 4], b: &[u8]) {
        for (i, lane) in lanes.iter_mut().enumerate() {
            let mut w = [0u8; 8];
            w.copy_from_slice(&b[8 * i..8 * i + 8]);
            *lane = (*lane ^ u64::from_le_bytes(w).wrapping_mul(K1)).rotate_left(31).wrapping_mul(K2);
        }
    }

    pub fn update(&mut self, mut data: &[u8]) {
        self.len += data.len() as u64;
        if self.fill > 0 {
            let take = (32 - self.fill).min(data.len());
            self.block[self.fill..self.fill + take].copy_from_slice(&data[..take]);
            self.fill += take;
            data = &data[take..];
            if self.fill < 32 {
                return;
            }
            let b = self.block;
            Self::step(&mut self.lanes, &b);
            self.fill = 0;
        }
        let mut blocks = data.chunks_exact(32);
        for b in &mut blocks {
            Self::step(&mut self.lanes, b);
        }
        let rest = blocks.remainder();
        self.block[..rest.len()].copy_from_slice(rest);
        self.fill = rest.len();
    }

    pub fn finish(mut self) -> u64 {
        if self.fill > 0 {
            self.block[self.fill..].fill(0);
            let b = self.block;
            Self::step(&mut self.lanes, &b);
        }
        let mut h = self.len;
        for lane in self.lanes {
            h = crate::sampling::rng::mix64(h ^ lane).wrapping_mul(K1);
        }
        crate::sampling::rng::mix64(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checksum_does_not_depend_on_how_the_bytes_are_split() {
        let data: Vec<u8> = (0..1000u32).map(|i| (i * 7 + i / 13) as u8).collect();
        let mut whole = Checksum::new();
        whole.update(&data);
        let whole = whole.finish();
        for step in [1, 5, 31, 32, 33, 100] {
            let mut c = Checksum::new();
            for part in data.chunks(step) {
                c.update(part);
            }
            assert_eq!(c.finish(), whole, "split every {step} bytes");
        }
        // a changed byte, an appended zero and a dropped byte all change it
        let mut other = data.clone();
        other[500] ^= 1;
        let sum = |d: &[u8]| {
            let mut c = Checksum::new();
            c.update(d);
            c.finish()
        };
        assert_ne!(sum(&other), whole);
        let mut longer = data.clone();
        longer.push(0);
        assert_ne!(sum(&longer), whole);
        assert_ne!(sum(&data[..999]), whole);
    }
}
