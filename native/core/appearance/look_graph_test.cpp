#include "core/appearance/look_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/appearance/rust_look.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

// A definition in the node_builder format around `nodes` and `links` (JSON text).
std::string definition(const std::string& inputs, const std::string& outputs, const std::string& nodes,
                       const std::string& links) {
  return R"({"name": "Test", "inputs": [)" + inputs + R"(], "outputs": [)" + outputs +
         R"(], "nodes": [{"id": "in", "type": "NodeGroupInput"}, {"id": "out", "type": "NodeGroupOutput"})" +
         (nodes.empty() ? "" : ", " + nodes) + R"(], "links": [)" + links + "]}";
}

const std::string kPositionAndA =
    R"({"name": "Position", "type": "NodeSocketVector", "default": [0, 0, 0]},
       {"name": "A", "type": "NodeSocketFloat", "default": 0.25})";

// out = clamp(2 A + noise(P; scale 3, detail 2, roughness 0.5) - 0.5)
std::string noise_graph() {
  return definition(kPositionAndA, R"({"name": "Out", "type": "NodeSocketFloat"})",
                    R"({"id": "noise", "type": "ShaderNodeTexNoise", "properties": {"noise_dimensions": "3D"},
                        "inputs": {"Scale": 3.0, "Detail": 2.0, "Roughness": 0.5, "Distortion": 0.0}},
                       {"id": "madd", "type": "ShaderNodeMath", "properties": {"operation": "MULTIPLY_ADD"},
                        "inputs": {"Value_001": 2.0}},
                       {"id": "sum", "type": "ShaderNodeMath", "properties": {"operation": "SUBTRACT", "use_clamp": true},
                        "inputs": {"Value_001": 0.5}})",
                    R"({"from": "in", "output": "Position", "to": "noise", "input": "Vector"},
                       {"from": "in", "output": "A", "to": "madd", "input": "Value"},
                       {"from": "noise", "output": "Fac", "to": "madd", "input": "Value_002"},
                       {"from": "madd", "output": "Value", "to": "sum", "input": "Value"},
                       {"from": "sum", "output": "Value", "to": "out", "input": "Out"})");
}

TEST(LookGraph, EvaluatesMathAndNoiseAsTheNodesDo) {
  const LookGraph graph(noise_graph());
  EXPECT_EQ(graph.name(), "Test");
  ASSERT_EQ(graph.inputs().size(), 2u);
  EXPECT_EQ(graph.input("A"), 1u);
  EXPECT_EQ(graph.operation_count(), 3u);
  const std::size_t n = 700;  // more than one chunk
  std::vector<float> x(n), y(n), z(n), a(n), out(n, -1.f);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 0.01f * static_cast<float>(i);
    y[i] = 0.3f;
    z[i] = -0.2f + 0.001f * static_cast<float>(i);
    a[i] = 0.002f * static_cast<float>(i) - 0.5f;
  }
  LookEvaluator evaluator(graph);
  evaluator.set_varying(graph.input("Position"), x.data(), y.data(), z.data());
  evaluator.set_varying(graph.input("A"), a.data());
  evaluator.bind_output(graph.output("Out"), out.data());
  evaluator.run(n);
  NoiseTextureSettings s;
  s.scale = 3;
  s.detail = 2;
  s.roughness = 0.5;
  for (std::size_t i = 0; i < n; ++i) {
    const float fac = static_cast<float>(noise_texture_fac({x[i], y[i], z[i]}, s));
    const float expected = std::clamp(a[i] * 2.0f + fac - 0.5f, 0.0f, 1.0f);
    ASSERT_NEAR(out[i], expected, 1e-6f) << i;
  }
}

