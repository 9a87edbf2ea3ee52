//! Lanes: the arithmetic the geometry and force kernels are written in. A kernel is
//! generic over `L: Lanes` and processes `L::WIDTH` cells at once: `f64` is one cell
//! (used by measures and as the reference), `F64x8` eight cells side by side: as plain
//! arrays, which the compiler vectorises for the CPU the kernel is compiled for
//! (`portable::F64x8`, the portable kernel), in two 256-bit registers (`avx2::F64x8`,
//! the AVX2 kernel), or in one AVX-512 register (`avx512::F64x8`, the AVX-512 kernel).
//! See `crate::kernel` for how one is chosen.
//!
//! **Soundness by construction:** the AVX2 and AVX-512 lane types are private to this
//! module, and code generic over [`Lanes`] runs with them only through [`Entry::run`],
//! whose `Entry` is made only by checking the CPU ([`Entry::of`]). So safe code
//! elsewhere in the crate cannot make one of their values (nor reach `L::AVX512`'s
//! unsafe paths) on a CPU without their instructions: such code does not compile.
//!
//! **Invariant:** every operation is lane-wise IEEE arithmetic in the same order for
//! every width and type, so a batch of eight gives bit-identical results to eight
//! single cells, whichever kernel runs it.

use crate::error::Result;
use crate::kernel::Kernel;
use crate::layout::{PeriodicBox, Vec2, MAX_SIDES};
use std::ops::{Add, Div, Mul, Sub};

/// Code written once for every lane type (the step; tests that hold one kernel to
/// another), run in a kernel by [`Entry::run`].
pub(crate) trait LaneJob {
    type Output;
    /// The work in lane type `L`. Mark it `#[inline(always)]`, so that it is compiled
    /// into the kernel's entry with that entry's instructions.
    fn run<L: Lanes>(self) -> Self::Output;
}

/// A kernel this CPU has been checked to run: the only way into the AVX2 and AVX-512
/// lane types (its field is private, and [`Entry::of`] checks the CPU).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Entry {
    kernel: Kernel,
}

impl Entry {
    /// The entry of `kernel`, or an error naming what this CPU lacks.
    pub fn of(kernel: Kernel) -> Result<Entry> {
        Ok(Entry {
            kernel: kernel.check()?,
        })
    }

    pub fn kernel(self) -> Kernel {
        self.kernel
    }

    /// Runs `job` in this kernel: through a `#[target_feature]` function for AVX2 and
    /// AVX-512 (the job is inlined into it), directly for the portable lanes.
    #[inline(always)]
    pub fn run<J: LaneJob>(self, job: J) -> J::Output {
        match self.kernel {
            // SAFETY: an `Entry` holds only a kernel this CPU has (`Entry::of`).
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => unsafe { run_avx512(job) },
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => unsafe { run_avx2(job) },
            _ => job.run::<F64x8>(),
        }
    }
}

/// `job` with AVX-512 throughout: everything it calls on the hot path is
/// `#[inline(always)]`, so it is compiled with these features.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
fn run_avx512<J: LaneJob>(job: J) -> J::Output {
    job.run::<avx512::F64x8>()
}

/// `job` in two 256-bit registers per eight lanes, with fused multiply-adds.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_avx2<J: LaneJob>(job: J) -> J::Output {
    job.run::<avx2::F64x8>()
}

/// # Safety
/// An implementation whose operations need CPU features (intrinsics), or that sets
/// `AVX512`, must be private to this module and run only through [`Entry::run`], which
/// checks the CPU first.
pub unsafe trait Lanes:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    const WIDTH: usize;
    /// Values of this type exist only inside the AVX-512 kernel (the trait's safety
    /// contract), so code generic over it may use AVX-512 for its integer work too (ring
    /// edits, slot-table updates).
    const AVX512: bool = false;
    type Mask: Copy;
    type Index: Copy;

    fn splat(x: f64) -> Self;
    /// self · b + c with a single rounding (IEEE fused multiply-add: the same bits on
    /// every target, in hardware where there is FMA).
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// c − self · b with a single rounding (fused), i.e. fma(−self, b, c).
    fn neg_mul_add(self, b: Self, c: Self) -> Self;
    /// A first guess at 1/√x for x > 0 (relative error below 3.5 %), from the bits of x
    /// alone: `INV_SQRT_MAGIC − (bits(x) >> 1)`, read as an f64.
    fn inv_sqrt_seed(self) -> Self;
    /// 1/√x for x ≥ 0 to within a few ulps, with no divider: four Newton steps
    /// y ← y (3/2 − (x/2) y²) from `inv_sqrt_seed`. Built from +, − and × only, so every
    /// width and every target gives the same bits. At x = 0 it returns a large finite
    /// number (x · inv_sqrt(x) is then 0).
    #[inline(always)]
    fn inv_sqrt(self) -> Self {
        let three_halves = Self::splat(1.5);
        let half = Self::splat(0.5) * self;
        let mut y = self.inv_sqrt_seed();
        for _ in 0..4 {
            // (x/2 · y) first, so that x = 0 gives 3/2 and never 0 · ∞.
            y = y * (half * y).neg_mul_add(y, three_halves);
        }
        y
    }
    fn lt(self, other: Self) -> Self::Mask;
    fn gt(self, other: Self) -> Self::Mask;
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self;
    /// Lane-wise maximum (`other` where other > self).
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        Self::select(Self::gt(other, self), other, self)
    }
    fn abs(self) -> Self;
    /// The largest lane.
    #[inline(always)]
    fn max_lane(self) -> f64 {
        let mut out = [0.0; 8];
        self.store(&mut out);
        out[..Self::WIDTH]
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, <f64 as Lanes>::max)
    }
    /// Loads up to WIDTH consecutive values (missing lanes read 0).
    fn load(values: &[f64]) -> Self;
    /// Stores the WIDTH lanes into `out[..WIDTH]`.
    fn store(self, out: &mut [f64]);

    /// Bit i set where lane i of `mask` holds.
    fn bits(mask: Self::Mask) -> u8;
    /// Bit i set where lane i of `mask` holds and from_i < to_i.
    fn ordered_bits(mask: Self::Mask, from: Self::Index, to: Self::Index) -> u8;
    /// x and y of the indexed vertices.
    fn gather(positions: &[Vec2], index: Self::Index) -> (Self, Self);
    /// Each lane's n − 1 for an index n, and 0 for 0 (a cell's last slot from its number
    /// of sides, 0 for a lane with no cell).
    fn saturating_dec(index: Self::Index) -> Self::Index;
    /// Lane i of `rows[index_i]` (rows past the end read as the last row).
    fn pick(rows: &[Self; MAX_SIDES], index: Self::Index) -> Self;
    /// `WIDTH` indices from the start of `values`.
    fn load_index(values: &[u32]) -> Self::Index;
    /// `values[index_i]` in lane i.
    ///
    /// # Safety
    /// Every index must be inside `values`.
    unsafe fn gather_values(values: &[f64], index: Self::Index) -> Self;
    /// Writes lane i as the vector (x_i, y_i) into `out[i]`, for the `WIDTH` lanes.
    fn store_vec2(x: Self, y: Self, out: &mut [Vec2]);
}

