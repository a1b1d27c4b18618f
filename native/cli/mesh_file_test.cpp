#include "cli/mesh_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cstddef>
#include <string>
#include <vector>

#include "core/util/errors.h"
#include "testing/scratch_path.h"

namespace corrode::cli {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = scratch_path(name);
  std::ofstream(path) << text;
  return path;
}

TEST(CliMeshFile, ReadsObjAndSplitsQuads) {
  // A unit cube of six quads.
  const std::string path = write_temp("cube.obj",
                                      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                      "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const SurfaceMesh mesh = read_mesh_file(path);
  EXPECT_EQ(mesh.vertex_count(), 8u);
  EXPECT_EQ(mesh.triangle_count(), 12u);
  double volume = 0;
  for (const Triangle& t : mesh.triangles())
    volume += dot(mesh.position(t[0]), cross(mesh.position(t[1]), mesh.position(t[2]))) / 6;
  EXPECT_NEAR(volume, 1.0, 1e-12);
  std::filesystem::remove(path);
}

TEST(CliMeshFile, ReadsOffAndAsciiStl) {
  const std::string off = write_temp("tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(read_mesh_file(off).triangle_count(), 1u);
  std::filesystem::remove(off);
  const std::string stl = write_temp("tri.stl",
                                     "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                     "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  EXPECT_EQ(read_mesh_file(stl).triangle_count(), 1u);
  std::filesystem::remove(stl);
}

TEST(CliMeshFile, MissingUnreadableAndEmptyFilesAreInvalidInput) {
  EXPECT_THROW(read_mesh_file("/nonexistent/nothing.obj"), InvalidInput);
  const std::string garbage = write_temp("garbage.xyz", "not a mesh\n");
  EXPECT_THROW(read_mesh_file(garbage), InvalidInput);
  std::filesystem::remove(garbage);
  const std::string empty = write_temp("points.obj", "v 0 0 0\nv 1 0 0\n");
  EXPECT_THROW(read_mesh_file(empty), InvalidInput);
  std::filesystem::remove(empty);
  EXPECT_THROW(read_mesh_file(std::filesystem::temp_directory_path().string()), InvalidInput);
}

// UVs of corner k of triangle t.
float u_at(const UvMeshFile& m, std::size_t t, int k) { return m.uvs[6 * t + 2 * static_cast<std::size_t>(k)]; }
float v_at(const UvMeshFile& m, std::size_t t, int k) { return m.uvs[6 * t + 2 * static_cast<std::size_t>(k) + 1]; }

TEST(CliMeshFile, ReadsObjUvsPerCornerOfQuads) {
  // Two quads side by side; `vt` listed in another order than `v`, so a corner's UV is only
  // right when it is read through the face's own reference. UV = (x, y) / 2.
  const std::string path = write_temp("uv_quads.obj",
                                      "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n"
                                      "vt 1 0.5\nvt 0.5 0.5\nvt 0 0.5\nvt 1 0\nvt 0.5 0\nvt 0 0\n"
                                      "f 1/6 2/5 5/2 4/3\nf 2/5 3/4 6/1 5/2\n");
  const UvMeshFile m = read_uv_mesh_file(path);
  ASSERT_EQ(m.mesh.triangle_count(), 4u);
  ASSERT_EQ(m.uvs.size(), 4u * 6);
  for (std::size_t t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.mesh.position(m.mesh.triangle(t)[static_cast<std::size_t>(k)]);
      EXPECT_FLOAT_EQ(u_at(m, t, k), static_cast<float>(p.x / 2)) << t << " " << k;
      EXPECT_FLOAT_EQ(v_at(m, t, k), static_cast<float>(p.y / 2)) << t << " " << k;
    }
  // The geometry is what read_mesh_file gives.
  const SurfaceMesh plain = read_mesh_file(path);
  EXPECT_EQ(plain.triangles(), m.mesh.triangles());
  std::filesystem::remove(path);
}

TEST(CliMeshFile, ObjUvSeamsStayPerCorner) {
  // The shared edge x = 1 sits at u = 0.4 in the left island and u = 0.6 in the right one.
  const std::string path = write_temp("uv_seam.obj",
                                      "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n"
                                      "vt 0 0\nvt 0.4 0\nvt 0.4 1\nvt 0 1\nvt 0.6 0\nvt 1 0\nvt 1 1\nvt 0.6 1\n"
                                      "f 1/1 2/2 5/3 4/4\nf 2/5 3/6 6/7 5/8\n");
  const UvMeshFile m = read_uv_mesh_file(path);
  ASSERT_EQ(m.mesh.vertex_count(), 6u);  // one vertex per position: the seam is in the UVs only
  for (std::size_t t = 0; t < m.mesh.triangle_count(); ++t) {
    const bool right = t >= 2;
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.mesh.position(m.mesh.triangle(t)[static_cast<std::size_t>(k)]);
      const double u = right ? 0.6 + 0.4 * (p.x - 1) : 0.4 * p.x;
      EXPECT_FLOAT_EQ(u_at(m, t, k), static_cast<float>(u)) << t << " " << k;
      EXPECT_FLOAT_EQ(v_at(m, t, k), static_cast<float>(p.y)) << t << " " << k;
    }
  }
  std::filesystem::remove(path);
}

TEST(CliMeshFile, DetachedNonManifoldFacesKeepTheirObjUvs) {
  // Three triangles on the edge 1-2: OpenMesh detaches the third onto copies of its vertices.
  const std::string path = write_temp("uv_fin.obj",
                                      "v 0 0 0\nv 0 1 0\nv 1 0 0\nv -1 0 0\nv 0 0 1\n"
                                      "vt 0.1 0.1\nvt 0.1 0.9\nvt 0.5 0.1\nvt 0.3 0.2\nvt 0.7 0.7\n"
                                      "f 1/1 2/2 3/3\nf 2/2 1/1 4/4\nf 1/1 2/2 5/5\n");
  const UvMeshFile m = read_uv_mesh_file(path);
  ASSERT_EQ(m.mesh.triangle_count(), 3u);
  EXPECT_GT(m.mesh.vertex_count(), 5u);
  const std::vector<std::vector<float>> by_vertex = {{0.1f, 0.1f}, {0.1f, 0.9f}, {0.5f, 0.1f}, {0.3f, 0.2f}, {0.7f, 0.7f}};
  const std::vector<Vec3> file_positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 0, 1}};
  for (std::size_t t = 0; t < 3; ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.mesh.position(m.mesh.triangle(t)[static_cast<std::size_t>(k)]);
      std::size_t v = 0;
      while (v < 5 && length(file_positions[v] - p) > 0) ++v;
      ASSERT_LT(v, 5u);
      EXPECT_FLOAT_EQ(u_at(m, t, k), by_vertex[v][0]) << t << " " << k;
      EXPECT_FLOAT_EQ(v_at(m, t, k), by_vertex[v][1]) << t << " " << k;
    }
  std::filesystem::remove(path);
}

