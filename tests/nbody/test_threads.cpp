// The engine's work sharing (nbody/omp.hpp): SharedChunks and share() do every chunk exactly once, one thread per
// slot at a time, whatever the number of threads and whoever joins; and a system large enough for the parallel
// phases gives bitwise the same trajectory, events and virial pressures on 1, 2 and 3 threads (3 on this machine's
// 2 cores: the helpers are often absent, and the caller does their chunks).
#include <doctest/doctest.h>

#include <random>
#include <stdexcept>
#include <thread>

#include "dustcake/aggregate/builders.hpp"
#include "dustcake/contact/pair.hpp"
#include "dustcake/nbody/omp.hpp"
#include "dustcake/nbody/system.hpp"

using namespace dustcake;
using namespace dustcake::nbody;
using Eigen::Vector3d;

namespace {
const double r0 = 0.6e-6;

// share(T, n, f) from the calling thread: how often each chunk ran, and whether a slot was ever held by two
// threads at once or was out of range.
struct Tally {
  std::vector<std::atomic<int>> done;
  std::vector<std::atomic<int>> holders;
  std::atomic<int> bad_slot{0}, overlap{0};
  Tally(std::size_t n, int T) : done(n), holders(static_cast<std::size_t>(T)) {}
};
void tally_share(int T, std::size_t n, Tally& t) {
  share(T, n, [&](int slot, std::size_t c) {
    if (slot < 0 || slot >= T) {
      ++t.bad_slot;
      return;
    }
    if (t.holders[static_cast<std::size_t>(slot)].fetch_add(1) != 0) ++t.overlap;
    volatile double x = 0;
    for (int k = 0; k < static_cast<int>(c % 7) * 200; ++k) x = x + 1.0;  // chunks of unequal cost
    ++t.done[c];
    t.holders[static_cast<std::size_t>(slot)].fetch_sub(1);
  });
}
void check_once(const Tally& t) {
  CHECK(t.bad_slot == 0);
  CHECK(t.overlap == 0);
  int wrong = 0;
  for (const auto& d : t.done) wrong += d.load() != 1;
  CHECK(wrong == 0);
}
}  // namespace

TEST_CASE("work sharing: SharedChunks and share do every chunk exactly once, one thread per slot") {
  for (int T : {1, 2, 3, 4})
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{1000}}) {
      CAPTURE(T);
      CAPTURE(n);
      {  // SharedChunks on T real threads
        SharedChunks q;
        q.reset(n, T);
        std::vector<std::atomic<int>> done(n);
        std::vector<std::thread> th;
        for (int t = 0; t < T; ++t)
          th.emplace_back([&, t] { q.run(t, [&](std::size_t c) { ++done[c]; }); });
        for (auto& x : th) x.join();
        int wrong = 0;
        for (const auto& d : done) wrong += d.load() != 1;
        CHECK(wrong == 0);
      }
      {  // in segments (empty ones too): every chunk once, and thread t's own part is slice t of every segment
        const std::size_t seg[4] = {n, 0, n / 3 + 1, 7};
        const std::size_t total = n + (n / 3 + 1) + 7;
        SharedChunks q;
        q.reset(seg, 4, T);
        std::vector<std::atomic<int>> done(total);
        std::vector<std::thread> th;
        for (int t = 0; t < T; ++t)
          th.emplace_back([&, t] { q.run(t, [&](std::size_t c) { ++done[c]; }); });
        for (auto& x : th) x.join();
        int wrong = 0;
        for (const auto& d : done) wrong += d.load() != 1;
        CHECK(wrong == 0);
        // one thread alone takes its own part first, in order, then the others' parts from their ends
        SharedChunks r;
        r.reset(seg, 4, T);
        std::vector<std::size_t> seq;
        r.run(T - 1, [&](std::size_t c) { seq.push_back(c); });
        REQUIRE(seq.size() == total);
        std::size_t off = 0, k = 0;
        for (int s = 0; s < 4; ++s) {
          const auto [b, e] = slice(seg[s], T - 1, T);
          for (std::size_t c = b; c < e; ++c) CHECK(seq[k++] == off + c);
          off += seg[s];
        }
      }
      for (int rep = 0; rep < 20; ++rep) {  // share: the caller and whichever helpers join
        Tally t(n, T);
        tally_share(T, n, t);
        check_once(t);
      }
    }
  // Two callers at once: one has the helpers, the other runs alone; both complete.
  Tally a(3000, 2), b(3000, 2);
  std::thread other([&] {
    for (int rep = 0; rep < 20; ++rep) {
      Tally t(3000, 2);
      tally_share(2, 3000, t);
      check_once(t);
    }
    tally_share(2, 3000, b);
  });
  for (int rep = 0; rep < 20; ++rep) {
    Tally t(3000, 2);
    tally_share(2, 3000, t);
    check_once(t);
  }
  tally_share(2, 3000, a);
  other.join();
  check_once(a);
  check_once(b);
}

