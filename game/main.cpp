// tako-game: free flight — choose a kite, an environment, the wind and a device, and
// fly; or capture a frame headless (--screenshot) or measure real-time play (--headless).
#include "Game.h"

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  using namespace tako;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::fputs(game::usageText(), stdout);
      return 0;
    }
  auto options = game::parseOptions(args);
  if (!options) {
    std::fprintf(stderr, "tako-game: %s\n%s", options.error().describe().c_str(), game::usageText());
    return 2;
  }
  auto g = game::Game::create(*options);
  if (!g) {
    std::fprintf(stderr, "tako-game: %s\n", g.error().describe().c_str());
    return 1;
  }
  return (*g)->run();
}
