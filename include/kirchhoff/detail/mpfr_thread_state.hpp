#pragma once
/// \file
/// The per-thread state behind kirchhoff::Mpfr (mpfr_backend.hpp): the calling thread's working
/// precision in bits, and the thread's cache of the limbs of destroyed numbers.

#include <cstdint>  // before mpfr.h: mpfr_get_sj / mpfr_set_sj
#include <new>

#include <mpfr.h>

namespace kirchhoff {

/// Working precision of a thread that never set one (that of double).
inline constexpr int kMpfrDefaultBits = 53;

namespace detail {

// The library is built position-independent: without this, every access of a thread_local goes
// through __tls_get_addr, a few per cent of a 256-bit state evaluation. Initial-exec is the model
// of a library linked into the program or loaded with it; the thread-local data here are three
// words, which glibc's reserve of static TLS also holds for a library loaded later (dlopen).
#if defined(__GNUC__) && !defined(__INTEL_COMPILER)
#define KIRCHHOFF_TLS_MODEL __attribute__((tls_model("initial-exec")))
#else
#define KIRCHHOFF_TLS_MODEL
#endif

/// The calling thread's working precision in bits (the storage behind MpfrPrecisionGuard).
inline mpfr_prec_t& mpfr_thread_precision() noexcept {
  thread_local mpfr_prec_t bits KIRCHHOFF_TLS_MODEL = kMpfrDefaultBits;
  return bits;
}

/// A per-thread cache of the limbs of destroyed numbers, handed to the next new numbers of the
/// same size instead of a free and a malloc (mpfr_init2 and mpfr_clear of every temporary would
/// take about a fifth of a 256-bit state evaluation): a few stacks, one per limb count. A number destroyed in
/// another thread than the one that made it goes to that thread's cache (the limbs come from
/// GMP's allocator either way). At thread exit the cache is freed and closed (MpfrLimbCacheCleaner).
/// A number of another limb count while four others are cached, or past 32 of one count, is freed.
struct MpfrLimbCache {
  static constexpr int kSizes = 4;
  static constexpr int kDepth = 32;
  struct Stack {
    long limbs = 0;  ///< limb count of the numbers in this stack
    int count = 0;
    __mpfr_struct slots[kDepth];
  };
  Stack stacks[kSizes];

  static long limbs_of(mpfr_prec_t p) noexcept { return static_cast<long>((p - 1) / GMP_NUMB_BITS) + 1; }

  /// x becomes a cached number set to precision p (value unspecified); false if none is cached.
  bool take(mpfr_ptr x, mpfr_prec_t p) noexcept {
    const long n = limbs_of(p);
    for (Stack& s : stacks) {
      if (s.count == 0 || s.limbs != n) continue;
      *x = s.slots[--s.count];
      if (mpfr_get_prec(x) != p) mpfr_set_prec(x, p);  // the same limb count: no reallocation
      return true;
    }
    return false;
  }
  /// Keeps x's limbs for later (x must not be used again); false if there is no room.
  bool give(mpfr_ptr x) noexcept {
    const long n = limbs_of(mpfr_get_prec(x));
    Stack* empty = nullptr;
    for (Stack& s : stacks) {
      if (s.count > 0 && s.limbs == n) {
        if (s.count == kDepth) return false;
        s.slots[s.count++] = *x;
        return true;
      }
      if (s.count == 0 && !empty) empty = &s;
    }
    if (!empty) return false;
    empty->limbs = n;
    empty->slots[empty->count++] = *x;
    return true;
  }
  ~MpfrLimbCache() {
    for (Stack& s : stacks)
      while (s.count > 0) mpfr_clear(&s.slots[--s.count]);
  }
};

/// The thread's cache (made at its first destroyed number) and whether the thread is exiting.
/// Two words of thread-local storage, so that initial-exec fits even a library loaded late.
struct MpfrLimbCacheSlot {
  MpfrLimbCache* cache;
  bool closed;
};
inline MpfrLimbCacheSlot& mpfr_limb_cache_slot() noexcept {
  thread_local MpfrLimbCacheSlot slot KIRCHHOFF_TLS_MODEL{};  // trivial: no guard, valid until thread exit
  return slot;
}

/// At thread exit: frees the cached limbs, and MPFR's own caches of this thread (mpfr_const_pi,
/// atan's tables, ...), which MPFR keeps per thread and would otherwise leak with each thread.
/// Numbers destroyed after it (other thread_locals, statics) are freed directly.
struct MpfrLimbCacheCleaner {
  ~MpfrLimbCacheCleaner() {
    MpfrLimbCacheSlot& slot = mpfr_limb_cache_slot();
    slot.closed = true;
    delete slot.cache;
    slot.cache = nullptr;
    mpfr_free_cache2(MPFR_FREE_LOCAL_CACHE);
  }
};

/// x becomes a cached number of precision p; false if the thread has none of its size.
inline bool mpfr_cache_take(mpfr_ptr x, mpfr_prec_t p) noexcept {
  MpfrLimbCache* cache = mpfr_limb_cache_slot().cache;
  return cache != nullptr && cache->take(x, p);
}

/// Keeps x's limbs in the thread's cache; false if they must be freed (no room, thread exiting).
inline bool mpfr_cache_give(mpfr_ptr x) noexcept {
  MpfrLimbCacheSlot& slot = mpfr_limb_cache_slot();
  if (slot.cache == nullptr) {
    if (slot.closed) return false;
    slot.cache = new (std::nothrow) MpfrLimbCache;
    if (slot.cache == nullptr) return false;
    thread_local MpfrLimbCacheCleaner cleaner;  // once per thread: destroyed at its exit
    (void)cleaner;
  }
  return slot.cache->give(x);
}

}  // namespace detail

/// The calling thread's working precision in bits (kMpfrDefaultBits until MpfrPrecisionGuard).
inline int mpfr_working_bits() noexcept { return static_cast<int>(detail::mpfr_thread_precision()); }

}  // namespace kirchhoff
