// Fits in the background: POST /api/fit answers at once (202) and the fit runs in its own thread;
// the server keeps answering (the session, the page), edits wait with "a fit is running"; the
// progress goes through the pipeline's stages and never decreases; a cancel stops the fit within
// half a second and leaves no fit; the memory estimate refuses what exceeds the budget with what it
// would need, and the session's limits say which control points are admitted.

#include <chrono>
#include <iostream>
#include <thread>

#include <gtest/gtest.h>

#include "meshfit/core/cancel.h"
#include "meshfit/fit/fit_layout.h"
#include "corner_move.h"
#include "view_test_util.h"

namespace meshfit {
namespace {

using view::ApiResponse;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A layout of many small patches on a fine sphere: a fit of 40 control points per side takes
// seconds, long enough to look at while it runs.
SegmentLayoutOptions small_patches() {
  SegmentLayoutOptions o;
  o.tiles.tiles.max_tile_radius = 0.1;
  o.tiles.tiles.min_tile_faces = 200;
  return o;
}

class ViewFitJobTest : public ::testing::Test {
 protected:
  explicit ViewFitJobTest(view::ApiOptions options = {})
      : mesh_(test::shape_mesh(shapes::icosphere(5))), api_(view::ViewSession(mesh_, {}, small_patches()), test::small_page(), options) {}

  ApiResponse get(const std::string& path) { return api_.handle({"GET", path, "", "", ""}); }
  ApiResponse post(const std::string& path, const std::string& body) { return api_.handle({"POST", path, body, "application/json", ""}); }
  nlohmann::json progress() { return get("/api/fit/progress").json(); }
  //! Polls the progress until `until` holds (or 120 s pass); returns the last one.
  template <class Until>
  nlohmann::json wait_for(Until until) {
    const auto start = Clock::now();
    nlohmann::json p = progress();
    while (!until(p) && seconds_since(start) < 120) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      p = progress();
    }
    return p;
  }
  static bool ended(const nlohmann::json& p) {
    const std::string s = p["state"].get<std::string>();
    return s == "done" || s == "failed" || s == "cancelled";
  }
  static void expect_error(const ApiResponse& r, int status, const std::string& words) {
    EXPECT_EQ(r.status, status) << r.body;
    EXPECT_NE(r.json()["error"].get<std::string>().find(words), std::string::npos) << r.body;
  }

  std::shared_ptr<const SurfaceMesh> mesh_;
  view::ViewApi api_;
};

TEST_F(ViewFitJobTest, the_server_keeps_answering_while_a_fit_runs_and_edits_wait) {
  EXPECT_EQ(progress()["state"], "idle");
  const auto move = test::corner_move(view::ViewSession(mesh_, {}, small_patches()));
  ASSERT_TRUE(move);
  // When a long fit is started,
  const auto start = Clock::now();
  const ApiResponse started = post("/api/fit", R"({"control_points": 40, "corrections": 3})");
  // then the answer comes at once, before the fit is done,
  ASSERT_EQ(started.status, 202) << started.body;
  EXPECT_LT(seconds_since(start), 1.0);
  EXPECT_EQ(started.json()["state"], "running");
  // the session, the layout and the page answer while it runs, and say a fit is running,
  const auto asked = Clock::now();
  const ApiResponse session = get("/api/session");
  ASSERT_EQ(session.status, 200);
  EXPECT_EQ(session.json()["fit_job"]["state"], "running");
  EXPECT_EQ(get("/api/layout").status, 200);
  EXPECT_EQ(get("/").status, 200);
  EXPECT_LT(seconds_since(asked), 1.0);
  // edits, undo and another fit are refused with the reason, and the session stays as it was,
  expect_error(post("/api/edit", move->dump()), 409, "a fit is running");
  expect_error(post("/api/undo", "{}"), 409, "a fit is running");
  expect_error(post("/api/fit", "{}"), 409, "a fit is running");
  EXPECT_EQ(get("/api/session").json()["revision"], 0);
  // the progress goes through the stages and never decreases,
  std::vector<std::string> stages;
  double last = 0;
  bool decreased = false;
  const nlohmann::json end = wait_for([&](const nlohmann::json& p) {
    if (stages.empty() || stages.back() != p["stage"]) stages.push_back(p["stage"].get<std::string>());
    decreased |= p["fraction"].get<double>() < last;
    last = p["fraction"].get<double>();
    return ended(p);
  });
  EXPECT_FALSE(decreased);
  ASSERT_EQ(end["state"], "done") << end.dump();
  EXPECT_EQ(end["fraction"], 1.0);
  EXPECT_NE(std::find(stages.begin(), stages.end(), "fit"), stages.end());
  EXPECT_NE(std::find(stages.begin(), stages.end(), "deviation"), stages.end());
  // and once it is done the fit is the last fit and edits go through again.
  const ApiResponse fit = get("/api/fit");
  ASSERT_EQ(fit.status, 200);
  EXPECT_EQ(fit.json()["control_points"], 40);
  EXPECT_EQ(post("/api/edit", move->dump()).status, 200);
}

TEST_F(ViewFitJobTest, a_cancel_stops_the_fit_within_half_a_second_and_leaves_no_fit) {
  // Given a fit of 60 control points per side (tens of seconds) in its parameter corrections (the
  // least squares set up: their analysis and factorization poll the flag),
  ASSERT_EQ(post("/api/fit", R"({"control_points": 60})").status, 202);
  nlohmann::json p = wait_for([](const nlohmann::json& q) { return (q["stage"] == "fit" && q["stage_fraction"].get<double>() > 0) || ended(q); });
  ASSERT_EQ(p["state"], "running") << p.dump();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // when it is cancelled,
  const auto cancelled = Clock::now();
  const ApiResponse r = post("/api/fit/cancel", "{}");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["state"], "cancelling");
  p = wait_for(ended);
  const double seen = seconds_since(cancelled);
  // then it has stopped within half a second (as the fit's thread measures it; seen from here,
  // the polling and this thread's own scheduling on a busy machine add to it),
  ASSERT_EQ(p["state"], "cancelled") << p.dump();
  EXPECT_LT(p["cancel_seconds"].get<double>(), 0.5) << p.dump();
  EXPECT_LT(seen, 1.0);
  std::cout << "cancel: " << p["cancel_seconds"].get<double>() << " s in the fit's thread, " << seen << " s seen\n";
  EXPECT_EQ(p["status"], 409);
  // there is no fit, nothing to cancel, and a new fit can start.
  expect_error(get("/api/fit"), 404, "no fit yet");
  expect_error(post("/api/fit/cancel", "{}"), 409, "no fit is running");
  EXPECT_EQ(test::fit_and_wait(api_, R"({"control_points": 4, "corrections": 0})").status, 200);
}

