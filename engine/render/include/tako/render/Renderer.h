#pragma once
/// render/Renderer: draws one frame of a flight with OpenGL 3.3 core — sky with a sun,
/// the lit terrain, one flyer figure per kite holding its string, each kite as a
/// textured mesh bent by its sail grid's bow, strings and tails as camera-facing
/// ribbons, sun shadows on the ground (a shadow map), the debug-draw lines, into a
/// framebuffer that is then shown or read back: multisampled and resolved on a GPU; on a
/// software rasteriser single-sampled, with soft-edged ribbons and the kites' and figures'
/// silhouettes smoothed by a post pass (docs/render.md, "What a frame contains").
/// It reads the simulation only through sim::WorldSnapshot and never owns the window.

#include "tako/core/DebugDraw.h"
#include "tako/core/Heightfield.h"
#include "tako/core/Result.h"
#include "tako/render/Camera.h"
#include "tako/render/Image.h"
#include "tako/render/MeshData.h"
#include "tako/sim/Snapshot.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tako::render {

struct RendererDef {
  int widthPx = 1280;         ///< framebuffer size (px)
  int heightPx = 720;
  /// MSAA samples (clamped to what the driver allows; 1 = off). 0 = auto: 4 on a GPU,
  /// off on a software rasteriser (llvmpipe), where strings and tails anti-alias their
  /// own edges and 4× would cost more than half the frame.
  int samples = 0;
  /// Shadow map size (px); 0 = no shadows. The map is fitted each frame to the shadow
  /// casters (flyer figures, kites) as the sun sees them.
  int shadowMapPx = 1024;
  /// Half-size of the largest square (m, across the sun's view) the shadow map may cover,
  /// around the middle of the flyer and the kites.
  double shadowRadiusM = 45.0;
};

/// How the terrain is coloured.
struct TerrainStyle {
  /// Ground below this height is drawn as water (m, world); nullopt: no water.
  std::optional<double> waterLevelM;
};

/// A rectangle of the frame (px, x right, y up from the bottom-left as GL counts).
struct ScreenRect {
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  void add(float x, float y) {
    x0 = x < x0 ? x : x0;
    y0 = y < y0 ? y : y0;
    x1 = x > x1 ? x : x1;
    y1 = y > y1 ? y : y1;
  }
  bool empty() const { return x1 < x0 || y1 < y0; }
  static ScreenRect whole(int widthPx, int heightPx) { return {0.0f, 0.0f, static_cast<float>(widthPx), static_cast<float>(heightPx)}; }
};

/// What one frame cost and drew.
struct FrameInfo {
  int drawCalls = 0;
  std::size_t triangles = 0;
};

class Renderer {
 public:
  /// Builds the GPU resources; a GL 3.3 core context must be current. The error names
  /// the shader or framebuffer that failed.
  static Result<std::unique_ptr<Renderer>> create(const RendererDef& def = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Changes the framebuffer size (px).
  void resize(int widthPx, int heightPx);
  int widthPx() const { return m_def.widthPx; }
  int heightPx() const { return m_def.heightPx; }

  /// The ground to draw (m, world); call again when the environment changes.
  void setTerrain(const Heightfield& terrain, const TerrainStyle& style = {});
  /// Kite `kite` (snapshot index) is drawn from this mesh, bent by the snapshot's bow.
  /// An invalid mesh is refused with the reason, and the kite keeps its previous look
  /// (or the plain fallback: its sail grid in a flat fallback colour).
  Status setKiteMesh(std::size_t kite, MeshData mesh, const std::string& name = "kite mesh");
  /// Drops every kite mesh (a new flight).
  void clearKiteMeshes();

  /// Draws a frame of `snapshot` seen by `camera`, with `debug`'s lines and arrows on
  /// top when given. The result stays in the renderer's framebuffer.
  FrameInfo render(const sim::WorldSnapshot& snapshot, const Camera& camera, const DebugFrame* debug = nullptr);
  /// Binds the resolved frame as the draw target (full viewport), so UI drawn next
  /// (Dear ImGui) lands in it and in readPixels().
  void bindOutput();
  /// Copies the last frame to the current default framebuffer of size (w, h) px; nothing
  /// to do while drawing to the window.
  void present(int windowWidthPx, int windowHeightPx);
  /// With `on`, and no multisampling, frames are drawn straight into the window's default
  /// framebuffer (which must be the renderer's size): bindOutput() binds it, present() has
  /// nothing to copy, readPixels() reads its back buffer. For real-time play at full
  /// scale, where the copy was a full-screen pass on llvmpipe (7 ms of CPU a frame).
  /// Returns whether frames now go to the window.
  bool drawToWindow(bool on);
  /// Waits until the GPU (llvmpipe's threads) has finished every command (for timing).
  void finish();
  /// Reads the last frame back (row 0 at the top).
  Image readPixels() const;

  /// Where a world point (m) lands in the last frame, in pixels (x right, y down from
  /// the top-left); nullopt when it is behind the camera.
  std::optional<Vec2> project(const Vec3& worldM) const;

  /// GL errors seen since creation: from the debug-output callback (KHR_debug) and from
  /// glGetError after each pass.
  std::uint64_t glErrorCount() const { return m_glErrors; }
  /// The last GL error message (empty if none).
  const std::string& lastGlError() const { return m_lastGlError; }
  /// True when the debug-output callback is installed.
  bool debugOutput() const { return m_debugOutput; }
  /// Multisample count of the scene's framebuffer, as GL reports it (1 = none).
  int samples() const;
  /// True when GL is a software rasteriser (llvmpipe, softpipe).
  bool softwareGl() const { return m_softwareGl; }
  /// The sun's direction (unit, world, toward the sun).
  Vec3 sunDirection() const { return m_sunDir; }

  /// For the debug callback (not for callers).
  void reportGlError(const std::string& message);

  struct Gpu;

 private:
  explicit Renderer(const RendererDef& def);
  Status init();
  void buildSky();
  void smoothEdges(const std::vector<ScreenRect>& rects, const Camera& camera);
  void createTargets();
  void destroyTargets();
  void checkGl(const char* pass);
  /// Where the scene and the UI are drawn: the renderer's own framebuffer or the window's (0).
  unsigned outputFbo() const;

  RendererDef m_def;
  std::unique_ptr<Gpu> m_gpu;
  Vec3 m_sunDir;
  Mat4 m_viewProj = Mat4::Identity();
  std::uint64_t m_glErrors = 0;
  std::string m_lastGlError;
  bool m_debugOutput = false;
  bool m_softwareGl = false;
  bool m_toWindow = false;
};

}  // namespace tako::render
