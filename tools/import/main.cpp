// tako-import: turns a mesh file (glTF, OBJ, FBX, anything assimp reads) into a kite
// under content/kites/NAME/ and says what it did (docs/import.md).
//   tako-import MESH [--name NAME] [--rectangles auto|FILE.json] [--areal-density KG_M2]
//               [--unit m|cm|mm|in|NUMBER] [--span-m M] [--up +x|-x|+y|-y|+z|-z]
//               [--tolerance FRACTION] [--kites-dir DIR] [--force]
// Exit codes: 0 written; 1 the mesh cannot become a kite; 2 bad arguments.

#include "tako/assets/KiteImport.h"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

int usage(const std::string& message) {
  if (!message.empty()) std::fprintf(stderr, "tako import: %s\n", message.c_str());
  std::fprintf(stderr,
               "usage: tako import MESH [--name NAME] [--rectangles auto|FILE.json] [--areal-density KG_M2]\n"
               "                   [--unit m|cm|mm|in|METRES_PER_UNIT] [--span-m M] [--up +x|-x|+y|-y|+z|-z]\n"
               "                   [--tolerance FRACTION] [--kites-dir DIR] [--force]\n");
  return 2;
}

bool number(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  tako::assets::ImportOptions opt;
  std::string mesh;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool hasValue = i + 1 < argc;
    double v = 0.0;
    if (arg == "-h" || arg == "--help") {
      usage("");
      return 0;
    } else if (arg == "--force") {
      opt.overwrite = true;
    } else if (!hasValue && arg.rfind("--", 0) == 0) {
      return usage(arg + " needs a value");
    } else if (arg == "--name") {
      opt.name = argv[++i];
    } else if (arg == "--rectangles") {
      const std::string r = argv[++i];
      if (r != "auto") opt.rectanglesFile = r;
    } else if (arg == "--areal-density") {
      if (!number(argv[++i], v) || !(v > 0.0 && v < 10.0)) return usage("--areal-density expects kg/m² in (0, 10)");
      opt.arealDensityKgM2 = v;
    } else if (arg == "--unit") {
      const std::string u = argv[++i];
      if (u == "m") opt.metresPerUnit = 1.0;
      else if (u == "cm") opt.metresPerUnit = 0.01;
      else if (u == "mm") opt.metresPerUnit = 0.001;
      else if (u == "in") opt.metresPerUnit = 0.0254;
      else if (number(u.c_str(), v) && v > 0.0) opt.metresPerUnit = v;
      else return usage("--unit expects m, cm, mm, in or metres per unit (> 0)");
    } else if (arg == "--span-m") {
      if (!number(argv[++i], v) || !(v > 0.0)) return usage("--span-m expects metres > 0");
      opt.spanM = v;
    } else if (arg == "--up") {
      const std::string a = argv[++i];
      if (a.size() != 2 || (a[0] != '+' && a[0] != '-') || a[1] < 'x' || a[1] > 'z') return usage("--up expects +x, -x, +y, -y, +z or -z");
      tako::Vec3 axis = tako::Vec3::Zero();
      axis[a[1] - 'x'] = a[0] == '+' ? 1.0 : -1.0;
      opt.upAxis = axis;
    } else if (arg == "--tolerance") {
      if (!number(argv[++i], v) || !(v > 0.0 && v < 1.0)) return usage("--tolerance expects a fraction in (0, 1)");
      opt.bands.shapeTolerance = v;
    } else if (arg == "--kites-dir") {
      opt.kitesDir = argv[++i];
    } else if (!arg.empty() && arg[0] == '-') {
      return usage("unknown option " + arg);
    } else if (mesh.empty()) {
      mesh = arg;
    } else {
      return usage("expected one mesh file");
    }
  }
  if (mesh.empty()) return usage("expected a mesh file");
  auto rep = tako::assets::importKite(mesh, opt);
  if (!rep.ok()) {
    std::fprintf(stderr, "tako import: error: %s\n", rep.error().describe().c_str());
    return 1;
  }
  for (const auto& w : rep->warnings) std::fprintf(stderr, "tako import: warning: %s\n", w.c_str());
  for (const auto& n : rep->notes) std::printf("  %s\n", n.c_str());
  std::printf("wrote %s (kite.json, kite.glb): fly it with \"kite\": \"%s\" in a scenario\n", rep->folder.string().c_str(),
              rep->folder.filename().string().c_str());
  return 0;
}