TEST_CASE("work sharing: a share inside a chunk of a share runs alone and completes") {
  std::vector<std::atomic<int>> done(64 * 50);
  share(2, 64, [&](int, std::size_t c) {
    share(2, 50, [&](int slot, std::size_t k) {
      CHECK(slot == 0);
      ++done[c * 50 + k];
    });
  });
  int wrong = 0;
  for (const auto& d : done) wrong += d.load() != 1;
  CHECK(wrong == 0);
}

TEST_CASE("work sharing: an exception in the caller's chunk reaches the caller after the helpers are done") {
  // A helper waits in its first chunk (of its own slice) until the caller has started: otherwise a helper that
  // finished its slice while the caller was descheduled could take chunk 0 itself, and nothing would throw.
  std::atomic<int> ran{0};
  std::atomic<bool> caller_started{false};
  CHECK_THROWS_AS(share(2, 100,
                        [&](int slot, std::size_t c) {
                          ++ran;
                          if (slot == 0) {
                            caller_started.store(true);
                            if (c == 0) throw std::runtime_error("chunk 0");
                          } else {
                            while (!caller_started.load()) std::this_thread::yield();
                          }
                        }),
                  std::runtime_error);
  CHECK(ran >= 1);
  Tally t(500, 2);  // and the helpers serve the next caller
  tally_share(2, 500, t);
  check_once(t);
}

#ifdef DUSTCAKE_WITH_OPENMP
TEST_CASE("engine: a periodic compression on 1, 2 and 3 threads gives bitwise the same run") {
  // 17^3 grains (above the engine's one-thread thresholds, so every phase is shared), violent velocities so that
  // contacts slip, break and form, the box shrinking every step inside the reduction (step_scaled) and the
  // virial pressure after every step: the drift, the contact pass with its onsets, the events, the per-grain
  // contact lists, the reduction with its rescaling and the virial all run shared.
  const auto p = contact::pair_properties(find_material("silica-pd08"), r0, contact::Geometry::sphere_sphere);
  const double a = 2 * r0 - 1.3 * p.jkr.delta0;
  auto agg = aggregate::bonded_cubic_block(17, 17, 17, a, r0, "silica-pd08");
  agg.box_lo = Vector3d::Constant(-0.5 * a);
  agg.box_hi = Vector3d::Constant(16.5 * a);
  for (auto& x : agg.position) x -= agg.position.front();
  agg.periodic = {true, true, true};
  struct Out {
    std::vector<Vector3d> x, v, w;
    std::vector<double> P;
    double balance;
    EventCounts ev;
    long rebuilds;
  };
  auto run = [&](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    EngineOptions opt;
    apply_preset("default", opt.model);
    System sys(agg, opt);
    std::mt19937_64 rng(11);
    std::normal_distribution<double> N(0.0, 3.0);
    for (int i = 0; i < static_cast<int>(sys.size()); ++i) {
      sys.set_velocity(i, Vector3d(N(rng), N(rng), N(rng)));
      sys.set_angular_velocity(i, Vector3d(N(rng), N(rng), N(rng)) / r0);
    }
    std::vector<double> P;
    for (int k = 0; k < 80; ++k) {
      sys.step_scaled(Vector3d::Constant(0.9995));
      P.push_back(sys.virial_pressure());
    }
    omp_set_num_threads(saved);
    return Out{sys.positions(), sys.velocities(), sys.angular_velocities(), P, sys.energies().balance(),
               sys.events(), sys.neighbor_rebuilds()};
  };
  const Out one = run(1);
  CHECK(one.ev.ruptures > 0);
  CHECK(one.ev.onsets > 0);
  for (int threads : {2, 3, 2}) {
    CAPTURE(threads);
    const Out o = run(threads);
    CHECK(o.x == one.x);
    CHECK(o.v == one.v);
    CHECK(o.w == one.w);
    CHECK(o.P == one.P);
    CHECK(o.balance == one.balance);
    CHECK(o.ev.ruptures == one.ev.ruptures);
    CHECK(o.ev.onsets == one.ev.onsets);
    CHECK(o.rebuilds == one.rebuilds);
  }
}
#endif

