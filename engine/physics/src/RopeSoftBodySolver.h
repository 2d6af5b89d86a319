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
//
// The position solve is Gauss–Seidel over the links, piterations times, after the anchors
// of each iteration. Link j of iteration k reads only nodes j and j+1, last written by
// link j−1 of iteration k and link j+1 of iteration k−1; so with a lag of two links per
// iteration, link j of iteration k and link j−2 of iteration k+1 touch disjoint nodes and
// may run in any order. Walking a chain's iterations as such a wavefront does exactly the
// same floating-point operations on exactly the same values as Bullet's sweep, in a
// different order of independent work: the results are the same bits, but the CPU
// overlaps up to piterations link updates instead of waiting on one dependency chain
// (each update is a division and a dot product deep). Anchors go in the same wavefront,
// at the slot just before the first link of their iteration that touches their node.
#include <vector>

#include <BulletSoftBody/btDefaultSoftBodySolver.h>
#include <BulletSoftBody/btSoftBody.h>

namespace tako::physics {

/// Called between rounds of the position iterations (string–string contact is solved
/// there, inside the same Gauss–Seidel loop as the links, so that a taut line cannot be
/// straightened through another by the links' solve before the contact sees it).
class PositionRoundHook {
 public:
  virtual ~PositionRoundHook() = default;
  /// Whether the hook has work this step (if not, the bodies are solved as without one).
  virtual bool active() const = 0;
  /// Whether a body takes part in this step's contact (the others are solved in one go).
  virtual bool involves(const btSoftBody& body) const = 0;
  /// After round `round` of `rounds` of the involved bodies' position iterations (all but the last).
  virtual void afterRound(int round, int rounds) = 0;
};

class RopeSoftBodySolver final : public btDefaultSoftBodySolver {
 public:
  /// Rounds the position iterations are split into when a hook is active (each body's
  /// piterations are divided as evenly as possible; at least one iteration a round).
  static constexpr int kHookRounds = 3;
  /// Sets (or clears, with nullptr) the hook; not owned.
  void setPositionRoundHook(PositionRoundHook* hook) { m_hook = hook; }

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

  /// Body solves so far that took the wavefront (the rest took Bullet's own sweep).
  long long wavefrontSolves() const { return m_wavefrontSolves; }

 private:
  // A body whose links form one chain in order, with anchors on distinct rigid bodies and
  // a position sequence of anchors before links: the wavefront applies (see above).
  bool fillChain(btSoftBody& body);
  void solvePositionsWavefront(btSoftBody& body, int iterations);
  // The three parts of btSoftBody::solveConstraints for one body.
  void prepareConstraints(btSoftBody& body);
  void solvePositions(btSoftBody& body, int firstIteration, int iterations);
  void updateVelocities(btSoftBody& body);
  PositionRoundHook* m_hook = nullptr;

  // Scratch for the wavefront, reused from step to step.
  std::vector<btSoftBody::Node*> m_chain;       // chain nodes in order
  std::vector<int> m_anchorSlot;                 // per anchor: the link before which it runs
  long long m_wavefrontSolves = 0;
};

}  // namespace tako::physics
