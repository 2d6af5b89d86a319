#pragma once
// The renderer's GLSL 3.30 core shaders, built into the program so a missing shader
// file cannot stop the game. Colours are display (sRGB) values; lighting is a simple
// sun + sky ambient model with distance haze.

namespace tako::render::shaders {

// The haze: d/(d + 700 m), close to 1 − exp(−d/700 m) and cheaper.
#define TAKO_HAZE_GLSL                                                                  \
  "uniform vec3 uEye;\n"                                                                \
  "uniform vec3 uHaze;\n"                                                               \
  "vec3 haze(vec3 c, vec3 world) {\n"                                                   \
  "  float d = length(world - uEye);\n"                                                  \
  "  float f = d / (d + 700.0);\n"                                                      \
  "  return mix(c, uHaze, 0.9 * f);\n"                                                  \
  "}\n"

// Shared by every lit pass: the haze, the sun and the shadow lookup (one bilinear compare
// tap, i.e. 2×2 texels of PCF: llvmpipe shades every pixel on the CPU, so each tap counts).
#define TAKO_LIGHTING_GLSL                                                              \
  TAKO_HAZE_GLSL                                                                        \
  "uniform vec3 uSunDir;\n"                                                             \
  "uniform sampler2DShadow uShadow;\n"                                                  \
  "uniform float uShadowOn;\n"                                                          \
  "uniform float uShadowTexel;\n"                                                       \
  "float shadowAt(vec4 lc) {\n"                                                         \
  "  if (uShadowOn < 0.5) return 1.0;\n"                                                \
  "  vec3 p = lc.xyz * 0.5 + 0.5;\n"                                                    \
  "  if (p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0 || p.z > 1.0) return 1.0;\n"  \
  "  float s = texture(uShadow, vec3(p.xy, p.z - 0.0015));\n"                           \
  "  return s;\n"                                                                       \
  "}\n"

// The sky: a dome of directions around the eye, coloured per vertex (llvmpipe shades
// most of the frame's pixels here, so the fragment shader only passes the colour on).
// Haze at the horizon to zenith blue by sqrt(elevation), the sun's wide glow (d^12), and
// below the horizon (only seen past the terrain's skirt) haze toward a grey green. The
// dome's rings crowd near the horizon, where sqrt changes fastest.
inline const char* kSkyVs = R"(#version 330 core
layout(location = 0) in vec3 aDir;
uniform mat4 uViewProj;
uniform vec3 uSunDir;
uniform vec3 uHaze;
out vec3 vColour;
void main() {
  vec3 dir = normalize(aDir);
  vec3 zenith = vec3(0.16, 0.36, 0.78);
  vec3 c = mix(uHaze, zenith, sqrt(max(dir.y, 0.0)));
  float d = max(dot(dir, uSunDir), 0.0);
  float d4 = d * d; d4 *= d4;
  c += vec3(1.0, 0.9, 0.7) * (0.35 * d4 * d4 * d4);
  if (dir.y < 0.0) c = mix(uHaze, vec3(0.55, 0.6, 0.55), min(-dir.y * 4.0, 1.0));
  vColour = c;
  // A direction (w = 0) projects to infinity; z = w puts it on the far plane.
  gl_Position = (uViewProj * vec4(dir, 0.0)).xyww;
}
)";

inline const char* kSkyFs = R"(#version 330 core
in vec3 vColour;
out vec4 fragColour;
void main() { fragColour = vec4(vColour, 1.0); }
)";

// The sun's disc and its tight halo (d^128), on a small quad around the sun's direction
// drawn over the dome with blending (ONE, ONE_MINUS_SRC_ALPHA): the halo adds, the disc
// covers, as mix(sky + halo, disc, s).
inline const char* kSunVs = R"(#version 330 core
layout(location = 0) in vec3 aDir;
uniform mat4 uViewProj;
out vec3 vDir;
void main() {
  vDir = aDir;
  gl_Position = (uViewProj * vec4(aDir, 0.0)).xyww;
}
)";

