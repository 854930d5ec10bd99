#pragma once
// The N-body engine's threads. OpenMP gives their number (omp_get_max_threads(): OMP_NUM_THREADS,
// omp_set_num_threads); without OpenMP (-DDUSTCAKE_WITH_OPENMP=OFF) the engine runs on the caller alone.
//   DUSTCAKE_OMP(directive): a pragma that vanishes (without -Wunknown-pragmas warnings) without OpenMP.
//   team_size(work, min): the threads for a phase (1 below min).
//   slice(n, t, T): thread t's contiguous share [begin, end) of n items (the partition of schedule(static)).
//   SharedChunks: n chunks of work shared by a team, each thread first doing its own slice, then helping the
//   others with theirs (so a thread that is slower, or has the costlier chunks, is helped).
//   share(T, n, f): f(slot, chunk) for every chunk 0 .. n-1, by the caller and the engine's helper threads that
//   are free now (at most T - 1 of them), over SharedChunks; it returns when every chunk is done and waits for
//   no helper that has not started (the engine's per-step phases: drift, contact pass, reduction, virial).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>
#ifdef DUSTCAKE_WITH_OPENMP
#include <omp.h>
#define DUSTCAKE_OMP(directive) _Pragma(#directive)
#else
#define DUSTCAKE_OMP(directive)
#endif

namespace dustcake::nbody {

/// Threads for a phase of `work` items: 1 below `min_work` (handing out chunks costs more than the work), else
/// the OpenMP default (omp_get_max_threads()).
inline int team_size(std::size_t work, std::size_t min_work) {
#ifdef DUSTCAKE_WITH_OPENMP
  return work < min_work ? 1 : omp_get_max_threads();
#else
  (void)work;
  (void)min_work;
  return 1;
#endif
}

inline std::pair<std::size_t, std::size_t> slice(std::size_t n, int t, int T) {
  const std::size_t q = n / static_cast<std::size_t>(T), r = n % static_cast<std::size_t>(T);
  const std::size_t ut = static_cast<std::size_t>(t);
  const std::size_t b = ut * q + (ut < r ? ut : r);
  return {b, b + q + (ut < r ? 1 : 0)};
}

/// Chunks 0 .. n-1 of one phase, shared by the T threads of a team. Thread t takes the chunks of its own slice
/// (slice(n, t, T)) in order, then the next untaken chunks of the slices of threads t+1, t+2, ... (mod T), one
/// at a time: an atomic counter per slice, so every chunk is done exactly once, by whichever thread gets it.
/// Most chunks stay with the thread whose slice they are in (the static partition's locality); the others even
/// out what the static partition cannot know: chunks of unequal cost, a thread slowed by another process.
/// Which thread does a chunk changes no number only if a chunk's result does not depend on it: the engine's
/// chunks write their own outputs (per contact, per grain, per block), and what they collect per thread (event
/// candidates, a maximum) is put in a fixed order afterwards (index order, max), never in thread order.
///   reset(n, T) before the parallel region (not thread-safe); then run(t, f) by each thread t < T: f(chunk).
/// T = 1 (or no OpenMP) runs the chunks in order, with one uncontended atomic increment per chunk.
class SharedChunks {
 public:
  void reset(std::size_t n, int T) {
    if (T > m_cap) {
      m_slices.reset(new Slice[static_cast<std::size_t>(T)]);
      m_cap = T;
    }
    m_T = T;
    for (int t = 0; t < T; ++t) {
      const auto [b, e] = slice(n, t, T);
      m_slices[static_cast<std::size_t>(t)].next.store(b, std::memory_order_relaxed);
      m_slices[static_cast<std::size_t>(t)].end = e;
    }
  }
  template <class F>
  void run(int t, F&& f) {
    for (int q = 0; q < m_T; ++q) {
      Slice& s = m_slices[static_cast<std::size_t>((t + q) % m_T)];
      for (;;) {
        const std::size_t c = s.next.fetch_add(1, std::memory_order_relaxed);
        if (c >= s.end) break;
        f(c);
      }
    }
  }
  int threads() const { return m_T; }

