#include "tako/render/Interpolate.h"

#include <algorithm>

namespace tako::render {
namespace {

void lerpPoints(const std::vector<Vec3>& a, const std::vector<Vec3>& b, double t, std::vector<Vec3>& out) {
  out.resize(b.size());
  if (a.size() != b.size()) {
    std::copy(b.begin(), b.end(), out.begin());
    return;
  }
  for (std::size_t i = 0; i < b.size(); ++i) out[i] = a[i] + t * (b[i] - a[i]);
}

}  // namespace

void interpolateSnapshots(const sim::WorldSnapshot& a, const sim::WorldSnapshot& b, double alpha, sim::WorldSnapshot& out) {
  const double t = std::clamp(alpha, 0.0, 1.0);
  // Everything comes from the newer step (cut, wear, loads, contacts, the wind, and any
  // field added later), then what moves is blended over it. Copy-assignment reuses out's
  // vectors, element by element.
  out = b;
  out.timeS = a.timeS + t * (b.timeS - a.timeS);
  if (a.kites.size() != b.kites.size()) return;
  for (std::size_t i = 0; i < b.kites.size(); ++i) {
    const sim::KiteView& ka = a.kites[i];
    const sim::KiteView& kb = b.kites[i];
    sim::KiteView& ko = out.kites[i];
    ko.positionWorldM = ka.positionWorldM + t * (kb.positionWorldM - ka.positionWorldM);
    ko.orientationWorld = ka.orientationWorld.slerp(t, kb.orientationWorld);
    ko.sample.handPositionM = ka.sample.handPositionM + t * (kb.sample.handPositionM - ka.sample.handPositionM);
    ko.sample.kitePositionM = ko.positionWorldM;
    lerpPoints(ka.sailGridBodyM, kb.sailGridBodyM, t, ko.sailGridBodyM);
    lerpPoints(ka.string.nodesWorldM, kb.string.nodesWorldM, t, ko.string.nodesWorldM);
    // The cut-off piece moves only once it exists in both steps (lerpPoints keeps b's
    // nodes when the counts differ, as at the step of the cut).
    lerpPoints(ka.freeString.nodesWorldM, kb.freeString.nodesWorldM, t, ko.freeString.nodesWorldM);
    for (std::size_t k = 0; k < kb.tails.size() && k < ka.tails.size(); ++k)
      lerpPoints(ka.tails[k].nodesWorldM, kb.tails[k].nodesWorldM, t, ko.tails[k].nodesWorldM);
  }
}

}  // namespace tako::render