inline const char* kSunFs = R"(#version 330 core
in vec3 vDir;
out vec4 fragColour;
uniform vec3 uSunDir;
void main() {
  float d = max(dot(normalize(vDir), uSunDir), 0.0);
  float h = d * d; h *= h; h *= h; h *= h; h *= h; h *= h; h *= h;
  float s = smoothstep(0.99975, 0.99985, d);
  fragColour = vec4(vec3(1.0, 0.9, 0.7) * (0.5 * h) * (1.0 - s) + vec3(1.0, 0.98, 0.9) * s, s);
}
)";

// Terrain and the flyer: position, normal, vertex colour. Lit per vertex (the terrain's
// normals change slowly over its cells and the figure's boxes are flat), only the shadow
// and the haze per pixel: llvmpipe shades the ground's pixels on the CPU.
inline const char* kLitVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aColour;
uniform mat4 uViewProj;
uniform mat4 uLightViewProj;
uniform vec3 uSunDir;
out vec3 vWorld;
out vec3 vAmbient;
out vec3 vDiffuse;
out vec3 vLight;
void main() {
  vec3 n = normalize(aNormal);
  float sky = 0.5 + 0.5 * n.y;
  vWorld = aPos;
  vAmbient = aColour.rgb * (0.30 + 0.22 * sky);
  vDiffuse = aColour.rgb * (0.62 * max(dot(n, uSunDir), 0.0));
  // The sun's projection is orthographic (w = 1).
  vLight = (uLightViewProj * vec4(aPos, 1.0)).xyz;
  gl_Position = uViewProj * vec4(aPos, 1.0);
}
)";

inline const char* kLitFs = "#version 330 core\n"
  "in vec3 vWorld;\nin vec3 vAmbient;\nin vec3 vDiffuse;\nin vec3 vLight;\nout vec4 fragColour;\n"
  TAKO_LIGHTING_GLSL
  R"(void main() {
  vec3 c = vAmbient + vDiffuse * shadowAt(vec4(vLight, 1.0));
  fragColour = vec4(haze(c, vWorld), 1.0);
}
)";

// The same for ground that no shadow can reach (outside the shadow map's footprint on the
// ground): llvmpipe runs both sides of a branch under a mask, so kLitFs samples the map
// for every pixel even where shadowAt returns 1; this one never samples it.
inline const char* kLitUnshadowedFs = "#version 330 core\n"
  "in vec3 vWorld;\nin vec3 vAmbient;\nin vec3 vDiffuse;\nout vec4 fragColour;\n"
  TAKO_HAZE_GLSL
  R"(void main() {
  fragColour = vec4(haze(vAmbient + vDiffuse, vWorld), 1.0);
}
)";

// The terrain's grid: its colour and light from the ground texture (one texel per grid
// sample, lit as kLitVs lights a vertex; alpha the sun's share, which a shadow removes),
// so that far chunks can be drawn with fewer, larger triangles and keep their look.
inline const char* kGroundVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
uniform mat4 uViewProj;
uniform mat4 uLightViewProj;
out vec3 vWorld;
out vec3 vLight;
void main() {
  vWorld = aPos;
  vLight = (uLightViewProj * vec4(aPos, 1.0)).xyz;  // orthographic: w = 1
  gl_Position = uViewProj * vec4(aPos, 1.0);
}
)";

#define TAKO_GROUND_GLSL                                                                \
  "uniform sampler2D uGround;\n"                                                        \
  "uniform vec2 uGroundOrigin;\n"                                                       \
  "uniform float uGroundCell;\n"                                                        \
  "uniform vec2 uGroundSamples;\n"                                                      \
  "vec4 ground(vec3 world) {\n"                                                         \
  "  return texture(uGround, ((world.xz - uGroundOrigin) / uGroundCell + 0.5) / uGroundSamples);\n" \
  "}\n"

