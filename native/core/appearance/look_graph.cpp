#include "core/appearance/look_graph.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/util/cpu_features.h"
#include "core/util/errors.h"

namespace corrode {

namespace {

using json = nlohmann::json;

// --- what the interpreter knows of each node ----------------------------------------------------

enum MathOp {
  kAdd, kSubtract, kMultiply, kDivide, kMultiplyAdd, kPower, kSqrt, kAbsolute, kExponent, kMinimum,
  kMaximum, kLessThan, kGreaterThan, kSign, kFloor, kCeil, kFract, kSine, kCosine, kModulo
};
struct MathInfo {
  std::string_view name;
  MathOp op;
  int arity;
};
constexpr MathInfo kMath[] = {
    {"ADD", kAdd, 2},           {"SUBTRACT", kSubtract, 2},       {"MULTIPLY", kMultiply, 2},
    {"DIVIDE", kDivide, 2},     {"MULTIPLY_ADD", kMultiplyAdd, 3}, {"POWER", kPower, 2},
    {"SQRT", kSqrt, 1},         {"ABSOLUTE", kAbsolute, 1},       {"EXPONENT", kExponent, 1},
    {"MINIMUM", kMinimum, 2},   {"MAXIMUM", kMaximum, 2},         {"LESS_THAN", kLessThan, 2},
    {"GREATER_THAN", kGreaterThan, 2}, {"SIGN", kSign, 1},        {"FLOOR", kFloor, 1},
    {"CEIL", kCeil, 1},         {"FRACT", kFract, 1},             {"SINE", kSine, 1},
    {"COSINE", kCosine, 1},     {"MODULO", kModulo, 2},
};

enum VectorOp { vAdd, vSubtract, vMultiply, vDivide, vScale, vMultiplyAdd, vDot, vLength, vMinimum, vMaximum, vAbsolute };
struct VectorInfo {
  std::string_view name;
  VectorOp op;
  int vectors;  // vector operands read (Vector, Vector_001, Vector_002)
  bool scale;   // reads the Scale input
};
constexpr VectorInfo kVector[] = {
    {"ADD", vAdd, 2, false},           {"SUBTRACT", vSubtract, 2, false},
    {"MULTIPLY", vMultiply, 2, false}, {"DIVIDE", vDivide, 2, false},
    {"SCALE", vScale, 1, true},        {"MULTIPLY_ADD", vMultiplyAdd, 3, false},
    {"DOT_PRODUCT", vDot, 2, false},    {"LENGTH", vLength, 1, false},
    {"MINIMUM", vMinimum, 2, false},   {"MAXIMUM", vMaximum, 2, false},
    {"ABSOLUTE", vAbsolute, 1, false},
};
enum MapInterpolation { kLinear, kSmoothstep };

[[noreturn]] void fail(const std::string& what) { throw InvalidInput("look graph: " + what); }

// "A|B" or ["A", "B"]: candidate socket names, in order.
std::vector<std::string> candidates(const json& spec) {
  std::vector<std::string> out;
  if (spec.is_string()) {
    const std::string text = spec.get<std::string>();
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t bar = text.find('|', start);
      const std::string part = text.substr(start, bar == std::string::npos ? std::string::npos : bar - start);
      if (!part.empty()) out.push_back(part);
      if (bar == std::string::npos) break;
      start = bar + 1;
    }
  } else if (spec.is_array()) {
    for (const json& s : spec)
      if (s.is_string()) out.push_back(s.get<std::string>());
  }
  return out;
}

std::optional<std::array<float, 3>> number_or_vector(const json& value) {
  if (value.is_number()) {
    const float x = value.get<float>();
    return std::array<float, 3>{x, x, x};
  }
  if (value.is_array() && value.size() >= 3 && value[0].is_number() && value[1].is_number() && value[2].is_number())
    return std::array<float, 3>{value[0].get<float>(), value[1].get<float>(), value[2].get<float>()};
  return std::nullopt;
}

LookSocket interface_socket(const json& spec, bool is_input) {
  LookSocket s;
  if (!spec.is_object() || !spec.contains("name") || !spec["name"].is_string()) fail("an interface socket has no name");
  s.name = spec["name"].get<std::string>();
  const std::string type = spec.value("type", "");
  if (type == "NodeSocketFloat" || type == "NodeSocketFloatFactor") {
    s.kind = LookValueKind::Float;
  } else if (type == "NodeSocketVector") {
    s.kind = LookValueKind::Vector;
  } else if (type == "NodeSocketColor") {
    s.kind = LookValueKind::Vector;
    s.color = true;
  } else {
    fail("socket '" + s.name + "' has type '" + type + "' (float, vector or colour only)");
  }
  if (is_input && spec.contains("default")) {
    const auto v = number_or_vector(spec["default"]);
    if (!v) fail("input '" + s.name + "' has a default that is not a number or a vector");
    s.default_value = *v;
  }
  return s;
}

struct NodeSpec {
  std::string id, type;
  const json* spec = nullptr;
  std::map<std::string, std::pair<std::string, json>> links;  // input candidate text -> (from node, output spec)
};

// --- compilation --------------------------------------------------------------------------------

class Compiler {
 public:
  Compiler(const json& definition, std::vector<LookSocket>& inputs, std::vector<LookSocket>& outputs,
           std::vector<LookGraph::Operation>& operations, std::vector<LookGraph::Slot>& slots,
           std::vector<std::uint32_t>& input_slots, std::vector<std::uint32_t>& output_slots)
      : inputs_(inputs), outputs_(outputs), operations_(operations), slots_(slots), input_slots_(input_slots),
        output_slots_(output_slots) {
    if (!definition.contains("nodes") || !definition["nodes"].is_array()) fail("no nodes");
    for (const json& node : definition["nodes"]) {
      if (!node.is_object() || !node.contains("id") || !node.contains("type")) fail("a node has no id or type");
      NodeSpec n{node["id"].get<std::string>(), node["type"].get<std::string>(), &node, {}};
      if (!nodes_.emplace(n.id, std::move(n)).second) fail("node id '" + node["id"].get<std::string>() + "' is used twice");
    }
    if (definition.contains("links")) {
      for (const json& link : definition["links"]) {
        const std::string from = link.value("from", ""), to = link.value("to", "");
        const auto target = nodes_.find(to);
        if (target == nodes_.end() || !nodes_.count(from)) fail("a link joins unknown nodes '" + from + "' -> '" + to + "'");
        const std::string input = link.contains("input") && link["input"].is_string() ? link["input"].get<std::string>()
                                                                                     : link.value("input", json()).dump();
        if (!target->second.links.emplace(input, std::make_pair(from, link.value("output", json()))).second)
          fail("input '" + input + "' of node '" + to + "' is linked twice");
      }
    }
    for (const LookSocket& s : inputs_) {
      input_slots_.push_back(new_slot(s.kind));
    }
  }

