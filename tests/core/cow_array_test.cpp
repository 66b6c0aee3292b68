// Copy-on-write chunked arrays: copies share chunks until a write, which
// clones only its chunk; and a move's result shares its origin's mesh chunks.
#include "framework/core/cow_array.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "criteria/builtin.h"
#include "framework/pd/initial_decomposition.h"
#include "framework/pd/moves.h"
#include "pd/pd_test_support.h"

namespace tailor::core {
namespace {

constexpr std::size_t kChunk = CowArray<int>::kChunkSize;

TEST(CowArray, BehavesLikeAVector) {
  std::vector<int> ref;
  CowArray<int> a;
  for (int i = 0; i < static_cast<int>(3 * kChunk + 17); ++i) {
    ref.push_back(i * 7);
    a.push_back(i * 7);
  }
  ASSERT_EQ(a.size(), ref.size());
  EXPECT_TRUE(a == ref);
  EXPECT_EQ(a.to_vector(), ref);
  EXPECT_EQ(a.chunks(), 4u);
  EXPECT_TRUE(std::equal(a.begin(), a.end(), ref.begin(), ref.end()));
  EXPECT_EQ(std::accumulate(a.begin(), a.end(), 0LL), std::accumulate(ref.begin(), ref.end(), 0LL));
  EXPECT_EQ(a.end() - a.begin(), static_cast<std::ptrdiff_t>(ref.size()));
  EXPECT_EQ(a[a.size() - 1], ref.back());
  a.resize(kChunk + 3);
  ref.resize(kChunk + 3);
  EXPECT_TRUE(a == ref);
  EXPECT_EQ(a.chunks(), 2u);
  a.resize(kChunk + 10, -1);
  ref.resize(kChunk + 10, -1);
  EXPECT_TRUE(a == ref);
  const CowArray<int> from_vector(ref);
  EXPECT_TRUE(from_vector == a);
  CowArray<int> filled;
  filled.resize(5, 9);
  EXPECT_TRUE(filled == std::vector<int>(5, 9));
  filled.clear();
  EXPECT_TRUE(filled.empty());
}

TEST(CowArray, CopiesShareChunksUntilAWriteWhichClonesOnlyItsChunk) {
  CowArray<int> a;
  for (int i = 0; i < static_cast<int>(4 * kChunk); ++i) a.push_back(i);
  CowArray<int> b = a;
  EXPECT_EQ(b.shared_chunks(a), 4u) << "a copy shares every chunk";
  b[kChunk + 5] = -1;
  EXPECT_EQ(b.shared_chunks(a), 3u) << "a write clones its chunk only";
  EXPECT_EQ(std::as_const(a)[kChunk + 5], static_cast<int>(kChunk + 5)) << "the original is kept";
  EXPECT_EQ(std::as_const(b)[kChunk + 5], -1);
  b.push_back(42);  // opens a fifth chunk of b's own
  EXPECT_EQ(a.size(), 4 * kChunk);
  EXPECT_EQ(b.size(), 4 * kChunk + 1);
  EXPECT_EQ(b.shared_chunks(a), 3u);
  EXPECT_FALSE(a == b);
  // A write into a chunk that nothing else holds does not copy it.
  CowArray<int> c;
  c.push_back(1);
  CowArray<int> d = c;
  d[0] = 2;
  EXPECT_EQ(std::as_const(c)[0], 1);
  const CowArray<int> e = d;
  EXPECT_EQ(e.shared_chunks(d), 1u);
}

TEST(CowArray, AMoveResultSharesItsOriginsUnchangedMeshChunks) {
  // Genus 8: a move rewrites two of 14 pants; its result keeps most of the
  // origin's mesh chunks instead of copying the arrays.
  const criteria::LengthCriterion length;
  const pd::Decomposition dec =
      pd::initial_decomposition(testing::generated_surface(8, 40000), length);
  int shared_moves = 0;
  for (const pd::MoveSpec& mv : pd::available_moves(dec)) {
    const pd::MoveResult r = pd::apply_move(dec, mv, length);
    if (!r.ok) continue;
    const pd::Decomposition& out = r.result;
    const std::size_t chunks = dec.positions.chunks() + dec.triangles.chunks() +
                               dec.opposite.chunks() + dec.face_patch.chunks();
    const std::size_t shared =
        out.positions.shared_chunks(dec.positions) + out.triangles.shared_chunks(dec.triangles) +
        out.opposite.shared_chunks(dec.opposite) + out.face_patch.shared_chunks(dec.face_patch);
    EXPECT_LE(shared, chunks);
    if (2 * shared > chunks) ++shared_moves;
    if (shared_moves >= 5) break;
  }
  EXPECT_GE(shared_moves, 5) << "moves share over half of their origin's mesh chunks";
}

}  // namespace
}  // namespace tailor::core
