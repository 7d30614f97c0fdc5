#include "viewer/view_server.h"

#include <iostream>

#include <httplib.h>

#include "meshfit/core/error.h"

namespace meshfit::view {
namespace {

constexpr const char* loopback = "127.0.0.1";

// The reason of a request httplib refuses before the API sees it.
std::string refusal_reason(int status) {
  switch (status) {
    case 400: return "malformed HTTP request (request line, headers or chunked body)";
    case 413: return "request body larger than the limit";
    case 414: return "request URI too long";
    case 416: return "requested range not satisfiable";
    case 431: return "request headers too large";
    default: return "request refused (HTTP " + std::to_string(status) + ")";
  }
}

void send(const ApiResponse& r, httplib::Response& res) {
  res.status = r.status;
  for (const auto& [name, value] : r.headers) res.set_header(name.c_str(), value);
  res.set_content(r.body, r.content_type.c_str());
}

}  // namespace

ViewServer::ViewServer(ViewApi& api) : api_(api), server_(std::make_unique<httplib::Server>()) {
  server_->set_payload_max_length(api_.options().max_body);
  const auto forward = [this](const httplib::Request& req, httplib::Response& res) {
    if (req.method == "GET" && req.path == "/") page_opened_ = true;
    send(api_.handle({req.method, req.path, req.body, req.get_header_value("Content-Type"), req.get_header_value("Host")}), res);
  };
  // Every path goes to the API, which answers 404 for what is not its own.
  server_->Get(".*", forward);
  server_->Post(".*", forward);
  server_->Put(".*", forward);
  server_->Patch(".*", forward);
  server_->Delete(".*", forward);
  server_->Options(".*", forward);
  // httplib's own refusals (413 for a too large body, 400 for a broken request) get a JSON body too.
  server_->set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    send(error_response(res.status, refusal_reason(res.status)), res);
  });
  // ViewApi::handle answers every request itself; an exception reaching httplib is a fault of ours.
  server_->set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    std::cerr << "meshfit view: internal error answering " << req.method << " " << req.path << ": " << what << std::endl;
    send(error_response(500, "internal error: " + what), res);
  });
}

ViewServer::~ViewServer() = default;

int ViewServer::bind(int port) {
  if (port == 0) {
    port_ = server_->bind_to_any_port(loopback);
  } else {
    port_ = server_->bind_to_port(loopback, port) ? port : -1;
  }
  if (port_ < 0) throw IoError("cannot listen on " + std::string(loopback) + ":" + std::to_string(port) + " (port in use?)");
  api_.set_allowed_hosts({std::string(loopback) + ":" + std::to_string(port_), "localhost:" + std::to_string(port_)});
  return port_;
}

std::string ViewServer::url() const { return "http://" + std::string(loopback) + ":" + std::to_string(port_) + "/"; }

void ViewServer::run() { server_->listen_after_bind(); }

void ViewServer::stop() { server_->stop(); }

}  // namespace meshfit::view
