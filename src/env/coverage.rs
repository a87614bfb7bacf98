//! The coverage grid (SPEC §3): square cells of `cell` metres; a cell is covered once its centre
//! has been within the sensor range of the UAV. Each grid row is one 128-bit word, so marking the
//! sensor disc costs one interval mask per row it spans, not one test per cell.

use super::geometry::Vec2;

/// `BELOW[n]`: the n lowest bits set, so that cells `lo..hi` of a row are
/// `BELOW[hi] & !BELOW[lo]`.
const BELOW: [u128; 129] = {
    let mut t = [0u128; 129];
    let mut n = 1;
    while n <= 128 {
        t[n] = u128::MAX >> (128 - n);
        n += 1;
    }
    t
};

#[derive(Clone, Debug)]
pub struct Coverage {
    rows: Vec<u128>,
    /// Scratch: the first cell of the disc on each row it spans, and one past its last.
    lo: Vec<i32>,
    hi: Vec<i32>,
    covered: u32,
    side: usize,
    cell_bits: u64,
}

impl Coverage {
    /// An empty grid of `side` × `side` cells (`side` ≤ 128).
    pub fn new(side: usize, cell: f64) -> Self {
        assert!(
            (1..=128).contains(&side),
            "grid side {side} outside 1..=128"
        );
        Self {
            rows: vec![0; side],
            lo: vec![0; side],
            hi: vec![0; side],
            covered: 0,
            side,
            cell_bits: cell.to_bits(),
        }
    }

    pub fn clear(&mut self) {
        self.rows.iter_mut().for_each(|r| *r = 0);
        self.covered = 0;
    }

    fn cell(&self) -> f64 {
        f64::from_bits(self.cell_bits)
    }

    /// Marks every cell whose centre is within `range` of `p`; returns how many were new.
    ///
    /// Works in cell units with cell (i, j)'s centre at (i, j): per row the covered cells are the
    /// interval |i − x| ≤ √(r² − (j − y)²), one mask. Compiled twice, the same bits either way:
    /// with AVX2 (and SSE4.1's rounding, POPCNT) where the CPU has them, the first pass then four
    /// rows at a time (the hot spot of the simulator); else for any CPU.
    pub fn mark(&mut self, p: Vec2, range: f64) -> u32 {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("popcnt")
        {
            // SAFETY: the CPU has the instructions `mark_avx2` is compiled for.
            return unsafe { self.mark_avx2(p, range) };
        }
        self.mark_any(p, range)
    }

    /// `mark_any` compiled with AVX2, SSE4.1 and POPCNT; the same result bit for bit (no
    /// instruction here fuses a multiply and an add, and rounding is exact either way).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,sse4.1,popcnt")]
    unsafe fn mark_avx2(&mut self, p: Vec2, range: f64) -> u32 {
        self.mark_any(p, range)
    }

    // `max(0.0).min(…)`, not `clamp`: `max` turns a NaN into 0, `clamp` would keep it.
    #[allow(clippy::manual_clamp)]
    #[inline(always)]
    fn mark_any(&mut self, p: Vec2, range: f64) -> u32 {
        let inv = 1.0 / self.cell();
        let last = self.side as i64 - 1;
        let (x, y, r) = (p.x * inv - 0.5, p.y * inv - 0.5, range * inv);
        let (j_lo, j_hi) = (ceil(y - r).max(0), floor(y + r).min(last));
        if j_lo > j_hi {
            return 0;
        }
        let rows = (j_hi - j_lo + 1) as usize;
        // Pass 1, branch-free so that it vectorizes: each row's interval of cells [lo, hi)
        // (empty where lo >= hi). A row the disc only grazes (r² − dy² < 0) has h = 0 and would
        // mark the cell under x, which is within range only if exactly on the circle: the exact
        // predicate empties it otherwise.
        let (mut lo, mut hi) = (std::mem::take(&mut self.lo), std::mem::take(&mut self.hi));
        let right = last as f64;
        for (k, (lo, hi)) in lo[..rows].iter_mut().zip(&mut hi[..rows]).enumerate() {
            let dy = (j_lo + k as i64) as f64 - y;
            let h = (r * r - dy * dy).max(0.0).sqrt();
            let grazes = h == 0.0 && dy * dy > r * r;
            let first = (x - h).ceil().max(0.0).min(128.0);
            // One past the last cell.
            let end = if grazes {
                0.0
            } else {
                (x + h).floor().min(right) + 1.0
            };
            let end = end.max(0.0).min(128.0);
            // SAFETY: both are whole numbers in [0, 128] (`max` turns a NaN into 0), which i32
            // holds; the bounds change no interval of a UAV inside the arena.
            (*lo, *hi) = unsafe { (first.to_int_unchecked(), end.to_int_unchecked()) };
        }
        // Pass 2: one interval mask per row, `BELOW[end] & !BELOW[start]`.
        let mut new = 0;
        let spanned = &mut self.rows[j_lo as usize..=j_hi as usize];
        for ((row, &lo), &hi) in spanned.iter_mut().zip(&lo[..rows]).zip(&hi[..rows]) {
            if lo >= hi {
                continue;
            }
            let mask = BELOW[hi as usize] & !BELOW[lo as usize];
            new += (mask & !*row).count_ones();
            *row |= mask;
        }
        (self.lo, self.hi) = (lo, hi);
        self.covered += new;
        new
    }

