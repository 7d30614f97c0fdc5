// The editor's API under concurrent requests (the server answers on several threads): edits,
// undos, redos and fits from three threads at once leave the session's revisions consistent.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "corner_move.h"
#include "view_test_util.h"
#include "viewer/view_api.h"

namespace meshfit {
namespace {

TEST(ViewApiConcurrency, edits_undos_and_fits_at_once_keep_the_revisions_consistent) {
  // Given a session on the sphere and an edit it accepts,
  view::ViewSession session = test::sphere_session();
  const auto move = test::corner_move(session);
  ASSERT_TRUE(move);
  view::ViewApi api(std::move(session), test::small_page());
  std::mutex mutex;
  std::vector<long long> revisions;  // of every successful change, from its response
  std::size_t changes = 0, fits = 0;
  auto post = [&](const char* path, const std::string& body) {
    const view::ApiResponse r = api.handle({"POST", path, body, "application/json", ""});
    EXPECT_TRUE(r.status == 200 || r.status == 409 || r.status == 422) << path << ": " << r.status << " " << r.body;
    return r;
  };
  //! A change request: its revision kept when it was applied.
  // Edits wait while a fit runs (409), so the fits start once one change is in or the edits are
  // over: otherwise, on a loaded machine, three fits can cover every edit and undo.
  std::atomic<bool> changed{false}, edits_done{false};
  auto change = [&](const char* path, const std::string& body) {
    const view::ApiResponse r = post(path, body);
    if (r.status != 200) return;
    std::lock_guard lock(mutex);
    revisions.push_back(r.json()["revision"].get<long long>());
    ++changes;
    changed = true;
  };
  // when one thread edits, one undoes and redoes, and one fits, all at once,
  std::vector<std::thread> threads;
  threads.emplace_back([&] {
    for (int i = 0; i < 12; ++i) change("/api/edit", move->dump());
    edits_done = true;
  });
  threads.emplace_back([&] {
    for (int i = 0; i < 24; ++i) change(i % 2 ? "/api/redo" : "/api/undo", "{}");
  });
  threads.emplace_back([&] {
    while (!changed && !edits_done) std::this_thread::yield();
    for (int i = 0; i < 3; ++i) {
      const view::ApiResponse r = test::fit_and_wait(api, R"({"control_points": 4, "corrections": 0})");
      ASSERT_EQ(r.status, 200) << r.body;
      EXPECT_EQ(r.json()["c0_gap"].get<double>(), 0.0);
      std::lock_guard lock(mutex);
      ++fits;
    }
  });
  for (std::thread& t : threads) t.join();
  // then every successful change got its own revision, one after the other, and the session's is
  // the last of them; the history is as long as the edits made it, and the last fit is of a state.
  ASSERT_GT(changes, 0u);
  EXPECT_EQ(fits, 3u);
  std::sort(revisions.begin(), revisions.end());
  EXPECT_EQ(std::set<long long>(revisions.begin(), revisions.end()).size(), revisions.size());
  const nlohmann::json summary = api.handle({"GET", "/api/session", "", "", ""}).json();
  EXPECT_EQ(summary["revision"].get<long long>(), revisions.back());
  EXPECT_EQ(revisions.front(), 1);
  EXPECT_EQ(revisions.back(), static_cast<long long>(revisions.size()));
  EXPECT_LT(summary["history"]["position"].get<std::size_t>(), summary["history"]["size"].get<std::size_t>());
  EXPECT_EQ(summary["edits"].get<std::size_t>(), summary["history"]["position"].get<std::size_t>());
  const nlohmann::json fit = api.handle({"GET", "/api/fit", "", "", ""}).json();
  EXPECT_EQ(fit["c0_gap"].get<double>(), 0.0);
}

}  // namespace
}  // namespace meshfit
