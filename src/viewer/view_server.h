#pragma once
//! \file
//! The viewer's HTTP server: cpp-httplib on 127.0.0.1 only, every request handed to ViewApi (which
//! knows the routes; nothing else is served). Request bodies past the API's `max_body` are refused
//! with 413 before they are read.

#include <atomic>
#include <memory>
#include <string>

#include "viewer/view_api.h"

namespace httplib {
class Server;
}

namespace meshfit::view {

class ViewServer {
 public:
  //! `api` must outlive the server.
  explicit ViewServer(ViewApi& api);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  //! Binds 127.0.0.1:`port` (0: a free port) and returns the port bound; the API then accepts only
  //! Host headers naming this server.
  //! \throw IoError when the port cannot be bound.
  int bind(int port);
  //! The address to open, "http://127.0.0.1:PORT/". \pre bind
  std::string url() const;
  //! Serves requests until `stop`. \pre bind
  void run();
  //! Makes `run` return; safe from any thread.
  void stop();
  //! Whether the page itself (GET /) has been requested.
  bool page_opened() const { return page_opened_; }

 private:
  ViewApi& api_;
  std::unique_ptr<httplib::Server> server_;
  int port_ = -1;
  std::atomic<bool> page_opened_{false};
};

}  // namespace meshfit::view
