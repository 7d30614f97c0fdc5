// `meshfit view` as a process: the printed address, clean stop on SIGINT/SIGTERM, the open
// timeout, and input errors.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <regex>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "support/test_support.h"

extern char** environ;

namespace meshfit {
namespace {

//! A running `meshfit view` with its stdout readable line by line.
class ViewProcess {
 public:
  explicit ViewProcess(std::vector<std::string> args) {
    args.insert(args.begin(), {test::meshfit_exe().string(), "view"});
    int out[2];
    EXPECT_EQ(pipe(out), 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    EXPECT_EQ(posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    out_ = fdopen(out[0], "r");
  }
  ~ViewProcess() {
    if (pid_ > 0 && !waited_) {
      kill(pid_, SIGKILL);
      wait();
    }
    if (out_) fclose(out_);
  }

  //! The next line of stdout; empty at the end.
  std::string line() {
    char buffer[4096];
    return fgets(buffer, sizeof buffer, out_) ? std::string(buffer) : std::string();
  }
  //! Reads stdout until the address line; returns the port (or -1 when the process ended first).
  int port() {
    const std::regex serving(R"(serving http://127\.0\.0\.1:(\d+)/)");
    for (std::string l = line(); !l.empty(); l = line()) {
      std::smatch m;
      if (std::regex_search(l, m, serving)) return std::stoi(m[1]);
    }
    return -1;
  }
  void signal(int s) { kill(pid_, s); }
  //! The exit status (-1 when it did not exit normally).
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  bool waited_ = false;
};

TEST(ViewCommand, serves_on_the_printed_port_and_stops_with_exit_0_on_sigint_and_sigterm) {
  for (const int s : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(s);
    ViewProcess p({"shape:icosphere", "--port", "0"});
    const int port = p.port();
    ASSERT_GT(port, 0);
    httplib::Client c("127.0.0.1", port);
    const auto r = c.Get("/api/session");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(nlohmann::json::parse(r->body)["title"], "shape:icosphere");
    p.signal(s);
    EXPECT_EQ(p.wait(), 0);
  }
}

TEST(ViewCommand, a_server_whose_page_nobody_opens_stops_after_the_open_timeout) {
  ViewProcess p({"shape:icosphere", "--port", "0", "--open-timeout", "0.2"});
  EXPECT_GT(p.port(), 0);
  EXPECT_EQ(p.wait(), 0);
}

TEST(ViewCommand, starts_from_a_layout_file) {
  test::TempDir dir;
  const auto seg = test::run_cli({"segment", "shape:icosphere", "-o", (dir / "l.json").string()});
  ASSERT_EQ(seg.exit_code, 0) << seg.err;
  ViewProcess p({"shape:icosphere", "--port", "0", "--layout", (dir / "l.json").string()});
  const int port = p.port();
  ASSERT_GT(port, 0);
  httplib::Client c("127.0.0.1", port);
  const auto layout = c.Get("/api/layout.json");
  ASSERT_TRUE(layout);
  EXPECT_EQ(layout->body, test::read_file(dir / "l.json"));
  EXPECT_EQ(c.Get("/api/tiles")->status, 404);
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait(), 0);
}

TEST(ViewCommand, input_errors_exit_3_and_usage_errors_2) {
  // --open-timeout: should one of these start serving after all, it stops by itself.
  test::TempDir dir;
  auto r = test::run_cli({"view", (dir / "missing.off").string(), "--port", "0", "--open-timeout", "5"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("missing.off"), std::string::npos) << r.err;

  test::write_file(dir / "far.txt", "50 50 50\n");
  r = test::run_cli({"view", "shape:icosphere", "--port", "0", "--corners", (dir / "far.txt").string(), "--open-timeout", "5"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("far.txt line 1"), std::string::npos) << r.err;

  // A layout of another mesh.
  ASSERT_EQ(test::run_cli({"segment", "shape:torus", "-o", (dir / "torus.json").string()}).exit_code, 0);
  r = test::run_cli({"view", "shape:icosphere", "--port", "0", "--layout", (dir / "torus.json").string(), "--open-timeout", "5"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("torus.json"), std::string::npos) << r.err;

  EXPECT_EQ(test::run_cli({"view", "shape:icosphere", "--port", "70000"}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"view", "shape:icosphere", "--open-timeout", "-1"}).exit_code, 2);
}

}  // namespace
}  // namespace meshfit
