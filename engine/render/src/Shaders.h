#pragma once
// The renderer's GLSL 3.30 core shaders, built into the program so a missing shader
// file cannot stop the game. Colours are display (sRGB) values; lighting is a simple
// sun + sky ambient model with distance haze.

namespace tako::render::shaders {

// Shared by every lit pass: the sun, the haze and the shadow lookup (3×3 PCF).
#define TAKO_LIGHTING_GLSL                                                              \
  "uniform vec3 uSunDir;\n"                                                             \
  "uniform vec3 uEye;\n"                                                                \
  "uniform vec3 uHaze;\n"                                                               \
  "uniform sampler2DShadow uShadow;\n"                                                  \
  "uniform float uShadowOn;\n"                                                          \
  "uniform float uShadowTexel;\n"                                                       \
  "float shadowAt(vec4 lc) {\n"                                                         \
  "  if (uShadowOn < 0.5) return 1.0;\n"                                                \
  "  vec3 p = lc.xyz / lc.w * 0.5 + 0.5;\n"                                             \
  "  if (p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0 || p.z > 1.0) return 1.0;\n"  \
  "  float s = 0.0;\n"                                                                  \
  "  for (int i = -1; i <= 1; ++i) for (int j = -1; j <= 1; ++j)\n"                     \
  "    s += texture(uShadow, vec3(p.xy + vec2(i, j) * uShadowTexel, p.z - 0.0015));\n"  \
  "  return s / 9.0;\n"                                                                 \
  "}\n"                                                                                 \
  "vec3 haze(vec3 c, vec3 world) {\n"                                                   \
  "  float f = 1.0 - exp(-length(world - uEye) / 700.0);\n"                             \
  "  return mix(c, uHaze, 0.9 * f);\n"                                                  \
  "}\n"

inline const char* kSkyVs = R"(#version 330 core
out vec2 vNdc;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  vNdc = p;
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

inline const char* kSkyFs = R"(#version 330 core
in vec2 vNdc;
out vec4 fragColour;
uniform mat4 uInvViewProj;
uniform vec3 uEye;
uniform vec3 uSunDir;
uniform vec3 uHaze;
void main() {
  vec4 p = uInvViewProj * vec4(vNdc, 1.0, 1.0);
  vec3 dir = normalize(p.xyz / p.w - uEye);
  vec3 zenith = vec3(0.16, 0.36, 0.78);
  float up = max(dir.y, 0.0);
  vec3 c = mix(uHaze, zenith, pow(up, 0.55));
  float d = max(dot(dir, uSunDir), 0.0);
  c += vec3(1.0, 0.9, 0.7) * (0.35 * pow(d, 12.0) + 0.5 * pow(d, 200.0));
  c = mix(c, vec3(1.0, 0.98, 0.9), smoothstep(0.99975, 0.99985, d));
  if (dir.y < 0.0) c = mix(uHaze, vec3(0.55, 0.6, 0.55), min(-dir.y * 4.0, 1.0));
  fragColour = vec4(c, 1.0);
}
)";

// Terrain and the flyer: position, normal, vertex colour.
inline const char* kLitVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aColour;
uniform mat4 uViewProj;
uniform mat4 uLightViewProj;
out vec3 vWorld;
out vec3 vNormal;
out vec4 vColour;
out vec4 vLight;
void main() {
  vWorld = aPos;
  vNormal = aNormal;
  vColour = aColour;
  vLight = uLightViewProj * vec4(aPos, 1.0);
  gl_Position = uViewProj * vec4(aPos, 1.0);
}
)";

inline const char* kLitFs = "#version 330 core\n"
  "in vec3 vWorld;\nin vec3 vNormal;\nin vec4 vColour;\nin vec4 vLight;\nout vec4 fragColour;\n"
  TAKO_LIGHTING_GLSL
  R"(void main() {
  vec3 n = normalize(vNormal);
  float diffuse = max(dot(n, uSunDir), 0.0) * shadowAt(vLight);
  float sky = 0.5 + 0.5 * n.y;
  vec3 c = vColour.rgb * (0.30 + 0.22 * sky + 0.62 * diffuse);
  fragColour = vec4(haze(c, vWorld), 1.0);
}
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
  vLight = uLightViewProj * w;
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

// Strings, tails and debug lines: position and colour, unlit.
inline const char* kColourVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec4 aColour;
uniform mat4 uViewProj;
out vec4 vColour;
out vec3 vWorld;
void main() {
  vColour = aColour;
  vWorld = aPos;
  gl_Position = uViewProj * vec4(aPos, 1.0);
}
)";

inline const char* kColourFs = R"(#version 330 core
in vec4 vColour;
in vec3 vWorld;
out vec4 fragColour;
uniform vec3 uEye;
uniform vec3 uHaze;
uniform float uHazeOn;
void main() {
  float f = uHazeOn * (1.0 - exp(-length(vWorld - uEye) / 700.0));
  fragColour = vec4(mix(vColour.rgb, uHaze, 0.9 * f), vColour.a);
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

#undef TAKO_LIGHTING_GLSL

}  // namespace tako::render::shaders
