# Third-party libraries, all from Debian's packages (see the list in ./tako).
# Each is found here once; only the module that owns it links it.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(GTest CONFIG REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
# Bullet's shipped BulletConfig.cmake names libraries Debian does not ship:
# pkg-config is the reliable route (docs/STACK.md).
pkg_check_modules(BULLET IMPORTED_TARGET bullet)
pkg_check_modules(STB IMPORTED_TARGET stb)
pkg_check_modules(LIBLO IMPORTED_TARGET liblo)
pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
find_package(SDL2 QUIET)
find_package(OpenGL QUIET)
find_package(assimp CONFIG QUIET)
