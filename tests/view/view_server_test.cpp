// The viewer's HTTP layer on a real socket (127.0.0.1, a free port), with httplib's client.

#include "viewer/view_server.h"

#include <thread>

#include <gtest/gtest.h>
#include <httplib.h>

#include "view_test_util.h"

namespace meshfit {
namespace {

class ViewServerTest : public ::testing::Test {
 protected:
  ViewServerTest() : api_(test::sphere_session(), test::small_page()), server_(api_) {
    port_ = server_.bind(0);
    thread_ = std::thread([this] { server_.run(); });
  }
  ~ViewServerTest() override {
    server_.stop();
    thread_.join();
  }
  httplib::Client client() const { return httplib::Client("127.0.0.1", port_); }
  static nlohmann::json json(const httplib::Result& r) { return nlohmann::json::parse(r->body); }

  view::ViewApi api_;
  view::ViewServer server_;
  int port_ = 0;
  std::thread thread_;
};

TEST_F(ViewServerTest, serves_the_page_and_the_api_on_loopback) {
  EXPECT_GT(port_, 0);
  EXPECT_EQ(server_.url(), "http://127.0.0.1:" + std::to_string(port_) + "/");
  auto c = client();
  EXPECT_FALSE(server_.page_opened());
  const auto page = c.Get("/");
  ASSERT_TRUE(page) << httplib::to_string(page.error());
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_TRUE(server_.page_opened());
  const auto session = c.Get("/api/session");
  ASSERT_TRUE(session);
  EXPECT_EQ(session->status, 200);
  EXPECT_EQ(json(session)["edits"], 0);
  EXPECT_EQ(session->get_header_value("Cache-Control"), "no-store");
}

TEST_F(ViewServerTest, edits_and_refusals_over_http) {
  auto c = client();
  const auto ok = c.Post("/api/edit", test::point_op("add_corner", Vec3(0, 0, 1.0004)).dump(), "application/json");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200) << ok->body;
  EXPECT_EQ(json(ok)["edits"], 1);
  const auto bad = c.Post("/api/edit", "{oops", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(json(bad)["error"].get<std::string>().find("malformed JSON"), std::string::npos);
  const auto refused = c.Post("/api/edit", test::point_op("add_corner", Vec3(9, 9, 9)).dump(), "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 422);
  const auto undo = c.Post("/api/undo", "", "application/json");
  ASSERT_TRUE(undo);
  EXPECT_EQ(undo->status, 200);
  EXPECT_EQ(json(undo)["edits"], 0);
}

TEST_F(ViewServerTest, unknown_paths_are_404_and_never_reach_the_file_system) {
  auto c = client();
  for (const char* path : {"/etc/passwd", "/../../../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/api/../main.js", "/index.html"}) {
    const auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path << ": " << r->body;
  }
}

TEST_F(ViewServerTest, bodies_over_one_megabyte_are_413) {
  auto c = client();
  const std::string big(api_.options().max_body + 1, ' ');
  const auto r = c.Post("/api/edit", big, "application/json");
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, 413);
  EXPECT_EQ(json(r)["status"], 413);
  EXPECT_EQ(json(c.Get("/api/session"))["edits"], 0);
}

TEST(ViewServer, the_page_s_scripts_are_sent_uncompressed) {
  // Compressing a megabyte of three.js on every request would take seconds.
  const view::WebAssets assets = view::WebAssets::load(view::default_web_dir());
  view::ViewApi api(test::sphere_session(), assets);
  view::ViewServer server(api);
  const int port = server.bind(0);
  std::thread thread([&] { server.run(); });
  httplib::Client c("127.0.0.1", port);
  const auto r = c.Get("/vendor/three.module.js", {{"Accept-Encoding", "gzip, deflate, br"}});
  server.stop();
  thread.join();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "");
  EXPECT_EQ(r->body, assets.find("/vendor/three.module.js")->body);
}

TEST_F(ViewServerTest, requests_naming_another_host_are_403) {
  auto c = client();
  const auto r = c.Get("/api/session", {{"Host", "attacker.example"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  const auto ok = c.Get("/api/session", {{"Host", "localhost:" + std::to_string(port_)}});
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

}  // namespace
}  // namespace meshfit
