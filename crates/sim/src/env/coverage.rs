//! The coverage grid (SPEC §3): square cells of `cell` metres; a cell is covered once its centre
//! has been within the sensor range of the UAV. Each grid row is one 128-bit word, so marking the
//! sensor disc costs one interval mask per row it spans, not one test per cell.

use super::geometry::Vec2;

/// `WHOLE[k]` = k as f64, so that a row's offset `j_lo + k` is one vector add away (exact: whole
/// numbers far below 2⁵³), not a conversion per row.
const WHOLE: [f64; 128] = {
    let mut t = [0.0; 128];
    let mut k = 0;
    while k < 128 {
        t[k] = k as f64;
        k += 1;
    }
    t
};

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
    /// Two passes: each spanned row's interval of cells (`spans`), then one interval mask per
    /// row. Built twice, the same bits either way: with AVX2 where the CPU has it (the hot spot
    /// of the simulator), else for any CPU.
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

    /// The marking with AVX2 (and SSE4.1's rounding, POPCNT): the same first pass compiled for
    /// them, so that it computes four rows' spans at a time, and the second pass written with
    /// AVX2's variable shifts, two rows to a register. The same cells and count as `mark_any`,
    /// bit for bit (no instruction fuses a multiply and an add, rounding is exact either way,
    /// and the masks are integers).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,sse4.1,popcnt")]
    unsafe fn mark_avx2(&mut self, p: Vec2, range: f64) -> u32 {
        // SAFETY: the CPU has the instructions `fill_avx2` is compiled for.
        self.mark_with(p, range, |rows, lo, hi| unsafe { fill_avx2(rows, lo, hi) })
    }

    /// The marking for any CPU.
    fn mark_any(&mut self, p: Vec2, range: f64) -> u32 {
        self.mark_with(p, range, fill_any)
    }

    /// Both passes, the second by `fill`; inlined into each build so that the first pass is
    /// compiled with that build's instructions.
    #[inline(always)]
    fn mark_with(
        &mut self,
        p: Vec2,
        range: f64,
        fill: impl FnOnce(&mut [u128], &[i32], &[i32]) -> u32,
    ) -> u32 {
        let Some(spanned) = self.spans(p, range) else {
            return 0;
        };
        let rows = spanned.len();
        let new = fill(&mut self.rows[spanned], &self.lo[..rows], &self.hi[..rows]);
        self.covered += new;
        new
    }

    /// Pass 1 of the marking: the grid rows the disc spans (`None` where it spans none), and
    /// in `lo`/`hi` from index 0 each spanned row's interval of cells `[lo, hi)` (empty where
    /// lo >= hi). Branch-free, so that it vectorizes.
    ///
    /// Works in cell units with cell (i, j)'s centre at (i, j): per row the covered cells are
    /// the interval |i − x| ≤ √(r² − (j − y)²). A row the disc only grazes (r² − dy² < 0) has
    /// h = 0 and would mark the cell under x, which is within range only if exactly on the
    /// circle: the exact predicate empties it otherwise.
    // `max(0.0).min(…)`, not `clamp`: `max` turns a NaN into 0, `clamp` would keep it.
    #[allow(clippy::manual_clamp)]
    #[inline(always)]
    fn spans(&mut self, p: Vec2, range: f64) -> Option<std::ops::Range<usize>> {
        let inv = 1.0 / self.cell();
        let last = self.side as i64 - 1;
        let (x, y, r) = (p.x * inv - 0.5, p.y * inv - 0.5, range * inv);
        let (j_lo, j_hi) = (ceil(y - r).max(0), floor(y + r).min(last));
        if j_lo > j_hi {
            return None;
        }
        let rows = (j_hi - j_lo + 1) as usize;
        let right = last as f64;
        let first_row = j_lo as f64;
        for ((lo, hi), &k) in self.lo[..rows]
            .iter_mut()
            .zip(&mut self.hi[..rows])
            .zip(&WHOLE[..rows])
        {
            let dy = (first_row + k) - y;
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
        Some(j_lo as usize..j_hi as usize + 1)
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

/// Pass 2 of the marking: ORs cells `lo[k]..hi[k]` into `rows[k]`; returns how many were new.
fn fill_any(rows: &mut [u128], lo: &[i32], hi: &[i32]) -> u32 {
    let mut new = 0;
    for ((row, &lo), &hi) in rows.iter_mut().zip(lo).zip(hi) {
        if lo >= hi {
            continue;
        }
        let mask = BELOW[hi as usize] & !BELOW[lo as usize];
        new += (mask & !*row).count_ones();
        *row |= mask;
    }
    new
}

/// `fill_any` on AVX2, four rows an iteration (the rest as `fill_any`). A row is two 64-bit
/// lanes, cells 0–63 and 64–127; a lane's mask is `(!0 << a) & !(!0 << b)` with its own ends
/// `a`, `b` (the row's less 64 for the upper lane, at least 0), where a shift of 64 or more
/// gives 0, so that an empty interval (lo >= hi) is an empty mask with no branch. New cells are
/// counted a byte at a time from a 16-entry table of nibble counts.
///
/// # Safety
/// The CPU has AVX2 and SSE4.1; `lo` and `hi` hold `rows.len()` values in [0, 128].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,sse4.1,popcnt")]
unsafe fn fill_avx2(rows: &mut [u128], lo: &[i32], hi: &[i32]) -> u32 {
    use std::arch::x86_64::*;
    assert!(lo.len() == rows.len() && hi.len() == rows.len());
    let quads = rows.len() / 4;
    let mut total = 0u64;
    // SAFETY: every load and store below stays within the first `4·quads` values of `rows`,
    // `lo` and `hi` (unaligned accesses); the CPU has the instructions (the caller vouches).
    unsafe {
        let ones = _mm256_set1_epi64x(-1);
        // Each lane pair (lower, upper) of a row: subtract 0 for cells 0–63, 64 for 64–127.
        let halves = _mm_setr_epi32(0, 64, 0, 64);
        let zero = _mm_setzero_si128();
        let nibble = _mm256_set1_epi8(0x0f);
        let counts = _mm256_setr_epi8(
            0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2,
            3, 3, 4,
        );
        let mut sums = _mm256_setzero_si256();
        // The shift counts of two rows' four lanes, from two (`spread`) of four row ends.
        let lanes =
            |ends: __m128i| _mm256_cvtepu32_epi64(_mm_max_epi32(_mm_sub_epi32(ends, halves), zero));
        for q in 0..quads {
            let k = 4 * q;
            let lo4 = _mm_loadu_si128(lo.as_ptr().add(k).cast());
            let hi4 = _mm_loadu_si128(hi.as_ptr().add(k).cast());
            for (pair, (lo2, hi2)) in [
                (_mm_unpacklo_epi32(lo4, lo4), _mm_unpacklo_epi32(hi4, hi4)),
                (_mm_unpackhi_epi32(lo4, lo4), _mm_unpackhi_epi32(hi4, hi4)),
            ]
            .into_iter()
            .enumerate()
            {
                let mask = _mm256_andnot_si256(
                    _mm256_sllv_epi64(ones, lanes(hi2)),
                    _mm256_sllv_epi64(ones, lanes(lo2)),
                );
                let at = rows.as_mut_ptr().add(k + 2 * pair).cast::<__m256i>();
                let row = _mm256_loadu_si256(at);
                let new = _mm256_andnot_si256(row, mask);
                let low = _mm256_shuffle_epi8(counts, _mm256_and_si256(new, nibble));
                let high = _mm256_shuffle_epi8(
                    counts,
                    _mm256_and_si256(_mm256_srli_epi16(new, 4), nibble),
                );
                sums = _mm256_add_epi64(
                    sums,
                    _mm256_sad_epu8(_mm256_add_epi8(low, high), _mm256_setzero_si256()),
                );
                _mm256_storeu_si256(at, _mm256_or_si256(row, mask));
            }
        }
        let mut lanes_sum = [0u64; 4];
        _mm256_storeu_si256(lanes_sum.as_mut_ptr().cast(), sums);
        total += lanes_sum.iter().sum::<u64>();
    }
    let done = 4 * quads;
    let rest = fill_any(&mut rows[done..], &lo[done..], &hi[done..]);
    // At most 128 × 128 cells.
    total as u32 + rest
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
    /// same cells and count the same, step for step, across the arena and past its edges, on
    /// the paper's grid, on the widest grid (both 64-cell lanes of a row, the 128th cell) and
    /// on one of a few rows, with discs from none to every row.
    #[test]
    fn both_builds_of_the_marking_agree_cell_for_cell() {
        use rand::Rng as _;
        let mut rng = crate::rng::Streams::new(0, "coverage-builds").get(0);
        for (side, cell) in [(80, 10.0), (128, 6.25), (7, 800.0 / 7.0)] {
            let (mut dispatched, mut portable) =
                (Coverage::new(side, cell), Coverage::new(side, cell));
            for step in 0..20_000 {
                if step % 500 == 0 {
                    dispatched.clear();
                    portable.clear();
                }
                let p = Vec2::new(rng.gen_range(-30.0..830.0), rng.gen_range(-30.0..830.0));
                let range = match step % 7 {
                    0 => 200.0,
                    1 => rng.gen_range(0.0..1200.0),
                    _ => rng.gen_range(0.0..260.0),
                };
                assert_eq!(
                    dispatched.mark(p, range),
                    portable.mark_any(p, range),
                    "side {side}, step {step}"
                );
                assert_eq!(dispatched.rows, portable.rows, "side {side}, step {step}");
            }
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
