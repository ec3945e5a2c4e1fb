// Writes the fuzzers' starting corpus (small valid inputs of every kind) into the given folder:
// <out>/image_loader/*.{png,jpg,bmp,exr} and <out>/atlas_reader/*.json. Generated, not committed.
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "ss/core/atlas.hpp"
#include "ss/core/image_io.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  namespace fs = std::filesystem;
  const fs::path out(argv[1]);
  fs::create_directories(out / "image_loader");
  fs::create_directories(out / "atlas_reader");
  cv::Mat rgb(6, 5, CV_8UC3);
  cv::randu(rgb, 0, 256);
  for (const char* ext : {".png", ".jpg", ".bmp"}) ss::write_image((out / "image_loader" / (std::string("rgb") + ext)).string(), rgb);
  ss::write_image((out / "image_loader" / "gray.png").string(), cv::Mat(4, 4, CV_8UC1, cv::Scalar(9)));
  ss::write_image((out / "image_loader" / "w16.png").string(), cv::Mat(3, 3, CV_16UC3, cv::Scalar(1000, 2, 65535)));
  ss::write_image((out / "image_loader" / "rgba.png").string(), cv::Mat(3, 3, CV_8UC4, cv::Scalar(1, 2, 3, 4)));
  ss::write_image((out / "image_loader" / "f.exr").string(), cv::Mat(3, 3, CV_32FC3, cv::Scalar(0.5, -1, 2)));
  cv::Mat img(48, 48, CV_8UC3, cv::Scalar(200, 190, 180));
  const ss::StyleAtlas atlas = ss::StyleAtlas::from_image(img, 23.5, 23.5, 12, 8);
  ss::save_atlas((out / "atlas_reader" / "a.json").string(), atlas, {}, "a.png");
  fs::remove(out / "atlas_reader" / "a.png");
  return 0;
}