inline const char* kGroundFs = "#version 330 core\n"
  "in vec3 vWorld;\nin vec3 vLight;\nout vec4 fragColour;\n"
  TAKO_LIGHTING_GLSL
  TAKO_GROUND_GLSL
  R"(void main() {
  vec4 t = ground(vWorld);
  fragColour = vec4(haze(t.rgb * (1.0 - t.a + t.a * shadowAt(vec4(vLight, 1.0))), vWorld), 1.0);
}
)";

inline const char* kGroundUnshadowedFs = "#version 330 core\n"
  "in vec3 vWorld;\nout vec4 fragColour;\n"
  TAKO_HAZE_GLSL
  TAKO_GROUND_GLSL
  R"(void main() { fragColour = vec4(haze(ground(vWorld).rgb, vWorld), 1.0); }
)";

// Kites: position, normal (world), uv, vertex colour and the painted texture.
inline const char* kKiteVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in vec4 aColour;
uniform mat4 uViewProj;
uniform mat4 uLightViewProj;
uniform mat4 uModel;
out vec3 vWorld;
out vec3 vNormal;
out vec2 vUv;
out vec4 vColour;
out vec4 vLight;
void main() {
  vec4 w = uModel * vec4(aPos, 1.0);
  vWorld = w.xyz;
  vNormal = mat3(uModel) * aNormal;
  vUv = aUv;
  vColour = aColour;
  vLight = uLightViewProj * w;  // orthographic: w = 1
  gl_Position = uViewProj * w;
}
)";

inline const char* kKiteFs = "#version 330 core\n"
  "in vec3 vWorld;\nin vec3 vNormal;\nin vec2 vUv;\nin vec4 vColour;\nin vec4 vLight;\nout vec4 fragColour;\n"
  "uniform sampler2D uTexture;\n"
  TAKO_LIGHTING_GLSL
  R"(void main() {
  vec4 t = texture(uTexture, vUv) * vColour;
  if (t.a < 0.5) discard;
  // Washi paper is thin: the sun lights it from either side, the far side a little less.
  vec3 n = normalize(vNormal);
  float l = dot(n, uSunDir);
  float diffuse = (l > 0.0 ? l : -0.7 * l) * shadowAt(vLight);
  vec3 c = t.rgb * (0.55 + 0.5 * diffuse);
  fragColour = vec4(haze(c, vWorld), 1.0);
}
)";

// Strings, tails and debug lines: position and colour, unlit; ribbons with soft edges.
inline const char* kColourVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec4 aColour;
layout(location = 2) in vec2 aEdgePx;
uniform mat4 uViewProj;
out vec4 vColour;
out vec3 vWorld;
out vec2 vEdgePx;
void main() {
  vColour = aColour;
  vEdgePx = aEdgePx;
  vWorld = aPos;
  gl_Position = uViewProj * vec4(aPos, 1.0);
}
)";

inline const char* kColourFs = R"(#version 330 core
in vec4 vColour;
in vec3 vWorld;
in vec2 vEdgePx;
out vec4 fragColour;
uniform vec3 uEye;
uniform vec3 uHaze;
uniform float uHazeOn;
void main() {
  float d = length(vWorld - uEye);
  float f = uHazeOn * d / (d + 700.0);
  // A ribbon's coverage of this pixel: 1 inside its half-width, falling to 0 a pixel out.
  float coverage = clamp(vEdgePx.y + 0.5 - abs(vEdgePx.x), 0.0, 1.0);
  fragColour = vec4(mix(vColour.rgb, uHaze, 0.9 * f), vColour.a * coverage);
}
)";

// The shadow map: depth only; kites cut their outline out of it with the texture's alpha.
inline const char* kDepthVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 2) in vec2 aUv;
uniform mat4 uLightViewProj;
uniform mat4 uModel;
out vec2 vUv;
void main() {
  vUv = aUv;
  gl_Position = uLightViewProj * uModel * vec4(aPos, 1.0);
}
)";

inline const char* kDepthFs = R"(#version 330 core
in vec2 vUv;
uniform sampler2D uTexture;
uniform float uUseTexture;
void main() {
  if (uUseTexture > 0.5 && texture(uTexture, vUv).a < 0.5) discard;
}
)";

