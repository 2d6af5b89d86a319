#include "tako/render/Renderer.h"

#include "Gl.h"
#include "Shaders.h"

#include "tako/render/KitePaint.h"

#include "tako/core/Log.h"
#include "tako/core/Profile.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <initializer_list>

namespace tako::render {
namespace {

using Mat4f = Eigen::Matrix4f;

// Interleaved vertex layouts (positions as float: the scene spans a few hundred metres).
struct LitVertex {
  float pos[3];
  float normal[3];
  std::uint8_t colour[4];
};
struct KiteVertex {
  float pos[3];
  float normal[3];
  float uv[2];
  std::uint8_t colour[4];
};
struct ColourVertex {
  float pos[3];
  std::uint8_t colour[4];
  // Ribbons' anti-aliasing: this vertex's signed distance from the ribbon's centre line
  // and the ribbon's half-width, both in pixels (lines: 0 and 1, fully covered).
  float edgePx[2] = {0.0f, 1.0f};
};

const Rgba8 kStringColour{52, 44, 38, 255};
const Rgba8 kFallbackKiteColour{230, 120, 60, 255};
const Vec3 kHazeColour(0.74, 0.83, 0.93);

std::uint8_t toByte(double v) { return static_cast<std::uint8_t>(std::clamp(v * 255.0 + 0.5, 0.0, 255.0)); }

void put(float (&dst)[3], const Vec3& v) {
  dst[0] = static_cast<float>(v.x());
  dst[1] = static_cast<float>(v.y());
  dst[2] = static_cast<float>(v.z());
}
void put(std::uint8_t (&dst)[4], const Rgba8& c) { std::memcpy(dst, c.data(), 4); }

Rgba8 rgb(double r, double g, double b) { return {toByte(r), toByte(g), toByte(b), 255}; }

// A smooth value noise on the ground plane (for grass colour variation), from a hash of
// the lattice corner so the field looks the same every run.
double latticeHash(int x, int z) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 374761393u + static_cast<std::uint32_t>(z) * 668265263u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return static_cast<double>((h ^ (h >> 16)) & 0xffffu) / 65535.0;
}
double valueNoise(double x, double z) {
  const double fx = std::floor(x), fz = std::floor(z);
  const int ix = static_cast<int>(fx), iz = static_cast<int>(fz);
  const double tx = (x - fx) * (x - fx) * (3 - 2 * (x - fx)), tz = (z - fz) * (z - fz) * (3 - 2 * (z - fz));
  const double a = latticeHash(ix, iz), b = latticeHash(ix + 1, iz), c = latticeHash(ix, iz + 1), d = latticeHash(ix + 1, iz + 1);
  return (a + (b - a) * tx) * (1 - tz) + (c + (d - c) * tx) * tz;
}

Mat4f lookAt(const Vec3& eye, const Vec3& target, const Vec3& up) {
  Camera c;
  c.eyeM = eye;
  c.targetM = target;
  c.up = up;
  return viewMatrix(c).cast<float>();
}

// An orthographic projection of the view-space box [x0, x1] × [y0, y1] × [−farM, −nearM].
Mat4f ortho(double x0, double x1, double y0, double y1, double nearM, double farM) {
  Mat4f m = Mat4f::Identity();
  m(0, 0) = static_cast<float>(2.0 / (x1 - x0));
  m(0, 3) = static_cast<float>(-(x1 + x0) / (x1 - x0));
  m(1, 1) = static_cast<float>(2.0 / (y1 - y0));
  m(1, 3) = static_cast<float>(-(y1 + y0) / (y1 - y0));
  m(2, 2) = static_cast<float>(-2.0 / (farM - nearM));
  m(2, 3) = static_cast<float>(-(farM + nearM) / (farM - nearM));
  return m;
}

// A box around the segment a → b, `w` wide and `d` deep (m), with flat normals.
void addBox(std::vector<LitVertex>& out, const Vec3& a, const Vec3& b, double w, double d, const Rgba8& colour,
            const Vec3& facing) {
  Vec3 axis = b - a;
  const double len = axis.norm();
  if (len < 1e-6) return;
  axis /= len;
  Vec3 side = axis.cross(facing);
  if (side.norm() < 1e-6) side = axis.cross(Vec3::UnitX());
  if (side.norm() < 1e-6) side = axis.cross(Vec3::UnitZ());
  side.normalize();
  const Vec3 front = side.cross(axis).normalized();
  const Vec3 hs = 0.5 * w * side, hf = 0.5 * d * front;
  const std::array<Vec3, 8> p = {a - hs - hf, a + hs - hf, a + hs + hf, a - hs + hf, b - hs - hf, b + hs - hf, b + hs + hf, b - hs + hf};
  struct Face {
    int i[4];
    Vec3 n;
  };
  const std::array<Face, 6> faces = {{{{0, 1, 2, 3}, -axis}, {{4, 7, 6, 5}, axis}, {{0, 4, 5, 1}, -front},
                                      {{1, 5, 6, 2}, side}, {{2, 6, 7, 3}, front}, {{3, 7, 4, 0}, -side}}};
  for (const Face& f : faces) {
    const int order[6] = {0, 1, 2, 0, 2, 3};
    for (int k : order) {
      LitVertex v{};
      put(v.pos, p[static_cast<std::size_t>(f.i[k])]);
      put(v.normal, f.n);
      put(v.colour, colour);
      out.push_back(v);
    }
  }
}

}  // namespace

// Every GPU object the renderer owns.
struct Renderer::Gpu {
  GLuint skyProgram = 0, sunProgram = 0, litProgram = 0, litUnshadowedProgram = 0, groundProgram = 0, groundUnshadowedProgram = 0, kiteProgram = 0,
         colourProgram = 0, depthProgram = 0, edgeAaProgram = 0;
  GLuint emptyVao = 0;
  // Without multisampling: a copy of the frame the edge pass reads (texture + framebuffer).
  GLuint edgeFbo = 0, edgeTexture = 0, edgeDepth = 0;
  // The sky dome (directions, indexed) followed by the sun's quad (6 vertices): static.
  GLuint skyVao = 0, skyVbo = 0, skyIbo = 0;
  GLsizei skyIndexCount = 0;
  // The dome's elevation rings (rad, rising) and the indices of each band between two.
  std::vector<double> skyRingsRad;
  GLsizei skyIndicesPerBand = 0;
  GLint sunFirstVertex = 0;
  // Terrain: static.
  GLuint terrainVao = 0, terrainVbo = 0, terrainIbo = 0;
  GLsizei terrainIndexCount = 0;
  // Level l of a chunk takes every 2^l-th column and row of its cells (and the last).
  static constexpr int kTerrainLevels = 4;
  static constexpr std::size_t kTerrainChunkCells = 8;
  struct TerrainLod {
    std::size_t firstIndex = 0, indexCount = 0;
    double errorM = 0.0;  // the largest height difference from the full grid (m)
    std::array<std::pair<std::size_t, std::size_t>, 4> walls{};  // first index, count: sides −x, +x, −z, +z
  };
  struct TerrainChunk {
    Eigen::AlignedBox3d boundsM;  // world (m), walls included
    int cellX = -1, cellZ = -1;   // place in the grid of chunks; −1: a piece of the skirt
    std::vector<TerrainLod> lods; // per level; the skirt's pieces: one
    int level = 0;                // this frame's
  };
  // The grid's chunks (row-major, x fastest), then the skirt's pieces.
  std::vector<TerrainChunk> terrainChunks;
  std::size_t terrainGridChunks = 0;
  int terrainChunksX = 0, terrainChunksZ = 0;
  double terrainCellM = 0.0;  // the full grid's cell (m)
  // The ground texture (one texel per grid sample: lit colour, sun's share in alpha), the
  // first sample's world (x, z) (m) and the samples along x and z.
  GLuint groundTexture = 0;
  Vec2 groundOriginM = Vec2::Zero(), groundSamples = Vec2::Ones();
  // This frame's ranges of the terrain's index buffer, for glMultiDrawElements.
  std::vector<GLsizei> drawCounts;
  std::vector<const void*> drawOffsets;
  // Dynamic streams, refilled each frame.
  GLuint litVao = 0, litVbo = 0;
  GLuint kiteVao = 0, kiteVbo = 0, kiteIbo = 0;
  GLuint colourVao = 0, colourVbo = 0;
  GLuint whiteTexture = 0;
  // Targets.
  GLuint msaaFbo = 0, msaaColour = 0, msaaDepth = 0;
  GLuint resolveFbo = 0, resolveColour = 0;
  GLuint shadowFbo = 0, shadowDepth = 0;
  int samples = 1;
  Heightfield terrain;
  struct KiteLook {
    bool hasMesh = false;
    MeshData mesh;
    GLuint texture = 0;
  };
  std::vector<KiteLook> kites;
  // Per-frame scratch, kept to avoid allocating every frame.
  std::vector<LitVertex> lit;
  std::vector<KiteVertex> kiteVerts;
  std::vector<std::uint32_t> kiteIndices;
  std::vector<ColourVertex> ribbons, lines;
  std::vector<Vec3f> bowedPositions, bowedNormals;
  MeshData fallbackMesh;
};

