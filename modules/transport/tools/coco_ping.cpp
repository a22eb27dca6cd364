// coco_ping: publish or receive heartbeat_t on a channel. A tiny real LCM process for
// checking a launch set or a network namespace.
//
//   coco_ping --mode pub --channel COCO_PING --period 0.1
//   coco_ping --mode sub --channel COCO_PING --count 5      # exits 0 after 5 messages
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <unistd.h>

#include <iostream>

#include "coco/core/util.h"
#include "coco/transport/bus.h"
#include "coco_lcm/heartbeat_t.hpp"

int main(int argc, char** argv) {
  CLI::App app{"coco_ping: publish or receive heartbeat_t on an LCM channel"};
  std::string mode = "pub", channel = "COCO_PING", url, name = "coco_ping";
  double period = 0.2;
  int count = 0;
  app.add_option("--mode", mode, "pub or sub")->check(CLI::IsMember({"pub", "sub"}));
  app.add_option("--channel", channel, "LCM channel");
  app.add_option("--url", url, "LCM URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--period", period, "publish period [s]")->check(coco::core::Above(0));
  app.add_option("--count", count, "stop after this many messages (0 = never)");
  app.add_option("--name", name, "process name in messages");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging(name);
    coco::transport::Bus bus(url);
    coco::transport::Loop loop(&bus);
    int64_t n = 0;
    if (mode == "pub") {
      loop.AddTimer(period, [&] {
        coco_lcm::heartbeat_t hb;
        hb.utime = coco::core::NowUtime();
        hb.process = name;
        hb.pid = static_cast<int32_t>(::getpid());
        hb.seq = n++;
        hb.status = "ok";
        bus.Publish(channel, hb);
        if (count > 0 && n >= count) loop.Stop();
      });
    } else {
      bus.Subscribe<coco_lcm::heartbeat_t>(channel, [&](const coco_lcm::heartbeat_t& hb) {
        ++n;
        std::cout << "received " << channel << " coco_lcm.heartbeat_t from " << hb.process
                  << " pid=" << hb.pid << " seq=" << hb.seq << std::endl;
        if (count > 0 && n >= count) loop.Stop();
      });
    }
    spdlog::info("{} on {} via {}", mode, channel, bus.url());
    return loop.Run();
  } catch (const std::exception& e) {
    std::cerr << "coco_ping: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
