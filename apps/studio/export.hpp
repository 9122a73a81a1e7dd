#pragma once
/// The studio's export queue: screenshots, clips and point clouds are written on a worker
/// thread (io/user_export.hpp names and places them); the UI shows the result line.
#include "core/noncopyable.hpp"
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "core/error.hpp"
#include "io/user_export.hpp"

namespace flowsculpt::studio {

/// Runs export jobs one after another on a worker thread and keeps the result line of the
/// last one ("saved /home/ana/Pictures/flowsculpt/flowsculpt-....png", or the error).
class Exporter : core::NonCopyable {
 public:
  Exporter() = default;
  ~Exporter();
  /// Queues `job`; it returns the saved path or an error.
  void run(std::string what, std::function<core::Result<std::string>()> job);
  /// The latest result line ("" before the first), and whether a job is running.
  std::string status() const;
  bool busy() const;
  /// Waits for every queued job. (The destructor also finishes the queue: nothing asked for
  /// is lost at exit.)
  void wait();

 private:
  void loop();
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<std::pair<std::string, std::function<core::Result<std::string>()>>> jobs_;
  std::string status_;
  bool running_ = false, stop_ = false;
  std::thread thread_;
};

}  // namespace flowsculpt::studio
