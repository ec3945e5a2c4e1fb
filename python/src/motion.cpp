// Bindings of ss::motion: warp, the backward warp of another frame's image along a motion field
// (render_motion and exact_motion give exact ones).
#include <string>

#include <opencv2/core.hpp>

#include "bindings.hpp"
#include "ndarray.hpp"
#include "ss/core/check.hpp"
#include "ss/motion/motion.hpp"

namespace ss::py_bind {

void bind_motion(py::module_& m) {
  m.def(
      "warp",
      [](const py::object& image, const py::object& motion, const py::object& disocclusion, const std::string& interpolation,
         double fill) {
        py::object keep_image, keep_motion, keep_mask;
        const cv::Mat img = image_in(image, "image", keep_image);
        ss::motion::MotionField field;
        field.motion = motion_in(motion, "motion", keep_motion);
        if (disocclusion.is_none()) {
          field.disocclusion = cv::Mat(field.motion.size(), CV_8UC1, cv::Scalar(0));
        } else {  // the field's 0/255 from a bool or non-zero mask
          cv::compare(mask_in(disocclusion, "disocclusion", keep_mask), 0, field.disocclusion, cv::CMP_NE);
        }
        if (interpolation != "linear" && interpolation != "nearest") {
          fail_arg("interpolation", to_display(interpolation), "'linear' or 'nearest'");
        }
        field.check();
        ss::motion::Warped out;
        {
          py::gil_scoped_release release;
          out = ss::motion::warp(img, field,
                                 interpolation == "linear" ? ss::motion::Interpolation::Linear : ss::motion::Interpolation::Nearest,
                                 cv::Scalar::all(fill));
        }
        return py::make_tuple(to_array(out.image), mask_to_bool(out.valid));
      },
      py::arg("image"), py::arg("motion"), py::arg("disocclusion") = py::none(), py::arg("interpolation") = "linear",
      py::arg("fill") = 0.0,
      "Backward warp of the other frame's `image` to this frame: out(p) = image(p + motion(p)) (bilinear, or "
      "'nearest'). Returns (warped, valid): valid is False where `disocclusion` (HxW bool) is set or the landing "
      "point is off the image; there the pixel is `fill`. The warp of the warping error (Lai et al. 2018).");
}

}  // namespace ss::py_bind