#ifdef DUSTCAKE_WITH_OPENMP
TEST_CASE("engine: a BPCA aggregate in Morton order is bitwise the same on 1, 2 and 3 threads, and the input order's physics") {
  // 6000 grains (above the one-thread thresholds), numbered in growth order by the builder; the engine's spatial
  // order (EngineOptions::grain_order) renumbers them once at set-up.
  aggregate::BuildOptions b;
  b.kind = aggregate::Kind::bpca;
  b.grains = 6000;
  b.radius = r0;
  b.material = "silica-pd08";
  b.seed = 5;
  const auto agg = aggregate::build(b);
  struct Out {
    std::vector<Vector3d> x, v, w;  // in the aggregate's numbering
    double balance, kinetic;
    EventCounts ev;
  };
  auto run = [&](int threads, aggregate::GrainOrder order) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    EngineOptions opt;
    apply_preset("default", opt.model);
    opt.grain_order = order;
    System sys(agg, opt);
    const int n = static_cast<int>(sys.size());
    std::vector<Vector3d> v0(static_cast<std::size_t>(n)), w0(v0);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> N(0.0, 0.05);
    for (int i = 0; i < n; ++i) {
      v0[static_cast<std::size_t>(i)] = Vector3d(N(rng), N(rng), N(rng));
      w0[static_cast<std::size_t>(i)] = Vector3d(N(rng), N(rng), N(rng)) / r0;
    }
    for (int i = 0; i < n; ++i) {  // the same velocities for the same grain of the aggregate
      sys.set_velocity(i, v0[static_cast<std::size_t>(sys.input_index(i))]);
      sys.set_angular_velocity(i, w0[static_cast<std::size_t>(sys.input_index(i))]);
    }
    sys.run(60);
    omp_set_num_threads(saved);
    Out o{std::vector<Vector3d>(static_cast<std::size_t>(n)), std::vector<Vector3d>(static_cast<std::size_t>(n)),
          std::vector<Vector3d>(static_cast<std::size_t>(n)), sys.energies().balance(), sys.energies().kinetic(),
          sys.events()};
    for (int i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(sys.input_index(i));
      o.x[k] = sys.positions()[static_cast<std::size_t>(i)];
      o.v[k] = sys.velocities()[static_cast<std::size_t>(i)];
      o.w[k] = sys.angular_velocities()[static_cast<std::size_t>(i)];
    }
    return o;
  };
  const Out one = run(1, aggregate::GrainOrder::morton);
  for (int threads : {2, 3}) {
    CAPTURE(threads);
    const Out o = run(threads, aggregate::GrainOrder::morton);
    CHECK(o.x == one.x);
    CHECK(o.v == one.v);
    CHECK(o.w == one.w);
    CHECK(o.balance == one.balance);
    CHECK(o.ev.ruptures == one.ev.ruptures);
    CHECK(o.ev.onsets == one.ev.onsets);
  }
  // The input order: the same run up to the round-off of sums in another order (a relative 1e-16 per step, grown
  // over 60 steps; the bound 1e-9 r0 on the positions and 1e-9 on the kinetic energy leaves orders of magnitude),
  // and not bitwise (else the renumbering did nothing).
  const Out in = run(1, aggregate::GrainOrder::input);
  double dx = 0;
  for (std::size_t k = 0; k < in.x.size(); ++k) dx = std::max(dx, (in.x[k] - one.x[k]).norm());
  CHECK(dx < 1e-9 * r0);
  CHECK(std::abs(in.kinetic - one.kinetic) < 1e-9 * one.kinetic);
  CHECK(in.ev.ruptures == one.ev.ruptures);
  CHECK(in.ev.onsets == one.ev.onsets);
  CHECK(in.x != one.x);
}
#endif