/// The constant of the bit-level first guess at 1/√x for f64 (Lomont's, the f64
/// analogue of the well-known 0x5f3759df).
const INV_SQRT_MAGIC: u64 = 0x5FE6_EB50_C7B5_37A9;

// SAFETY: plain f64 arithmetic, no CPU features.
unsafe impl Lanes for f64 {
    const WIDTH: usize = 1;
    type Mask = bool;
    type Index = u32;

    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        f64::mul_add(self, b, c)
    }
    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        f64::mul_add(-self, b, c)
    }
    #[inline(always)]
    fn inv_sqrt_seed(self) -> Self {
        f64::from_bits(INV_SQRT_MAGIC.wrapping_sub(self.to_bits() >> 1))
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn select(mask: bool, yes: Self, no: Self) -> Self {
        if mask {
            yes
        } else {
            no
        }
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        if other > self {
            other
        } else {
            self
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max_lane(self) -> f64 {
        self
    }
    #[inline(always)]
    fn load(values: &[f64]) -> Self {
        values[0]
    }
    #[inline(always)]
    fn store(self, out: &mut [f64]) {
        out[0] = self;
    }
    #[inline(always)]
    fn bits(mask: bool) -> u8 {
        mask as u8
    }
    #[inline(always)]
    fn ordered_bits(mask: bool, from: u32, to: u32) -> u8 {
        (mask && from < to) as u8
    }
    #[inline(always)]
    fn gather(positions: &[Vec2], index: u32) -> (Self, Self) {
        let r = positions[index as usize];
        (r.x, r.y)
    }
    #[inline(always)]
    fn saturating_dec(index: u32) -> u32 {
        index.max(1) - 1
    }
    #[inline(always)]
    fn pick(rows: &[Self; MAX_SIDES], index: u32) -> Self {
        rows[(index as usize).min(MAX_SIDES - 1)]
    }
    #[inline(always)]
    fn load_index(values: &[u32]) -> u32 {
        values[0]
    }
    #[inline(always)]
    unsafe fn gather_values(values: &[f64], index: u32) -> Self {
        values[index as usize]
    }
    #[inline(always)]
    fn store_vec2(x: Self, y: Self, out: &mut [Vec2]) {
        out[0] = Vec2::new(x, y);
    }
}

/// The explicit Euler move r ← r + Δt f of every vertex, wrapped back into the box,
/// `L::WIDTH / 2` vertices at a time (x and y interleaved). Returns √2 times the
/// largest displacement component, a bound on the largest displacement.
#[inline(always)]
pub fn euler_move<L: Lanes>(positions: &mut [Vec2], forces: &[Vec2], dt: f64, bbox: &PeriodicBox) -> f64 {
    assert_eq!(positions.len(), forces.len());
    // SAFETY: a Vec2 is two contiguous f64 (nalgebra's column storage), so a slice of n
    // Vec2 is a slice of 2n f64 with the same alignment.
    let (r, f) = unsafe {
        (
            std::slice::from_raw_parts_mut(positions.as_mut_ptr() as *mut f64, 2 * positions.len()),
            std::slice::from_raw_parts(forces.as_ptr() as *const f64, 2 * forces.len()),
        )
    };
    let lengths: [f64; 8] = std::array::from_fn(|i| if i % 2 == 0 { bbox.lx } else { bbox.ly });
    let (box_len, zero, step) = (L::load(&lengths), L::splat(0.0), L::splat(dt));
    let mut largest = zero;
    let mut chunks = r.chunks_exact_mut(L::WIDTH).zip(f.chunks_exact(L::WIDTH));
    for (rc, fc) in &mut chunks {
        let d = step * L::load(fc);
        largest = largest.max(d.abs());
        let moved = L::load(rc) + d;
        // As PeriodicBox::wrap: subtract L at or past L, add L below 0.
        L::select(
            L::lt(moved, box_len),
            L::select(L::lt(moved, zero), moved + box_len, moved),
            moved - box_len,
        )
        .store(rc);
    }
    let mut largest = largest.max_lane();
    let done = r.len() / L::WIDTH * L::WIDTH;
    for i in done..r.len() {
        let d = dt * f[i];
        largest = <f64 as Lanes>::max(largest, d.abs());
        let l = if i % 2 == 0 { bbox.lx } else { bbox.ly };
        let moved = r[i] + d;
        r[i] = if moved >= l {
            moved - l
        } else if moved < 0.0 {
            moved + l
        } else {
            moved
        };
    }
    std::f64::consts::SQRT_2 * largest
}

/// The index methods of an eight-lane type whose `Index` is `[u32; 8]` (the portable and
/// AVX2 types: their indices are read lane by lane).
macro_rules! array_indices {
    () => {
        #[inline(always)]
        fn saturating_dec(index: [u32; 8]) -> [u32; 8] {
            index.map(|n| n.max(1) - 1)
        }
        #[inline(always)]
        fn load_index(values: &[u32]) -> [u32; 8] {
            values[..8].try_into().unwrap()
        }
    };
}

/// The eight-lane type every CPU can run.
pub use portable::F64x8;

pub mod portable {
    use super::*;

    /// Eight f64 lanes, as plain arrays (the compiler vectorises what it can).
    #[derive(Debug, Clone, Copy, PartialEq)]
    #[repr(C, align(64))]
    pub struct F64x8(pub [f64; 8]);

    macro_rules! lanewise {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F64x8 {
            type Output = F64x8;
            #[inline(always)]
            fn $method(self, o: F64x8) -> F64x8 {
                let mut out = [0.0; 8];
                for i in 0..8 {
                    out[i] = self.0[i] $op o.0[i];
                }
                F64x8(out)
            }
        }
    };
}
    lanewise!(Add, add, +);
    lanewise!(Sub, sub, -);
    lanewise!(Mul, mul, *);
    lanewise!(Div, div, /);

    // SAFETY: arrays of f64, no CPU features (the compiler vectorises them for the
    // kernel they are compiled into).
    unsafe impl Lanes for F64x8 {
        const WIDTH: usize = 8;
        type Mask = [bool; 8];
        type Index = [u32; 8];
        array_indices!();

        #[inline(always)]
        fn splat(x: f64) -> Self {
            F64x8([x; 8])
        }
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            F64x8(std::array::from_fn(|i| f64::mul_add(self.0[i], b.0[i], c.0[i])))
        }
        #[inline(always)]
        fn neg_mul_add(self, b: Self, c: Self) -> Self {
            F64x8(std::array::from_fn(|i| f64::mul_add(-self.0[i], b.0[i], c.0[i])))
        }
        #[inline(always)]
        fn inv_sqrt_seed(self) -> Self {
            F64x8(self.0.map(<f64 as Lanes>::inv_sqrt_seed))
        }
        #[inline(always)]
        fn lt(self, o: Self) -> [bool; 8] {
            std::array::from_fn(|i| self.0[i] < o.0[i])
        }
        #[inline(always)]
        fn gt(self, o: Self) -> [bool; 8] {
            std::array::from_fn(|i| self.0[i] > o.0[i])
        }
        #[inline(always)]
        fn select(mask: [bool; 8], yes: Self, no: Self) -> Self {
            F64x8(std::array::from_fn(|i| if mask[i] { yes.0[i] } else { no.0[i] }))
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            F64x8(std::array::from_fn(|i| <f64 as Lanes>::max(self.0[i], o.0[i])))
        }
        #[inline(always)]
        fn abs(self) -> Self {
            F64x8(self.0.map(f64::abs))
        }
        #[inline(always)]
        fn max_lane(self) -> f64 {
            self.0.into_iter().fold(f64::NEG_INFINITY, <f64 as Lanes>::max)
        }
        #[inline(always)]
        fn load(values: &[f64]) -> Self {
            if values.len() >= 8 {
                F64x8(values[..8].try_into().unwrap())
            } else {
                F64x8(std::array::from_fn(|i| values.get(i).copied().unwrap_or(0.0)))
            }
        }
        #[inline(always)]
        fn store(self, out: &mut [f64]) {
            out[..8].copy_from_slice(&self.0);
        }
        #[inline(always)]
        fn bits(mask: [bool; 8]) -> u8 {
            (0..8).fold(0, |bits, i| bits | (mask[i] as u8) << i)
        }
        #[inline(always)]
        fn ordered_bits(mask: [bool; 8], from: [u32; 8], to: [u32; 8]) -> u8 {
            (0..8).fold(0, |bits, i| bits | ((mask[i] && from[i] < to[i]) as u8) << i)
        }
        #[inline(always)]
        fn gather(positions: &[Vec2], index: [u32; 8]) -> (Self, Self) {
            let x = std::array::from_fn(|i| positions[index[i] as usize].x);
            let y = std::array::from_fn(|i| positions[index[i] as usize].y);
            (F64x8(x), F64x8(y))
        }
        #[inline(always)]
        fn pick(rows: &[Self; MAX_SIDES], index: [u32; 8]) -> Self {
            F64x8(std::array::from_fn(|i| {
                rows[(index[i] as usize).min(MAX_SIDES - 1)].0[i]
            }))
        }
        #[inline(always)]
        unsafe fn gather_values(values: &[f64], index: [u32; 8]) -> Self {
            F64x8(index.map(|i| values[i as usize]))
        }
        #[inline(always)]
        fn store_vec2(x: Self, y: Self, out: &mut [Vec2]) {
            for (i, r) in out[..8].iter_mut().enumerate() {
                *r = Vec2::new(x.0[i], y.0[i]);
            }
        }
    }
}

