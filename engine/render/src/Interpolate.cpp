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
  // Everything that is not a position comes from the newer step; copying reuses out's vectors.
  out.steps = b.steps;
  out.stateHash = b.stateHash;
  out.flyerPositionM = b.flyerPositionM;
  out.meanWindDirection = b.meanWindDirection;
  out.wind = b.wind;
  out.timeS = a.timeS + t * (b.timeS - a.timeS);
  out.kites.resize(b.kites.size());
  const bool sameKites = a.kites.size() == b.kites.size();
  for (std::size_t i = 0; i < b.kites.size(); ++i) {
    const sim::KiteView& kb = b.kites[i];
    sim::KiteView& ko = out.kites[i];
    ko.name = kb.name;
    ko.velocityWorldMps = kb.velocityWorldMps;
    ko.angularVelocityWorldRadps = kb.angularVelocityWorldRadps;
    ko.sample = kb.sample;
    ko.sailGridPoints = kb.sailGridPoints;
    ko.sailFlatMinBodyM = kb.sailFlatMinBodyM;
    ko.sailFlatMaxBodyM = kb.sailFlatMaxBodyM;
    ko.bridleBodyM = kb.bridleBodyM;
    ko.areaFactor = kb.areaFactor;
    ko.bowCentreM = kb.bowCentreM;
    ko.aeroForceWorldN = kb.aeroForceWorldN;
    ko.aeroMomentWorldNm = kb.aeroMomentWorldNm;
    ko.gravityForceWorldN = kb.gravityForceWorldN;
    ko.stringForceAtKiteWorldN = kb.stringForceAtKiteWorldN;
    ko.elements = kb.elements;
    ko.string.widthM = kb.string.widthM;
    ko.tails.resize(kb.tails.size());
    if (!sameKites) {
      ko.positionWorldM = kb.positionWorldM;
      ko.orientationWorld = kb.orientationWorld;
      ko.sailGridBodyM = kb.sailGridBodyM;
      ko.string.nodesWorldM = kb.string.nodesWorldM;
      for (std::size_t k = 0; k < kb.tails.size(); ++k) ko.tails[k] = kb.tails[k];
      continue;
    }
    const sim::KiteView& ka = a.kites[i];
    ko.positionWorldM = ka.positionWorldM + t * (kb.positionWorldM - ka.positionWorldM);
    ko.orientationWorld = ka.orientationWorld.slerp(t, kb.orientationWorld);
    ko.sample.handPositionM = ka.sample.handPositionM + t * (kb.sample.handPositionM - ka.sample.handPositionM);
    ko.sample.kitePositionM = ko.positionWorldM;
    lerpPoints(ka.sailGridBodyM, kb.sailGridBodyM, t, ko.sailGridBodyM);
    lerpPoints(ka.string.nodesWorldM, kb.string.nodesWorldM, t, ko.string.nodesWorldM);
    for (std::size_t k = 0; k < kb.tails.size(); ++k) {
      ko.tails[k].widthM = kb.tails[k].widthM;
      if (k < ka.tails.size()) lerpPoints(ka.tails[k].nodesWorldM, kb.tails[k].nodesWorldM, t, ko.tails[k].nodesWorldM);
      else ko.tails[k].nodesWorldM = kb.tails[k].nodesWorldM;
    }
  }
}

}  // namespace tako::render