namespace {

void APIENTRY debugCallback(GLenum /*source*/, GLenum type, GLuint /*id*/, GLenum severity, GLsizei /*length*/,
                              const GLchar* message, const void* user) {
  if (type != GL_DEBUG_TYPE_ERROR && severity != GL_DEBUG_SEVERITY_HIGH) return;
  auto* self = const_cast<Renderer*>(static_cast<const Renderer*>(user));
  self->reportGlError(message ? message : "GL error");
}

GLuint makeTexture(const Image& image) {
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return tex;
}

void setupLitLayout() {
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LitVertex), gl::offset(offsetof(LitVertex, pos)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(LitVertex), gl::offset(offsetof(LitVertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(LitVertex), gl::offset(offsetof(LitVertex, colour)));
}

void setMat4(GLuint program, const char* name, const Mat4f& m) {
  glUniformMatrix4fv(glGetUniformLocation(program, name), 1, GL_FALSE, m.data());
}
void setVec3(GLuint program, const char* name, const Vec3& v) {
  glUniform3f(glGetUniformLocation(program, name), static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}
void setFloat(GLuint program, const char* name, double v) { glUniform1f(glGetUniformLocation(program, name), static_cast<float>(v)); }
void setInt(GLuint program, const char* name, int v) { glUniform1i(glGetUniformLocation(program, name), v); }

}  // namespace

Renderer::Renderer(const RendererDef& def) : m_def(def), m_gpu(std::make_unique<Gpu>()) {
  // The sun behind the flyer's left shoulder, 37° up: it lights the kite's painted
  // windward face and throws the kite's shadow downwind, into the flyer's view.
  m_sunDir = Vec3(-0.6, 0.6, 0.5).normalized();
}

Result<std::unique_ptr<Renderer>> Renderer::create(const RendererDef& def) {
  if (def.widthPx <= 0 || def.heightPx <= 0) return makeError("", "size", "the framebuffer needs a positive width and height");
  std::unique_ptr<Renderer> r(new Renderer(def));
  TAKO_TRY(r->init());
  return r;
}

void Renderer::reportGlError(const std::string& message) {
  ++m_glErrors;
  m_lastGlError = message;
  log::warn("render: GL: ", message);
}

void Renderer::checkGl(const char* pass) {
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) reportGlError(std::string(pass) + ": " + gl::errorName(e));
}

Status Renderer::init() {
  Gpu& g = *m_gpu;
  // Debug output where the driver has it (GL 4.3 or KHR_debug; llvmpipe does).
  GLint extensions = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &extensions);
  for (GLint i = 0; i < extensions; ++i) {
    const auto* name = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
    if (name != nullptr && std::strcmp(name, "GL_KHR_debug") == 0) m_debugOutput = true;
  }
  if (m_debugOutput) {
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(debugCallback, this);
  }
  std::string error;
  g.skyProgram = gl::buildProgram("sky", shaders::kSkyVs, shaders::kSkyFs, error);
  if (g.skyProgram != 0) g.sunProgram = gl::buildProgram("sun", shaders::kSunVs, shaders::kSunFs, error);
  if (g.sunProgram != 0) g.litProgram = gl::buildProgram("lit", shaders::kLitVs, shaders::kLitFs, error);
  if (g.litProgram != 0) g.litUnshadowedProgram = gl::buildProgram("lit-unshadowed", shaders::kLitVs, shaders::kLitUnshadowedFs, error);
  if (g.litUnshadowedProgram != 0) g.groundProgram = gl::buildProgram("ground", shaders::kGroundVs, shaders::kGroundFs, error);
  if (g.groundProgram != 0) g.groundUnshadowedProgram = gl::buildProgram("ground-unshadowed", shaders::kGroundVs, shaders::kGroundUnshadowedFs, error);
  if (g.groundUnshadowedProgram != 0) g.kiteProgram = gl::buildProgram("kite", shaders::kKiteVs, shaders::kKiteFs, error);
  if (g.kiteProgram != 0) g.colourProgram = gl::buildProgram("colour", shaders::kColourVs, shaders::kColourFs, error);
  if (g.colourProgram != 0) g.depthProgram = gl::buildProgram("depth", shaders::kDepthVs, shaders::kDepthFs, error);
  if (g.depthProgram != 0) g.edgeAaProgram = gl::buildProgram("edge-aa", shaders::kEdgeAaVs, shaders::kEdgeAaFs, error);
  if (g.edgeAaProgram == 0) return makeError("<built-in shaders>", "", error);

  buildSky();
  glGenVertexArrays(1, &g.emptyVao);
  // Terrain and lit streams share the lit layout.
  glGenVertexArrays(1, &g.terrainVao);
  glGenBuffers(1, &g.terrainVbo);
  glGenBuffers(1, &g.terrainIbo);
  glBindVertexArray(g.terrainVao);
  glBindBuffer(GL_ARRAY_BUFFER, g.terrainVbo);
  setupLitLayout();
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.terrainIbo);
  glGenVertexArrays(1, &g.litVao);
  glGenBuffers(1, &g.litVbo);
  glBindVertexArray(g.litVao);
  glBindBuffer(GL_ARRAY_BUFFER, g.litVbo);
  setupLitLayout();
  // Kites.
  glGenVertexArrays(1, &g.kiteVao);
  glGenBuffers(1, &g.kiteVbo);
  glGenBuffers(1, &g.kiteIbo);
  glBindVertexArray(g.kiteVao);
  glBindBuffer(GL_ARRAY_BUFFER, g.kiteVbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(KiteVertex), gl::offset(offsetof(KiteVertex, pos)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(KiteVertex), gl::offset(offsetof(KiteVertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(KiteVertex), gl::offset(offsetof(KiteVertex, uv)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(KiteVertex), gl::offset(offsetof(KiteVertex, colour)));
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.kiteIbo);
  // Ribbons and lines.
  glGenVertexArrays(1, &g.colourVao);
  glGenBuffers(1, &g.colourVbo);
  glBindVertexArray(g.colourVao);
  glBindBuffer(GL_ARRAY_BUFFER, g.colourVbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ColourVertex), gl::offset(offsetof(ColourVertex, pos)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(ColourVertex), gl::offset(offsetof(ColourVertex, colour)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(ColourVertex), gl::offset(offsetof(ColourVertex, edgePx)));
  glBindVertexArray(0);
  g.whiteTexture = makeTexture(Image::filled(1, 1, {255, 255, 255, 255}));

  GLint maxSamples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
  // Auto (0): 4× on a GPU; none on a software rasteriser, where 4× multisampling cost 60 %
  // of llvmpipe's frame (every sample depth-tested and stored, the resolve a full-screen
  // pass), and the strings' and tails' own soft edges carry the anti-aliasing.
  const auto* rendererName = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string glRenderer = rendererName ? rendererName : "";
  m_softwareGl = glRenderer.find("llvmpipe") != std::string::npos || glRenderer.find("softpipe") != std::string::npos ||
                 glRenderer.find("Software Rasterizer") != std::string::npos || glRenderer.find("SWR") != std::string::npos;
  const int wanted = m_def.samples > 0 ? m_def.samples : (m_softwareGl ? 1 : 4);
  g.samples = std::clamp(wanted, 1, std::max(1, static_cast<int>(maxSamples)));
  createTargets();
  if (m_def.shadowMapPx > 0) {
    glGenTextures(1, &g.shadowDepth);
    glBindTexture(GL_TEXTURE_2D, g.shadowDepth);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, m_def.shadowMapPx, m_def.shadowMapPx, 0, GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &g.shadowFbo);
    glBindFramebuffer(GL_FRAMEBUFFER, g.shadowFbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, g.shadowDepth, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) return makeError("", "shadow map", "incomplete framebuffer");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaaFbo);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) return makeError("", "framebuffer", "the multisampled framebuffer is incomplete");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("init");
  return Status::success();
}

void Renderer::buildSky() {
  Gpu& g = *m_gpu;
  // Elevation rings (deg), crowded near the horizon where the gradient's sqrt and the
  // haze change fastest; 64 azimuth steps (5.6°) keep the sun's d^12 glow round.
  const std::array<double, 22> ringsDeg = {-90, -40, -20, -10, -5, -2.5, -1, 0, 0.5, 1.2, 2.2, 3.5, 5.5, 8, 11.5, 16, 22, 30, 40, 53, 70, 90};
  constexpr int kAzimuths = 64;
  std::vector<Vec3f> dirs;
  std::vector<std::uint32_t> indices;
  for (double e : ringsDeg)
    for (int a = 0; a <= kAzimuths; ++a) {
      const double el = degToRad(e), az = 2.0 * kPi * a / kAzimuths;
      dirs.emplace_back(static_cast<float>(std::cos(el) * std::cos(az)), static_cast<float>(std::sin(el)),
                        static_cast<float>(std::cos(el) * std::sin(az)));
    }
  const auto row = static_cast<std::uint32_t>(kAzimuths + 1);
  for (std::uint32_t r = 0; r + 1 < ringsDeg.size(); ++r)
    for (std::uint32_t a = 0; a < static_cast<std::uint32_t>(kAzimuths); ++a) {
      const std::uint32_t i = r * row + a;
      indices.insert(indices.end(), {i, i + 1, i + row + 1, i, i + row + 1, i + row});
    }
  // The sun's quad: ±20° around the sun's direction, where its d^128 halo has faded
  // below 1/2000.
  g.sunFirstVertex = static_cast<GLint>(dirs.size());
  const Vec3 sun = m_sunDir;
  const Vec3 right = sun.cross(Vec3::UnitY()).normalized(), up = right.cross(sun).normalized();
  const double t = std::tan(degToRad(20.0));
  const std::array<Vec3, 4> c = {sun - t * right - t * up, sun + t * right - t * up, sun + t * right + t * up, sun - t * right + t * up};
  for (int k : {0, 1, 2, 0, 2, 3}) dirs.push_back(c[static_cast<std::size_t>(k)].cast<float>());
  glGenVertexArrays(1, &g.skyVao);
  glGenBuffers(1, &g.skyVbo);
  glGenBuffers(1, &g.skyIbo);
  glBindVertexArray(g.skyVao);
  glBindBuffer(GL_ARRAY_BUFFER, g.skyVbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(dirs.size() * sizeof(Vec3f)), dirs.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vec3f), nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.skyIbo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  g.skyIndexCount = static_cast<GLsizei>(indices.size());
  g.skyRingsRad.clear();
  for (double e : ringsDeg) g.skyRingsRad.push_back(degToRad(e));
  g.skyIndicesPerBand = 6 * kAzimuths;
}

void Renderer::createTargets() {
  Gpu& g = *m_gpu;
  const int w = m_def.widthPx, h = m_def.heightPx;
  // The output: single-sample colour, read back, presented and drawn over by the UI.
  glGenRenderbuffers(1, &g.resolveColour);
  glBindRenderbuffer(GL_RENDERBUFFER, g.resolveColour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glGenFramebuffers(1, &g.resolveFbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.resolveFbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.resolveColour);
  glGenRenderbuffers(1, &g.msaaDepth);
  glBindRenderbuffer(GL_RENDERBUFFER, g.msaaDepth);
  if (g.samples <= 1) {
    // Without multisampling the scene is drawn straight into the output (no resolve).
    // glRenderbufferStorageMultisample(…, 1, …) is not "off": Mesa rounds a count of 1 up
    // to the next one the driver has, which on llvmpipe is 4.
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g.msaaDepth);
    g.msaaFbo = g.resolveFbo;
    // The edge pass's copy: colour (filtered: it reads between pixels) and depth (to find
    // the silhouettes: only there is the frame smoothed, never inside a painting).
    auto texture = [&](GLenum internalFormat, GLenum format, GLenum type, GLint filter) {
      GLuint tex = 0;
      glGenTextures(1, &tex);
      glBindTexture(GL_TEXTURE_2D, tex);
      glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internalFormat), w, h, 0, format, type, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      return tex;
    };
    g.edgeTexture = texture(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, GL_LINEAR);
    g.edgeDepth = texture(GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, GL_NEAREST);
    glGenFramebuffers(1, &g.edgeFbo);
    glBindFramebuffer(GL_FRAMEBUFFER, g.edgeFbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, g.edgeTexture, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, g.edgeDepth, 0);
  } else {
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, g.samples, GL_DEPTH_COMPONENT24, w, h);
    glGenRenderbuffers(1, &g.msaaColour);
    glBindRenderbuffer(GL_RENDERBUFFER, g.msaaColour);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, g.samples, GL_RGBA8, w, h);
    glGenFramebuffers(1, &g.msaaFbo);
    glBindFramebuffer(GL_FRAMEBUFFER, g.msaaFbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.msaaColour);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g.msaaDepth);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Renderer::destroyTargets() {
  Gpu& g = *m_gpu;
  if (g.msaaFbo != g.resolveFbo) glDeleteFramebuffers(1, &g.msaaFbo);
  if (g.edgeFbo != 0) glDeleteFramebuffers(1, &g.edgeFbo);
  if (g.edgeTexture != 0) glDeleteTextures(1, &g.edgeTexture);
  if (g.edgeDepth != 0) glDeleteTextures(1, &g.edgeDepth);
  g.edgeFbo = g.edgeTexture = g.edgeDepth = 0;
  glDeleteFramebuffers(1, &g.resolveFbo);
  glDeleteRenderbuffers(1, &g.msaaColour);
  glDeleteRenderbuffers(1, &g.msaaDepth);
  glDeleteRenderbuffers(1, &g.resolveColour);
  g.msaaFbo = g.resolveFbo = g.msaaColour = g.msaaDepth = g.resolveColour = 0;
}

