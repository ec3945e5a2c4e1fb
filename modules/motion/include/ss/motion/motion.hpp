// Screen-space motion between two frames, and what uses it: the backward warp of an image (or a
// source map) along a motion field, a colour coding for looking at one, and its EXR file.
//
// A motion field belongs to one frame and points to another ("the other frame"): for each pixel p,
// motion(p) is where p's point lands in the other frame, minus p, in px (x right, y down, pixel
// centres at integers). The disocclusion mask marks the pixels with no match there: their point is
// hidden behind a nearer surface or off-screen in the other frame. Motion to the previous frame
// marks the pixels this frame reveals; motion to the next frame, the pixels it is about to lose.
// The render module computes exact fields from meshes (ss/render/motion.hpp).
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace ss::motion {

struct MotionField {
  cv::Mat motion;        // CV_32FC2 (dx, dy) px, finite; where disoccluded, where the point would land (0 if nowhere)
  cv::Mat disocclusion;  // CV_8UC1: 255 where the pixel has no match in the other frame, else 0

  cv::Size size() const { return motion.size(); }
  // Throws std::invalid_argument naming the field unless both are non-empty, of these types and
  // one size, and the motion is finite.
  void check() const;
};

// A field of `size` with no motion and every pixel matched (a frame against itself).
MotionField still_field(cv::Size size);

enum class Interpolation {
  Linear,   // bilinear between the four pixels around the landing point: images (CV_8U, CV_32F)
  Nearest,  // the pixel nearest the landing point, copied whole: any type (a CV_32SC2 source map)
};

struct Warped {
  cv::Mat image;  // the field's size, `image`'s type
  cv::Mat valid;  // CV_8UC1: 255 where a sample was taken, 0 where `fill` was written
};

// Backward warp of the other frame's `image` to the field's frame: out(p) = image(p + motion(p)).
// A pixel is valid where it is not disoccluded and its landing point lies on the image (within
// half a pixel of its border pixels' centres; samples there repeat the border). Elsewhere the pixel
// is `fill`. This is how the warping error compares a frame with the next one warped back, and how
// a frame's source map is carried to the next frame (Nearest, with fill (-1, -1)).
Warped warp(const cv::Mat& image, const MotionField& field, Interpolation interpolation = Interpolation::Linear,
            const cv::Scalar& fill = cv::Scalar::all(0));

// The motion as a picture (CV_8UC3 RGB): hue is the direction and saturation the length, on the
// colour wheel of the Middlebury flow benchmark (Baker et al. 2011); white is no motion, a length
// of `max_length` px or more is fully saturated, disoccluded pixels are black. max_length 0 takes
// the field's longest matched motion.
cv::Mat flow_colour(const MotionField& field, double max_length = 0);

// EXR (float, RGB): R = dx, G = dy (px), B = 1 where disoccluded, else 0. The path must end in .exr;
// written atomically.
void write_motion(const std::string& path, const MotionField& field);
// Reads what write_motion writes. Throws ss::InputError naming the file for anything else (not an
// EXR, non-finite motion, a mask channel other than 0 or 1).
MotionField read_motion(const std::string& path);

}  // namespace ss::motion
