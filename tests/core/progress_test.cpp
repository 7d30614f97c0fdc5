#include "meshfit/core/progress.h"

#include <vector>

#include <gtest/gtest.h>

namespace meshfit {
namespace {

TEST(ProgressSpan, parts_map_into_their_share_and_never_go_back) {
  std::vector<double> got;
  const ProgressSpan whole([&got](double f) { got.push_back(f); });
  const ProgressSpan first = whole.sub(0.0, 0.5), second = whole.sub(0.5, 1.0);
  first.report(0.5);
  second.sub(0.5, 1.0).report(0.0);  // 0.75
  first.report(1.0);                 // 0.5: behind, not reported
  whole.report(1.0);
  EXPECT_EQ(got, (std::vector<double>{0.25, 0.75, 1.0}));
}

TEST(ProgressSpan, reports_about_every_step_and_always_the_end) {
  std::vector<double> got;
  const ProgressSpan span([&got](double f) { got.push_back(f); }, 0.1);
  for (int i = 0; i <= 1000; ++i) span.report(i / 1000.0);
  EXPECT_GE(got.size(), 10u);
  EXPECT_LE(got.size(), 11u);
  for (std::size_t i = 1; i + 1 < got.size(); ++i) EXPECT_GE(got[i] - got[i - 1], 0.1 - 1e-12);  // all but the end
  EXPECT_EQ(got.back(), 1.0);
  span.report(1.0);  // once only
  EXPECT_LE(got.size(), 11u);
}

TEST(ProgressSpan, the_rest_starts_where_the_last_report_stopped) {
  std::vector<double> got;
  const ProgressSpan span([&got](double f) { got.push_back(f); });
  span.sub(0.0, 0.5).report(0.8);  // 0.4, then the phase is started again over what is left
  span.rest().sub(0.0, 0.5).report(1.0);
  EXPECT_EQ(got, (std::vector<double>{0.4, 0.7}));
}

TEST(ProgressSpan, out_of_range_fractions_are_clamped) {
  std::vector<double> got;
  const ProgressSpan span([&got](double f) { got.push_back(f); });
  span.report(-3.0);
  span.report(7.0);
  EXPECT_EQ(got, (std::vector<double>{0.0, 1.0}));
}

TEST(ProgressSpan, without_a_callback_it_is_inactive_and_gives_no_callback) {
  const ProgressSpan span;
  EXPECT_FALSE(span.active());
  EXPECT_FALSE(span.sub(0.2, 0.4).callback());
  span.report(0.5);  // nothing to call
  const ProgressSpan empty{std::function<void(double)>()};
  EXPECT_FALSE(empty.active());
}

}  // namespace
}  // namespace meshfit
