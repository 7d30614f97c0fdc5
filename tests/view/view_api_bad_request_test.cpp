// Bad requests to the viewer's API are the client's fault: 4xx with the reason, the session
// unchanged. Non-finite numbers, bytes that are not UTF-8 and values out of range, through
// ViewApi::handle and over a real socket; 500 only for a fault of the server, and then logged.

#include "viewer/view_api.h"

#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>
#include <httplib.h>

#include "view_test_util.h"
#include "viewer/view_server.h"

namespace meshfit {
namespace {

using view::ApiResponse;

class ViewApiBadRequestTest : public ::testing::Test {
 protected:
  ViewApiBadRequestTest() : api_(test::sphere_session(), test::small_page(), logging_options()) {}

  view::ApiOptions logging_options() {
    view::ApiOptions o;
    o.log = [this](const std::string& line) { log_.push_back(line); };
    return o;
  }
  ApiResponse post(const std::string& path, const std::string& body) { return api_.handle({"POST", path, body, "application/json", ""}); }
  std::uint64_t revision() { return api_.handle({"GET", "/api/session", "", "", ""}).json()["revision"].get<std::uint64_t>(); }

  // The answer is `status`, its body valid JSON whose error has these words, and nothing was logged.
  void expect_refused(const ApiResponse& r, int status, const std::string& words) {
    EXPECT_EQ(r.status, status) << r.body;
    const nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << "not JSON: " << r.body;
    EXPECT_EQ(j["status"], status);
    EXPECT_NE(j["error"].get<std::string>().find(words), std::string::npos) << j["error"];
    EXPECT_TRUE(log_.empty()) << log_.front();
  }

