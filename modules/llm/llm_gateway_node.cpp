// coco_llm_gateway: answers COCO_LLM_REQUEST (llm_request_t) on COCO_LLM_REPLY (llm_reply_t)
// with the same request_id, through coco::llm::Gateway (HTTP to OpenAI-compatible servers,
// SQLite cache). Requests are answered on worker threads; replies are published from the loop.
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <iostream>

#include "coco/core/util.h"
#include "coco/llm/config.h"
#include "coco/llm/gateway.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "lcm/request_server.h"

int main(int argc, char** argv) {
  CLI::App app{"CoCo-TAMP LLM gateway node"};
  std::string lcm_url, log_level = "info";
  coco::core::ConfigOptions copts;  // sections llm and prior
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--lcm-url", lcm_url, "LCM provider URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_llm_gateway", log_level);
    coco::llm::LlmConfig cfg = coco::llm::LoadLlmConfig(copts.files);
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    // A cache that cannot be opened (a full disk) must not keep the gateway down.
    coco::llm::Gateway gateway(cfg, coco::llm::Gateway::CacheMode::kOptional);
    coco::transport::Bus bus(lcm_url);
    coco::transport::Loop loop(&bus);
    coco::llm::RequestServer server(&gateway, &bus, cfg.node_workers, coco::transport::kLlmRequest,
                                    coco::transport::kLlmReply);
    coco::transport::Heartbeat heartbeat(&bus, &loop, "coco_llm_gateway", cfg.heartbeat_period_s);
    loop.AddTimer(0.005, [&] { server.Pump(); });  // [s] reply latency bound
    loop.AddTimer(cfg.heartbeat_period_s, [&] {
      const auto s = server.stats();
      const auto g = gateway.stats();
      const std::string cache = gateway.cache_problem();
      heartbeat.set_status(
          s.errors + s.malformed > 0 || g.fallbacks > 0 || !cache.empty() ? "degraded" : "ok",
          (cache.empty() ? "" : cache + "; ") + "received=" + std::to_string(s.received) +
              " answered=" + std::to_string(s.answered) +
              " malformed=" + std::to_string(s.malformed) +
              " fallbacks=" + std::to_string(s.fallbacks) + " queued=" + std::to_string(s.queued) +
              " http_calls=" + std::to_string(g.http_calls) +
              " cache_hits=" + std::to_string(g.cache_hits));
    });
    spdlog::info("model {} at {}, embeddings {} at {}, cache '{}'", cfg.model,
                 cfg.completions_base_url, cfg.embedding_model, cfg.embeddings_base_url,
                 cfg.cache_path);
    return loop.Run();
  } catch (const std::exception& e) {
    std::cerr << "coco_llm_gateway: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