TEST(LookGraph, UniformInputsGiveTheSameValuesAsVaryingOnes) {
  const LookGraph graph(noise_graph());
  const std::size_t n = 300;
  std::vector<float> x(n), y(n, 0.1f), z(n, 0.2f), a(n, 0.3f), varying(n), uniform(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 0.05f * static_cast<float>(i);
  LookEvaluator one(graph), other(graph);
  one.set_varying(0, x.data(), y.data(), z.data());
  one.set_varying(1, a.data());
  one.bind_output(0, varying.data());
  one.run(n);
  other.set_varying(0, x.data(), y.data(), z.data());
  other.set_uniform(1, 0.3f);
  other.bind_output(0, uniform.data());
  other.run(n);
  EXPECT_EQ(varying, uniform);
  // Unset, the input takes its interface default.
  LookEvaluator defaults(graph);
  std::vector<float> d(n);
  defaults.set_varying(0, x.data(), y.data(), z.data());
  defaults.bind_output(0, d.data());
  defaults.run(n);
  one.set_uniform(1, 0.25f);
  one.run(n);
  EXPECT_EQ(d, varying);
}

TEST(LookGraph, ConvertsAtLinksAsBlenderDoes) {
  // A float into a vector input repeats it; a vector into a float is its components' mean.
  const std::string d = definition(
      R"({"name": "F", "type": "NodeSocketFloat", "default": 0}, {"name": "V", "type": "NodeSocketVector", "default": [0, 0, 0]})",
      R"({"name": "Mean", "type": "NodeSocketFloat"}, {"name": "Sum", "type": "NodeSocketVector"})",
      R"({"id": "add", "type": "ShaderNodeVectorMath", "properties": {"operation": "ADD"}},
         {"id": "sep", "type": "ShaderNodeSeparateXYZ"},
         {"id": "comb", "type": "ShaderNodeCombineXYZ", "inputs": {"X": 1.0, "Z": 3.0}})",
      R"({"from": "in", "output": "F", "to": "add", "input": "Vector"},
         {"from": "in", "output": "V", "to": "add", "input": "Vector_001"},
         {"from": "add", "output": "Vector", "to": "out", "input": "Mean"},
         {"from": "add", "output": "Vector", "to": "sep", "input": "Vector"},
         {"from": "sep", "output": "Y", "to": "comb", "input": "Y"},
         {"from": "comb", "output": "Vector", "to": "out", "input": "Sum"})");
  const LookGraph graph(d);
  std::vector<float> f = {1, 2}, vx = {0, 10}, vy = {3, 20}, vz = {6, 30};
  std::vector<float> mean(2), sx(2), sy(2), sz(2);
  LookEvaluator e(graph);
  e.set_varying(0, f.data());
  e.set_varying(1, vx.data(), vy.data(), vz.data());
  e.bind_output(0, mean.data());
  e.bind_output(1, sx.data(), sy.data(), sz.data());
  e.run(2);
  EXPECT_FLOAT_EQ(mean[0], (1 + 4 + 7) / 3.0f);
  EXPECT_FLOAT_EQ(mean[1], (12 + 22 + 32) / 3.0f);
  EXPECT_EQ(sx, (std::vector<float>{1, 1}));
  EXPECT_EQ(sy, (std::vector<float>{4, 22}));
  EXPECT_EQ(sz, (std::vector<float>{3, 3}));
}

