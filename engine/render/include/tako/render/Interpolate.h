#pragma once
/// render/Interpolate: the state shown between two simulation steps, so motion is
/// smooth at any frame rate (the renderer draws the blend of the two latest snapshots).

#include "tako/sim/Snapshot.h"

namespace tako::render {

/// out = a + alpha·(b − a) for positions, rope nodes and sail points; orientation by
/// slerp; everything else (samples, loads, elements, wind) from b. Where a and b
/// disagree in shape (kite count, node count) b is taken as is. alpha is clamped to
/// [0, 1]. Reuses out's storage.
void interpolateSnapshots(const sim::WorldSnapshot& a, const sim::WorldSnapshot& b, double alpha, sim::WorldSnapshot& out);

}  // namespace tako::render
