#include "cli/mesh_file_check.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "cli/mesh_file.h"
#include "core/util/errors.h"
#include "testing/scratch_path.h"

namespace corrode::cli {
namespace {

std::string write_temp(const std::string& name, const std::string& bytes) {
  const std::string path = scratch_path(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// The InvalidInput message read_mesh_file and read_uv_mesh_file give for `bytes` in a file
// called `name`; empty when read_mesh_file reads it.
std::string refusal(const std::string& name, const std::string& bytes) {
  const std::string path = write_temp(name, bytes);
  std::string message;
  try {
    read_mesh_file(path);
  } catch (const InvalidInput& e) {
    message = e.what();
  }
  if (!message.empty()) {
    EXPECT_NE(message.find(path), std::string::npos) << "the message names the file: " << message;
    EXPECT_THROW(read_uv_mesh_file(path), InvalidInput) << name;
  }
  std::filesystem::remove(path);
  return message;
}

// Refused with a message holding `expected`.
void expect_refused(const std::string& name, const std::string& bytes, const std::string& expected) {
  const std::string message = refusal(name, bytes);
  EXPECT_NE(message.find(expected), std::string::npos) << name << ": \"" << message << "\" lacks \"" << expected << "\"";
}

std::size_t triangles_read(const std::string& name, const std::string& bytes) {
  const std::string path = write_temp(name, bytes);
  const std::size_t n = read_mesh_file(path).triangle_count();
  std::filesystem::remove(path);
  return n;
}

// The inputs that crashed, asserted or looped in OpenMesh 9's readers (found by
// tests/fuzz/fuzz_mesh_file.cpp).
TEST(MeshFileCheck, FuzzRegressionsAreRefused) {
  expect_refused("face_without_vertex_index.obj", "f /4", "line 1: face has 1 corner; it needs at least 3");
  const char stray_head[] = "v -0.5}-05v\nvt 0.0 0.\nvt 0.0 -0.5\nv\0";
  const std::string stray = std::string(stray_head, sizeof stray_head - 1) + "0\nf  2/2\n -0.5\nv 5 05 .";
  expect_refused("stray_characters.obj", stray, "line 1: vertex line holds 1 number;");
  const std::string segv = "ply\nformat binary_little_endian 1.v0.5eme 4\nproperty _indices\nend_header\n" + std::string(10, '\0');
  expect_refused("binary_reader_segv.ply", segv, "line 2: the second line must be 'format ascii 1.0'");
  const std::string unknown = "ply\nfat binary_little_endian\nprtyf\nend_header" + std::string(4, '\0');
  expect_refused("unknown_header_line.ply", unknown, "the second line must be 'format ascii 1.0'");
}

TEST(MeshFileCheck, UnknownExtensionsAndMissingFilesAreRefused) {
  expect_refused("mesh.xyz", "v 0 0 0\n", "not a mesh file Corrode reads");
  EXPECT_THROW(check_mesh_file("/nonexistent/nothing.obj"), InvalidInput);
}

// ---- OBJ ----

const std::string kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(MeshFileCheckObj, ValidFilesStillRead) {
  EXPECT_EQ(triangles_read("ok.obj", "# Blender\nmtllib none.mtl\no Tri\n" + kTriangleObj +
                                         "vn 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1 0\ns off\nusemtl Steel\n"
                                         "g part\nf 1/1/1 2/2/1 3/3/1\nl 1 2\n\n   \r\n"),
            1u);
  EXPECT_EQ(triangles_read("relative.obj", kTriangleObj + "v 1 1 0\nf -4 -3 -1 -2\n"), 2u);
  EXPECT_EQ(triangles_read("normals.obj", kTriangleObj + "vn 0 0 1\nf 1//1 2//1 3//1\r\n"), 1u);
  EXPECT_EQ(triangles_read("colours.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nvc 1 1 1\nf 1 2 3\n"), 1u);
  EXPECT_EQ(triangles_read("signs.obj", "v +0 -0 .0\nv 1. 0e0 0\nv 0 1E+0 -0.0e-5\nf +1 2 3\n"), 1u);
}

TEST(MeshFileCheckObj, EveryLineIsAKnownKeyword) {
  expect_refused("keyword.obj", kTriangleObj + "vx 1 2 3\nf 1 2 3\n", "line 4: unknown OBJ keyword 'vx'");
  expect_refused("case.obj", "V 0 0 0\n", "unknown OBJ keyword 'V'");
  expect_refused("formfeed.obj", kTriangleObj + "\fv 1 1 1\nf 1 2 3\n", "line 4: starts with a form feed");
}

TEST(MeshFileCheckObj, NumbersAreWellFormedAndCounted) {
  expect_refused("short_v.obj", "v 0 0\n", "line 1: vertex line holds 2 numbers");
  expect_refused("long_v.obj", "v 0 0 0 1 2\n", "vertex line holds 5 numbers");
  expect_refused("vt.obj", kTriangleObj + "vt 0.5\n", "texture coordinate line holds 1 number;");
  expect_refused("vn.obj", kTriangleObj + "vn 0 1\n", "normal line holds 2 numbers");
  expect_refused("garbage.obj", "v 0 0 0x1\n", "'0x1' is not a finite decimal number");
  expect_refused("nan.obj", "v 0 nan 0\n", "'nan' is not a finite decimal number");
  expect_refused("huge.obj", "v 0 1e39 0\n", "'1e39' is not a finite decimal number");
  expect_refused("comma.obj", "v 0,5 0 0\n", "'0,5'");
  expect_refused("inline_comment.obj", "v 0 0 0 # origin\n", "vertex line holds 5 numbers");
}

TEST(MeshFileCheckObj, FaceIndicesExistAboveTheFace) {
  expect_refused("two_corners.obj", kTriangleObj + "f 1 2\n", "line 4: face has 2 corners; it needs at least 3");
  expect_refused("zero.obj", kTriangleObj + "f 0 1 2\n", "vertex index 0 (OBJ counts from 1)");
  expect_refused("forward.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n",
                 "line 3: corner '3' refers to vertex 3, but only 2 vertices are declared above it");
  expect_refused("back.obj", kTriangleObj + "f -1 -2 -4\n", "corner '-4' refers to vertex -4, but only 3");
  expect_refused("texcoord.obj", kTriangleObj + "vt 0 0\nf 1/1 2/1 3/2\n",
                 "corner '3/2' refers to texture coordinate 2, but only 1 texture coordinate is declared");
  expect_refused("normal.obj", kTriangleObj + "f 1//1 2//1 3//1\n", "refers to normal 1, but only 0 normals");
  expect_refused("mixed.obj", kTriangleObj + "vt 0 0\nf 1/1 2 3/1\n", "face mixes corner forms ('1/1' and '2')");
  expect_refused("no_vertex.obj", kTriangleObj + "vt 0 0\nf /1 2/1 3/1\n", "corner '/1' has no vertex index");
  expect_refused("parts.obj", kTriangleObj + "f 1/1/1/1 2 3\n", "has more than three parts");
  expect_refused("trailing_slash.obj", kTriangleObj + "vt 0 0\nf 1/ 2/ 3/\n", "corner '1/' ends in '/'");
  expect_refused("word.obj", kTriangleObj + "f 1 2 three\n", "'three' is not a vertex index");
  expect_refused("overflow.obj", kTriangleObj + "f 1 2 99999999999999999999\n", "is not a vertex index");
  expect_refused("line.obj", kTriangleObj + "l 1\nf 1 2 3\n", "line has 1 corner; it needs at least 2");
  expect_refused("point.obj", kTriangleObj + "p 4\nf 1 2 3\n", "corner '4' refers to vertex 4");
}

TEST(MeshFileCheckObj, MaterialLibraryIsARegularFileOrNone) {
  const std::filesystem::path folder = scratch_path("mtl_folder");
  const std::string library = folder.filename().string();  // beside the OBJ, in the same folder
  std::filesystem::create_directories(folder);
  expect_refused("mtl.obj", "mtllib " + library + "\n" + kTriangleObj + "f 1 2 3\n",
                 "mtllib '" + library + "' is not a regular file");
  std::filesystem::remove(folder);
  expect_refused("mtl_kernel.obj", "mtllib ../../../../../../../proc/self/status\n" + kTriangleObj + "f 1 2 3\n",
                 "is not a regular file");
  EXPECT_EQ(triangles_read("mtl_missing.obj", "mtllib no such file.mtl\n" + kTriangleObj + "f 1 2 3\n"), 1u);
}

// ---- PLY ----

std::string ply_header(const std::string& format, const std::string& elements) {
  return "ply\nformat " + format + " 1.0\n" + elements + "end_header\n";
}

const std::string kPlyElements =
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\n";
const std::string kPlyAsciiData = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

// Little-endian bytes of a value.
template <class T>
std::string le(T value) {
  std::string out(sizeof value, '\0');
  std::memcpy(out.data(), &value, sizeof value);
  return out;
}

template <class T>
std::string be(T value) {
  std::string out = le(value);
  return std::string(out.rbegin(), out.rend());
}

std::string binary_triangle(bool big_endian) {
  std::string data;
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (const float f : p) data += big_endian ? be(f) : le(f);
  data += '\3';
  for (const std::int32_t i : {0, 1, 2}) data += big_endian ? be(i) : le(i);
  return data;
}

TEST(MeshFileCheckPly, ValidFilesStillRead) {
  EXPECT_EQ(triangles_read("ascii.ply", ply_header("ascii", "comment hi\nobj_info made by hand\n" + kPlyElements) +
                                            kPlyAsciiData),
            1u);
  EXPECT_EQ(triangles_read("little.ply", ply_header("binary_little_endian", kPlyElements) + binary_triangle(false)), 1u);
  EXPECT_EQ(triangles_read("big.ply", ply_header("binary_big_endian", kPlyElements) + binary_triangle(true)), 1u);
  // CRLF header, colours, a custom vertex value and an element OpenMesh skips.
  std::string crlf = "ply\r\nformat binary_little_endian 1.0\r\ncomment crlf\r\nelement vertex 3\r\nproperty float x\r\n"
                     "property float y\r\nproperty float z\r\nproperty uchar red\r\nproperty double quality\r\n"
                     "element flag 1\r\nproperty short value\r\n"
                     "element face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n";
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (int v = 0; v < 3; ++v) crlf += le(p[3 * v]) + le(p[3 * v + 1]) + le(p[3 * v + 2]) + '\7' + le(0.5);
  crlf += le(std::int16_t{-1}) + '\3' + le(0) + le(1) + le(2);
  EXPECT_EQ(triangles_read("crlf.ply", crlf), 1u);
}

TEST(MeshFileCheckPly, HeaderIsWellFormed) {
  expect_refused("cut.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "ends without an 'end_header' line");
  expect_refused("magic.ply", "plyx\n", "line 1: not a PLY file");
  expect_refused("format.ply", ply_header("binary", kPlyElements), "unknown PLY format 'binary'");
  expect_refused("version.ply", "ply\nformat ascii 2.0\nend_header\n", "PLY version '2.0'");
  expect_refused("keyword.ply", ply_header("ascii", "elements vertex 3\n"), "header line 3: unknown PLY header line 'elements'");
  expect_refused("orphan.ply", ply_header("ascii", "property float x\n"), "a property before any element");
  expect_refused("type.ply", ply_header("ascii", "element vertex 1\nproperty real x\n"), "unknown property type 'real'");
  expect_refused("reversed.ply", ply_header("ascii", "element vertex 1\nproperty x float\n"), "unknown property type 'x'");
  expect_refused("count.ply", ply_header("ascii", "element vertex -3\n"), "element count '-3'");
  expect_refused("blank.ply", "ply\nformat ascii 1.0\n\nend_header\n", "blank line in the header");
  expect_refused("obj_info.ply", ply_header("ascii", "obj_info element face 3\n" + kPlyElements),
                 "obj_info text holds the header keyword 'element'");
  expect_refused("list_type.ply", ply_header("ascii", "element vertex 1\nproperty float x\nelement face 1\n"
                                                      "property list uint int vertex_indices\n"),
                 "list count type 'uint'");
  expect_refused("twice.ply", ply_header("ascii", "element vertex 1\nproperty float x\nproperty float x\n"),
                 "a second property 'x'");
}

TEST(MeshFileCheckPly, ElementsAreOnesOpenMeshReads) {
  expect_refused("no_vertex.ply", ply_header("ascii", "element face 0\nproperty list uchar int vertex_indices\n"),
                 "no vertex element");
  expect_refused("no_z.ply", ply_header("ascii", "element vertex 0\nproperty float x\nproperty float y\n"),
                 "the vertex element has no 'z' property");
  expect_refused("face_first.ply", ply_header("ascii", "element face 0\nproperty list uchar int vertex_indices\n"
                                                       "element vertex 0\nproperty float x\n"),
                 "the face element comes before the vertex element");
  expect_refused("vertex_list.ply", ply_header("ascii", "element vertex 0\nproperty float x\nproperty float y\n"
                                                        "property float z\nproperty list uchar float extra\n"),
                 "OpenMesh 9 reads lists only as the face's vertex_indices");
  expect_refused("int_x.ply", ply_header("binary_little_endian", "element vertex 0\nproperty int x\n"),
                 "must be float or double in a binary PLY");
  expect_refused("double_red.ply", ply_header("ascii", kPlyElements + "property double red\n"), "double colour");
  expect_refused("empty_element.ply", ply_header("ascii", kPlyElements + "element nothing 5\n"),
                 "element 'nothing' has no properties");
}

TEST(MeshFileCheckPly, AsciiDataMatchesTheHeader) {
  const std::string header = ply_header("ascii", kPlyElements);
  expect_refused("short.ply", header + "0 0 0\n1 0 0\n", "vertex 2: the file ends inside it");
  expect_refused("short_face.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "face 0");
  expect_refused("extra.ply", header + kPlyAsciiData + "7\n", "values after the last element");
  expect_refused("index.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
                 "face 0 (line 13): refers to vertex 3, but the file declares 3 vertices");
  expect_refused("negative.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", "refers to vertex -1");
  expect_refused("two.ply", header + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "has 2 vertices; a face needs at least 3");
  expect_refused("count_type.ply", header + "0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n", "count '300' is not a count");
  expect_refused("number.ply", header + "0 0 zero\n1 0 0\n0 1 0\n3 0 1 2\n", "z value 'zero'");
}

TEST(MeshFileCheckPly, BinaryDataMatchesTheHeader) {
  const std::string header = ply_header("binary_little_endian", kPlyElements);
  const std::string data = binary_triangle(false);
  expect_refused("cut_data.ply", header + data.substr(0, data.size() - 2), "face 0: the file ends inside it");
  expect_refused("trailing.ply", header + data + "\n", "1 bytes follow the last element");
  std::string big_list = data.substr(0, 36) + '\xff';
  expect_refused("list_count.ply", header + big_list, "face 0: the file ends inside it");
  std::string out_of_range = data.substr(0, 37) + le(0) + le(1) + le(7);
  expect_refused("index.ply", header + out_of_range, "face 0: refers to vertex 7, but the file declares 3 vertices");
  std::string negative = data.substr(0, 37) + le(0) + le(-1) + le(2);
  expect_refused("negative.ply", header + negative, "refers to vertex -1");
  std::string nan_vertex = data;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  nan_vertex.replace(4, 4, le(nan));
  expect_refused("nan.ply", header + nan_vertex, "vertex 0: y is not a finite float");
}

TEST(MeshFileCheckPly, BinaryHeaderEndsWhereOpenMeshLooks) {
  const std::string data = binary_triangle(false);
  expect_refused("comment_last.ply", ply_header("binary_little_endian", kPlyElements + "comment late\n") + data,
                 "must not be a comment");
  expect_refused("trailing_blank.ply",
                 "ply\nformat binary_little_endian 1.0\n" + kPlyElements.substr(0, kPlyElements.size() - 1) +
                     " \nend_header\n" + data,
                 "trailing blanks before end_header");
  expect_refused("mixed_endings.ply",
                 "ply\nformat binary_little_endian 1.0\n" + kPlyElements + "end_header\r\n" + data,
                 "ending its line like the line before it");
}

// ---- OFF ----

const std::string kTriangleOff = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

TEST(MeshFileCheckOff, ValidFilesStillRead) {
  EXPECT_EQ(triangles_read("ok.off", kTriangleOff), 1u);
  EXPECT_EQ(triangles_read("blank_lines.off", "OFF\r\n\n3 1 3\n\n0 0 0\n1 0 0\n0 1 0\n\n3 0 1 2\n\n"), 1u);
  EXPECT_EQ(triangles_read("normals.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n"), 1u);
  EXPECT_EQ(triangles_read("colours.off", "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0\n0 1 0 0.5 0.5 0.5\n3 0 1 2 1 0 0\n"),
            1u);
}

TEST(MeshFileCheckOff, CountsAndIndicesHold) {
  expect_refused("header.off", "OFF 3 1 0\n", "line 1: not an OFF file");
  expect_refused("binary.off", "OFF BINARY\n", "binary OFF is not read");
  expect_refused("counts.off", "OFF\n3 1\n", "line 2: the counts line must be 'vertices faces edges'");
  expect_refused("many_faces.off", "OFF\n3 4000000000 0\n", "count '4000000000'");
  expect_refused("missing_faces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "face 1: the file ends before it");
  expect_refused("missing_vertices.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "vertex 3 has 4 numbers");
  expect_refused("short_vertex.off", "OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "line 3: vertex 0 has too few numbers");
  expect_refused("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
                 "line 6: face 0 refers to vertex 3, but the file has 3 vertices");
  expect_refused("two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "a face starts with its vertex count, at least 3");
  expect_refused("announced.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", "announces 4 vertices but lists 3");
  expect_refused("extra_face_values.off", kTriangleOff.substr(0, kTriangleOff.size() - 1) + " 7\n",
                 "1 values after its indices (only a COFF face has a colour)");
  expect_refused("comment.off", "OFF\n# made by hand\n3 1 0\n", "line 2: comment line");
  expect_refused("after.off", kTriangleOff + "3 0 1 2\n", "line 7: more lines than the counts line announces");
  expect_refused("tabs.off", "COFF\n3 1 0\n0 0 0 1\t0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "by single spaces");
}

// ---- STL ----

const std::string kAsciiStl =
    "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";

std::string binary_stl(float first_x) {
  std::string stl(80, ' ');
  stl += le(std::uint32_t{1});
  const float v[12] = {0, 0, 1, first_x, 0, 0, 1, 0, 0, 0, 1, 0};
  for (const float f : v) stl += le(f);
  return stl + std::string(2, '\0');
}

TEST(MeshFileCheckStl, ValidFilesStillRead) {
  EXPECT_EQ(triangles_read("ascii.stl", kAsciiStl), 1u);
  EXPECT_EQ(triangles_read("upper.stl", "SOLID T\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\n"
                                        "VERTEX 0 1 0\nENDLOOP\nENDFACET\nENDSOLID\n"),
            1u);
  EXPECT_EQ(triangles_read("binary.stl", binary_stl(0)), 1u);
  EXPECT_EQ(triangles_read("binary.stlb", binary_stl(0)), 1u);
  EXPECT_EQ(triangles_read("forced.stla", kAsciiStl), 1u);
}

TEST(MeshFileCheckStl, BinaryIsSizedAndFinite) {
  expect_refused("nan.stl", binary_stl(std::numeric_limits<float>::infinity()), "triangle 0: vertex 0 is not finite");
  expect_refused("short.stlb", binary_stl(0).substr(0, 100), "binary STL: 100 bytes, not 84 + 50 per triangle of the 1");
}

TEST(MeshFileCheckStl, AsciiFollowsTheGrammar) {
  expect_refused("empty.stl", "", "empty STL file");
  expect_refused("not_solid.stl", "facet normal 0 0 1\n", "line 1: expected 'solid <name>'");
  expect_refused("outer_name.stl", "solid outer_shell\n" + kAsciiStl.substr(8), "must not hold 'outer'");
  std::string two = kAsciiStl;
  two.erase(two.find("vertex 0 1 0\n"), 13);
  expect_refused("two_vertices.stl", two, "line 6: expected 'vertex <x> <y> <z>'");
  std::string blank = kAsciiStl;
  blank.insert(blank.find("vertex 0 0 0"), "\n");
  expect_refused("blank_in_loop.stl", blank, "line 4: expected 'vertex");
  expect_refused("no_endsolid.stl", kAsciiStl.substr(0, kAsciiStl.find("endsolid")), "no 'endsolid' line");
  std::string mixed = kAsciiStl;
  mixed.replace(mixed.find("outer"), 5, "Outer");
  expect_refused("mixed_case.stl", mixed, "line 3: expected 'outer loop'");
  std::string bad_number = kAsciiStl;
  bad_number.replace(bad_number.find("vertex 1 0 0"), 12, "vertex 1 0 -");
  expect_refused("number.stl", bad_number, "vertex value '-' is not a finite decimal number");
}

}  // namespace
}  // namespace corrode::cli