TEST(LookGraph, MapRangeAndSafeMathFollowCycles) {
  const std::string d = definition(
      R"({"name": "X", "type": "NodeSocketFloat", "default": 0})",
      R"({"name": "Linear", "type": "NodeSocketFloat"}, {"name": "Smooth", "type": "NodeSocketFloat"},
         {"name": "Divided", "type": "NodeSocketFloat"}, {"name": "Power", "type": "NodeSocketFloat"})",
      R"({"id": "lin", "type": "ShaderNodeMapRange", "properties": {"data_type": "FLOAT", "interpolation_type": "LINEAR", "clamp": true},
          "inputs": {"From Min": 0.2, "From Max": 0.6, "To Min": 1.0, "To Max": 3.0}},
         {"id": "smooth", "type": "ShaderNodeMapRange", "properties": {"data_type": "FLOAT", "interpolation_type": "SMOOTHSTEP"},
          "inputs": {"From Min": 0.0, "From Max": 1.0, "To Min": 0.0, "To Max": 1.0}},
         {"id": "div", "type": "ShaderNodeMath", "properties": {"operation": "DIVIDE"}, "inputs": {"Value": 1.0}},
         {"id": "pow", "type": "ShaderNodeMath", "properties": {"operation": "POWER"}, "inputs": {"Value_001": 0.5}})",
      R"({"from": "in", "output": "X", "to": "lin", "input": "Value"},
         {"from": "in", "output": "X", "to": "smooth", "input": "Value"},
         {"from": "in", "output": "X", "to": "div", "input": "Value_001"},
         {"from": "in", "output": "X", "to": "pow", "input": "Value"},
         {"from": "lin", "output": "Result", "to": "out", "input": "Linear"},
         {"from": "smooth", "output": "Result", "to": "out", "input": "Smooth"},
         {"from": "div", "output": "Value", "to": "out", "input": "Divided"},
         {"from": "pow", "output": "Value", "to": "out", "input": "Power"})");
  const LookGraph graph(d);
  std::vector<float> x = {-1.0f, 0.0f, 0.25f, 0.4f, 2.0f}, lin(5), smooth(5), divided(5), power(5);
  LookEvaluator e(graph);
  e.set_varying(0, x.data());
  e.bind_output(0, lin.data());
  e.bind_output(1, smooth.data());
  e.bind_output(2, divided.data());
  e.bind_output(3, power.data());
  e.run(5);
  EXPECT_FLOAT_EQ(lin[0], 1.0f);  // clamped
  EXPECT_FLOAT_EQ(lin[3], 2.0f);
  EXPECT_FLOAT_EQ(lin[4], 3.0f);
  EXPECT_FLOAT_EQ(smooth[2], 0.25f * 0.25f * (3 - 0.5f));
  EXPECT_FLOAT_EQ(smooth[4], 1.0f);
  EXPECT_FLOAT_EQ(divided[1], 0.0f);  // 1 / 0 is 0 in a Math node
  EXPECT_FLOAT_EQ(divided[4], 0.5f);
  EXPECT_FLOAT_EQ(power[0], 0.0f);    // a negative base to a fractional power is 0
  EXPECT_FLOAT_EQ(power[2], 0.5f);
}

