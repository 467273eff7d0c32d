#include "model/iso15066_regions.h"

namespace lwr {

const std::vector<BodyRegion>& bodyRegions() {
  // ISO/TS 15066:2016 Table A.2 (F_qs in N; p_qs in N/cm², the region's
  // smallest specific-area value, x 1e4 to Pa) and Table A.3 (k in N/mm,
  // x 1e3 to N/m; m_H in kg).
  static const std::vector<BodyRegion> regions = {
      {"skull_forehead", "skull and forehead", 130.0, 110.0e4, 150.0e3, 4.4, false},  // p: temple (forehead 130)
      {"face", "face", 65.0, 110.0e4, 75.0e3, 4.4, false},                            // masticatory muscle
      {"neck", "neck", 150.0, 140.0e4, 50.0e3, 1.2, true},                            // neck muscle (7th muscle 210)
      {"back_shoulders", "back and shoulders", 210.0, 160.0e4, 35.0e3, 40.0, true},   // shoulder joint (5th lumbar 210)
      {"chest", "chest", 140.0, 120.0e4, 25.0e3, 40.0, true},                         // sternum (pectoral 170)
      {"abdomen", "abdomen", 110.0, 140.0e4, 10.0e3, 40.0, true},                     // abdominal muscle
      {"pelvis", "pelvis", 180.0, 210.0e4, 25.0e3, 40.0, true},                       // pelvic bone
      {"upper_arm", "upper arms and elbow joints", 150.0, 190.0e4, 30.0e3, 3.0, true},  // deltoid (humerus 220)
      {"lower_arm", "lower arms and wrist joints", 160.0, 180.0e4, 40.0e3, 2.0, true},  // forearm muscle, arm nerve (radial bone 190)
      {"hand", "hands and fingers", 140.0, 190.0e4, 75.0e3, 0.6, true},  // back of the non-dominant hand (palm 260, finger pad 300)
      {"thigh", "thighs and knees", 220.0, 220.0e4, 50.0e3, 75.0, true},  // kneecap (thigh muscle 250)
      {"lower_leg", "lower legs", 130.0, 210.0e4, 60.0e3, 75.0, true},    // calf muscle (shin 220)
  };
  return regions;
}

const BodyRegion* findBodyRegion(const std::string& name) {
  for (const BodyRegion& r : bodyRegions())
    if (name == r.name) return &r;
  return nullptr;
}

std::string bodyRegionNames() {
  std::string s = "none";
  for (const BodyRegion& r : bodyRegions()) s += std::string(" | ") + r.name;
  return s;
}

}  // namespace lwr
