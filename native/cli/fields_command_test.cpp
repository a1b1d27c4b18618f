#include "cli/fields_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cli/ply_writer.h"
#include "core/mesh/shape_generators.h"
#include "core/util/errors.h"
#include "testing/scratch_path.h"

namespace corrode::cli {
namespace {

std::string temp_path(const std::string& name) {
  return scratch_path(name);
}

std::string slurp(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

TEST(CliFields, WritesEveryFieldAndAReport) {
  const SurfaceMesh mesh = shapes::torus(2.0, 0.5, 24, 8);
  FieldsCommand command;
  command.input = temp_path("fields_in.ply");
  command.output = temp_path("fields_out.ply");
  command.json = temp_path("fields_report.json");
  write_ply(command.input, mesh.positions(), mesh.triangles(), {});
  command.settings.currents.push_back({{1, 0, 0}, 1.0, 15});
  command.settings.currents.push_back({{0, 0, -1}, 0.5, 5});
  command.settings.seed = 9;
  command.threads = 1;
  run_fields(command, nullptr);

  const std::string ply = slurp(command.output);
  const std::string header = ply.substr(0, ply.find("end_header"));
  for (const char* name : {"curvature_max", "curvature_gaussian", "curvature_mean", "accessibility",
                           "orientation", "current_1", "current_2", "salt"})
    EXPECT_NE(header.find(std::string("property float ") + name + "\n"), std::string::npos) << name;
  EXPECT_EQ(header.find("current_3"), std::string::npos);
  EXPECT_NE(header.find("element vertex 192\n"), std::string::npos);

  const std::string report = slurp(*command.json);
  for (const char* key : {"\"input\": \"" , "\"vertices\": 192", "\"triangles\": 384", "\"settings\"",
                          "\"salt_scale\"", "\"max_accessibility\"", "\"seed\": 9", "\"threads\": 1",
                          "\"share_rays\": true", "\"curvature_max\": {", "\"current_2\": {", "\"min\"", "\"mean\"",
                          "\"timings_seconds\"", "\"total\""})
    EXPECT_NE(report.find(key), std::string::npos) << key;
  for (const auto& path : {command.input, command.output, *command.json}) std::filesystem::remove(path);
}

TEST(CliFields, MissingInputIsInvalidInput) {
  FieldsCommand command;
  command.input = temp_path("does_not_exist.obj");
  command.output = temp_path("never_written.ply");
  EXPECT_THROW(run_fields(command, nullptr), InvalidInput);
  EXPECT_FALSE(std::filesystem::exists(command.output));
}

}  // namespace
}  // namespace corrode::cli