TEST_F(ViewFitJobTest, the_api_going_away_cancels_its_fit) {
  std::optional<view::ViewApi> api(std::in_place, view::ViewSession(mesh_, {}, small_patches()), test::small_page());
  ASSERT_EQ(api->handle({"POST", "/api/fit", R"({"control_points": 60})", "application/json", ""}).status, 202);
  for (;;) {  // into the corrections, as above
    const nlohmann::json p = api->handle({"GET", "/api/fit/progress", "", "", ""}).json();
    if (p["stage"] == "fit" && p["stage_fraction"].get<double>() > 0) break;
    ASSERT_EQ(p["state"], "running");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(api->cancel_fit());
  const auto start = Clock::now();
  api.reset();
  EXPECT_LT(seconds_since(start), 1.0);  // the fit stops within 0.5 s (as above) and is joined
  std::cout << "cancel and join: " << seconds_since(start) << " s\n";
}

class ViewFitBudgetTest : public ViewFitJobTest {
 protected:
  static view::ApiOptions budget() {
    view::ApiOptions o;
    o.memory_budget = 300'000'000;
    return o;
  }
  ViewFitBudgetTest() : ViewFitJobTest(budget()) {}
};

TEST_F(ViewFitBudgetTest, fits_over_the_memory_budget_are_refused_with_what_they_would_need) {
  // Given a budget of 300 MB, the session says how many control points fit it,
  const nlohmann::json limits = get("/api/session").json()["fit_limits"];
  EXPECT_EQ(limits["memory_budget"], 300'000'000);
  const int most = limits["largest_control_points"].get<int>();
  ASSERT_GE(most, 4);
  ASSERT_LT(most, 200);
  // a fit of one more is refused before it starts, saying what it would need and what to do,
  const ApiResponse refused = post("/api/fit", nlohmann::json{{"control_points", most + 1}}.dump());
  expect_error(refused, 422, "would need about");
  expect_error(refused, 422, "budget is 300 MB");
  expect_error(refused, 422, "use at most " + std::to_string(most) + " control points");
  EXPECT_EQ(progress()["state"], "idle");
  // so is a tolerance whose largest fit (every subdivision, the most control points) would not fit,
  expect_error(post("/api/fit", R"({"control_points": 4, "tolerance": 1e-6, "max_control_points": 200})"), 422, "would need about");
  // and a fit of `most` is admitted and ends with its estimate reported.
  const ApiResponse admitted = post("/api/fit", nlohmann::json{{"control_points", most}, {"corrections", 0}}.dump());
  ASSERT_EQ(admitted.status, 202) << admitted.body;
  const std::size_t estimate = admitted.json()["estimate"]["bytes"].get<std::size_t>();
  EXPECT_LE(estimate, 300'000'000u);
  EXPECT_GT(estimate, 0u);
  EXPECT_EQ(wait_for(ended)["state"], "done");
}

TEST(FitCancelFlag, a_set_flag_stops_the_library_fit_with_cancelled) {
  // The library's own hook: fit_layout with FitOptions::cancel set throws Cancelled, unset fits.
  const auto mesh = test::shape_mesh(shapes::icosphere(3));
  const view::ViewSession session(mesh, {});
  FitLayoutOptions options;
  options.fit.control_points = 6;
  std::atomic<bool> cancel{true};
  options.fit.cancel = &cancel;
  EXPECT_THROW(fit_layout(session.current().layout, options), Cancelled);
  cancel = false;
  EXPECT_EQ(fit_layout(session.current().layout, options).result.report.control_points, 6);
}

}  // namespace
}  // namespace meshfit
