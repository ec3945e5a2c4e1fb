// OpenCV's imgcodecs for the formats read and written without it otherwise (EXR, BMP), loaded at
// their first use: the library beside the libopencv_core this program runs with, and the two
// functions by their names in its ABI (the declarations are imgcodecs.hpp's, whose types they
// must have).
#include <dlfcn.h>

#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "codecs.hpp"

namespace ss::codecs {
namespace {

using Decode = cv::Mat (*)(cv::InputArray, int);
using Encode = bool (*)(const cv::String&, cv::InputArray, std::vector<uchar>&, const std::vector<int>&);

struct Library {
  Decode decode = nullptr;
  Encode encode = nullptr;
  std::string error;  // why it could not be loaded
};

// libopencv_core's path with "core" replaced by "imgcodecs": the same version and folder.
std::string imgcodecs_path() {
  Dl_info info{};
  if (!dladdr(reinterpret_cast<void*>(&cv::getVersionString), &info) || !info.dli_fname) {
    return "libopencv_imgcodecs.so";
  }
  std::string path = info.dli_fname;
  const std::size_t at = path.rfind("opencv_core");
  if (at == std::string::npos) return "libopencv_imgcodecs.so";
  return path.replace(at, 11, "opencv_imgcodecs");
}

const Library& library() {
  static const Library lib = [] {
    Library l;
    const std::string path = imgcodecs_path();
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      l.error = "cannot load OpenCV's image codecs (" + path + "): " + (why ? why : "unknown error");
      return l;
    }
    // cv::imdecode(InputArray, int) and cv::imencode(const String&, InputArray, vector<uchar>&,
    // const vector<int>&), mangled.
    l.decode = reinterpret_cast<Decode>(dlsym(handle, "_ZN2cv8imdecodeERKNS_11_InputArrayEi"));
    l.encode = reinterpret_cast<Encode>(dlsym(
        handle,
        "_ZN2cv8imencodeERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEERKNS_11_InputArrayERSt6vectorIhSaIhEERKSB_IiSaIiEE"));
    if (!l.decode || !l.encode) l.error = "OpenCV's image codecs (" + path + ") lack cv::imdecode or cv::imencode";
    return l;
  }();
  return lib;
}

const Library& loaded() {
  const Library& l = library();
  if (!l.error.empty()) throw std::runtime_error(l.error);
  return l;
}

}  // namespace

cv::Mat opencv_decode(const std::vector<unsigned char>& bytes) { return loaded().decode(bytes, cv::IMREAD_UNCHANGED); }

bool opencv_encode(const std::string& ext, const cv::Mat& bgr, std::vector<unsigned char>& bytes,
                   const std::vector<int>& params) {
  return loaded().encode(ext, bgr, bytes, params);
}

}  // namespace ss::codecs
