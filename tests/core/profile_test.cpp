// The run profile: counters add up across TBB threads, timers and counts
// are no-ops without an active profile, scopes nest and restore, and kernel
// calls are recorded only when asked for (the counters always).
#include "framework/core/profile.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

namespace tailor::core {
namespace {

TEST(Profile, CountersAddUpAcrossThreads) {
  Profile p;
  const ProfileScope scope(&p);
  tbb::parallel_for(0, 1000, [](int) {
    profile_count("things");
    const ScopedTimer t("work");
  });
  const auto c = p.counters();
  EXPECT_EQ(c.at("things"), 1000);
  EXPECT_EQ(c.at("work_calls"), 1000);
  EXPECT_GE(c.at("work_seconds"), 0);
}

TEST(Profile, NothingIsCountedWithoutAnActiveProfile) {
  Profile p;
  {
    const ProfileScope scope(&p);
    profile_count("inside", 2);
  }
  EXPECT_EQ(active_profile(), nullptr);
  profile_count("outside");
  { const ScopedTimer t("outside_timer"); }
  const auto c = p.counters();
  EXPECT_EQ(c.size(), 1u);
  EXPECT_EQ(c.at("inside"), 2);
}

TEST(Profile, ScopesNestAndRestore) {
  Profile outer, inner;
  const ProfileScope a(&outer);
  {
    const ProfileScope b(&inner);
    EXPECT_EQ(active_profile(), &inner);
    profile_count("x");
  }
  EXPECT_EQ(active_profile(), &outer);
  profile_count("y");
  EXPECT_EQ(inner.counters().count("y"), 0u);
  EXPECT_EQ(outer.counters().count("x"), 0u);
  EXPECT_EQ(outer.counters().at("y"), 1);
}

TEST(Profile, KernelCallsAreCountedAlwaysAndRecordedOnRequest) {
  const KernelCall call{
      .nodes = 100, .cut_points = 3, .searches = 4, .settled = 250, .route = 2, .seconds = 0.5};
  Profile counting(false), recording(true);
  counting.add_kernel_call(call);
  recording.add_kernel_call(call);
  recording.add_kernel_call(call);
  EXPECT_TRUE(counting.kernel_calls().empty());
  ASSERT_EQ(recording.kernel_calls().size(), 2u);
  EXPECT_EQ(recording.kernel_calls()[1].settled, 250);
  const auto c = recording.counters();
  EXPECT_EQ(c.at("kernel_calls"), 2);
  EXPECT_EQ(c.at("kernel_nodes"), 200);
  EXPECT_EQ(c.at("kernel_settled"), 500);
  EXPECT_EQ(c.at("kernel_searches"), 8);
  EXPECT_DOUBLE_EQ(c.at("kernel_seconds"), 1.0);
  EXPECT_EQ(counting.counters().at("kernel_calls"), 1);
}

}  // namespace
}  // namespace tailor::core