Renderer::~Renderer() {
  Gpu& g = *m_gpu;
  destroyTargets();
  glUseProgram(0);
  for (GLuint p : {g.skyProgram, g.sunProgram, g.litProgram, g.litUnshadowedProgram, g.groundProgram, g.groundUnshadowedProgram, g.kiteProgram, g.colourProgram, g.depthProgram, g.edgeAaProgram})
    if (p != 0) glDeleteProgram(p);
  for (GLuint vao : {g.skyVao, g.emptyVao, g.terrainVao, g.litVao, g.kiteVao, g.colourVao}) glDeleteVertexArrays(1, &vao);
  for (GLuint b : {g.skyVbo, g.skyIbo, g.terrainVbo, g.terrainIbo, g.litVbo, g.kiteVbo, g.kiteIbo, g.colourVbo}) glDeleteBuffers(1, &b);
  for (auto& k : g.kites)
    if (k.texture != 0) glDeleteTextures(1, &k.texture);
  glDeleteTextures(1, &g.whiteTexture);
  if (g.groundTexture != 0) glDeleteTextures(1, &g.groundTexture);
  if (g.shadowDepth != 0) glDeleteTextures(1, &g.shadowDepth);
  if (g.shadowFbo != 0) glDeleteFramebuffers(1, &g.shadowFbo);
  if (m_debugOutput) glDebugMessageCallback(nullptr, nullptr);
}

void Renderer::resize(int widthPx, int heightPx) {
  if (widthPx <= 0 || heightPx <= 0 || (widthPx == m_def.widthPx && heightPx == m_def.heightPx)) return;
  destroyTargets();
  m_def.widthPx = widthPx;
  m_def.heightPx = heightPx;
  createTargets();
  checkGl("resize");
}

