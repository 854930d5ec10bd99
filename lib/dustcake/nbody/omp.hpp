#pragma once
// The N-body engine's threads. OpenMP gives their number (omp_get_max_threads(): OMP_NUM_THREADS,
// omp_set_num_threads); without OpenMP (-DDUSTCAKE_WITH_OPENMP=OFF) the engine runs on the caller alone.
//   DUSTCAKE_OMP(directive): a pragma that vanishes (without -Wunknown-pragmas warnings) without OpenMP.
//   team_size(work, min): the threads for a phase (1 below min).
//   slice(n, t, T): thread t's contiguous share [begin, end) of n items (the partition of schedule(static)).
//   SharedChunks: n chunks of work (in one or several segments) shared by a team, each thread first doing its own
//   slice of every segment, then helping the others with theirs from their ends (so a thread that is slower, or
//   has the costlier chunks, is helped).
//   share(T, n, f): f(slot, chunk) for every chunk 0 .. n-1, by the caller and the engine's helper threads that
//   are free now (at most T - 1 of them), over SharedChunks; it returns when every chunk is done and waits for
//   no helper that has not started (the engine's per-step phases: drift, contact pass, reduction, virial).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <initializer_list>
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

/// Chunks 0 .. n-1 of one phase, shared by the T threads of a team, in one segment or in several consecutive
/// segments (chunk indices run through the segments in order: a phase with parts of different kinds, e.g. the
/// contact pass's blocks, then its candidate pairs). Thread t's own part is slice t of every segment
/// (slice(size, t, T)), so that with T = 2 thread 0 takes the first half of each kind of work and thread 1 the
/// second: the same halves of the grains and contacts in every phase of a step (a grain's lines stay on one core
/// from the drift to the contact pass to the reduction). Thread t takes its own chunks from the front, in order;
/// then it helps the others, taking their untaken chunks from the back (the end of thread t-1's part borders
/// thread t's own part: the neighbours of its grains). One atomic (begin, end) pair per part, so every chunk is
/// done exactly once, by whichever thread gets it. Most chunks stay with the thread whose part they are in (the
/// static partition's locality); the others even out what the static partition cannot know: chunks of unequal
/// cost, a thread slowed by another process.
/// Which thread does a chunk changes no number only if a chunk's result does not depend on it: the engine's
/// chunks write their own outputs (per contact, per grain, per block), and what they collect per thread (event
/// candidates, a maximum) is put in a fixed order afterwards (index order, max), never in thread order.
///   reset(n, T) or reset(sizes, S, T) before the threads start (not thread-safe); then run(t, f) by each thread
///   t < T: f(chunk).
/// T = 1 (or no OpenMP) runs the chunks in order, with one uncontended atomic operation per chunk.
class SharedChunks {
 public:
  void reset(std::size_t n, int T) { reset(&n, 1, T); }
  void reset(const std::size_t* sizes, int S, int T) {
    const std::size_t parts = static_cast<std::size_t>(T) * static_cast<std::size_t>(S);
    if (parts > m_cap) {
      m_parts.reset(new Part[parts]);
      m_cap = parts;
    }
    m_T = T;
    m_S = S;
    std::size_t offset = 0;
    for (int s = 0; s < S; ++s) {
      for (int t = 0; t < T; ++t) {
        const auto [b, e] = slice(sizes[s], t, T);
        Part& p = part(t, s);
        p.offset = offset;
        p.range.store(pack(b, e), std::memory_order_relaxed);
      }
      offset += sizes[s];
    }
  }
  template <class F>
  void run(int t, F&& f) {
    for (int s = 0; s < m_S; ++s)
      for (Part& p = part(t, s);;) {
        std::uint64_t r = p.range.load(std::memory_order_relaxed);
        // the owner's front: begin + 1
        while (begin_of(r) < end_of(r) && !p.range.compare_exchange_weak(r, r + (1ull << 32), std::memory_order_relaxed)) {
        }
        if (begin_of(r) >= end_of(r)) break;
        f(p.offset + begin_of(r));
      }
    for (int q = 1; q < m_T; ++q)
      for (int s = 0; s < m_S; ++s)
        for (Part& p = part((t + q) % m_T, s);;) {
          std::uint64_t r = p.range.load(std::memory_order_relaxed);
          // a helper's back: end - 1
          while (begin_of(r) < end_of(r) && !p.range.compare_exchange_weak(r, r - 1, std::memory_order_relaxed)) {
          }
          if (begin_of(r) >= end_of(r)) break;
          f(p.offset + end_of(r) - 1);
        }
  }
  int threads() const { return m_T; }

 private:
  // a part's untaken chunks [begin, end) (relative to its segment), 32 bits each, in one atomic word
  static std::uint64_t pack(std::size_t b, std::size_t e) { return (static_cast<std::uint64_t>(b) << 32) | e; }
  static std::size_t begin_of(std::uint64_t r) { return static_cast<std::size_t>(r >> 32); }
  static std::size_t end_of(std::uint64_t r) { return static_cast<std::size_t>(r & 0xffffffffu); }
  struct alignas(64) Part {  // one cache line per part: the owner's operations do not contend with the others'
    std::atomic<std::uint64_t> range{0};
    std::size_t offset = 0;  // the segment's first chunk
  };
  Part& part(int t, int s) { return m_parts[static_cast<std::size_t>(t) * static_cast<std::size_t>(m_S) + static_cast<std::size_t>(s)]; }
  std::unique_ptr<Part[]> m_parts;
  std::size_t m_cap = 0;
  int m_T = 0, m_S = 1;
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
/// T <= 1: the chunks in order on the caller. With several segments (sizes, in order; the chunk indices run
/// through them: 0 .. sum - 1) each thread's own part is its slice of every segment (SharedChunks).
template <class F>
void share(int T, std::initializer_list<std::size_t> segments, F&& f) {
  std::size_t n = 0;
  for (std::size_t s : segments) n += s;
  if (T <= 1 || n <= 1) {
    for (std::size_t c = 0; c < n; ++c) f(0, c);
    return;
  }
  SharedChunks q;
  q.reset(segments.begin(), static_cast<int>(segments.size()), T);
  auto body = [&](int slot) { q.run(slot, [&](std::size_t c) { f(slot, c); }); };
  using Body = decltype(body);
  detail::HelperPool::instance().run(T, [](void* b, int slot) { (*static_cast<Body*>(b))(slot); }, &body);
}
template <class F>
void share(int T, std::size_t n, F&& f) {
  share(T, {n}, std::forward<F>(f));
}

}  // namespace dustcake::nbody
