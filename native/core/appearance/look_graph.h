// The look's procedural stage as a node graph: one definition (shaders/rust_look.json, the
// node-group format of addon/corrode/materials/node_builder.py) that Blender builds into the node
// group the Corrode Rust material draws, and that this interpreter evaluates for the baked maps
// and the vertex colours, so every output shows the same rust (docs/look.md).
//
// The interpreter knows the nodes the look is written in, with Cycles' semantics in float:
//   ShaderNodeMath        ADD SUBTRACT MULTIPLY DIVIDE MULTIPLY_ADD POWER SQRT ABSOLUTE EXPONENT
//                         MINIMUM MAXIMUM LESS_THAN GREATER_THAN SIGN FLOOR CEIL FRACT SINE COSINE
//                         MODULO, with use_clamp;
//   ShaderNodeVectorMath  ADD SUBTRACT MULTIPLY DIVIDE SCALE MULTIPLY_ADD DOT_PRODUCT LENGTH
//                         MINIMUM MAXIMUM ABSOLUTE;
//   ShaderNodeMapRange    FLOAT, LINEAR (use_clamp) or SMOOTHSTEP;
//   ShaderNodeTexNoise    3D, distortion 0 (core/appearance/blender_noise.h), Fac;
//   ShaderNodeSeparateXYZ, ShaderNodeCombineXYZ, NodeGroupInput, NodeGroupOutput.
// Links convert as Blender does: a float into a vector repeats it, a vector into a float is the
// mean of its components (a colour into a float, which Blender turns into luminance by the
// scene's colour management, is refused). Every unlinked input a node reads must have its value
// written in the definition: Blender's own defaults are not assumed.
//
// Evaluation runs over batches of points (texels of a row, vertices), a chunk of them at a
// time, each node over the whole chunk; values the same for every point (the settings) are
// computed once. A node's planes are reused once nothing reads them again; the loops are built
// for AVX-512F, AVX2 and the baseline with the same bits; the Noise Textures take 16 points at
// once (noise_lanes.h).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/appearance/blender_noise.h"

namespace corrode {

enum class LookValueKind : std::uint8_t { Float, Vector };

struct LookSocket {
  std::string name;
  LookValueKind kind = LookValueKind::Float;
  bool color = false;                           // declared NodeSocketColor (a vector here)
  std::array<float, 3> default_value{0, 0, 0};  // group inputs: the interface default
};

class LookGraph {
 public:
  // Parses a node-group definition (JSON). Throws InvalidInput naming what is wrong.
  explicit LookGraph(std::string_view definition);

  const std::string& name() const { return name_; }
  const std::vector<LookSocket>& inputs() const { return inputs_; }
  const std::vector<LookSocket>& outputs() const { return outputs_; }
  // Index of the input or output of that name; throws InvalidInput when there is none.
  std::size_t input(std::string_view name) const;
  std::size_t output(std::string_view name) const;
  // Nodes the outputs depend on (the program's length).
  std::size_t operation_count() const { return operations_.size(); }

  // --- the compiled program (read by LookEvaluator) ---
  enum class Code : std::uint8_t { Math, VectorMath, MapRange, Noise, Separate, Combine, FloatToVector, VectorToFloat };
  struct Operation {
    Code code;
    int operation = 0;  // Math / VectorMath operation, MapRange interpolation
    bool clamp = false;
    std::array<std::uint32_t, 5> in{};  // value slots
    std::array<std::uint32_t, 3> out{};
    std::uint8_t in_count = 0, out_count = 0;
  };
  struct Slot {
    LookValueKind kind = LookValueKind::Float;
    bool constant = false;
    std::array<float, 3> value{0, 0, 0};  // constants
  };
  const std::vector<Operation>& operations() const { return operations_; }
  const std::vector<Slot>& slots() const { return slots_; }
  std::uint32_t input_slot(std::size_t input) const { return input_slots_[input]; }
  std::uint32_t output_slot(std::size_t output) const { return output_slots_[output]; }

 private:
  std::string name_;
  std::vector<LookSocket> inputs_, outputs_;
  std::vector<Operation> operations_;
  std::vector<Slot> slots_;
  std::vector<std::uint32_t> input_slots_, output_slots_;
};

// The instruction sets the program's loops are built for, widest first. Each gives the same
// bits (the same float operations in the same order, no FMA contraction).
enum class LookProgramBuild : std::uint8_t { Avx512f, Avx2, Baseline };
// The builds this CPU runs, widest first; an evaluator uses the first unless told otherwise.
std::vector<LookProgramBuild> look_program_builds();

// Evaluates a LookGraph over batches of points. One per thread; not shared.
class LookEvaluator {
 public:
  explicit LookEvaluator(const LookGraph& graph);
  ~LookEvaluator();
  LookEvaluator(const LookEvaluator&) = delete;
  LookEvaluator& operator=(const LookEvaluator&) = delete;

  // An input for the next runs: one value per point (a vector as three planes), kept by pointer
  // until it is set again; or one value for every point. Unset inputs take their defaults.
  void set_varying(std::size_t input, const float* x, const float* y = nullptr, const float* z = nullptr);
  void set_uniform(std::size_t input, float x, float y = 0, float z = 0);
  // Where an output goes (planes of at least `count` floats of the run). Unbound outputs are skipped.
  void bind_output(std::size_t output, float* x, float* y = nullptr, float* z = nullptr);

  // The noises leave out octaves finer than `metres` (in the Position's units; 0, the default,
  // draws all as the material does): a map of texels that size cannot hold them
  // (NoiseTextureSettings::finest_length).
  void set_finest_length(double metres);

  // Runs the program's loops in `build` (one of look_program_builds(); tests compare them).
  void use_build(LookProgramBuild build);

  // Evaluates `count` points: input point i is element i of each varying input, and output
  // point i lands at element i of each bound output.
  void run(std::size_t count);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace corrode
