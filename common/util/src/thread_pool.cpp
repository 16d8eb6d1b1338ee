#include "flexmdo/util/thread_pool.hpp"

#include "flexmdo/util/errors.hpp"

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace flexmdo {
namespace {

// One job's calls on pool threads: how many are still queued or running.
struct Job {
  const std::function<void()>* work = nullptr;
  int outstanding = 0;
  std::condition_variable done;
};

class Pool {
 public:
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

  void run(int threads, const std::function<void()>& work) {
    require_in_range("parallel_run", "threads", threads, 1, 256);
    if (threads == 1) {
      work();
      return;
    }
    Job job;
    job.work = &work;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (int i = 1; i < threads; ++i) queue_.push_back(&job);
      job.outstanding = threads - 1;
      // Enough threads that every queued call has one.
      while (idle_ < static_cast<int>(queue_.size())) {
        threads_.emplace_back([this] { loop(); });
        ++idle_;
      }
    }
    if (threads == 2) {
      wake_.notify_one();
    } else {
      wake_.notify_all();
    }
    work();
    std::unique_lock<std::mutex> lock(mutex_);
    // Calls not started yet are withdrawn: the work is done.
    for (auto it = queue_.begin(); it != queue_.end();) {
      if (*it == &job) {
        it = queue_.erase(it);
        --job.outstanding;
      } else {
        ++it;
      }
    }
    job.done.wait(lock, [&] { return job.outstanding == 0; });
  }

  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex_);
    return threads_.size();
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      Job* job = queue_.front();
      queue_.pop_front();
      --idle_;
      lock.unlock();
      (*job->work)();
      lock.lock();
      ++idle_;
      if (--job->outstanding == 0) job->done.notify_one();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job*> queue_;
  std::vector<std::thread> threads_;
  int idle_ = 0;
  bool stop_ = false;
};

Pool& pool() {
  static Pool p;
  return p;
}

}  // namespace

void parallel_run(int threads, const std::function<void()>& work) { pool().run(threads, work); }

std::size_t pool_threads() { return pool().size(); }

}  // namespace flexmdo
