#pragma once
// SG_HD marks functions that must compile for both the host and a CUDA device, so the contact
// laws can be shared by the CPU loop and a later GPU kernel.
#if defined(__CUDACC__)
#define SG_HD __host__ __device__
#else
#define SG_HD
#endif

// SG_FORCE_INLINE: a law that must be inlined into its caller, so that a loop over a batch of
// contacts (integrate/pair_batch.hpp) vectorises as one body.
#if defined(__GNUC__) || defined(__clang__)
#define SG_FORCE_INLINE [[gnu::always_inline]]
#else
#define SG_FORCE_INLINE
#endif

// SG_PREFETCH_W(p): a hint that the cache line at p is about to be read and written (no effect on
// results; nothing where the compiler has no such builtin).
#if defined(__GNUC__) || defined(__clang__)
#define SG_PREFETCH_W(p) __builtin_prefetch((p), 1, 3)
#else
#define SG_PREFETCH_W(p) ((void)(p))
#endif