// Edge smoothing without multisampling (software GL): an FXAA-style pass over the
// screen rectangles of the kites and flyer figures only, at their silhouettes (Lottes, "FXAA", NVIDIA 2009:
// the luma gradient of the four diagonal neighbours gives the edge's direction, and two
// or four taps along it blend across the edge; the wider blend is refused when it leaves
// the neighbourhood's luma range). Drawn as a full-screen triangle under a scissor.
inline const char* kEdgeAaVs = R"(#version 330 core
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

inline const char* kEdgeAaFs = R"(#version 330 core
uniform sampler2D uFrame;
uniform sampler2D uDepth;
uniform vec2 uTexel;
uniform float uNear;
uniform float uFar;
out vec4 fragColour;
float luma(vec3 c) { return dot(c, vec3(0.299, 0.587, 0.114)); }
// Distance along the view axis (m) from the depth buffer's value.
float viewDepth(vec2 uv) { return uNear * uFar / (uFar - texture(uDepth, uv).r * (uFar - uNear)); }
void main() {
  vec2 uv = gl_FragCoord.xy * uTexel;
  vec3 m = texture(uFrame, uv).rgb;
  // Only silhouettes: where the four diagonal neighbours' depths differ by more than 5 %
  // (a sail against the sky, a figure against the ground), not a painting's own lines.
  float zM = viewDepth(uv);
  float z1 = viewDepth(uv + vec2(-1.0, -1.0) * uTexel), z2 = viewDepth(uv + vec2(1.0, -1.0) * uTexel);
  float z3 = viewDepth(uv + vec2(-1.0, 1.0) * uTexel), z4 = viewDepth(uv + vec2(1.0, 1.0) * uTexel);
  float zMin = min(zM, min(min(z1, z2), min(z3, z4))), zMax = max(zM, max(max(z1, z2), max(z3, z4)));
  if (zMax - zMin < 0.05 * zMin) { fragColour = vec4(m, 1.0); return; }
  float lNW = luma(texture(uFrame, uv + vec2(-1.0, -1.0) * uTexel).rgb);
  float lNE = luma(texture(uFrame, uv + vec2(1.0, -1.0) * uTexel).rgb);
  float lSW = luma(texture(uFrame, uv + vec2(-1.0, 1.0) * uTexel).rgb);
  float lSE = luma(texture(uFrame, uv + vec2(1.0, 1.0) * uTexel).rgb);
  float lM = luma(m);
  float lMin = min(lM, min(min(lNW, lNE), min(lSW, lSE)));
  float lMax = max(lM, max(max(lNW, lNE), max(lSW, lSE)));
  // Flat neighbourhoods keep their pixel (most of the rectangle: sky, sail interior).
  if (lMax - lMin < max(0.0312, 0.125 * lMax)) { fragColour = vec4(m, 1.0); return; }
  vec2 dir = vec2(-((lNW + lNE) - (lSW + lSE)), (lNW + lSW) - (lNE + lSE));
  float reduce = max(0.25 * 0.125 * (lNW + lNE + lSW + lSE), 1.0 / 128.0);
  float scale = 1.0 / (min(abs(dir.x), abs(dir.y)) + reduce);
  dir = clamp(dir * scale, vec2(-8.0), vec2(8.0)) * uTexel;
  vec3 a = 0.5 * (texture(uFrame, uv + dir * (1.0 / 3.0 - 0.5)).rgb + texture(uFrame, uv + dir * (2.0 / 3.0 - 0.5)).rgb);
  vec3 b = 0.5 * a + 0.25 * (texture(uFrame, uv - 0.5 * dir).rgb + texture(uFrame, uv + 0.5 * dir).rgb);
  float lB = luma(b);
  fragColour = vec4((lB < lMin || lB > lMax) ? a : b, 1.0);
}
)";

#undef TAKO_LIGHTING_GLSL
#undef TAKO_HAZE_GLSL
#undef TAKO_GROUND_GLSL

}  // namespace tako::render::shaders
