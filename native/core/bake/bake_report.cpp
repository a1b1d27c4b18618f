#include "core/bake/bake_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace corrode {

namespace {

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned char>(c));
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string number(double x) {
  if (!std::isfinite(x)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", x);
  return text;
}

template <class Items, class Write>
std::string list(const Items& items, Write write) {
  std::string out = "[";
  bool first = true;
  for (const auto& item : items) {
    if (!first) out += ", ";
    first = false;
    out += write(item);
  }
  return out + "]";
}

}  // namespace

std::string bake_report_json(const PbrBakeRequest& request, const PbrBakeResult& result) {
  const LookSettings& l = request.look;
  std::ostringstream out;
  out << "{\n";
  out << "  \"resolution\": [" << request.width << ", " << request.height << "],\n";
  out << "  \"margin\": " << request.margin << ",\n";
  out << "  \"height_range\": [" << number(result.height_min) << ", " << number(result.height_max) << "],\n";
  out << "  \"covered_texels\": " << result.covered_texels << ",\n";
  out << "  \"rust_texels\": " << result.rust_texels << ",\n";
  out << "  \"files\": [\n";
  for (std::size_t i = 0; i < result.files.size(); ++i) {
    const BakedFile& f = result.files[i];
    out << "    {\"kind\": " << quoted(f.kind) << ", \"format\": " << quoted(f.format)
        << ", \"file\": " << quoted(std::filesystem::path(f.path).filename().string())
        << ", \"channels\": " << list(f.channels, quoted) << "}" << (i + 1 < result.files.size() ? "," : "") << "\n";
  }
  out << "  ],\n";
  out << "  \"layers\": {\"vertex\": "
      << list(request.vertex_layers, [](const NamedField& f) { return quoted(f.name); }) << ", \"texel\": "
      << list(request.texel_layers, [](const TexelLayer& t) { return quoted(t.name); }) << "},\n";
  out << "  \"settings\": {\n";
  out << "    \"look\": {\"steel\": " << quoted(std::string(steel_condition_name(l.steel)))
      << ", \"relief\": " << number(l.relief) << ", \"feature_scale\": " << number(l.feature_scale)
      << ", \"tone\": " << number(l.tone) << ", \"growth_exponent\": " << number(l.growth_exponent)
      << ", \"metres_per_unit\": " << number(l.metres_per_unit) << "},\n";
  out << "    \"normal_map\": \"tangent space, +Y up (OpenGL)\",\n";
  out << "    \"tangents\": " << quoted(request.corner_tangents.empty() ? "derived" : "given") << ",\n";
  out << "    \"normals\": " << quoted(request.corner_normals.empty() ? "smooth" : "given") << "\n";
  out << "  },\n";
  out << "  \"seconds\": {";
  for (std::size_t i = 0; i < result.stages.size(); ++i)
    out << (i ? ", " : "") << quoted(result.stages[i].name) << ": " << number(result.stages[i].seconds);
  out << "}\n}\n";
  return out.str();
}

}  // namespace corrode