void Renderer::setTerrain(const Heightfield& terrain, const TerrainStyle& style) {
  Gpu& g = *m_gpu;
  g.terrain = terrain;
  std::vector<LitVertex> verts;
  std::vector<std::uint32_t> indices;
  g.terrainChunks.clear();
  if (g.groundTexture != 0) glDeleteTextures(1, &g.groundTexture);
  g.groundTexture = 0;
  g.terrainGridChunks = 0;
  g.terrainChunksX = g.terrainChunksZ = 0;
  if (!terrain.empty() && terrain.countX() >= 2 && terrain.countZ() >= 2) {
    // At most ~160 samples a side: llvmpipe sets up every triangle on the CPU.
    const std::size_t stride = std::max<std::size_t>(1, (std::max(terrain.countX(), terrain.countZ()) + 159) / 160);
    const std::size_t nx = (terrain.countX() - 1) / stride + 1, nz = (terrain.countZ() - 1) / stride + 1;
    const double minH = terrain.minHeightM();
    // Each sample's colour and normal, then the full grid's vertices (index jx + nx·jz).
    std::vector<Vec3> colours(nx * nz), normals(nx * nz);
    std::vector<Vec3> positions(nx * nz);
    for (std::size_t jz = 0; jz < nz; ++jz)
      for (std::size_t jx = 0; jx < nx; ++jx) {
        const std::size_t ix = jx * stride, iz = jz * stride;
        const double x = terrain.originXM() + static_cast<double>(ix) * terrain.spacingM();
        const double z = terrain.originZM() + static_cast<double>(iz) * terrain.spacingM();
        const double y = terrain.sample(ix, iz);
        const Vec3 n = terrain.normalAt(x, z);
        // Grass with patches and mown stripes across the wind; bare soil on steep slopes,
        // sand and water near the lowest ground when there is a water level.
        const double patch = valueNoise(x / 9.0, z / 9.0), fine = valueNoise(x / 2.3 + 17.0, z / 2.3);
        const double stripe = 0.5 + 0.5 * std::sin(z * kPi / 6.0);
        Vec3 c = Vec3(0.30, 0.52, 0.18) * (0.82 + 0.22 * patch + 0.08 * fine + 0.07 * stripe);
        const double slope = 1.0 - n.y();
        if (slope > 0.08) c = c + std::min(1.0, (slope - 0.08) * 6.0) * (Vec3(0.50, 0.40, 0.27) - c);
        if (style.waterLevelM) {
          if (y < *style.waterLevelM) c = Vec3(0.16, 0.36, 0.52) * (0.9 + 0.1 * fine);
          else if (y < *style.waterLevelM + 1.2) c = Vec3(0.80, 0.72, 0.52) * (0.92 + 0.08 * fine);
        }
        positions[jx + nx * jz] = Vec3(x, y, z);
        colours[jx + nx * jz] = c;
        normals[jx + nx * jz] = n;
      }
    auto addVertex = [&](const Vec3& p, const Vec3& n, const Vec3& c) {
      LitVertex v{};
      put(v.pos, p);
      put(v.normal, n);
      put(v.colour, rgb(c.x(), c.y(), c.z()));
      verts.push_back(v);
      return static_cast<std::uint32_t>(verts.size() - 1);
    };
    verts.reserve(2 * nx * nz);
    for (std::size_t k = 0; k < nx * nz; ++k) addVertex(positions[k], normals[k], colours[k]);
    constexpr int kLevels = Gpu::kTerrainLevels;
    // Every level of a chunk uses the full grid's own vertices (the ground's colour and
    // light are in the texture below, not in the vertices).
    auto vertexAt = [&](std::size_t jx, std::size_t jz) { return static_cast<std::uint32_t>(jx + nx * jz); };
    // The ground texture: one texel per grid sample, centred on it, holding the lit colour
    // (sky ambient + Lambert sun, as kLitVs lights a vertex) and in alpha the sun's share
    // of it, which a shadow takes away. Filtered bilinearly, it gives the colours the
    // vertices gave, at any level of the geometry.
    std::vector<std::uint8_t> texels(nx * nz * 4);
    for (std::size_t k = 0; k < nx * nz; ++k) {
      const Rgba8 c8 = rgb(colours[k].x(), colours[k].y(), colours[k].z());
      const Vec3 c(c8[0] / 255.0, c8[1] / 255.0, c8[2] / 255.0);
      const Vec3 n = normals[k].normalized();
      const double ambient = 0.30 + 0.22 * (0.5 + 0.5 * n.y()), sun = 0.62 * std::max(n.dot(m_sunDir), 0.0);
      const Vec3 lit = c * (ambient + sun);
      texels[4 * k + 0] = toByte(lit.x());
      texels[4 * k + 1] = toByte(lit.y());
      texels[4 * k + 2] = toByte(lit.z());
      texels[4 * k + 3] = toByte(sun / (ambient + sun));
    }
    glGenTextures(1, &g.groundTexture);
    glBindTexture(GL_TEXTURE_2D, g.groundTexture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, static_cast<GLsizei>(nx), static_cast<GLsizei>(nz), 0, GL_RGBA, GL_UNSIGNED_BYTE, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);
    g.groundOriginM = Vec2(positions[0].x(), positions[0].z());
    g.groundSamples = Vec2(static_cast<double>(nx), static_cast<double>(nz));
    // The columns (or rows) of a chunk spanning [first, last] at level l.
    auto lines = [](std::size_t first, std::size_t last, int l) {
      std::vector<std::size_t> out;
      for (std::size_t j = first; j < last; j += static_cast<std::size_t>(1) << l) out.push_back(j);
      out.push_back(last);
      return out;
    };
    // The triangles in square chunks of cells, each with its box, so that a frame draws
    // only the chunks in view (llvmpipe transforms and clips every vertex it is given;
    // the flyer's view has half the field behind it), and each at every level, with the
    // largest height error of that level against the full grid. Each level of a chunk
    // also hangs a wall below each side, twice as deep as any level's error and 0.2 m
    // more: where two chunks of different levels meet, their edges differ, and the far
    // chunk's wall fills the crack the sky would show through (T-junctions without
    // multisampling; the near chunk's wall is hidden behind its own ground).
    const std::size_t chunkCells = Gpu::kTerrainChunkCells;
    double deepestWallM = 0.0;
    g.terrainChunksX = static_cast<int>((nx - 2) / chunkCells + 1);
    g.terrainChunksZ = static_cast<int>((nz - 2) / chunkCells + 1);
    for (std::size_t cz = 0; cz + 1 < nz; cz += chunkCells)
      for (std::size_t cx = 0; cx + 1 < nx; cx += chunkCells) {
        Gpu::TerrainChunk chunk;
        chunk.cellX = static_cast<int>(cx / chunkCells);
        chunk.cellZ = static_cast<int>(cz / chunkCells);
        const std::size_t ex = std::min(cx + chunkCells, nx - 1), ez = std::min(cz + chunkCells, nz - 1);
        chunk.lods.resize(kLevels);
        double wallDepthM = 0.0;
        for (int level = 0; level < kLevels; ++level) {
            Gpu::TerrainLod& lod = chunk.lods[static_cast<std::size_t>(level)];
            lod.firstIndex = indices.size();
            const std::vector<std::size_t> xs = lines(cx, ex, level), zs = lines(cz, ez, level);
            for (std::size_t b = 0; b + 1 < zs.size(); ++b)
              for (std::size_t a = 0; a + 1 < xs.size(); ++a) {
                const std::uint32_t v00 = vertexAt(xs[a], zs[b]), v10 = vertexAt(xs[a + 1], zs[b]);
                const std::uint32_t v01 = vertexAt(xs[a], zs[b + 1]), v11 = vertexAt(xs[a + 1], zs[b + 1]);
                indices.insert(indices.end(), {v00, v01, v10, v10, v01, v11});
                // The height error: the full grid's samples in this quad against its two
                // triangles (split along v10–v01, as the full grid's cells are).
                const double h00 = positions[xs[a] + nx * zs[b]].y(), h10 = positions[xs[a + 1] + nx * zs[b]].y();
                const double h01 = positions[xs[a] + nx * zs[b + 1]].y(), h11 = positions[xs[a + 1] + nx * zs[b + 1]].y();
                for (std::size_t jz = zs[b]; jz <= zs[b + 1]; ++jz)
                  for (std::size_t jx = xs[a]; jx <= xs[a + 1]; ++jx) {
                    const double u = static_cast<double>(jx - xs[a]) / static_cast<double>(xs[a + 1] - xs[a]);
                    const double v = static_cast<double>(jz - zs[b]) / static_cast<double>(zs[b + 1] - zs[b]);
                    const double h = u + v <= 1.0 ? h00 + u * (h10 - h00) + v * (h01 - h00) : h11 + (1.0 - u) * (h01 - h11) + (1.0 - v) * (h10 - h11);
                    lod.errorM = std::max(lod.errorM, std::abs(h - positions[jx + nx * jz].y()));
                  }
              }
            lod.indexCount = indices.size() - lod.firstIndex;
            wallDepthM = std::max(wallDepthM, 2.0 * lod.errorM);
          }
        wallDepthM += 0.2;
        deepestWallM = std::max(deepestWallM, wallDepthM);
        for (std::size_t jz = cz; jz <= ez; ++jz)
          for (std::size_t jx = cx; jx <= ex; ++jx) chunk.boundsM.extend(positions[jx + nx * jz]);
        chunk.boundsM.extend(Vec3(chunk.boundsM.min().x(), chunk.boundsM.min().y() - wallDepthM, chunk.boundsM.min().z()));
        for (int level = 0; level < kLevels; ++level) {
            Gpu::TerrainLod& lod = chunk.lods[static_cast<std::size_t>(level)];
            const std::vector<std::size_t> xs = lines(cx, ex, level), zs = lines(cz, ez, level);
            // Sides: −x, +x (along z), −z, +z (along x); each wall faces out of the chunk.
            for (int side = 0; side < 4; ++side) {
              lod.walls[static_cast<std::size_t>(side)].first = indices.size();
              const bool alongZ = side < 2;
              const std::vector<std::size_t>& run = alongZ ? zs : xs;
              std::uint32_t prevTop = 0, prevBottom = 0;
              for (std::size_t k = 0; k < run.size(); ++k) {
                const std::size_t jx = alongZ ? (side == 0 ? cx : ex) : run[k], jz = alongZ ? run[k] : (side == 2 ? cz : ez);
                const std::uint32_t top = vertexAt(jx, jz);
                const LitVertex t = verts[top];
                const std::uint32_t bottom = addVertex(positions[jx + nx * jz] - Vec3(0.0, wallDepthM, 0.0), Vec3(t.normal[0], t.normal[1], t.normal[2]),
                                                       Vec3(t.colour[0], t.colour[1], t.colour[2]) / 255.0);
                if (k > 0) indices.insert(indices.end(), {prevTop, prevBottom, top, top, prevBottom, bottom});
                prevTop = top;
                prevBottom = bottom;
              }
              lod.walls[static_cast<std::size_t>(side)].second = indices.size() - lod.walls[static_cast<std::size_t>(side)].first;
            }
          }
        g.terrainChunks.push_back(std::move(chunk));
      }
    g.terrainGridChunks = g.terrainChunks.size();
    g.terrainCellM = static_cast<double>(stride) * terrain.spacingM();
    // A flat skirt out to the horizon around the grid, at its lowest height, so the
    // ground never ends in the sky. It is a ring of strips that share the grid's own edge
    // vertices: a skirt with edges of its own would meet the grid in T-junctions and at
    // other heights, and without multisampling the sky shows through those cracks.
    const double far = 4000.0;
    const Vec3 grass = Vec3(0.30, 0.52, 0.18) * 0.9;
    const Vec3 skirtColour = style.waterLevelM ? Vec3(0.16, 0.36, 0.52) : grass;
    // Two rings out from the edge: 40 m out the grass has blended into the skirt's one
    // colour (so the edge's colours do not streak to the horizon), then on to the horizon.
    auto ringVertex = [&](std::uint32_t edge, const Vec3& outward, double distanceM) {
      LitVertex v{};
      put(v.pos, Vec3(verts[edge].pos[0], minH, verts[edge].pos[2]) + distanceM * outward);
      put(v.normal, Vec3::UnitY());
      put(v.colour, rgb(skirtColour.x(), skirtColour.y(), skirtColour.z()));
      verts.push_back(v);
      return static_cast<std::uint32_t>(verts.size() - 1);
    };
    auto strip = [&](std::uint32_t a0, std::uint32_t a1, std::uint32_t b1, std::uint32_t b0) {
      indices.insert(indices.end(), {a0, a1, b1, a0, b1, b0});
    };
    const double nearM = 40.0;
    const auto w = static_cast<std::uint32_t>(nx), lastX = static_cast<std::uint32_t>(nx - 1), lastZ = static_cast<std::uint32_t>(nz - 1);
    // The four sides walked around the grid, each from one corner to the next, outward.
    struct Side {
      std::uint32_t first, step, count;
      Vec3 outward;
    };
    const Side sides[4] = {{0, 1, w, -Vec3::UnitZ()},
                           {lastX, w, lastZ + 1, Vec3::UnitX()},
                           {lastX + w * lastZ, static_cast<std::uint32_t>(-1), w, Vec3::UnitZ()},
                           {w * lastZ, static_cast<std::uint32_t>(-static_cast<std::int64_t>(w)), lastZ + 1, -Vec3::UnitX()}};
    // In pieces along each side, each with its box: the frustum test drops the ones behind
    // the camera, and no piece of it is in the shadow map's footprint (unshadowed program).
    std::size_t pieceFirst = indices.size();
    auto closePiece = [&] {
      Gpu::TerrainChunk piece;
      piece.lods.resize(1);
      piece.lods[0].firstIndex = pieceFirst;
      piece.lods[0].indexCount = indices.size() - pieceFirst;
      for (std::size_t k = pieceFirst; k < indices.size(); ++k) {
        const LitVertex& v = verts[indices[k]];
        piece.boundsM.extend(Vec3(v.pos[0], v.pos[1], v.pos[2]));
      }
      if (piece.lods[0].indexCount > 0) g.terrainChunks.push_back(std::move(piece));
      pieceFirst = indices.size();
    };
    for (int k = 0; k < 4; ++k) {
      const Side& side = sides[k];
      std::uint32_t edge = side.first, mid = ringVertex(edge, side.outward, nearM), outer = ringVertex(edge, side.outward, far);
      for (std::uint32_t i = 1; i < side.count; ++i) {
        if ((i - 1) % chunkCells == 0) closePiece();
        const std::uint32_t nextEdge = edge + side.step;
        const std::uint32_t nextMid = ringVertex(nextEdge, side.outward, nearM), nextOuter = ringVertex(nextEdge, side.outward, far);
        strip(edge, nextEdge, nextMid, mid);
        // A wall below the skirt's inner edge: seen from the field, the skirt lies beyond
        // a grid chunk's edge, and where that chunk is coarser than the skirt's edge the
        // wall below the skirt's side fills the crack (a chunk's own wall hangs on the
        // near side, behind its ground).
        const std::uint32_t wallA = addVertex(positions[edge] - Vec3(0.0, deepestWallM, 0.0), normals[edge], Vec3(verts[edge].colour[0], verts[edge].colour[1], verts[edge].colour[2]) / 255.0);
        const std::uint32_t wallB = addVertex(positions[nextEdge] - Vec3(0.0, deepestWallM, 0.0), normals[nextEdge], Vec3(verts[nextEdge].colour[0], verts[nextEdge].colour[1], verts[nextEdge].colour[2]) / 255.0);
        indices.insert(indices.end(), {edge, wallA, nextEdge, nextEdge, wallA, wallB});
        strip(mid, nextMid, nextOuter, outer);
        edge = nextEdge;
        mid = nextMid;
        outer = nextOuter;
      }
      // The corner: from this side's last strips round to the next side's first.
      const Vec3& nextOutward = sides[(k + 1) % 4].outward;
      const std::uint32_t cornerMid = ringVertex(edge, side.outward + nextOutward, nearM), turnedMid = ringVertex(edge, nextOutward, nearM);
      const std::uint32_t cornerOuter = ringVertex(edge, side.outward + nextOutward, far), turnedOuter = ringVertex(edge, nextOutward, far);
      indices.insert(indices.end(), {edge, mid, cornerMid, edge, cornerMid, turnedMid});
      strip(mid, cornerMid, cornerOuter, outer);
      strip(cornerMid, turnedMid, turnedOuter, cornerOuter);
      closePiece();
    }
  }
  glBindVertexArray(g.terrainVao);
  glBindBuffer(GL_ARRAY_BUFFER, g.terrainVbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(LitVertex)), verts.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.terrainIbo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  g.terrainIndexCount = static_cast<GLsizei>(indices.size());
  checkGl("terrain upload");
}

