#include "dustcake/core/tasks.hpp"

namespace dustcake {

namespace {
thread_local TaskPool* t_pool = nullptr;
}

TaskPool::TaskPool(int threads, const std::function<void()>& on_start) {
  const int n = threads < 1 ? 1 : threads;
  m_workers.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) m_workers.emplace_back([this, on_start] { worker(on_start); });
}

TaskPool::~TaskPool() {
  {
    std::lock_guard<std::mutex> lock(m_mutex);
    m_stop = true;
  }
  m_cv.notify_all();
  for (auto& t : m_workers) t.join();
}

TaskPool* TaskPool::current() { return t_pool; }

void TaskPool::execute(Task& t) {
  std::exception_ptr error;
  try {
    t.f();
  } catch (...) {
    error = std::current_exception();
  }
  t.f = nullptr;  // the task's captures are released before its group is told
  {
    std::lock_guard<std::mutex> lock(m_mutex);
    if (error && !t.group->m_error) t.group->m_error = error;
    --t.group->m_pending;
  }
  m_cv.notify_all();
}

void TaskPool::worker(const std::function<void()>& on_start) {
  t_pool = this;
  if (on_start) on_start();
  while (true) {
    Task t;
    {
      std::unique_lock<std::mutex> lock(m_mutex);
      m_cv.wait(lock, [&] { return m_stop || !m_queue.empty(); });
      if (m_queue.empty()) return;  // stopping, nothing left
      t = std::move(m_queue.back());
      m_queue.pop_back();
    }
    execute(t);
  }
}

TaskGroup::TaskGroup() : m_pool(TaskPool::current()) {}

TaskGroup::TaskGroup(TaskPool& pool) : m_pool(&pool) {}

TaskGroup::~TaskGroup() {
  try {
    wait();
  } catch (...) {
  }
}

void TaskGroup::run(std::function<void()> f) {
  if (!m_pool) {
    try {
      f();
    } catch (...) {
      if (!m_error) m_error = std::current_exception();
    }
    return;
  }
  {
    std::lock_guard<std::mutex> lock(m_pool->m_mutex);
    m_pool->m_queue.push_back(TaskPool::Task{std::move(f), this});
    ++m_pending;
  }
  m_pool->m_cv.notify_all();
}

void TaskGroup::wait(bool help) {
  if (m_pool) {
    std::unique_lock<std::mutex> lock(m_pool->m_mutex);
    while (m_pending > 0) {
      auto& q = m_pool->m_queue;
      auto it = q.end();
      if (help)
        for (auto k = q.rbegin(); k != q.rend(); ++k)
          if (k->group == this) {
            it = std::next(k).base();
            break;
          }
      if (it == q.end()) {
        m_pool->m_cv.wait(lock);
        continue;
      }
      TaskPool::Task t = std::move(*it);
      q.erase(it);
      lock.unlock();
      m_pool->execute(t);
      lock.lock();
    }
  }
  if (m_error) {
    std::exception_ptr e = m_error;
    m_error = nullptr;
    std::rethrow_exception(e);
  }
}

}  // namespace dustcake