// The gathers of the AVX2 and AVX-512 lanes are scalar loads: on the AMD CPUs measured
// they beat the hardware gathers (`_mm256_i32gather_pd`, `_mm512_i32gather_pd`), which
// made the AVX-512 force pass twice as slow (ARCHITECTURE.md, "Where the time goes").

/// One vertex's (x, y) as one 128-bit load (bounds-checked).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn vertex_pair(positions: &[Vec2], i: u32) -> std::arch::x86_64::__m128d {
    let r: &Vec2 = &positions[i as usize];
    // SAFETY: a Vec2 is two contiguous f64 (and SSE2 is part of x86_64).
    unsafe { std::arch::x86_64::_mm_loadu_pd(r as *const Vec2 as *const f64) }
}

/// `values[index_i]` for eight indices.
///
/// # Safety
/// Every index must be inside `values`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn values_at(values: &[f64], index: [u32; 8]) -> [f64; 8] {
    // SAFETY: the caller's guarantee.
    std::array::from_fn(|lane| unsafe { *values.get_unchecked(index[lane] as usize) })
}

/// Eight f64 lanes in one AVX-512 register.
///
/// SAFETY (for every `unsafe` block below that only does register arithmetic): the type
/// is private to `lanes`, and code generic over `Lanes` runs with it only through
/// `Entry::run` for `Kernel::Avx512`, which exists only where the CPU has avx512f,
/// avx512vl, avx2 and fma (and this module's tests, which check the CPU first), so the
/// intrinsics' target features are present.
#[cfg(target_arch = "x86_64")]
mod avx512 {
    use super::{values_at, vertex_pair, Lanes};
    use crate::layout::{Vec2, MAX_SIDES};
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Sub};

    /// `repr(transparent)`: an array of them is an array of f64, which `pick` reads.
    #[derive(Debug, Clone, Copy)]
    #[repr(transparent)]
    pub struct F64x8(__m512d);

    macro_rules! op {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl $trait for F64x8 {
                type Output = F64x8;
                #[inline(always)]
                fn $method(self, o: F64x8) -> F64x8 {
                    F64x8(unsafe { $intrinsic(self.0, o.0) })
                }
            }
        };
    }
    op!(Add, add, _mm512_add_pd);
    op!(Sub, sub, _mm512_sub_pd);
    op!(Mul, mul, _mm512_mul_pd);
    op!(Div, div, _mm512_div_pd);

    // SAFETY: private to `lanes` and run only through `Entry::run` (see above).
    unsafe impl Lanes for F64x8 {
        const WIDTH: usize = 8;
        const AVX512: bool = true;
        type Mask = __mmask8;
        type Index = __m256i;

        #[inline(always)]
        fn splat(x: f64) -> Self {
            F64x8(unsafe { _mm512_set1_pd(x) })
        }
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            F64x8(unsafe { _mm512_fmadd_pd(self.0, b.0, c.0) })
        }
        #[inline(always)]
        fn neg_mul_add(self, b: Self, c: Self) -> Self {
            F64x8(unsafe { _mm512_fnmadd_pd(self.0, b.0, c.0) })
        }
        #[inline(always)]
        fn inv_sqrt_seed(self) -> Self {
            unsafe {
                let bits = _mm512_srli_epi64::<1>(_mm512_castpd_si512(self.0));
                let magic = _mm512_set1_epi64(super::INV_SQRT_MAGIC as i64);
                F64x8(_mm512_castsi512_pd(_mm512_sub_epi64(magic, bits)))
            }
        }
        #[inline(always)]
        fn lt(self, o: Self) -> __mmask8 {
            unsafe { _mm512_cmp_pd_mask::<_CMP_LT_OQ>(self.0, o.0) }
        }
        #[inline(always)]
        fn gt(self, o: Self) -> __mmask8 {
            unsafe { _mm512_cmp_pd_mask::<_CMP_GT_OQ>(self.0, o.0) }
        }
        #[inline(always)]
        fn select(mask: __mmask8, yes: Self, no: Self) -> Self {
            F64x8(unsafe { _mm512_mask_blend_pd(mask, no.0, yes.0) })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            F64x8(unsafe { _mm512_abs_pd(self.0) })
        }
        #[inline(always)]
        fn load(values: &[f64]) -> Self {
            if values.len() >= 8 {
                // SAFETY: at least eight values are readable.
                F64x8(unsafe { _mm512_loadu_pd(values.as_ptr()) })
            } else {
                let a: [f64; 8] = std::array::from_fn(|i| values.get(i).copied().unwrap_or(0.0));
                // SAFETY: `a` holds eight f64.
                F64x8(unsafe { _mm512_loadu_pd(a.as_ptr()) })
            }
        }
        #[inline(always)]
        fn store(self, out: &mut [f64]) {
            assert!(out.len() >= 8);
            // SAFETY: `out` has room for eight f64 (checked above).
            unsafe { _mm512_storeu_pd(out.as_mut_ptr(), self.0) }
        }
        #[inline(always)]
        fn bits(mask: __mmask8) -> u8 {
            mask
        }
        #[inline(always)]
        fn ordered_bits(mask: __mmask8, from: __m256i, to: __m256i) -> u8 {
            mask & unsafe { _mm256_cmplt_epu32_mask(from, to) }
        }
        #[inline(always)]
        fn gather(positions: &[Vec2], index: __m256i) -> (Self, Self) {
            let [p0, p1, p2, p3, p4, p5, p6, p7] = indices(index).map(|k| vertex_pair(positions, k));
            // SAFETY: register arithmetic (see the module's note).
            unsafe {
                // (x, y) of vertices 0 2 4 6 and 1 3 5 7, a vertex per 128-bit lane: the
                // lane-wise unpacks put x0 … x7 and y0 … y7 in order.
                let even = _mm512_insertf64x4::<1>(
                    _mm512_castpd256_pd512(_mm256_set_m128d(p2, p0)),
                    _mm256_set_m128d(p6, p4),
                );
                let odd = _mm512_insertf64x4::<1>(
                    _mm512_castpd256_pd512(_mm256_set_m128d(p3, p1)),
                    _mm256_set_m128d(p7, p5),
                );
                (
                    F64x8(_mm512_unpacklo_pd(even, odd)),
                    F64x8(_mm512_unpackhi_pd(even, odd)),
                )
            }
        }
        #[inline(always)]
        fn saturating_dec(index: __m256i) -> __m256i {
            // SAFETY: register arithmetic (see the module's note).
            unsafe {
                let one = _mm256_set1_epi32(1);
                _mm256_sub_epi32(_mm256_max_epu32(index, one), one)
            }
        }
        #[inline(always)]
        fn pick(rows: &[Self; MAX_SIDES], index: __m256i) -> Self {
            let i = indices(index);
            let base = rows.as_ptr() as *const f64;
            // SAFETY: the row is clamped below MAX_SIDES, so element 8 row + lane lies
            // inside the MAX_SIDES rows of eight f64.
            let v: [f64; 8] =
                std::array::from_fn(|lane| unsafe { *base.add(8 * (i[lane] as usize).min(MAX_SIDES - 1) + lane) });
            Self::load(&v)
        }
        #[inline(always)]
        fn load_index(values: &[u32]) -> __m256i {
            assert!(values.len() >= 8);
            // SAFETY: eight u32 are readable (checked above).
            unsafe { _mm256_loadu_si256(values.as_ptr() as *const __m256i) }
        }
        #[inline(always)]
        unsafe fn gather_values(values: &[f64], index: __m256i) -> Self {
            // SAFETY: the caller guarantees that every index is inside `values`.
            Self::load(&unsafe { values_at(values, indices(index)) })
        }
        #[inline(always)]
        fn store_vec2(x: Self, y: Self, out: &mut [Vec2]) {
            assert!(out.len() >= 8);
            // SAFETY: eight Vec2 (sixteen contiguous f64) are writable (checked above).
            unsafe {
                let low = _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11);
                let high = _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15);
                let p = out.as_mut_ptr() as *mut f64;
                _mm512_storeu_pd(p, _mm512_permutex2var_pd(x.0, low, y.0));
                _mm512_storeu_pd(p.add(8), _mm512_permutex2var_pd(x.0, high, y.0));
            }
        }
    }

    /// The eight indices of a vector, for scalar loads.
    #[inline(always)]
    fn indices(index: __m256i) -> [u32; 8] {
        let mut out = [0u32; 8];
        // SAFETY: `out` is eight u32.
        unsafe { _mm256_storeu_si256(out.as_mut_ptr() as *mut __m256i, index) };
        out
    }
}