  void compile() {
    const NodeSpec* output_node = nullptr;
    for (const auto& [id, node] : nodes_)
      if (node.type == "NodeGroupOutput") {
        if (output_node) fail("more than one group output node");
        output_node = &node;
      }
    if (!output_node) fail("no group output node");
    for (const LookSocket& s : outputs_) {
      const auto link = find_link(*output_node, {s.name});
      std::uint32_t slot;
      if (link) {
        slot = convert(value_of(link->first, link->second), s.kind, "output '" + s.name + "'");
      } else {
        slot = constant(s.kind, {0, 0, 0});
      }
      output_slots_.push_back(slot);
    }
  }

 private:
  std::uint32_t new_slot(LookValueKind kind) {
    slots_.push_back({kind, false, {0, 0, 0}});
    return static_cast<std::uint32_t>(slots_.size() - 1);
  }
  std::uint32_t constant(LookValueKind kind, std::array<float, 3> value) {
    if (kind == LookValueKind::Float) value = {value[0], value[0], value[0]};
    for (std::uint32_t s = 0; s < slots_.size(); ++s)
      if (slots_[s].constant && slots_[s].kind == kind && slots_[s].value == value) return s;
    slots_.push_back({kind, true, value});
    return static_cast<std::uint32_t>(slots_.size() - 1);
  }

  // The link into one of the node's inputs named by one of `names`, as (source node, output spec).
  std::optional<std::pair<std::string, json>> find_link(const NodeSpec& node, const std::vector<std::string>& names) const {
    for (const auto& [input, source] : node.links)
      for (const std::string& c : candidates(json(input)))
        if (std::find(names.begin(), names.end(), c) != names.end()) return source;
    return std::nullopt;
  }

  // The value of an unlinked input, from the node's "inputs" (keys may list candidates).
  std::optional<std::array<float, 3>> written_value(const NodeSpec& node, const std::vector<std::string>& names) const {
    const json& spec = *node.spec;
    if (!spec.contains("inputs")) return std::nullopt;
    for (const auto& [key, value] : spec["inputs"].items())
      for (const std::string& c : candidates(json(key)))
        if (std::find(names.begin(), names.end(), c) != names.end()) {
          const auto v = number_or_vector(value);
          if (!v) fail("node '" + node.id + "': input '" + key + "' is not a number or a vector");
          return v;
        }
    return std::nullopt;
  }

  // The slot an input of `node` reads, converted to `kind`.
  std::uint32_t operand(const NodeSpec& node, const std::vector<std::string>& names, LookValueKind kind) {
    if (const auto link = find_link(node, names))
      return convert(value_of(link->first, link->second), kind, "node '" + node.id + "' input '" + names[0] + "'");
    const auto value = written_value(node, names);
    if (!value) fail("node '" + node.id + "': input '" + names[0] + "' is neither linked nor given a value");
    return constant(kind, *value);
  }

  std::uint32_t convert(std::uint32_t slot, LookValueKind kind, const std::string& where) {
    const LookValueKind from = slots_[slot].kind;
    if (from == kind) return slot;
    if (colour_slots_.count(slot)) fail(where + ": a colour into a float (Blender would take its luminance)");
    const auto key = std::make_pair(slot, static_cast<int>(kind));
    if (const auto found = conversions_.find(key); found != conversions_.end()) return found->second;
    LookGraph::Operation op{};
    op.code = from == LookValueKind::Float ? LookGraph::Code::FloatToVector : LookGraph::Code::VectorToFloat;
    op.in[0] = slot;
    op.in_count = 1;
    op.out[0] = new_slot(kind);
    op.out_count = 1;
    operations_.push_back(op);
    conversions_[key] = op.out[0];
    return op.out[0];
  }

