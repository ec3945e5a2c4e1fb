// Writes a motion EXR as a picture: motion_colour MOTION.exr OUT.png [MAX_PX]
// Hue is the direction, saturation the length (MAX_PX or more is saturated; default the longest),
// white no motion, black disoccluded: ss::motion::flow_colour. Exit codes as the apps': 2 usage,
// 3 bad input file.
#include <string>

#include "ss/core/exit_codes.hpp"
#include "ss/core/image_io.hpp"
#include "ss/motion/motion.hpp"

int main(int argc, char** argv) {
  return ss::run_app("motion_colour", [&] {
    if (argc < 3 || argc > 4) throw ss::UsageError("usage: motion_colour MOTION.exr OUT.png [MAX_PX]");
    double max_length = 0;
    if (argc == 4) {
      std::size_t used = 0;
      try {
        max_length = std::stod(argv[3], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || argv[3][used] != '\0')
        throw ss::UsageError(std::string("MAX_PX '") + argv[3] + "': expected a number of px");
    }
    ss::write_image(argv[2], ss::motion::flow_colour(ss::motion::read_motion(argv[1]), max_length));
    return 0;
  });
}