TEST(LookGraph, RefusesWhatItCannotEvaluateExactly) {
  const auto refuses = [](const std::string& d, const std::string& says) {
    try {
      LookGraph graph(d);
      ADD_FAILURE() << "accepted: " << d;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  const std::string out = R"({"name": "Out", "type": "NodeSocketFloat"})";
  refuses("{", "not valid JSON");
  refuses(definition(kPositionAndA, out, R"({"id": "m", "type": "ShaderNodeMath", "properties": {"operation": "ADD"}})",
                     R"({"from": "in", "output": "A", "to": "m", "input": "Value"},
                        {"from": "m", "output": "Value", "to": "out", "input": "Out"})"),
          "neither linked nor given");
  refuses(definition(kPositionAndA, out, R"({"id": "m", "type": "ShaderNodeMath", "properties": {"operation": "ARCTAN2"}})",
                     R"({"from": "m", "output": "Value", "to": "out", "input": "Out"})"),
          "not supported");
  refuses(definition(kPositionAndA, out, R"({"id": "v", "type": "ShaderNodeTexVoronoi"})",
                     R"({"from": "v", "output": "Distance", "to": "out", "input": "Out"})"),
          "does not evaluate");
  refuses(definition(R"({"name": "C", "type": "NodeSocketColor", "default": [1, 0, 0, 1]})", out, "",
                     R"({"from": "in", "output": "C", "to": "out", "input": "Out"})"),
          "colour into a float");
  refuses(definition(kPositionAndA, out,
                     R"({"id": "a", "type": "ShaderNodeMath", "properties": {"operation": "ABSOLUTE"}},
                        {"id": "b", "type": "ShaderNodeMath", "properties": {"operation": "ABSOLUTE"}})",
                     R"({"from": "a", "output": "Value", "to": "b", "input": "Value"},
                        {"from": "b", "output": "Value", "to": "a", "input": "Value"},
                        {"from": "b", "output": "Value", "to": "out", "input": "Out"})"),
          "depends on itself");
  refuses(definition(kPositionAndA, out,
                     R"({"id": "n", "type": "ShaderNodeTexNoise", "inputs": {"Scale": 1, "Detail": 0, "Roughness": 0.5, "Distortion": 0.3}})",
                     R"({"from": "in", "output": "Position", "to": "n", "input": "Vector"},
                        {"from": "n", "output": "Fac", "to": "out", "input": "Out"})"),
          "Distortion");
}

// The look itself, on varying state (rust and bare steel, holes, pits, every lane of the noise
// at coarse and fine octaves), gives the same bits in every build of the program the CPU runs,
// and chunk by chunk as in one run (the planes it reuses hold nothing over).
TEST(LookGraph, TheLookGivesTheSameBitsInEveryBuild) {
  const LookGraph& graph = rust_look_graph();
  constexpr std::size_t n = 3000;
  std::vector<float> px(n), py(n), pz(n), front(n), thickness(n), loss(n), through(n), pit(n), onset(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float t = static_cast<float>(i);
    px[i] = -0.2f + 2.5e-4f * t, py[i] = 0.05f + 1e-5f * t, pz[i] = 0.3f * std::sin(t);
    front[i] = -0.03f + 2e-5f * t;
    thickness[i] = 1e-6f * static_cast<float>(i % 900);
    loss[i] = 0.5f * thickness[i];
    through[i] = static_cast<float>(i % 97) / 96.0f;
    pit[i] = static_cast<float>(i % 13) / 12.0f;
    onset[i] = static_cast<float>(i % 7) * 0.1f;
  }
  const auto evaluate = [&](LookProgramBuild build, std::size_t step) {
    LookEvaluator evaluator(graph);
    evaluator.use_build(build);
    evaluator.set_uniform(graph.input("Time"), 0.7f);
    std::vector<float> out(graph.outputs().size() * 3 * n);
    for (std::size_t begin = 0; begin < n; begin += step) {
      const std::size_t count = std::min(step, n - begin);
      evaluator.set_varying(graph.input("Position"), &px[begin], &py[begin], &pz[begin]);
      evaluator.set_varying(graph.input("Front"), &front[begin]);
      evaluator.set_varying(graph.input("Thickness"), &thickness[begin]);
      evaluator.set_varying(graph.input("Loss"), &loss[begin]);
      evaluator.set_varying(graph.input("Through"), &through[begin]);
      evaluator.set_varying(graph.input("Pit"), &pit[begin]);
      evaluator.set_varying(graph.input("Onset"), &onset[begin]);
      for (std::size_t o = 0; o < graph.outputs().size(); ++o) {
        float* x = &out[(3 * o) * n + begin];
        if (graph.outputs()[o].kind == LookValueKind::Vector) {
          evaluator.bind_output(o, x, x + n, x + 2 * n);
        } else {
          evaluator.bind_output(o, x);
        }
      }
      evaluator.run(count);
    }
    return out;
  };
  const std::vector<LookProgramBuild> builds = look_program_builds();
  ASSERT_EQ(builds.back(), LookProgramBuild::Baseline);
  const std::vector<float> reference = evaluate(LookProgramBuild::Baseline, n);
  std::size_t varied = 0;
  for (std::size_t i = 1; i < n; ++i) varied += reference[i] != reference[0];
  EXPECT_GT(varied, n / 2);  // the colour's red varies over the points
  for (const LookProgramBuild build : builds)
    for (const std::size_t step : {n, std::size_t{37}}) {
      const std::vector<float> out = evaluate(build, step);
      for (std::size_t i = 0; i < out.size(); ++i)
        ASSERT_EQ(std::memcmp(&out[i], &reference[i], sizeof(float)), 0)
            << "build " << static_cast<int>(build) << ", step " << step << ", value " << i << ": " << out[i] << " vs "
            << reference[i];
    }
}

}  // namespace
}  // namespace corrode
