#include "fake_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace coco::llm::test {
namespace {

const char* StatusText(int code) {
  switch (code) {
    case 200:
      return "OK";
    case 401:
      return "Unauthorized";
    case 429:
      return "Too Many Requests";
    case 500:
      return "Internal Server Error";
    case 503:
      return "Service Unavailable";
    default:
      return "Status";
  }
}

bool ReadRequest(int fd, FakeRequest* req) {
  std::string buf;
  char tmp[4096];
  size_t header_end = std::string::npos;
  size_t need = 0;
  for (int i = 0; i < 10000; ++i) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 2000) <= 0) return false;
    const ssize_t n = recv(fd, tmp, sizeof(tmp), 0);
    if (n <= 0) return false;
    buf.append(tmp, static_cast<size_t>(n));
    if (header_end == std::string::npos) {
      header_end = buf.find("\r\n\r\n");
      if (header_end == std::string::npos) continue;
      const std::string head = buf.substr(0, header_end);
      std::string lower = head;
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      const size_t cl = lower.find("content-length:");
      need = cl == std::string::npos ? 0 : std::stoul(head.substr(cl + 15));
      const size_t sp1 = head.find(' '), sp2 = head.find(' ', sp1 + 1);
      req->method = head.substr(0, sp1);
      req->path = head.substr(sp1 + 1, sp2 - sp1 - 1);
      req->headers = head;
    }
    if (buf.size() >= header_end + 4 + need) {
      req->body = buf.substr(header_end + 4, need);
      return true;
    }
  }
  return false;
}

}  // namespace

FakeServer::FakeServer(Handler h) : handler_(std::move(h)) {
  listen_fd_ = socket(AF_INET, SOCK_STREAM, 0);
  int one = 1;
  setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
      listen(listen_fd_, 16) != 0)
    throw std::runtime_error("FakeServer: cannot bind 127.0.0.1");
  socklen_t len = sizeof(a);
  getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  thread_ = std::thread([this] { Run(); });
}

FakeServer::~FakeServer() {
  stop_ = true;
  thread_.join();
  close(listen_fd_);
}

std::string FakeServer::base_url() const {
  return "http://127.0.0.1:" + std::to_string(port_) + "/v1";
}

std::vector<FakeRequest> FakeServer::received() {
  std::lock_guard<std::mutex> lock(mu_);
  return received_;
}

void FakeServer::Run() {
  while (!stop_) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (poll(&p, 1, 50) <= 0) continue;
    const int fd = accept(listen_fd_, nullptr, nullptr);
    if (fd < 0) continue;
    FakeRequest req;
    if (ReadRequest(fd, &req)) {
      ++requests_;
      {
        std::lock_guard<std::mutex> lock(mu_);
        received_.push_back(req);
      }
      FakeResponse r = handler_(req);
      // Sleep in slices so the destructor is not held up by a long delay.
      const auto until =
          std::chrono::steady_clock::now() + std::chrono::duration<double>(r.delay_s);
      while (!stop_ && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      const std::string out =
          "HTTP/1.1 " + std::to_string(r.code) + " " + StatusText(r.code) +
          "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(r.body.size()) +
          "\r\nConnection: close\r\n" + r.extra_headers + "\r\n" + r.body;
      send(fd, out.data(), out.size(), MSG_NOSIGNAL);
    }
    close(fd);
  }
}

int UnusedPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  socklen_t len = sizeof(a);
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);  // nothing listens there now
  return ntohs(a.sin_port);
}

std::string ContentFormReply(const std::vector<std::pair<std::string, double>>& top) {
  nlohmann::json tl = nlohmann::json::array();
  int id = 100;
  for (const auto& [tok, lp] : top)
    tl.push_back(
        {{"id", id++}, {"token", tok}, {"bytes", nlohmann::json::array()}, {"logprob", lp}});
  nlohmann::json j = {{"object", "text_completion"},
                      {"choices",
                       {{{"index", 0},
                         {"text", top.empty() ? "" : top[0].first},
                         {"finish_reason", "length"},
                         {"logprobs",
                          {{"content",
                            {{{"id", 100},
                              {"token", top.empty() ? "" : top[0].first},
                              {"logprob", top.empty() ? 0.0 : top[0].second},
                              {"top_logprobs", tl}}}}}}}}}};
  return j.dump();
}

std::string DictFormReply(const std::vector<std::pair<std::string, double>>& top) {
  nlohmann::json d = nlohmann::json::object();
  for (const auto& [tok, lp] : top) d[tok] = lp;
  nlohmann::json j = {{"object", "text_completion"},
                      {"choices",
                       {{{"index", 0},
                         {"text", top.empty() ? "" : top[0].first},
                         {"logprobs",
                          {{"tokens", {top.empty() ? "" : top[0].first}},
                           {"token_logprobs", {top.empty() ? 0.0 : top[0].second}},
                           {"top_logprobs", {d}}}}}}}};
  return j.dump();
}

}  // namespace coco::llm::test
