#include "cli/ply_writer.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "cli/mesh_file.h"
#include "core/mesh/shape_generators.h"
#include "core/util/errors.h"
#include "testing/scratch_path.h"

namespace corrode::cli {
namespace {

std::string temp_path(const std::string& name) {
  return scratch_path(name);
}

// Splits a PLY file into its header lines and the binary body.
void read_ply(const std::string& path, std::vector<std::string>& header, std::string& body) {
  std::ifstream file(path, std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::string end = "end_header\n";
  const std::size_t stop = all.find(end);
  ASSERT_NE(stop, std::string::npos);
  std::istringstream lines(all.substr(0, stop));
  for (std::string line; std::getline(lines, line);) header.push_back(line);
  body = all.substr(stop + end.size());
}

template <class T>
T at(const std::string& body, std::size_t offset) {
  T value;
  std::memcpy(&value, body.data() + offset, sizeof(T));
  return value;
}

TEST(CliPlyWriter, HeaderAndBodyRoundTrip) {
  const SurfaceMesh mesh = shapes::icosphere(2.0, 1);
  const std::size_t n = mesh.vertex_count();
  std::vector<float> a(n), b(n);
  for (std::size_t v = 0; v < n; ++v) {
    a[v] = static_cast<float>(v) * 0.5f;
    b[v] = -static_cast<float>(v);
  }
  const std::string path = temp_path("roundtrip.ply");
  write_ply(path, mesh.positions(), mesh.triangles(), {{"curvature_max", a}, {"salt", b}});

  std::vector<std::string> header;
  std::string body;
  read_ply(path, header, body);
  const std::vector<std::string> expected = {"ply",
                                             "format binary_little_endian 1.0",
                                             "comment written by corrode",
                                             "element vertex " + std::to_string(n),
                                             "property float x",
                                             "property float y",
                                             "property float z",
                                             "property float curvature_max",
                                             "property float salt",
                                             "element face " + std::to_string(mesh.triangle_count()),
                                             "property list uchar int vertex_indices"};
  EXPECT_EQ(header, expected);
  const std::size_t stride = 5 * sizeof(float);
  ASSERT_EQ(body.size(), n * stride + mesh.triangle_count() * (1 + 3 * sizeof(std::int32_t)));
  for (std::size_t v = 0; v < n; ++v) {
    EXPECT_EQ(at<float>(body, v * stride + 0), static_cast<float>(mesh.position(v).x));
    EXPECT_EQ(at<float>(body, v * stride + 8), static_cast<float>(mesh.position(v).z));
    EXPECT_EQ(at<float>(body, v * stride + 12), a[v]);
    EXPECT_EQ(at<float>(body, v * stride + 16), b[v]);
  }
  const std::size_t faces = n * stride;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::size_t o = faces + t * 13;
    ASSERT_EQ(at<std::uint8_t>(body, o), 3);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(at<std::int32_t>(body, o + 1 + 4 * static_cast<std::size_t>(k)),
                static_cast<std::int32_t>(mesh.triangle(t)[k]));
  }

  // OpenMesh reads the geometry back unchanged.
  const SurfaceMesh back = read_mesh_file(path);
  ASSERT_EQ(back.vertex_count(), n);
  ASSERT_EQ(back.triangle_count(), mesh.triangle_count());
  for (std::size_t v = 0; v < n; ++v) EXPECT_NEAR(back.position(v).y, mesh.position(v).y, 1e-6);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    // Same triangle up to rotation of its corners.
    const Triangle& p = mesh.triangle(t);
    const Triangle& q = back.triangle(t);
    const int r = q[0] == p[0] ? 0 : (q[1] == p[0] ? 2 : 1);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(q[(k + 3 - r) % 3], p[k]);
  }
  std::filesystem::remove(path);
}

TEST(CliPlyWriter, NoPropertiesIsPlainGeometry) {
  const SurfaceMesh mesh = shapes::plane(1.0, 2);
  const std::string path = temp_path("plain.ply");
  write_ply(path, mesh.positions(), mesh.triangles(), {});
  std::vector<std::string> header;
  std::string body;
  read_ply(path, header, body);
  EXPECT_EQ(body.size(), 9 * 12 + 8 * 13u);
  std::filesystem::remove(path);
}

TEST(CliPlyWriter, RejectsBadColumnsAndUnwritablePaths) {
  const SurfaceMesh mesh = shapes::plane(1.0, 1);
  const std::vector<float> four(4, 0.0f), three(3, 0.0f);
  const std::string path = temp_path("bad.ply");
  EXPECT_THROW(write_ply(path, mesh.positions(), mesh.triangles(), {{"short", three}}), InvalidInput);
  EXPECT_THROW(write_ply(path, mesh.positions(), mesh.triangles(), {{"x", four}}), InvalidInput);
  EXPECT_THROW(write_ply(path, mesh.positions(), mesh.triangles(), {{"has space", four}}), InvalidInput);
  EXPECT_THROW(write_ply(path, mesh.positions(), mesh.triangles(), {{"a", four}, {"a", four}}),
               InvalidInput);
  EXPECT_THROW(write_ply("/nonexistent-dir/out.ply", mesh.positions(), mesh.triangles(), {}),
               std::runtime_error);
}

}  // namespace
}  // namespace corrode::cli
