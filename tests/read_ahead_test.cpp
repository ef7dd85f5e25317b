// SPDX-License-Identifier: BSD-3-Clause
// read_ahead: the same scans and errors as the source, in the same order, on any timing.
#include <octoray/io.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

namespace octoray {
namespace {

/// Scans whose single point's x is their index, an IoError instead of scan `fail_at`, and
/// a pause before each scan so that the caller sometimes waits and sometimes does not.
class CountingSource final : public ScanSource {
 public:
  CountingSource(int scan_count, int fail_at, std::atomic<int>& reads)
      : scan_count_(scan_count), fail_at_(fail_at), reads_(reads) {}

  std::optional<Scan> next() override {
    if (next_ == scan_count_) return std::nullopt;
    ++reads_;
    std::this_thread::sleep_for(std::chrono::microseconds(next_ % 3 == 0 ? 2000 : 0));
    if (next_ == fail_at_) throw IoError("scans.test: scan " + std::to_string(next_) + ": bad");
    Scan scan;
    scan.points_world.emplace_back(static_cast<float>(next_++), 0.0f, 0.0f);
    return scan;
  }

  std::optional<std::size_t> size_hint() const override { return static_cast<std::size_t>(scan_count_); }

 private:
  int scan_count_;
  int fail_at_;
  std::atomic<int>& reads_;
  int next_ = 0;
};

TEST(ReadAhead, GivesEveryScanInOrderThenTheEnd) {
  std::atomic<int> reads{0};
  const auto source = read_ahead(std::make_unique<CountingSource>(20, -1, reads));
  EXPECT_EQ(source->size_hint(), std::optional<std::size_t>(20));
  for (int i = 0; i < 20; ++i) {
    const auto scan = source->next();
    ASSERT_TRUE(scan) << "scan " << i;
    ASSERT_EQ(scan->points_world.size(), 1u);
    EXPECT_EQ(scan->points_world[0].x(), static_cast<float>(i));
    if (i % 4 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // the reader gets ahead
  }
  EXPECT_FALSE(source->next());
  EXPECT_FALSE(source->next());  // and stays at the end
}

TEST(ReadAhead, RaisesAnErrorAfterTheScansBeforeIt) {
  std::atomic<int> reads{0};
  const auto source = read_ahead(std::make_unique<CountingSource>(10, 4, reads));
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(source->next()) << "scan " << i;
  try {
    source->next();
    FAIL() << "scan 4 should raise";
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "scans.test: scan 4: bad");
  }
  EXPECT_FALSE(source->next());
  EXPECT_EQ(reads.load(), 5);  // nothing read after the error
}

TEST(ReadAhead, ReadsAtMostOneScanAhead) {
  std::atomic<int> reads{0};
  const auto source = read_ahead(std::make_unique<CountingSource>(10, -1, reads));
  ASSERT_TRUE(source->next());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(reads.load(), 2);
}

TEST(ReadAhead, ClosesWhileTheReaderIsBusy) {
  std::atomic<int> reads{0};
  { const auto source = read_ahead(std::make_unique<CountingSource>(1000, -1, reads)); }
  {
    const auto source = read_ahead(std::make_unique<CountingSource>(1000, -1, reads));
    ASSERT_TRUE(source->next());
  }
  EXPECT_LE(reads.load(), 3);
}

}  // namespace
}  // namespace octoray
