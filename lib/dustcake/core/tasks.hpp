#pragma once
// Tasks on a fixed pool of worker threads (the table build's campaign: docs/performance.md "The table build").
// A TaskPool owns `threads` workers; a TaskGroup collects tasks and waits for them. A group made on a worker
// (inside a task) submits to that worker's pool, so a task can spread its independent parts (the forks of
// a probe) over the idle workers; a group made anywhere else runs every task at once, inline, in the order given:
// the same work in the same order as without a pool. Results must not depend on which thread ran a task (each
// task writes only its own outputs), so a pool changes wall time only.
//
// Scheduling: workers take the newest task first (the parts of the runs in flight before a new run); a thread
// waiting on its group runs that group's own queued tasks meanwhile (never another group's: a waiting run is not
// held up by a whole other run), so waiting cannot deadlock. The first exception of a group's tasks is rethrown
// by wait(); its other tasks still run.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dustcake {

class TaskGroup;

class TaskPool {
 public:
  /// `threads` >= 1 workers; `on_start` runs first on each (e.g. one OpenMP thread per worker).
  explicit TaskPool(int threads, const std::function<void()>& on_start = {});
  /// Stops the workers after the queued tasks have run.
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;
  int threads() const { return static_cast<int>(m_workers.size()); }
  /// The pool whose worker runs the calling thread (nullptr on any other thread).
  static TaskPool* current();

 private:
  friend class TaskGroup;
  struct Task {
    std::function<void()> f;
    TaskGroup* group;
  };
  void worker(const std::function<void()>& on_start);
  void execute(Task& t);  // runs t, records its exception, counts it done (lock not held)

  std::mutex m_mutex;
  std::condition_variable m_cv;
  std::deque<Task> m_queue;  ///< newest at the back
  bool m_stop = false;
  std::vector<std::thread> m_workers;
};

class TaskGroup {
 public:
  /// On TaskPool::current(), or inline when there is none.
  TaskGroup();
  /// On `pool` (the thread that waits need not be one of its workers).
  explicit TaskGroup(TaskPool& pool);
  /// Waits (without rethrowing).
  ~TaskGroup();
  TaskGroup(const TaskGroup&) = delete;
  TaskGroup& operator=(const TaskGroup&) = delete;

  void run(std::function<void()> f);
  /// Until every task of the group has run; `help`: run the group's queued tasks on this thread meanwhile. Then
  /// rethrows the first exception of a task.
  void wait(bool help = true);

 private:
  friend class TaskPool;
  TaskPool* m_pool = nullptr;
  std::size_t m_pending = 0;  ///< guarded by the pool's mutex
  std::exception_ptr m_error;
};

}  // namespace dustcake
