#include "ss/render/camera_matrices.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "ss/core/check.hpp"
#include "ss/core/file_io.hpp"

namespace ss::render {

namespace {

// check_arg with the value as text already (check_arg would quote it).
void require(bool ok, std::string_view name, const std::string& value, std::string_view expected) {
  if (!ok) fail_arg(name, value, expected);
}

std::string row_text(const Eigen::Matrix4d& m, int row) {
  std::ostringstream os;
  os.precision(9);
  os << '(' << m(row, 0) << ", " << m(row, 1) << ", " << m(row, 2) << ", " << m(row, 3) << ')';
  return os.str();
}

// Matrices handed over in float (Blender's are) hold their exact zeros and ones to float
// precision: entries within this fraction of the matrix's scale count as exact.
constexpr double kZero = 1e-6;
// A rotation's rows are orthonormal to float precision (Blender keeps matrices in float).
constexpr double kOrthonormal = 1e-5;

void check_view(const Eigen::Matrix4d& v) {
  require(v.allFinite(), "view", "a matrix with a non-finite entry", "finite entries");
  require(v.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), kZero), "view bottom row", row_text(v, 3), "(0, 0, 0, 1)");
  const Eigen::Matrix3d r = v.topLeftCorner<3, 3>();
  const double error = (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  require(error <= kOrthonormal, "view rotation", "rows off orthonormal by " + std::to_string(error),
            "a rotation (rows orthonormal: the camera's scale normalised away)");
  require(r.determinant() > 0, "view rotation", "a mirror (determinant < 0)", "a proper rotation (x right, y up, z back)");
}

}  // namespace

Camera camera_from_matrices(const CameraMatrices& m) {
  require(m.width >= 1 && m.width <= 8192 && m.height >= 1 && m.height <= 8192, "camera size",
            std::to_string(m.width) + "x" + std::to_string(m.height), "1 to 8192 px each way");
  check_view(m.view);
  const Eigen::Matrix4d& p = m.projection;
  require(p.allFinite(), "projection", "a matrix with a non-finite entry", "finite entries");
  const bool ortho = p.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), kZero);
  require(ortho || p.row(3).isApprox(Eigen::RowVector4d(0, 0, -1, 0), kZero), "projection bottom row", row_text(p, 3),
            "(0, 0, -1, 0) (perspective) or (0, 0, 0, 1) (orthographic)");
  const double scale = p.topLeftCorner<3, 4>().cwiseAbs().maxCoeff();
  const auto zero = [&](int r, int c) { return std::abs(p(r, c)) <= kZero * scale; };
  // The off-centre terms: column 2 in perspective (x and y shifted by a multiple of depth), column
  // 3 in orthographic (shifted by a constant).
  const int fixed_column = ortho ? 2 : 3;
  require(zero(0, 1) && zero(1, 0) && zero(0, fixed_column) && zero(1, fixed_column), "projection first two rows",
            row_text(p, 0) + ", " + row_text(p, 1),
            std::string("no skew and ") + (ortho ? "no depth-dependent shift (orthographic)" : "no constant shift (perspective)"));
  require(zero(2, 0) && zero(2, 1), "projection third row", row_text(p, 2), "depth from the camera's z alone: (0, 0, a, b)");
  require(p(0, 0) > 0 && p(1, 1) > 0, "projection scale", row_text(p, 0) + ", " + row_text(p, 1),
            "positive x and y scales (image x right, y up)");
  const double fx = p(0, 0) * m.width / 2, fy = p(1, 1) * m.height / 2;  // px per unit
  require(std::abs(fx - fy) <= 1e-6 * fx, "projection pixel aspect",
            std::to_string(fx) + " px per unit across, " + std::to_string(fy) + " up", "square pixels (equal)");

  Camera cam;
  cam.width = m.width;
  cam.height = m.height;
  cam.ortho = ortho;
  cam.focal = fx;
  if (ortho) {
    cam.near = (p(2, 3) + 1) / p(2, 2);
    cam.far = (p(2, 3) - 1) / p(2, 2);
    cam.shift = {p(0, 3) * m.width / 2, -p(1, 3) * m.height / 2};
  } else {
    cam.near = p(2, 3) / (p(2, 2) - 1);
    cam.far = p(2, 3) / (p(2, 2) + 1);
    cam.shift = {-p(0, 2) * m.width / 2, p(1, 2) * m.height / 2};
  }
  require(std::isfinite(cam.near) && std::isfinite(cam.far) && cam.near > 0 && cam.near < cam.far,
            "projection clip range", "near " + std::to_string(cam.near) + ", far " + std::to_string(cam.far),
            "0 < near < far");
  const Eigen::Matrix3d r = m.view.topLeftCorner<3, 3>();
  cam.right = r.row(0).transpose();
  cam.up = r.row(1).transpose();
  cam.back = r.row(2).transpose();
  cam.eye = -r.transpose() * m.view.topRightCorner<3, 1>();
  cam.target = cam.eye - (cam.near + cam.far) / 2 * cam.back;
  cam.view = m.view.cast<float>();
  cam.projection = p.cast<float>();
  return cam;
}

