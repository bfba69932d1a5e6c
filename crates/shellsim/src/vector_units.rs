//! Work compiled for the widest vector units of the CPU it runs on: the integration loops of
//! the shell code (`run`, `stepper`) are [`Kernel`]s handed to [`on_vector_units`].

/// Work that [`on_vector_units`] runs in a copy compiled for the vector units of the CPU it
/// finds at run time.
///
/// The copy holds only what is inlined into it, so `run` is `#[inline(always)]` and so are
/// the hot functions it reaches (the fused KDK pass, the insertion sort, the block-step
/// passes); what is not inlined runs as compiled for baseline x86-64.
pub(crate) trait Kernel {
    /// What the work returns.
    type Output;
    /// Does the work.
    fn run(self) -> Self::Output;
}

/// Runs `work` compiled for AVX-512 (F and VL) or AVX2, whichever is the widest the CPU has,
/// else as compiled (baseline x86-64 in a portable build).
///
/// A build for one machine (`-C target-cpu=native`) needs no detection, but one built to be
/// copied (a wheel, a cluster's login node) must not assume the vector units of the build
/// machine. Results are bit-identical between the copies: the same IEEE operations in the
/// same order, in wider registers (Rust never contracts a·b + c into an FMA).
#[allow(unsafe_code)]
pub(crate) fn on_vector_units<K: Kernel>(work: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        if has!("avx512f") && has!("avx512vl") {
            // SAFETY: `with_avx512` needs AVX-512F and VL, found on this CPU just above.
            return unsafe { with_avx512(work) };
        }
        if has!("avx2") {
            // SAFETY: `with_avx2` needs AVX2, found on this CPU just above.
            return unsafe { with_avx2(work) };
        }
    }
    work.run()
}

/// `work` compiled with AVX-512F and VL enabled (the unsigned 64-bit maxima of the step
/// criteria become one instruction).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl")]
fn with_avx512<K: Kernel>(work: K) -> K::Output {
    work.run()
}

/// `work` compiled with AVX2 (and the AVX it implies) enabled.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn with_avx2<K: Kernel>(work: K) -> K::Output {
    work.run()
}
