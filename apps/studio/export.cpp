#include "export.hpp"

namespace flowsculpt::studio {

Exporter::~Exporter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;  // the queued jobs still run: the user asked for them
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void Exporter::run(std::string what, std::function<core::Result<std::string>()> job) {
  {
    std::lock_guard lock(mutex_);
    jobs_.emplace_back(std::move(what), std::move(job));
    status_ = "saving " + jobs_.back().first + "...";
    if (!thread_.joinable()) thread_ = std::thread([this] { loop(); });
  }
  wake_.notify_one();
}

void Exporter::loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
    if (jobs_.empty()) return;  // stop_ and nothing left
    auto job = std::move(jobs_.front());
    jobs_.pop_front();
    running_ = true;
    lock.unlock();
    auto result = job.second();
    lock.lock();
    status_ = result ? "saved " + result.value() : job.first + " not saved: " + result.error().message;
    running_ = false;
    idle_.notify_all();
  }
}

std::string Exporter::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

bool Exporter::busy() const {
  std::lock_guard lock(mutex_);
  return running_ || !jobs_.empty();
}

void Exporter::wait() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [&] { return !running_ && jobs_.empty(); });
}

}  // namespace flowsculpt::studio
