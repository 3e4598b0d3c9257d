// Writes the page of tests/support/camera_view_fixture.hpp for the viewer's browser test:
// camera_view_page SCENARIO PAGE
#include <cstdio>
#include <exception>

#include "support/camera_view_fixture.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: camera_view_page SCENARIO PAGE\n");
    return 2;
  }
  try {
    irk::test::writeCameraViewFixture(argv[1], argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "camera_view_page: %s\n", e.what());
    return 1;
  }
  return 0;
}