  std::uint32_t value_of(const std::string& node_id, const json& output_spec) {
    const auto found = nodes_.find(node_id);
    if (found == nodes_.end()) fail("unknown node '" + node_id + "'");
    const NodeSpec& node = found->second;
    const std::vector<std::string> wanted = candidates(output_spec);
    if (node.type == "NodeGroupInput") {
      for (const std::string& name : wanted)
        for (std::size_t i = 0; i < inputs_.size(); ++i)
          if (inputs_[i].name == name) {
            if (inputs_[i].color) colour_slots_.insert(input_slots_[i]);
            return input_slots_[i];
          }
      fail("the group has no input named " + output_spec.dump());
    }
    const std::vector<std::pair<std::string, std::uint32_t>>& outs = compile_node(node);
    for (const std::string& name : wanted)
      for (const auto& [out_name, slot] : outs)
        if (out_name == name) return slot;
    fail("node '" + node.id + "' (" + node.type + ") has no output " + output_spec.dump() + " the interpreter knows");
  }

  std::string property(const NodeSpec& node, const char* key, const char* fallback) const {
    const json& spec = *node.spec;
    if (spec.contains("properties") && spec["properties"].contains(key) && spec["properties"][key].is_string())
      return spec["properties"][key].get<std::string>();
    return fallback;
  }
  // A boolean property, or Blender's default for it when the definition does not set it.
  bool flag(const NodeSpec& node, const char* key, bool blender_default) const {
    const json& spec = *node.spec;
    if (spec.contains("properties") && spec["properties"].contains(key) && spec["properties"][key].is_boolean())
      return spec["properties"][key].get<bool>();
    return blender_default;
  }

  const std::vector<std::pair<std::string, std::uint32_t>>& compile_node(const NodeSpec& node) {
    if (const auto done = compiled_.find(node.id); done != compiled_.end()) return done->second;
    if (!in_progress_.insert(node.id).second) fail("node '" + node.id + "' depends on itself");
    using Code = LookGraph::Code;
    LookGraph::Operation op{};
    std::vector<std::pair<std::string, std::uint32_t>> outs;
    const auto add_in = [&](std::uint32_t slot) { op.in[op.in_count++] = slot; };
    const auto add_out = [&](const std::string& name, LookValueKind kind) {
      op.out[op.out_count] = new_slot(kind);
      outs.emplace_back(name, op.out[op.out_count]);
      ++op.out_count;
    };
    constexpr auto F = LookValueKind::Float;
    constexpr auto V = LookValueKind::Vector;
    if (node.type == "ShaderNodeMath") {
      const std::string name = property(node, "operation", "ADD");
      const auto info = std::find_if(std::begin(kMath), std::end(kMath), [&](const MathInfo& m) { return m.name == name; });
      if (info == std::end(kMath)) fail("node '" + node.id + "': Math operation " + name + " is not supported");
      op.code = Code::Math;
      op.operation = info->op;
      op.clamp = flag(node, "use_clamp", false);
      static const std::vector<std::string> names[3] = {{"Value"}, {"Value_001"}, {"Value_002"}};
      for (int k = 0; k < info->arity; ++k) add_in(operand(node, names[k], F));
      add_out("Value", F);
    } else if (node.type == "ShaderNodeVectorMath") {
      const std::string name = property(node, "operation", "ADD");
      const auto info = std::find_if(std::begin(kVector), std::end(kVector), [&](const VectorInfo& m) { return m.name == name; });
      if (info == std::end(kVector)) fail("node '" + node.id + "': Vector Math operation " + name + " is not supported");
      op.code = Code::VectorMath;
      op.operation = info->op;
      static const std::vector<std::string> names[3] = {{"Vector"}, {"Vector_001"}, {"Vector_002"}};
      for (int k = 0; k < 3; ++k) add_in(k < info->vectors ? operand(node, names[k], V) : constant(V, {0, 0, 0}));
      add_in(info->scale ? operand(node, {"Scale"}, F) : constant(F, {1, 1, 1}));
      add_out("Vector", V);
      add_out("Value", F);
    } else if (node.type == "ShaderNodeMapRange") {
      if (property(node, "data_type", "FLOAT") != "FLOAT") fail("node '" + node.id + "': Map Range must be FLOAT");
      const std::string interpolation = property(node, "interpolation_type", "LINEAR");
      if (interpolation != "LINEAR" && interpolation != "SMOOTHSTEP")
        fail("node '" + node.id + "': Map Range interpolation " + interpolation + " is not supported");
      op.code = Code::MapRange;
      op.operation = interpolation == "LINEAR" ? kLinear : kSmoothstep;
      op.clamp = flag(node, "clamp", true);
      for (const char* name : {"Value", "From Min", "From Max", "To Min", "To Max"}) add_in(operand(node, {name}, F));
      add_out("Result", F);
    } else if (node.type == "ShaderNodeTexNoise") {
      if (property(node, "noise_dimensions", "3D") != "3D") fail("node '" + node.id + "': Noise Texture must be 3D");
      const auto distortion = written_value(node, {"Distortion"});
      if (find_link(node, {"Distortion"}) || !distortion || (*distortion)[0] != 0.0f)
        fail("node '" + node.id + "': Noise Texture needs Distortion written as 0");
      op.code = Code::Noise;
      add_in(operand(node, {"Vector"}, V));
      for (const char* name : {"Scale", "Detail", "Roughness"}) add_in(operand(node, {name}, F));
      add_out("Fac", F);
    } else if (node.type == "ShaderNodeSeparateXYZ") {
      op.code = Code::Separate;
      add_in(operand(node, {"Vector"}, V));
      add_out("X", F);
      add_out("Y", F);
      add_out("Z", F);
    } else if (node.type == "ShaderNodeCombineXYZ") {
      op.code = Code::Combine;
      for (const char* name : {"X", "Y", "Z"}) add_in(operand(node, {name}, F));
      add_out("Vector", V);
    } else {
      fail("node '" + node.id + "' has type " + node.type + ", which the interpreter does not evaluate");
    }
    operations_.push_back(op);
    in_progress_.erase(node.id);
    return compiled_.emplace(node.id, std::move(outs)).first->second;
  }

