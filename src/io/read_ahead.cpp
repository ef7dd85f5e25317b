// SPDX-License-Identifier: BSD-3-Clause
// Reading a scan is one thread's work (decoding and posing its points) while the mapper
// of the scan before keeps the others busy only part of the time: a reader thread of its
// own fills the gaps (the short-ray indoor log spent a fifth of its run in reading).
// One scan ahead at most, so memory grows by one scan's points.
#include <octoray/io.hpp>

#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

namespace octoray {

namespace {

class ReadAheadSource final : public ScanSource {
 public:
  explicit ReadAheadSource(std::unique_ptr<ScanSource> source)
      : source_(std::move(source)), size_hint_(source_->size_hint()), reader_([this] { read_loop(); }) {}

  ~ReadAheadSource() override {
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
    }
    changed_.notify_all();
    reader_.join();  // waits for a scan being read; the source is not thread safe to drop earlier
  }

  std::optional<Scan> next() override {
    if (ended_) return std::nullopt;  // the reader has stopped
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return ready_; });
    ready_ = false;
    std::optional<Scan> scan = std::move(scan_);
    scan_.reset();
    ended_ = !scan;
    // An error belongs to the scan it was met in: raised now, after every scan before it.
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    if (scan) {
      wanted_ = true;
      lock.unlock();
      changed_.notify_all();
    }
    return scan;
  }

  std::optional<std::size_t> size_hint() const override { return size_hint_; }

 private:
  /// Reads a scan each time the last one was taken, until the end, an error or closing.
  void read_loop() {
    while (true) {
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return wanted_ || closing_; });
        if (closing_) return;
        wanted_ = false;
      }
      std::optional<Scan> scan;
      std::exception_ptr error;
      try {
        scan = source_->next();
      } catch (...) {
        error = std::current_exception();
      }
      const bool ended = !scan;
      {
        std::lock_guard lock(mutex_);
        scan_ = std::move(scan);
        error_ = error;
        ready_ = true;
      }
      changed_.notify_all();
      if (ended) return;
    }
  }

  std::unique_ptr<ScanSource> source_;
  const std::optional<std::size_t> size_hint_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool wanted_ = true;  ///< the first scan is read at once
  bool ready_ = false;  ///< scan_ (or error_, or the end) waits for next()
  bool closing_ = false;
  bool ended_ = false;  ///< the end or an error was handed out (the caller's thread only)
  std::optional<Scan> scan_;
  std::exception_ptr error_;
  std::thread reader_;  ///< last: starts once the state above exists
};

}  // namespace

std::unique_ptr<ScanSource> read_ahead(std::unique_ptr<ScanSource> source) {
  return std::make_unique<ReadAheadSource>(std::move(source));
}

}  // namespace octoray
