// The task pool of the table build (core/tasks.hpp): every task runs once, nested groups spread over the workers,
// a group without a pool runs inline in order, a task's exception reaches wait().
#include <doctest/doctest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "dustcake/core/tasks.hpp"

using dustcake::TaskGroup;
using dustcake::TaskPool;

TEST_CASE("tasks: without a pool a group runs its tasks inline, in order") {
  CHECK(TaskPool::current() == nullptr);
  std::vector<int> order;
  TaskGroup g;
  for (int k = 0; k < 5; ++k) g.run([&order, k] { order.push_back(k); });
  CHECK(order == std::vector<int>{0, 1, 2, 3, 4});  // already run
  g.wait();
  CHECK(order.size() == 5);
}

TEST_CASE("tasks: nested groups on a pool run every task once, on the workers, with the same results") {
  for (int threads : {1, 2, 3}) {
    CAPTURE(threads);
    std::vector<long> out(8 * 4, 0);
    std::atomic<int> on_start{0};
    std::atomic<int> outside{0};
    const std::thread::id main_id = std::this_thread::get_id();
    {
      TaskPool pool(threads, [&] { ++on_start; });
      TaskGroup runs(pool);
      for (int r = 0; r < 8; ++r)
        runs.run([&, r] {
          CHECK(TaskPool::current() == &pool);
          TaskGroup forks;  // on the worker's pool
          for (int f = 0; f < 4; ++f)
            forks.run([&, r, f] {
              if (std::this_thread::get_id() == main_id) ++outside;
              long s = 0;
              for (long k = 0; k < 20000; ++k) s += (k * (r + 1) + f) % 7;
              out[static_cast<std::size_t>(4 * r + f)] = s;
            });
          forks.wait();
        });
      runs.wait(false);  // this thread only waits
    }
    CHECK(on_start == threads);
    CHECK(outside == 0);
    for (int r = 0; r < 8; ++r)
      for (int f = 0; f < 4; ++f) {
        long s = 0;
        for (long k = 0; k < 20000; ++k) s += (k * (r + 1) + f) % 7;
        CHECK(out[static_cast<std::size_t>(4 * r + f)] == s);
      }
  }
}

TEST_CASE("tasks: the first exception of a group is rethrown by wait(), the other tasks still run") {
  TaskPool pool(2);
  std::atomic<int> ran{0};
  TaskGroup g(pool);
  g.run([] { throw std::runtime_error("task failed"); });
  for (int k = 0; k < 4; ++k) g.run([&] { ++ran; });
  CHECK_THROWS_WITH_AS(g.wait(), "task failed", std::runtime_error);
  CHECK(ran == 4);
  // Inline (no pool) alike.
  TaskGroup inl;
  inl.run([] { throw std::runtime_error("inline failed"); });
  inl.run([&] { ++ran; });
  CHECK_THROWS_WITH_AS(inl.wait(), "inline failed", std::runtime_error);
  CHECK(ran == 5);
}