  std::vector<LookSocket>& inputs_;
  std::vector<LookSocket>& outputs_;
  std::vector<LookGraph::Operation>& operations_;
  std::vector<LookGraph::Slot>& slots_;
  std::vector<std::uint32_t>& input_slots_;
  std::vector<std::uint32_t>& output_slots_;
  std::map<std::string, NodeSpec> nodes_;
  std::map<std::string, std::vector<std::pair<std::string, std::uint32_t>>> compiled_;
  std::set<std::string> in_progress_;
  std::set<std::uint32_t> colour_slots_;
  std::map<std::pair<std::uint32_t, int>, std::uint32_t> conversions_;
};

}  // namespace

LookGraph::LookGraph(std::string_view definition) {
  json d;
  try {
    d = json::parse(definition);
  } catch (const json::exception& e) {
    fail(std::string("not valid JSON: ") + e.what());
  }
  try {
    name_ = d.value("name", "");
    if (d.contains("inputs"))
      for (const json& s : d["inputs"]) inputs_.push_back(interface_socket(s, true));
    if (d.contains("outputs"))
      for (const json& s : d["outputs"]) outputs_.push_back(interface_socket(s, false));
    Compiler compiler(d, inputs_, outputs_, operations_, slots_, input_slots_, output_slots_);
    compiler.compile();
  } catch (const json::exception& e) {
    fail(std::string("malformed definition: ") + e.what());
  }
}

std::size_t LookGraph::input(std::string_view name) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == name) return i;
  fail("'" + name_ + "' has no input '" + std::string(name) + "'");
}

std::size_t LookGraph::output(std::string_view name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == name) return i;
  fail("'" + name_ + "' has no output '" + std::string(name) + "'");
}

// --- evaluation ----------------------------------------------------------------------------------

