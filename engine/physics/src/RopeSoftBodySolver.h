#pragma once
// Private to physics: Bullet's default soft-body solver, lean for ropes.
//
// Bullet's btSoftBody::predictMotion does, per step and per node, work a rope made of
// links and anchors only never needs here: it refits the node tree (a btDbvt leaf per
// node, for soft-body collisions, which the ropes have off: rope–ground contact is our
// own pass), refits the face tree, updates clusters, bounds and pose matching, and then
// integrateMotion recomputes node normals for faces the ropes do not have. This solver
// keeps exactly Bullet's integration (gravity, forces, the displacement clamp, x ← x + v·dt)
// and its constraint solve (link and anchor preparation, then Bullet's own position
// solvers in the body's sequence, then v = (x − q)/dt·(1 − kDP)), and drops the rest, so
// a rope moves bit for bit as with btDefaultSoftBodySolver.

#include <BulletSoftBody/btDefaultSoftBodySolver.h>

namespace tako::physics {

class RopeSoftBodySolver final : public btDefaultSoftBodySolver {
 public:
  /// Bullet's predictMotion without the collision-tree, cluster, face, bounds and pose work.
  void predictMotion(btScalar solverdt) override;
  /// btSoftBody::solveConstraints without the cluster passes (two per body and step, each
  /// allocating and sweeping arrays the size of the node array, for ropes without clusters).
  void solveConstraints(btScalar solverdt) override;
  /// Nothing: ropes have no faces, and node normals are not used.
  void updateSoftBodies() override;

  /// Whether a soft body is one this solver can step as Bullet would: links and
  /// anchors only, no faces, tetras, clusters, pose matching, aerodynamics, pressure,
  /// volume or soft collisions.
  static bool supports(const btSoftBody& body);
};

}  // namespace tako::physics