 private:
  struct alignas(64) Slice {  // one cache line per slice: the owner's increments do not contend with the others'
    std::atomic<std::size_t> next{0};
    std::size_t end = 0;
  };
  std::unique_ptr<Slice[]> m_slices;
  int m_cap = 0, m_T = 0;
};

namespace detail {
/// The engine's helper threads (created when first needed, at most T - 1 for the largest T asked for; detached,
/// never destroyed: they sleep when there is no work). One caller at a time uses them; a second caller, or a
/// caller in a child process forked after the helpers were made, runs its work alone or makes new helpers.
///
/// A job is published by a sequence number. A helper that sees a new one announces itself (m_active), then
/// joins only if that job is still open; the caller closes the job when all its chunks are taken and waits only
/// for the helpers that joined (each finishing the chunk it holds). A helper that is asleep, or preempted by
/// another process, is therefore never waited for: the caller does its chunks. (An OpenMP team waits at its
/// join for every member, which on a loaded machine costs a scheduler time slice at every region.)
class HelperPool {
 public:
  static HelperPool& instance() {
    static HelperPool* pool = new HelperPool;  // never destroyed: detached helpers may still be waiting
    return *pool;
  }
  /// fn(ctx, slot): slot 0 on the caller, 1 .. T-1 on the helpers that join.
  void run(int T, void (*fn)(void*, int), void* ctx) {
    if (t_inside || T <= 1) {  // a share inside a chunk of a share runs alone (the lock is not reentrant)
      fn(ctx, 0);
      return;
    }
    std::unique_lock<std::mutex> lock(m_use, std::try_to_lock);
    if (!lock.owns_lock()) {
      fn(ctx, 0);
      return;
    }
    const Inside inside;
    ensure_helpers(T - 1);
    m_T = T;
    m_fn = fn;
    m_ctx = ctx;
    m_next_slot.store(1, std::memory_order_relaxed);
    const std::uint64_t s = m_seq.load(std::memory_order_relaxed) + 1;
    m_open.store(s, std::memory_order_seq_cst);
    m_seq.store(s, std::memory_order_seq_cst);
    m_seq.notify_all();
    std::exception_ptr error;
    try {
      fn(ctx, 0);
    } catch (...) {
      error = std::current_exception();
    }
    m_open.store(0, std::memory_order_seq_cst);  // no helper joins from now on
    // The helpers that joined finish the chunk each holds; one that was preempted meanwhile needs a core: after
    // a short spin the caller yields its own.
    for (Spin spin; m_active.load(std::memory_order_seq_cst) != 0;)
      if (!spin.more()) std::this_thread::yield();
    if (error) std::rethrow_exception(error);
  }

 private:
  // A spin of about kSpinSeconds (a pause's length varies from a few ns to ~100 ns where the hypervisor traps
  // spinning), then `more()` is false.
  struct Spin {
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    int k = 0;
    bool more() {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
      if ((++k & 15) != 0) return true;
      return std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(kSpinSeconds);
    }
  };
  void ensure_helpers(int want) {
    const pid_t pid = getpid();
    if (pid != m_pid) {  // a forked child has none of its parent's threads
      m_helpers = 0;
      m_pid = pid;
    }
    for (; m_helpers < want; ++m_helpers) std::thread([this] { helper(); }).detach();
  }
  void helper() {
    std::uint64_t seen = m_seq.load(std::memory_order_seq_cst);
    for (;;) {
      std::uint64_t s = seen;
      for (Spin spin; (s = m_seq.load(std::memory_order_seq_cst)) == seen && spin.more();) {
      }
      if (s == seen) {
        m_seq.wait(seen, std::memory_order_seq_cst);  // asleep until the next job
        continue;
      }
      seen = s;
      m_active.fetch_add(1, std::memory_order_seq_cst);
      if (m_open.load(std::memory_order_seq_cst) == s) {
        const int slot = m_next_slot.fetch_add(1, std::memory_order_relaxed);
        if (slot < m_T) {
          const Inside inside;
          m_fn(m_ctx, slot);
        }
      }
      m_active.fetch_sub(1, std::memory_order_seq_cst);
    }
  }
  // How long a helper spins for the next job before it sleeps (a step's jobs follow each other within microseconds;
  // between steps the caller's own code runs), and how long the caller spins for the helpers' last chunks.
  static constexpr double kSpinSeconds = 50e-6;
  static inline thread_local bool t_inside = false;  // this thread runs chunks of a share
  struct Inside {
    Inside() { t_inside = true; }
    ~Inside() { t_inside = false; }
  };
  std::mutex m_use;
  alignas(64) std::atomic<std::uint64_t> m_seq{0};  // the last job published
  alignas(64) std::atomic<std::uint64_t> m_open{0};  // the job helpers may join (0: none)
  alignas(64) std::atomic<int> m_active{0};          // helpers between their announcement and their return
  alignas(64) std::atomic<int> m_next_slot{1};
  int m_T = 0;
  void (*m_fn)(void*, int) = nullptr;
  void* m_ctx = nullptr;
  int m_helpers = 0;
  pid_t m_pid = 0;
};
}  // namespace detail

/// f(slot, chunk) for chunks 0 .. n-1 (SharedChunks over T slots: slot 0 the caller, the others the helpers that
/// join). Slots are for per-thread scratch (event candidates, a maximum): one thread at a time holds a slot.
/// T <= 1: the chunks in order on the caller.
template <class F>
void share(int T, std::size_t n, F&& f) {
  if (T <= 1 || n <= 1) {
    for (std::size_t c = 0; c < n; ++c) f(0, c);
    return;
  }
  SharedChunks q;
  q.reset(n, T);
  auto body = [&](int slot) { q.run(slot, [&](std::size_t c) { f(slot, c); }); };
  using Body = decltype(body);
  detail::HelperPool::instance().run(T, [](void* b, int slot) { (*static_cast<Body*>(b))(slot); }, &body);
}

}  // namespace dustcake::nbody
