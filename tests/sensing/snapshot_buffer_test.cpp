// The triple buffer: a writer publishing many snapshots and a reader checking that
// every snapshot it reads is complete and that snapshots never go back in time.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "kinsweep/sensing/snapshot_buffer.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

struct Big {
  std::array<std::uint64_t, 4096> seq{};  // 32 KB: a copy in progress would be seen
};

TEST(SnapshotBuffer, DefaultBeforeTheFirstPublish) {
  SnapshotBuffer<int> b;
  EXPECT_EQ(b.latest(), 0);
  b.back() = 7;
  b.publish();
  EXPECT_EQ(b.latest(), 7);
  EXPECT_EQ(b.latest(), 7);  // no new publish: the same
  b.back() = 8;
  b.publish();
  b.back() = 9;
  b.publish();
  EXPECT_EQ(b.latest(), 9);  // the newest, skipping 8
  EXPECT_EQ(b.published(), 3u);
}

TEST(SnapshotBuffer, BackIsNeverTheReadersOrTheLatest) {
  SnapshotBuffer<int> b;
  for (int i = 1; i < 100; ++i) {
    b.back() = i;
    b.publish();
    if (i % 3 == 0) {
      const int& r = b.latest();
      EXPECT_EQ(r, i);
      b.back() = -1;  // must not touch what the reader holds
      EXPECT_EQ(r, i);
    }
  }
}

TEST(SnapshotBuffer, ReaderSeesOnlyCompleteSnapshotsInOrder) {
  auto buffer = std::make_unique<SnapshotBuffer<Big>>();
  const std::uint64_t kSnapshots = static_cast<std::uint64_t>(testing::scaled(100000, 10000));
  std::atomic<bool> done{false};
  std::uint64_t reads = 0, torn = 0, backwards = 0, distinct = 0;
  std::thread reader([&] {
    std::uint64_t last = 0;
    while (true) {
      const bool finished = done.load(std::memory_order_acquire);
      const Big& s = buffer->latest();
      const std::uint64_t first = s.seq[0];
      bool complete = true;
      for (std::uint64_t v : s.seq) complete &= (v == first);
      ++reads;
      torn += !complete;
      backwards += first < last;
      distinct += first != last;
      last = first;
      if (finished) {
        // After the writer's last publish, the newest snapshot is the last one.
        EXPECT_EQ(first, kSnapshots);
        break;
      }
    }
  });
  for (std::uint64_t k = 1; k <= kSnapshots; ++k) {
    Big& b = buffer->back();
    std::fill(b.seq.begin(), b.seq.end(), k);
    buffer->publish();
  }
  done.store(true, std::memory_order_release);
  reader.join();
  EXPECT_EQ(buffer->published(), kSnapshots);
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_GE(distinct, 2u) << "the reader saw too few snapshots to test anything";
  std::printf("reads %llu, distinct snapshots seen %llu\n", static_cast<unsigned long long>(reads),
              static_cast<unsigned long long>(distinct));
}

}  // namespace
}  // namespace kinsweep
