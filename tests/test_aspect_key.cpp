#include <gtest/gtest.h>

#include <set>
#include <thread>
#include <vector>

#include <hammer/aspect_key.hpp>

using namespace HAMMER;

TEST(AspectKey, SameNameSameId) {
  const AspectKey a("left_elbow");
  const AspectKey b(std::string("left_elbow"));
  const AspectKey c("right_elbow");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(a.name(), "left_elbow");
  EXPECT_EQ(detail::aspectKey(c.id()).name(), "right_elbow");
  EXPECT_EQ(detail::findAspectId("left_elbow"), a.id());
  EXPECT_EQ(detail::findAspectId("no-such-aspect-ever"), detail::kNoAspect);
}

TEST(AspectKey, ConcurrentInterningGivesOneIdPerName) {
  std::vector<std::vector<std::uint32_t>> ids(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < ids.size(); ++t) {
    threads.emplace_back([t, &ids] {
      for (int i = 0; i < 500; ++i) ids[t].push_back(AspectKey("concurrent" + std::to_string(i)).id());
    });
  }
  for (auto& thread : threads) thread.join();
  for (std::size_t t = 1; t < ids.size(); ++t) EXPECT_EQ(ids[t], ids[0]);
  EXPECT_EQ(std::set<std::uint32_t>(ids[0].begin(), ids[0].end()).size(), 500u);
}
