# What the stylespheres libraries link, declared once. This build includes the file (from
# StyleSpheresDependencies.cmake), and so does the installed package's stylespheresConfig.cmake:
# the libraries are static, so their private links (Ceres, FLANN, OpenMesh, assimp, OSMesa) reach the
# link line of a project that uses them. The includer defines the two macros:
#   ss_dependency(<find_package arguments>)  find_package(... REQUIRED) or find_dependency(...)
#   ss_pkg_dependency(<prefix> <module spec>) the imported target PkgConfig::<prefix>
# scripts/setup.sh installs every one of them from Debian.

ss_dependency(OpenCV 4.6 COMPONENTS core imgproc imgcodecs calib3d features2d videoio)
ss_dependency(Eigen3 3.4 NO_MODULE)
ss_dependency(nlohmann_json 3.11)
ss_dependency(Ceres 2.1)
ss_dependency(Threads)
# OpenMesh's config (Debian's libopenmesh-dev, version 9) has no version file: targets
# OpenMeshCore and OpenMeshTools.
ss_dependency(OpenMesh CONFIG)
# assimp (Debian's libassimp-dev, 5.2) reads glTF 2.0, FBX and COLLADA beside OpenMesh's formats.
ss_dependency(assimp 5.2 CONFIG)

ss_pkg_dependency(FLANN flann>=1.9)
# ss_core reads and writes PNG and JPEG through them directly (OpenCV's imgcodecs, for EXR and BMP,
# is loaded when first needed: modules/core/src/codecs.hpp).
ss_pkg_dependency(PNG libpng>=1.6)
ss_pkg_dependency(JPEG libjpeg)
# and deflates a large PNG's rows in parts itself (modules/core/src/png_fast.cpp).
ss_pkg_dependency(ZLIB zlib)
# and inflates a PNG's rows whole, two to three times zlib's speed (modules/core/src/png_fast_decode.cpp).
ss_pkg_dependency(DEFLATE libdeflate)
# osmesa.pc carries the OSMesa API version (8.0 for Mesa 22); Mesa's own version comes from dri.pc.
ss_pkg_dependency(OSMESA osmesa>=8)