    /// Cells covered so far.
    pub fn covered(&self) -> u32 {
        self.covered
    }

    /// Covered fraction of the grid, in [0, 1].
    pub fn fraction(&self) -> f64 {
        f64::from(self.covered) / (self.side * self.side) as f64
    }

    /// Whether the cell in column `i`, row `j` is covered.
    pub fn is_covered(&self, i: usize, j: usize) -> bool {
        self.rows[j] >> i & 1 == 1
    }
}

/// ⌊x⌋ for |x| well inside the i64 range.
fn floor(x: f64) -> i64 {
    let t = x as i64;
    t - i64::from((t as f64) > x)
}

/// ⌈x⌉ for |x| well inside the i64 range.
fn ceil(x: f64) -> i64 {
    let t = x as i64;
    t + i64::from((t as f64) < x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Marks by testing every cell centre: the definition the word-per-row form must equal.
    fn brute_force(points: &[Vec2], range: f64) -> Vec<bool> {
        let mut grid = vec![false; 80 * 80];
        for p in points {
            for j in 0..80 {
                for i in 0..80 {
                    let c = Vec2::new((i as f64 + 0.5) * 10.0, (j as f64 + 0.5) * 10.0);
                    if (c - *p).norm() <= range {
                        grid[j * 80 + i] = true;
                    }
                }
            }
        }
        grid
    }

    #[test]
    fn integer_rounding_matches_floor_and_ceil() {
        for x in [-3.5, -3.0, -0.2, 0.0, 0.2, 2.0, 2.7, 79.999] {
            assert_eq!(floor(x), x.floor() as i64, "{x}");
            assert_eq!(ceil(x), x.ceil() as i64, "{x}");
        }
    }

    #[test]
    fn marks_exactly_the_cells_whose_centres_are_in_range() {
        let points = [
            Vec2::new(400.0, 400.0),
            Vec2::new(12.3, 787.0),
            Vec2::new(405.0, 400.0),
            Vec2::new(799.9, 0.1),
        ];
        let mut cov = Coverage::new(80, 10.0);
        let mut total = 0;
        for p in points {
            total += cov.mark(p, 200.0);
        }
        let expected = brute_force(&points, 200.0);
        for j in 0..80 {
            for i in 0..80 {
                assert_eq!(
                    cov.is_covered(i, j),
                    expected[j * 80 + i],
                    "cell ({i}, {j})"
                );
            }
        }
        assert_eq!(total as usize, expected.iter().filter(|&&c| c).count());
        assert_eq!(cov.covered(), total);
    }

    /// The AVX2 build of the marking (where this CPU has it) and the portable one cover the
    /// same cells and count the same, step for step, across the arena and past its edges.
    #[test]
    fn both_builds_of_the_marking_agree_cell_for_cell() {
        use rand::Rng as _;
        let mut rng = crate::rng::Streams::new(0, "coverage-builds").get(0);
        let (mut dispatched, mut portable) = (Coverage::new(80, 10.0), Coverage::new(80, 10.0));
        for step in 0..20_000 {
            if step % 500 == 0 {
                dispatched.clear();
                portable.clear();
            }
            let p = Vec2::new(rng.gen_range(-30.0..830.0), rng.gen_range(-30.0..830.0));
            let range = if step % 7 == 0 {
                200.0
            } else {
                rng.gen_range(0.0..260.0)
            };
            assert_eq!(
                dispatched.mark(p, range),
                portable.mark_any(p, range),
                "step {step}"
            );
            assert_eq!(dispatched.rows, portable.rows, "step {step}");
        }
    }

    #[test]
    fn increments_count_only_new_cells() {
        let mut cov = Coverage::new(80, 10.0);
        let first = cov.mark(Vec2::new(400.0, 400.0), 200.0);
        let disc = brute_force(&[Vec2::new(400.0, 400.0)], 200.0);
        assert_eq!(first as usize, disc.iter().filter(|&&c| c).count());
        assert_eq!(
            cov.mark(Vec2::new(400.0, 400.0), 200.0),
            0,
            "same place, nothing new"
        );
        // Moving 10 m right uncovers one new cell per row the disc spans, near its right edge.
        let step = cov.mark(Vec2::new(410.0, 400.0), 200.0);
        assert!(step > 30 && step < 45, "{step}");
        assert!((cov.fraction() - f64::from(first + step) / 6400.0).abs() < 1e-12);
    }
}