Status Renderer::setKiteMesh(std::size_t kite, MeshData mesh, const std::string& name) {
  TAKO_TRY(validate(mesh, name));
  Gpu& g = *m_gpu;
  if (g.kites.size() <= kite) g.kites.resize(kite + 1);
  Gpu::KiteLook& look = g.kites[kite];
  if (look.texture != 0) glDeleteTextures(1, &look.texture);
  look.texture = mesh.texture.empty() ? 0 : makeTexture(mesh.texture);
  look.mesh = std::move(mesh);
  look.hasMesh = true;
  checkGl("kite texture");
  return Status::success();
}

void Renderer::clearKiteMeshes() {
  for (auto& k : m_gpu->kites)
    if (k.texture != 0) glDeleteTextures(1, &k.texture);
  m_gpu->kites.clear();
}

FrameInfo Renderer::render(const sim::WorldSnapshot& snapshot, const Camera& camera, const DebugFrame* debug) {
  TAKO_PROFILE_SCOPE("render.frame");
  Gpu& g = *m_gpu;
  FrameInfo info;
  const int w = m_def.widthPx, h = m_def.heightPx;
  const double aspect = static_cast<double>(w) / h;
  const Mat4 view = viewMatrix(camera), proj = projectionMatrix(camera, aspect);
  m_viewProj = proj * view;
  const Mat4f viewProj = m_viewProj.cast<float>();
  const Vec3 eye = camera.eyeM;

  // ---- Build this frame's dynamic geometry on the CPU.
  g.lit.clear();
  g.kiteVerts.clear();
  g.kiteIndices.clear();
  g.ribbons.clear();
  g.lines.clear();
  Vec3 windDir = snapshot.meanWindDirection;
  windDir.y() = 0.0;
  windDir = windDir.norm() > 1e-9 ? Vec3(windDir.normalized()) : Vec3(Vec3::UnitX());

  // The flyer figures: one per kite, standing just upwind of its hand, facing the kite.
  // Each figure's and each kite's vertices (world) outline a screen rectangle for the edge pass.
  std::vector<std::pair<std::size_t, std::size_t>> figureRanges;
  for (const sim::KiteView& k : snapshot.kites) {
    const std::size_t figureStart = g.lit.size();
    const Vec3 hand = k.sample.handPositionM;
    Vec3 toKite = k.positionWorldM - hand;
    toKite.y() = 0.0;
    const Vec3 fwd = toKite.norm() > 1e-6 ? Vec3(toKite.normalized()) : windDir;
    const Vec3 side = fwd.cross(Vec3::UnitY()).normalized();
    Vec3 feet = hand - 0.45 * fwd;
    feet.y() = g.terrain.empty() ? 0.0 : g.terrain.heightAt(feet.x(), feet.z());
    const Rgba8 coat = rgb(0.14, 0.20, 0.42), trousers = rgb(0.18, 0.16, 0.15), skin = rgb(0.90, 0.72, 0.56),
                band = rgb(0.80, 0.18, 0.14);
    const Vec3 hip = feet + Vec3(0.0, 0.9, 0.0), neck = feet + Vec3(0.0, 1.48, 0.0);
    addBox(g.lit, feet + 0.12 * side, hip + 0.1 * side, 0.14, 0.16, trousers, fwd);
    addBox(g.lit, feet - 0.12 * side, hip - 0.1 * side, 0.14, 0.16, trousers, fwd);
    addBox(g.lit, hip - Vec3(0, 0.05, 0), neck, 0.42, 0.24, coat, fwd);
    addBox(g.lit, neck + Vec3(0, 0.02, 0), neck + Vec3(0, 0.28, 0), 0.2, 0.22, skin, fwd);
    addBox(g.lit, neck + Vec3(0, 0.2, 0), neck + Vec3(0, 0.25, 0), 0.22, 0.24, band, fwd);  // hachimaki
    // Both arms reach for the hand (the string is held two-handed near the reel).
    const Vec3 shoulderR = neck - Vec3(0, 0.06, 0) + 0.24 * side, shoulderL = neck - Vec3(0, 0.06, 0) - 0.24 * side;
    addBox(g.lit, shoulderR, hand + 0.05 * side, 0.09, 0.09, coat, fwd);
    addBox(g.lit, shoulderL, hand - 0.05 * side - 0.08 * fwd, 0.09, 0.09, coat, fwd);
    addBox(g.lit, hand - 0.08 * side, hand + 0.08 * side, 0.09, 0.09, rgb(0.55, 0.36, 0.18), fwd);  // the reel
    figureRanges.emplace_back(figureStart, g.lit.size());
  }

  // Ribbons: each string and tail faces the camera and is at least ~1.5 px wide, so a
  // 1 mm line 30 m away is still seen. Each is drawn a pixel wider on both sides, its
  // coverage falling off over that pixel (blended): smooth edges without multisampling.
  const double pixelAngle = 2.0 * std::tan(0.5 * camera.fovYRad) / h;
  auto addRibbon = [&](const std::vector<Vec3>& nodes, double widthM, auto colourOf) {
    if (nodes.size() < 2) return;
    Vec3 prevL = Vec3::Zero(), prevR = Vec3::Zero();
    float prevOuterPx = 0.0f, prevHalfPx = 0.0f;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Vec3& p = nodes[i];
      const Vec3 t = nodes[std::min(i + 1, nodes.size() - 1)] - nodes[i > 0 ? i - 1 : 0];
      Vec3 s = t.cross(eye - p);
      s = s.norm() > 1e-12 ? Vec3(s.normalized()) : Vec3(Vec3::UnitY());
      const double metresPerPx = std::max(pixelAngle * (eye - p).norm(), 1e-9);
      const double halfPx = std::max(0.5 * widthM / metresPerPx, 0.75), outerPx = halfPx + 1.0;
      const Vec3 l = p - outerPx * metresPerPx * s, r = p + outerPx * metresPerPx * s;
      const auto outerF = static_cast<float>(outerPx), halfF = static_cast<float>(halfPx);
      if (i > 0) {
        const Rgba8 c = colourOf(i - 1);
        const std::array<std::pair<const Vec3*, std::array<float, 2>>, 6> corners = {{{&prevL, {-prevOuterPx, prevHalfPx}},
                                                                                      {&prevR, {prevOuterPx, prevHalfPx}},
                                                                                      {&r, {outerF, halfF}},
                                                                                      {&prevL, {-prevOuterPx, prevHalfPx}},
                                                                                      {&r, {outerF, halfF}},
                                                                                      {&l, {-outerF, halfF}}}};
        for (const auto& [q, edge] : corners) {
          ColourVertex v{};
          put(v.pos, *q);
          put(v.colour, c);
          v.edgePx[0] = edge[0];
          v.edgePx[1] = edge[1];
          g.ribbons.push_back(v);
        }
      }
      prevL = l;
      prevR = r;
      prevOuterPx = outerF;
      prevHalfPx = halfF;
    }
  };
  for (const sim::KiteView& k : snapshot.kites) {
    addRibbon(k.string.nodesWorldM, k.string.widthM, [](std::size_t) { return kStringColour; });
    // After a cut `string` is the flyer's piece (hand to cut) and `freeString` the piece
    // the kite carries away (cut to bridle): both are drawn, the same line.
    addRibbon(k.freeString.nodesWorldM, k.freeString.widthM, [](std::size_t) { return kStringColour; });
    for (const auto& tail : k.tails)
      addRibbon(tail.nodesWorldM, std::max(tail.widthM, 0.01),
                [](std::size_t seg) { return (seg / 2) % 2 == 0 ? kVermilion : kPaperWhite; });
  }

  // Kites: the mesh (own or fallback), bowed by this snapshot's sail grid, posed in the world.
  struct KiteDraw {
    GLint firstIndex;
    GLsizei count;
    std::size_t firstVertex, vertexCount;
    GLuint texture;
    Mat4f model;
  };
  std::vector<KiteDraw> kiteDraws;
  for (std::size_t i = 0; i < snapshot.kites.size(); ++i) {
    const sim::KiteView& k = snapshot.kites[i];
    SailGridView grid{k.sailGridPoints, k.sailGridBodyM, k.sailFlatMinBodyM, k.sailFlatMaxBodyM};
    const bool own = i < g.kites.size() && g.kites[i].hasMesh;
    const MeshData* mesh = &g.fallbackMesh;
    GLuint texture = g.whiteTexture;
    if (own) {
      mesh = &g.kites[i].mesh;
      if (g.kites[i].texture != 0) texture = g.kites[i].texture;
    } else {
      // No look given: a plain plane over the flat grid in the fallback colour.
      MeshData& fb = g.fallbackMesh;
      fb = MeshData{};
      const int n = std::max(2, k.sailGridPoints);
      for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
          const double fx = static_cast<double>(ix) / (n - 1), fy = static_cast<double>(iy) / (n - 1);
          const Vec2 p = k.sailFlatMinBodyM + Vec2(fx, fy).cwiseProduct(k.sailFlatMaxBodyM - k.sailFlatMinBodyM);
          fb.positionsBodyM.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f);
          fb.normalsBody.emplace_back(0.0f, 0.0f, 1.0f);
          fb.uv.emplace_back(static_cast<float>(fx), static_cast<float>(1.0 - fy));
          fb.colours.push_back(kFallbackKiteColour);
        }
      for (int iy = 0; iy + 1 < n; ++iy)
        for (int ix = 0; ix + 1 < n; ++ix) {
          const auto a = static_cast<std::uint32_t>(ix + n * iy), nn = static_cast<std::uint32_t>(n);
          fb.indices.insert(fb.indices.end(), {a, a + 1, a + nn + 1, a, a + nn + 1, a + nn});
        }
    }
    bowVertices(*mesh, grid, g.bowedPositions, g.bowedNormals);
    const auto base = static_cast<std::uint32_t>(g.kiteVerts.size());
    for (std::size_t v = 0; v < mesh->positionsBodyM.size(); ++v) {
      KiteVertex kv{};
      std::memcpy(kv.pos, g.bowedPositions[v].data(), sizeof(kv.pos));
      std::memcpy(kv.normal, g.bowedNormals[v].data(), sizeof(kv.normal));
      kv.uv[0] = mesh->uv[v].x();
      kv.uv[1] = mesh->uv[v].y();
      put(kv.colour, mesh->colours[v]);
      g.kiteVerts.push_back(kv);
    }
    const auto first = static_cast<GLint>(g.kiteIndices.size());
    for (std::uint32_t index : mesh->indices) g.kiteIndices.push_back(base + index);
    Mat4 model = Mat4::Identity();
    model.block<3, 3>(0, 0) = k.orientationWorld.normalized().toRotationMatrix();
    model.block<3, 1>(0, 3) = k.positionWorldM;
    kiteDraws.push_back({first, static_cast<GLsizei>(mesh->indices.size()), base, mesh->positionsBodyM.size(), texture, model.cast<float>()});
  }

  // Debug lines and arrows (an arrow: a shaft and a two-stroke head facing the camera).
  if (debug != nullptr) {
    auto addLine = [&](const Vec3& a, const Vec3& b, const Color& c) {
      const Rgba8 col{toByte(c.r), toByte(c.g), toByte(c.b), toByte(c.a)};
      ColourVertex va{}, vb{};
      put(va.pos, a);
      put(vb.pos, b);
      put(va.colour, col);
      put(vb.colour, col);
      g.lines.push_back(va);
      g.lines.push_back(vb);
    };
    for (const DebugLine& l : debug->lines) addLine(l.from, l.to, l.color);
    for (const DebugArrow& a : debug->arrows) {
      const Vec3 tip = a.origin + a.vector;
      addLine(a.origin, tip, a.color);
      const double len = a.vector.norm();
      if (len < 1e-9) continue;
      const Vec3 dir = a.vector / len;
      Vec3 s = dir.cross(eye - tip);
      if (s.norm() < 1e-9) continue;
      s.normalize();
      const double head = std::min(0.25 * len, 0.3);
      addLine(tip, tip - head * dir + 0.5 * head * s, a.color);
      addLine(tip, tip - head * dir - 0.5 * head * s, a.color);
    }
  }

  // ---- Upload.
  glBindVertexArray(g.litVao);
  glBindBuffer(GL_ARRAY_BUFFER, g.litVbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.lit.size() * sizeof(LitVertex)), g.lit.data(), GL_STREAM_DRAW);
  glBindVertexArray(g.kiteVao);
  glBindBuffer(GL_ARRAY_BUFFER, g.kiteVbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.kiteVerts.size() * sizeof(KiteVertex)), g.kiteVerts.data(), GL_STREAM_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.kiteIbo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.kiteIndices.size() * sizeof(std::uint32_t)), g.kiteIndices.data(), GL_STREAM_DRAW);
  glBindVertexArray(0);
  checkGl("upload");

  // ---- Shadow pass: depth from the sun over a square around the flyer and the kites.
  Vec3 focus = snapshot.flyerPositionM;
  if (!snapshot.kites.empty()) {
    Vec3 sum = Vec3::Zero();
    for (const auto& k : snapshot.kites) sum += k.positionWorldM;
    focus = 0.5 * (focus + sum / static_cast<double>(snapshot.kites.size()));
  }
  focus.y() = g.terrain.empty() ? 0.0 : g.terrain.heightAt(focus.x(), focus.z());
  // The map is fitted to what casts shadows (the flyer figures and the kites; strings and
  // tails are too thin to): their box seen from the sun, plus a margin, within the square
  // of half-size shadowRadiusM around the focus. Ground outside the box is in sunlight,
  // so a smaller map gives the kite's shadow more texels than a map over the whole field.
  const Mat4f lightView = lookAt(focus + 200.0 * m_sunDir, focus, Vec3::UnitY());
  // Each caster's own box too (a figure, a kite): only ground under one of them can be in
  // shadow, the rest of the map's box holds the cleared depth.
  Eigen::AlignedBox2d casters;
  std::vector<Eigen::AlignedBox2d> casterBoxes;
  auto addCaster = [&](const Eigen::Vector4f& worldM) {
    const Eigen::Vector4f v = lightView * worldM;
    casters.extend(Vec2(static_cast<double>(v.x()), static_cast<double>(v.y())));
    casterBoxes.back().extend(Vec2(static_cast<double>(v.x()), static_cast<double>(v.y())));
  };
  for (const auto& [first, last] : figureRanges) {
    casterBoxes.emplace_back();
    for (std::size_t v = first; v < last; ++v) addCaster(Eigen::Vector4f(g.lit[v].pos[0], g.lit[v].pos[1], g.lit[v].pos[2], 1.0f));
  }
  for (const KiteDraw& d : kiteDraws) {
    casterBoxes.emplace_back();
    for (std::size_t v = d.firstVertex; v < d.firstVertex + d.vertexCount; ++v) {
      const KiteVertex& kv = g.kiteVerts[v];
      addCaster(d.model * Eigen::Vector4f(kv.pos[0], kv.pos[1], kv.pos[2], 1.0f));
    }
  }
  const double r = m_def.shadowRadiusM, marginM = 0.5;
  const Eigen::AlignedBox2d field(Vec2(-r, -r), Vec2(r, r));
  Eigen::AlignedBox2d fitted = casters;
  if (!fitted.isEmpty()) {
    fitted.min() -= Vec2::Constant(marginM);
    fitted.max() += Vec2::Constant(marginM);
    fitted = fitted.intersection(field);
  }
  const bool shadows = m_def.shadowMapPx > 0 && g.shadowFbo != 0 && !fitted.isEmpty();
  const Mat4f lightViewProj = shadows ? Mat4f(ortho(fitted.min().x(), fitted.max().x(), fitted.min().y(), fitted.max().y(), 1.0, 400.0) * lightView)
                                      : Mat4f(ortho(-r, r, -r, r, 1.0, 400.0) * lightView);
  glDisable(GL_CULL_FACE);
  if (shadows) {
    glBindFramebuffer(GL_FRAMEBUFFER, g.shadowFbo);
    glViewport(0, 0, m_def.shadowMapPx, m_def.shadowMapPx);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(g.depthProgram);
    setMat4(g.depthProgram, "uLightViewProj", lightViewProj);
    setInt(g.depthProgram, "uTexture", 0);
    glActiveTexture(GL_TEXTURE0);
    setMat4(g.depthProgram, "uModel", Mat4f::Identity());
    setFloat(g.depthProgram, "uUseTexture", 0.0);
    if (!g.lit.empty()) {
      glBindVertexArray(g.litVao);
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(g.lit.size()));
      ++info.drawCalls;
    }
    setFloat(g.depthProgram, "uUseTexture", 1.0);
    glBindVertexArray(g.kiteVao);
    for (const KiteDraw& d : kiteDraws) {
      setMat4(g.depthProgram, "uModel", d.model);
      glBindTexture(GL_TEXTURE_2D, d.texture);
      glDrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT, gl::offset(static_cast<std::size_t>(d.firstIndex) * sizeof(std::uint32_t)));
      ++info.drawCalls;
    }
    checkGl("shadow pass");
  }

  // ---- Main pass into the multisampled target (or straight into the output).
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaaFbo == g.resolveFbo ? outputFbo() : g.msaaFbo);
  glViewport(0, 0, w, h);
  glClearColor(static_cast<float>(kHazeColour.x()), static_cast<float>(kHazeColour.y()), static_cast<float>(kHazeColour.z()), 1.0f);
  glDepthMask(GL_TRUE);
  glClear(GL_DEPTH_BUFFER_BIT);
  // Sky first, over the whole frame (the dome covers every direction, so no colour clear),
  // without depth test or write: llvmpipe fills it faster that way than depth-testing it afterwards
  // only where the far plane is left (measured: −2 ms CPU a frame at 1280 × 720).
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glUseProgram(g.skyProgram);
  setMat4(g.skyProgram, "uViewProj", viewProj);
  setVec3(g.skyProgram, "uSunDir", m_sunDir);
  setVec3(g.skyProgram, "uHaze", kHazeColour);
  glBindVertexArray(g.skyVao);
  // Only the bands of the dome that can show above the ground. The ground (grid and skirt,
  // watertight, never below the terrain's lowest height) reaches at least 2.5 km from the
  // eye in every direction inside the far plane (3 km; the skirt runs 4 km past the grid),
  // so a ray falling more steeply than to the lowest height 2.5 km away meets it first:
  // bands wholly below that elevation are hidden (the flyer's view: a fifth of the frame).
  GLsizei firstSkyIndex = 0;
  constexpr double kGroundReachM = 2500.0;
  const double eyeAboveLowestM = g.terrainIndexCount > 0 ? eye.y() - g.terrain.minHeightM() : 0.0;
  if (eyeAboveLowestM > camera.nearM && std::hypot(kGroundReachM, eyeAboveLowestM) < camera.farM) {
    const double hiddenBelowRad = -std::atan(eyeAboveLowestM / kGroundReachM);
    for (std::size_t band = 0; band + 1 < g.skyRingsRad.size() && g.skyRingsRad[band + 1] <= hiddenBelowRad; ++band)
      firstSkyIndex += g.skyIndicesPerBand;
  }
  glDrawElements(GL_TRIANGLES, g.skyIndexCount - firstSkyIndex, GL_UNSIGNED_INT, gl::offset(static_cast<std::size_t>(firstSkyIndex) * sizeof(std::uint32_t)));
  info.triangles += static_cast<std::size_t>((g.skyIndexCount - firstSkyIndex) / 3);
  // The sun's disc and halo over the dome, on their own small quad.
  glUseProgram(g.sunProgram);
  setMat4(g.sunProgram, "uViewProj", viewProj);
  setVec3(g.sunProgram, "uSunDir", m_sunDir);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDrawArrays(GL_TRIANGLES, g.sunFirstVertex, 6);
  glDisable(GL_BLEND);
  info.drawCalls += 2;
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  checkGl("sky");
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  auto lighting = [&](GLuint program) {
    glUseProgram(program);
    setMat4(program, "uViewProj", viewProj);
    setMat4(program, "uLightViewProj", lightViewProj);
    setVec3(program, "uSunDir", m_sunDir);
    setVec3(program, "uEye", eye);
    setVec3(program, "uHaze", kHazeColour);
    setFloat(program, "uShadowOn", shadows ? 1.0 : 0.0);
    setFloat(program, "uShadowTexel", shadows ? 1.0 / m_def.shadowMapPx : 0.0);
    setInt(program, "uShadow", 1);
    setInt(program, "uTexture", 0);
  };
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, shadows ? g.shadowDepth : 0);
  glActiveTexture(GL_TEXTURE0);
  lighting(g.litProgram);
  if (g.terrainIndexCount > 0) {
    glBindVertexArray(g.terrainVao);
    // The chunks whose box is not wholly outside a plane of the view frustum (the planes
    // from the rows of the view-projection matrix: Gribb & Hartmann 2001), adjacent ones
    // drawn together.
    std::array<Vec4, 6> planes;
    for (int i = 0; i < 3; ++i) {
      planes[static_cast<std::size_t>(2 * i)] = m_viewProj.row(3).transpose() + m_viewProj.row(i).transpose();
      planes[static_cast<std::size_t>(2 * i + 1)] = m_viewProj.row(3).transpose() - m_viewProj.row(i).transpose();
    }
    auto visible = [&](const Gpu::TerrainChunk& c) {
      for (const Vec4& pl : planes) {
        // The box corner farthest along the plane's normal.
        const Vec3 corner(pl.x() >= 0 ? c.boundsM.max().x() : c.boundsM.min().x(), pl.y() >= 0 ? c.boundsM.max().y() : c.boundsM.min().y(),
                          pl.z() >= 0 ? c.boundsM.max().z() : c.boundsM.min().z());
        if (pl.head<3>().dot(corner) + pl.w() < 0.0) return false;
      }
      return true;
    };
    // Where on the ground a shadow can fall: each caster's box in the map (with the
    // margin, more than a texel of the lookup's 2 × 2) carried along the sun's rays down to
    // the terrain's lowest and highest ground, as boxes in x and z. Ground outside them is
    // drawn without the map (its pixels are the same: shadowAt is 1 there, the map holding
    // its cleared depth or the ground lying outside it).
    std::vector<Eigen::AlignedBox2d> footprints;
    if (shadows && m_sunDir.y() > 1e-3) {
      const Eigen::Matrix4d lightToWorld = lightView.cast<double>().inverse();
      const double lowM = g.terrain.empty() ? 0.0 : g.terrain.minHeightM(), highM = g.terrain.empty() ? 0.0 : g.terrain.maxHeightM();
      for (Eigen::AlignedBox2d box : casterBoxes) {
        if (box.isEmpty()) continue;
        box.min() -= Vec2::Constant(marginM);
        box.max() += Vec2::Constant(marginM);
        box = box.intersection(fitted);
        if (box.isEmpty()) continue;
        Eigen::AlignedBox2d footprint;
        for (double x : {box.min().x(), box.max().x()})
          for (double y : {box.min().y(), box.max().y()}) {
            const Vec3 a = (lightToWorld * Vec4(x, y, 0.0, 1.0)).head<3>();
            for (double groundM : {lowM, highM}) {
              const Vec3 p = a - (a.y() - groundM) / m_sunDir.y() * m_sunDir;
              footprint.extend(Vec2(p.x(), p.z()));
            }
          }
        footprints.push_back(footprint);
      }
    }
    auto shadowed = [&](const Gpu::TerrainChunk& c) {
      for (const Eigen::AlignedBox2d& f : footprints)
        if (c.boundsM.min().x() <= f.max().x() && c.boundsM.max().x() >= f.min().x() && c.boundsM.min().z() <= f.max().y() &&
            c.boundsM.max().z() >= f.min().y())
          return true;
      return false;
    };
    // Each grid chunk's level: as coarse as keeps its height error within kErrorPx on
    // screen at the chunk's point nearest the eye (its colour and light come from the
    // ground texture, whatever the level). Far ground seen at a grazing angle has cells a
    // fraction of a pixel tall, and each of their triangles cost llvmpipe a setup and the
    // shading of every 4 × 4 block it touches; the flat field is flat at every level.
    constexpr double kErrorPx = 0.5;
    constexpr int kLevels = Gpu::kTerrainLevels;
    for (std::size_t i = 0; i < g.terrainGridChunks; ++i) {
      Gpu::TerrainChunk& c = g.terrainChunks[i];
      const double nearestM = c.boundsM.exteriorDistance(eye);
      c.level = 0;
      while (c.level + 1 < kLevels && c.lods[static_cast<std::size_t>(c.level + 1)].errorM <= kErrorPx * pixelAngle * nearestM) ++c.level;
    }
    // The level of the neighbour across a side (−x, +x, −z, +z); past the grid's edge,
    // the skirt, which meets the full grid's edge vertices (and has its own wall).
    auto neighbour = [&](const Gpu::TerrainChunk& c, int side) {
      const int x = c.cellX + (side == 0 ? -1 : side == 1 ? 1 : 0), z = c.cellZ + (side == 2 ? -1 : side == 3 ? 1 : 0);
      if (x < 0 || z < 0 || x >= g.terrainChunksX || z >= g.terrainChunksZ) return 0;
      const Gpu::TerrainChunk& n = g.terrainChunks[static_cast<std::size_t>(x + g.terrainChunksX * z)];
      return n.level;
    };
    // Nearest first, so that llvmpipe's depth test skips more of the far ground's pixels,
    // in one multi-draw per program.
    struct Visible {
      double distanceM;
      std::size_t chunk;
    };
    std::vector<Visible> order;
    for (std::size_t i = 0; i < g.terrainChunks.size(); ++i)
      if (visible(g.terrainChunks[i])) order.push_back({g.terrainChunks[i].boundsM.exteriorDistance(eye), i});
    std::sort(order.begin(), order.end(), [](const Visible& a, const Visible& b) { return a.distanceM < b.distanceM; });
    // Four programs: the grid's chunks (textured) and the skirt's pieces (vertex colours),
    // each with and without the shadow map.
    auto groundProgram = [&](GLuint program) {
      lighting(program);
      setInt(program, "uGround", 2);
      glUniform2f(glGetUniformLocation(program, "uGroundOrigin"), static_cast<float>(g.groundOriginM.x()), static_cast<float>(g.groundOriginM.y()));
      setFloat(program, "uGroundCell", g.terrainCellM);
      glUniform2f(glGetUniformLocation(program, "uGroundSamples"), static_cast<float>(g.groundSamples.x()), static_cast<float>(g.groundSamples.y()));
    };
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_2D, g.groundTexture);
    glActiveTexture(GL_TEXTURE0);
    for (int pass = 0; pass < 4; ++pass) {
      const bool inShadowMap = pass % 2 == 0, gridPass = pass < 2;
      g.drawCounts.clear();
      g.drawOffsets.clear();
      auto add = [&](std::size_t first, std::size_t count) {
        if (count == 0) return;
        g.drawCounts.push_back(static_cast<GLsizei>(count));
        g.drawOffsets.push_back(gl::offset(first * sizeof(std::uint32_t)));
        info.triangles += count / 3;
      };
      for (const Visible& v : order) {
        const Gpu::TerrainChunk& c = g.terrainChunks[v.chunk];
        const bool grid = c.cellX >= 0;
        if (shadowed(c) != inShadowMap || grid != gridPass) continue;
        const Gpu::TerrainLod& lod = c.lods[grid ? static_cast<std::size_t>(c.level) : 0];
        add(lod.firstIndex, lod.indexCount);
        if (!grid) continue;
        // A wall where the neighbour's vertices along the shared side differ from ours.
        for (int side = 0; side < 4; ++side) {
          if (neighbour(c, side) != c.level) add(lod.walls[static_cast<std::size_t>(side)].first, lod.walls[static_cast<std::size_t>(side)].second);
        }
      }
      if (g.drawCounts.empty()) continue;
      if (gridPass) groundProgram(inShadowMap ? g.groundProgram : g.groundUnshadowedProgram);
      else lighting(inShadowMap ? g.litProgram : g.litUnshadowedProgram);
      glMultiDrawElements(GL_TRIANGLES, g.drawCounts.data(), GL_UNSIGNED_INT, g.drawOffsets.data(), static_cast<GLsizei>(g.drawCounts.size()));
      ++info.drawCalls;
    }
    lighting(g.litProgram);
  }
  if (!g.lit.empty()) {
    glBindVertexArray(g.litVao);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(g.lit.size()));
    ++info.drawCalls;
    info.triangles += g.lit.size() / 3;
  }
  checkGl("terrain and flyer");

  lighting(g.kiteProgram);
  glBindVertexArray(g.kiteVao);
  for (const KiteDraw& d : kiteDraws) {
    setMat4(g.kiteProgram, "uModel", d.model);
    glBindTexture(GL_TEXTURE_2D, d.texture);
    glDrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT, gl::offset(static_cast<std::size_t>(d.firstIndex) * sizeof(std::uint32_t)));
    ++info.drawCalls;
    info.triangles += static_cast<std::size_t>(d.count / 3);
  }
  checkGl("kites");


  glUseProgram(g.colourProgram);
  setMat4(g.colourProgram, "uViewProj", viewProj);
  setVec3(g.colourProgram, "uEye", eye);
  setVec3(g.colourProgram, "uHaze", kHazeColour);
  setFloat(g.colourProgram, "uHazeOn", 1.0);
  glBindVertexArray(g.colourVao);
  glBindBuffer(GL_ARRAY_BUFFER, g.colourVbo);
  if (!g.ribbons.empty()) {
    // Blended edges: tested against the scene's depth, not written (a fringe pixel must
    // not hide what lies behind it).
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.ribbons.size() * sizeof(ColourVertex)), g.ribbons.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(g.ribbons.size()));
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    ++info.drawCalls;
    info.triangles += g.ribbons.size() / 3;
  }
  // Overlays on top of everything, unhazed, so they read at any distance.
  if (!g.lines.empty()) {
    glDisable(GL_DEPTH_TEST);
    setFloat(g.colourProgram, "uHazeOn", 0.0);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.lines.size() * sizeof(ColourVertex)), g.lines.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(g.lines.size()));
    ++info.drawCalls;
  }
  glBindVertexArray(0);
  checkGl("ribbons and overlays");

  // ---- Resolve the samples, or without multisampling smooth the edges of the kites and
  // figures (the strings and tails smooth their own; the hazy horizon has little contrast).
  if (g.msaaFbo != g.resolveFbo) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g.msaaFbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.resolveFbo);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  } else if (g.edgeFbo != 0) {
    std::vector<ScreenRect> rects;
    auto rectOf = [&](auto&& forEachPoint) {
      ScreenRect rect;
      bool behind = false;
      forEachPoint([&](const Eigen::Vector4f& worldM) {
        const Eigen::Vector4f clip = viewProj * worldM;
        if (clip.w() <= 1e-4f) {
          behind = true;
          return;
        }
        rect.add((clip.x() / clip.w() * 0.5f + 0.5f) * static_cast<float>(w), (clip.y() / clip.w() * 0.5f + 0.5f) * static_cast<float>(h));
      });
      if (behind) rect = ScreenRect::whole(w, h);
      if (!rect.empty()) rects.push_back(rect);
    };
    for (const auto& [first, last] : figureRanges)
      rectOf([&](auto&& add) {
        for (std::size_t v = first; v < last; ++v) add(Eigen::Vector4f(g.lit[v].pos[0], g.lit[v].pos[1], g.lit[v].pos[2], 1.0f));
      });
    for (const KiteDraw& d : kiteDraws)
      rectOf([&](auto&& add) {
        for (std::size_t v = d.firstVertex; v < d.firstVertex + d.vertexCount; ++v) {
          const KiteVertex& kv = g.kiteVerts[v];
          add(d.model * Eigen::Vector4f(kv.pos[0], kv.pos[1], kv.pos[2], 1.0f));
        }
      });
    smoothEdges(rects, camera);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
  checkGl("resolve");
  return info;
}