CameraMatrices matrices_of(const Camera& camera) {
  return {camera.width, camera.height, camera.view.cast<double>(), camera.projection.cast<double>()};
}

CameraMatrices read_camera_matrices(const std::string& path) {
  const std::vector<unsigned char> bytes = read_file(path, "camera matrices", 1 << 20);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(bytes.begin(), bytes.end());
  } catch (const nlohmann::json::parse_error& e) {
    fail_input("camera matrices", path, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) fail_input("camera matrices", path, "expected a JSON object {width, height, view, projection}");
  for (const auto& [key, value] : j.items()) {
    if (key != "width" && key != "height" && key != "view" && key != "projection") {
      fail_input("camera matrices", path, "unknown key '" + key + "'; expected width, height, view, projection");
    }
  }
  CameraMatrices m;
  for (const char* key : {"width", "height"}) {
    if (!j.contains(key) || !j[key].is_number_integer()) fail_input("camera matrices", path, std::string("'") + key + "': expected an integer");
    (std::string(key) == "width" ? m.width : m.height) = j[key].get<int>();
  }
  for (const char* key : {"view", "projection"}) {
    Eigen::Matrix4d& out = std::string(key) == "view" ? m.view : m.projection;
    const auto bad = [&] { fail_input("camera matrices", path, std::string("'") + key + "': expected 4 rows of 4 finite numbers"); };
    if (!j.contains(key) || !j[key].is_array() || j[key].size() != 4) bad();
    for (int r = 0; r < 4; ++r) {
      const auto& row = j[key][r];
      if (!row.is_array() || row.size() != 4) bad();
      for (int c = 0; c < 4; ++c) {
        if (!row[c].is_number()) bad();
        out(r, c) = row[c].get<double>();
        if (!std::isfinite(out(r, c))) bad();
      }
    }
  }
  return m;
}

void write_camera_matrices(const std::string& path, const CameraMatrices& m) {
  // One matrix row a line, as written on paper; nlohmann writes each double's shortest exact decimal.
  const auto rows = [](const Eigen::Matrix4d& a) {
    std::string text = "[\n";
    for (int r = 0; r < 4; ++r) {
      text += "    [";
      for (int c = 0; c < 4; ++c) text += (c ? ", " : "") + nlohmann::json(a(r, c)).dump();
      text += r < 3 ? "],\n" : "]\n";
    }
    return text + "  ]";
  };
  write_file_atomic(path, "{\n  \"width\": " + std::to_string(m.width) + ",\n  \"height\": " + std::to_string(m.height) +
                              ",\n  \"view\": " + rows(m.view) + ",\n  \"projection\": " + rows(m.projection) + "\n}\n");
}

}  // namespace ss::render
