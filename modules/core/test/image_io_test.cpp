#include "ss/core/image_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "ss/core/check.hpp"
#include "ss_testing/temp_dir.hpp"

namespace ss {
namespace {

std::string encode(const cv::Mat& bgr, const std::string& ext) {
  std::vector<unsigned char> buf;
  if (ext == ".exr") ::setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
  EXPECT_TRUE(cv::imencode(ext, bgr, buf));
  return std::string(buf.begin(), buf.end());
}

cv::Mat gradient_rgb(int w, int h) {
  cv::Mat m(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<cv::Vec3b>(y, x) = {uchar(x * 7), uchar(y * 5), uchar((x + y) * 3)};
  return m;
}

void expect_refused(const std::string& path, const std::string& fragment) {
  try {
    load_rgb8(path);
    ADD_FAILURE() << "accepted " << path;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
}

// Sets the width and height fields of a PNG's IHDR (the CRC is left wrong: we must refuse first).
std::string patch_png_size(std::string png, std::uint32_t w, std::uint32_t h) {
  for (int i = 0; i < 4; ++i) {
    png[16 + i] = static_cast<char>((w >> (24 - 8 * i)) & 0xFF);
    png[20 + i] = static_cast<char>((h >> (24 - 8 * i)) & 0xFF);
  }
  return png;
}

TEST(ImageIo, PngRoundTripIsRgbOrder) {
  testing::TempDir dir;
  const cv::Mat rgb = gradient_rgb(20, 10);
  write_image(dir.file("a.png"), rgb);
  const cv::Mat back = load_rgb8(dir.file("a.png"));
  ASSERT_EQ(back.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(rgb, back, cv::NORM_INF), 0);
}

// The header's size without decoding: what the decode gives, for PNG and JPEG; nothing for a
// missing, empty or foreign file (whose load says what is wrong).
TEST(ImageIo, ImageSizeIsTheHeaders) {
  testing::TempDir dir;
  const cv::Mat rgb = gradient_rgb(37, 11);
  write_image(dir.file("a.png"), rgb);
  write_image(dir.file("a.jpg"), rgb);
  for (const char* name : {"a.png", "a.jpg"}) {
    const std::optional<cv::Size> size = image_size(dir.file(name));
    ASSERT_TRUE(size.has_value()) << name;
    EXPECT_EQ(*size, load_rgb8(dir.file(name)).size()) << name;
  }
  // Files larger than the 64 KB read: their ends (PNG's IEND, JPEG's end of image) lie beyond it.
  cv::Mat noise(300, 400, CV_8UC3);
  cv::randu(noise, 0, 256);
  write_image(dir.file("big.png"), noise);
  write_image(dir.file("big.jpg"), noise);
  for (const char* name : {"big.png", "big.jpg"}) {
    ASSERT_GT(std::filesystem::file_size(dir.file(name)), 64u << 10) << name;
    const std::optional<cv::Size> size = image_size(dir.file(name));
    ASSERT_TRUE(size.has_value()) << name;
    EXPECT_EQ(*size, cv::Size(400, 300)) << name;
  }
  EXPECT_FALSE(image_size("/nonexistent/x.png").has_value());
  EXPECT_FALSE(image_size(dir.write("e.png", "")).has_value());
  EXPECT_FALSE(image_size(dir.write("t.png", "this is not an image at all")).has_value());
}

TEST(ImageIo, GrayscaleIsReplicated) {
  testing::TempDir dir;
  cv::Mat g(4, 4, CV_8UC1, cv::Scalar(77));
  const std::string p = dir.write("g.png", encode(g, ".png"));
  const cv::Mat rgb = load_rgb8(p);
  ASSERT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(rgb.at<cv::Vec3b>(1, 1), cv::Vec3b(77, 77, 77));
}

TEST(ImageIo, SixteenBitIsScaled) {
  testing::TempDir dir;
  cv::Mat w(2, 2, CV_16UC3, cv::Scalar(65535, 0, 32896));  // BGR
  const std::string p = dir.write("w.png", encode(w, ".png"));
  const cv::Mat rgb = load_rgb8(p);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(128, 0, 255));
  const cv::Mat f = load_rgb32f(p);
  EXPECT_NEAR(f.at<cv::Vec3f>(0, 0)[2], 1.0f, 1e-6);
  EXPECT_NEAR(f.at<cv::Vec3f>(0, 0)[0], 32896.f / 65535.f, 1e-6);
}

TEST(ImageIo, AlphaIsSplitOff) {
  testing::TempDir dir;
  cv::Mat bgra(3, 3, CV_8UC4, cv::Scalar(10, 20, 30, 0));
  bgra.at<cv::Vec4b>(1, 1) = {10, 20, 30, 255};
  const std::string p = dir.write("a.png", encode(bgra, ".png"));
  cv::Mat alpha;
  const cv::Mat rgb = load_rgb8(p, &alpha);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(30, 20, 10));
  ASSERT_EQ(alpha.type(), CV_8UC1);
  EXPECT_EQ(alpha.at<uchar>(1, 1), 255);
  EXPECT_EQ(alpha.at<uchar>(0, 0), 0);
}

TEST(ImageIo, JpegLoads) {
  testing::TempDir dir;
  const std::string p = dir.write("a.jpg", encode(gradient_rgb(32, 32), ".jpg"));
  EXPECT_EQ(load_rgb8(p).size(), cv::Size(32, 32));
}

TEST(ImageIo, ExrFloatRoundTrip) {
  testing::TempDir dir;
  cv::Mat f(4, 5, CV_32FC3, cv::Scalar(-0.5f, 0.25f, 2.0f));
  write_image(dir.file("n.exr"), f);
  const cv::Mat back = load_rgb32f(dir.file("n.exr"));
  ASSERT_EQ(back.type(), CV_32FC3);
  EXPECT_EQ(back.at<cv::Vec3f>(2, 3), cv::Vec3f(-0.5f, 0.25f, 2.0f));
  expect_refused(dir.file("n.exr"), "float");
}

TEST(ImageIo, RefusesMissing) { expect_refused("/nonexistent/x.png", "no such file"); }

TEST(ImageIo, RefusesEmptyFile) {
  testing::TempDir dir;
  expect_refused(dir.write("e.png", ""), "empty");
}

TEST(ImageIo, RefusesUnknownFormat) {
  testing::TempDir dir;
  expect_refused(dir.write("t.png", "this is not an image at all"), "not a PNG, JPEG");
}

TEST(ImageIo, RefusesTruncatedPng) {
  testing::TempDir dir;
  const std::string png = encode(gradient_rgb(64, 64), ".png");
  expect_refused(dir.write("t.png", png.substr(0, png.size() / 2)), "truncated PNG");
  expect_refused(dir.write("h.png", png.substr(0, 20)), "truncated PNG");
}

TEST(ImageIo, RefusesCorruptedPng) {
  testing::TempDir dir;
  std::string png = encode(gradient_rgb(64, 64), ".png");
  for (std::size_t i = 40; i < png.size() - 20; ++i) png[i] = static_cast<char>(i * 31);
  expect_refused(dir.write("c.png", png), "decode");
}

TEST(ImageIo, RefusesTruncatedJpeg) {
  testing::TempDir dir;
  const std::string jpg = encode(gradient_rgb(64, 64), ".jpg");
  expect_refused(dir.write("t.jpg", jpg.substr(0, jpg.size() - 100)), "truncated JPEG");
  expect_refused(dir.write("h.jpg", jpg.substr(0, 30)), "JPEG");
}

TEST(ImageIo, RefusesTruncatedExr) {
  testing::TempDir dir;
  cv::Mat f(16, 16, CV_32FC3, cv::Scalar(0.5f, 0.5f, 0.5f));
  const std::string exr = encode(f, ".exr");
  try {
    load_rgb32f(dir.write("t.exr", exr.substr(0, 40)));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("EXR"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_rgb32f(dir.write("u.exr", exr.substr(0, exr.size() - 50))), InputError);
}

TEST(ImageIo, RefusesZeroSize) {
  testing::TempDir dir;
  expect_refused(dir.write("z.png", patch_png_size(encode(gradient_rgb(4, 4), ".png"), 0, 4)), "zero size");
}

TEST(ImageIo, RefusesHugeDeclaredSizeBeforeDecoding) {
  testing::TempDir dir;
  expect_refused(dir.write("h.png", patch_png_size(encode(gradient_rgb(4, 4), ".png"), 20000, 20000)),
                 "megapixels");
}

TEST(ImageIo, HeaderProbeReadsSizeAndDepth) {
  const std::string png = encode(cv::Mat(7, 9, CV_16UC3, cv::Scalar(1, 2, 3)), ".png");
  const ImageInfo info = probe_image(std::vector<unsigned char>(png.begin(), png.end()), "x.png");
  EXPECT_EQ(info.width, 9);
  EXPECT_EQ(info.height, 7);
  EXPECT_EQ(info.bit_depth, 16);
  EXPECT_EQ(info.channels, 3);
}

TEST(ImageIo, TinyImagesLoad) {
  testing::TempDir dir;
  EXPECT_EQ(load_rgb8(dir.write("1.png", encode(gradient_rgb(1, 1), ".png"))).size(), cv::Size(1, 1));
  EXPECT_EQ(load_rgb8(dir.write("2.png", encode(gradient_rgb(2, 2), ".png"))).size(), cv::Size(2, 2));
}

TEST(ImageIo, WriteRefusesUnknownExtension) {
  testing::TempDir dir;
  EXPECT_THROW(write_image(dir.file("a.gif"), gradient_rgb(2, 2)), std::invalid_argument);
}

}  // namespace
}  // namespace ss
