# A program outside Tessera that classifies person crops with a Tessera model file, using the
# installed package. Build against an installed Tessera:
#   cmake -S examples/classify_pcd -B build-example -DCMAKE_PREFIX_PATH=<Tessera prefix>
#   cmake --build build-example
#   build-example/classify_pcd examples/classify_pcd/example_model.json cloud.pcd
cmake_minimum_required(VERSION 3.25)
# C too: PCL's io pulls in VTK, whose MPI target needs the C language enabled.
project(classify_pcd LANGUAGES C CXX)

find_package(Tessera 0.1 REQUIRED)
# Only what reading a PCD file needs: PCL's full configuration drags VTK's Qt 5 support along
# (docs/design.md, build pitfalls).
find_package(PCL 1.13 REQUIRED COMPONENTS common io)

add_executable(classify_pcd main.cc)
target_link_libraries(classify_pcd PRIVATE Tessera::core ${PCL_LIBRARIES})