/// Eight f64 lanes in two AVX2 registers (lanes 0–3, 4–7), with the gathers the force
/// pass makes written for AVX2: a vertex's (x, y) is one 128-bit load, and eight of them
/// are shuffled into the x and y halves.
///
/// SAFETY (for every `unsafe` block below that only does register arithmetic): the type
/// is private to `lanes`, and code generic over `Lanes` runs with it only through
/// `Entry::run` for `Kernel::Avx2`, which exists only where the CPU has avx2 and fma
/// (and this module's tests, which check the CPU first), so the intrinsics' target
/// features are present.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{values_at, vertex_pair, Lanes};
    use crate::layout::{Vec2, MAX_SIDES};
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Sub};

    #[derive(Debug, Clone, Copy)]
    pub struct F64x8(__m256d, __m256d);

    macro_rules! op {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl $trait for F64x8 {
                type Output = F64x8;
                #[inline(always)]
                fn $method(self, o: F64x8) -> F64x8 {
                    unsafe { F64x8($intrinsic(self.0, o.0), $intrinsic(self.1, o.1)) }
                }
            }
        };
    }
    op!(Add, add, _mm256_add_pd);
    op!(Sub, sub, _mm256_sub_pd);
    op!(Mul, mul, _mm256_mul_pd);
    op!(Div, div, _mm256_div_pd);

    /// Lanes 0–3 and 4–7 of a comparison: all ones where it holds.
    #[derive(Debug, Clone, Copy)]
    pub struct Mask(__m256d, __m256d);

    // SAFETY: private to `lanes` and run only through `Entry::run` (see above).
    unsafe impl Lanes for F64x8 {
        const WIDTH: usize = 8;
        type Mask = Mask;
        type Index = [u32; 8];
        array_indices!();

        #[inline(always)]
        fn splat(x: f64) -> Self {
            unsafe { F64x8(_mm256_set1_pd(x), _mm256_set1_pd(x)) }
        }
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            unsafe { F64x8(_mm256_fmadd_pd(self.0, b.0, c.0), _mm256_fmadd_pd(self.1, b.1, c.1)) }
        }
        #[inline(always)]
        fn neg_mul_add(self, b: Self, c: Self) -> Self {
            unsafe { F64x8(_mm256_fnmadd_pd(self.0, b.0, c.0), _mm256_fnmadd_pd(self.1, b.1, c.1)) }
        }
        #[inline(always)]
        fn inv_sqrt_seed(self) -> Self {
            F64x8(seed(self.0), seed(self.1))
        }
        #[inline(always)]
        fn lt(self, o: Self) -> Mask {
            compare::<_CMP_LT_OQ>(self, o)
        }
        #[inline(always)]
        fn gt(self, o: Self) -> Mask {
            compare::<_CMP_GT_OQ>(self, o)
        }
        #[inline(always)]
        fn select(mask: Mask, yes: Self, no: Self) -> Self {
            unsafe {
                F64x8(
                    _mm256_blendv_pd(no.0, yes.0, mask.0),
                    _mm256_blendv_pd(no.1, yes.1, mask.1),
                )
            }
        }
        #[inline(always)]
        fn abs(self) -> Self {
            unsafe {
                let magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
                F64x8(_mm256_and_pd(self.0, magnitude), _mm256_and_pd(self.1, magnitude))
            }
        }
        #[inline(always)]
        fn load(values: &[f64]) -> Self {
            let a: [f64; 8];
            let p = if values.len() >= 8 {
                values.as_ptr()
            } else {
                a = std::array::from_fn(|i| values.get(i).copied().unwrap_or(0.0));
                a.as_ptr()
            };
            // SAFETY: `p` points at eight readable f64.
            unsafe { F64x8(_mm256_loadu_pd(p), _mm256_loadu_pd(p.add(4))) }
        }
        #[inline(always)]
        fn store(self, out: &mut [f64]) {
            assert!(out.len() >= 8);
            // SAFETY: `out` has room for eight f64 (checked above).
            unsafe {
                _mm256_storeu_pd(out.as_mut_ptr(), self.0);
                _mm256_storeu_pd(out.as_mut_ptr().add(4), self.1);
            }
        }
        #[inline(always)]
        fn bits(mask: Mask) -> u8 {
            unsafe { (_mm256_movemask_pd(mask.0) | _mm256_movemask_pd(mask.1) << 4) as u8 }
        }
        #[inline(always)]
        fn ordered_bits(mask: Mask, from: [u32; 8], to: [u32; 8]) -> u8 {
            // One unsigned compare of eight u32 (a signed compare after flipping the sign
            // bits), not eight scalar ones: this runs for every junction of every batch.
            // SAFETY: `from` and `to` are eight u32 each.
            let ordered = unsafe {
                let flip = _mm256_set1_epi32(i32::MIN);
                let (from, to) = (
                    _mm256_loadu_si256(from.as_ptr() as *const __m256i),
                    _mm256_loadu_si256(to.as_ptr() as *const __m256i),
                );
                let to_above = _mm256_cmpgt_epi32(_mm256_xor_si256(to, flip), _mm256_xor_si256(from, flip));
                _mm256_movemask_ps(_mm256_castsi256_ps(to_above)) as u8
            };
            Self::bits(mask) & ordered
        }
        #[inline(always)]
        fn gather(positions: &[Vec2], index: [u32; 8]) -> (Self, Self) {
            let (x0, y0) = gather4(positions, [index[0], index[1], index[2], index[3]]);
            let (x1, y1) = gather4(positions, [index[4], index[5], index[6], index[7]]);
            (F64x8(x0, x1), F64x8(y0, y1))
        }
        #[inline(always)]
        fn pick(rows: &[Self; MAX_SIDES], index: [u32; 8]) -> Self {
            let mut out = [0.0; 8];
            for (i, o) in out.iter_mut().enumerate() {
                let mut row = [0.0; 8];
                rows[(index[i] as usize).min(MAX_SIDES - 1)].store(&mut row);
                *o = row[i];
            }
            Self::load(&out)
        }
        #[inline(always)]
        unsafe fn gather_values(values: &[f64], index: [u32; 8]) -> Self {
            // SAFETY: the caller guarantees that every index is inside `values`.
            Self::load(&unsafe { values_at(values, index) })
        }
        #[inline(always)]
        fn store_vec2(x: Self, y: Self, out: &mut [Vec2]) {
            store4(x.0, y.0, &mut out[..4]);
            store4(x.1, y.1, &mut out[4..8]);
        }
    }

    // Helpers are functions, not closures: a closure is not sure to be inlined into the
    // kernel, and outside it these intrinsics would be calls without AVX2.

    /// Lane-wise `a PREDICATE b` (an `_CMP_*` predicate).
    #[inline(always)]
    fn compare<const PREDICATE: i32>(a: F64x8, b: F64x8) -> Mask {
        unsafe {
            Mask(
                _mm256_cmp_pd::<PREDICATE>(a.0, b.0),
                _mm256_cmp_pd::<PREDICATE>(a.1, b.1),
            )
        }
    }

    /// `INV_SQRT_MAGIC − (bits(x) >> 1)` in each of four lanes.
    #[inline(always)]
    fn seed(x: __m256d) -> __m256d {
        unsafe {
            let bits = _mm256_srli_epi64::<1>(_mm256_castpd_si256(x));
            _mm256_castsi256_pd(_mm256_sub_epi64(_mm256_set1_epi64x(super::INV_SQRT_MAGIC as i64), bits))
        }
    }

    /// x and y of four vertices: their (x, y) pairs, 0 and 2, 1 and 3, side by side in
    /// two registers, unpacked.
    #[inline(always)]
    fn gather4(positions: &[Vec2], index: [u32; 4]) -> (__m256d, __m256d) {
        unsafe {
            let even = _mm256_set_m128d(vertex_pair(positions, index[2]), vertex_pair(positions, index[0]));
            let odd = _mm256_set_m128d(vertex_pair(positions, index[3]), vertex_pair(positions, index[1]));
            (_mm256_unpacklo_pd(even, odd), _mm256_unpackhi_pd(even, odd))
        }
    }

    /// Four lanes of x and y as four Vec2.
    #[inline(always)]
    fn store4(x: __m256d, y: __m256d, out: &mut [Vec2]) {
        assert!(out.len() >= 4);
        // SAFETY: four Vec2 (eight contiguous f64) are writable (checked above).
        unsafe {
            let p = out.as_mut_ptr() as *mut f64;
            // (x0 y0 x2 y2), (x1 y1 x3 y3) → (x0 y0 x1 y1), (x2 y2 x3 y3).
            let (lo, hi) = (_mm256_unpacklo_pd(x, y), _mm256_unpackhi_pd(x, y));
            _mm256_storeu_pd(p, _mm256_permute2f128_pd::<0x20>(lo, hi));
            _mm256_storeu_pd(p.add(4), _mm256_permute2f128_pd::<0x31>(lo, hi));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inv_sqrt_is_accurate_and_the_same_at_every_width() {
        // Junction lengths² span from far below ℓ_T1² to the box size².
        let xs: Vec<f64> = (0..4000)
            .map(|i| 1e-12 * 1.0137f64.powi(i))
            .chain([1.0, 4.0, 0.25])
            .collect();
        let mut worst: f64 = 0.0;
        for chunk in xs.chunks(8) {
            let mut lanes = [0.0; 8];
            F64x8::load(chunk).inv_sqrt().store(&mut lanes);
            for (&x, &y) in chunk.iter().zip(&lanes) {
                assert_eq!(y.to_bits(), x.inv_sqrt().to_bits(), "x = {x}");
                worst = worst.max((y * x.sqrt() - 1.0).abs());
            }
        }
        assert!(worst < 4.0 * f64::EPSILON, "relative error {worst}");
        assert_eq!(0.0 * 0.0f64.inv_sqrt(), 0.0);
        assert!(0.0f64.inv_sqrt().is_finite());
    }

    #[test]
    fn euler_move_wraps_like_the_box_and_is_the_same_at_every_width() {
        let bbox = PeriodicBox { lx: 3.0, ly: 2.0 };
        // 11 vertices (not a multiple of 4, so the scalar tail runs too), some pushed
        // across each edge of the box.
        let start: Vec<Vec2> = (0..11)
            .map(|i| Vec2::new(0.29 * i as f64 % 3.0, 0.37 * i as f64 % 2.0))
            .collect();
        let forces: Vec<Vec2> = (0..11)
            .map(|i| Vec2::new(40.0 * ((i % 3) as f64 - 1.0), -30.0 * ((i % 2) as f64)))
            .collect();
        let (mut one, mut eight) = (start.clone(), start.clone());
        let a = euler_move::<f64>(&mut one, &forces, 0.01, &bbox);
        let b = euler_move::<F64x8>(&mut eight, &forces, 0.01, &bbox);
        assert_eq!(a.to_bits(), b.to_bits());
        for ((p, q), (r, f)) in one.iter().zip(&eight).zip(start.iter().zip(&forces)) {
            assert_eq!((p.x.to_bits(), p.y.to_bits()), (q.x.to_bits(), q.y.to_bits()));
            assert_eq!(*p, bbox.wrap(r + 0.01 * f), "same as PeriodicBox::wrap");
            assert!((0.0..3.0).contains(&p.x) && (0.0..2.0).contains(&p.y));
        }
        assert!((a - std::f64::consts::SQRT_2 * 0.4).abs() < 1e-12);
    }

    /// The AVX2 and AVX-512 lanes (those this CPU has) against the portable ones,
    /// operation by operation, bit for bit (the whole step is checked under every kernel
    /// by the determinism guard's test).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_and_avx512_lanes_give_the_portable_bits() {
        use crate::kernel::Kernel;
        for kernel in [Kernel::Avx2, Kernel::Avx512] {
            if !kernel.available() {
                eprintln!("{kernel} skipped: this CPU lacks its instructions");
                continue;
            }
            // SAFETY: the CPU has the kernel's instructions (checked above).
            unsafe {
                match kernel {
                    Kernel::Avx2 => avx2_matches_portable(),
                    _ => avx512_matches_portable(),
                }
            }
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn avx2_matches_portable() {
        matches_portable::<avx2::F64x8>()
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
    fn avx512_matches_portable() {
        matches_portable::<avx512::F64x8>()
    }

    /// Lanes `A` against the portable lanes, operation by operation.
    #[inline(always)]
    fn matches_portable<A: Lanes>() {
        use portable::F64x8 as P;
        let bits = |a: A| {
            let mut out = [0.0; 8];
            a.store(&mut out);
            out.map(f64::to_bits)
        };
        let same = |a: A, p: P, what: &str| assert_eq!(bits(a), p.0.map(f64::to_bits), "{what}");
        let u = [0.3, -1.7, 2.5e-9, 0.0, -0.0, 7.25, -3.0e5, 1.0];
        let v = [1.1, 0.4, -2.5e-9, -0.0, 0.0, 7.25, 2.0, -1.0];
        let (a, b, p, q) = (A::load(&u), A::load(&v), P::load(&u), P::load(&v));
        same(a + b, p + q, "+");
        same(a - b, p - q, "−");
        same(a * b, p * q, "×");
        same(a / b, p / q, "÷");
        same(a.mul_add(b, a), p.mul_add(q, p), "fma");
        same(a.neg_mul_add(b, a), p.neg_mul_add(q, p), "−fma");
        same((a * a).inv_sqrt(), (p * p).inv_sqrt(), "1/√x");
        same(a.max(b), p.max(q), "max");
        same(a.abs(), p.abs(), "abs");
        same(A::select(A::lt(a, b), a, b), P::select(P::lt(p, q), p, q), "select");
        assert_eq!(A::bits(A::gt(a, b)), P::bits(P::gt(p, q)));
        // Equal pairs, and indices past i32::MAX (the AVX2 compare is signed inside).
        for (from, to) in [
            ([3, 1, 4, 1, 5, 9, 2, 6], [2, 7, 1, 8, 2, 8, 1, 8]),
            (
                [u32::MAX, 0, 1 << 31, 7, (1 << 31) - 1, 1 << 31, 0, 5],
                [0, u32::MAX, 7, 7, 1 << 31, (1 << 31) - 1, 0, 6],
            ),
        ] {
            for (ours, theirs) in [
                (A::lt(a, b), P::lt(p, q)),
                (
                    A::lt(a, a + a.abs() + A::splat(1.0)),
                    P::lt(p, p + p.abs() + P::splat(1.0)),
                ),
            ] {
                assert_eq!(
                    A::ordered_bits(ours, A::load_index(&from), A::load_index(&to)),
                    P::ordered_bits(theirs, from, to)
                );
            }
        }
        assert_eq!(a.max_lane().to_bits(), p.max_lane().to_bits());
        same(A::load(&u[..5]), P::load(&u[..5]), "short load");
        // Gathers of vertices and values, and the interleaved store.
        let positions: Vec<Vec2> = (0..20).map(|i| Vec2::new(0.1 * i as f64, -0.3 * i as f64)).collect();
        let index = [19, 0, 7, 7, 3, 12, 1, 18];
        let ((ax, ay), (px, py)) = (
            A::gather(&positions, A::load_index(&index)),
            P::gather(&positions, index),
        );
        same(ax, px, "gather x");
        same(ay, py, "gather y");
        let (mut one, mut two) = (vec![Vec2::zeros(); 8], vec![Vec2::zeros(); 8]);
        A::store_vec2(ax, ay, &mut one);
        P::store_vec2(px, py, &mut two);
        assert_eq!(one, two);
        let values: Vec<f64> = (0..20).map(|i| i as f64 * 0.5).collect();
        // SAFETY: every index is below 20.
        same(
            unsafe { A::gather_values(&values, A::load_index(&index)) },
            unsafe { P::gather_values(&values, index) },
            "values",
        );
        let rows_a: [A; MAX_SIDES] = std::array::from_fn(|k| A::splat(k as f64) + a);
        let rows_p: [P; MAX_SIDES] = std::array::from_fn(|k| P::splat(k as f64) + p);
        same(A::pick(&rows_a, A::load_index(&index)), P::pick(&rows_p, index), "pick");
        // A closing junction's last slot from the side counts, 0 for a lane with no cell.
        let sides = [0, 1, 2, 5, 0, MAX_SIDES as u32, 7, 3];
        let last = [0, 0, 1, 4, 0, MAX_SIDES as u32 - 1, 6, 2];
        assert_eq!(P::saturating_dec(sides), last);
        same(
            A::pick(&rows_a, A::saturating_dec(A::load_index(&sides))),
            P::pick(&rows_p, last),
            "last slot",
        );
        // The move, with its scalar tail.
        let bbox = PeriodicBox { lx: 3.0, ly: 2.0 };
        let start: Vec<Vec2> = (0..11)
            .map(|i| Vec2::new(0.29 * i as f64 % 3.0, 0.37 * i as f64 % 2.0))
            .collect();
        let forces: Vec<Vec2> = (0..11)
            .map(|i| Vec2::new(40.0 * ((i % 3) as f64 - 1.0), -30.0))
            .collect();
        let (mut one, mut two) = (start.clone(), start);
        let moved = (
            euler_move::<A>(&mut one, &forces, 0.01, &bbox),
            euler_move::<P>(&mut two, &forces, 0.01, &bbox),
        );
        assert_eq!(moved.0.to_bits(), moved.1.to_bits());
        assert_eq!(one, two);
    }
}