TEST(CliMeshFile, ReadsPerVertexPlyUvs) {
  const std::string path = write_temp("uv_vertex.ply",
                                      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                                      "property float y\nproperty float z\nproperty float u\nproperty float v\n"
                                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                      "0 0 0 0 0\n2 0 0 1 0\n2 2 0 1 1\n0 2 0 0 1\n4 0 1 2 3\n");
  const UvMeshFile m = read_uv_mesh_file(path);
  ASSERT_EQ(m.mesh.triangle_count(), 2u);
  for (std::size_t t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.mesh.position(m.mesh.triangle(t)[static_cast<std::size_t>(k)]);
      EXPECT_FLOAT_EQ(u_at(m, t, k), static_cast<float>(p.x / 2));
      EXPECT_FLOAT_EQ(v_at(m, t, k), static_cast<float>(p.y / 2));
    }
  std::filesystem::remove(path);
}

TEST(CliMeshFile, MeshesWithoutUvsAreRefusedClearly) {
  const auto refused = [](const std::string& path) {
    try {
      read_uv_mesh_file(path);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string plain = write_temp("no_uv.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  // `vt` lines the faces never reference leave every UV at zero: no layout either.
  const std::string unreferenced = write_temp("unreferenced_uv.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                                      "vt 0 0\nvt 1 0\nvt 0 1\nf 1 2 3\n");
  const std::string stl = write_temp("no_uv.stl",
                                     "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                     "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  for (const std::string& path : {plain, unreferenced, stl}) {
    const std::string message = refused(path);
    EXPECT_NE(message.find("the mesh has no UV coordinates: unwrap it and export with UVs"), std::string::npos)
        << path << ": " << message;
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_EQ(read_mesh_file(path).triangle_count(), 1u);  // still fine without UVs
    std::filesystem::remove(path);
  }
  EXPECT_THROW(read_uv_mesh_file("/nonexistent/nothing.obj"), InvalidInput);
}

}  // namespace
}  // namespace corrode::cli