void Renderer::smoothEdges(const std::vector<ScreenRect>& rects, const Camera& camera) {
  Gpu& g = *m_gpu;
  const int w = m_def.widthPx, h = m_def.heightPx;
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glUseProgram(g.edgeAaProgram);
  setInt(g.edgeAaProgram, "uFrame", 0);
  setInt(g.edgeAaProgram, "uDepth", 1);
  setFloat(g.edgeAaProgram, "uNear", camera.nearM);
  setFloat(g.edgeAaProgram, "uFar", camera.farM);
  glUniform2f(glGetUniformLocation(g.edgeAaProgram, "uTexel"), 1.0f / static_cast<float>(w), 1.0f / static_cast<float>(h));
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(g.emptyVao);
  glEnable(GL_SCISSOR_TEST);
  for (const ScreenRect& r : rects) {
    // The pass reads up to 8 px along an edge, and writes the rectangle plus 2 px.
    const int x0 = std::clamp(static_cast<int>(std::floor(r.x0)) - 2, 0, w), x1 = std::clamp(static_cast<int>(std::ceil(r.x1)) + 2, 0, w);
    const int y0 = std::clamp(static_cast<int>(std::floor(r.y0)) - 2, 0, h), y1 = std::clamp(static_cast<int>(std::ceil(r.y1)) + 2, 0, h);
    if (x1 <= x0 || y1 <= y0) continue;
    const int cx0 = std::max(0, x0 - 8), cx1 = std::min(w, x1 + 8), cy0 = std::max(0, y0 - 8), cy1 = std::min(h, y1 + 8);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, outputFbo());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.edgeFbo);
    glDisable(GL_SCISSOR_TEST);
    glBlitFramebuffer(cx0, cy0, cx1, cy1, cx0, cy0, cx1, cy1, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    glEnable(GL_SCISSOR_TEST);
    glBindFramebuffer(GL_FRAMEBUFFER, outputFbo());
    glViewport(0, 0, w, h);
    glScissor(x0, y0, x1 - x0, y1 - y0);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, g.edgeDepth);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, g.edgeTexture);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  glDisable(GL_SCISSOR_TEST);
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, 0);
  checkGl("edge smoothing");
}