namespace {

constexpr std::size_t kChunk = 1024;  // points per pass over the program: its live planes stay in L2

// Cycles' kernel/svm/math_util.h, in float.
inline float safe_divide(float a, float b) { return b != 0.0f ? a / b : 0.0f; }
// fminf / fmaxf (a NaN operand gives the other one), written out so that the loops vectorize.
inline float min_of(float a, float b) { return (a <= b || b != b) ? a : b; }
inline float max_of(float a, float b) { return (a >= b || b != b) ? a : b; }

// out[i] = f(a, b, c) over a chunk, each operand one value for all points (uniform) or one per
// point: the operation and the operands' kinds are chosen once per pass, so the loop vectorizes.
template <bool UA, bool UB, bool UC, class F>
[[gnu::always_inline]] inline void points_loop(float* __restrict out, std::size_t n, const float* a, const float* b, const float* c, F f) {
  for (std::size_t i = 0; i < n; ++i) out[i] = f(a[UA ? 0 : i], b[UB ? 0 : i], c[UC ? 0 : i]);
}

template <class F>
[[gnu::always_inline]] inline void for_points(float* out, std::size_t n, const float* a, bool ua, const float* b, bool ub, const float* c, bool uc,
                F f) {
  switch ((ua ? 1 : 0) | (ub ? 2 : 0) | (uc ? 4 : 0)) {
    case 0: points_loop<false, false, false>(out, n, a, b, c, f); break;
    case 1: points_loop<true, false, false>(out, n, a, b, c, f); break;
    case 2: points_loop<false, true, false>(out, n, a, b, c, f); break;
    case 3: points_loop<true, true, false>(out, n, a, b, c, f); break;
    case 4: points_loop<false, false, true>(out, n, a, b, c, f); break;
    case 5: points_loop<true, false, true>(out, n, a, b, c, f); break;
    case 6: points_loop<false, true, true>(out, n, a, b, c, f); break;
    default: points_loop<true, true, true>(out, n, a, b, c, f); break;
  }
}

// Cycles' safe_powf. pow(1, y) and pow(x, 0) are 1 and pow(x, 1) is x (C99 F.9.4.4, which glibc
// keeps), so those need no call: the bake's end state raises a share of 1 at every texel.
inline float power(float a, float b) {
  if (a == 1.0f || b == 0.0f) return 1.0f;
  if (b == 1.0f) return a;
  return (a < 0.0f && b != static_cast<float>(static_cast<int>(b))) ? 0.0f : std::pow(a, b);
}
inline float safe_sqrt(float a) { return a > 0.0f ? std::sqrt(a) : 0.0f; }

inline float math(int op, float a, float b, float c) {
  switch (op) {
    case kAdd: return a + b;
    case kSubtract: return a - b;
    case kMultiply: return a * b;
    case kDivide: return safe_divide(a, b);
    case kMultiplyAdd: return a * b + c;
    case kPower: return power(a, b);
    case kSqrt: return safe_sqrt(a);
    case kAbsolute: return std::fabs(a);
    case kExponent: return std::exp(a);
    case kMinimum: return min_of(a, b);
    case kMaximum: return max_of(a, b);
    case kLessThan: return a < b ? 1.0f : 0.0f;
    case kGreaterThan: return a > b ? 1.0f : 0.0f;
    case kSign: return a == 0.0f ? 0.0f : (a < 0.0f ? -1.0f : 1.0f);
    case kFloor: return std::floor(a);
    case kCeil: return std::ceil(a);
    case kFract: return a - std::floor(a);
    case kSine: return std::sin(a);
    case kCosine: return std::cos(a);
    case kModulo: return b != 0.0f ? std::fmod(a, b) : 0.0f;
  }
  return 0.0f;
}

// Cycles' smoothstep (util/math_float.h).
inline float smoothstep(float edge0, float edge1, float x) {
  if (x < edge0) return 0.0f;
  if (x >= edge1) return 1.0f;
  const float t = (x - edge0) / (edge1 - edge0);
  return (3.0f - 2.0f * t) * (t * t);
}

// Cycles' svm_map_range for floats.
inline float map_range(int interpolation, bool clamp, float value, float from_min, float from_max, float to_min, float to_max) {
  float factor;
  if (interpolation == kLinear) {
    factor = safe_divide(value - from_min, from_max - from_min);
  } else {
    factor = from_min > from_max ? 1.0f - smoothstep(from_max, from_min, value) : smoothstep(from_min, from_max, value);
  }
  float result = to_min + factor * (to_max - to_min);
  if (clamp && interpolation == kLinear)
    result = to_min > to_max ? std::clamp(result, to_max, to_min) : std::clamp(result, to_min, to_max);
  return result;
}

}  // namespace

struct LookEvaluator::State {
  const LookGraph& graph;
  std::vector<float> storage;                  // kChunk floats per plane of every slot
  std::vector<std::array<float*, 3>> own;      // the slot's own planes
  std::vector<std::array<const float*, 3>> read;  // where the slot is read from this chunk
  std::vector<std::uint8_t> uniform;          // the slot is the same for every point of this chunk
  struct Input {
    bool varying = false;
    std::array<const float*, 3> source{};
    std::array<float, 3> value{};
  };
  std::vector<Input> inputs;
  std::vector<std::array<float*, 3>> outputs;
  std::vector<std::unique_ptr<NoiseTexture>> noise;  // per operation: Noise only
  std::vector<NoiseTextureSettings> noise_settings;
  LookProgramBuild build = look_program_builds().front();
  double finest_length = 0;  // the noises' band limit (NoiseTextureSettings::finest_length)

  explicit State(const LookGraph& g) : graph(g) {
    const auto& slots = g.slots();
    const auto& operations = g.operations();
    own.resize(slots.size());
    read.resize(slots.size());
    uniform.assign(slots.size(), 0);
    // Constants and group inputs hold one value (element 0; a varying input is read in place).
    // An operation's outputs take planes from a pool when written and give them back after their
    // last reader, so the planes a chunk keeps live stay in the caches.
    constexpr std::size_t kNever = static_cast<std::size_t>(-1);
    std::vector<std::size_t> last_read(slots.size(), kNever), written_by(slots.size(), kNever);
    for (std::size_t k = 0; k < operations.size(); ++k) {
      for (std::uint8_t i = 0; i < operations[k].in_count; ++i) last_read[operations[k].in[i]] = k;
      for (std::uint8_t i = 0; i < operations[k].out_count; ++i) written_by[operations[k].out[i]] = k;
    }
    for (std::size_t o = 0; o < g.outputs().size(); ++o) last_read[g.output_slot(o)] = operations.size();
    std::vector<std::size_t> plane_of(slots.size() * 3, kNever), free_planes;
    std::size_t planes = 0;
    const auto components = [&](std::size_t slot) { return slots[slot].kind == LookValueKind::Vector ? 3 : 1; };
    for (std::size_t k = 0; k < operations.size(); ++k) {
      const LookGraph::Operation& op = operations[k];
      for (std::uint8_t i = 0; i < op.out_count; ++i)
        for (int c = 0; c < components(op.out[i]); ++c) {
          std::size_t plane = planes;
          if (free_planes.empty()) {
            ++planes;
          } else {
            plane = free_planes.back();
            free_planes.pop_back();
          }
          plane_of[3 * op.out[i] + static_cast<std::size_t>(c)] = plane;
        }
      // After the operation, the planes nothing reads again (its inputs read last here, its own
      // outputs nobody reads).
      const auto release = [&](std::uint32_t slot) {
        if (written_by[slot] == kNever || plane_of[3 * slot] == kNever) return;
        if (last_read[slot] != k && !(last_read[slot] == kNever && written_by[slot] == k)) return;
        for (int c = 0; c < components(slot); ++c) free_planes.push_back(plane_of[3 * slot + static_cast<std::size_t>(c)]);
        last_read[slot] = kNever - 1;  // released once
      };
      for (std::uint8_t i = 0; i < op.in_count; ++i) release(op.in[i]);
      for (std::uint8_t i = 0; i < op.out_count; ++i) release(op.out[i]);
    }
    storage.assign(planes * kChunk + slots.size() * 3, 0.0f);
    float* single = storage.data() + planes * kChunk;
    for (std::size_t s = 0; s < slots.size(); ++s) {
      const int n = components(s);
      for (int c = 0; c < n; ++c) {
        const std::size_t plane = plane_of[3 * s + static_cast<std::size_t>(c)];
        own[s][c] = plane == kNever ? single + 3 * s + c : storage.data() + plane * kChunk;
      }
      for (int c = n; c < 3; ++c) own[s][c] = own[s][0];
      read[s] = {own[s][0], own[s][1], own[s][2]};
      if (slots[s].constant) {
        for (int c = 0; c < 3; ++c) own[s][c][0] = slots[s].value[c];
        uniform[s] = 1;
      }
    }
    inputs.resize(g.inputs().size());
    for (std::size_t i = 0; i < inputs.size(); ++i) inputs[i].value = g.inputs()[i].default_value;
    outputs.assign(g.outputs().size(), {nullptr, nullptr, nullptr});
    noise.resize(g.operations().size());
    noise_settings.resize(g.operations().size());
  }