  std::vector<std::string> log_;
  view::ViewApi api_;
};

TEST_F(ViewApiBadRequestTest, numbers_beyond_a_double_are_400_with_the_reason) {
  const std::uint64_t before = revision();
  const char* too_large = "numbers must be finite doubles";
  expect_refused(post("/api/edit", R"({"op": "add_corner", "at": [1e999, 0, 0]})"), 400, too_large);
  expect_refused(post("/api/edit", R"({"op": "move_corner", "corner": 0, "to": [0, -1e400, 0]})"), 400, too_large);
  expect_refused(post("/api/edit", R"({"op": "merge", "patches": [1e999, 0]})"), 400, too_large);
  expect_refused(post("/api/edit", "1e999"), 400, too_large);
  expect_refused(post("/api/fit", R"({"tolerance": 1e999})"), 400, too_large);
  expect_refused(post("/api/fit", R"({"control_points": 1e999})"), 400, too_large);
  EXPECT_EQ(revision(), before);
}

TEST_F(ViewApiBadRequestTest, bodies_that_are_not_utf8_are_400_with_the_offset) {
  const std::uint64_t before = revision();
  expect_refused(post("/api/edit", "{\"op\": \"\xff\"}"), 400, "not valid UTF-8: byte 255 at offset 8");
  expect_refused(post("/api/edit", "{\"op\": \"add_corner\", \"\xc3\": 1}"), 400, "not valid UTF-8: byte 195 at offset 22");
  expect_refused(post("/api/edit", "\xc0\xaf"), 400, "offset 0");          // overlong '/'
  expect_refused(post("/api/edit", "{\"op\": \"\xed\xa0\x80\"}"), 400, "offset 8");  // a surrogate
  expect_refused(post("/api/edit", "{\"op\": \"\xf4\x90\x80\x80\"}"), 400, "offset 8");  // past U+10FFFF
  expect_refused(post("/api/edit", "{\"op\": \"\xe2\x82"), 400, "offset 8");  // cut off
  expect_refused(post("/api/fit", "{\"\xff\": 1}"), 400, "not valid UTF-8");
  // Well-formed multi-byte text passes on to the operation, which names it back.
  expect_refused(post("/api/edit", "{\"op\": \"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"}"), 422,
                 "unknown operation \"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"");
  // A NUL is named escaped, whole.
  expect_refused(post("/api/edit", R"({"op": "me\u0000rge"})"), 422, R"(unknown operation "me\u0000rge" (known: add_corner)");
  expect_refused(post("/api/fit", R"({"kn\u0000ots": 1})"), 400, R"(unknown option "kn\u0000ots" (known: control_points)");
  EXPECT_EQ(revision(), before);
}

TEST_F(ViewApiBadRequestTest, undo_and_redo_with_a_bad_body_are_400_and_change_nothing) {
  ASSERT_EQ(post("/api/edit", test::point_op("add_corner", Vec3(0, 0, 1.0004)).dump()).status, 200);
  const std::uint64_t before = revision();
  expect_refused(post("/api/undo", "[1e999]"), 400, "numbers must be finite doubles");
  expect_refused(post("/api/undo", "\xfe"), 400, "not valid UTF-8");
  EXPECT_EQ(revision(), before);
  ASSERT_EQ(post("/api/undo", "").status, 200);
  expect_refused(post("/api/redo", "{\"a\": \"\xc0\x80\"}"), 400, "not valid UTF-8: byte 192 at offset 7");
}

TEST_F(ViewApiBadRequestTest, paths_methods_and_types_that_are_not_utf8_get_a_json_error) {
  // The message quotes the request: its invalid bytes are sent as U+FFFD.
  expect_refused(api_.handle({"GET", "/api/\xff", "", "", ""}), 404, "no route GET /api/\xef\xbf\xbd");
  expect_refused(api_.handle({"GET", "/api/patches/\xff", "", "", ""}), 404, "ids are numbers");
  expect_refused(api_.handle({"P\xffST", "/api/edit", "{}", "application/json", ""}), 405, "only POST");
  expect_refused(api_.handle({"POST", "/api/edit", "{}", "text/\xff", ""}), 415, "text/\xef\xbf\xbd");
  view::ViewApi guarded(test::sphere_session(), test::small_page(), logging_options());
  guarded.set_allowed_hosts({"127.0.0.1:1"});
  expect_refused(guarded.handle({"GET", "/api/session", "", "", "h\xff:1"}), 403, "is not this server");
}

TEST_F(ViewApiBadRequestTest, a_title_that_is_not_utf8_does_not_break_the_session) {
  view::ApiOptions o = logging_options();
  o.title = "m\xff.off";  // a file name is bytes
  view::ViewApi api(test::sphere_session(), test::small_page(), o);
  const ApiResponse r = api.handle({"GET", "/api/session", "", "", ""});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["title"], "m\xef\xbf\xbd.off");
}

TEST_F(ViewApiBadRequestTest, values_out_of_range_are_4xx_with_the_reason) {
  const std::uint64_t before = revision();
  expect_refused(post("/api/edit", R"({"op": "move_corner", "corner": 2147483648, "to": [0, 0, 1]})"), 400,
                 "\"corner\" = 2147483648 is not a corner id");
  expect_refused(post("/api/edit", R"({"op": "move_corner", "corner": 18446744073709551615, "to": [0, 0, 1]})"), 400, "is not a corner id");
  expect_refused(post("/api/edit", R"({"op": "merge", "patches": [-1, 0]})"), 400, "is not a patch id");
  expect_refused(post("/api/edit", R"({"op": "move_corner", "corner": 2147483647, "to": [0, 0, 1]})"), 422, "there is no corner 2147483647");
  expect_refused(post("/api/edit", R"({"op": "split", "patch": 9999, "from": [0, 0, 1], "to": [1, 0, 0]})"), 422, "there is no patch 9999");
  expect_refused(post("/api/edit", R"({"op": "add_corner", "at": [5, 5, 5]})"), 422, "farther than the tolerance");
  expect_refused(post("/api/fit", R"({"control_points": 201})"), 400, "\"control_points\" must be a whole number from 4 to 200");
  expect_refused(post("/api/fit", R"({"control_points": 3})"), 400, "from 4 to 200");
  expect_refused(post("/api/fit", R"({"max_subdivisions": 7})"), 400, "from 0 to 6");
  expect_refused(post("/api/fit", R"({"relaxation": 2.5})"), 400, "from 1 to 2");
  expect_refused(post("/api/fit", R"({"tolerance": -1})"), 400, "positive number");
  expect_refused(post("/api/fit", R"({"smoothing": -1})"), 400, "from 0 to 1e6");
  expect_refused(post("/api/fit", R"({"smoothing": 1e308})"), 400, "from 0 to 1e6");
  expect_refused(api_.handle({"GET", "/api/patches/99999999999999999999", "", "", ""}), 404, "ids are numbers");
  EXPECT_EQ(revision(), before);
}

TEST_F(ViewApiBadRequestTest, a_fault_of_the_server_is_500_and_logged) {
  // Given a fit, a download that cannot write its temporary file is the server's fault, not the request's.
  ASSERT_EQ(test::fit_and_wait(api_, R"({"control_points": 4, "corrections": 0})").status, 200);
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old ? old : "";
  setenv("TMPDIR", "/nonexistent/meshfit-test", 1);
  const ApiResponse r = api_.handle({"GET", "/api/fit.step", "", "", ""});
  if (old) setenv("TMPDIR", saved.c_str(), 1); else unsetenv("TMPDIR");
  EXPECT_EQ(r.status, 500) << r.body;
  EXPECT_FALSE(nlohmann::json::parse(r.body, nullptr, false).is_discarded());
  ASSERT_EQ(log_.size(), 1u);
  EXPECT_NE(log_[0].find("internal error answering GET /api/fit.step"), std::string::npos) << log_[0];
}

TEST(Utf8Check, finds_the_first_byte_of_a_malformed_sequence) {
  EXPECT_EQ(view::invalid_utf8_offset(""), std::nullopt);
  EXPECT_EQ(view::invalid_utf8_offset("plain"), std::nullopt);
  EXPECT_EQ(view::invalid_utf8_offset("\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\xf4\x8f\xbf\xbf\xed\x9f\xbf"), std::nullopt);
  EXPECT_EQ(view::invalid_utf8_offset("ab\x80"), 2u);           // a lone continuation byte
  EXPECT_EQ(view::invalid_utf8_offset("a\xc1\xbf"), 1u);        // overlong two bytes
  EXPECT_EQ(view::invalid_utf8_offset("a\xe0\x9f\xbf"), 1u);    // overlong three bytes
  EXPECT_EQ(view::invalid_utf8_offset("a\xf0\x8f\xbf\xbf"), 1u);  // overlong four bytes
  EXPECT_EQ(view::invalid_utf8_offset("a\xed\xb0\x80"), 1u);    // a surrogate
  EXPECT_EQ(view::invalid_utf8_offset("\xf5\x80\x80\x80"), 0u);  // past U+10FFFF
  EXPECT_EQ(view::invalid_utf8_offset("\xc3"), 0u);             // cut off by the end
  EXPECT_EQ(view::invalid_utf8_offset("\xe2\x82z"), 0u);        // cut off by another byte
}

// Over a socket, the same: httplib hands the bytes over as they came.
TEST(ViewServerBadRequest, bad_bodies_over_http_are_400_with_the_reason) {
  view::ViewApi api(test::sphere_session(), test::small_page());
  view::ViewServer server(api);
  const int port = server.bind(0);
  std::thread thread([&] { server.run(); });
  httplib::Client c("127.0.0.1", port);
  const auto big = c.Post("/api/edit", R"({"op": "add_corner", "at": [1e999, 0, 0]})", "application/json");
  const auto bytes = c.Post("/api/edit", "{\"op\": \"\xff\"}", "application/json");
  server.stop();
  thread.join();
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 400) << big->body;
  EXPECT_NE(nlohmann::json::parse(big->body)["error"].get<std::string>().find("numbers must be finite doubles"), std::string::npos);
  ASSERT_TRUE(bytes);
  EXPECT_EQ(bytes->status, 400) << bytes->body;
  EXPECT_NE(nlohmann::json::parse(bytes->body)["error"].get<std::string>().find("not valid UTF-8"), std::string::npos);
}

}  // namespace
}  // namespace meshfit
