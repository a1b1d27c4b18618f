// Tendency distributions of seed 000 sect. 4.1:
//   T = alpha*M + beta*G + gamma*A + delta*O + lambda*F + omega*S
// per rust type, from the normalised environment fields, with the weights of Table 2.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "core/fields/environment_fields.h"
#include "core/mesh/vertex_row.h"

namespace corrode {

// Rust types in the order of seed 000 Fig. 6 and Table 2; the value is the L-system's t % P.
enum class RustType { Magnetite = 1, Hematite = 2, Blister = 3, Deposit = 4, Pit = 5, Crack = 6 };
inline constexpr std::size_t kRustTypeCount = 6;
inline constexpr std::array<std::string_view, kRustTypeCount> kRustTypeNames = {
    "magnetite", "hematite", "blister", "deposit", "pit", "crack"};

// The six factors, in the column order of Table 2.
enum class Factor { MaxCurvature, GaussianCurvature, Accessibility, Orientation, Current, Salt };
inline constexpr std::size_t kFactorCount = 6;

// weights[type][factor], rows in RustType order (index = type - 1).
using TendencyWeights = std::array<std::array<double, kFactorCount>, kRustTypeCount>;

// Seed 000 Table 2.
TendencyWeights table2_weights();


// The fields mapped to comparable [0, 1] factors before weighting (see tendency.cpp for each
// mapping and why). One row per factor, each of length N.
struct NormalisedFactors {
  std::array<VertexRow, kFactorCount> factor;
};

// `current_row` picks the current in force (a row of fields.current); with no currents the
// current factor is a neutral 0.5 everywhere.
NormalisedFactors normalise_factors(const EnvironmentFields& fields, std::size_t current_row);

// T per type: tendency[type - 1][v].
std::array<VertexRow, kRustTypeCount> compute_tendencies(const NormalisedFactors& factors,
                                                         const TendencyWeights& weights);

// The same as compute_tendencies(normalise_factors(fields, current_row), weights), bit for bit,
// without the factor rows in between.
std::array<VertexRow, kRustTypeCount> tendencies(const EnvironmentFields& fields, std::size_t current_row,
                                                 const TendencyWeights& weights);
// The same into rows of the caller's (resized to the vertex count): for a row set used again,
// current after current, whose pages are not made afresh each time.
void tendencies(const EnvironmentFields& fields, std::size_t current_row, const TendencyWeights& weights,
                std::array<VertexRow, kRustTypeCount>& out);

}  // namespace corrode