GLuint Renderer::outputFbo() const { return m_toWindow ? 0 : m_gpu->resolveFbo; }

bool Renderer::drawToWindow(bool on) {
  // Only a single-sample scene can go straight to the window (a multisampled one is
  // resolved into the renderer's own framebuffer first).
  m_toWindow = on && m_gpu->msaaFbo == m_gpu->resolveFbo;
  return m_toWindow;
}

void Renderer::bindOutput() {
  glBindFramebuffer(GL_FRAMEBUFFER, outputFbo());
  glViewport(0, 0, m_def.widthPx, m_def.heightPx);
}

void Renderer::present(int windowWidthPx, int windowHeightPx) {
  if (m_toWindow) return;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m_gpu->resolveFbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, m_def.widthPx, m_def.heightPx, 0, 0, windowWidthPx, windowHeightPx, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("present");
}

void Renderer::finish() { glFinish(); }

int Renderer::samples() const {
  // Asked of GL, not of the def: the driver may round a count up (Mesa: 1 → 4 on llvmpipe).
  GLint read = 0, got = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m_gpu->msaaFbo);
  glGetFramebufferParameteriv(GL_READ_FRAMEBUFFER, GL_SAMPLES, &got);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read));
  return std::max(1, static_cast<int>(got));
}

Image Renderer::readPixels() const {
  Image image = Image::filled(m_def.widthPx, m_def.heightPx, {0, 0, 0, 0});
  glBindFramebuffer(GL_READ_FRAMEBUFFER, outputFbo());
  if (m_toWindow) glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<std::uint8_t> rows(image.rgba.size());
  glReadPixels(0, 0, m_def.widthPx, m_def.heightPx, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  // GL's row 0 is the bottom; the image's is the top.
  const std::size_t stride = static_cast<std::size_t>(m_def.widthPx) * 4;
  for (int y = 0; y < m_def.heightPx; ++y)
    std::memcpy(&image.rgba[static_cast<std::size_t>(y) * stride], &rows[static_cast<std::size_t>(m_def.heightPx - 1 - y) * stride], stride);
  return image;
}

std::optional<Vec2> Renderer::project(const Vec3& worldM) const {
  const Vec4 clip = m_viewProj * Vec4(worldM.x(), worldM.y(), worldM.z(), 1.0);
  if (clip.w() <= 1e-9) return std::nullopt;
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return Vec2((x * 0.5 + 0.5) * m_def.widthPx, (0.5 - y * 0.5) * m_def.heightPx);
}

}  // namespace tako::render
