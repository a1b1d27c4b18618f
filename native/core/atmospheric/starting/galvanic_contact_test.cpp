#include "core/atmospheric/starting/galvanic_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/mesh/shape_generators.h"
#include "core/util/errors.h"

namespace corrode {
namespace {

// A 2 x 2 x 4 cm "bolt" standing on z = height, off the plate's grid lines; its area is
// 2 (2 x 2) + 4 (2 x 4) = 40 cm^2.
SurfaceMesh bolt(double height = 0) {
  return shapes::translated(shapes::box(0.02, 0.02, 0.04, 2), {0.1, 0.13, 0.02 + height});
}
constexpr double kBoltArea = 0.004;

// A 1 m x 1 m plate in z = 0.
GalvanicPartner plate(double nobility) { return {shapes::plane(1.0, 4), nobility}; }

GalvanicContact contact(const SurfaceMesh& mesh, const std::vector<GalvanicPartner>& partners,
                        const GalvanicSettings& settings) {
  Progress progress;
  return find_galvanic_contact(mesh, partners, settings, Progress::Span(progress, 0, 1, "galvanic"));
}

bool is_bottom_face(const SurfaceMesh& mesh, std::size_t t) {
  for (const std::uint32_t v : mesh.triangle(t))
    if (std::abs(mesh.position(v).z) > 1e-12) return false;
  return true;
}

TEST(GalvanicContact, BoltOnNoblerPlateCorrodesOnItsBottomFaces) {
  const SurfaceMesh object = bolt();
  GalvanicSettings settings;
  settings.nobility = 3;  // carbon steel bolt on a copper plate
  const GalvanicContact c = contact(object, {plate(8)}, settings);
  ASSERT_EQ(c.contact_face.size(), object.triangle_count());
  std::size_t bottom = 0;
  for (std::size_t t = 0; t < object.triangle_count(); ++t) {
    EXPECT_EQ(c.contact_face[t] != 0, is_bottom_face(object, t)) << "triangle " << t;
    bottom += is_bottom_face(object, t);
  }
  EXPECT_EQ(bottom, 8u);  // 2 x 2 cells, two triangles each
  EXPECT_EQ(c.contact_faces, bottom);
  EXPECT_EQ(c.touching, std::vector<int>{0});
  EXPECT_FALSE(c.is_protected);
  // Plate 1 m^2 against the bolt's 0.004 m^2: ratio 250, clamped at the default 20.
  EXPECT_NEAR(c.raw_ratio, 1.0 / kBoltArea, 1e-9 / kBoltArea);
  EXPECT_EQ(c.factor, 20);
  settings.max_factor = 1000;
  EXPECT_NEAR(contact(object, {plate(8)}, settings).factor, 250, 1e-6);
}

TEST(GalvanicContact, SmallGapWithinToleranceStillTouches) {
  GalvanicSettings settings;
  settings.tolerance = 1e-4;
  const GalvanicContact c = contact(bolt(5e-5), {plate(8)}, settings);
  EXPECT_EQ(c.contact_faces, 8u);
  settings.tolerance = 1e-5;
  EXPECT_EQ(contact(bolt(5e-5), {plate(8)}, settings).contact_faces, 0u);
}

TEST(GalvanicContact, NoblerBoltOnPlateIsProtected) {
  GalvanicSettings settings;
  settings.nobility = 10;  // stainless bolt on a steel plate
  const GalvanicContact c = contact(bolt(), {plate(3)}, settings);
  EXPECT_TRUE(c.is_protected);
  EXPECT_EQ(c.contact_faces, 0u);
  for (const std::uint8_t f : c.contact_face) EXPECT_EQ(f, 0);
  EXPECT_EQ(c.factor, 1);
  EXPECT_EQ(c.raw_ratio, 0);
  EXPECT_EQ(c.touching, std::vector<int>{0});
}

TEST(GalvanicContact, FarApartNothingHappens) {
  GalvanicSettings settings;
  const GalvanicContact c = contact(bolt(0.01), {plate(8)}, settings);
  EXPECT_TRUE(c.touching.empty());
  EXPECT_EQ(c.contact_faces, 0u);
  EXPECT_FALSE(c.is_protected);
  EXPECT_EQ(c.factor, 1);
  EXPECT_EQ(c.raw_ratio, 0);
  // No partners at all.
  EXPECT_TRUE(contact(bolt(), {}, settings).touching.empty());
}

TEST(GalvanicContact, EqualNobilityHasNoEffect) {
  GalvanicSettings settings;
  settings.nobility = 3;
  const GalvanicContact c = contact(bolt(), {plate(3)}, settings);
  EXPECT_EQ(c.touching, std::vector<int>{0});
  EXPECT_EQ(c.contact_faces, 0u);
  EXPECT_FALSE(c.is_protected);
  EXPECT_EQ(c.factor, 1);
}

TEST(GalvanicContact, OnlyTouchingNoblerPartnersCount) {
  // A far copper sheet (not touching), the copper plate under the bolt and a zinc cap on its
  // top (touching, less noble): the plate makes the bolt an anode; only its area counts.
  GalvanicSettings settings;
  settings.nobility = 3;
  settings.max_factor = 1e6;
  const GalvanicPartner far_copper{shapes::translated(shapes::plane(5.0, 2), {0, 0, 3}), 8};
  const GalvanicPartner zinc_cap{shapes::translated(shapes::plane(0.02, 2), {0.1, 0.13, 0.04}), 1};
  const GalvanicContact c = contact(bolt(), {far_copper, plate(8), zinc_cap}, settings);
  EXPECT_EQ(c.touching, (std::vector<int>{1, 2}));
  EXPECT_FALSE(c.is_protected);
  EXPECT_EQ(c.contact_faces, 8u);  // the bottom, not the top under the zinc cap
  EXPECT_NEAR(c.raw_ratio, 1.0 / kBoltArea, 1e-9 / kBoltArea);
}

TEST(GalvanicContact, BadSettingsThrow) {
  GalvanicSettings settings;
  settings.tolerance = -1;
  EXPECT_THROW(contact(bolt(), {plate(8)}, settings), InvalidInput);
  settings = {};
  settings.tolerance = NAN;
  EXPECT_THROW(contact(bolt(), {plate(8)}, settings), InvalidInput);
  settings = {};
  settings.max_factor = 0.5;
  EXPECT_THROW(contact(bolt(), {plate(8)}, settings), InvalidInput);
  settings = {};
  settings.nobility = INFINITY;
  EXPECT_THROW(contact(bolt(), {plate(8)}, settings), InvalidInput);
  EXPECT_THROW(contact(bolt(), {plate(NAN)}, GalvanicSettings{}), InvalidInput);
}

}  // namespace
}  // namespace corrode
