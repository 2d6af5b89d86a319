# aero: coefficient tables and models, kite definitions (rectangles, frame, bridle,
# line and tail data), per-element lift/drag/working point, loads about the CG, yaw
# damping, frame deflection and the trim helper. Uses core only; knows no Bullet.
tako_add_module(aero
  SOURCES
    src/Csv.cpp
    src/Coefficients.cpp
    src/KiteDef.cpp
    src/KiteAero.cpp
    src/FrameDeflection.cpp
    src/Trim.cpp
    src/AeroDebugDraw.cpp
  MODULES core)
