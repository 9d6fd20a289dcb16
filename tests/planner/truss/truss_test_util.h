// Small helpers to write truss jobs by hand in the tests.
#pragma once

#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "planner/truss/truss_placer.h"

namespace palletplan::truss::testing {

// A raw part "T1-LCT1"-style: id, truss, label (side and role follow from it).
inline RawTrussPart P(const std::string& truss, const std::string& label, double length,
                      double width = 89, double thickness = 38, double weight_kg = 0) {
  RawTrussPart r;
  r.part_id = truss + "-" + label;
  r.truss_id = truss;
  r.label = label;
  r.side = label[0] == 'L' ? PartSide::kLeft : PartSide::kRight;
  if (label[1] == 'C') {
    r.role = label[2] == 'T' ? PartRole::kTopChord : PartRole::kBottomChord;
  } else {
    r.role = label[2] == 'M' ? PartRole::kWebMiddle : PartRole::kWebSide;
  }
  r.length_mm = length;
  r.width_mm = width;
  r.thickness_mm = thickness;
  // Spruce about 450 kg/m^3 unless given.
  r.weight_kg = weight_kg > 0 ? weight_kg : length * width * thickness * 450e-9;
  return r;
}

inline RawTrussJob Raw(double length, double width, std::vector<RawTrussPart> parts,
                       int count = 4) {
  RawTrussJob raw;
  raw.job_id = "hand";
  raw.bins.count = count;
  raw.bins.length_mm = length;
  raw.bins.width_mm = width;
  raw.parts = std::move(parts);
  return raw;
}

inline TrussJob Build(const RawTrussJob& raw, const TrussParams& params = {}) {
  auto job = BuildTrussJob(raw, params);
  EXPECT_TRUE(job.ok()) << job.status();
  return job.ok() ? *job : TrussJob{};
}

inline const PartPlacement& Find(const TrussPlan& plan, const std::string& id) {
  for (const PartPlacement& p : plan.parts) {
    if (p.part_id == id) return p;
  }
  ADD_FAILURE() << "no part " << id;
  static PartPlacement none;
  return none;
}

}  // namespace palletplan::truss::testing
