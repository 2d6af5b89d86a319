#pragma once
/// debug/Overlays: the named debug views and the 3D geometry of those that draw in
/// the world. A view costs nothing while it is off: nothing is sampled, built or drawn.
/// It must not know the live World or the GPU: it reads snapshots and writes plain
/// lines, arrows and labels into core's DebugDrawQueue.
///
/// Views: "forces" (lift + drag per element at its working point, and the kite's total
/// aero, gravity and string pull, and each tail's pull at its attachment point),
/// "elements" (the pitch and roll rectangles on the
/// kite with α, CL, CD per cell), "wind" (arrows on a horizontal slice at a movable
/// height), "terrain-cells" (the wind grid's solid cells), and the panel views "plots"
/// (tension, altitude, α over time), "curves" (CL and CD against α with the operating
/// point) and "timings" (sim µs per step, frame ms, haptic Hz).

#include "tako/aero/KiteDef.h"
#include "tako/core/DebugDraw.h"
#include "tako/core/Result.h"
#include "tako/sim/Snapshot.h"

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace tako::debug {

/// Every view's name, in panel order.
inline constexpr std::array<std::string_view, 7> kOverlayNames = {"forces", "elements", "wind", "terrain-cells", "plots", "curves", "timings"};

/// Which views are on.
class OverlaySet {
 public:
  /// Turns a view on or off by name; "all" means every view. Unknown names are an
  /// error that lists the known ones.
  Status set(std::string_view name, bool on);
  bool enabled(std::string_view name) const;
  bool anyEnabled() const;
  /// The views that need per-element aero in the snapshot ("forces", "elements", "curves").
  bool needsElements() const;
  /// The views that need the wind grid in the snapshot ("wind", "terrain-cells").
  bool needsWind() const;
  /// For the panel's checkboxes.
  bool* flag(std::size_t index) { return &m_on[index]; }

 private:
  std::array<bool, kOverlayNames.size()> m_on{};
};

/// What the 3D views need besides the snapshot.
struct OverlayContext {
  std::vector<aero::KiteDef> kites;  ///< one per snapshot kite (the rectangles to draw)
  double windSliceHeightM = 10.0;    ///< the wind view's slice, above the lowest ground (m)
  int windArrowsPerSide = 14;        ///< arrows along each horizontal axis of the slice
  double windArrowSeconds = 0.4;     ///< arrow length per m/s (s)
  double metresPerNewton = 0.08;     ///< force arrow length (m/N)
  /// Tails pull with a few hundredths of a newton: their arrows are drawn at this
  /// scale (m/N, 25× the others) so they show, and labelled with their size.
  double tailMetresPerNewton = 2.0;
  double gravityMps2 = 9.81;         ///< for the tails' weight (m/s²)
};

/// A tail's pull on the kite at its attachment point (N, world), estimated from the
/// snapshot quasi-statically: the pull runs along the tail's first link, and its
/// vertical part carries the tail's weight (the wind's drag on a ribbon is mostly
/// horizontal, so it adds only to the horizontal part). The first link's slope is
/// floored at 0.1 (a tail streaming level would otherwise read as infinite); a tail
/// with fewer than two nodes or no mass pulls nothing.
Vec3 tailPullAtKiteN(const sim::RopeView& tail, double tailMassKg, double gravityMps2);

/// Adds the geometry of the enabled 3D views to `queue` (nothing when none is on).
/// Returns the number of items added.
std::size_t buildOverlays(const OverlaySet& overlays, const sim::WorldSnapshot& snapshot, const OverlayContext& context,
                          DebugDrawQueue& queue);

}  // namespace tako::debug
