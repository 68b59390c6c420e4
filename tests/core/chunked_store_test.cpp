#include "tandem/core/chunked_store.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace tandem {
namespace {

struct Counted {
  static int alive;
  Counted() { ++alive; }
  ~Counted() { --alive; }
  Eigen::Matrix4d m;  // 16-byte alignment required by Eigen
  std::size_t id = 0;
};
int Counted::alive = 0;

TEST(ChunkedStore, ElementsStayWhereTheyWereAcrossChunks) {
  {
    ChunkedStore<Counted, 7> store;
    std::vector<const Counted*> where;
    for (std::size_t i = 0; i < 50; ++i) {
      Counted& c = store.emplace_back();
      c.id = i;
      c.m.setConstant(static_cast<double>(i));
      where.push_back(&c);
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(&c) % alignof(Counted), 0u);
    }
    ASSERT_EQ(store.size(), 50u);
    EXPECT_EQ(Counted::alive, 50);
    for (std::size_t i = 0; i < 50; ++i) {
      EXPECT_EQ(&store[i], where[i]);  // never moved by growing
      EXPECT_EQ(store[i].id, i);
      EXPECT_EQ(store[i].m(3, 3), static_cast<double>(i));
    }
    ChunkedStore<Counted, 7> moved(std::move(store));
    EXPECT_EQ(moved.size(), 50u);
    EXPECT_EQ(store.size(), 0u);  // NOLINT: the moved-from store is empty
    EXPECT_EQ(&moved[49], where[49]);
    ChunkedStore<Counted, 7> assigned;
    assigned.emplace_back();
    EXPECT_EQ(Counted::alive, 51);
    assigned = std::move(moved);  // destroys the one it held
    EXPECT_EQ(Counted::alive, 50);
    EXPECT_EQ(assigned[10].id, 10u);
  }
  EXPECT_EQ(Counted::alive, 0);  // every element destroyed once
}

TEST(ChunkedStore, LargeChunksStartOnAHugePageBoundary) {
  struct Big {
    double x[1024];  // 8 KiB: 512 of them fill 4 MiB
  };
  ChunkedStore<Big, 512> store;
  Big& first = store.emplace_back();
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(&first) % kHugePageBytes, 0u);
  for (int i = 0; i < 600; ++i) store.emplace_back().x[1023] = i;
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(&store[512]) % kHugePageBytes, 0u);
  EXPECT_EQ(store[600].x[1023], 599.0);
}

}  // namespace
}  // namespace tandem
