#include "request_server.h"

#include <spdlog/spdlog.h>

#include <cctype>
#include <string>

#include "coco/core/util.h"
#include "coco/transport/codec.h"

namespace coco::llm {
namespace {

using coco_lcm::llm_reply_t;
using coco_lcm::llm_request_t;

llm_reply_t Skeleton(const llm_request_t& req) {
  llm_reply_t r;
  r.utime = core::NowUtime();
  r.request_id = req.request_id;
  r.kind = req.kind;
  r.object = req.object;
  r.other_object = req.other_object;
  r.status = llm_reply_t::OK;
  r.cached = false;
  r.num_options = 0;
  r.value = 0;
  r.num_values = 0;
  return r;
}

// Lower case in the log ("prior_room"), as operators and tests grep it.
std::string KindName(int8_t k) {
  std::string s =
      core::ValidQueryKind(k) ? core::ToString(static_cast<core::QueryKind>(k)) : "unknown";
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

int8_t ToLcmStatus(ReplyStatus s) {
  switch (s) {
    case ReplyStatus::kOk:
      return llm_reply_t::OK;
    case ReplyStatus::kFallback:
      return llm_reply_t::FALLBACK;
    case ReplyStatus::kError:
      return llm_reply_t::ERROR;
  }
  return llm_reply_t::ERROR;
}

bool Blank(const std::string& s) { return s.find_first_not_of(" \t") == std::string::npos; }

}  // namespace

std::string ValidateRequest(const llm_request_t& req) {
  if (req.request_id <= 0) return "field 'request_id' must be > 0";
  if (req.num_options < 0 || static_cast<size_t>(req.num_options) != req.options.size())
    return "field 'num_options' (" + std::to_string(req.num_options) +
           ") does not match 'options' (" + std::to_string(req.options.size()) + ")";
  if (Blank(req.object)) return "field 'object' is empty";
  switch (req.kind) {
    case llm_request_t::PRIOR_ROOM:
    case llm_request_t::PRIOR_SURFACE:
      if (req.num_options == 0) return "field 'options' is empty (num_options = 0)";
      break;
    case llm_request_t::LGBU:
      if (req.num_options == 0) return "field 'options' is empty (num_options = 0)";
      if (Blank(req.context)) return "field 'context' is empty (LGBU needs the JSON context)";
      break;
    case llm_request_t::SIMILARITY:
      if (Blank(req.other_object)) return "field 'other_object' is empty (SIMILARITY)";
      break;
    case llm_request_t::TOGGLE:
    case llm_request_t::EMBEDDING:
      break;
    default:
      return "field 'kind' has unknown value " + std::to_string(req.kind);
  }
  return "";
}

llm_reply_t Answer(Gateway* gw, const llm_request_t& req) {
  const Reply r = gw->Ask(transport::DecodeLlmRequest(req));
  llm_reply_t out = Skeleton(req);
  out.status = ToLcmStatus(r.status);
  out.reason = r.reason;
  out.cached = r.cached;
  out.model = r.model;
  // Options are echoed for every kind that has them; the distribution is in option order.
  out.options = req.options;
  out.num_options = static_cast<int32_t>(req.options.size());
  out.distribution.assign(req.options.size(), 0.0);
  if (r.distribution.size() == req.options.size())
    out.distribution = r.distribution;
  else if (!req.options.empty())  // an ERROR reply still carries a valid (uniform) distribution
    out.distribution.assign(req.options.size(), 1.0 / req.options.size());
  out.value = r.value;
  out.vector = r.vector;
  out.num_values = static_cast<int32_t>(r.vector.size());
  return out;
}

RequestServer::RequestServer(Gateway* gw, transport::Bus* bus, int workers,
                             std::string request_channel, std::string reply_channel)
    : gw_(gw), bus_(bus), reply_channel_(std::move(reply_channel)) {
  bus_->Subscribe<llm_request_t>(request_channel, [this](const llm_request_t& m) { OnRequest(m); });
  for (int i = 0; i < std::max(1, workers); ++i) workers_.emplace_back([this] { Work(); });
}

RequestServer::~RequestServer() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  for (auto& t : workers_) t.join();
}

void RequestServer::OnRequest(const llm_request_t& req) {
  std::lock_guard<std::mutex> lock(mu_);
  ++stats_.received;
  const std::string bad = ValidateRequest(req);
  if (!bad.empty()) {
    ++stats_.malformed;
    spdlog::warn("llm: request {} refused: {}", req.request_id, bad);
    llm_reply_t r = Skeleton(req);
    r.status = llm_reply_t::ERROR;
    r.reason = bad;
    r.model = "";
    r.options = req.options;
    r.num_options = static_cast<int32_t>(req.options.size());
    r.distribution.assign(req.options.size(), 0.0);
    out_.push_back(std::move(r));
    return;
  }
  if (!active_.insert({req.requester, req.request_id}).second) {
    ++stats_.duplicates;  // a re-send: its answer is on the way
    return;
  }
  if (in_.size() >= kMaxQueued) {
    active_.erase({req.requester, req.request_id});
    ++stats_.busy;
    llm_reply_t r = Skeleton(req);
    r.status = llm_reply_t::ERROR;
    r.reason = "gateway busy: " + std::to_string(in_.size()) + " requests queued";
    r.model = "";
    r.options = req.options;
    r.num_options = static_cast<int32_t>(req.options.size());
    r.distribution.assign(req.options.size(), 0.0);
    out_.push_back(std::move(r));
    return;
  }
  in_.push_back(req);
  cv_.notify_one();
}

void RequestServer::Work() {
  for (;;) {
    llm_request_t req;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stop_ || !in_.empty(); });
      if (stop_) return;
      req = std::move(in_.front());
      in_.pop_front();
    }
    llm_reply_t rep = Answer(gw_, req);
    // The reason of every fallback and error is in the gateway's log as well as in the reply
    // (the executor lists the replies' reasons in the episode report).
    if (rep.status == llm_reply_t::FALLBACK)
      spdlog::warn("llm: request {} ({} '{}'): fallback: {}", req.request_id, KindName(req.kind),
                   req.object, rep.reason);
    else if (rep.status == llm_reply_t::ERROR)
      spdlog::warn("llm: request {} ({} '{}'): error: {}", req.request_id, KindName(req.kind),
                   req.object, rep.reason);
    std::lock_guard<std::mutex> lock(mu_);
    if (rep.status == llm_reply_t::FALLBACK) ++stats_.fallbacks;
    if (rep.status == llm_reply_t::ERROR) ++stats_.errors;
    active_.erase({req.requester, req.request_id});
    out_.push_back(std::move(rep));
  }
}

int RequestServer::Pump() {
  std::deque<llm_reply_t> ready;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ready.swap(out_);
  }
  for (const auto& r : ready) bus_->Publish(reply_channel_, r);
  std::lock_guard<std::mutex> lock(mu_);
  stats_.answered += static_cast<int64_t>(ready.size());
  return static_cast<int>(ready.size());
}

RequestServerStats RequestServer::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  RequestServerStats s = stats_;
  s.queued = static_cast<int64_t>(in_.size());
  return s;
}

}  // namespace coco::llm
