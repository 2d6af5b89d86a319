#pragma once
// Shared by the haptics tests: a servo definition whose mapping is the identity axes
// with scale 10 and origin (0, 1, 0) m, so expected hand positions are easy to write.

#include "tako/haptics/ServoLoop.h"

namespace tako::haptics::test {

inline ServoDef identityServo() {
  ServoDef def;
  def.mapping.scale = 10.0;
  def.mapping.originWorldM = Vec3(0, 1, 0);
  def.mapping.axes = {0, 1, 2};
  def.mapping.signs = {1, 1, 1};
  return def;
}

}  // namespace tako::haptics::test
