//! What the two fuzz drivers (`driver.rs`, FMI 2.0, and `driver_fmi3.rs`,
//! FMI 3.0) share about their input: the cursor they read a program from
//! (each driver adds its own readers of numbers and value references), and
//! the seeded mutation their replay tests make of the hand-written seeds.

#![allow(dead_code)]

/// A cursor over the fuzz input; reads past the end give `None`.
pub struct Input<'a> {
    pub data: &'a [u8],
}

impl<'a> Input<'a> {
    pub fn u8(&mut self) -> Option<u8> {
        let (&b, rest) = self.data.split_first()?;
        self.data = rest;
        Some(b)
    }

    pub fn bytes(&mut self, n: usize) -> Option<&'a [u8]> {
        if self.data.len() < n {
            return None;
        }
        let (head, rest) = self.data.split_at(n);
        self.data = rest;
        Some(head)
    }

    pub fn u16(&mut self) -> Option<u16> {
        Some(u16::from_le_bytes(self.bytes(2)?.try_into().ok()?))
    }

    pub fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.bytes(4)?.try_into().ok()?))
    }
}

/// A mutation of `seed` as libFuzzer's first mutations would be, from the
/// pseudo-random bytes `r` (at least 3): a byte changed to, inserted as, or
/// removed at a place `r[0]` picks (`r[1]` says which), the byte `r[2]`.
pub fn mutate(seed: &[u8], r: &[u8]) -> Vec<u8> {
    let mut s = seed.to_vec();
    let at = usize::from(r[0]) * s.len() / 256;
    match r[1] % 3 {
        0 => s[at] = r[2],
        1 => s.insert(at, r[2]),
        _ => {
            s.remove(at);
        }
    }
    s
}