  // The operations over the chunk, in the widest build the CPU runs (the loops vectorise, and
  // each build does the same float operations in the same order: no FMA contraction).
  [[gnu::always_inline]] void program_body(std::size_t n) {
    const auto& operations = graph.operations();
    for (std::size_t k = 0; k < operations.size(); ++k) execute(k, operations[k], n);
  }
  void program_baseline(std::size_t n) { program_body(n); }
#if defined(CORRODE_AVX2_BUILDS)
  __attribute__((target("avx2"))) void program_avx2(std::size_t n) { program_body(n); }
  __attribute__((target("avx512f"))) void program_avx512(std::size_t n) { program_body(n); }
#endif
  void program(std::size_t n) {
    switch (build) {
#if defined(CORRODE_AVX2_BUILDS)
      case LookProgramBuild::Avx512f: program_avx512(n); return;
      case LookProgramBuild::Avx2: program_avx2(n); return;
#endif
      default: program_baseline(n); return;
    }
  }

  // Points [begin, begin + n) of the run.
  void chunk(std::size_t begin, std::size_t n) {
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const std::uint32_t s = graph.input_slot(i);
      const Input& in = inputs[i];
      if (in.varying) {
        for (int c = 0; c < 3; ++c) read[s][c] = in.source[c] ? in.source[c] + begin : in.source[0] + begin;
        uniform[s] = 0;
      } else {
        for (int c = 0; c < 3; ++c) {
          own[s][c][0] = in.value[c];
          read[s][c] = own[s][c];
        }
        uniform[s] = 1;
      }
    }
    program(n);
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      if (!outputs[o][0]) continue;
      const std::uint32_t s = graph.output_slot(o);
      const int components = graph.outputs()[o].kind == LookValueKind::Vector ? 3 : 1;
      for (int c = 0; c < components; ++c) {
        float* out = outputs[o][c];
        if (!out) continue;
        const float* src = read[s][c];
        if (uniform[s]) {
          std::fill(out + begin, out + begin + n, src[0]);
        } else {
          std::copy(src, src + n, out + begin);
        }
      }
    }
  }

  // The vector operations that work component by component, as three point loops; false for
  // the others.
  [[gnu::always_inline]] bool vector_componentwise(const LookGraph::Operation& op, std::uint32_t a, std::uint32_t b, std::uint32_t c,
                            std::uint32_t scale, std::size_t count) {
    const auto run = [&](auto f, std::uint32_t third) __attribute__((always_inline)) {
      for (int k = 0; k < 3; ++k)
        for_points(own[op.out[0]][k], count, read[a][k], uniform[a], read[b][k], uniform[b], read[third][third == scale ? 0 : k],
                   uniform[third], f);
    };
    switch (op.operation) {
      case vAdd: run([](float x, float y, float) { return x + y; }, a); return true;
      case vSubtract: run([](float x, float y, float) { return x - y; }, a); return true;
      case vMultiply: run([](float x, float y, float) { return x * y; }, a); return true;
      case vScale: run([](float x, float, float s) { return x * s; }, scale); return true;
      case vMultiplyAdd: run([](float x, float y, float z) { return x * y + z; }, c); return true;
      case vMinimum: run([](float x, float y, float) { return min_of(x, y); }, a); return true;
      case vMaximum: run([](float x, float y, float) { return max_of(x, y); }, a); return true;
      default: return false;
    }
  }

  [[gnu::always_inline]] void execute(std::size_t index, const LookGraph::Operation& op, std::size_t n) {
    bool all_uniform = true;
    for (std::uint8_t k = 0; k < op.in_count; ++k) all_uniform = all_uniform && uniform[op.in[k]];
    const std::size_t count = all_uniform ? 1 : n;
    for (std::uint8_t k = 0; k < op.out_count; ++k) {
      uniform[op.out[k]] = all_uniform ? 1 : 0;
      read[op.out[k]] = {own[op.out[k]][0], own[op.out[k]][1], own[op.out[k]][2]};
    }
    // Element i of an operand: its first element when it is uniform.
    const auto at = [&](std::uint32_t slot, int c, std::size_t i) { return read[slot][c][uniform[slot] ? 0 : i]; };
    using Code = LookGraph::Code;
    switch (op.code) {
      case Code::Math: {
        float* out = own[op.out[0]][0];
        const std::uint32_t a = op.in[0], b = op.in_count > 1 ? op.in[1] : a, c = op.in_count > 2 ? op.in[2] : a;
        const auto run = [&](auto f) __attribute__((always_inline)) {
          for_points(out, count, read[a][0], uniform[a], read[b][0], uniform[b], read[c][0], uniform[c], f);
        };
        switch (op.operation) {
          case kAdd: run([](float x, float y, float) { return x + y; }); break;
          case kSubtract: run([](float x, float y, float) { return x - y; }); break;
          case kMultiply: run([](float x, float y, float) { return x * y; }); break;
          case kDivide: run([](float x, float y, float) { return safe_divide(x, y); }); break;
          case kMultiplyAdd: run([](float x, float y, float z) { return x * y + z; }); break;
          case kAbsolute: run([](float x, float, float) { return std::fabs(x); }); break;
          case kMinimum: run([](float x, float y, float) { return min_of(x, y); }); break;
          case kMaximum: run([](float x, float y, float) { return max_of(x, y); }); break;
          case kLessThan: run([](float x, float y, float) { return x < y ? 1.0f : 0.0f; }); break;
          case kGreaterThan: run([](float x, float y, float) { return x > y ? 1.0f : 0.0f; }); break;
          case kPower: run([](float x, float y, float) { return power(x, y); }); break;
          case kSqrt: run([](float x, float, float) { return safe_sqrt(x); }); break;
          case kExponent: run([](float x, float, float) { return std::exp(x); }); break;
          default: {
            const int operation = op.operation;
            run([operation](float x, float y, float z) { return math(operation, x, y, z); });
          }
        }
        if (op.clamp)
          for (std::size_t i = 0; i < count; ++i) out[i] = std::clamp(out[i], 0.0f, 1.0f);
        break;
      }
      case Code::VectorMath: {
        const std::uint32_t a = op.in[0], b = op.in[1], c = op.in[2], scale = op.in[3];
        float *ox = own[op.out[0]][0], *oy = own[op.out[0]][1], *oz = own[op.out[0]][2], *value = own[op.out[1]][0];
        if (vector_componentwise(op, a, b, c, scale, count)) {
          std::fill(value, value + count, 0.0f);
          break;
        }
        for (std::size_t i = 0; i < count; ++i) {
          const float ax = at(a, 0, i), ay = at(a, 1, i), az = at(a, 2, i);
          const float bx = at(b, 0, i), by = at(b, 1, i), bz = at(b, 2, i);
          float x = 0, y = 0, z = 0, v = 0;
          switch (op.operation) {
            case vDivide: x = safe_divide(ax, bx), y = safe_divide(ay, by), z = safe_divide(az, bz); break;
            case vDot: v = ax * bx + ay * by + az * bz; break;
            case vLength: v = std::sqrt(ax * ax + ay * ay + az * az); break;
            case vAbsolute: x = std::fabs(ax), y = std::fabs(ay), z = std::fabs(az); break;
            default: break;  // the componentwise ones went through vector_componentwise above
          }
          ox[i] = x, oy[i] = y, oz[i] = z, value[i] = v;
        }
        break;
      }
      case Code::MapRange: {
        float* out = own[op.out[0]][0];
        if (uniform[op.in[1]] && uniform[op.in[2]] && uniform[op.in[3]] && uniform[op.in[4]]) {
          // The usual case: one range for the chunk, the value per point.
          const float from_min = read[op.in[1]][0][0], from_max = read[op.in[2]][0][0], to_min = read[op.in[3]][0][0],
                      to_max = read[op.in[4]][0][0];
          const int interpolation = op.operation;
          const bool clamped = op.clamp;
          const float* bound = read[op.in[1]][0];  // unread: the bounds are captured
          for_points(out, count, read[op.in[0]][0], uniform[op.in[0]], bound, true, bound, true,
                     [=](float value, float, float) {
                       return map_range(interpolation, clamped, value, from_min, from_max, to_min, to_max);
                     });
          break;
        }
        for (std::size_t i = 0; i < count; ++i)
          out[i] = map_range(op.operation, op.clamp, at(op.in[0], 0, i), at(op.in[1], 0, i), at(op.in[2], 0, i),
                             at(op.in[3], 0, i), at(op.in[4], 0, i));
        break;
      }
      case Code::Noise: {
        float* out = own[op.out[0]][0];
        const std::uint32_t v = op.in[0], scale = op.in[1], detail = op.in[2], roughness = op.in[3];
        if (uniform[scale] && uniform[detail] && uniform[roughness]) {
          // One setting for the chunk: the texture keeps the lattice cells nearby points share.
          NoiseTextureSettings s;
          s.scale = read[scale][0][0];
          s.detail = read[detail][0][0];
          s.roughness = read[roughness][0][0];
          s.finest_length = finest_length;
          NoiseTextureSettings& kept = noise_settings[index];
          if (!noise[index] || kept.scale != s.scale || kept.detail != s.detail || kept.roughness != s.roughness ||
              kept.finest_length != s.finest_length) {
            noise[index] = std::make_unique<NoiseTexture>(s);
            kept = s;
          }
          NoiseTexture& texture = *noise[index];
          if (uniform[v]) {
            std::fill(out, out + count, static_cast<float>(texture.fac({read[v][0][0], read[v][1][0], read[v][2][0]})));
          } else {
            texture.fac(read[v][0], read[v][1], read[v][2], out, count);
          }
        } else {
          for (std::size_t i = 0; i < count; ++i) {
            NoiseTextureSettings s;
            s.scale = at(scale, 0, i);
            s.detail = at(detail, 0, i);
            s.roughness = at(roughness, 0, i);
            s.finest_length = finest_length;
            out[i] = static_cast<float>(noise_texture_fac({at(v, 0, i), at(v, 1, i), at(v, 2, i)}, s));
          }
        }
        break;
      }
      case Code::Separate:
        for (int c = 0; c < 3; ++c) {
          float* out = own[op.out[c]][0];
          for (std::size_t i = 0; i < count; ++i) out[i] = at(op.in[0], c, i);
        }
        break;
      case Code::Combine:
        for (int c = 0; c < 3; ++c) {
          float* out = own[op.out[0]][c];
          for (std::size_t i = 0; i < count; ++i) out[i] = at(op.in[c], 0, i);
        }
        break;
      case Code::FloatToVector:
        for (int c = 0; c < 3; ++c) {
          float* out = own[op.out[0]][c];
          for (std::size_t i = 0; i < count; ++i) out[i] = at(op.in[0], 0, i);
        }
        break;
      case Code::VectorToFloat: {
        float* out = own[op.out[0]][0];
        for (std::size_t i = 0; i < count; ++i)
          out[i] = (at(op.in[0], 0, i) + at(op.in[0], 1, i) + at(op.in[0], 2, i)) * (1.0f / 3.0f);
        break;
      }
    }
  }
};

