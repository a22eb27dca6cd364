#include <gtest/gtest.h>

#include "coco/housekeep/metrics.h"

namespace coco::housekeep {

// Worked by hand: belief (0.5, 0.2, 0.2, 0.1), the object on option 1 (0.2): one option above
// (0.5), one tied (option 2), one below.
TEST(SearchLooks, CountsHigherOptionsAndSharesTies) {
  const std::vector<double> b = {0.5, 0.2, 0.2, 0.1};
  EXPECT_DOUBLE_EQ(SearchLooks(b, 1, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(SearchLooks(b, 1, 1.0), 3.0);
  EXPECT_DOUBLE_EQ(SearchLooks(b, 0, 0.5), 1.0);  // the top option: found at the first look
  EXPECT_DOUBLE_EQ(SearchLooks(b, 3, 0.5), 4.0);  // the last: every other option first
}

TEST(SearchLooks, UniformBeliefNeedsHalfThePlusOne) {
  const std::vector<double> u(8, 1.0 / 8);
  for (int t = 0; t < 8; ++t) EXPECT_DOUBLE_EQ(SearchLooks(u, t, 0.5), 4.5);
}

}  // namespace coco::housekeep
