#pragma once
// Fakes for the bridge's RPC seam: a recording MoBeE world (answers as MoBeE words it) and a scripted one.

#include <string>
#include <vector>

#include "cgpip/robot_bridge/rpc.hpp"
#include "cgpip/yarp/bottle.hpp"

namespace cgpip::test {

// Records every request as text; `mk` answers sph1, sph2, ...; everything else "ok".
struct RecordingRpc {
  std::vector<std::string> requests;
  int made = 0;
  bool fail = false;                 // throw instead of answering, as an unreachable peer does
  cgpip::yarp::Bottle reply_to_get;  // what `get ...` returns

  robot_bridge::Rpc rpc() {
    return [this](const cgpip::yarp::Bottle& b) {
      requests.push_back(b.to_text());
      if (fail) throw cgpip::yarp::NetworkError("fake: unreachable");
      const std::string cmd = robot_bridge::reply_word(b[0]);
      if (cmd == "mk") return cgpip::yarp::Bottle{"sph" + std::to_string(++made)};
      if (cmd == "get") return reply_to_get;
      if (cmd == "cls" || cmd == "opn") return cgpip::yarp::Bottle{"OK"};
      return cgpip::yarp::Bottle{"ok"};
    };
  }
  std::vector<std::string> starting(const std::string& word) const {
    std::vector<std::string> out;
    for (const auto& r : requests)
      if (r.rfind(word + " ", 0) == 0 || r == word) out.push_back(r);
    return out;
  }
};

}  // namespace cgpip::test

// ---- for the end-to-end test: a hand-written colour filter for the simulator's orange ball.

#include <filesystem>

#include <nlohmann/json.hpp>

#include "cgpip/codegen/export_detector.hpp"
#include "cgpip/functions/function_set.hpp"
#include "cgpip/genome/genome.hpp"

namespace cgpip::test {

// (R - B) * S / 50 > 150: the ball (BGR 30 120 240) is red and saturated in light and shade alike; the wood is
// pale (S ~ 77), the blue box has R < B, the green cylinder R ~ B. A genome, so it goes the whole way through
// export, compile and verification as an evolved one does.
inline Genome ball_colour_genome() {
  auto node = [](const char* f, int c0, int c1, double p0) {
    Node n;
    n.function = *find_function(f);
    n.connections = {c0, c1};
    n.params.p0 = p0;
    return n;
  };
  Genome g;
  g.input_count = 7;
  g.threshold = 150;
  g.nodes = {node("SKIP", 1, 1, 1),      // 0: plane 1, red
             node("SKIP", 1, 1, 2),      // 1: plane 3, blue
             node("sub", 2, 1, 0),       // 2: R - B
             node("SKIP", 1, 1, 2),      // 3: plane 5, saturation
             node("mul", 2, 1, 0),       // 4: (R - B) * S
             node("mulc", 1, 1, 0.02)};  // 5: / 50, the output
  return g;
}

inline void export_ball_filter(const std::filesystem::path& dir) {
  codegen::ExportRequest request;
  request.detector.genome = ball_colour_genome();
  request.name = "ball";
  request.graph = false;
  request.report = false;
  request.timing_seconds = 0;
  codegen::export_detector(request, dir);
}

}  // namespace cgpip::test