std::vector<LookProgramBuild> look_program_builds() {
  std::vector<LookProgramBuild> builds;
#if defined(CORRODE_AVX2_BUILDS)
  if (kHasAvx512f) builds.push_back(LookProgramBuild::Avx512f);
  if (kHasAvx2) builds.push_back(LookProgramBuild::Avx2);
#endif
  builds.push_back(LookProgramBuild::Baseline);
  return builds;
}

LookEvaluator::LookEvaluator(const LookGraph& graph) : state_(std::make_unique<State>(graph)) {}
LookEvaluator::~LookEvaluator() = default;

void LookEvaluator::set_finest_length(double metres) {
  if (!(metres >= 0) || !std::isfinite(metres))
    throw InvalidInput("look graph: the finest length must be a length >= 0 in metres, got " + std::to_string(metres));
  state_->finest_length = metres;
}

void LookEvaluator::use_build(LookProgramBuild build) {
  const std::vector<LookProgramBuild> builds = look_program_builds();
  if (std::find(builds.begin(), builds.end(), build) == builds.end())
    throw InvalidInput("look graph: this CPU does not run that build of the program");
  state_->build = build;
}

void LookEvaluator::set_varying(std::size_t input, const float* x, const float* y, const float* z) {
  State::Input& in = state_->inputs.at(input);
  if (!x) throw InvalidInput("look graph: a varying input needs its values");
  const bool vector = state_->graph.inputs()[input].kind == LookValueKind::Vector;
  if (vector && (!y || !z)) throw InvalidInput("look graph: input '" + state_->graph.inputs()[input].name + "' is a vector");
  in.varying = true;
  in.source = {x, vector ? y : x, vector ? z : x};
}

void LookEvaluator::set_uniform(std::size_t input, float x, float y, float z) {
  State::Input& in = state_->inputs.at(input);
  in.varying = false;
  const bool vector = state_->graph.inputs()[input].kind == LookValueKind::Vector;
  in.value = vector ? std::array<float, 3>{x, y, z} : std::array<float, 3>{x, x, x};
}

void LookEvaluator::bind_output(std::size_t output, float* x, float* y, float* z) {
  const bool vector = state_->graph.outputs().at(output).kind == LookValueKind::Vector;
  if (vector && x && (!y || !z)) throw InvalidInput("look graph: output '" + state_->graph.outputs()[output].name + "' is a vector");
  state_->outputs[output] = {x, vector ? y : nullptr, vector ? z : nullptr};
}

void LookEvaluator::run(std::size_t count) {
  for (std::size_t begin = 0; begin < count; begin += kChunk) state_->chunk(begin, std::min(kChunk, count - begin));
}

}  // namespace corrode
